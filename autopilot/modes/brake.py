"""BRAKE (17, mode_brake.cpp): stop as fast as the horizontal controller allows and hold.
"""

from __future__ import annotations

from autopilot.modes.base import Mode, ModeVehicle, Stopper
from autopilot.modes.numbers import ModeNumber


class Brake(Mode):
    """BRAKE (17): stop as fast as BRAKE_DECEL allows and hold the position."""

    idle_when_landed = True

    number = ModeNumber.BRAKE
    is_autopilot = True

    def enter(self, fw: ModeVehicle) -> str | None:
        self.stopper = Stopper(fw, fw.params.scaled("BRAKE_DECEL"))
        return None

    def run(self, fw: ModeVehicle, dt: float) -> None:
        if fw.land_complete:
            return
        self.stopper.run(fw, dt)
        if self.stopper.stopped:
            fw.targets.hold(fw.targets.pos_ned, self.stopper.yaw)
