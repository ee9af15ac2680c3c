"""ArduCopter's land detector (land_detector.cpp), as the flight core watches for it: the period in which the
detector would start counting towards touchdown ends a run of quiet periods (the counting is the firmware's)."""

from __future__ import annotations

from autopilot.core.layout import (
    E_VX,
    E_VY,
    E_VZ,
    G_LAND_DIV,
    G_LAND_WATCH,
    HOVER,
    O_LIMIT_THRUST,
    O_THROTTLE,
    Floats,
)


def land_trigger(f: Floats, g: Floats, tick: int) -> bool:
    """Firmware._task_land_detector would count towards touchdown in loop period ``tick`` (its turn, the
    vehicle flying, thrust low and the vehicle still by the estimate): a quiet run of periods must end
    before it (``G_LAND_WATCH``)."""
    if g[G_LAND_WATCH] == 0.0 or tick % int(g[G_LAND_DIV]) != 0:
        return False
    low_thrust = f[O_LIMIT_THRUST] == -1.0 or f[O_THROTTLE] < 0.25 * f[HOVER]
    return low_thrust and abs(f[E_VZ]) < 0.5 and abs(f[E_VX]) < 1.0 and abs(f[E_VY]) < 1.0


#: the functions of this module compiled into the flight core
COMPILED = (land_trigger,)
