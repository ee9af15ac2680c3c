"""AC_PID over the flight core's arrays: a PID's state is a :data:`~autopilot.core.layout.PID` block of ``f``,
its gains a :data:`~autopilot.core.layout.GAINS` block of ``g``."""

from __future__ import annotations

import math

from autopilot.core.layout import (
    GP_FF,
    GP_FLTD,
    GP_IMAX,
    GP_KD,
    GP_KI,
    GP_KP,
    GP_MAX,
    GP_MIN,
    P_D,
    P_HAS_LAST,
    P_I,
    P_LAST,
    P_OUT,
    P_SAT,
    PID_SIZE,
    Floats,
)


def lowpass_alpha(cutoff_hz: float, dt: float) -> float:
    """Smoothing factor of a first-order low-pass at ``cutoff_hz`` sampled every ``dt`` s (1 = no filter)."""
    if cutoff_hz <= 0.0:
        return 1.0
    rc = 1.0 / (2.0 * math.pi * cutoff_hz)
    return dt / (dt + rc)


def pid_update(f: Floats, b: int, g: Floats, gb: int, target: float, measurement: float, dt: float, limit: float,
               on_error: bool) -> float:
    """PID.update of the PID whose state starts at ``f[b]`` and gains at ``g[gb]``; ``on_error``: the
    derivative of the error (AC_PID's, the rate loops'), else of the measurement alone."""
    if not (dt > 0.0 and math.isfinite(dt) and math.isfinite(target) and math.isfinite(measurement)):
        return f[b + P_OUT]
    error = target - measurement
    kd = g[gb + GP_KD]
    signal = error if on_error else -measurement
    if f[b + P_HAS_LAST] != 0.0 and kd != 0.0:
        raw = (signal - f[b + P_LAST]) / dt
        f[b + P_D] += lowpass_alpha(g[gb + GP_FLTD], dt) * (raw - f[b + P_D])
    f[b + P_LAST] = signal
    f[b + P_HAS_LAST] = 1.0
    base = g[gb + GP_FF] * target + g[gb + GP_KP] * error + kd * f[b + P_D]
    step = g[gb + GP_KI] * error * dt
    integrator = f[b + P_I]
    unclamped = base + integrator + step
    out_min, out_max = g[gb + GP_MIN], g[gb + GP_MAX]
    if unclamped > out_max:
        blocked = step > 0.0
    elif unclamped < out_min:
        blocked = step < 0.0
    else:
        blocked = False
    if limit and step * integrator >= 0.0:
        blocked = True
    if not blocked:
        i = integrator + step
        imax = g[gb + GP_IMAX]
        integrator = imax if i > imax else -imax if i < -imax else i
        f[b + P_I] = integrator
    out = base + integrator
    if out > out_max:
        out = out_max
        f[b + P_SAT] = 1.0
    elif out < out_min:
        out = out_min
        f[b + P_SAT] = 1.0
    else:
        f[b + P_SAT] = 0.0
    f[b + P_OUT] = out
    return out


def pid_reset(f: Floats, b: int) -> None:
    """PID.reset() of the PID whose state starts at ``f[b]`` (the integrator preloaded with 0)."""
    for i in range(PID_SIZE):
        f[b + i] = 0.0
