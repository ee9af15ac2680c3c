"""SmartRTL, as ArduCopter's AP_SmartRTL and SMART_RTL mode (21): fly home the way the vehicle came.

While armed, :class:`Breadcrumbs` keeps the path flown (local NED [m]) from the arming position: a
point each time the vehicle has moved more than ``SRTL_ACCURACY`` from the last one, up to
``SRTL_POINTS``.  When the buffer fills, the path is cleaned up as ArduPilot does -- points that lie
within ``SRTL_ACCURACY`` of the line through their neighbours are dropped (Ramer-Douglas-Peucker), and
loops are cut where the path passes back within ``SRTL_ACCURACY`` of itself -- and if that frees no
room, SmartRTL is deactivated for the flight (the failsafes then fall back to RTL).

The mode flies the cleaned-up path backwards, through each point at a speed its turn allows, to 2 m
above the arming position, then lands there (or holds ``RTL_ALT_FINAL`` above it) and disarms.
"""

from __future__ import annotations

import math

from autopilot.modes import _face, _Returning
from autopilot.navigation import StraightLinePath

PRE_LAND_HEIGHT = 2.0      # [m] the path ends this far above where it began; the landing does the rest


def _segment_distance(p, a, b) -> float:
    """Distance [m] from point ``p`` to the segment a-b (3-D)."""
    ab = [y - x for x, y in zip(a, b)]
    ap = [y - x for x, y in zip(a, p)]
    length2 = sum(v * v for v in ab)
    t = 0.0 if length2 == 0.0 else max(0.0, min(1.0, sum(u * v for u, v in zip(ab, ap)) / length2))
    return math.dist(p, [x + t * v for x, v in zip(a, ab)])


def _segments_distance(a, b, c, d, samples: int = 8) -> float:
    """Closest approach [m] of segments a-b and c-d (sampled along a-b, exact to c-d)."""
    return min(_segment_distance([x + (y - x) * i / samples for x, y in zip(a, b)], c, d)
               for i in range(samples + 1))


def simplify(points: list, tolerance: float) -> list:
    """Ramer-Douglas-Peucker: drop the points within ``tolerance`` [m] of the line through their neighbours."""
    if len(points) < 3:
        return list(points)
    keep = [False] * len(points)
    keep[0] = keep[-1] = True
    stack = [(0, len(points) - 1)]
    while stack:
        first, last = stack.pop()
        worst, index = 0.0, None
        for i in range(first + 1, last):
            d = _segment_distance(points[i], points[first], points[last])
            if d > worst:
                worst, index = d, i
        if index is not None and worst > tolerance:
            keep[index] = True
            stack += [(first, index), (index, last)]
    return [p for p, k in zip(points, keep) if k]


def prune_loops(points: list, tolerance: float) -> list:
    """Cut the loops: where segment j passes within ``tolerance`` [m] of an earlier segment i, the points
    between them are flown no more."""
    out = list(points)
    i = 0
    while i < len(out) - 3:
        for j in range(len(out) - 2, i + 1, -1):          # the furthest shortcut first
            if _segments_distance(out[i], out[i + 1], out[j], out[j + 1]) <= tolerance:
                del out[i + 1:j + 1]
                break
        i += 1
    return out


class Breadcrumbs:
    def __init__(self) -> None:
        self.points: list[tuple[float, float, float]] = []
        self.active = False
        self.failed: str | None = None         # why SmartRTL was deactivated this flight

    def start(self, pos_ned) -> None:
        """Arming: the path begins here (the place SmartRTL returns to)."""
        self.points = [tuple(pos_ned)]
        self.active, self.failed = True, None

    def record(self, pos_ned, accuracy: float, max_points: int) -> str | None:
        """Add the position if it has moved far enough; returns a message if SmartRTL just got deactivated."""
        if not self.active:
            return None
        if math.dist(pos_ned, self.points[-1]) <= accuracy:
            return None
        self.points.append(tuple(pos_ned))
        if len(self.points) <= max_points:
            return None
        self.points = prune_loops(simplify(self.points, accuracy * 0.5), accuracy)
        if len(self.points) >= max_points:
            self.active, self.failed = False, "buffer full"
            return "SmartRTL deactivated: buffer full"
        return None

    def route(self, here, accuracy: float) -> list:
        """The points to fly back through, from ``here`` to the start (cleaned up), or [] if unavailable."""
        if not self.active or not self.points:
            return []
        path = prune_loops(simplify(self.points + [tuple(here)], accuracy * 0.5), accuracy)
        route = list(reversed(path[:-1]))
        n, e, d = route[-1]
        route[-1] = (n, e, d - PRE_LAND_HEIGHT)        # as ArduPilot: 2 m above the start, then land
        return route


class SmartRTL(_Returning):
    """SMART_RTL (21): retrace the recorded path to the arming point, then land (or hold RTL_ALT_FINAL)."""

    number, name, autonomous = 21, "SMART_RTL", True

    def enter(self, fw) -> str | None:
        if fw.land_complete or not fw.armed:
            return "SmartRTL: not flying"
        here = (fw.est.x, fw.est.y, fw.est.z)
        accuracy = fw.params["SRTL_ACCURACY"]
        self.route = fw.breadcrumbs.route(here, accuracy)
        if not self.route:
            why = fw.breadcrumbs.failed or "no path recorded"
            return f"SmartRTL unavailable: {why}"
        fw.reset_nav_speeds()
        self.index = -1
        self.stage = "path"
        self.yaw = fw.est.yaw
        self.path = None
        self._next_leg(fw, here)
        fw.statustext(6, f"SmartRTL: returning along {len(self.route)} points")
        return None

    def _next_leg(self, fw, start) -> None:
        self.index += 1
        goal = self.route[self.index]
        after = self.route[self.index + 1] if self.index + 1 < len(self.route) else None
        xy = fw.nav_speeds()[0]
        end_speed = 0.0
        if after is not None:                    # through the corner at the speed its turn allows
            a = [g - s for s, g in zip(start, goal)]
            b = [n - g for g, n in zip(goal, after)]
            na, nb = math.hypot(*a), math.hypot(*b)
            if na > 1e-6 and nb > 1e-6:
                end_speed = xy * max(0.0, sum(x * y for x, y in zip(a, b)) / (na * nb)) ** 2
        initial = self.path.end_speed if self.path is not None else 0.0
        self.path = StraightLinePath(start, goal, *fw.nav_speeds(), initial_speed=initial, end_speed=end_speed)
        self.yaw = _face(fw, start, goal, self.yaw)

    def run(self, fw, dt: float) -> None:
        t = fw.targets
        if fw.land_complete:
            if fw.armed:
                fw.disarm("Landed")
            return
        if self.stage in ("path", "final"):
            pos, vel = self.path.advance(dt)
            t.xy = t.z = "pos"
            t.pos_ned, t.vel_ned, t.accel_ne = pos, vel, self.path.accel[:2]
            t.yaw, t.yaw_rate = self.yaw, 0.0
            if not self.path.done:
                return
            if self.stage == "path" and self.index + 1 < len(self.route):
                self._next_leg(fw, self.path.end)
            elif self.stage == "path":
                end = self.path.end
                final = fw.params["RTL_ALT_FINAL"] * 0.01
                self.dest = end[:2]
                if final > 0.0:                  # as RTL: hold RTL_ALT_FINAL above the start instead of landing
                    self.stage = "final"
                    self.path = StraightLinePath(end, (end[0], end[1], fw.home_ned[2] - final), *fw.nav_speeds())
                else:
                    self.stage = "land"
                    fw.statustext(6, "SmartRTL: landing")
            else:
                self.stage = "hold"
        else:
            self._land_or_hold(fw, dt)
