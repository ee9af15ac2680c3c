"""PID building block, in the manner of ArduPilot's AC_PID.

``output = FF * target + P * e + I + D * d`` with ``e = target - measurement``
and ``d`` the low-pass filtered derivative of ``-measurement`` (derivative on
measurement: a step in the target does not kick the output) -- or, in the flight core's rate loops, of
``e`` itself, as ArduPilot's AC_PID (:func:`autopilot.core.pid_update`'s ``on_error``).

Anti-windup: the integrator is only allowed to shrink while the output is
saturated, either by this PID's own output limits or because a downstream
stage (mixer, tilt limit) reports saturation through ``limit``.  Non-finite
inputs or a non-positive ``dt`` are ignored: the last good output is held and
the state is not touched.
"""

from __future__ import annotations

import math

from autopilot import core
from autopilot.core import lowpass_alpha

__all__ = ["PID", "check_gains", "lowpass_alpha"]

_INF = math.inf


def check_gains(kp: float, ki: float, kd: float, ff: float, imax: float, d_cutoff_hz: float) -> None:
    """ValueError unless the gains are finite, the integrator limit >= 0 and the cut-off finite and >= 0."""
    for name, value in (("kp", kp), ("ki", ki), ("kd", kd), ("ff", ff)):
        if not math.isfinite(value):
            raise ValueError(f"PID gain {name} must be finite, got {value!r}")
    if not imax >= 0.0:
        raise ValueError(f"PID imax must be >= 0, got {imax!r}")
    if not (d_cutoff_hz >= 0.0 and math.isfinite(d_cutoff_hz)):
        raise ValueError(f"PID derivative cut-off must be finite and >= 0, got {d_cutoff_hz!r}")


class PID:
    """One PID loop; gains may be changed between calls with :meth:`set_gains`.  The arithmetic is
    :func:`autopilot.core.pid_update`'s (the rate loops' in the flight core), over this PID's own state."""

    __slots__ = ("_s", "_g")

    def __init__(self, kp: float = 0.0, ki: float = 0.0, kd: float = 0.0, ff: float = 0.0,
                 imax: float = _INF, d_cutoff_hz: float = 0.0,
                 out_min: float = -_INF, out_max: float = _INF):
        self._s = [0.0] * core.PID_SIZE            # integrator, derivative, output, last, has-last, saturated
        self._g = [0.0] * core.G_PID_SIZE          # kp, ki, kd, ff, imax, cut-off, out_min, out_max
        self.set_gains(kp, ki, kd, ff, imax, d_cutoff_hz)
        self.set_output_limits(out_min, out_max)

    def set_gains(self, kp: float, ki: float, kd: float = 0.0, ff: float = 0.0,
                  imax: float = _INF, d_cutoff_hz: float = 0.0) -> None:
        check_gains(kp, ki, kd, ff, imax, d_cutoff_hz)
        g = self._g
        g[core.GP_KP], g[core.GP_KI], g[core.GP_KD], g[core.GP_FF] = kp, ki, kd, ff
        g[core.GP_IMAX], g[core.GP_FLTD] = imax, d_cutoff_hz

    def set_output_limits(self, out_min: float, out_max: float) -> None:
        if not out_min <= out_max:
            raise ValueError(f"PID output limits need min <= max, got {out_min!r} > {out_max!r}")
        g = self._g
        g[core.GP_MIN] = out_min
        g[core.GP_MAX] = out_max

    kp = property(lambda self: self._g[core.GP_KP])
    ki = property(lambda self: self._g[core.GP_KI])
    kd = property(lambda self: self._g[core.GP_KD])
    ff = property(lambda self: self._g[core.GP_FF])
    imax = property(lambda self: self._g[core.GP_IMAX])
    d_cutoff_hz = property(lambda self: self._g[core.GP_FLTD])
    out_min = property(lambda self: self._g[core.GP_MIN])
    out_max = property(lambda self: self._g[core.GP_MAX])
    integrator = property(lambda self: self._s[core.P_I])
    derivative = property(lambda self: self._s[core.P_D])
    output = property(lambda self: self._s[core.P_OUT])
    saturated = property(lambda self: self._s[core.P_SAT] != 0.0)

    def reset(self, integrator: float = 0.0) -> None:
        """Forget the past (on arming, mode change); optionally preload the integrator."""
        imax = self._g[core.GP_IMAX]
        state = [0.0] * core.PID_SIZE
        state[core.P_I] = max(-imax, min(imax, integrator))
        self._s[:] = state

    def update(self, target: float, measurement: float, dt: float, limit: bool = False) -> float:
        """Advance the loop by ``dt`` seconds and return the new output.

        ``limit`` tells the PID that what it drives is saturated in the
        direction it is pushing: the integrator then only shrinks.
        """
        return float(core.pid_update(self._s, 0, self._g, 0, target, measurement, dt, limit, False))
