"""State estimate for the controllers.

With perfect sensors the estimate is the readings themselves plus what the
controllers derive from them: trigonometry of the attitude and the NED
acceleration ``a_ned = R_ned_frd @ f_frd + g e_z`` from the IMU's specific force.
A noisy sensor model would put a real filter here; the controllers would not change.
"""

from __future__ import annotations

import math

from autopilot.hal import SensorReadings

GRAVITY = 9.80665  # [m/s^2] what the firmware assumes (ArduPilot's GRAVITY_MSS)


class Estimator:
    __slots__ = ("time_us", "roll", "pitch", "yaw", "p", "q", "r", "x", "y", "z",
                 "vx", "vy", "vz", "ax", "ay", "az", "cos_roll", "sin_roll", "cos_pitch",
                 "sin_pitch", "cos_yaw", "sin_yaw", "valid", "accel_frd")

    def __init__(self) -> None:
        self.valid = False
        self.time_us = 0
        self.roll = self.pitch = self.yaw = 0.0
        self.p = self.q = self.r = 0.0
        self.x = self.y = self.z = 0.0
        self.vx = self.vy = self.vz = 0.0
        self.ax = self.ay = self.az = 0.0
        self.accel_frd = (0.0, 0.0, -GRAVITY)
        self.cos_roll = self.cos_pitch = self.cos_yaw = 1.0
        self.sin_roll = self.sin_pitch = self.sin_yaw = 0.0

    def update(self, s: SensorReadings) -> bool:
        """Take new readings; returns False (and keeps the old estimate) if any is not finite."""
        # one NaN or infinity anywhere makes the sum non-finite (finite values this large do not occur)
        if not math.isfinite(s.roll + s.pitch + s.yaw + sum(s.rate_frd) + sum(s.accel_frd)
                             + sum(s.pos_ned) + sum(s.vel_ned)):
            return False
        self.time_us = s.time_us
        self.roll, self.pitch, self.yaw = s.roll, s.pitch, s.yaw
        self.p, self.q, self.r = s.rate_frd
        self.x, self.y, self.z = s.pos_ned
        self.vx, self.vy, self.vz = s.vel_ned
        cr, sr = math.cos(s.roll), math.sin(s.roll)
        cp, sp = math.cos(s.pitch), math.sin(s.pitch)
        cy, sy = math.cos(s.yaw), math.sin(s.yaw)
        self.cos_roll, self.sin_roll, self.cos_pitch = cr, sr, cp
        self.sin_pitch, self.cos_yaw, self.sin_yaw = sp, cy, sy
        fx, fy, fz = self.accel_frd = s.accel_frd
        # a_ned = R_ned_frd @ f_frd + g e_z  (R_ned_frd = Rz(yaw) Ry(pitch) Rx(roll))
        self.ax = cp * cy * fx + (sr * sp * cy - cr * sy) * fy + (cr * sp * cy + sr * sy) * fz
        self.ay = cp * sy * fx + (sr * sp * sy + cr * cy) * fy + (cr * sp * sy - sr * cy) * fz
        self.az = -sp * fx + sr * cp * fy + cr * cp * fz + GRAVITY
        self.valid = True
        return True
