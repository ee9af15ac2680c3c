"""The 10 Hz log records' values, as the flight core records them: at each turn of the firmware's logger task
in a quiet loop period, a row (:data:`autopilot.core.layout.LOGROW`) of what ArduCopter's ten_hz_logging_loop
writes -- the estimate, the targets, the throttles, the outputs, the battery -- which the logger formats into
its records at the end of the run (:meth:`autopilot.logger.Logger.catch_up`), as it formats a row it takes
itself (the same bytes, the same order: every record the firmware writes comes after the rows of the periods
before it)."""

from __future__ import annotations

import math
from typing import Any

from autopilot.core.checks import remaining_fraction
from autopilot.core.layout import (
    CK0,
    CK_BAT_V,
    E_FX,
    E_ROLL,
    G_LOG_DIV,
    G_LOG_WATCH,
    G_POS_T,
    G_YAW_T,
    H_PITCH_T,
    H_ROLL_T,
    HOVER,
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
    LR_ACCEL_FRD,
    LR_ACT,
    LR_BAT,
    LR_EST,
    LR_HOVER,
    LR_LEAN_T,
    LR_POS_T_D,
    LR_THROTTLE,
    LR_THROTTLE_OUT,
    LR_TIME,
    LR_VEL_T_D,
    LR_YAW_T,
    LRC_FIELD0,
    LRC_FIELDS,
    LRC_MASK,
    LRC_SIZE,
    LRC_TYPE,
    O_ACT,
    O_THROTTLE,
    V_THROTTLE,
    V_VEL_T,
    Floats,
)
from autopilot.core.motors import motor_pwm
from autopilot.fields import pack_values, saturate, values_fit
from autopilot.geo import ned_to_lla


def log_row(f: Floats, g: Floats, row: Floats, time_us: float) -> None:
    """The log records' values now (the loop period starting at ``time_us``) into ``row``; the targets the
    flight core flies (``g``'s)."""
    row[LR_TIME] = time_us
    for i in range(15):
        row[LR_EST + i] = f[E_ROLL + i]
    for i in range(3):
        row[LR_ACCEL_FRD + i] = f[E_FX + i]
    row[LR_LEAN_T], row[LR_LEAN_T + 1] = f[H_ROLL_T], f[H_PITCH_T]
    for i in range(4):
        row[LR_ACT + i] = f[O_ACT + i]
        row[LR_BAT + i] = f[CK0 + CK_BAT_V + i]
    row[LR_THROTTLE_OUT], row[LR_THROTTLE], row[LR_HOVER], row[LR_VEL_T_D] = (f[O_THROTTLE], f[V_THROTTLE], f[HOVER],
                                                                            f[V_VEL_T])
    row[LR_POS_T_D], row[LR_YAW_T] = g[G_POS_T + 2], g[G_YAW_T]


def log_full(f: Floats, g: Floats, tick: int) -> bool:
    """Loop period number ``tick`` is a turn of the logger the flight core records (``G_LOG_WATCH``) with
    no row left: the firmware's (the rows are formatted after every run, so only a run of more than
    :data:`autopilot.core.layout.LOG_ROWS` turns stops here -- and loses no record)."""
    return g[G_LOG_WATCH] != 0.0 and tick % int(g[G_LOG_DIV]) == 0 and f[LOG_N] >= LOG_ROWS


def log_turn(f: Floats, g: Floats, rows: Any, tick: int, time_us: float) -> None:
    """Loop period number ``tick`` (starting at ``time_us``), after the mode's path: at the logger's turns
    while the flight core records them (``G_LOG_WATCH``), the next row of ``rows`` (one is left:
    :func:`log_full` stopped the run before the period otherwise)."""
    if g[G_LOG_WATCH] == 0.0 or tick % int(g[G_LOG_DIV]) != 0:
        return
    n = int(f[LOG_N])
    log_row(f, g, rows[n], time_us)
    f[LOG_N] = n + 1


# --- the records of a turn, packed ----------------------------------------------------------------------------
#: the 10 Hz records a turn writes, in order (Copter::ten_hz_logging_loop's, with GPS every other turn: SITL's
#: GPS runs at 5 Hz); the logger's table of them (``records``: a row of LOGREC each, in this order) says each
#: one's type, fields, LOG_BITMASK bit and size
TEN_HZ = ("ATT", "CTUN", "POS", "GPS", "IMU", "BAT", "RCIN", "RCOU")
R_ATT, R_CTUN, R_POS, R_GPS, R_IMU, R_BAT, R_RCIN, R_RCOU = range(len(TEN_HZ))
HEAD0, HEAD1 = 0xA3, 0x95                 # a DataFlash record's two head bytes (then its type)
GPS_EPOCH_UNIX_S = 315_964_800            # 1980-01-06
GPS_LEAP_S = 18                           # GPS - UTC since 2017
WEEK_MS = 604_800_000


def deg360(rad: float) -> float:
    """A heading [rad] in degrees 0..360."""
    return math.degrees(rad) % 360.0


def whole(x: float) -> float:
    """``x`` rounded to a whole number (half to even, as Python's ``round``); NaN and infinities stay (and
    make the record a misfit, dropped)."""
    if x != x or x == math.inf or x == -math.inf:
        return x
    return float(round(x))


def record_values(k: int, row: Any, lk: Any, turn: int, v: Any) -> int:
    """The values of record ``k`` (:data:`TEN_HZ`) of the turn ``turn`` whose row is ``row``, into ``v``;
    returns how many (0: not this turn -- GPS on odd turns)."""
    now = row[LR_TIME]
    e = LR_EST
    z, vz = row[e + 8], row[e + 11]
    v[0] = now
    if k == R_ATT:
        v[1], v[2] = math.degrees(row[LR_LEAN_T]), math.degrees(row[e])
        v[3], v[4] = math.degrees(row[LR_LEAN_T + 1]), math.degrees(row[e + 1])
        v[5], v[6], v[7] = deg360(row[LR_YAW_T]), deg360(row[e + 2]), 3.0
        return 8
    if k == R_CTUN:
        throttle_in = lk[LK_THRUST_IN] if lk[LK_THRUST_IN] == lk[LK_THRUST_IN] else row[LR_THROTTLE]
        out = row[LR_THROTTLE_OUT]
        v[1], v[2], v[3], v[4] = throttle_in, out - (throttle_in if throttle_in > 0.0 else 0.0), out, row[LR_HOVER]
        v[5], v[6], v[7] = -row[LR_POS_T_D], -z, whole(-z * 100.0)
        v[8] = v[9] = v[10] = 0.0
        v[11], v[12] = saturate(-row[LR_VEL_T_D] * 100.0, 16, True), saturate(-vz * 100.0, 16, True)
        return 13
    if k == R_IMU:
        v[1], v[2], v[3], v[4] = 0.0, row[e + 3], row[e + 4], row[e + 5]
        v[5], v[6], v[7] = row[LR_ACCEL_FRD], row[LR_ACCEL_FRD + 1], row[LR_ACCEL_FRD + 2]
        v[8], v[9], v[10], v[11], v[12], v[13], v[14] = 0.0, 0.0, 25.0, 1.0, 1.0, 400.0, 400.0
        return 15
    if k == R_BAT:
        voltage, mah = row[LR_BAT], row[LR_BAT + 2]
        pct = whole(remaining_fraction(mah, lk[LK_CAPACITY]) * 100.0)
        v[1], v[2], v[3], v[4], v[5], v[6], v[7] = 0.0, voltage, voltage, row[LR_BAT + 1], mah, row[LR_BAT + 3], 0.0
        v[8] = 0.0 if not pct > 0.0 else 100.0 if pct > 100.0 else pct
        return 9
    if k == R_RCIN:
        for i in range(14):
            v[1 + i] = lk[LK_RCIN + i]
        return 15
    if k == R_RCOU:
        lo, hi = lk[LK_PWM_MIN], lk[LK_PWM_MAX]
        for i in range(4):
            v[1 + i] = whole(motor_pwm(lo, hi, row[LR_ACT + i]))
        for i in range(10):
            v[5 + i] = lk[LK_SERVO + i]
        return 15
    if k == R_GPS and turn % 2 != 0:
        return 0
    lat, lon, alt = ned_to_lla(lk[LK_ORIGIN], lk[LK_ORIGIN + 1], lk[LK_ORIGIN + 2], row[e + 6], row[e + 7], z)
    if k == R_POS:
        v[1], v[2], v[3], v[4], v[5] = whole(lat * 1e7), whole(lon * 1e7), alt, lk[LK_HOME_D] - z, -z
        return 6
    vx, vy = row[e + 9], row[e + 10]
    speed = math.hypot(vx, vy)
    ms = int(now) // 1000
    if lk[LK_UNIX_US] != 0.0:
        gps_ms = (int(lk[LK_UNIX_US]) + int(now)) // 1000 - GPS_EPOCH_UNIX_S * 1000 + GPS_LEAP_S * 1000
        week_ms, week = gps_ms % WEEK_MS, gps_ms // WEEK_MS
    else:
        week_ms, week = ms % WEEK_MS, 0
    v[1], v[2], v[3], v[4], v[5], v[6] = 0.0, 3.0, float(week_ms), float(week), 10.0, 121.0
    v[7], v[8], v[9] = whole(lat * 1e7), whole(lon * 1e7), whole(alt * 100.0)
    v[10], v[11] = speed, deg360(math.atan2(vy, vx)) if speed > 0.2 else 0.0
    v[12], v[13], v[14] = vz, 0.0, 1.0
    return 15


def log_pack(rows: Any, n: int, lk: Any, records: Any, fields: Any, v: Any, out: Any, ends: Any, scratch32: Any,
             bytes32: Any, scratch64: Any, bytes64: Any) -> int:
    """The 10 Hz records of the turns of ``rows[0 .. n-1]`` (the first the turn ``lk[LK_TICK]``), those
    LOG_BITMASK (``lk[LK_MASK]``) asks for, packed into ``out`` in order: where each turn's end in ``ends``;
    returns the bytes packed.  A record whose values its fields cannot hold (a runaway vehicle) is dropped
    alone (counted in ``lk[LK_DROPPED]``, the others in ``lk[LK_WRITTEN]``)."""
    mask = int(lk[LK_MASK])
    pos = 0
    written = 0
    dropped = 0
    for r in range(n):
        row = rows[r]
        turn = int(lk[LK_TICK]) + r
        for k in range(len(TEN_HZ)):
            if mask & int(records[k, LRC_MASK]) == 0:
                continue
            count = record_values(k, row, lk, turn, v)
            if count == 0:
                continue
            first, nfields = int(records[k, LRC_FIELD0]), int(records[k, LRC_FIELDS])
            if not values_fit(fields, first, nfields, v):
                dropped += 1
                continue
            out[pos], out[pos + 1], out[pos + 2] = HEAD0, HEAD1, int(records[k, LRC_TYPE])
            pack_values(out, pos + 3, fields, first, nfields, v, scratch32, bytes32, scratch64, bytes64)
            pos += 3 + int(records[k, LRC_SIZE])
            written += 1
        ends[r] = pos
    lk[LK_WRITTEN], lk[LK_DROPPED] = float(written), float(dropped)
    return pos


#: the functions of this module compiled into the flight core, callees first
COMPILED = (log_row, log_full, log_turn, deg360, whole, record_values, log_pack)
