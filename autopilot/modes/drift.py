"""DRIFT (11): flown like a car -- the roll stick banks and turns together, the yaw stick slides sideways,
released sticks brake (ArduCopter's ModeDrift, mode_drift.cpp, in its centimetre and centidegree units).

The roll stick's lean angle becomes a yaw rate (ACRO_Y_RATE at full stick, less
at speed) while the roll itself is used to cancel sideways slip (or to slide at
the speed the yaw stick asks, filtered); with the pitch stick released the
forward speed is braked harder and harder.  The throttle is the pilot's
(STABILIZE's curve) with an assist that resists climbing or sinking near mid
stick.  Needs a position, as in ArduCopter.
"""

from __future__ import annotations

import math

from autopilot.attitude import wrap_pi
from autopilot.control import XY, Z
from autopilot.modes.base import ModeVehicle
from autopilot.modes.numbers import ModeNumber
from autopilot.modes.stick import StickMode, pilot_throttle

SPEEDGAIN, SPEEDLIMIT = 8.0, 560.0                  # DRIFT_SPEEDGAIN, DRIFT_SPEEDLIMIT [cm/s]
THR_ASSIST_GAIN, THR_ASSIST_MAX = 0.0018, 0.3       # DRIFT_THR_ASSIST_GAIN, DRIFT_THR_ASSIST_MAX
THR_MIN, THR_MAX = 0.213, 0.787                     # the throttle band the assist works in


CDEG = 100.0 * 180.0 / math.pi                      # rad -> centidegrees


def throttle_assist(vel_up_cms: float, throttle: float) -> float:
    """ModeDrift::get_throttle_assist: slow the vertical speed while the throttle is near mid stick."""
    assist = 0.0
    if THR_MIN < throttle < THR_MAX:
        assist = max(0.0, min(1.0, 1.2 - abs(throttle - 0.5) / 0.24)) * -THR_ASSIST_GAIN * vel_up_cms
        assist = max(-THR_ASSIST_MAX, min(THR_ASSIST_MAX, assist))
    return max(0.0, min(1.0, throttle + assist))


class Drift(StickMode):
    number = ModeNumber.DRIFT
    idle_when_landed = False      # its roll input is filtered every run

    def enter(self, fw: ModeVehicle) -> str | None:
        super().enter(fw)
        self.braker = 0.0
        self.roll_input = 0.0
        return None

    def run(self, fw: ModeVehicle, dt: float) -> None:
        p, e, t = fw.params, fw.est, fw.targets
        angle_max = p["ANGLE_MAX"]                                    # cdeg
        target_roll = fw.rc.stick(p, "roll") * angle_max
        target_pitch = fw.rc.stick(p, "pitch") * angle_max
        vn, ve = e.vx * 100.0, e.vy * 100.0                           # cm/s
        roll_vel = ve * e.cos_yaw - vn * e.sin_yaw                    # sideways (right) speed
        pitch_vel = ve * e.sin_yaw + vn * e.cos_yaw                   # forward speed
        pitch_vel2 = min(abs(pitch_vel), 2000.0)
        yaw_rate = target_roll * (1.0 - pitch_vel2 / 5000.0) * p["ACRO_Y_RATE"] / 45.0     # cdeg/s
        roll_vel = max(-SPEEDLIMIT, min(SPEEDLIMIT, roll_vel))
        pitch_vel = max(-SPEEDLIMIT, min(SPEEDLIMIT, pitch_vel))
        self.roll_input = self.roll_input * 0.96 + fw.rc.stick(p, "yaw") * 4500.0 * 0.04
        target_roll = max(-4500.0, min(4500.0, (roll_vel - self.roll_input / SPEEDGAIN) * -SPEEDGAIN))
        if target_pitch == 0.0:                                       # sticks released: brake, harder and harder
            self.braker = min(self.braker + 0.03, SPEEDGAIN)
            target_pitch = pitch_vel * self.braker
        else:
            self.braker = 0.0
        throttle = throttle_assist(-e.vz * 100.0, pilot_throttle(fw, fw.cascade.throttle_hover))
        if not self._flying_on_manual_throttle(fw, throttle):
            return
        t.xy, t.z = XY.ANGLE, Z.THRUST
        t.roll, t.pitch = target_roll / CDEG, target_pitch / CDEG
        t.thrust, t.boost = throttle, True
        t.yaw_rate = yaw_rate / CDEG
        t.yaw = wrap_pi(t.yaw + t.yaw_rate * dt)
