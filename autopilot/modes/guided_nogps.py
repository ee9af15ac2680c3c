"""GUIDED_NOGPS (20, mode_guided_nogps.cpp): GUIDED's attitude targets only, without a position estimate.
"""

from __future__ import annotations

from autopilot.modes.base import ModeVehicle
from autopilot.modes.guided import Guided
from autopilot.modes.numbers import ModeNumber


class GuidedNoGPS(Guided):
    """GUIDED_NOGPS (20): attitude targets only (SET_ATTITUDE_TARGET, thrust as climb rate); on entry and
    when the targets stop coming (GUID_TIMEOUT) it holds level with no climb.  Position and velocity
    targets and NAV_TAKEOFF are refused, as in ArduCopter."""

    number = ModeNumber.GUIDED_NOGPS
    no_gps = True
    accepts_position_targets = False
    requires_position = False

    def enter(self, fw: ModeVehicle) -> str | None:
        super().enter(fw)
        self.set_attitude(fw, 0.0, 0.0, fw.est.yaw, 0.0)
        return None
