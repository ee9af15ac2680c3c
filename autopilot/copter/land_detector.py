"""land_detector.cpp: thrust at its lower limit and no vertical motion for LAND_DETECTOR_TRIGGER_SEC is a
touchdown (the flight core watches for the start of that count: :func:`autopilot.core.land_trigger`)."""

from __future__ import annotations

from autopilot.copter.vehicle import Copter
from autopilot.logger import EV_LAND_COMPLETE
from autopilot.severity import SEV_INFO

LAND_DETECT_S = 1.0        # ArduCopter's LAND_DETECTOR_TRIGGER_SEC


class LandDetector:
    def __init__(self, fw: Copter) -> None:
        self.fw = fw
        self.timer_s = 0.0        # how long the vehicle has looked landed (0: not counting)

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
        if low_thrust and still:
            self.timer_s += dt
            if self.timer_s >= LAND_DETECT_S:
                fw.land_complete = True
                self.timer_s = 0.0
                fw.logger.event(fw, EV_LAND_COMPLETE)
                fw.statustext(SEV_INFO, "Landed")
        else:
            self.timer_s = 0.0
