"""LAND (9, mode_land.cpp): descend at LAND_SPEED_HIGH / LAND_SPEED, holding position, and disarm on touchdown.
"""

from __future__ import annotations

from autopilot.control import XY
from autopilot.modes.base import (
    IDLE,
    LANDED_LANDING,
    LANDED_ON_GROUND,
    Mode,
    ModeVehicle,
    ModeWake,
    descend,
    descent_in_core,
    fly_in_core,
)
from autopilot.modes.numbers import ModeNumber


class Land(Mode):
    """LAND (9): descend where we are, detect touchdown, disarm."""

    number = ModeNumber.LAND
    requires_position = False     # lands where it is, level (ArduCopter's land_run_vertical_control)
    idle_when_landed = True

    def enter(self, fw: ModeVehicle) -> str | None:
        self.hold_xy = (fw.est.x, fw.est.y)
        fw.targets.yaw = fw.est.yaw
        return None

    def wake(self, fw: ModeVehicle) -> ModeWake:
        """Landed and disarmed: nothing; descending over the spot: the flight core flies the descent."""
        return IDLE if self.landed_idle(fw) else fly_in_core(descent_in_core(fw, self.hold_xy))

    def run(self, fw: ModeVehicle, dt: float) -> None:
        if fw.land_complete:
            if fw.armed:
                fw.disarm("Landed")
            return
        if fw.position_ok:
            descend(fw, self.hold_xy, dt)
            return
        # land_nogps_run: no position to hold, so level (the pilot's sticks centred) while descending
        descend(fw, (fw.est.x, fw.est.y), dt)
        t = fw.targets
        t.xy = XY.ANGLE
        t.roll = t.pitch = 0.0
        self.hold_xy = (fw.est.x, fw.est.y)

    def landed_state(self, fw: ModeVehicle) -> int:
        if fw.armed and not fw.land_complete:
            return LANDED_LANDING
        return LANDED_ON_GROUND
