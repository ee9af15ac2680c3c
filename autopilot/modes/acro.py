"""ACRO (1): sticks to body rates, the throttle stick to throttle without angle boost (ArduCopter's ModeAcro).

Roll and pitch sticks command body rates up to ACRO_RP_RATE, the yaw stick up to
ACRO_Y_RATE, each through ArduPilot's input_expo (ACRO_RP_EXPO, ACRO_Y_EXPO).
ACRO_TRAINER: 0 off; 1 leveling -- with the sticks released the vehicle levels
itself at ACRO_BAL_ROLL / ACRO_BAL_PITCH (the correction fades as a stick moves);
2 leveling and limited (the default) -- the correction always applies and the
lean is held within ANGLE_MAX.  The throttle curve is STABILIZE's, around
ACRO_THR_MID (0: the hover throttle).
"""

from __future__ import annotations

import math

from autopilot.control import XY, Z
from autopilot.modes.base import ModeVehicle
from autopilot.modes.numbers import ModeNumber
from autopilot.modes.stick import StickMode, pilot_throttle
from autopilot.navigation import sqrt_controller

TRAINER_OFF, TRAINER_LEVELING, TRAINER_LIMITED = 0, 1, 2


LEVEL_MAX_ANGLE = math.radians(30.0)       # ACRO_LEVEL_MAX_ANGLE (3000 cdeg)


LEVEL_MAX_OVERSHOOT = math.radians(10.0)   # ACRO_LEVEL_MAX_OVERSHOOT (1000 cdeg)


def input_expo(value: float, expo: float) -> float:
    """ArduPilot's input_expo: a stick (-1..1) shaped by ``expo`` (0 linear, up to 0.95)."""
    value = max(-1.0, min(1.0, value))
    expo = max(-0.5, min(0.95, expo))
    if expo < 0.95:
        return (1.0 - expo) * value / (1.0 - expo * abs(value))
    return value


def level_rates(fw: ModeVehicle, limited: bool) -> list[float]:
    """The trainer's earth-frame roll and pitch rates [rad/s] back towards level (ACRO_BAL_ROLL/PITCH, at most
    ACRO_LEVEL_MAX_ANGLE's worth) and, ``limited``, a square-root pull back inside ANGLE_MAX (ModeAcro's
    get_pilot_desired_angle_rates, ModeSport::run)."""
    p, e = fw.params, fw.est
    level = [-max(-LEVEL_MAX_ANGLE, min(LEVEL_MAX_ANGLE, e.roll)) * p["ACRO_BAL_ROLL"],
             -max(-LEVEL_MAX_ANGLE, min(LEVEL_MAX_ANGLE, e.pitch)) * p["ACRO_BAL_PITCH"]]
    if limited:
        angle_max = math.radians(p.scaled("ANGLE_MAX"))
        gain = math.radians(p["ACRO_RP_RATE"]) / LEVEL_MAX_OVERSHOOT
        accel = (math.radians(p.scaled("ATC_ACCEL_R_MAX")), math.radians(p.scaled("ATC_ACCEL_P_MAX")))
        for i, angle in enumerate((e.roll, e.pitch)):
            if angle > angle_max:
                level[i] += sqrt_controller(angle_max - angle, gain, accel[i])
            elif angle < -angle_max:
                level[i] += sqrt_controller(-angle_max - angle, gain, accel[i])
    return level


class Acro(StickMode):
    number = ModeNumber.ACRO
    crash_check_enabled = False   # (ArduCopter's mode_acro.cpp)
    requires_position = False
    allows_flip = True
    has_manual_throttle = True

    def run(self, fw: ModeVehicle, dt: float) -> None:
        p = fw.params
        t = fw.targets
        mid = p["ACRO_THR_MID"] or fw.cascade.throttle_hover
        throttle = pilot_throttle(fw, mid)
        if not self._flying_on_manual_throttle(fw, throttle):
            return
        rp_rate, y_rate = math.radians(p["ACRO_RP_RATE"]), math.radians(p["ACRO_Y_RATE"])
        roll_in, pitch_in, yaw_in = (fw.rc.stick(p, axis) for axis in ("roll", "pitch", "yaw"))
        rate = [input_expo(roll_in, p["ACRO_RP_EXPO"]) * rp_rate, input_expo(pitch_in, p["ACRO_RP_EXPO"]) * rp_rate,
                input_expo(yaw_in, p["ACRO_Y_EXPO"]) * y_rate]
        trainer = int(p["ACRO_TRAINER"])
        if trainer != TRAINER_OFF:
            e = fw.est
            level = level_rates(fw, limited=trainer == TRAINER_LIMITED)
            if trainer == TRAINER_LIMITED:
                mix = 1.0
            else:
                mix = max(0.0, min(1.0, 1.0 - max(abs(roll_in), abs(pitch_in), abs(yaw_in)))) * e.cos_pitch
            # earth-frame roll/pitch corrections to body rates (euler_rate_to_ang_vel, no yaw part)
            rate[0] += mix * level[0]
            rate[1] += mix * e.cos_roll * level[1]
            rate[2] += mix * -e.sin_roll * level[1]
        t.xy, t.z = XY.RATE, Z.THRUST
        t.rate_frd = (rate[0], rate[1], rate[2])
        t.thrust = throttle
        t.boost = False                      # ACRO: the pilot's throttle without angle boost
        t.yaw = fw.est.yaw
