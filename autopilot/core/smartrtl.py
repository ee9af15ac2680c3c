"""AP_SmartRTL's breadcrumbs, as the flight core watches for them: the period in which SmartRTL would record
one ends a run of quiet periods (the recording is the firmware's)."""

from __future__ import annotations

from autopilot.core.layout import (
    E_X,
    E_Y,
    E_Z,
    G_SRTL_ACCURACY,
    G_SRTL_DIV,
    G_SRTL_LAST,
    G_SRTL_WATCH,
    Floats,
)


def breadcrumb_trigger(f: Floats, g: Floats, tick: int) -> bool:
    """Firmware._task_smart_rtl would record a breadcrumb in loop period ``tick`` (its turn, the estimated
    position farther than SRTL_ACCURACY from the last one -- judged a hair early, so that rounding can only
    stop a run sooner): a quiet run of periods must end before it (``G_SRTL_WATCH``)."""
    if g[G_SRTL_WATCH] == 0.0 or tick % int(g[G_SRTL_DIV]) != 0:
        return False
    dx = f[E_X] - g[G_SRTL_LAST]
    dy = f[E_Y] - g[G_SRTL_LAST + 1]
    dz = f[E_Z] - g[G_SRTL_LAST + 2]
    accuracy = g[G_SRTL_ACCURACY]
    return dx * dx + dy * dy + dz * dz > accuracy * accuracy * (1.0 - 1e-9)


#: the functions of this module compiled into the flight core
COMPILED = (breadcrumb_trigger,)
