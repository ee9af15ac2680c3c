"""LOITER (5, mode_loiter.cpp): hold position; the sticks move the loiter point.
"""

from __future__ import annotations

from autopilot.control import XY
from autopilot.modes.base import ModeVehicle
from autopilot.modes.numbers import ModeNumber
from autopilot.modes.stick import StickMode, pilot_yaw


class Loiter(StickMode):
    """LOITER (5): sticks to horizontal velocity (LOIT_SPEED), released sticks brake and hold position."""

    number = ModeNumber.LOITER
    allows_autotune = True

    def enter(self, fw: ModeVehicle) -> str | None:
        super().enter(fw)
        self.vel = [fw.est.vx, fw.est.vy]
        self.hold_xy = None
        self.hold = None
        return None

    def run(self, fw: ModeVehicle, dt: float) -> None:
        self._climb(fw)
        if fw.land_complete:
            return
        t = fw.targets
        p = fw.params
        speed = p.scaled("LOIT_SPEED")
        fwd = -fw.rc.stick(p, "pitch") * speed
        right = fw.rc.stick(p, "roll") * speed
        cy, sy = fw.est.cos_yaw, fw.est.sin_yaw
        want = (cy * fwd - sy * right, sy * fwd + cy * right)
        step = p.scaled("LOIT_ACC_MAX") * dt
        for i in (0, 1):
            self.vel[i] += max(-step, min(step, want[i] - self.vel[i]))
        moving = any(abs(v) > 1e-3 for v in self.vel) or any(want)
        if moving:
            self.hold_xy = None
            t.xy = XY.VEL
            t.vel_ned = (self.vel[0], self.vel[1], t.vel_ned[2])
            t.accel_ne = (0.0, 0.0)
        else:
            self.vel = [0.0, 0.0]
            if self.hold_xy is None:
                self.hold_xy = (fw.est.x, fw.est.y)
            self._hold_xy(fw)
        self._hold_altitude_when_centred(fw)
        pilot_yaw(fw, dt)
