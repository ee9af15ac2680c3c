"""PID building block, in the manner of ArduPilot's AC_PID.

``output = FF * target + P * e + I + D * d`` with ``e = target - measurement``
and ``d`` the low-pass filtered derivative of ``-measurement`` (derivative on
measurement: a step in the target does not kick the output).

Anti-windup: the integrator is only allowed to shrink while the output is
saturated, either by this PID's own output limits or because a downstream
stage (mixer, tilt limit) reports saturation through ``limit``.  Non-finite
inputs or a non-positive ``dt`` are ignored: the last good output is held and
the state is not touched.
"""

from __future__ import annotations

import math

_INF = math.inf


def lowpass_alpha(cutoff_hz: float, dt: float) -> float:
    """Smoothing factor of a first-order low-pass at ``cutoff_hz`` sampled every ``dt`` s (1 = no filter)."""
    if cutoff_hz <= 0.0:
        return 1.0
    rc = 1.0 / (2.0 * math.pi * cutoff_hz)
    return dt / (dt + rc)


class PID:
    """One PID loop; gains may be changed between calls with :meth:`set_gains`."""

    __slots__ = ("kp", "ki", "kd", "ff", "imax", "d_cutoff_hz", "out_min", "out_max",
                 "integrator", "derivative", "output", "_last_measurement", "saturated")

    def __init__(self, kp: float = 0.0, ki: float = 0.0, kd: float = 0.0, ff: float = 0.0,
                 imax: float = _INF, d_cutoff_hz: float = 0.0,
                 out_min: float = -_INF, out_max: float = _INF):
        self.set_gains(kp, ki, kd, ff, imax, d_cutoff_hz)
        self.set_output_limits(out_min, out_max)
        self.integrator = 0.0
        self.derivative = 0.0
        self.output = 0.0
        self.saturated = False
        self._last_measurement: float | None = None

    def set_gains(self, kp: float, ki: float, kd: float = 0.0, ff: float = 0.0,
                  imax: float = _INF, d_cutoff_hz: float = 0.0) -> None:
        for name, value in (("kp", kp), ("ki", ki), ("kd", kd), ("ff", ff)):
            if not math.isfinite(value):
                raise ValueError(f"PID gain {name} must be finite, got {value!r}")
        if not imax >= 0.0:
            raise ValueError(f"PID imax must be >= 0, got {imax!r}")
        if not (d_cutoff_hz >= 0.0 and math.isfinite(d_cutoff_hz)):
            raise ValueError(f"PID derivative cut-off must be finite and >= 0, got {d_cutoff_hz!r}")
        self.kp, self.ki, self.kd, self.ff = kp, ki, kd, ff
        self.imax = imax
        self.d_cutoff_hz = d_cutoff_hz

    def set_output_limits(self, out_min: float, out_max: float) -> None:
        if not out_min <= out_max:
            raise ValueError(f"PID output limits need min <= max, got {out_min!r} > {out_max!r}")
        self.out_min, self.out_max = out_min, out_max

    def reset(self, integrator: float = 0.0) -> None:
        """Forget the past (on arming, mode change); optionally preload the integrator."""
        self.integrator = max(-self.imax, min(self.imax, integrator))
        self.derivative = 0.0
        self.output = 0.0
        self.saturated = False
        self._last_measurement = None

    def update(self, target: float, measurement: float, dt: float, limit: bool = False) -> float:
        """Advance the loop by ``dt`` seconds and return the new output.

        ``limit`` tells the PID that what it drives is saturated in the
        direction it is pushing: the integrator then only shrinks.
        """
        if not (dt > 0.0 and math.isfinite(dt) and math.isfinite(target) and math.isfinite(measurement)):
            return self.output
        error = target - measurement
        last = self._last_measurement
        if last is not None and self.kd != 0.0:
            raw = (last - measurement) / dt
            self.derivative += lowpass_alpha(self.d_cutoff_hz, dt) * (raw - self.derivative)
        self._last_measurement = measurement

        base = self.ff * target + self.kp * error + self.kd * self.derivative
        step = self.ki * error * dt
        unclamped = base + self.integrator + step
        if unclamped > self.out_max:
            blocked = step > 0.0                       # own output saturated high
        elif unclamped < self.out_min:
            blocked = step < 0.0                       # own output saturated low
        else:
            blocked = False
        if limit and step * self.integrator >= 0.0:
            blocked = True                             # downstream saturated: |I| may only shrink
        if not blocked:
            i = self.integrator + step
            imax = self.imax
            self.integrator = imax if i > imax else -imax if i < -imax else i
        out = base + self.integrator
        if out > self.out_max:
            out, self.saturated = self.out_max, True
        elif out < self.out_min:
            out, self.saturated = self.out_min, True
        else:
            self.saturated = False
        self.output = out
        return out
