"""Path shaping for position targets (ArduCopter's WPNAV limits).

A position target is not handed to the position controller as a step: a
kinematic reference moves from where the vehicle was towards the target along
a straight line, accelerating at no more than WPNAV_ACCEL, cruising at no more
than WPNAV_SPEED horizontally and WPNAV_SPEED_UP / WPNAV_SPEED_DN vertically,
and braking so that it arrives at rest (speed = sqrt(2 a d) near the end).
The controller tracks the reference position with its velocity as
feed-forward, so long moves are flown at the limit speed without overshoot.
"""

from __future__ import annotations

import math


class StraightLinePath:
    __slots__ = ("start", "end", "unit", "length", "speed_max", "accel_max", "s", "v")

    def __init__(self, start, end, speed_xy: float, speed_up: float, speed_dn: float, accel_xy: float,
                 accel_z: float, initial_speed: float = 0.0):
        """``start``/``end`` NED [m]; speeds [m/s] and accelerations [m/s^2] (> 0), each limiting its own
        component of the motion along the line."""
        d = (end[0] - start[0], end[1] - start[1], end[2] - start[2])
        length = math.sqrt(d[0] ** 2 + d[1] ** 2 + d[2] ** 2)
        self.start = tuple(start)
        self.end = tuple(end)
        self.length = length
        if length < 1e-9:
            self.unit = (0.0, 0.0, 0.0)
            self.speed_max = 0.0
        else:
            self.unit = (d[0] / length, d[1] / length, d[2] / length)
            horiz = math.hypot(self.unit[0], self.unit[1])
            vert = self.unit[2]
            limits = []
            if horiz > 1e-9:
                limits.append(speed_xy / horiz)
            if vert < -1e-9:
                limits.append(speed_up / -vert)
            elif vert > 1e-9:
                limits.append(speed_dn / vert)
            self.speed_max = min(limits)
        horiz = math.hypot(self.unit[0], self.unit[1])
        vert = abs(self.unit[2])
        accels = [accel_xy / horiz] if horiz > 1e-9 else []
        if vert > 1e-9:
            accels.append(accel_z / vert)
        self.accel_max = min(accels) if accels else accel_xy
        self.s = 0.0                       # distance travelled along the line [m]
        self.v = max(0.0, min(initial_speed, self.speed_max))   # speed along the line [m/s]

    @property
    def done(self) -> bool:
        return self.s >= self.length

    def advance(self, dt: float) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
        """Move the reference by ``dt``; return (position NED, velocity NED)."""
        remaining = self.length - self.s
        if remaining <= 0.0:
            self.s, self.v = self.length, 0.0
            return self.end, (0.0, 0.0, 0.0)
        a = self.accel_max
        # the fastest speed from which we can still stop at the end
        v_stop = math.sqrt(2.0 * a * remaining)
        v_wanted = min(self.speed_max, v_stop)
        if self.v < v_wanted:
            self.v = min(v_wanted, self.v + a * dt)
        else:
            self.v = max(v_wanted, self.v - a * dt)
        self.s = min(self.length, self.s + self.v * dt)
        if self.s >= self.length:
            self.v = 0.0
        u = self.unit
        pos = (self.start[0] + u[0] * self.s, self.start[1] + u[1] * self.s, self.start[2] + u[2] * self.s)
        return pos, (u[0] * self.v, u[1] * self.v, u[2] * self.v)
