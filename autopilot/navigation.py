"""Path shaping for position targets (ArduCopter's WPNAV / PSC limits).

A position target is not handed to the position controller as a step: a
kinematic reference moves from where the vehicle was towards the target along
a straight line.  Its speed along the line follows ArduPilot's square-root
controller on the remaining distance (linear near the end, sqrt(2 a d)
further away), capped at the cruise speed; its acceleration is limited by
WPNAV_ACCEL / WPNAV_ACCEL_Z so the reference arrives at rest with an exponential tail.  The
controller tracks the reference position with the reference velocity and
acceleration as feed-forward, so long moves are flown at the limit speed and
short ones arrive without overshoot.  Each limit applies to its own component
of the motion (horizontal or vertical) along the line.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from autopilot import core
from autopilot.core import sqrt_controller  # noqa: F401 - ArduPilot's, for the modes (one copy: the core's)

__all__ = ["CirclePath", "Descent", "NavSpeeds", "StraightLinePath", "component_limit", "descent_speeds",
           "sqrt_controller"]
from autopilot.params import ParamSource

#: DO_CHANGE_SPEED speed type (param1) -> which path speed it sets: 0 airspeed and 1 ground speed are
#: horizontal, 2 climb, 3 descent.
SPEED_KINDS = {0: "xy", 1: "xy", 2: "up", 3: "dn"}


def component_limit(unit: Vec3, horizontal: float, up: float, down: float) -> float:
    horiz = math.hypot(unit[0], unit[1])
    limits = []
    if horiz > 1e-9:
        limits.append(horizontal / horiz)
    if unit[2] < -1e-9:
        limits.append(up / -unit[2])
    elif unit[2] > 1e-9:
        limits.append(down / unit[2])
    return min(limits) if limits else horizontal


Vec3 = tuple[float, float, float]
#: (speed_xy, speed_up, speed_dn [m/s], accel_xy, accel_z [m/s^2]): what a path is flown at (Firmware.nav_speeds)
NavSpeeds = tuple[float, float, float, float, float]


class StraightLinePath:
    """The reference along a straight line (see the module's docstring), its values laid out as the flight
    core's (:data:`autopilot.core.PATH_LEN` values ``q``, offsets ``autopilot.core.Q_*``) so that
    :func:`autopilot.core.path_advance` -- the one copy of the arithmetic -- moves it here and, while the
    flight core flies the path, there (:meth:`autopilot.modes.Mode.wake`)."""

    __slots__ = ("q",)

    def __init__(self, start: Vec3, end: Vec3, speed_xy: float, speed_up: float, speed_dn: float, accel_xy: float,
                 accel_z: float, initial_speed: float = 0.0, p: float = 2.0, end_speed: float = 0.0,
                 jerk_xy: float = 0.0):
        """``start``/``end`` NED [m]; speeds [m/s] and accelerations [m/s^2] > 0; ``p`` [1/s] is the
        square-root controller's gain (the time constant of the final approach is 1/p); ``end_speed``
        [m/s] is the speed to pass the end at (waypoints flown through), 0 to stop there; ``jerk_xy``
        [m/s^3], above 0, shapes a line with a horizontal part jerk-limited (GUIDED's position targets:
        PSC_JERK_XY), ``p`` then the jerk over the acceleration, as AC_PosControl's."""
        q = self.q = [0.0] * core.PATH_LEN
        d = (end[0] - start[0], end[1] - start[1], end[2] - start[2])
        length = math.sqrt(d[0] ** 2 + d[1] ** 2 + d[2] ** 2)
        q[core.Q_START:core.Q_START + 3] = (float(start[0]), float(start[1]), float(start[2]))
        q[core.Q_END:core.Q_END + 3] = (float(end[0]), float(end[1]), float(end[2]))
        q[core.Q_LENGTH] = length
        q[core.Q_P] = p
        if not length < 1e-9:
            unit = (d[0] / length, d[1] / length, d[2] / length)
            q[core.Q_UNIT:core.Q_UNIT + 3] = unit
            q[core.Q_SPEED_MAX] = component_limit(unit, speed_xy, speed_up, speed_dn)
            q[core.Q_ACCEL_MAX] = component_limit(unit, accel_xy, accel_z, accel_z)
            if jerk_xy > 0.0 and accel_xy > 0.0 and math.hypot(unit[0], unit[1]) > 0.1:   # (vertical: thrust follows)
                q[core.Q_JERK] = jerk_xy
                q[core.Q_P] = jerk_xy / accel_xy
        speed_max = q[core.Q_SPEED_MAX]
        q[core.Q_END_SPEED] = min(max(0.0, end_speed), speed_max)
        q[core.Q_V] = max(0.0, min(initial_speed, speed_max))
        q[core.Q_POS:core.Q_POS + 3] = q[core.Q_START:core.Q_START + 3]   # (the reference, until advanced)

    start = property(lambda self: tuple(self.q[core.Q_START:core.Q_START + 3]))
    end = property(lambda self: tuple(self.q[core.Q_END:core.Q_END + 3]))
    unit = property(lambda self: tuple(self.q[core.Q_UNIT:core.Q_UNIT + 3]))
    length = property(lambda self: self.q[core.Q_LENGTH])
    accel_max = property(lambda self: self.q[core.Q_ACCEL_MAX])
    p = property(lambda self: self.q[core.Q_P])
    end_speed = property(lambda self: self.q[core.Q_END_SPEED])
    s = property(lambda self: self.q[core.Q_S], doc="distance travelled along the line [m]")
    v = property(lambda self: self.q[core.Q_V], doc="speed along the line [m/s]")
    a = property(lambda self: self.q[core.Q_A], doc="acceleration along the line [m/s^2]")
    accel = property(lambda self: tuple(self.q[core.Q_ACCEL:core.Q_ACCEL + 3]),
                     doc="the reference's acceleration, NED [m/s^2]")

    @property
    def speed_max(self) -> float:
        return self.q[core.Q_SPEED_MAX]

    @speed_max.setter
    def speed_max(self, value: float) -> None:
        self.q[core.Q_SPEED_MAX] = value

    @property
    def paused(self) -> bool:
        """AC_WPNav::set_pause: slow to a stop on the line, hold there."""
        return self.q[core.Q_PAUSED] != 0.0

    @paused.setter
    def paused(self, value: bool) -> None:
        self.q[core.Q_PAUSED] = 1.0 if value else 0.0

    @property
    def done(self) -> bool:
        """The reference has reached the end: passed it, or -- a jerk-limited line stopping there, whose
        reference passes the end and comes back (GUIDED's) -- arrived."""
        q = self.q
        if q[core.Q_JERK] > 0.0 and q[core.Q_END_SPEED] <= 0.0:
            return self.arrived()
        return bool(self.s >= self.length)

    def near_end(self) -> bool:
        """The reference is at the end, or so close that the next advance may put it there."""
        return bool(core.path_arriving(self.q, 0))

    def arrived(self) -> bool:
        """The reference is at the end (advance() keeps it there, at the end speed)."""
        q = self.q
        return self.near_end() and (abs(q[core.Q_V]) <= core.ARRIVED_MPS or q[core.Q_END_SPEED] > 0.0)

    def advance(self, dt: float) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
        """Move the reference by ``dt``; return (position NED, velocity NED)."""
        q = self.q
        core.path_advance(q, 0, dt)
        return ((q[core.Q_POS], q[core.Q_POS + 1], q[core.Q_POS + 2]),
                (q[core.Q_VEL], q[core.Q_VEL + 1], q[core.Q_VEL + 2]))


class TargetTrack:
    """GUIDED's moving targets: a position moving at a velocity (``posvel``: SET_POSITION_TARGET_* with
    position and velocity) or a velocity changing at an acceleration (velocity and acceleration targets), its
    values laid out as a path's (``q``: Q_POS, Q_VEL, Q_ACCEL) so that :func:`autopilot.core.track_advance` --
    the one copy of the arithmetic -- moves it here and, while the flight core flies for the mode, there."""

    __slots__ = ("q", "posvel")

    def __init__(self, posvel: bool, pos: Vec3, vel: Vec3, accel: Vec3 = (0.0, 0.0, 0.0)):
        q = self.q = [0.0] * core.PATH_LEN
        self.posvel = posvel
        q[core.Q_POS:core.Q_POS + 3] = (float(pos[0]), float(pos[1]), float(pos[2]))
        q[core.Q_VEL:core.Q_VEL + 3] = (float(vel[0]), float(vel[1]), float(vel[2]))
        q[core.Q_ACCEL:core.Q_ACCEL + 3] = (float(accel[0]), float(accel[1]), float(accel[2]))

    @property
    def pos(self) -> Vec3:
        q = self.q
        return (q[core.Q_POS], q[core.Q_POS + 1], q[core.Q_POS + 2])

    @property
    def vel(self) -> Vec3:
        q = self.q
        return (q[core.Q_VEL], q[core.Q_VEL + 1], q[core.Q_VEL + 2])

    @property
    def accel(self) -> Vec3:
        q = self.q
        return (q[core.Q_ACCEL], q[core.Q_ACCEL + 1], q[core.Q_ACCEL + 2])

    def advance(self, dt: float) -> None:
        core.track_advance(self.q, 0, self.posvel, dt)


class AttitudeTarget:
    """GUIDED's attitude target (SET_ATTITUDE_TARGET): the angles, the body rates that move them (or none),
    the climb rate, laid out as the flight core's (``q``: ``autopilot.core.AT_*``) so that
    :func:`autopilot.core.attitude_advance` -- the one copy of the arithmetic -- moves it here and, while the
    flight core flies for the mode, there."""

    __slots__ = ("q",)

    def __init__(self, angles: Vec3, rates: Vec3 | None, climb_rate: float):
        q = self.q = [0.0] * core.PATH_LEN
        q[core.AT_ANGLES:core.AT_ANGLES + 3] = (float(angles[0]), float(angles[1]), float(angles[2]))
        if rates is not None:
            q[core.AT_ROTATING] = 1.0
            q[core.AT_RATES:core.AT_RATES + 3] = (float(rates[0]), float(rates[1]), float(rates[2]))
        q[core.AT_CLIMB] = float(climb_rate)

    @property
    def angles(self) -> Vec3:
        """Roll, pitch, yaw [rad]."""
        q = self.q
        return (q[core.AT_ANGLES], q[core.AT_ANGLES + 1], q[core.AT_ANGLES + 2])

    @property
    def rotating(self) -> bool:
        """The body rates move the angles."""
        return self.q[core.AT_ROTATING] != 0.0

    @property
    def climb_rate(self) -> float:
        """[m/s, up]"""
        return self.q[core.AT_CLIMB]

    @property
    def lean_targets(self) -> tuple[float, float]:
        """The roll and pitch targets, within the lean limit [rad]."""
        return (self.q[core.AT_LEAN_T], self.q[core.AT_LEAN_T + 1])

    @property
    def yaw_rate(self) -> float:
        """The yaw rate fed forward [rad/s] (the body rate's, when rotating)."""
        return self.q[core.AT_RATES + 2] if self.rotating else 0.0

    def advance(self, dt: float, lean: float) -> None:
        """Move the angles by ``dt`` at the body rates; the roll and pitch targets within ``lean`` [rad]."""
        self.q[core.AT_LEAN] = lean
        core.attitude_advance(self.q, 0, dt)


class Descent(NamedTuple):
    """A landing descent over ``hold_xy`` [m, local NE] (:func:`autopilot.modes.descend`), for the flight
    core to fly at the mode's turns (:meth:`autopilot.modes.Mode.wake`)."""
    hold_xy: tuple[float, float]


def descent_speeds(params: ParamSource) -> tuple[float, float, float]:
    """The landing descent's speed above LAND_ALT_LOW (LAND_SPEED_HIGH, or WPNAV_SPEED_DN if 0) [m/s],
    LAND_ALT_LOW [m] and the speed below it (LAND_SPEED) [m/s]: :func:`autopilot.core.descent_speed`'s."""
    high = params.scaled("LAND_SPEED_HIGH") or params.scaled("WPNAV_SPEED_DN")
    return high, params.scaled("LAND_ALT_LOW"), params.scaled("LAND_SPEED")


class CirclePath:
    """ArduCopter's AC_Circle: a reference moving round ``center_ne`` [m, local NE] at ``radius`` [m].

    Angles are bearings from the centre (0 north, clockwise positive, so a positive ``rate`` [rad/s]
    circles clockwise seen from above).  The angular speed ramps from ``initial_rate`` to ``rate`` at the
    angular acceleration ``accel_max / radius`` and is capped so that the speed stays within ``speed_max``
    [m/s] and the centripetal acceleration within ``accel_max`` [m/s^2].  With radius 0 the reference
    stays on the centre and only ``angle`` turns (ArduCopter's panorama).
    """

    def __init__(self, center_ne: tuple[float, float], radius: float, rate: float, speed_max: float, accel_max: float,
                 start_angle: float, initial_rate: float = 0.0):
        if not radius >= 0.0:
            raise ValueError(f"circle radius must be >= 0, got {radius!r}")
        self.center = (float(center_ne[0]), float(center_ne[1]))
        self.radius = radius
        limit = abs(rate)
        if radius > 0.0:
            limit = min(limit, speed_max / radius, math.sqrt(max(accel_max, 0.0) / radius))
        self.rate_target = math.copysign(limit, rate)
        self.angular_accel = accel_max / radius if radius > 0.0 else math.radians(30.0)
        self.rate = max(-limit, min(limit, initial_rate))
        self.angle = start_angle
        self.angle_total = 0.0            # how far round it has gone [rad], signed with the direction

    @property
    def heading(self) -> float:
        """The yaw [rad] that faces the centre from the reference (radius 0: the turning bearing)."""
        return self.angle + math.pi if self.radius > 0.0 else self.angle

    def point(self, angle: float) -> tuple[float, float]:
        return self.center[0] + self.radius * math.cos(angle), self.center[1] + self.radius * math.sin(angle)

    def advance(self, dt: float) -> tuple[tuple[float, float], tuple[float, float], tuple[float, float]]:
        """Step ``dt`` [s]; returns the reference (position NE, velocity NE, acceleration NE)."""
        step = self.angular_accel * dt
        previous = self.rate
        self.rate += max(-step, min(step, self.rate_target - self.rate))
        alpha = (self.rate - previous) / dt if dt > 0.0 else 0.0
        self.angle += self.rate * dt
        self.angle_total += self.rate * dt
        c, s, r, w = math.cos(self.angle), math.sin(self.angle), self.radius, self.rate
        vel = (-r * w * s, r * w * c)
        accel = (-r * w * w * c - r * alpha * s, -r * w * w * s + r * alpha * c)
        return self.point(self.angle), vel, accel


#: what the flight core can fly for a mode (autopilot.modes.base.ModeWake.path)
CoreProgram = StraightLinePath | Descent | TargetTrack | AttitudeTarget
