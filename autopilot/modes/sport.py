"""SPORT (13): sticks to earth-frame roll and pitch rates, always levelling, with ALT_HOLD's throttle
(ArduCopter's ModeSport).

Roll and pitch sticks command earth-frame rates up to ACRO_RP_RATE (linear), the
trainer's levelling at ACRO_BAL_ROLL / ACRO_BAL_PITCH always applies and the
lean is held within ANGLE_MAX (both from ACRO); the yaw stick is a yaw rate up
to PILOT_Y_RATE and the throttle a climb rate, centred holding the altitude, as
ALT_HOLD.
"""

from __future__ import annotations

import math

from autopilot.control import XY
from autopilot.modes.acro import level_rates
from autopilot.modes.base import ModeVehicle
from autopilot.modes.numbers import ModeNumber
from autopilot.modes.stick import StickMode


class Sport(StickMode):
    number = ModeNumber.SPORT
    requires_position = False

    def run(self, fw: ModeVehicle, dt: float) -> None:
        self._climb(fw)
        if fw.land_complete:
            return
        p, e, t = fw.params, fw.est, fw.targets
        rp_rate = math.radians(p["ACRO_RP_RATE"])
        level = level_rates(fw, limited=True)
        roll_rate = fw.rc.stick(p, "roll") * rp_rate + level[0]
        pitch_rate = fw.rc.stick(p, "pitch") * rp_rate + level[1]
        yaw_rate = fw.rc.stick(p, "yaw") * math.radians(p["PILOT_Y_RATE"])
        # input_euler_rate_roll_pitch_yaw: earth-frame (Euler) rates to body rates, (2)
        t.xy = XY.RATE
        t.rate_frd = (roll_rate - e.sin_pitch * yaw_rate,
                      e.cos_roll * pitch_rate + e.sin_roll * e.cos_pitch * yaw_rate,
                      -e.sin_roll * pitch_rate + e.cos_roll * e.cos_pitch * yaw_rate)
        t.yaw, t.yaw_rate = e.yaw, yaw_rate
        self._hold_altitude_when_centred(fw)
