"""The legacy point protocols ArduPilot's SITL build still serves, on the plans the mission protocol uploads.

Rally points (GCS_Rally.cpp over AP_Rally): RALLY_TOTAL says how many there are; RALLY_POINT writes one
(its index below RALLY_TOTAL, its count equal to it: else "Bad rally point ID" / "Bad rally point count";
a bad latitude or longitude is dropped without a word), RALLY_FETCH_POINT reads one back as RALLY_POINT
("Bad rally point ID" past the total, "Failed to get rally point" for one never written: lat and lng 0).

Fence points (AC_PolyFence_loader's FENCE_POINT protocol): FENCE_TOTAL counts the return point (index 0),
the vertices of one inclusion polygon (1 ..) and its closing point (the last index, the first vertex again,
not stored).  FENCE_POINT writes one, FENCE_FETCH_POINT reads one; a fence the old protocol cannot describe
(more than one polygon, an exclusion zone, a circle) is "Vehicle contains advanced fences" to a fetch, and a
FENCE_POINT replaces it.  Each message of a pair is announced once as deprecated, with the fetch's name, as
ArduPilot does.  Replies and refusals are ArduCopter SITL's, asked of the binary.

RALLY_TOTAL and FENCE_TOTAL follow the mission protocol's uploads (:func:`totals_of`), and a PARAM_SET of
RALLY_TOTAL resizes the rally points, of FENCE_TOTAL to 0 clears the fence
(:meth:`autopilot.copter.parameters.SavedState.follow_point_totals`).
"""

from __future__ import annotations

from dataclasses import replace

from autopilot.fields import saturate
from autopilot.geo import latlng_valid
from autopilot.mavlink.codec import Message, mavlink
from autopilot.mavlink.context import Context
from autopilot.mission import FENCE, RALLY, MissionItem, plan_not_saved, rally_item
from autopilot.params import to_float32
from autopilot.severity import SEV_INFO, SEV_WARNING

DEPRECATION_QUIET_US = 30_000_000           # GCS_MAVLINK::send_received_message_deprecation_warning
RETURN_POINT = mavlink.MAV_CMD_NAV_FENCE_RETURN_POINT
INCLUSION_VERTEX = mavlink.MAV_CMD_NAV_FENCE_POLYGON_VERTEX_INCLUSION
EXCLUSION_VERTEX = mavlink.MAV_CMD_NAV_FENCE_POLYGON_VERTEX_EXCLUSION
CIRCLES = (mavlink.MAV_CMD_NAV_FENCE_CIRCLE_INCLUSION, mavlink.MAV_CMD_NAV_FENCE_CIRCLE_EXCLUSION)


def _deprecated(ctx: Context, name: str) -> None:
    """Say once that ``name`` is deprecated: not again for the same message, not within 30 s of the last."""
    ch, now = ctx.channel, ctx.fw.time_us
    last = ch.deprecation_warned
    if last is not None and (last[0] == name or now - last[1] < DEPRECATION_QUIET_US):
        return
    ch.deprecation_warned = (name, now)
    ctx.fw.statustext(SEV_INFO, f"Received message ({name}) is deprecated")


def _e7(deg: float) -> int:
    """(int32_t)(deg * 1.0e7f) in float32, as ArduPilot converts FENCE_POINT's degrees."""
    return int(to_float32(to_float32(deg) * to_float32(1.0e7)))


def _deg(e7: int) -> float:
    return to_float32(e7 * to_float32(1.0e-7))


def _store(ctx: Context, mission_type: int, items: list[MissionItem]) -> None:
    fw = ctx.fw

    def saved(error: str | None) -> None:
        if error is not None:
            fw.statustext(SEV_WARNING, plan_not_saved(error))

    fw.store_plans({mission_type: items}, saved)


# --- rally points ----------------------------------------------------------------------------------------
def handle_RALLY_POINT(ctx: Context, msg: Message) -> list[Message]:
    _deprecated(ctx, "RALLY_FETCH_POINT")
    fw = ctx.fw
    total = int(fw.params["RALLY_TOTAL"])
    if msg.idx >= total:
        fw.statustext(SEV_WARNING, "Bad rally point ID")
        return []
    if msg.count != total:
        fw.statustext(SEV_WARNING, "Bad rally point count")
        return []
    if not latlng_valid(msg.lat * 1e-7, msg.lng * 1e-7):
        return []
    items = list(fw.missions.items[RALLY])
    if msg.idx >= len(items):
        return []                      # (RALLY_TOTAL and the plan agree once the firmware has followed it)
    items[msg.idx] = rally_item(msg.idx, msg.lat, msg.lng, msg.alt, msg.break_alt, msg.land_dir, msg.flags)
    _store(ctx, RALLY, items)
    return []


def handle_RALLY_FETCH_POINT(ctx: Context, msg: Message) -> list[Message]:
    _deprecated(ctx, "RALLY_FETCH_POINT")
    fw = ctx.fw
    total = int(fw.params["RALLY_TOTAL"])
    if msg.idx > total:                # (as GCS_Rally.cpp: '>' -- the total itself fails to be got)
        fw.statustext(SEV_WARNING, "Bad rally point ID")
        return []
    items = fw.missions.items[RALLY]
    point = items[msg.idx] if msg.idx < min(total, len(items)) else None
    if point is None or (point.x == 0 and point.y == 0):
        fw.statustext(SEV_WARNING, "Failed to get rally point")
        return []
    return [mavlink.MAVLink_rally_point_message(
        msg.get_srcSystem(), msg.get_srcComponent(), msg.idx, total, point.x, point.y,
        saturate(point.z, 16), saturate(point.param1, 16), saturate(point.param2, 16, signed=False),
        saturate(point.param3, 8, signed=False))]


# --- fence points ----------------------------------------------------------------------------------------
def compatible(items: list[MissionItem]) -> bool:
    """AC_PolyFence_loader::contains_compatible_fence: at most one inclusion polygon and one return point."""
    polygons = sum(1 for i, it in enumerate(items) if it.command == INCLUSION_VERTEX
                   and (i == 0 or items[i - 1].command != INCLUSION_VERTEX))
    returns = sum(1 for it in items if it.command == RETURN_POINT)
    others = any(it.command not in (INCLUSION_VERTEX, RETURN_POINT) for it in items)
    return polygons <= 1 and returns <= 1 and not others


def _polygon(items: list[MissionItem]) -> list[int]:
    """Indices in ``items`` of the inclusion polygon's vertices, in order."""
    return [i for i, it in enumerate(items) if it.command == INCLUSION_VERTEX]


def _fence_vertex(seq: int, lat_e7: int, lng_e7: int, count: int) -> MissionItem:
    return MissionItem(seq, mavlink.MAV_FRAME_GLOBAL, INCLUSION_VERTEX, 0, 0, float(count), 0.0, 0.0, 0.0,
                       lat_e7, lng_e7, 0.0, FENCE)


def _total_check(ctx: Context, total: int) -> bool:
    if 0 < total < 5:
        ctx.fw.statustext(SEV_WARNING, "Invalid FENCE_TOTAL")
        return False
    return True


def handle_FENCE_POINT(ctx: Context, msg: Message) -> list[Message]:
    _deprecated(ctx, "FENCE_FETCH_POINT")
    fw = ctx.fw
    total = int(fw.params["FENCE_TOTAL"])
    if not _total_check(ctx, total):
        return []
    if msg.count != total:
        fw.statustext(SEV_WARNING, f"Invalid fence point, bad count ({msg.count} vs {total})")
        return []
    if msg.idx >= total:
        fw.statustext(SEV_WARNING, f"Invalid fence point, index past total ({msg.idx} >= {total})")
        return []
    if not latlng_valid(msg.lat, msg.lng):
        fw.statustext(SEV_WARNING, "Invalid fence point, bad lat or lng")
        return []
    stored = fw.missions.items[FENCE]
    items = list(stored) if compatible(stored) else []      # the old protocol formats an advanced fence away
    lat, lng = _e7(msg.lat), _e7(msg.lng)
    if msg.idx == 0:                                         # the return point
        at = next((i for i, it in enumerate(items) if it.command == RETURN_POINT), None)
        point = MissionItem(0, mavlink.MAV_FRAME_GLOBAL, RETURN_POINT, 0, 0, 0.0, 0.0, 0.0, 0.0, lat, lng, 0.0, FENCE)
        if at is None:
            items.append(point)
        else:
            items[at] = point
    else:
        if msg.idx == total - 1:
            return []                                        # the closing point: not stored
        vertex = msg.idx - 1
        where = _polygon(items)
        old = [(items[i].x, items[i].y) for i in where]
        points = old + [(0, 0)] * (vertex + 1 - len(old))    # (out of sequence: the vertices between unset)
        points[vertex] = (lat, lng)
        first = where[0] if where else len(items)
        in_polygon = set(where)
        rest = [it for i, it in enumerate(items) if i not in in_polygon]
        polygon = [_fence_vertex(0, x, y, len(points)) for x, y in points]
        items = rest[:first] + polygon + rest[first:]      # (1 or 2 vertices: the fence's loader says so)
    _store(ctx, FENCE, [replace(it, seq=n) for n, it in enumerate(items)])
    return []


def _return_point(items: list[MissionItem]) -> tuple[int, int] | None:
    """AC_PolyFence_loader::get_return_point: the return point, else the middle of the first inclusion polygon's
    bounding box (none if a vertex is unset)."""
    for it in items:
        if it.command == RETURN_POINT:
            return it.x, it.y
    vertices = [(items[i].x, items[i].y) for i in _polygon(items)]
    if len(vertices) < 3 or any(v == (0, 0) for v in vertices):
        return None
    xs, ys = [v[0] for v in vertices], [v[1] for v in vertices]
    return int(min(xs) / 2) + int(max(xs) / 2), int(min(ys) / 2) + int(max(ys) / 2)


def handle_FENCE_FETCH_POINT(ctx: Context, msg: Message) -> list[Message]:
    _deprecated(ctx, "FENCE_FETCH_POINT")
    fw = ctx.fw
    items = fw.missions.items[FENCE]
    if not compatible(items):
        fw.statustext(SEV_WARNING, "Vehicle contains advanced fences")
        return []
    total = int(fw.params["FENCE_TOTAL"])
    if not _total_check(ctx, total):
        return []
    if msg.idx >= total:
        fw.statustext(SEV_WARNING, f"Invalid fence point, index past total({msg.idx} >= {total})")
        return []
    lat = lng = 0
    if msg.idx == 0:
        point = _return_point(items)
        if point is None:
            fw.statustext(SEV_WARNING, "Failed to get return point")
        else:
            lat, lng = point
    else:
        vertices = [(items[i].x, items[i].y) for i in _polygon(items)]
        offset = 0 if msg.idx == total - 1 else msg.idx - 1          # the closing point: the first again
        if offset < len(vertices):
            lat, lng = vertices[offset]
    return [mavlink.MAVLink_fence_point_message(msg.get_srcSystem(), msg.get_srcComponent(), msg.idx, total,
                                                _deg(lat), _deg(lng))]


# --- the totals that follow the mission protocol ----------------------------------------------------------
def totals_of(plans: dict[int, list[MissionItem]]) -> dict[str, int]:
    """What an upload or a clear by the mission protocol makes RALLY_TOTAL and FENCE_TOTAL (AP_Rally's count;
    AC_PolyFence_loader::write_fence: polygon vertices and circles plus 2, or 0 below 3)."""
    totals = {}
    if RALLY in plans:
        totals["RALLY_TOTAL"] = len(plans[RALLY])
    if FENCE in plans:
        items = plans[FENCE]
        vertices = sum(1 for it in items if it.command in (INCLUSION_VERTEX, EXCLUSION_VERTEX) or it.command in CIRCLES)
        totals["FENCE_TOTAL"] = vertices + 2 if vertices >= 3 else 0
    return totals


HANDLERS = {
    "RALLY_POINT": handle_RALLY_POINT,
    "RALLY_FETCH_POINT": handle_RALLY_FETCH_POINT,
    "FENCE_POINT": handle_FENCE_POINT,
    "FENCE_FETCH_POINT": handle_FENCE_FETCH_POINT,
}
