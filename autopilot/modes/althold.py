"""ALT_HOLD (2, mode_althold.cpp): lean angles from the sticks, the throttle stick a climb rate.
"""

from __future__ import annotations

from autopilot.control import XY
from autopilot.modes.base import ModeVehicle
from autopilot.modes.numbers import ModeNumber
from autopilot.modes.stick import StickMode, pilot_lean, pilot_yaw


class AltHold(StickMode):
    """ALT_HOLD (2): sticks to lean angles, throttle to climb rate; centred throttle holds altitude."""

    number = ModeNumber.ALT_HOLD
    requires_position = False
    allows_flip = True
    allows_autotune = True

    def run(self, fw: ModeVehicle, dt: float) -> None:
        self._climb(fw)
        if fw.land_complete:
            return
        t = fw.targets
        t.xy = XY.ANGLE
        t.roll, t.pitch = pilot_lean(fw)
        self._hold_altitude_when_centred(fw)
        pilot_yaw(fw, dt)
