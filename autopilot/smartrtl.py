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
from collections.abc import Iterator

Point = tuple[float, float, float]     # a breadcrumb, local NED [m]
PRE_LAND_HEIGHT = 2.0      # [m] the path ends this far above where it began; the landing does the rest


def _segment_distance(p: Point, a: Point, b: Point) -> float:
    """Distance [m] from point ``p`` to the segment a-b (3-D)."""
    ax, ay, az = a
    abx, aby, abz = b[0] - ax, b[1] - ay, b[2] - az
    apx, apy, apz = p[0] - ax, p[1] - ay, p[2] - az
    length2 = abx * abx + aby * aby + abz * abz
    t = 0.0 if length2 == 0.0 else max(0.0, min(1.0, (abx * apx + aby * apy + abz * apz) / length2))
    dx, dy, dz = apx - t * abx, apy - t * aby, apz - t * abz
    return math.sqrt(dx * dx + dy * dy + dz * dz)


def _segments_distance(a: Point, b: Point, c: Point, d: Point) -> float:
    """Closest approach [m] of segments a-b and c-d, exact (the closest points of two segments, as
    AP_SmartRTL's segment_segment_dist)."""
    ux, uy, uz = b[0] - a[0], b[1] - a[1], b[2] - a[2]
    vx, vy, vz = d[0] - c[0], d[1] - c[1], d[2] - c[2]
    wx, wy, wz = a[0] - c[0], a[1] - c[1], a[2] - c[2]
    uu, uv, vv = ux * ux + uy * uy + uz * uz, ux * vx + uy * vy + uz * vz, vx * vx + vy * vy + vz * vz
    uw, vw = ux * wx + uy * wy + uz * wz, vx * wx + vy * wy + vz * wz
    den = uu * vv - uv * uv
    sn, sd, tn, td = 0.0, den, 0.0, den
    if den < 1e-12:                        # parallel (or a degenerate segment): any s, the nearest t
        sn, sd, tn, td = 0.0, 1.0, vw, vv
    else:
        sn, tn = uv * vw - vv * uw, uu * vw - uv * uw
        if sn < 0.0:
            sn, tn, td = 0.0, vw, vv
        elif sn > sd:
            sn, tn, td = sd, vw + uv, vv
    if tn < 0.0:
        tn = 0.0
        if -uw < 0.0:
            sn = 0.0
        elif -uw > uu:
            sn = sd
        else:
            sn, sd = -uw, uu
    elif tn > td:
        tn = td
        if -uw + uv < 0.0:
            sn = 0.0
        elif -uw + uv > uu:
            sn = sd
        else:
            sn, sd = -uw + uv, uu
    sc = 0.0 if abs(sn) < 1e-12 or sd == 0.0 else sn / sd
    tc = 0.0 if abs(tn) < 1e-12 or td == 0.0 else tn / td
    dx, dy, dz = wx + sc * ux - tc * vx, wy + sc * uy - tc * vy, wz + sc * uz - tc * vz
    return math.sqrt(dx * dx + dy * dy + dz * dz)


def _far_apart(a: Point, b: Point, c: Point, d: Point, tolerance: float) -> bool:
    """True when the boxes around segments a-b and c-d, grown by ``tolerance``, do not meet (then neither do
    the segments): the cheap test that spares most exact distances."""
    for k in (0, 1, 2):
        lo1, hi1 = (a[k], b[k]) if a[k] <= b[k] else (b[k], a[k])
        lo2, hi2 = (c[k], d[k]) if c[k] <= d[k] else (d[k], c[k])
        if lo1 > hi2 + tolerance or lo2 > hi1 + tolerance:
            return True
    return False


WORK_PER_YIELD = 64        # distance tests between two yields of a clean-up


def _simplify_steps(points: list[Point], tolerance: float, out: list[Point]) -> Iterator[None]:
    """Ramer-Douglas-Peucker, yielding every WORK_PER_YIELD distance tests; the kept points go to ``out``."""
    if len(points) < 3:
        out.extend(points)
        return
    keep = [False] * len(points)
    keep[0] = keep[-1] = True
    stack = [(0, len(points) - 1)]
    work = 0
    while stack:
        first, last = stack.pop()
        worst, index = 0.0, None
        a, b = points[first], points[last]
        for i in range(first + 1, last):
            d = _segment_distance(points[i], a, b)
            if d > worst:
                worst, index = d, i
            work += 1
            if work >= WORK_PER_YIELD:
                work = 0
                yield
        if index is not None and worst > tolerance:
            keep[index] = True
            stack += [(first, index), (index, last)]
    out.extend(p for p, k in zip(points, keep) if k)


def _prune_steps(points: list[Point], tolerance: float, out: list[Point]) -> Iterator[None]:
    """Cut the loops, yielding every WORK_PER_YIELD segment pairs; the result goes to ``out``."""
    pts = list(points)
    i = 0
    work = 0
    while i < len(pts) - 3:
        a, b = pts[i], pts[i + 1]
        for j in range(len(pts) - 2, i + 1, -1):          # the furthest shortcut first
            c, d = pts[j], pts[j + 1]
            work += 1
            if work >= WORK_PER_YIELD:
                work = 0
                yield
            if not _far_apart(a, b, c, d, tolerance) and _segments_distance(a, b, c, d) <= tolerance:
                del pts[i + 1:j + 1]
                break
        i += 1
    out.extend(pts)


def _run(steps: Iterator[None]) -> None:
    for _ in steps:
        pass


def simplify(points: list[Point], tolerance: float) -> list[Point]:
    """Ramer-Douglas-Peucker: drop the points within ``tolerance`` [m] of the line through their neighbours."""
    out: list[Point] = []
    _run(_simplify_steps(points, tolerance, out))
    return out


def prune_loops(points: list[Point], tolerance: float) -> list[Point]:
    """Cut the loops: where segment j passes within ``tolerance`` [m] of an earlier segment i, the points
    between them are flown no more."""
    out: list[Point] = []
    _run(_prune_steps(points, tolerance, out))
    return out


class Cleanup:
    """A clean-up of a snapshot of the path (simplify, then cut loops), done a slice at a time, as
    AP_SmartRTL's background clean-up: a slice is at most WORK_PER_YIELD distance tests."""

    def __init__(self, points: list[Point], accuracy: float) -> None:
        self.taken = len(points)              # the points of the path it replaces when done
        self.result: list[Point] | None = None
        self._steps = self._all(list(points), accuracy)

    def _all(self, points: list[Point], accuracy: float) -> Iterator[None]:
        simplified: list[Point] = []
        yield from _simplify_steps(points, accuracy * 0.5, simplified)
        pruned: list[Point] = []
        yield from _prune_steps(simplified, accuracy, pruned)
        self.result = pruned

    def work(self, slices: int) -> bool:
        """Do up to ``slices`` slices; True once the result is ready."""
        for _ in range(slices):
            if next(self._steps, StopIteration) is StopIteration:
                return True
        return self.result is not None


CLEANUP_MARGIN = 50        # SMARTRTL_CLEANUP_POINT_TRIGGER: a clean-up starts this many points before the buffer is full


ROUTINE_SLICES = 4         # clean-up slices per call of the 100 Hz clean-up task (~0.3 ms)


CLEANUP_SLICES_WAITING = 8  # per 100 Hz mode run while SMART_RTL waits for its path (about a second at most)


class Breadcrumbs:
    def __init__(self) -> None:
        self.points: list[tuple[float, float, float]] = []
        self.active = False
        self.failed: str | None = None         # why SmartRTL was deactivated this flight
        self.cleanup: Cleanup | None = None    # a clean-up under way, a slice at a time
        self.route_ready: list[Point] | None = None   # a thorough clean-up for SMART_RTL, once done
        self._for_route = False
        self._cleaned = 0                      # the path's length after the last clean-up

    def start(self, pos_ned: Point) -> None:
        """Arming: the path begins here (the place SmartRTL returns to)."""
        self.points = [(pos_ned[0], pos_ned[1], pos_ned[2])]
        self.active, self.failed = True, None
        self.cleanup, self.route_ready, self._for_route, self._cleaned = None, None, False, 1

    @property
    def recording(self) -> bool:
        """:meth:`record` takes positions (the path is kept, no route is being made from it)."""
        return self.active and not self._for_route

    def record(self, pos_ned: Point, accuracy: float, max_points: int) -> str | None:
        """Add the position if it has moved far enough; returns a message if SmartRTL just got deactivated.

        A clean-up starts CLEANUP_MARGIN points before the buffer is full and runs a slice at a time
        (:meth:`work`); only a buffer that fills before it is done waits for it here."""
        if not self.recording:
            return None
        if math.dist(pos_ned, self.points[-1]) <= accuracy:
            return None
        self.points.append((pos_ned[0], pos_ned[1], pos_ned[2]))
        n = len(self.points)
        if self.cleanup is None and n >= max_points - CLEANUP_MARGIN and n - self._cleaned >= CLEANUP_MARGIN // 2:
            self.cleanup = Cleanup(self.points, accuracy)
        if n <= max_points:
            return None
        if self.cleanup is None:
            self.cleanup = Cleanup(self.points, accuracy)
        self.cleanup.work(1 << 30)
        self._apply()
        if len(self.points) >= max_points:
            self.active, self.failed = False, "buffer full"
            return "SmartRTL deactivated: buffer full"
        return None

    def _apply(self) -> None:
        c, self.cleanup = self.cleanup, None
        assert c is not None and c.result is not None, "applied before the clean-up finished"
        self.points = c.result + self.points[c.taken:]     # what was recorded meanwhile follows on
        self._cleaned = len(self.points)

    def work(self, slices: int = ROUTINE_SLICES) -> None:
        """Advance the clean-up under way (the firmware's 100 Hz clean-up task)."""
        if self.cleanup is None or not self.cleanup.work(slices):
            return
        if self._for_route:
            self.route_ready, self.cleanup, self._for_route = self.cleanup.result, None, False
        else:
            self._apply()

    def request_route(self, here: Point, accuracy: float) -> bool:
        """SMART_RTL's thorough clean-up of the path and ``here`` (ModeSmartRTL waits for it); False if none."""
        if not self.active or not self.points:
            return False
        self.cleanup = Cleanup(self.points + [(here[0], here[1], here[2])], accuracy)
        self._for_route, self.route_ready = True, None
        return True

    def cancel_route(self) -> None:
        """SMART_RTL left before its clean-up finished: recording goes on from the path as it was."""
        if self._for_route:
            self.cleanup, self._for_route = None, False
        self.route_ready = None

    @staticmethod
    def to_route(path: list[Point]) -> list[Point]:
        """The cleaned-up path (ending where the vehicle is) as points to fly back through, to the start."""
        route = list(reversed(path[:-1]))
        n, e, d = route[-1]
        route[-1] = (n, e, d - PRE_LAND_HEIGHT)        # as ArduPilot: 2 m above the start, then land
        return route
