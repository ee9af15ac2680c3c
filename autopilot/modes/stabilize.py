"""STABILIZE (0, mode_stabilize.cpp): the sticks give lean angles, yaw rate and throttle.
"""

from __future__ import annotations

from autopilot.control import XY, Z
from autopilot.modes.base import ModeVehicle
from autopilot.modes.numbers import ModeNumber
from autopilot.modes.stick import StickMode, pilot_lean, pilot_throttle, pilot_yaw_rate, turn


class Stabilize(StickMode):
    """STABILIZE (0): sticks to lean angles and yaw rate, throttle stick to throttle (mid stick = hover)."""

    number = ModeNumber.STABILIZE
    requires_position = False
    has_manual_throttle = True
    allows_flip = True
    allows_autotune = True

    def run(self, fw: ModeVehicle, dt: float) -> None:
        roll, pitch = pilot_lean(fw)
        self._fly(fw, roll, pitch, pilot_yaw_rate(fw), pilot_throttle(fw, fw.cascade.throttle_hover), dt)

    def _fly(self, fw: ModeVehicle, roll: float, pitch: float, yaw_rate: float, thrust: float, dt: float) -> None:
        """Lean angles, a yaw rate and the throttle out as they are (the pilot raising it takes off)."""
        if not self._flying_on_manual_throttle(fw, thrust):
            return
        t = fw.targets
        t.xy, t.z = XY.ANGLE, Z.THRUST
        t.roll, t.pitch = roll, pitch
        t.thrust = thrust
        t.boost = True
        turn(fw, yaw_rate, dt)
