"""Attitude and heading control: angle P -> body-rate PID -> angular acceleration.

The paper's attitude controller (section VI-C) maps roll/pitch error to U2, U3
and its heading controller (VI-B) yaw error to U4.  As a real autopilot does
it, each is split into an angle loop (P on the angle error, limited rate
target) and a faster body-rate PID loop (ArduCopter's ATC_ANG_* / ATC_RAT_*).
The rate loops output ArduCopter's normalised roll, pitch and yaw commands
(-1..1), which the motors mix (:class:`autopilot.mixer.Motors`).

The loops' arithmetic is :func:`autopilot.core.attitude` and :func:`autopilot.core.rate` (they run
compiled in the flight core); their state and gains live in the firmware's :class:`autopilot.core.FastLoop`.
This class configures them from the parameters, resets them and shows their state.
"""

from __future__ import annotations

import math

from autopilot import core
from autopilot.core import wrap_pi
from autopilot.params import ParamSource
from autopilot.pid import check_gains

__all__ = ["AttitudeController", "wrap_pi"]

_DEG = math.pi / 180.0
_AXES = ("RLL", "PIT", "YAW")


class AttitudeController:
    def __init__(self, fast: core.FastLoop) -> None:
        self.fast = fast

    def configure(self, params: ParamSource) -> None:
        fast = self.fast
        for axis, block in zip(_AXES, (core.G_PID_ROLL, core.G_PID_PITCH, core.G_PID_YAW)):
            g = f"ATC_RAT_{axis}_"
            kp, ki, kd, ff, imax, fltd = (params[g + "P"], params[g + "I"], params[g + "D"], params[g + "FF"],
                                          params[g + "IMAX"], params[g + "FLTD"])
            check_gains(kp, ki, kd, ff, imax, fltd)
            fast.configure(block, core.gain_set(kp, ki, kd, ff, imax, fltd))
        fast.configure(core.G_ANGLE_P, (params["ATC_ANG_RLL_P"], params["ATC_ANG_PIT_P"], params["ATC_ANG_YAW_P"]))
        fast.configure(core.G_RATE_MAX, (params["ATC_RATE_R_MAX"] * _DEG, params["ATC_RATE_P_MAX"] * _DEG,
                                         params["ATC_RATE_Y_MAX"] * _DEG))
        fast.g[core.G_SLEW_YAW] = params.scaled("ATC_SLEW_YAW") * _DEG
        fast.configure(core.G_ACCEL_MAX, (params.scaled("ATC_ACCEL_R_MAX") * _DEG,
                                          params.scaled("ATC_ACCEL_P_MAX") * _DEG,
                                          params.scaled("ATC_ACCEL_Y_MAX") * _DEG))

    def reset(self) -> None:
        """Forget the rate PIDs' integrators, filters and last measurements, and the rate targets."""
        fast = self.fast
        fast.set(core.A_RATE_T, (0.0, 0.0, 0.0))
        fast.set(core.A_ACCEL_T, (0.0, 0.0, 0.0))
        for block in (core.A_PID_ROLL, core.A_PID_PITCH, core.A_PID_YAW):
            core.pid_reset(fast.f, block)

    @property
    def rate_target_frd(self) -> tuple[float, float, float]:
        """The body-rate targets [rad/s] the angle loop (or ACRO) last set."""
        v = self.fast.values(core.A_RATE_T, core.A_RATE_T + 3)
        return v[0], v[1], v[2]


    @property
    def sysid_rate_frd(self) -> tuple[float, float, float]:
        """[rad/s] added to the rate targets (SYSTEMID's rate axes)."""
        v = self.fast.settings(core.G_SYSID_RATE, core.G_SYSID_RATE + 3)
        return v[0], v[1], v[2]

    @sysid_rate_frd.setter
    def sysid_rate_frd(self, value: tuple[float, float, float]) -> None:
        self.fast.configure(core.G_SYSID_RATE, value)

    def twitch(self, kind: float, axis: int = 0, rate: float = 0.0) -> None:
        """AUTOTUNE's twitch (:data:`autopilot.core.TWITCH_NONE` / ``_ANGLE`` / ``_RATE``): the angle loop's
        rate targets unslewed; with ``TWITCH_RATE`` the body ``axis``'s (0 roll, 1 pitch, 2 yaw) rate target
        ``rate`` [rad/s] and the others' zero."""
        g = self.fast.g
        g[core.G_TWITCH], g[core.G_TWITCH_AXIS], g[core.G_TWITCH_RATE] = kind, float(axis), rate
