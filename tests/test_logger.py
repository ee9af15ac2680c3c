"""The onboard DataFlash log (autopilot/logger.py): what a log holds, when it starts and ends, a failing store."""

import pytest
from mavclient import Client
from pymavlink import DFReader

from autopilot.hal import MemoryLogStore
from sitl.app.harness import Harness
from sitl.link.storage import FileLogStore


def fly_and_land(c: Client, climb_s: float = 6.0) -> None:
    fw = c.fw
    c.run(2.0)
    assert fw.set_mode(4) == (True, None)
    assert fw.arm() == (True, None)
    assert fw.takeoff(4.0) == (True, None)
    c.run(climb_s)
    assert fw.set_mode(9) == (True, None)
    for _ in range(30):
        c.run(1.0)
        if not fw.armed:
            break
    assert not fw.armed


def records(tmp_path, data: bytes) -> dict:
    path = tmp_path / "log.BIN"
    path.write_bytes(data)
    r = DFReader.DFReader_binary(str(path))
    out: dict = {}
    while (m := r.recv_msg()) is not None:
        out.setdefault(m.get_type(), []).append(m)
    return out


def test_a_flight_log_opens_in_dfreader_with_arducopter_records(tmp_path):
    store = MemoryLogStore()
    c = Client(Harness(log_store=store))
    fly_and_land(c)
    c.fw.shutdown()
    ((size, _),) = store.logs()
    recs = records(tmp_path, store.read(1, 0, size))
    assert [m.Message for m in recs["MSG"]][:2] == ["ArduCopter V4.5.0 (xquad-sitl)", "Frame: QUAD/X"]
    assert "Arming motors" in [m.Message for m in recs["MSG"]]
    parms = {m.Name: m.Value for m in recs["PARM"]}
    assert parms["ATC_RAT_RLL_P"] == pytest.approx(c.fw.params.spec("ATC_RAT_RLL_P").default) and len(parms) == len(c.fw.params)
    assert [m.Mode for m in recs["MODE"]] == [4, 9]                  # GUIDED when the log began, then LAND
    assert [m.ArmState for m in recs["ARM"]] == [1, 0]
    assert {10, 11, 18} <= {m.Id for m in recs["EV"]}               # armed, disarmed, land complete
    top = max(m.Alt for m in recs["CTUN"])
    assert top == pytest.approx(4.0, abs=0.3)                       # the takeoff to 4 m, in metres
    assert max(m.DAlt for m in recs["CTUN"]) == pytest.approx(4.0, abs=0.05)
    ctun_times = [m.TimeUS for m in recs["CTUN"]]
    assert all(b - a == 100_000 for a, b in zip(ctun_times, ctun_times[1:]))      # 10 Hz, while armed
    assert len(recs["GPS"]) == pytest.approx(len(recs["CTUN"]) / 2, abs=1)       # 5 Hz
    assert all(m.Lat == pytest.approx(-35.363261, abs=1e-4) for m in recs["POS"])
    assert max(m.C1 for m in recs["RCOU"]) > 1100 and min(m.C3 for m in recs["RCIN"]) == 1000


def test_one_log_per_boot_by_default_and_one_per_flight_with_log_file_dsrmrot():
    store = MemoryLogStore()
    c = Client(Harness(log_store=store))
    c.run(1.0)
    assert store.logs() == []                            # LOG_DISARMED 0: nothing before the first arming
    fly_and_land(c, 2.0)
    fly_and_land(c, 2.0)
    assert len(store.logs()) == 1
    c.fw.params.set("LOG_FILE_DSRMROT", 1)
    fly_and_land(c, 2.0)
    fly_and_land(c, 2.0)
    assert len(store.logs()) == 2        # the boot's log (flights 1-3) closed at the third disarm, then flight 4's


def test_log_disarmed_logs_from_boot_and_log_backend_type_0_logs_nothing():
    store = MemoryLogStore()
    h = Harness(log_store=store)
    h.firmware.params.set("LOG_DISARMED", 1)
    h.run_for(2.0)
    h.firmware.logger.flush(h.firmware)
    ((size, _),) = store.logs()
    assert size > 10_000                                   # the periodic records, disarmed
    quiet = MemoryLogStore()
    c = Client(Harness(log_store=quiet))
    c.fw.params.set("LOG_BACKEND_TYPE", 0)
    fly_and_land(c, 2.0)
    assert quiet.logs() == []


def test_bitmask_selects_the_periodic_records(tmp_path):
    store = MemoryLogStore()
    c = Client(Harness(log_store=store))
    c.fw.params.set("LOG_BITMASK", 2 | 16)               # ATT and CTUN only
    fly_and_land(c, 2.0)
    c.fw.shutdown()
    recs = records(tmp_path, store.read(1, 0, store.logs()[0][0]))
    assert "ATT" in recs and "CTUN" in recs
    assert not {"GPS", "IMU", "BAT", "RCIN", "RCOU", "POS"} & set(recs)


class FullDisk(MemoryLogStore):
    def append(self, data, time_utc):
        raise OSError(28, "No space left on device")


def test_a_store_that_fails_stops_logging_with_a_message_and_the_flight_goes_on():
    c = Client(Harness(log_store=FullDisk()))
    fly_and_land(c, 3.0)
    texts = [text for _, _, text in c.fw.events]
    assert texts.count("Logging failed: No space left on device") == 1
    assert c.fw.land_detector.touchdown_us > 0 and c.fw.land_complete


def test_file_log_store_numbers_logs_as_arducopter_sitl_and_keeps_at_most_max(tmp_path):
    store = FileLogStore(tmp_path / "logs", max_logs=3)
    for i in range(5):
        store.start(0)
        store.append(bytes([i]) * (10 + i), 0)
    store.finish()
    names = sorted(p.name for p in (tmp_path / "logs").iterdir())
    assert names == ["00000003.BIN", "00000004.BIN", "00000005.BIN", "LASTLOG.TXT"]
    assert (tmp_path / "logs" / "LASTLOG.TXT").read_text().strip() == "5"
    assert [size for size, _ in store.logs()] == [12, 13, 14]
    assert store.read(1, 0, 100) == bytes([2]) * 12 and store.read(3, 10, 100) == bytes([4]) * 4
    assert store.read(4, 0, 10) == b""
    again = FileLogStore(tmp_path / "logs", max_logs=3)     # a restart goes on numbering
    again.start(0)
    again.finish()
    assert (tmp_path / "logs" / "00000006.BIN").exists()
    again.erase()
    assert list((tmp_path / "logs").iterdir()) == [] and again.logs() == []


def test_mission_commands_are_logged_as_they_start(tmp_path):
    from test_mavlink_missions import C, item, upload
    store = MemoryLogStore()
    c = Client(Harness(log_store=store))
    plan = [item(c, 0, C.MAV_CMD_NAV_WAYPOINT), item(c, 1, C.MAV_CMD_NAV_TAKEOFF, alt=5),
            item(c, 2, C.MAV_CMD_NAV_WAYPOINT, 10, 0, 5), item(c, 3, C.MAV_CMD_NAV_LAND)]
    assert upload(c, plan).type == 0
    c.command_long(C.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.step(1)
    c.command_long(C.MAV_CMD_MISSION_START)
    for _ in range(60):
        c.run(1.0)
        if not c.fw.armed:
            break
    c.fw.shutdown()
    cmds = records(tmp_path, store.read(1, 0, store.logs()[0][0]))["CMD"]
    assert [(m.CNum, m.CId) for m in cmds] == [(1, 22), (2, 16), (3, 21)]
    assert all(m.CTot == 4 for m in cmds) and cmds[1].Alt == pytest.approx(5.0)


def test_a_value_a_field_cannot_hold_drops_that_record_only():
    store = MemoryLogStore()
    c = Client(Harness(log_store=store))
    fly_and_land(c, 1.0)
    lg = c.fw.logger
    lg.start(c.fw) if not lg.open else None
    written = lg.records_written
    lg.record("CMD", c.fw.time_us, 1, 2, 3, 0.0, 0.0, 0.0, 0.0, 2**40, 0, 0.0, 0)    # latitude past int32
    lg.message(c.fw.time_us, "still logging")
    assert lg.records_dropped == 1 and lg.records_written == written + 1


def test_throw_and_follow_write_their_records(tmp_path):
    from test_mode_follow import Lead
    from test_mode_throw import throw
    store = MemoryLogStore()
    c = Client(Harness(log_store=store), mode=None)
    c.fw.params.set("LOG_DISARMED", 1)
    c.run(1.0)
    assert c.fw.set_mode(18) == (True, None) and c.fw.arm() == (True, None)
    c.run(1.0)
    throw(c)
    c.run(8.0)
    c.fw.params.set("FOLL_ENABLE", 1)
    lead = Lead(c)
    lead.fly(1.0)
    c.fw.shutdown()
    recs = records(tmp_path, store.read(1, 0, store.logs()[0][0]))
    assert {m.Stage for m in recs["THRO"]} == {1, 2, 3, 4}                  # detecting .. position hold
    foll = recs["FOLL"]
    assert len(foll) == 10 and foll[-1].VelE == pytest.approx(3.0)
    assert foll[-1].Lat == pytest.approx(-35.363261 + 20.0 / 111319.5, abs=1e-6)


def test_file_log_store_lists_from_its_own_writes_not_a_folder_scan_each_time(tmp_path, monkeypatch):
    store = FileLogStore(tmp_path / "logs")
    store.start(0)
    store.append(b"x" * 10, 0)
    scans = []
    real = FileLogStore._numbers
    monkeypatch.setattr(FileLogStore, "_numbers", lambda self: scans.append(1) or real(self))
    for _ in range(100):                                   # a flood of LOG_REQUEST_LIST / LOG_REQUEST_DATA
        assert [size for size, _ in store.logs()] == [10]
        assert store.read(1, 0, 4) == b"xxxx"
    assert len(scans) == 1
    store.append(b"y" * 5, 0)                              # the open log grows: its listed size follows
    assert [size for size, _ in store.logs()] == [15] and store.read(1, 10, 5) == b"yyyyy"


def test_a_corrupt_lastlog_cannot_make_the_next_log_invisible(tmp_path):
    logs = tmp_path / "logs"
    logs.mkdir()
    (logs / "00000003.BIN").write_bytes(b"old")
    for text in ("4000000000", "-7", "banana"):
        (logs / "LASTLOG.TXT").write_text(text)
        store = FileLogStore(logs)
        store.start(0)
        store.append(b"new", 0)
        store.finish()
        assert store.logs()[-1][0] == 3 and store.read(len(store.logs()), 0, 3) == b"new"
    assert (logs / "00000006.BIN").exists()                # numbered after the files, as if LASTLOG were absent


def test_the_mode_record_gives_arducopters_reason_for_each_change(tmp_path):
    """MODE.Rsn is ArduPilot's ModeReason: 2 for a ground station's DO_SET_MODE, 10 for a fence breach."""
    store = MemoryLogStore()
    c = Client(Harness(log_store=store))
    c.run(2.0)
    assert c.fw.arm() == (True, None) and c.fw.takeoff(4.0) == (True, None)
    c.run(6.0)
    c.command_long(176, 1, 16)                             # POSHOLD, asked by the ground station
    c.run(0.5)
    c.command_long(176, 1, 4)                              # back to GUIDED
    c.run(0.5)
    c.fw.params.set("FENCE_ALT_MAX", 3.0)                  # a ceiling below it: the fence's RTL
    c.fw.params.set("FENCE_ENABLE", 1)
    for _ in range(20):
        c.run(1.0)
        if c.fw.mode.name == "RTL":
            break
    c.fw.shutdown()
    ((size, _),) = store.logs()
    modes = [(m.Mode, m.Rsn) for m in records(tmp_path, store.read(1, 0, size))["MODE"]]
    assert modes[-3:] == [(16, 2), (4, 2), (6, 10)]


def _expected_turn(row: list, lk: list, turn: int) -> bytes:
    """The records of one turn as ArduCopter's ten_hz_logging_loop writes them, worked out here with struct
    from the row (the formulas of Copter's Log_Write_*: an oracle for the flight core's packer)."""
    import math
    import struct

    from autopilot import logger as lg
    from autopilot.core import layout as c
    from autopilot.geo import ned_to_lla

    def deg360(rad):
        return math.degrees(rad) % 360.0

    e = c.LR_EST
    now = int(row[c.LR_TIME])
    roll, pitch, yaw, x, y, z, vx, vy, vz = (row[e], row[e + 1], row[e + 2], row[e + 6], row[e + 7], row[e + 8],
                                             row[e + 9], row[e + 10], row[e + 11])
    thrust = lk[c.LK_THRUST_IN]
    throttle_in = thrust if thrust == thrust else row[c.LR_THROTTLE]
    lat, lon, alt_amsl = ned_to_lla(lk[c.LK_ORIGIN], lk[c.LK_ORIGIN + 1], lk[c.LK_ORIGIN + 2], x, y, z)
    unix = int(lk[c.LK_UNIX_US])
    gps_ms = (unix + now) // 1000 - 315_964_800_000 + 18_000 if unix else now // 1000
    speed = math.hypot(vx, vy)
    cap = lk[c.LK_CAPACITY]
    mah = row[c.LR_BAT + 2]
    remaining = max(0.0, 1.0 - mah / cap) if cap > 0 else 1.0
    lo, hi = lk[c.LK_PWM_MIN], lk[c.LK_PWM_MAX]

    def sat16(v):
        return 0 if v != v else -32768 if v <= -32768 else 32767 if v >= 32767 else int(round(v))

    recs = {
        "ATT": lambda: (now, math.degrees(row[c.LR_LEAN_T]), math.degrees(roll), math.degrees(row[c.LR_LEAN_T + 1]),
                math.degrees(pitch), deg360(row[c.LR_YAW_T]), deg360(yaw), 3),
        "CTUN": lambda: (now, throttle_in, row[c.LR_THROTTLE_OUT] - max(0.0, throttle_in), row[c.LR_THROTTLE_OUT],
                 row[c.LR_HOVER], -row[c.LR_POS_T_D], -z, int(round(-z * 100)), 0.0, 0.0, 0.0,
                 sat16(-row[c.LR_VEL_T_D] * 100), sat16(-vz * 100)),
        "POS": lambda: (now, int(round(lat * 1e7)), int(round(lon * 1e7)), alt_amsl, lk[c.LK_HOME_D] - z, -z),
        "GPS": lambda: (now, 0, 3, gps_ms % 604_800_000, gps_ms // 604_800_000 if unix else 0, 10, 121, int(round(lat * 1e7)),
                int(round(lon * 1e7)), int(round(alt_amsl * 100)), speed,
                deg360(math.atan2(vy, vx)) if speed > 0.2 else 0.0, vz, 0.0, 1),
        "IMU": lambda: (now, 0, row[e + 3], row[e + 4], row[e + 5], row[c.LR_ACCEL_FRD], row[c.LR_ACCEL_FRD + 1],
                row[c.LR_ACCEL_FRD + 2], 0, 0, 25.0, 1, 1, 400, 400),
        "BAT": lambda: (now, 0, row[c.LR_BAT], row[c.LR_BAT], row[c.LR_BAT + 1], mah, row[c.LR_BAT + 3], 0,
                max(0, min(100, int(round(remaining * 100))))),
        "RCIN": lambda: (now, *(int(v) for v in lk[c.LK_RCIN:c.LK_RCIN + 14])),
        "RCOU": lambda: (now, *(int(round(lo + (hi - lo) * row[c.LR_ACT + i])) for i in range(4)),
                 *(int(v) for v in lk[c.LK_SERVO:c.LK_SERVO + 10])),
    }
    out = b""
    for name in ("ATT", "CTUN", "POS", "GPS", "IMU", "BAT", "RCIN", "RCOU"):
        if name == "GPS" and turn % 2:
            continue
        if not int(lk[c.LK_MASK]) & lg._TEN_HZ_MASKS[name]:
            continue
        r = lg._RECORDS[name]
        try:
            out += r.prefix + r.struct.pack(*recs[name]())
        except (struct.error, OverflowError, ValueError):
            pass                                         # (a value its field cannot hold: the record dropped)
    return out


@pytest.mark.parametrize("compiled", [False, True])
def test_the_ten_hz_records_are_packed_as_struct_packs_arducopters_formulas(compiled):
    """The flight core's packer of the 10 Hz records (autopilot.core.logrows.log_pack), plain and compiled,
    against the records worked out with struct: random rows, every bitmask bit, with and without a clock,
    a thrust-only throttle, and rows a field cannot hold (a runaway altitude, NaN) dropping only their record."""
    import random

    import numpy as np

    from autopilot import logger as lg
    from autopilot.core import layout as c
    from autopilot.core.logrows import log_pack
    from sitl.core import flightcore, jit

    pack = log_pack
    if compiled:
        jit.start_compiling(wait=True)
        pack = flightcore.compiled.get("log_pack")
        if pack is None:
            pytest.fail("numba is a dependency: the compiled log_pack must be there")
    rng = random.Random(3)
    pk = lg._Packing()
    dropped_somewhere = False
    for trial in range(40):
        n = rng.randint(1, 6)
        rows = np.zeros((n, c.LOGROW_LEN))
        for r in range(n):
            rows[r] = [rng.uniform(-3.0, 3.0) for _ in range(c.LOGROW_LEN)]
            rows[r, c.LR_TIME] = float(rng.randint(0, 10**10))
            rows[r, c.LR_EST + 6:c.LR_EST + 9] = [rng.uniform(-5e3, 5e3) for _ in range(3)]
            rows[r, c.LR_ACT:c.LR_ACT + 4] = [rng.uniform(0.0, 1.0) for _ in range(4)]
            rows[r, c.LR_BAT:c.LR_BAT + 4] = [rng.uniform(10, 17), rng.uniform(0, 60), rng.uniform(0, 6000), 50.0]
        if trial % 5 == 4:
            rows[0, c.LR_EST + 8] = -3e7 if trial % 2 else float("nan")    # beyond CTUN's BAlt, or NaN
            dropped_somewhere = True
        lk = pk.lk
        lk[:] = 0.0
        lk[c.LK_MASK] = rng.choice([0xFFFF, 0, 1 << 2, rng.randint(0, 0x7FF)])
        lk[c.LK_TICK] = rng.randint(1, 1000)
        lk[c.LK_THRUST_IN] = float("nan") if trial % 3 else rng.uniform(0, 1)
        lk[c.LK_CAPACITY] = rng.choice([0.0, 5000.0])
        lk[c.LK_HOME_D] = rng.uniform(-5, 5)
        lk[c.LK_UNIX_US] = 0.0 if trial % 4 == 1 else float(1_798_000_000_000_000 + rng.randint(0, 10**12))
        lk[c.LK_ORIGIN:c.LK_ORIGIN + 3] = [rng.uniform(-60, 60), rng.uniform(-179, 179), rng.uniform(0, 500)]
        lk[c.LK_PWM_MIN], lk[c.LK_PWM_MAX] = 1000.0, 2000.0
        lk[c.LK_RCIN:c.LK_RCIN + 14] = [rng.randint(0, 2200) for _ in range(14)]
        lk[c.LK_SERVO:c.LK_SERVO + 10] = [rng.randint(0, 2200) for _ in range(10)]
        expected = b"".join(_expected_turn(list(rows[r]), list(lk), int(lk[c.LK_TICK]) + r) for r in range(n))
        sc = pk.scratch
        size = pack(rows if compiled else [list(row) for row in rows], n, lk, lg._TEN_HZ_RECORDS, lg._TEN_HZ_FIELDS,
                    pk.values, pk.out, pk.ends, sc.f32, sc.b32, sc.f64, sc.b64)
        assert bytes(pk.out[:size]) == expected, trial
        assert int(pk.ends[n - 1]) == size
    assert dropped_somewhere
