"""THROW (18): arm, throw the vehicle into the air, and it catches itself (ArduCopter's mode_throw.cpp).

Entered disarmed only.  Armed ("waiting for throw") the motors stay stopped (THROW_MOT_START 0) or idle
(1), and the vehicle never auto-disarms.  A throw is detected as ModeThrow::throw_detected: moving faster
than 5 m/s or in free fall (earth-frame specific force above -0.25 g), climbing (THROW_TYPE 0) or falling
(1) faster than 0.5 m/s, the accelerometer under 1 g (released), confirmed by the vertical speed falling
2.5 m/s within 0.5 s.  Then: "throw detected - uprighting" (level at half throttle, no angle boost) until
within 30 deg of level; "uprighted - controlling height" (level, holding 3 m above that height, 1 m below
for a drop) until within 0.5 m of it; "height achieved - controlling position" (holding where it is) and,
within 0.5 m, THROW_NEXTMODE if it is AUTO, GUIDED, RTL, LAND, BRAKE or LOITER.  SIM_SHOVE_* throws the
simulated vehicle, as in ArduPilot's autotest.
"""

from __future__ import annotations

import math
from enum import Enum

from autopilot.control import XY, Z
from autopilot.estimator import GRAVITY
from autopilot.modes.base import Mode, ModeVehicle
from autopilot.modes.numbers import ModeNumber, ModeReason
from autopilot.severity import SEV_INFO

HIGH_SPEED = 5.0                 # THROW_HIGH_SPEED [m/s]


VERTICAL_SPEED = 0.5             # THROW_VERTICAL_SPEED [m/s]


CONFIRM_US = 500_000


CONFIRM_DROP = 2.5               # [m/s] of vertical speed lost within CONFIRM_US


UPRIGHT_COS = 0.866              # rotMat.c.z: within 30 deg of level
CLIMB_ABOVE, DROP_BELOW = 3.0, 1.0
HEIGHT_OK, POSITION_OK = 0.5, 0.5


NEXT_MODES = (ModeNumber.AUTO, ModeNumber.GUIDED, ModeNumber.RTL, ModeNumber.LAND, ModeNumber.BRAKE, ModeNumber.LOITER)
class ThrowStage(Enum):
    """ModeThrow's ThrowModeStage."""
    DISARMED = "disarmed"            # Throw_Disarmed
    DETECTING = "detecting"          # Throw_Detecting: armed, waiting for the throw
    UPRIGHTING = "uprighting"        # Throw_Uprighting
    HGT_STABILISE = "height"         # Throw_HgtStabilise
    POSHOLD = "poshold"              # Throw_PosHold


DISARMED, DETECTING, UPRIGHTING, HGT_STABILISE, POSHOLD = tuple(ThrowStage)


class Throw(Mode):
    number = ModeNumber.THROW
    crash_check_enabled = False   # (ArduCopter's mode_throw.cpp)
    allows_arming = True
    auto_disarm = False              # Copter::auto_disarm_check leaves THROW alone

    def enter(self, fw: ModeVehicle) -> str | None:
        if fw.armed:
            return ""                # "Mode change to THROW failed: init failed"
        self.stage = DISARMED
        self._logged_stage: ThrowStage | None = None
        self._logged_us = 0
        self.next_attempted = False
        self.free_fall_us = -CONFIRM_US - 1
        self.free_fall_vz_up = 0.0
        return None

    def motors_stopped(self, fw: ModeVehicle) -> bool:
        return self.stage in (DISARMED, DETECTING) and not fw.params["THROW_MOT_START"]

    def _detected(self, fw: ModeVehicle) -> bool:
        e = fw.est
        if not fw.ekf_ready:
            return False
        vz_up = -e.vz
        high_speed = math.sqrt(e.vx * e.vx + e.vy * e.vy + e.vz * e.vz) > HIGH_SPEED
        drop = fw.params["THROW_TYPE"] == 1
        changing_height = vz_up < -VERTICAL_SPEED if drop else vz_up > VERTICAL_SPEED
        free_falling = e.az - GRAVITY > -0.25 * GRAVITY        # earth-frame specific force, down
        released = math.sqrt(sum(a * a for a in e.accel_frd)) < GRAVITY
        if (free_falling or high_speed) and changing_height and released \
                and fw.time_us - self.free_fall_us > CONFIRM_US:
            self.free_fall_us, self.free_fall_vz_up = fw.time_us, vz_up
        return fw.time_us - self.free_fall_us < CONFIRM_US and vz_up - self.free_fall_vz_up < -CONFIRM_DROP

    def _log(self, fw: ModeVehicle) -> None:
        """THRO (ModeThrow::run's log, 10 Hz or on a stage change)."""
        if not fw.logger.open or (self.stage == self._logged_stage and fw.time_us - self._logged_us < 100_000):
            return
        self._logged_stage, self._logged_us = self.stage, fw.time_us
        e = fw.est
        order = (DISARMED, DETECTING, UPRIGHTING, HGT_STABILISE, POSHOLD)
        n = order.index(self.stage)
        speed = math.sqrt(e.vx * e.vx + e.vy * e.vy + e.vz * e.vz)
        accel = math.sqrt(sum(a * a for a in e.accel_frd))
        fw.logger.record("THRO", fw.time_us, n, speed, -e.vz, accel, e.az - GRAVITY, int(n > 1), int(n > 2),
                         int(n > 3), 0)

    def run(self, fw: ModeVehicle, dt: float) -> None:
        self._run(fw, dt)
        if fw.mode is self:
            self._log(fw)

    def _run(self, fw: ModeVehicle, dt: float) -> None:
        e, t = fw.est, fw.targets
        alt = -e.z
        if not fw.armed:
            self.stage = DISARMED
        elif self.stage == DISARMED:
            fw.statustext(SEV_INFO, "waiting for throw")
            self.stage = DETECTING
        elif self.stage == DETECTING and self._detected(fw):
            fw.statustext(SEV_INFO, "throw detected - uprighting")
            self.stage = UPRIGHTING
            fw.land_complete = False
        elif self.stage == UPRIGHTING and e.cos_roll * e.cos_pitch > UPRIGHT_COS:
            fw.statustext(SEV_INFO, "uprighted - controlling height")
            self.stage = HGT_STABILISE
            self.alt_target = alt - DROP_BELOW if fw.params["THROW_TYPE"] == 1 else alt + CLIMB_ABOVE
            self.climb = max(-e.vz, 0.0)         # going up: that speed at first; going down: a hard stop
        elif self.stage == HGT_STABILISE and self.alt_target - alt < HEIGHT_OK:
            fw.statustext(SEV_INFO, "height achieved - controlling position")
            self.stage = POSHOLD
            self.hold_xy = (e.x, e.y)
        elif self.stage == POSHOLD and math.hypot(t.pos_ned[0] - e.x, t.pos_ned[1] - e.y) < POSITION_OK:
            if not self.next_attempted:
                self.next_attempted = True
                nxt = int(fw.params["THROW_NEXTMODE"])
                if nxt in NEXT_MODES:
                    fw.set_mode(nxt, ModeReason.THROW_COMPLETE)
                    if fw.mode is not self:
                        return
        if self.stage in (DISARMED, DETECTING):
            t.hold((e.x, e.y, e.z), e.yaw)        # the attitude controller kept reset to the current heading
            return
        t.yaw_rate = 0.0
        if self.stage == UPRIGHTING:
            t.xy, t.z = XY.ANGLE, Z.THRUST
            t.roll = t.pitch = 0.0
            t.thrust, t.boost = 0.5, False
            return
        t.z = Z.POS
        t.boost = True
        if self.stage == HGT_STABILISE:
            # the climb it had fades into the hold (set_alt_target_from_climb_rate_ff with a zero climb rate)
            self.climb = max(0.0, self.climb - fw.params.scaled("BRAKE_DECEL") * dt)
            t.xy = XY.ANGLE
            t.roll = t.pitch = 0.0
            t.pos_ned = (e.x, e.y, -self.alt_target)
            t.vel_ned = (0.0, 0.0, -self.climb)
        else:
            t.xy = XY.POS
            t.pos_ned = (self.hold_xy[0], self.hold_xy[1], -self.alt_target)
            t.vel_ned = (0.0, 0.0, 0.0)
            t.accel_ne = (0.0, 0.0)
