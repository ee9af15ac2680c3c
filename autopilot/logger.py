"""The onboard log: ArduPilot DataFlash (.BIN) records in a :class:`~autopilot.hal.LogStore` (AP_Logger).

A log is a stream of records ``0xA3 0x95 <type> <fields>``; FMT records (type 128) describe every other
type, so any DataFlash reader (pymavlink's DFReader, MAVExplorer, UAV Log Viewer) opens it.  Names, field
labels and format characters are ArduCopter's (LogStructure.h, ArduCopter/Log.cpp); the type numbers are
this file's own, which the FMT records make self-describing.

When, as ArduCopter with its defaults (LOG_BACKEND_TYPE 1, LOG_DISARMED 0, LOG_FILE_DSRMROT 0): a log
starts at the first arming and stays open until the next boot (disarmed, only events are written);
LOG_DISARMED 1 starts it at boot and logs the periodic records disarmed too; LOG_FILE_DSRMROT 1 closes it
at disarm, so each flight gets its own log.  A log starts with the formats, every parameter (PARM), the
firmware's banner (MSG) and the mode; then, at 10 Hz as ArduCopter's ten_hz_logging_loop, the records
LOG_BITMASK selects (ATT, CTUN, NTUN-style POS, RCIN, RCOU, IMU, BAT, GPS at 5 Hz), and as they happen
MODE, MSG (every STATUSTEXT), ARM, EV, PARM (changes) and CMD (mission commands started); the modes add
their own (SIDS/SIDD in SYSTEMID, THRO in THROW, FOLL for each report of FOLLOW's lead).

What differs: no EKF, PID or vibration records; BAlt in CTUN is the estimated altitude (the firmware has
no barometer reading yet); GPS and IMU records hold what the firmware's estimate holds.
"""

from __future__ import annotations

import logging
import math
import struct
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np

from autopilot.battery import Battery
from autopilot.control import Cascade, Targets, Z
from autopilot.core.layout import (
    LK_CAPACITY,
    LK_DROPPED,
    LK_HOME_D,
    LK_MASK,
    LK_ORIGIN,
    LK_PWM_MAX,
    LK_PWM_MIN,
    LK_RCIN,
    LK_SERVO,
    LK_THRUST_IN,
    LK_TICK,
    LK_UNIX_US,
    LK_WRITTEN,
    LOG_N,
    LOG_ROWS,
    LOGPACK_LEN,
    LOGREC,
    LOGROW_LEN,
    LR_POS_T_D,
    LR_TIME,
    LR_YAW_T,
    LRC_FIELD0,
    LRC_FIELDS,
    LRC_MASK,
    LRC_SIZE,
    LRC_TYPE,
)
from autopilot.core.logrows import TEN_HZ, deg360, log_row
from autopilot.core.loop import FastLoop
from autopilot.estimator import Estimator
from autopilot.fields import FIELD_ROW, Scratch, saturate, struct_fields
from autopilot.geo import Location
from autopilot.mission import MissionItem, MissionStore
from autopilot.params import ParameterRegistry
from autopilot.rc import RCInput
from autopilot.severity import SEV_ERROR
from autopilot.version import FLIGHT_SW_VERSION, banner

if TYPE_CHECKING:  # pragma: no cover
    from autopilot.hal import LogStore


class _Numbered(Protocol):
    """A flight mode, as the log names it (by number)."""

    @property
    def number(self) -> int: ...


class LoggedVehicle(Protocol):
    """What the logger reads of the vehicle (the firmware satisfies it; the logger cannot import it)."""

    @property
    def time_us(self) -> int: ...
    @property
    def unix_epoch_us(self) -> int: ...
    @property
    def params(self) -> ParameterRegistry: ...
    @property
    def armed(self) -> bool: ...
    @property
    def mode(self) -> _Numbered: ...
    @property
    def est(self) -> Estimator: ...
    @property
    def cascade(self) -> Cascade: ...
    @property
    def targets(self) -> Targets: ...
    @property
    def battery(self) -> Battery: ...
    @property
    def rc(self) -> RCInput: ...
    @property
    def missions(self) -> MissionStore: ...
    @property
    def home_ned(self) -> tuple[float, float, float]: ...
    @property
    def origin(self) -> Location: ...
    @property
    def fast(self) -> FastLoop: ...

    @property
    def servo_pwm(self) -> list[int]: ...

    def location(self) -> Location: ...
    def statustext(self, severity: int, text: str) -> None: ...

log = logging.getLogger("xquad.logger")

HEAD = b"\xa3\x95"
FORMAT_TYPE = 128
#: DataFlash format character -> struct code (LogStructure.h's table)
_STRUCT = {"b": "b", "B": "B", "h": "h", "H": "H", "i": "i", "I": "I", "f": "f", "d": "d", "n": "4s",
           "N": "16s", "Z": "64s", "c": "h", "C": "H", "e": "i", "E": "I", "L": "i", "M": "B", "q": "q", "Q": "Q"}

#: name -> (type, format, labels), ArduCopter's definitions
FORMATS = {
    "FMT": (128, "BBnNZ", "Type,Length,Name,Format,Columns"),
    "PARM": (64, "QNff", "TimeUS,Name,Value,Default"),
    "MSG": (65, "QZ", "TimeUS,Message"),
    "MODE": (66, "QMBB", "TimeUS,Mode,ModeNum,Rsn"),
    "EV": (67, "QB", "TimeUS,Id"),
    "ARM": (68, "QBIBB", "TimeUS,ArmState,ArmChecks,Forced,Method"),
    "CMD": (69, "QHHHffffLLfB", "TimeUS,CTot,CNum,CId,Prm1,Prm2,Prm3,Prm4,Lat,Lng,Alt,Frame"),
    "ATT": (70, "QffffffB", "TimeUS,DesRoll,Roll,DesPitch,Pitch,DesYaw,Yaw,AEKF"),
    "CTUN": (71, "Qffffffefffhh", "TimeUS,ThI,ABst,ThO,ThH,DAlt,Alt,BAlt,DSAlt,SAlt,TAlt,DCRt,CRt"),
    "POS": (72, "QLLfff", "TimeUS,Lat,Lng,Alt,RelHomeAlt,RelOriginAlt"),
    "GPS": (73, "QBBIHBcLLeffffB", "TimeUS,I,Status,GMS,GWk,NSats,HDop,Lat,Lng,Alt,Spd,GCrs,VZ,Yaw,U"),
    "IMU": (74, "QBffffffIIfBBHH", "TimeUS,I,GyrX,GyrY,GyrZ,AccX,AccY,AccZ,EG,EA,T,GH,AH,GHz,AHz"),
    "BAT": (75, "QBfffffcB", "TimeUS,Inst,Volt,VoltR,Curr,CurrTot,EnrgTot,Temp,RemPct"),
    "RCIN": (76, "Q" + "H" * 14, "TimeUS," + ",".join(f"C{i}" for i in range(1, 15))),
    "RCOU": (77, "Q" + "H" * 14, "TimeUS," + ",".join(f"C{i}" for i in range(1, 15))),
    "VER": (78, "QBHBBBBIZH", "TimeUS,BT,BST,Maj,Min,Pat,FWT,GH,FWS,APJ"),
    "SIDS": (79, "QBfffffff", "TimeUS,Ax,Mag,FSt,FSp,TFin,TC,TR,TFout"),
    "SIDD": (80, "Qfffffffff", "TimeUS,Time,Targ,F,Gx,Gy,Gz,Ax,Ay,Az"),
    "FOLL": (81, "QLLifffLLi", "TimeUS,Lat,Lon,Alt,VelN,VelE,VelD,LatE,LonE,AltE"),
    "THRO": (82, "QBffffbbbb", "TimeUS,Stage,Vel,VelZ,Acc,AccEfZ,Throw,AttOk,HgtOk,PosOk"),
    "ATUN": (83, "QBBfffffff", "TimeUS,Axis,TuneStep,Targ,Min,Max,RP,RD,SP,ddt"),
    "ATDE": (84, "Qff", "TimeUS,Angle,Rate"),
}

#: LOG_BITMASK bits (ArduCopter's defines.h MASK_LOG_*)
MASK_ATTITUDE_MED, MASK_GPS, MASK_CTUN, MASK_NTUN, MASK_RCIN, MASK_IMU, MASK_CMD, MASK_CURRENT, MASK_RCOUT = (
    1 << 1, 1 << 2, 1 << 4, 1 << 5, 1 << 6, 1 << 7, 1 << 8, 1 << 9, 1 << 10)
#: LogEvent ids (AP_Logger.h)
EV_ARMED, EV_DISARMED, EV_LAND_COMPLETE = 10, 11, 18
EV_ZIGZAG_STORE_A, EV_ZIGZAG_STORE_B = 71, 72
EV_AUTOTUNE_INITIALISED, EV_AUTOTUNE_OFF, EV_AUTOTUNE_RESTART, EV_AUTOTUNE_SUCCESS = 30, 31, 32, 33
EV_AUTOTUNE_FAILED, EV_AUTOTUNE_REACHED_LIMIT, EV_AUTOTUNE_PILOT_TESTING, EV_AUTOTUNE_SAVEDGAINS = 34, 35, 36, 37
ARM_METHOD_MAVLINK, ARM_METHOD_UNKNOWN = 1, 100      # AP_Arming::Method
FLUSH_US = 1_000_000                  # hand the buffered records to the store once a simulated second
FLUSH_BYTES = 64 * 1024               # or sooner, past this much


def _pack_format(name: str, type_id: int, fmt: str, labels: str) -> bytes:
    length = 3 + struct.calcsize("<" + "".join(_STRUCT[c] for c in fmt))
    return HEAD + struct.pack("<BBB4s16s64s", FORMAT_TYPE, type_id, length, name.encode(), fmt.encode(),
                              labels.encode())


class _Record:
    __slots__ = ("prefix", "struct")

    def __init__(self, type_id: int, fmt: str):
        self.prefix = HEAD + bytes([type_id])
        self.struct = struct.Struct("<" + "".join(_STRUCT[c] for c in fmt))


_RECORDS = {name: _Record(t, fmt) for name, (t, fmt, _labels) in FORMATS.items() if name != "FMT"}
#: the LOG_BITMASK bit of each 10 Hz record
_TEN_HZ_MASKS = {"ATT": MASK_ATTITUDE_MED, "CTUN": MASK_CTUN, "POS": MASK_NTUN, "GPS": MASK_GPS, "IMU": MASK_IMU,
                 "BAT": MASK_CURRENT, "RCIN": MASK_RCIN, "RCOU": MASK_RCOUT}


def _ten_hz_tables() -> tuple[np.ndarray, np.ndarray, int]:
    """The 10 Hz records' table (a LOGREC row each, in :data:`autopilot.core.logrows.TEN_HZ`'s order), their
    fields' table (FIELD_ROW rows) and the bytes of a turn's records at most -- from :data:`FORMATS`."""
    records = np.zeros((len(TEN_HZ), LOGREC.size), dtype=np.int64)
    rows: list[tuple[int, int, int]] = []
    for k, name in enumerate(TEN_HZ):
        fields, size = struct_fields(_RECORDS[name].struct.format)
        if any(count != 1 for _, count, _ in fields):
            raise ValueError(f"{name}: a 10 Hz record of one value a field")
        records[k, LRC_TYPE], records[k, LRC_FIELD0], records[k, LRC_FIELDS] = FORMATS[name][0], len(rows), len(fields)
        records[k, LRC_MASK], records[k, LRC_SIZE] = _TEN_HZ_MASKS[name], size
        rows.extend(fields)
    table = np.array(rows, dtype=np.int64).reshape(-1, FIELD_ROW.size)
    return records, table, int((records[:, LRC_SIZE] + len(HEAD) + 1).sum())


_TEN_HZ_RECORDS, _TEN_HZ_FIELDS, _TURN_BYTES = _ten_hz_tables()


def _text(s: str, size: int) -> bytes:
    return s.encode("ascii", "replace")[:size]


class _Packing:
    """What the logger packs a run's 10 Hz records with (:func:`autopilot.core.logrows.log_pack`)."""

    def __init__(self) -> None:
        self.lk = np.zeros(LOGPACK_LEN)
        self.values = np.zeros(int(_TEN_HZ_RECORDS[:, LRC_FIELDS].max()))   # (a record's values, one a field)
        self.out = np.zeros(LOG_ROWS * _TURN_BYTES, dtype=np.uint8)
        self.ends = np.zeros(LOG_ROWS, dtype=np.int64)
        self.scratch = Scratch()
        self.one = np.zeros((1, LOGROW_LEN))      # a row the firmware took itself


class Logger:
    """AP_Logger for the firmware: decides when a log is open, formats records, buffers them for the store."""

    def __init__(self, store: LogStore | None):
        self.store = store
        self.open = False                 # a log is being written
        self.failed = False               # the store refused a write: logging stopped until the next log
        self._buf = bytearray()
        self._last_flush_us = 0
        self._tick = 0
        self._rcin_key: tuple[object, int] | None = None
        self._rcin: list[int] = []
        self._packing: _Packing | None = None
        self.records_written = 0
        self.records_dropped = 0
        self._erased = False              # erased, and nothing recorded since but the fresh log's header

    # --- lifecycle ----------------------------------------------------------------
    def enabled(self, fw: LoggedVehicle) -> bool:
        return self.store is not None and int(fw.params["LOG_BACKEND_TYPE"]) & 1 == 1

    @property
    def _store(self) -> LogStore:
        """The store, where a log is open (:meth:`enabled` said there is one)."""
        assert self.store is not None, "no log store"
        return self.store

    def _utc(self, fw: LoggedVehicle, time_us: int | None = None) -> int:
        now = fw.time_us if time_us is None else time_us
        return (fw.unix_epoch_us + now) // 1_000_000 if fw.unix_epoch_us else 0

    def start(self, fw: LoggedVehicle) -> None:
        """Begin a new log: the formats, every parameter, the banner and the current mode (AP_Logger's
        LoggerMessageWriter_DFLogStart)."""
        if not self.enabled(fw) or self.open:
            return
        try:
            self._store.start(self._utc(fw))
        except OSError as exc:
            self._fail(fw, exc)
            return
        self.open, self.failed = True, False
        self._buf.clear()
        for name, (t, fmt, labels) in FORMATS.items():
            self._buf += _pack_format(name, t, fmt, labels)
        now = fw.time_us
        texts = banner(fw.params)
        for text in texts:
            self.message(now, text)
        v = FLIGHT_SW_VERSION
        self._write("VER", now, 0, 0, v >> 24 & 0xFF, v >> 16 & 0xFF, v >> 8 & 0xFF, v & 0xFF, 0,
                    _text(texts[0], 64), 0)
        p = fw.params
        for name in p.names():
            self._write("PARM", now, _text(name, 16), float(p[name]), float(p.spec(name).default))
        self.mode(fw)
        self.flush(fw)

    def finish(self, fw: LoggedVehicle) -> None:
        if self.open:
            self.flush(fw)
            self.open = False
            if self.store is not None:
                self.store.finish()

    def erase(self, fw: LoggedVehicle) -> str | None:
        """LOG_ERASE (AP_Logger_File::EraseAll): every log deleted, and a log that was open starts anew; returns
        why not erased.  Nothing logged since the last erase: there is nothing to erase (a flood of LOG_ERASE
        costs one erase, not a folder of deletions and a fresh log header each)."""
        if self.store is None or self._erased:
            return None
        was_logging = self.open
        self._buf.clear()
        self.open = False
        try:
            self.store.erase()
        except OSError as exc:
            return f"Log erase failed: {exc.strerror or exc}"
        if was_logging:
            self.start(fw)
        self._erased = True
        return None

    def _fail(self, fw: LoggedVehicle, exc: OSError) -> None:
        self.open, self.failed = False, True
        self._buf.clear()
        fw.statustext(SEV_ERROR, f"Logging failed: {exc.strerror or exc}")

    def flush(self, fw: LoggedVehicle, time_us: int | None = None) -> None:
        """The buffered records to the store (at ``time_us``: a recorded turn's time; else now)."""
        if time_us is None:
            time_us = fw.time_us
        self._last_flush_us = time_us
        if not self.open or not self._buf:
            return
        data, self._buf = bytes(self._buf), bytearray()
        try:
            self._store.append(data, self._utc(fw, time_us))
        except OSError as exc:
            try:
                self._store.finish()
            except OSError:
                pass
            self._fail(fw, exc)

    def _write(self, name: str, *values: object) -> None:
        r = _RECORDS[name]
        try:
            packed = r.struct.pack(*values)
        except (struct.error, TypeError, OverflowError):
            self.records_dropped += 1        # a value its field cannot hold (a runaway vehicle): that record only
            return
        self._buf += r.prefix
        self._buf += packed
        self.records_written += 1
        self._erased = False

    # --- events ---------------------------------------------------------------------
    def message(self, time_us: int, text: str) -> None:
        if self.open:
            self._write("MSG", time_us, _text(text, 64))

    def mode(self, fw: LoggedVehicle, reason: int = 0) -> None:
        if self.open:
            n = fw.mode.number
            self._write("MODE", fw.time_us, n, n, reason)

    def armed(self, fw: LoggedVehicle, armed: bool, forced: bool) -> None:
        if armed:
            self.start(fw)
        if self.open:
            self._write("ARM", fw.time_us, int(armed), int(fw.params["ARMING_CHECK"]) & 0xFFFFFFFF, int(forced),
                        ARM_METHOD_MAVLINK if armed else ARM_METHOD_UNKNOWN)
            self._write("EV", fw.time_us, EV_ARMED if armed else EV_DISARMED)
        if not armed and fw.params["LOG_FILE_DSRMROT"]:
            self.finish(fw)
            if fw.params["LOG_DISARMED"]:
                self.start(fw)

    def record(self, name: str, time_us: int, *values: object) -> None:
        """A record of type ``name`` (one of :data:`FORMATS`), if a log is open (a mode's own records)."""
        if self.open:
            self._write(name, time_us, *values)

    def attitude(self, fw: LoggedVehicle) -> None:
        """ATT (Copter::Log_Write_Attitude)."""
        if self.open:
            e, t, h = fw.est, fw.targets, fw.cascade.horizontal
            self._write("ATT", fw.time_us, math.degrees(h.roll_target), math.degrees(e.roll),
                        math.degrees(h.pitch_target), math.degrees(e.pitch), deg360(t.yaw), deg360(e.yaw), 3)

    def event(self, fw: LoggedVehicle, event_id: int) -> None:
        if self.open:
            self._write("EV", fw.time_us, event_id)

    def param(self, fw: LoggedVehicle, name: str) -> None:
        if self.open:
            p = fw.params
            self._write("PARM", fw.time_us, _text(name, 16), float(p[name]), float(p.spec(name).default))

    def mission_command(self, fw: LoggedVehicle, item: MissionItem) -> None:
        """A mission command starting (Copter::start_command's Write_Mission_Cmd)."""
        if self.open and int(fw.params["LOG_BITMASK"]) & MASK_CMD:
            total = len(fw.missions.items[item.mission_type])
            self._write("CMD", fw.time_us, total & 0xFFFF, item.seq & 0xFFFF, item.command & 0xFFFF,
                        float(item.param1), float(item.param2), float(item.param3), float(item.param4),
                        saturate(item.x, 32), saturate(item.y, 32), float(item.z), item.frame & 0xFF)

    # --- the 10 Hz task ----------------------------------------------------------------
    def update(self, fw: LoggedVehicle) -> None:
        """ArduCopter's ten_hz_logging_loop (GPS every other call: SITL's GPS runs at 5 Hz)."""
        if not self.enabled(fw):
            if self.open:
                self.finish(fw)
            return
        if not self.open and not self.failed and fw.params["LOG_DISARMED"]:
            self.start(fw)
        if not self.open:
            return
        fast = fw.fast
        rows: Any = self._pack().one if fast.compiled else [[0.0] * LOGROW_LEN]
        row = rows[0]
        log_row(fast.f, fast.g, row, float(fw.time_us))
        row[LR_POS_T_D], row[LR_YAW_T] = fw.targets.pos_ned[2], fw.targets.yaw   # (the mode's, not yet published)
        self._turns(fw, rows, 1)

    def core_records(self, fw: LoggedVehicle) -> bool | None:
        """Whether the flight core may record the logger's turns (:mod:`autopilot.core.logrows`): None, the
        turns do nothing (no log open, none to start); False, the next one is the firmware's (a log to start or
        to finish); True, a log is open (the core records them, the logger formats them after the run)."""
        if not self.enabled(fw):
            return False if self.open else None
        if not self.open:
            return False if not self.failed and fw.params["LOG_DISARMED"] else None
        return True

    def catch_up(self, fw: LoggedVehicle) -> None:
        """The turns the flight core recorded in its run (their rows), each as the turn would have run: the
        10 Hz records, the flush when due -- at the end of every run (the wake table's ``core_done``), so that
        nothing changed between runs (a command, an input) reaches a turn before it.  (One thing differs: a
        store that fails says so after the run, not at the turn that flushed.)"""
        fast = fw.fast
        n = int(fast.f[LOG_N])
        if not n:
            return
        fast.f[LOG_N] = 0
        self._turns(fw, fast.log_rows, n)

    def _pack(self) -> _Packing:
        if self._packing is None:
            self._packing = _Packing()
        return self._packing

    def _turns(self, fw: LoggedVehicle, rows: Any, n: int) -> None:
        """``n`` turns of the 10 Hz task with a log open, the values of their records in ``rows[0 .. n-1]``
        (LOGROW): the records packed at once (:func:`autopilot.core.logrows.log_pack`), each turn's flush
        when due (a simulated second on, or past FLUSH_BYTES), as turn by turn."""
        p = fw.params
        tick = self._tick
        self._tick += n
        data: Any = b""
        ends: Any = None
        if fw.armed or p["LOG_DISARMED"]:
            pk = self._pack()
            lk = pk.lk
            lk[LK_MASK], lk[LK_TICK] = int(p["LOG_BITMASK"]), tick + 1
            t = fw.targets
            lk[LK_THRUST_IN] = t.thrust if t.z is Z.THRUST else math.nan
            lk[LK_CAPACITY], lk[LK_HOME_D], lk[LK_UNIX_US] = p["BATT_CAPACITY"], fw.home_ned[2], fw.unix_epoch_us
            o = fw.origin
            lk[LK_ORIGIN], lk[LK_ORIGIN + 1], lk[LK_ORIGIN + 2] = o.lat_deg, o.lon_deg, o.alt_amsl
            lk[LK_PWM_MIN], lk[LK_PWM_MAX] = p["MOT_PWM_MIN"], p["MOT_PWM_MAX"]
            key = (fw.rc.pwm, p.version)          # (the channels change with a new frame or a parameter)
            if self._rcin_key is None or key[0] is not self._rcin_key[0] or key[1] != self._rcin_key[1]:
                self._rcin_key = key
                self._rcin = [max(0, min(65535, fw.rc.channel_pwm(p, ch))) for ch in range(1, 15)]
            lk[LK_RCIN:LK_RCIN + 14] = self._rcin
            lk[LK_SERVO:LK_SERVO + 10] = fw.servo_pwm[4:14]      # (outputs 5-14: the motors' are the core's)
            sc = pk.scratch
            size = fw.fast.log_pack(rows, n, lk, _TEN_HZ_RECORDS, _TEN_HZ_FIELDS, pk.values, pk.out, pk.ends,
                                    sc.f32, sc.b32, sc.f64, sc.b64)
            if size:
                data, ends = pk.out[:size].data, pk.ends       # (a memoryview: no copy)
                self.records_written += int(lk[LK_WRITTEN])
                self._erased = False
            self.records_dropped += int(lk[LK_DROPPED])
        begin = 0
        for r in range(n):
            end = int(ends[r]) if ends is not None else 0
            now = int(rows[r][LR_TIME])
            if now - self._last_flush_us >= FLUSH_US or len(self._buf) + end - begin >= FLUSH_BYTES:
                self._buf += data[begin:end]
                begin = end
                self.flush(fw, now)
        self._buf += data[begin:]

