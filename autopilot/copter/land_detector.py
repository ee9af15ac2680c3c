"""land_detector.cpp: thrust at its lower limit and no vertical motion for LAND_DETECTOR_TRIGGER_SEC is a
touchdown -- unless the controllers ask for a large lean (over 15 degrees) or the attitude is far (over 30
degrees) from its target, as when CIRCLE drags a vehicle that sits on the ground after its pilot, throttle
low, has put it there: ArduCopter SITL does not declare that a landing, and RTL then climbs away.  (The
flight core watches for the start of the count with the thrust and motion conditions alone:
:func:`autopilot.core.land_trigger`.)"""

from __future__ import annotations

import math

from autopilot.control import XY
from autopilot.copter.vehicle import Copter
from autopilot.logger import EV_LAND_COMPLETE
from autopilot.rotation import thrust_error_angle

LAND_DETECT_S = 1.0        # ArduCopter's LAND_DETECTOR_TRIGGER_SEC
LARGE_ANGLE_REQUEST_RAD = math.radians(15.0)   # LAND_CHECK_LARGE_ANGLE_CD
LARGE_ANGLE_ERROR_RAD = math.radians(30.0)     # LAND_CHECK_ANGLE_ERROR_DEG


class LandDetector:
    def __init__(self, fw: Copter) -> None:
        self.fw = fw
        self.timer_s = 0.0        # how long the vehicle has looked landed (0: not counting)
        self.touchdown_us = -1    # when it last declared a touchdown (-1: never)

    def update(self, dt: float) -> None:
        """ArduCopter's update_land_detector at 100 Hz."""
        fw = self.fw
        if not fw.flying:
            self.timer_s = 0.0
            return
        c = fw.cascade
        est = fw.est
        low_thrust = c.limit_thrust == -1 or c.throttle < 0.25 * c.throttle_hover
        still = abs(est.vz) < 0.5 and abs(est.vx) < 1.0 and abs(est.vy) < 1.0
        if low_thrust and still and not self._large_angle(fw):
            self.timer_s += dt
            if self.timer_s >= LAND_DETECT_S:
                fw.land_complete = True
                self.timer_s = 0.0
                self.touchdown_us = fw.time_us
                fw.logger.event(fw, EV_LAND_COMPLETE)      # (logged; ArduCopter sends no text)
        else:
            self.timer_s = 0.0

    @staticmethod
    def _large_angle(fw: Copter) -> bool:
        """A lean asked of over 15 degrees, or a thrust vector over 30 degrees from its target's."""
        if fw.targets.xy is XY.RATE:
            return False                          # (ACRO: no angle target)
        h, est = fw.cascade.horizontal, fw.est
        roll_t, pitch_t = h.roll_target, h.pitch_target
        if math.hypot(roll_t, pitch_t) > LARGE_ANGLE_REQUEST_RAD:
            return True
        return thrust_error_angle(roll_t, pitch_t, est.yaw, est.roll, est.pitch, est.yaw) > LARGE_ANGLE_ERROR_RAD
