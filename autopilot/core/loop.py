"""The firmware's 400 Hz fast loop over the flight core's arrays: a quiet loop period's work after the estimate
-- the mode's path at its turns, then the position, altitude, attitude and rate tasks at theirs -- and
:class:`FastLoop`, the arrays the firmware owns and the functions that advance them (plain Python, or compiled
by the flight core: the same numbers)."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from autopilot.core.attitude import COMPILED as ATTITUDE_COMPILED
from autopilot.core.attitude import attitude, rate
from autopilot.core.autoyaw import COMPILED as AUTOYAW_COMPILED
from autopilot.core.checks import COMPILED as CHECKS_COMPILED
from autopilot.core.checks import auto_disarm, battery_monitor, crash_check
from autopilot.core.control_math import limit, slew, sqrt_controller, wrap_pi
from autopilot.core.land_detector import COMPILED as LAND_DETECTOR_COMPILED
from autopilot.core.layout import (
    E_CP,
    E_CR,
    E_CY,
    E_FX,
    F_LEN,
    G_ACTIVE,
    G_ATT_DIV,
    G_DT,
    G_DT_ATT,
    G_DT_XY,
    G_DT_Z,
    G_LEN,
    G_XY_DIV,
    G_Z_DIV,
    GRAVITY,
    LOG_ROWS,
    LOGROW_LEN,
    Floats,
)
from autopilot.core.logrows import COMPILED as LOGROWS_COMPILED
from autopilot.core.logrows import log_pack
from autopilot.core.motors import COMPILED as MOTORS_COMPILED
from autopilot.core.navfilter import COMPILED as NAVFILTER_COMPILED
from autopilot.core.navfilter import estimate
from autopilot.core.pid import lowpass_alpha, pid_reset, pid_update
from autopilot.core.poscontrol import COMPILED as POSCONTROL_COMPILED
from autopilot.core.poscontrol import altitude, position_xy
from autopilot.core.smartrtl import COMPILED as SMARTRTL_COMPILED
from autopilot.core.wpnav import COMPILED as WPNAV_COMPILED
from autopilot.core.wpnav import mode_path
from autopilot.hal import READINGS_LEN


def core_tasks(f: Floats, g: Floats, tick: int) -> None:
    """The position_xy, altitude and attitude tasks (when loop period number ``tick`` is their turn) and the
    rate task, when the cascade flies the vehicle (``G_ACTIVE``; else the mixer output stays what the
    firmware set)."""
    if g[G_ACTIVE] != 0.0:
        if tick % int(g[G_XY_DIV]) == 0:
            position_xy(f, g, g[G_DT_XY])
        if tick % int(g[G_Z_DIV]) == 0:
            altitude(f, g, g[G_DT_Z])
        if tick % int(g[G_ATT_DIV]) == 0:
            attitude(f, g, g[G_DT_ATT])
        rate(f, g, g[G_DT])


def fast_tick(f: Floats, g: Floats, rd: Floats, tick: int) -> bool:
    """Loop period number ``tick`` of the firmware, a quiet one: the estimate, then :func:`tick_controls`.
    False, nothing changed, if the readings are not finite."""
    if not estimate(f, g, rd):
        return False
    tick_controls(f, g, tick)
    return True


def tick_controls(f: Floats, g: Floats, tick: int) -> None:
    """A quiet loop period's work after the estimate: the mode's path (:func:`mode_path`), then
    :func:`core_tasks`."""
    mode_path(f, g, tick)
    core_tasks(f, g, tick)

#: the flight core's functions in the order numba compiles them, callees before callers
COMPILED = (wrap_pi, limit, slew, sqrt_controller, lowpass_alpha, pid_update, pid_reset, *NAVFILTER_COMPILED,
            *MOTORS_COMPILED, *ATTITUDE_COMPILED, *POSCONTROL_COMPILED, *AUTOYAW_COMPILED, *WPNAV_COMPILED, *LAND_DETECTOR_COMPILED,
            *SMARTRTL_COMPILED, *CHECKS_COMPILED, *LOGROWS_COMPILED, core_tasks, tick_controls, fast_tick)

#: what the firmware's tasks call of the flight core (FastLoop attributes: plain, or compiled)
FAST_FUNCTIONS = ("estimate", "position_xy", "altitude", "attitude", "rate", "crash_check", "battery_monitor",
                  "auto_disarm", "log_pack")


class FastLoop:
    """The arrays of the 400 Hz path -- the firmware owns its estimate, attitude, rate and mixer state here
    (:data:`F_LEN` values ``f``) with their configuration (:data:`G_LEN` values ``g``) -- and the functions
    that advance them: this module's, plain Python over lists, until :meth:`use_compiled` hands over their
    compiled versions and numpy arrays with the same values (the same numbers either way)."""

    def __init__(self) -> None:
        f = [0.0] * F_LEN
        f[E_CR] = f[E_CP] = f[E_CY] = 1.0
        f[E_FX + 2] = -GRAVITY
        self.f = f
        self.g = [0.0] * G_LEN
        self.log_rows: Any = [[0.0] * LOGROW_LEN for _ in range(LOG_ROWS)]   # (autopilot.core.logrows)
        self.estimate, self.position_xy, self.altitude = estimate, position_xy, altitude
        self.attitude, self.rate = attitude, rate
        self.crash_check, self.battery_monitor, self.auto_disarm = crash_check, battery_monitor, auto_disarm
        self.log_pack = log_pack
        self.compiled = False
        self._readings = None

    def use_compiled(self, functions: dict[str, Any], array: Callable[[list[Any]], Any]) -> None:
        """Run on ``functions`` (name -> compiled function of this module) over ``array(values)`` arrays."""
        self.f = array(self.values(0, F_LEN))
        self.g = array(list(self.g) if not isinstance(self.g, list) else self.g)
        self._readings = array([0.0] * READINGS_LEN)
        self.log_rows = array([list(row) for row in self.log_rows])
        for name in FAST_FUNCTIONS:
            setattr(self, name, functions[name])
        self.compiled = True

    def values(self, lo: int, hi: int) -> list[float]:
        """``f[lo:hi]`` as a list of Python floats."""
        part = self.f[lo:hi]
        if isinstance(part, list):
            return part
        floats: list[float] = part.tolist()      # (numpy's own conversion: one list, no copy of it)
        return floats

    def settings(self, lo: int, hi: int) -> tuple[float, ...]:
        """``g[lo:hi]`` as a tuple of Python floats."""
        part = self.g[lo:hi]
        return tuple(part if isinstance(part, list) else part.tolist())

    def readings(self, values: list[float]) -> Floats:
        """Flat readings (:data:`autopilot.hal.READINGS_LEN` values) in the form the functions take."""
        rd = self._readings
        if rd is None:
            return values
        rd[:] = values
        return rd

    def set(self, offset: int, values: Sequence[float]) -> None:
        """Write consecutive values of ``f`` from ``offset``."""
        self.f[offset:offset + len(values)] = values

    def configure(self, offset: int, values: Sequence[float]) -> None:
        """Write consecutive values of ``g`` from ``offset``."""
        self.g[offset:offset + len(values)] = values
