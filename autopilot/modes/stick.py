"""What the sticks ask for, as ArduCopter's Mode helpers (get_pilot_desired_lean_angles, _yaw_rate,
_climb_rate, _throttle), and the base of the modes flown with them.
"""

from __future__ import annotations

import math

from autopilot.attitude import wrap_pi
from autopilot.control import XY, Z
from autopilot.modes.base import Mode, ModeVehicle
from autopilot.position import pilot_speeds
from autopilot.rc import mapped_channel


def pilot_yaw_rate(fw: ModeVehicle) -> float:
    """The yaw stick's rate [rad/s] (PILOT_Y_RATE at full stick)."""
    return fw.rc.stick(fw.params, "yaw") * math.radians(fw.params["PILOT_Y_RATE"])


def turn(fw: ModeVehicle, rate: float, dt: float) -> None:
    """Integrate a yaw rate [rad/s] into the heading target, fed forward."""
    t = fw.targets
    t.yaw = wrap_pi(t.yaw + rate * dt)
    t.yaw_rate = rate


def pilot_yaw(fw: ModeVehicle, dt: float) -> None:
    """Integrate the yaw stick into the heading target."""
    turn(fw, pilot_yaw_rate(fw), dt)


def pilot_lean(fw: ModeVehicle) -> tuple[float, float]:
    lean = math.radians(fw.params.scaled("ANGLE_MAX"))
    return fw.rc.stick(fw.params, "roll") * lean, fw.rc.stick(fw.params, "pitch") * lean


def pilot_climb_rate(fw: ModeVehicle) -> float:
    """Climb rate [m/s, up positive] from the throttle stick; 0 with no RC input."""
    p = fw.params
    if not fw.rc.throttle_present(p):
        return 0.0
    thr = fw.rc.stick(p, "throttle")
    ch = mapped_channel(p, "throttle")
    span = p[f"RC{ch}_MAX"] - p[f"RC{ch}_MIN"]
    dz = p["THR_DZ"] / max(1.0, span)
    up, down = pilot_speeds(p)
    if thr > 0.5 + dz:
        return up * (thr - 0.5 - dz) / (0.5 - dz)
    if thr < 0.5 - dz:
        return -down * (0.5 - dz - thr) / (0.5 - dz)
    return 0.0


def pilot_throttle(fw: ModeVehicle, mid: float) -> float:
    """Copter::get_pilot_desired_throttle: the throttle stick through an expo curve putting mid stick at
    ``mid`` (the hover throttle)."""
    p = fw.params
    thr = fw.rc.stick(p, "throttle") if fw.rc.throttle_present(p) else 0.0
    expo = max(-0.5, min(1.0, -(mid - 0.5) / 0.375))
    return thr * (1.0 - expo) + expo * thr * thr * thr


class StickMode(Mode):
    allows_arming = True
    pilot_climb = True
    hold_xy: tuple[float, float] | None = None   # the horizontal position held (LOITER, POSHOLD)
    hold: float | None = None                     # the altitude held with the throttle centred [m, down]
    idle_when_landed = True       # disarmed: no throttle takes off (the modes that filter sticks say False)

    def arming_allowed(self, fw: ModeVehicle) -> bool:
        return True

    def enter(self, fw: ModeVehicle) -> str | None:
        t = fw.targets
        t.yaw, t.yaw_rate = fw.est.yaw, 0.0
        self.hold = None
        return None

    def throttle_check(self, fw: ModeVehicle) -> str | None:
        """ArduCopter refuses to arm with the throttle up."""
        if fw.rc.throttle_raised(fw.params):
            return "Arm: Throttle too high"
        return None

    @staticmethod
    def _flying_on_manual_throttle(fw: ModeVehicle, throttle: float) -> bool:
        """Manual-throttle modes: landed, the pilot takes off by raising the throttle past 80 % of hover."""
        if fw.land_complete:
            if not (fw.armed and throttle > 0.8 * fw.cascade.throttle_hover):
                return False
            fw.land_complete = False
        return True

    def _hold_xy(self, fw: ModeVehicle) -> None:
        """Hold the horizontal position ``self.hold_xy``, keeping the vertical target as it is."""
        t = fw.targets
        hold = self.hold_xy
        assert hold is not None, "holding no position"
        t.xy = XY.POS
        t.pos_ned = (hold[0], hold[1], t.pos_ned[2])
        t.vel_ned = (0.0, 0.0, t.vel_ned[2])
        t.accel_ne = (0.0, 0.0)

    def _hold_altitude_when_centred(self, fw: ModeVehicle) -> None:
        """With the throttle in its dead zone, hold the altitude where the climb stopped."""
        t = fw.targets
        if t.vel_ned[2] == 0.0:
            if self.hold is None:
                self.hold = fw.est.z
            t.z = Z.POS
            t.pos_ned = (t.pos_ned[0], t.pos_ned[1], self.hold)
        else:
            self.hold = None

    def _climb(self, fw: ModeVehicle) -> None:
        t = fw.targets
        climb = pilot_climb_rate(fw)
        if fw.land_complete:
            if climb > 0.0 and fw.armed:
                fw.land_complete = False          # the pilot takes off
            else:
                return
        t.z = Z.VEL
        t.vel_ned = (t.vel_ned[0], t.vel_ned[1], -climb)
