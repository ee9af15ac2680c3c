"""Attitude and heading control: angle P -> body-rate PID -> angular acceleration.

The paper's attitude controller (section VI-C) maps roll/pitch error to U2, U3
and its heading controller (VI-B) yaw error to U4.  As a real autopilot does
it, each is split into an angle loop (P on the angle error, limited rate
target) and a faster body-rate PID loop (ArduCopter's ATC_ANG_* / ATC_RAT_*).
The rate loops output ArduCopter's normalised roll, pitch and yaw commands
(-1..1), which the motors mix (:class:`autopilot.mixer.Motors`).
"""

from __future__ import annotations

import math

from autopilot.estimator import Estimator
from autopilot.pid import PID

_DEG = math.pi / 180.0


def wrap_pi(angle: float) -> float:
    """Wrap to (-pi, pi]: the shortest way round.  (Python's float ``%`` is fmod moved into [0, 2 pi) by the
    same addition this did after math.fmod, so the bits are fmod's; numba compiles ``%``, not math.fmod.)"""
    a = (angle + math.pi) % (2.0 * math.pi)
    if a <= 0.0:
        a += 2.0 * math.pi
    return a - math.pi


def _slew(wanted: float, previous: float, step: float) -> float:
    """``wanted``, moved at most ``step`` from ``previous`` (``step`` <= 0: no limit)."""
    if step <= 0.0:
        return wanted
    lo, hi = previous - step, previous + step
    return lo if wanted < lo else hi if wanted > hi else wanted


def _limit(value: float, limit: float) -> float:
    if limit <= 0.0:
        return value
    return max(-limit, min(limit, value))


class AttitudeController:
    def __init__(self) -> None:
        self.rate_roll = PID()
        self.rate_pitch = PID()
        self.rate_yaw = PID()
        self.angle_p = (0.0, 0.0, 0.0)
        self.rate_max = (0.0, 0.0, 0.0)          # [rad/s], 0 = unlimited
        self.slew_yaw = 0.0                      # [rad/s] limit of the heading correction, 0 = unlimited
        self.accel_max = (0.0, 0.0, 0.0)         # [rad/s^2] slew limit of the rate targets, 0 = unlimited
        self.rate_target_frd = (0.0, 0.0, 0.0)   # [rad/s]
        self.accel_target_frd = (0.0, 0.0, 0.0)  # [rad/s^2]
        self.sysid_rate_frd = (0.0, 0.0, 0.0)    # [rad/s] added to the rate targets (SYSTEMID's rate axes)

    def configure(self, params) -> None:
        for pid, axis in ((self.rate_roll, "RLL"), (self.rate_pitch, "PIT"), (self.rate_yaw, "YAW")):
            g = f"ATC_RAT_{axis}_"
            pid.set_gains(params[g + "P"], params[g + "I"], params[g + "D"], params[g + "FF"],
                          params[g + "IMAX"], params[g + "FLTD"])
        self.angle_p = (params["ATC_ANG_RLL_P"], params["ATC_ANG_PIT_P"], params["ATC_ANG_YAW_P"])
        self.rate_max = (params["ATC_RATE_R_MAX"] * _DEG, params["ATC_RATE_P_MAX"] * _DEG,
                         params["ATC_RATE_Y_MAX"] * _DEG)
        self.slew_yaw = params["ATC_SLEW_YAW"] * 0.01 * _DEG
        self.accel_max = (params["ATC_ACCEL_R_MAX"] * 0.01 * _DEG, params["ATC_ACCEL_P_MAX"] * 0.01 * _DEG,
                          params["ATC_ACCEL_Y_MAX"] * 0.01 * _DEG)

    def reset(self) -> None:
        for pid in (self.rate_roll, self.rate_pitch, self.rate_yaw):
            pid.reset()
        self.rate_target_frd = (0.0, 0.0, 0.0)
        self.accel_target_frd = (0.0, 0.0, 0.0)

    def update_angle(self, est: Estimator, roll_t: float, pitch_t: float, yaw_t: float, dt: float,
                     yaw_rate_ff: float = 0.0) -> None:
        """Angle loop: Euler-angle errors -> Euler-rate targets -> body-rate targets (2)."""
        kr, kp, ky = self.angle_p
        rmax, pmax, ymax = self.rate_max
        roll_rate = _limit(kr * (roll_t - est.roll), rmax)
        pitch_rate = _limit(kp * (pitch_t - est.pitch), pmax)
        # the heading correction is slewed at ATC_SLEW_YAW (AC_AttitudeControl's slew_yaw), a commanded
        # yaw rate is not; ATC_RATE_Y_MAX (0: none) limits both
        yaw_rate = _limit(_limit(ky * wrap_pi(yaw_t - est.yaw), self.slew_yaw) + yaw_rate_ff, ymax)
        self.set_euler_rate_target(est, roll_rate, pitch_rate, yaw_rate, dt)

    def set_euler_rate_target(self, est: Estimator, roll_rate: float, pitch_rate: float, yaw_rate: float,
                              dt: float) -> None:
        """Body-rate targets from Euler-rate targets, omega = R_r @ eta_dot (2), slew-limited by ATC_ACCEL_*_MAX."""
        cr, sr, cp, sp = est.cos_roll, est.sin_roll, est.cos_pitch, est.sin_pitch
        p_want = roll_rate - sp * yaw_rate
        q_want = cr * pitch_rate + sr * cp * yaw_rate
        r_want = -sr * pitch_rate + cr * cp * yaw_rate
        p_prev, q_prev, r_prev = self.rate_target_frd
        pa, qa, ra = self.accel_max
        self.rate_target_frd = (_slew(p_want, p_prev, pa * dt), _slew(q_want, q_prev, qa * dt),
                                _slew(r_want, r_prev, ra * dt))

    def set_body_rate_target(self, rate_frd, dt: float) -> None:
        """Body-rate targets given directly (ACRO), slew-limited by ATC_ACCEL_*_MAX and ATC_RATE_*_MAX."""
        rmax, pmax, ymax = self.rate_max
        p_prev, q_prev, r_prev = self.rate_target_frd
        pa, qa, ra = self.accel_max
        self.rate_target_frd = (_slew(_limit(rate_frd[0], rmax), p_prev, pa * dt),
                                _slew(_limit(rate_frd[1], pmax), q_prev, qa * dt),
                                _slew(_limit(rate_frd[2], ymax), r_prev, ra * dt))

    def update_rate(self, est: Estimator, dt: float, limit_rp: bool, limit_yaw: bool) -> tuple[float, float, float]:
        """Rate loop: body-rate errors -> normalised roll, pitch, yaw commands."""
        pt, qt, rt = self.rate_target_frd
        if self.sysid_rate_frd != (0.0, 0.0, 0.0):      # AC_AttitudeControl's rate_bf_*_sysid
            sp, sq, sr = self.sysid_rate_frd
            pt, qt, rt = pt + sp, qt + sq, rt + sr
        self.accel_target_frd = (
            self.rate_roll.update(pt, est.p, dt, limit_rp),
            self.rate_pitch.update(qt, est.q, dt, limit_rp),
            self.rate_yaw.update(rt, est.r, dt, limit_yaw),
        )
        return self.accel_target_frd
