"""Geofence, as ArduCopter's AC_Fence: altitude limits, a circle around home, uploaded polygons and circles.

Kinds (``FENCE_TYPE`` bits): :data:`ALT_MAX` (altitude above home at or above
``FENCE_ALT_MAX``), :data:`CIRCLE` (horizontal distance from home at or beyond
``FENCE_RADIUS``), :data:`POLYGON` (outside any uploaded inclusion polygon or
circle, or inside any exclusion one) and :data:`ALT_MIN` (at or below
``FENCE_ALT_MIN``).  :meth:`Fence.check` returns the kinds *newly* breached:
as in ArduPilot, once the altitude or circle fence is breached a backup fence
is set 20 m further out, and breaching that counts as a new breach (the
vehicle is still leaving); a breach clears when the vehicle is back inside.
After any mode change during a breach, breaches are ignored for 10 s so that
a pilot can fly back by hand (``manual_recovery_start``).

Positions are local NED [m]: uploaded zones relative to the EKF origin (where
the firmware's estimate is), the altitude and circle fences relative to home.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from pymavlink.dialects.v20 import ardupilotmega as mavlink

from autopilot.geo import Location, global_to_ned
from autopilot.mission import MissionItem
from autopilot.params import ParamSource

ALT_MAX, CIRCLE, POLYGON, ALT_MIN = 1, 2, 4, 8
KIND_NAMES = ((ALT_MAX, "max altitude"), (CIRCLE, "circle"), (POLYGON, "polygon"), (ALT_MIN, "min altitude"))
BACKUP_DISTANCE = 20.0          # [m] the backup fence beyond a breached altitude or circle fence
GIVE_UP_DISTANCE = 100.0        # [m] further outside than this, the vehicle lands instead of returning
MANUAL_RECOVERY_US = 10_000_000  # breaches ignored this long after a mode change during a breach

_INCLUSION_VERTEX = mavlink.MAV_CMD_NAV_FENCE_POLYGON_VERTEX_INCLUSION
_EXCLUSION_VERTEX = mavlink.MAV_CMD_NAV_FENCE_POLYGON_VERTEX_EXCLUSION
_INCLUSION_CIRCLE = mavlink.MAV_CMD_NAV_FENCE_CIRCLE_INCLUSION
_EXCLUSION_CIRCLE = mavlink.MAV_CMD_NAV_FENCE_CIRCLE_EXCLUSION


class FenceError(ValueError):
    """The uploaded fence items do not describe valid zones.  ``load_text``: what AC_PolyFence_loader says
    when the stored fence cannot be loaded for this reason (a polygon of 1 or 2 vertices the legacy
    FENCE_POINT protocol is still writing), else the message prefixed ``Fence:``."""

    def __init__(self, message: str, load_text: str | None = None) -> None:
        super().__init__(message)
        self.load_text = load_text if load_text is not None else f"Fence: {message}"


def kind_names(kinds: int) -> str:
    return ", ".join(name for bit, name in KIND_NAMES if kinds & bit)


Polygon = tuple[tuple[float, float], ...]     # vertices (north, east) [m]


@dataclass(frozen=True)
class Zones:
    """Uploaded fence zones, local NE [m] from the EKF origin."""

    inclusion_polygons: tuple[Polygon, ...] = ()      # of tuples of (north, east)
    exclusion_polygons: tuple[Polygon, ...] = ()
    inclusion_circles: tuple[tuple[float, float, float], ...] = ()       # of (north, east, radius)
    exclusion_circles: tuple[tuple[float, float, float], ...] = ()

    @property
    def count(self) -> int:
        return (len(self.inclusion_polygons) + len(self.exclusion_polygons) + len(self.inclusion_circles)
                + len(self.exclusion_circles))

    def breached(self, north: float, east: float) -> bool:
        """Outside an inclusion zone or inside an exclusion zone."""
        for poly in self.inclusion_polygons:
            if not inside_polygon(north, east, poly):
                return True
        for n, e, r in self.inclusion_circles:
            if math.hypot(north - n, east - e) > r:
                return True
        for poly in self.exclusion_polygons:
            if inside_polygon(north, east, poly):
                return True
        for n, e, r in self.exclusion_circles:
            if math.hypot(north - n, east - e) < r:
                return True
        return False


def inside_polygon(north: float, east: float, poly: Polygon) -> bool:
    """Even-odd rule: whether (north, east) lies inside the polygon of (north, east) vertices."""
    inside = False
    n_prev, e_prev = poly[-1]
    for n_i, e_i in poly:
        if (e_i > east) != (e_prev > east):
            n_cross = n_i + (east - e_i) * (n_prev - n_i) / (e_prev - e_i)
            if north < n_cross:
                inside = not inside
        n_prev, e_prev = n_i, e_i
    return inside


def _ne(item: MissionItem, origin: Location) -> tuple[float, float]:
    if item.frame == mavlink.MAV_FRAME_LOCAL_NED:
        return item.x * 1e-4, item.y * 1e-4
    north, east, _ = global_to_ned(origin, item.x * 1e-7, item.y * 1e-7, origin.alt_amsl)
    return north, east


def zones_from_items(items: Sequence[MissionItem], origin: Location) -> Zones:
    """The zones of a FENCE plan: runs of polygon vertices (param1 = the polygon's vertex count), circles
    (param1 = radius [m]); the return point is a fixed-wing item and is ignored.  Raises :class:`FenceError`."""
    zones: dict[str, list[Any]] = {"inc_poly": [], "exc_poly": [], "inc_circ": [], "exc_circ": []}
    i = 0
    while i < len(items):
        item = items[i]
        if item.command in (_INCLUSION_VERTEX, _EXCLUSION_VERTEX):
            n = item.param1
            if n != int(n) or n < 3:
                raise FenceError(f"fence item {item.seq}: a polygon needs 3 or more vertices (param1 = {n:g})",
                                 f"AC_Fence: invalid polygon vertex count {int(n)}" if n == int(n) else None)
            run = items[i:i + int(n)]
            if len(run) < n or any(v.command != item.command or v.param1 != n for v in run):
                raise FenceError(f"fence item {item.seq}: polygon of {int(n)} vertices is cut short")
            key = "inc_poly" if item.command == _INCLUSION_VERTEX else "exc_poly"
            zones[key].append(tuple(_ne(v, origin) for v in run))
            i += int(n)
            continue
        if item.command in (_INCLUSION_CIRCLE, _EXCLUSION_CIRCLE):
            if not item.param1 > 0:
                raise FenceError(f"fence item {item.seq}: a circle needs a positive radius (param1 = {item.param1:g})")
            key = "inc_circ" if item.command == _INCLUSION_CIRCLE else "exc_circ"
            zones[key].append((*_ne(item, origin), float(item.param1)))
        i += 1
    return Zones(tuple(zones["inc_poly"]), tuple(zones["exc_poly"]), tuple(zones["inc_circ"]),
                 tuple(zones["exc_circ"]))


class Fence:
    def __init__(self) -> None:
        self.enabled = False
        self.kinds = ALT_MAX | CIRCLE | POLYGON
        self.action = 1
        self.alt_max = 100.0
        self.alt_min = -10.0
        self.radius = 300.0
        self.margin = 2.0
        self.floor_enabled = True
        self.zones = Zones()
        self.zones_error: str | None = None
        self.breaches = 0                    # kinds breached now
        self.breach_count = 0
        self.breach_time_us = 0              # when the current breach began
        self._backup: dict[int, float | None] = {ALT_MAX: None, ALT_MIN: None, CIRCLE: None}
        self._distance = {ALT_MAX: 0.0, ALT_MIN: 0.0, CIRCLE: 0.0}
        self._recovery_until_us = 0

    def configure(self, params: ParamSource) -> None:
        self.enabled = bool(params["FENCE_ENABLE"])
        self.kinds = int(params["FENCE_TYPE"])
        self.action = int(params["FENCE_ACTION"])
        self.alt_max = params["FENCE_ALT_MAX"]
        self.alt_min = params["FENCE_ALT_MIN"]
        self.radius = params["FENCE_RADIUS"]
        self.margin = params["FENCE_MARGIN"]
        if not self.enabled:
            self.breaches = 0

    def load(self, items: Sequence[MissionItem], origin: Location) -> str | None:
        """Take the uploaded FENCE items; returns what to say when they are unusable (the zones are then
        empty: :attr:`FenceError.load_text`)."""
        try:
            self.zones, self.zones_error = zones_from_items(items, origin), None
            return None
        except FenceError as exc:
            self.zones, self.zones_error = Zones(), str(exc)
            return exc.load_text

    # --- state --------------------------------------------------------------------
    def present(self) -> bool:
        """Some fence kind is configured (the uploaded kind only once zones exist)."""
        return bool(self.kinds & (ALT_MAX | CIRCLE | ALT_MIN)) or bool(self.kinds & POLYGON and self.zones.count)

    def active_kinds(self) -> int:
        return self.kinds if self.enabled else 0

    def breach_distance(self, kinds: int) -> float:
        """How far outside [m] the altitude and circle fences of ``kinds`` the vehicle is (polygons: 0)."""
        return max([self._distance[k] for k in (ALT_MAX, ALT_MIN, CIRCLE) if kinds & k] or [0.0])

    def manual_recovery_start(self, time_us: int) -> None:
        """A mode change during a breach: ignore breaches for 10 s while someone flies back."""
        if self.breaches:
            self._recovery_until_us = time_us + MANUAL_RECOVERY_US

    # --- the checks -----------------------------------------------------------------
    def check(self, north_home: float, east_home: float, alt_home: float, north_origin: float,
              east_origin: float, time_us: int) -> int:
        """Update the breaches from the vehicle's position; returns the kinds newly breached."""
        kinds = self.active_kinds()
        self.breaches &= kinds
        if not kinds or time_us < self._recovery_until_us:
            return 0
        new = 0
        if kinds & ALT_MAX:
            new |= self._check_limit(ALT_MAX, alt_home - self.alt_max, alt_home)
        if kinds & ALT_MIN and self.floor_enabled:
            new |= self._check_limit(ALT_MIN, self.alt_min - alt_home, -alt_home)
        if kinds & CIRCLE:
            distance = math.hypot(north_home, east_home)
            new |= self._check_limit(CIRCLE, distance - self.radius, distance)
        if kinds & POLYGON:
            if self.zones.breached(north_origin, east_origin):
                if not self.breaches & POLYGON:
                    new |= POLYGON
            else:
                self.breaches &= ~POLYGON
        if new:
            if not self.breaches:
                self.breach_time_us = time_us
            self.breach_count = min(65535, self.breach_count + bin(new).count("1"))
            self.breaches |= new
        return new

    def _check_limit(self, kind: int, beyond: float, reach: float) -> int:
        """``beyond``: how far past the fence [m] (negative inside); ``reach``: the value the backup is set on."""
        if beyond >= 0.0:
            self._distance[kind] = beyond
            backup = self._backup[kind]
            if not self.breaches & kind or (backup is not None and reach >= backup):
                self._backup[kind] = reach + BACKUP_DISTANCE
                return kind
            return 0
        self.breaches &= ~kind
        self._backup[kind] = None
        self._distance[kind] = 0.0
        return 0

    def destination_allowed(self, north_home: float, east_home: float, alt_home: float, north_origin: float,
                            east_origin: float) -> bool:
        """Whether a target lies inside every active fence (GUIDED refuses targets outside)."""
        kinds = self.active_kinds()
        if kinds & ALT_MAX and alt_home > self.alt_max:
            return False
        if kinds & ALT_MIN and alt_home < self.alt_min:
            return False
        if kinds & CIRCLE and math.hypot(north_home, east_home) > self.radius:
            return False
        return not (kinds & POLYGON and self.zones.breached(north_origin, east_origin))

    def prearm_failure(self) -> str | None:
        """Why the fence forbids arming now (None: it does not)."""
        if not self.enabled:
            return None
        if not self.present():
            return "Fences enabled, but none selected"
        if self.kinds & POLYGON and self.zones_error:
            return f"Fences invalid: {self.zones_error}"
        if self.kinds & CIRCLE and self.radius < self.margin:
            return "FENCE_MARGIN is less than FENCE_RADIUS"
        if self.kinds & (ALT_MAX | ALT_MIN):
            if self.alt_max < self.alt_min:
                return "FENCE_ALT_MAX < FENCE_ALT_MIN"
            if self.alt_max - self.alt_min <= 2.0 * self.margin:
                return "FENCE_MARGIN too big"
        if self.breaches:
            return f"vehicle outside fence ({kind_names(self.breaches)})"
        return None
