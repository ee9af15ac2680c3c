"""CIRCLE (7, mode_circle.cpp): circle CIRCLE_RADIUS about a centre ahead at CIRCLE_RATE.
"""

from __future__ import annotations

import math

from autopilot.attitude import wrap_pi
from autopilot.control import XY, Z
from autopilot.modes.base import Mode, ModeVehicle
from autopilot.modes.numbers import ModeNumber
from autopilot.modes.stick import pilot_climb_rate
from autopilot.navigation import CirclePath


class Circle(Mode):
    pilot_climb = True          # ModeCircle::init: set_max_speed_accel_U_cm(-get_pilot_speed_dn(), pilot_speed_up)
    """CIRCLE (7), as ArduCopter: circle a centre CIRCLE_RADIUS ahead of the vehicle at CIRCLE_RATE,
    facing the centre (radius 0: turn on the spot); the throttle stick climbs or descends (centred, or
    no RC: hold the altitude).  Speeds within WPNAV_SPEED and WPNAV_ACCEL.  Not an arming mode."""

    number = ModeNumber.CIRCLE
    is_autopilot = True
    path: CirclePath | None = None
    idle_when_landed = True

    def enter(self, fw: ModeVehicle) -> str | None:
        e = fw.est
        radius = fw.params.scaled("CIRCLE_RADIUS")
        center = (e.x + radius * math.cos(e.yaw), e.y + radius * math.sin(e.yaw))
        xy, _, _, accel, _ = fw.nav_speeds()
        self.path = CirclePath(center, radius, math.radians(fw.params["CIRCLE_RATE"]), xy, accel,
                               start_angle=e.yaw + math.pi)
        self.down = e.z
        return None

    def run(self, fw: ModeVehicle, dt: float) -> None:
        if fw.land_complete:
            return
        path = self.path
        assert path is not None, "CIRCLE run before it was entered"
        (n, e), vel, accel = path.advance(dt)
        climb = pilot_climb_rate(fw)
        self.down -= climb * dt
        t = fw.targets
        t.xy, t.z = XY.POS, Z.POS
        t.pos_ned, t.vel_ned, t.accel_ne = (n, e, self.down), (vel[0], vel[1], -climb), accel
        t.yaw = wrap_pi(path.heading)                    # facing the centre
        t.yaw_rate = path.rate
