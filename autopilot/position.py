"""Position and altitude control (the paper's section VI-A and VI-D, cascaded).

Horizontal: position error -> velocity target (P, limited to WPNAV_SPEED) ->
velocity PID -> NED acceleration, limited by the lean-angle limit, -> desired
roll and pitch after rotating by the current yaw from the inertial into the
heading frame (the paper's "conversion from the inertial frame to body frame").

Vertical: altitude error -> climb-rate target (P, limited by WPNAV_SPEED_UP/DN)
-> velocity PID -> vertical acceleration target -> acceleration PID on the
measured acceleration -> throttle, as AC_PosControl: ``throttle = hover +
0.001 * PID(accel target, accel measured)`` in cm/s^2 (PSC_ACCZ_* in
ArduCopter's units), the hover throttle MOT_THST_HOVER as feed-forward; the
motors add the tilt compensation (angle boost).

The velocity PIDs run in cm/s -> cm/s^2 as ArduCopter's (PSC_VELXY_IMAX,
PSC_VELZ_IMAX in cm/s^2; P, I, D do not depend on the unit).
"""

from __future__ import annotations

import math

from autopilot.estimator import GRAVITY, Estimator
from autopilot.pid import PID, lowpass_alpha

CM = 100.0          # ArduCopter's position controller works in cm


def _pid_from(pid: PID, params, group: str) -> None:
    pid.set_gains(params[group + "_P"], params[group + "_I"], params[group + "_D"], params[group + "_FF"],
                  params[group + "_IMAX"], params[group + "_FLTD"])


class HorizontalController:
    def __init__(self) -> None:
        self.vel_n = PID()
        self.vel_e = PID()
        self.pos_p = 0.0
        self.speed_max = 0.0                  # [m/s]
        self.lean_max = 0.0                   # [rad]
        self.vel_target = (0.0, 0.0)          # NE [m/s]
        self.accel_target = (0.0, 0.0)        # NE [m/s^2]
        self.roll_target = 0.0                # [rad]
        self.pitch_target = 0.0
        self.limited = False

    def configure(self, params) -> None:
        _pid_from(self.vel_n, params, "PSC_VELXY")
        _pid_from(self.vel_e, params, "PSC_VELXY")
        self.pos_p = params["PSC_POSXY_P"]
        self.speed_max = params["WPNAV_SPEED"] * 0.01
        self.lean_max = math.radians(params["ANGLE_MAX"] * 0.01)

    def reset(self) -> None:
        self.vel_n.reset()
        self.vel_e.reset()
        self.limited = False

    def update(self, est: Estimator, pos_target: tuple[float, float] | None,
               vel_ff: tuple[float, float], dt: float, accel_ff: tuple[float, float] = (0.0, 0.0)) -> None:
        """``pos_target`` None: pure velocity control on ``vel_ff``; else position P plus ``vel_ff``."""
        if pos_target is None:
            vn, ve = vel_ff
        else:
            vn = self.pos_p * (pos_target[0] - est.x) + vel_ff[0]
            ve = self.pos_p * (pos_target[1] - est.y) + vel_ff[1]
            # position control: capped at WPNAV_SPEED, or above a faster path (DO_CHANGE_SPEED)
            cap = max(self.speed_max, 1.5 * math.hypot(vel_ff[0], vel_ff[1]))
            speed = math.hypot(vn, ve)
            if speed > cap > 0.0:
                vn, ve = vn * cap / speed, ve * cap / speed
        self.vel_target = (vn, ve)
        an = self.vel_n.update(vn * CM, est.vx * CM, dt, self.limited) / CM + accel_ff[0]
        ae = self.vel_e.update(ve * CM, est.vy * CM, dt, self.limited) / CM + accel_ff[1]
        accel_max = GRAVITY * math.tan(self.lean_max)
        accel = math.hypot(an, ae)
        self.limited = accel > accel_max
        if self.limited:
            an, ae = an * accel_max / accel, ae * accel_max / accel
        self.accel_target = (an, ae)
        # inertial -> heading frame by the current yaw
        cy, sy = est.cos_yaw, est.sin_yaw
        a_fwd = cy * an + sy * ae
        a_right = -sy * an + cy * ae
        # lean angles that tilt the thrust vector to give that acceleration (ArduPilot's accel_to_lean_angles)
        pitch = math.atan(-a_fwd / GRAVITY)
        roll = math.atan(a_right * math.cos(pitch) / GRAVITY)
        self.pitch_target, self.roll_target = pitch, roll


class VerticalController:
    def __init__(self) -> None:
        self.vel = PID()
        self.acc = PID()
        self.pos_p = 0.0
        self.speed_up = 0.0                  # [m/s], climb limit
        self.speed_dn = 0.0                  # [m/s], descent limit
        self.accel_max = 0.0                 # [m/s^2], limit of the vertical acceleration target
        self.acc_filter_hz = 0.0
        self.accel_meas = 0.0                # filtered measured a_z (NED) [m/s^2]
        self.vel_target = 0.0                # NED, down positive [m/s]
        self.accel_target = 0.0              # NED [m/s^2]
        self.throttle = 0.0                  # 0..1, before the angle boost

    def configure(self, params) -> None:
        _pid_from(self.vel, params, "PSC_VELZ")
        _pid_from(self.acc, params, "PSC_ACCZ")
        self.pos_p = params["PSC_POSZ_P"]
        self.speed_up = params["WPNAV_SPEED_UP"] * 0.01
        self.speed_dn = params["WPNAV_SPEED_DN"] * 0.01
        self.acc_filter_hz = params["PSC_ACCZ_FLTE"]
        self.accel_max = params["WPNAV_ACCEL_Z"] * 0.01

    def reset(self, accel_meas: float = 0.0) -> None:
        self.vel.reset()
        self.acc.reset()
        self.accel_meas = accel_meas
        self.throttle = 0.0

    def update(self, est: Estimator, z_target: float | None, vz_ff: float, dt: float, limit_thrust: int,
               throttle_hover: float) -> float:
        """``z_target`` None: climb-rate control on ``vz_ff`` (NED, down positive).  Returns the throttle."""
        vz = vz_ff if z_target is None else self.pos_p * (z_target - est.z) + vz_ff
        vz = max(-self.speed_up, min(self.speed_dn, vz))
        self.vel_target = vz
        limited = limit_thrust != 0
        # AC_PosControl::update_z_controller, up positive, in cm/s and cm/s^2
        self.vel.set_output_limits(-self.accel_max * CM, self.accel_max * CM)
        self.accel_target = az_t = -self.vel.update(-vz * CM, -est.vz * CM, dt, limited) / CM
        self.accel_meas += lowpass_alpha(self.acc_filter_hz, dt) * (est.az - self.accel_meas)
        self.throttle = throttle_hover + 0.001 * self.acc.update(-az_t * CM, -self.accel_meas * CM, dt, limited)
        return self.throttle
