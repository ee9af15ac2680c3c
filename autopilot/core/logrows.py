"""The 10 Hz log records' values, as the flight core records them: at each turn of the firmware's logger task
in a quiet loop period, a row (:data:`autopilot.core.layout.LOGROW`) of what ArduCopter's ten_hz_logging_loop
writes -- the estimate, the targets, the throttles, the outputs, the battery -- which the logger formats into
its records at the end of the run (:meth:`autopilot.logger.Logger.catch_up`), as it formats a row it takes
itself (the same bytes, the same order: every record the firmware writes comes after the rows of the periods
before it)."""

from __future__ import annotations

from typing import Any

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
    O_ACT,
    O_THROTTLE,
    V_THROTTLE,
    V_VEL_T,
    Floats,
)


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


#: the functions of this module compiled into the flight core, callees first
COMPILED = (log_row, log_full, log_turn)
