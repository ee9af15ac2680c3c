"""AP_Math's control helpers (control.cpp) the loops share: limits, slews, the square-root controller."""

from __future__ import annotations

import math

from autopilot.hal import wrap_pi as wrap_pi  # (the one angle wrap, for the core's users too)


def limit(value: float, bound: float) -> float:
    """max(-bound, min(bound, value)); no bound when it is <= 0."""
    if bound <= 0.0:
        return value
    v = value if value < bound else bound
    return v if v > -bound else -bound


def slew(wanted: float, previous: float, step: float) -> float:
    """``wanted``, moved at most ``step`` from ``previous`` (no limit when step <= 0)."""
    if step <= 0.0:
        return wanted
    lo, hi = previous - step, previous + step
    return lo if wanted < lo else hi if wanted > hi else wanted


def sqrt_controller(error: float, p: float, accel_max: float) -> float:
    """ArduPilot's sqrt_controller: a P controller whose output is limited so that the implied deceleration
    never exceeds ``accel_max`` (linear for small errors)."""
    if accel_max <= 0.0 or p <= 0.0:
        return p * error
    linear = accel_max / (p * p)
    e = abs(error)
    if e <= linear:
        out = p * e
    else:
        out = math.sqrt(2.0 * accel_max * (e - linear / 2.0))
    return math.copysign(out, error)
