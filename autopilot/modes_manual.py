"""Stick-driven modes: STABILIZE (0), ALT_HOLD (2), LOITER (5), POSHOLD (16), and CIRCLE (7), whose
altitude the throttle stick moves.

The pilot is RC input from the ground station (:mod:`autopilot.rc`).  Roll and
pitch sticks command lean angles up to ANGLE_MAX (LOITER: a velocity up to
LOIT_SPEED), the yaw stick a yaw rate up to PILOT_Y_RATE, and the throttle
either thrust (STABILIZE: mid stick = hover) or a climb rate up to
PILOT_SPEED_UP / PILOT_SPEED_DN outside a THR_DZ dead zone around mid stick.
With the sticks centred the vehicle holds its attitude (STABILIZE), altitude
(ALT_HOLD) or position (LOITER, POSHOLD).
"""

from __future__ import annotations

import math

from autopilot.attitude import wrap_pi
from autopilot.modes import Mode, _Stopper
from autopilot.navigation import CirclePath


def pilot_yaw_rate(fw) -> float:
    """The yaw stick's rate [rad/s] (PILOT_Y_RATE at full stick)."""
    return fw.rc.stick(fw.params, "yaw") * math.radians(fw.params["PILOT_Y_RATE"])


def turn(fw, rate: float, dt: float) -> None:
    """Integrate a yaw rate [rad/s] into the heading target, fed forward."""
    t = fw.targets
    t.yaw = wrap_pi(t.yaw + rate * dt)
    t.yaw_rate = rate


def pilot_yaw(fw, dt: float) -> None:
    """Integrate the yaw stick into the heading target."""
    turn(fw, pilot_yaw_rate(fw), dt)


def pilot_lean(fw) -> tuple[float, float]:
    lean = math.radians(fw.params["ANGLE_MAX"] * 0.01)
    return fw.rc.stick(fw.params, "roll") * lean, fw.rc.stick(fw.params, "pitch") * lean


def pilot_climb_rate(fw) -> float:
    """Climb rate [m/s, up positive] from the throttle stick; 0 with no RC input."""
    p = fw.params
    if not fw.rc.throttle_present(p):
        return 0.0
    thr = fw.rc.stick(p, "throttle")
    span = fw.params[f"RC{int(p['RCMAP_THROTTLE'])}_MAX"] - fw.params[f"RC{int(p['RCMAP_THROTTLE'])}_MIN"]
    dz = p["THR_DZ"] / max(1.0, span)
    up = p["PILOT_SPEED_UP"] * 0.01
    down = (p["PILOT_SPEED_DN"] or p["PILOT_SPEED_UP"]) * 0.01
    if thr > 0.5 + dz:
        return up * (thr - 0.5 - dz) / (0.5 - dz)
    if thr < 0.5 - dz:
        return -down * (0.5 - dz - thr) / (0.5 - dz)
    return 0.0


def pilot_throttle(fw, mid: float) -> float:
    """Copter::get_pilot_desired_throttle: the throttle stick through an expo curve putting mid stick at
    ``mid`` (the hover throttle)."""
    p = fw.params
    thr = fw.rc.stick(p, "throttle") if fw.rc.throttle_present(p) else 0.0
    expo = max(-0.5, min(1.0, -(mid - 0.5) / 0.375))
    return thr * (1.0 - expo) + expo * thr * thr * thr


class _StickMode(Mode):
    allows_arming = True
    idle_when_landed = True       # disarmed: no throttle takes off (the modes that filter sticks say False)

    def arming_allowed(self, fw) -> bool:
        return True

    def enter(self, fw) -> str | None:
        t = fw.targets
        t.yaw, t.yaw_rate = fw.est.yaw, 0.0
        self.hold = None
        return None

    def throttle_check(self, fw) -> str | None:
        """ArduCopter refuses to arm with the throttle up."""
        if fw.rc.throttle_raised(fw.params):
            return "Arm: Throttle too high"
        return None

    @staticmethod
    def _flying_on_manual_throttle(fw, throttle: float) -> bool:
        """Manual-throttle modes: landed, the pilot takes off by raising the throttle past 80 % of hover."""
        if fw.land_complete:
            if not (fw.armed and throttle > 0.8 * fw.cascade.throttle_hover):
                return False
            fw.land_complete = False
        return True

    def _hold_xy(self, fw) -> None:
        """Hold the horizontal position ``self.hold_xy``, keeping the vertical target as it is."""
        t = fw.targets
        t.xy = "pos"
        t.pos_ned = (self.hold_xy[0], self.hold_xy[1], t.pos_ned[2])
        t.vel_ned = (0.0, 0.0, t.vel_ned[2])
        t.accel_ne = (0.0, 0.0)

    def _hold_altitude_when_centred(self, fw) -> None:
        """With the throttle in its dead zone, hold the altitude where the climb stopped."""
        t = fw.targets
        if t.vel_ned[2] == 0.0:
            if self.hold is None:
                self.hold = fw.est.z
            t.z = "pos"
            t.pos_ned = (t.pos_ned[0], t.pos_ned[1], self.hold)
        else:
            self.hold = None

    def _climb(self, fw) -> None:
        t = fw.targets
        climb = pilot_climb_rate(fw)
        if fw.land_complete:
            if climb > 0.0 and fw.armed:
                fw.land_complete = False          # the pilot takes off
            else:
                return
        t.z = "vel"
        t.vel_ned = (t.vel_ned[0], t.vel_ned[1], -climb)


class Stabilize(_StickMode):
    """STABILIZE (0): sticks to lean angles and yaw rate, throttle stick to throttle (mid stick = hover)."""

    number, name = 0, "STABILIZE"
    requires_position = False
    has_manual_throttle = True
    allows_flip = True

    def run(self, fw, dt: float) -> None:
        roll, pitch = pilot_lean(fw)
        self._fly(fw, roll, pitch, pilot_yaw_rate(fw), pilot_throttle(fw, fw.cascade.throttle_hover), dt)

    def _fly(self, fw, roll: float, pitch: float, yaw_rate: float, thrust: float, dt: float) -> None:
        """Lean angles, a yaw rate and the throttle out as they are (the pilot raising it takes off)."""
        if not self._flying_on_manual_throttle(fw, thrust):
            return
        t = fw.targets
        t.xy, t.z = "angle", "thrust"
        t.roll, t.pitch = roll, pitch
        t.thrust = thrust
        t.boost = True
        turn(fw, yaw_rate, dt)


class AltHold(_StickMode):
    """ALT_HOLD (2): sticks to lean angles, throttle to climb rate; centred throttle holds altitude."""

    number, name = 2, "ALT_HOLD"
    requires_position = False
    allows_flip = True

    def run(self, fw, dt: float) -> None:
        self._climb(fw)
        if fw.land_complete:
            return
        t = fw.targets
        t.xy = "angle"
        t.roll, t.pitch = pilot_lean(fw)
        self._hold_altitude_when_centred(fw)
        pilot_yaw(fw, dt)


class Loiter(_StickMode):
    """LOITER (5): sticks to horizontal velocity (LOIT_SPEED), released sticks brake and hold position."""

    number, name = 5, "LOITER"

    def enter(self, fw) -> str | None:
        super().enter(fw)
        self.vel = [fw.est.vx, fw.est.vy]
        self.hold_xy = None
        self.hold = None
        return None

    def run(self, fw, dt: float) -> None:
        self._climb(fw)
        if fw.land_complete:
            return
        t = fw.targets
        p = fw.params
        speed = p["LOIT_SPEED"] * 0.01
        fwd = -fw.rc.stick(p, "pitch") * speed
        right = fw.rc.stick(p, "roll") * speed
        cy, sy = fw.est.cos_yaw, fw.est.sin_yaw
        want = (cy * fwd - sy * right, sy * fwd + cy * right)
        step = p["LOIT_ACC_MAX"] * 0.01 * dt
        for i in (0, 1):
            self.vel[i] += max(-step, min(step, want[i] - self.vel[i]))
        moving = any(abs(v) > 1e-3 for v in self.vel) or any(want)
        if moving:
            self.hold_xy = None
            t.xy = "vel"
            t.vel_ned = (self.vel[0], self.vel[1], t.vel_ned[2])
            t.accel_ne = (0.0, 0.0)
        else:
            self.vel = [0.0, 0.0]
            if self.hold_xy is None:
                self.hold_xy = (fw.est.x, fw.est.y)
            self._hold_xy(fw)
        self._hold_altitude_when_centred(fw)
        pilot_yaw(fw, dt)


class PosHold(_StickMode):
    """POSHOLD (16): sticks to lean angles; released sticks brake (BRAKE_DECEL) and hold position."""

    number, name = 16, "POSHOLD"

    def enter(self, fw) -> str | None:
        super().enter(fw)
        self.stopper = None
        self.hold_xy = (fw.est.x, fw.est.y)
        return None

    def run(self, fw, dt: float) -> None:
        self._climb(fw)
        if fw.land_complete:
            return
        t = fw.targets
        roll, pitch = pilot_lean(fw)
        climb_vel = t.vel_ned[2]
        if roll or pitch:
            self.stopper, self.hold_xy = None, None
            t.xy = "angle"
            t.roll, t.pitch = roll, pitch
        elif self.hold_xy is None:
            if self.stopper is None:
                self.stopper = _Stopper(fw, fw.params["BRAKE_DECEL"] * 0.01)
                self.stopper.vel[2] = 0.0
            speed = math.hypot(*self.stopper.vel[:2])
            new = max(0.0, speed - self.stopper.decel * dt)
            scale = new / speed if speed > 1e-6 else 0.0
            self.stopper.vel = [self.stopper.vel[0] * scale, self.stopper.vel[1] * scale, 0.0]
            t.xy = "vel"
            t.vel_ned = (self.stopper.vel[0], self.stopper.vel[1], climb_vel)
            if new == 0.0:
                self.hold_xy = (fw.est.x, fw.est.y)
        else:
            self._hold_xy(fw)
        self._hold_altitude_when_centred(fw)
        pilot_yaw(fw, dt)


class Circle(Mode):
    """CIRCLE (7), as ArduCopter: circle a centre CIRCLE_RADIUS ahead of the vehicle at CIRCLE_RATE,
    facing the centre (radius 0: turn on the spot); the throttle stick climbs or descends (centred, or
    no RC: hold the altitude).  Speeds within WPNAV_SPEED and WPNAV_ACCEL.  Not an arming mode."""

    number, name, autonomous = 7, "CIRCLE", True
    idle_when_landed = True

    def enter(self, fw) -> str | None:
        e = fw.est
        radius = fw.params["CIRCLE_RADIUS"] * 0.01
        center = (e.x + radius * math.cos(e.yaw), e.y + radius * math.sin(e.yaw))
        xy, _, _, accel, _ = fw.nav_speeds()
        self.path = CirclePath(center, radius, math.radians(fw.params["CIRCLE_RATE"]), xy, accel,
                               start_angle=e.yaw + math.pi)
        self.down = e.z
        return None

    def run(self, fw, dt: float) -> None:
        if fw.land_complete:
            return
        path = self.path
        (n, e), vel, accel = path.advance(dt)
        climb = pilot_climb_rate(fw)
        self.down -= climb * dt
        t = fw.targets
        t.xy = t.z = "pos"
        t.pos_ned, t.vel_ned, t.accel_ne = (n, e, self.down), (vel[0], vel[1], -climb), accel
        t.yaw = wrap_pi(path.heading)                    # facing the centre
        t.yaw_rate = path.rate


def make_stick_modes() -> list[Mode]:
    return [Stabilize(), AltHold(), Loiter(), PosHold(), Circle()]
