"""POSHOLD (16, mode_poshold.cpp): lean angles while the sticks are out, brake and hold when centred.
"""

from __future__ import annotations

import math

from autopilot.control import XY
from autopilot.modes.base import ModeVehicle, Stopper
from autopilot.modes.numbers import ModeNumber
from autopilot.modes.stick import StickMode, pilot_lean, pilot_yaw


class PosHold(StickMode):
    """POSHOLD (16): sticks to lean angles; released sticks brake (BRAKE_DECEL) and hold position."""

    number = ModeNumber.POSHOLD
    allows_autotune = True

    def enter(self, fw: ModeVehicle) -> str | None:
        super().enter(fw)
        self.stopper: Stopper | None = None
        self.hold_xy = (fw.est.x, fw.est.y)
        return None

    def run(self, fw: ModeVehicle, dt: float) -> None:
        self._climb(fw)
        if fw.land_complete:
            return
        t = fw.targets
        roll, pitch = pilot_lean(fw)
        climb_vel = t.vel_ned[2]
        if roll or pitch:
            self.stopper, self.hold_xy = None, None
            t.xy = XY.ANGLE
            t.roll, t.pitch = roll, pitch
        elif self.hold_xy is None:
            stopper = self.stopper
            if stopper is None:
                stopper = self.stopper = Stopper(fw, fw.params.scaled("BRAKE_DECEL"))
                stopper.vel[2] = 0.0
            speed = math.hypot(*stopper.vel[:2])
            new = max(0.0, speed - stopper.decel * dt)
            scale = new / speed if speed > 1e-6 else 0.0
            stopper.vel = [stopper.vel[0] * scale, stopper.vel[1] * scale, 0.0]
            t.xy = XY.VEL
            t.vel_ned = (stopper.vel[0], stopper.vel[1], climb_vel)
            if new == 0.0:
                self.hold_xy = (fw.est.x, fw.est.y)
        else:
            self._hold_xy(fw)
        self._hold_altitude_when_centred(fw)
        pilot_yaw(fw, dt)
