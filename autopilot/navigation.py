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

#: DO_CHANGE_SPEED speed type (param1) -> which path speed it sets: 0 airspeed and 1 ground speed are
#: horizontal, 2 climb, 3 descent.
SPEED_KINDS = {0: "xy", 1: "xy", 2: "up", 3: "dn"}

ARRIVED_M = 0.005          # the reference snaps to the end this close, once slow
ARRIVED_MPS = 0.01


def sqrt_controller(error: float, p: float, accel_max: float) -> float:
    """ArduPilot's sqrt_controller: a P controller whose output is limited so that the
    implied deceleration never exceeds ``accel_max`` (linear for small errors)."""
    if accel_max <= 0.0 or p <= 0.0:
        return p * error
    linear = accel_max / (p * p)
    e = abs(error)
    if e <= linear:
        out = p * e
    else:
        out = math.sqrt(2.0 * accel_max * (e - linear / 2.0))
    return math.copysign(out, error)


def component_limit(unit, horizontal: float, up: float, down: float) -> float:
    horiz = math.hypot(unit[0], unit[1])
    limits = []
    if horiz > 1e-9:
        limits.append(horizontal / horiz)
    if unit[2] < -1e-9:
        limits.append(up / -unit[2])
    elif unit[2] > 1e-9:
        limits.append(down / unit[2])
    return min(limits) if limits else horizontal


class StraightLinePath:
    __slots__ = ("start", "end", "unit", "length", "speed_max", "accel_max", "s", "v", "a", "accel", "p",
                 "end_speed", "paused")

    def __init__(self, start, end, speed_xy: float, speed_up: float, speed_dn: float, accel_xy: float,
                 accel_z: float, initial_speed: float = 0.0, p: float = 2.0, end_speed: float = 0.0):
        """``start``/``end`` NED [m]; speeds [m/s] and accelerations [m/s^2] > 0; ``p`` [1/s] is the
        square-root controller's gain (the time constant of the final approach is 1/p); ``end_speed``
        [m/s] is the speed to pass the end at (waypoints flown through), 0 to stop there."""
        d = (end[0] - start[0], end[1] - start[1], end[2] - start[2])
        length = math.sqrt(d[0] ** 2 + d[1] ** 2 + d[2] ** 2)
        self.start = tuple(start)
        self.end = tuple(end)
        self.length = length
        self.p = p
        if length < 1e-9:
            self.unit = (0.0, 0.0, 0.0)
            self.speed_max = self.accel_max = 0.0
        else:
            self.unit = (d[0] / length, d[1] / length, d[2] / length)
            self.speed_max = component_limit(self.unit, speed_xy, speed_up, speed_dn)
            self.accel_max = component_limit(self.unit, accel_xy, accel_z, accel_z)
        self.end_speed = min(max(0.0, end_speed), self.speed_max)
        self.s = 0.0                       # distance travelled along the line [m]
        self.v = max(0.0, min(initial_speed, self.speed_max))   # speed along the line [m/s]
        self.a = 0.0                       # acceleration along the line [m/s^2]
        self.accel = (0.0, 0.0, 0.0)       # the reference's acceleration, NED [m/s^2]
        self.paused = False                # AC_WPNav::set_pause: slow to a stop on the line, hold there

    @property
    def done(self) -> bool:
        return self.s >= self.length

    def arrived(self) -> bool:
        """The reference is at the end (advance() keeps it there, at the end speed)."""
        return self.length - self.s <= ARRIVED_M and (self.v <= ARRIVED_MPS or self.end_speed > 0.0)

    def advance(self, dt: float) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
        """Move the reference by ``dt``; return (position NED, velocity NED)."""
        remaining = self.length - self.s
        if remaining <= ARRIVED_M and (self.v <= ARRIVED_MPS or self.end_speed > 0.0):      # arrived()
            self.s, self.v, self.a = self.length, self.end_speed, 0.0
            self.accel = (0.0, 0.0, 0.0)
            u = self.unit
            return self.end, (u[0] * self.v, u[1] * self.v, u[2] * self.v)
        a_max = self.accel_max
        v_old = self.v
        if self.paused:
            v_wanted = 0.0
        elif self.end_speed > 0.0:
            v_wanted = min(self.speed_max, math.sqrt(self.end_speed ** 2 + 2.0 * a_max * remaining))
        else:
            v_wanted = min(self.speed_max, sqrt_controller(remaining, self.p, a_max))
        if v_old < v_wanted:
            v = min(v_wanted, v_old + a_max * dt)
        else:
            v = max(v_wanted, v_old - (a_max if self.paused else 2.0 * a_max) * dt)
        self.v = v
        self.a = (v - v_old) / dt
        self.s = min(self.length, self.s + v * dt)
        u = self.unit
        self.accel = (u[0] * self.a, u[1] * self.a, u[2] * self.a)
        pos = (self.start[0] + u[0] * self.s, self.start[1] + u[1] * self.s, self.start[2] + u[2] * self.s)
        return pos, (u[0] * self.v, u[1] * self.v, u[2] * self.v)


class CirclePath:
    """ArduCopter's AC_Circle: a reference moving round ``center_ne`` [m, local NE] at ``radius`` [m].

    Angles are bearings from the centre (0 north, clockwise positive, so a positive ``rate`` [rad/s]
    circles clockwise seen from above).  The angular speed ramps from ``initial_rate`` to ``rate`` at the
    angular acceleration ``accel_max / radius`` and is capped so that the speed stays within ``speed_max``
    [m/s] and the centripetal acceleration within ``accel_max`` [m/s^2].  With radius 0 the reference
    stays on the centre and only ``angle`` turns (ArduCopter's panorama).
    """

    def __init__(self, center_ne, radius: float, rate: float, speed_max: float, accel_max: float,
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

    def advance(self, dt: float):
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
