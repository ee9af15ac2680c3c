"""The legacy rally and fence point protocols (autopilot/mavlink/points.py), replayed as ArduCopter SITL
answered them (the binary, asked with the same packets: texts, fields and totals)."""

from mavclient import Client
from pymavlink.dialects.v20 import ardupilotmega as C
from test_mavlink_missions import download, item, upload

from autopilot.hal import MemoryStorage
from autopilot.mission import FENCE, RALLY
from autopilot.params import to_float32
from sitl.app.harness import Harness


def say(c, msg, seconds=0.05):
    """Send ``msg``; the vehicle's replies (the texts as strings) over ``seconds``."""
    c.send(msg)
    out = []
    for m in c.run(seconds):
        if m.get_type() == "STATUSTEXT":
            out.append(m.text)
        elif m.get_type() in ("RALLY_POINT", "FENCE_POINT", "PARAM_VALUE"):
            out.append(m)
    return out


def ready(c):
    c.run(0.2)                                 # past the boot's own texts
    return c


def param_set(c, name, value):
    return say(c, C.MAVLink_param_set_message(1, 1, name.encode(), value, C.MAV_PARAM_TYPE_INT8))


def test_rally_points_over_rally_total_as_arducopter():
    storage = MemoryStorage()
    c = ready(Client(Harness(storage=storage)))
    assert c.fw.params["RALLY_TOTAL"] == 0
    assert say(c, C.MAVLink_rally_fetch_point_message(1, 1, 0)) == [
        "Received message (RALLY_FETCH_POINT) is deprecated", "Failed to get rally point"]
    assert say(c, C.MAVLink_rally_fetch_point_message(1, 1, 1)) == ["Bad rally point ID"]
    echo = param_set(c, "RALLY_TOTAL", 2)
    assert [(m.param_id, m.param_value) for m in echo] == [("RALLY_TOTAL", 2.0)]
    assert say(c, C.MAVLink_rally_fetch_point_message(1, 1, 1)) == ["Failed to get rally point"]   # not written yet
    assert say(c, C.MAVLink_rally_point_message(1, 1, 0, 2, -353630000, 1491650000, 30, 20, 9000, 0)) == []
    assert say(c, C.MAVLink_rally_point_message(1, 1, 1, 2, -353640000, 1491660000, 40, 25, 0, 1)) == []
    assert say(c, C.MAVLink_rally_point_message(1, 1, 1, 3, 0, 0, 0, 0, 0, 0)) == ["Bad rally point count"]
    assert say(c, C.MAVLink_rally_point_message(1, 1, 2, 2, 0, 0, 0, 0, 0, 0)) == ["Bad rally point ID"]
    assert say(c, C.MAVLink_rally_point_message(1, 1, 1, 2, 950000000, 0, 0, 0, 0, 0)) == []      # dropped
    (p0,) = say(c, C.MAVLink_rally_fetch_point_message(1, 1, 0))
    assert (p0.idx, p0.count, p0.lat, p0.lng, p0.alt, p0.break_alt, p0.land_dir, p0.flags) == (
        0, 2, -353630000, 1491650000, 30, 20, 9000, 0)
    (p1,) = say(c, C.MAVLink_rally_fetch_point_message(1, 1, 1))
    assert (p1.lat, p1.alt, p1.flags) == (-353640000, 40, 1)
    assert say(c, C.MAVLink_rally_fetch_point_message(1, 1, 2)) == ["Failed to get rally point"]   # == total
    assert say(c, C.MAVLink_rally_fetch_point_message(1, 1, 3)) == ["Bad rally point ID"]
    items = download(c, RALLY)                 # the same points through the mission protocol, location only
    assert [(i.command, i.x, i.y, i.z, i.param1) for i in items] == [
        (C.MAV_CMD_NAV_RALLY_POINT, -353630000, 1491650000, 30.0, 0.0),
        (C.MAV_CMD_NAV_RALLY_POINT, -353640000, 1491660000, 40.0, 0.0)]
    param_set(c, "RALLY_TOTAL", 1)
    assert len(download(c, RALLY)) == 1 and len(storage.missions[str(RALLY)]) == 1     # truncated, durably


def test_the_mission_protocol_sets_rally_total_and_fence_total_as_arducopter():
    c = ready(Client())
    rally = [item(c, i, C.MAV_CMD_NAV_RALLY_POINT, 10 * i, 10, 20, mtype=RALLY) for i in range(3)]
    assert upload(c, rally, mtype=RALLY).type == C.MAV_MISSION_ACCEPTED
    c.run(0.05)
    assert c.fw.params["RALLY_TOTAL"] == 3
    assert any(m.param_id == "RALLY_TOTAL" and m.param_value == 3 for m in c.of_type("PARAM_VALUE"))
    c.send(C.MAVLink_mission_clear_all_message(1, 1, RALLY))
    c.run(0.05)
    assert c.fw.params["RALLY_TOTAL"] == 0
    square = [(50, 50), (50, -50), (-50, -50), (-50, 50)]
    poly = [item(c, i, C.MAV_CMD_NAV_FENCE_POLYGON_VERTEX_INCLUSION, n, e, 0, p1=4, mtype=FENCE)
            for i, (n, e) in enumerate(square)]
    assert upload(c, poly, mtype=FENCE).type == C.MAV_MISSION_ACCEPTED
    assert c.fw.params["FENCE_TOTAL"] == 6                 # 4 vertices + the return point + the closing point
    circle = [item(c, 4, C.MAV_CMD_NAV_FENCE_CIRCLE_EXCLUSION, 0, 0, 0, p1=30, mtype=FENCE)]
    assert upload(c, poly + circle, mtype=FENCE).type == C.MAV_MISSION_ACCEPTED
    assert c.fw.params["FENCE_TOTAL"] == 7
    assert say(c, C.MAVLink_fence_fetch_point_message(1, 1, 1)) == [
        "Received message (FENCE_FETCH_POINT) is deprecated", "Vehicle contains advanced fences"]
    only_circle = [item(c, 0, C.MAV_CMD_NAV_FENCE_CIRCLE_EXCLUSION, 0, 0, 0, p1=30, mtype=FENCE)]
    assert upload(c, only_circle, mtype=FENCE).type == C.MAV_MISSION_ACCEPTED
    assert c.fw.params["FENCE_TOTAL"] == 0                 # fewer than 3: 0


def test_fence_points_as_arducopter():
    c = ready(Client())
    assert say(c, C.MAVLink_fence_fetch_point_message(1, 1, 0)) == [
        "Received message (FENCE_FETCH_POINT) is deprecated", "Invalid fence point, index past total(0 >= 0)"]
    param_set(c, "FENCE_TOTAL", 6)
    (nothing,) = say(c, C.MAVLink_fence_fetch_point_message(1, 1, 1))
    assert (nothing.idx, nothing.count, nothing.lat, nothing.lng) == (1, 6, 0.0, 0.0)
    pts = [(-35.3632, 149.1652), (-35.3620, 149.1640), (-35.3620, 149.1665), (-35.3645, 149.1665),
           (-35.3645, 149.1640), (-35.3620, 149.1640)]
    texts = [say(c, C.MAVLink_fence_point_message(1, 1, i, 6, lat, lng)) for i, (lat, lng) in enumerate(pts)]
    assert texts == [[], ["AC_Fence: invalid polygon vertex count 1"], ["AC_Fence: invalid polygon vertex count 2"],
                     [], [], []]
    assert say(c, C.MAVLink_fence_point_message(1, 1, 1, 5, -35.3, 149.1)) == [
        "Invalid fence point, bad count (5 vs 6)"]
    assert say(c, C.MAVLink_fence_point_message(1, 1, 6, 6, -35.3, 149.1)) == [
        "Invalid fence point, index past total (6 >= 6)"]
    fetched = [say(c, C.MAVLink_fence_fetch_point_message(1, 1, i))[0] for i in range(6)]
    f32 = lambda d: to_float32(int(to_float32(to_float32(d) * to_float32(1e7))) * to_float32(1e-7))  # noqa: E731
    assert [(p.lat, p.lng) for p in fetched] == [(f32(a), f32(b)) for a, b in pts[:5] + [pts[1]]]
    assert say(c, C.MAVLink_fence_fetch_point_message(1, 1, 6)) == [
        "Invalid fence point, index past total(6 >= 6)"]
    items = download(c, FENCE)                 # what the old protocol wrote, through the new one
    assert [(i.command, i.param1) for i in items] == [(C.MAV_CMD_NAV_FENCE_RETURN_POINT, 0.0)] + [
        (C.MAV_CMD_NAV_FENCE_POLYGON_VERTEX_INCLUSION, 4.0)] * 4
    assert c.fw.fence.present()                # and the fence flies it
    param_set(c, "FENCE_TOTAL", 3)
    assert say(c, C.MAVLink_fence_fetch_point_message(1, 1, 0)) == ["Invalid FENCE_TOTAL"]
    param_set(c, "FENCE_TOTAL", 0)
    assert download(c, FENCE) == []            # 0 clears the fence


def test_without_a_return_point_the_fetch_gives_the_polygons_middle():
    c = ready(Client())
    param_set(c, "FENCE_TOTAL", 6)
    for i, (lat, lng) in enumerate([(-35.36, 149.16), (-35.36, 149.17), (-35.37, 149.17), (-35.37, 149.16)], 1):
        say(c, C.MAVLink_fence_point_message(1, 1, i, 6, lat, lng))
    (p,) = say(c, C.MAVLink_fence_fetch_point_message(1, 1, 0))
    assert (round(p.lat, 4), round(p.lng, 4)) == (-35.365, 149.165)
