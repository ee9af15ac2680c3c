"""Geofence: zones and breach logic (unit), and ArduCopter's reactions in closed loop (socket-free MAVLink)."""

import math

import pytest
from mavclient import Client
from pymavlink.dialects.v20 import ardupilotmega as mavlink
from test_mavlink_missions import item, upload

from autopilot.fence import (
    ALT_MAX,
    ALT_MIN,
    CIRCLE,
    POLYGON,
    Fence,
    FenceError,
    Zones,
    inside_polygon,
    zones_from_items,
)
from autopilot.geo import Location
from autopilot.mission import FENCE, MissionItem
from autopilot.params import ParameterRegistry

C = mavlink
SQUARE = ((40.0, 40.0), (40.0, -40.0), (-40.0, -40.0), (-40.0, 40.0))
ORIGIN = Location(-35.363261, 149.165230, 584.0)


# --- zones and the breach logic -------------------------------------------------------------

def test_point_in_polygon_even_odd_with_a_concave_outline():
    assert inside_polygon(0.0, 0.0, SQUARE) and not inside_polygon(41.0, 0.0, SQUARE)
    notch = ((0, 0), (0, 10), (10, 10), (10, 6), (4, 6), (4, 4), (10, 4), (10, 0))   # a U open to the north
    assert inside_polygon(2, 5, notch) and not inside_polygon(7, 5, notch) and inside_polygon(7, 2, notch)


def local_item(seq, command, n, e, p1):
    return MissionItem(seq, C.MAV_FRAME_LOCAL_NED, command, 0, 1, p1, 0, 0, 0, int(n * 1e4), int(e * 1e4), 0.0,
                       FENCE)


def test_zones_from_items_and_their_errors():
    v = C.MAV_CMD_NAV_FENCE_POLYGON_VERTEX_INCLUSION
    items = [local_item(i, v, n, e, 4) for i, (n, e) in enumerate(SQUARE)]
    items.append(local_item(4, C.MAV_CMD_NAV_FENCE_CIRCLE_EXCLUSION, 10.0, 10.0, 5.0))
    items.append(local_item(5, C.MAV_CMD_NAV_FENCE_RETURN_POINT, 0.0, 0.0, 0))
    z = zones_from_items(items, ORIGIN)
    assert z.count == 2 and [v for p in z.inclusion_polygons[0] for v in p] == pytest.approx(
        [v for p in SQUARE for v in p])
    assert not z.breached(0.0, 0.0) and z.breached(50.0, 0.0) and z.breached(11.0, 11.0)
    with pytest.raises(FenceError, match="cut short"):
        zones_from_items(items[:3], ORIGIN)
    with pytest.raises(FenceError, match="3 or more"):
        zones_from_items([local_item(0, v, 1, 1, 2), local_item(1, v, 2, 2, 2)], ORIGIN)
    with pytest.raises(FenceError, match="positive radius"):
        zones_from_items([local_item(0, C.MAV_CMD_NAV_FENCE_CIRCLE_INCLUSION, 0, 0, 0)], ORIGIN)


def enabled_fence(**values):
    p = ParameterRegistry.from_defaults()
    p.update({"FENCE_ENABLE": 1, **values})
    f = Fence()
    f.configure(p)
    return f


def test_altitude_breach_backup_fence_and_clearing():
    f = enabled_fence(FENCE_ALT_MAX=50.0)
    assert f.check(0, 0, 49.0, 0, 0, 0) == 0 and f.breaches == 0
    assert f.check(0, 0, 51.0, 0, 0, 1) == ALT_MAX and f.breach_distance(ALT_MAX) == pytest.approx(1.0)
    assert f.check(0, 0, 60.0, 0, 0, 2) == 0                  # the same breach, still inside the backup
    assert f.check(0, 0, 71.5, 0, 0, 3) == ALT_MAX            # 20 m past the first breach: a new one
    assert f.breach_count == 2 and f.breach_time_us == 1
    assert f.check(0, 0, 40.0, 0, 0, 4) == 0 and f.breaches == 0
    assert f.prearm_failure() is None


def test_circle_floor_polygon_and_a_disabled_fence():
    f = enabled_fence(FENCE_TYPE=CIRCLE | ALT_MIN | POLYGON, FENCE_RADIUS=100.0, FENCE_ALT_MIN=5.0)
    f.zones = Zones(exclusion_circles=((0.0, 50.0, 10.0),))
    assert f.check(99, 0, 10, 99, 0, 0) == 0
    assert f.check(100.5, 0, 10, 100.5, 0, 1) == CIRCLE
    assert f.check(0, 0, 4.0, 0, 0, 2) == ALT_MIN
    assert f.check(0, 48, 10, 0, 48, 3) == POLYGON
    assert f.breaches == POLYGON                              # back inside the circle and above the floor
    assert f.prearm_failure() == "vehicle outside fence (polygon)"
    assert not f.destination_allowed(0, 50, 10, 0, 50) and f.destination_allowed(0, 0, 10, 0, 0)
    off = enabled_fence(FENCE_ENABLE=0)
    assert off.check(1e4, 0, 1e3, 1e4, 0, 0) == 0 and off.prearm_failure() is None


def test_a_mode_change_during_a_breach_gives_ten_seconds_to_recover():
    f = enabled_fence(FENCE_TYPE=CIRCLE, FENCE_RADIUS=50.0)
    assert f.check(60, 0, 10, 60, 0, 0) == CIRCLE
    f.manual_recovery_start(1_000_000)
    assert f.check(200, 0, 10, 200, 0, 5_000_000) == 0        # far beyond the backup, but recovering
    assert f.check(200, 0, 10, 200, 0, 11_000_001) == CIRCLE


@pytest.mark.parametrize("values,message", [
    ({"FENCE_TYPE": POLYGON}, "none selected"),
    ({"FENCE_ALT_MAX": 10.0, "FENCE_ALT_MIN": 8.0, "FENCE_MARGIN": 2.0}, "FENCE_MARGIN too big"),
    ({"FENCE_ALT_MAX": 10.0, "FENCE_ALT_MIN": 20.0}, "FENCE_ALT_MAX < FENCE_ALT_MIN"),
])
def test_prearm_checks(values, message):
    assert message in enabled_fence(**values).prearm_failure()


# --- closed loop ---------------------------------------------------------------------------

def fly(c, alt=10.0):
    c.command_long(C.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.step(1)
    c.command_long(C.MAV_CMD_NAV_TAKEOFF, p7=alt)
    c.run(10.0)
    assert c.fw.armed and -c.fw.est.z > alt - 0.3


def set_params(c, **values):
    for name, value in values.items():
        c.send(C.MAVLink_param_set_message(1, 1, name.encode(), value, C.MAV_PARAM_TYPE_REAL32))
    c.step(2)


def goto(c, n, e, d):
    c.send(C.MAVLink_set_position_target_local_ned_message(0, 1, 1, C.MAV_FRAME_LOCAL_NED, 3576, n, e, d,
                                                           0, 0, 0, 0, 0, 0, 0, 0))


def fly_velocity(c, vn, ve, vd, until, seconds=30.0) -> bool:
    """Stream a GUIDED velocity target (every 0.5 s, inside GUID_TIMEOUT) until a STATUSTEXT satisfies ``until``."""
    for _ in range(int(seconds * 2)):
        c.send(C.MAVLink_set_position_target_local_ned_message(0, 1, 1, C.MAV_FRAME_LOCAL_NED, 0b110111000111,
                                                               0, 0, 0, vn, ve, vd, 0, 0, 0, 0, 0))
        if c.wait("STATUSTEXT", 0.5, until) is not None:
            return True
    return False


def test_climbing_through_the_ceiling_returns_home_and_lands():
    c = Client()
    set_params(c, FENCE_ENABLE=1, FENCE_ALT_MAX=20.0)
    fly(c)
    status = c.wait("SYS_STATUS", 1.0)
    assert status.onboard_control_sensors_enabled & C.MAV_SYS_STATUS_GEOFENCE
    assert status.onboard_control_sensors_health & C.MAV_SYS_STATUS_GEOFENCE
    goto(c, 0, 0, -40.0)                                          # a target above the ceiling is refused ...
    c.step(4)
    assert c.texts()[-1] == "Setpoint ignored: Guided target outside the fence"
    assert c.fw.guided.target_pos[2] > -10.5
    assert fly_velocity(c, 0, 0, -2.0, lambda t: t.text == "Fence breached: max altitude")   # ... a climb is not
    assert c.fw.mode.name == "RTL" and -c.fw.est.z >= 20.0
    st = c.wait("FENCE_STATUS", 1.0)
    assert st.breach_status == 1 and st.breach_type == C.FENCE_BREACH_MAXALT and st.breach_count == 1
    assert not c.wait("SYS_STATUS", 1.0).onboard_control_sensors_health & C.MAV_SYS_STATUS_GEOFENCE
    assert c.wait("HEARTBEAT", 90.0, lambda h: not h.base_mode & C.MAV_MODE_FLAG_SAFETY_ARMED) is not None
    assert c.h.vehicle.on_ground and math.hypot(c.fw.est.x, c.fw.est.y) < 1.0
    assert c.wait("FENCE_STATUS", 1.0).breach_status == 0          # cleared once back below the ceiling


def test_an_uploaded_polygon_refuses_targets_outside_and_a_breach_lands_far_out():
    c = Client()
    fence = [item(c, i, C.MAV_CMD_NAV_FENCE_POLYGON_VERTEX_INCLUSION, n, e, 0, p1=4, mtype=1)
             for i, (n, e) in enumerate(SQUARE)]
    assert upload(c, fence, mtype=1).type == C.MAV_MISSION_ACCEPTED
    set_params(c, FENCE_ENABLE=1, FENCE_TYPE=POLYGON, FENCE_ACTION=2)       # 2: always land
    fly(c)
    goto(c, 80.0, 0.0, -10.0)
    c.step(4)
    assert "Guided target outside the fence" in c.texts()[-1] and c.fw.guided.target_pos[0] < 1.0
    assert fly_velocity(c, 4.0, 0, 0, lambda t: t.text == "Fence breached: polygon")         # 4 m/s north
    assert c.fw.est.x == pytest.approx(40.0, abs=1.0) and c.fw.mode.name == "LAND"
    assert c.wait("HEARTBEAT", 60.0, lambda h: not h.base_mode & C.MAV_MODE_FLAG_SAFETY_ARMED) is not None


def test_inside_an_exclusion_zone_on_the_ground_arming_is_refused():
    c = Client()
    keep_out = [item(c, 0, C.MAV_CMD_NAV_FENCE_CIRCLE_EXCLUSION, 1.0, 0.0, 0, p1=20.0, mtype=1)]
    assert upload(c, keep_out, mtype=1).type == C.MAV_MISSION_ACCEPTED
    set_params(c, FENCE_ENABLE=1, FENCE_TYPE=POLYGON)
    c.run(0.2)
    c.command_long(C.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    ack = c.wait("COMMAND_ACK", 0.1)
    assert ack.result == C.MAV_RESULT_FAILED and not c.fw.armed
    assert "PreArm: Fence: vehicle outside fence (polygon)" in c.texts()
    c.command_long(C.MAV_CMD_DO_FENCE_ENABLE, 0)                   # a ground station switches it off
    assert c.wait("COMMAND_ACK", 0.1).result == C.MAV_RESULT_ACCEPTED and c.fw.params["FENCE_ENABLE"] == 0
    c.run(0.2)
    c.command_long(C.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    assert c.wait("COMMAND_ACK", 0.1).result == C.MAV_RESULT_ACCEPTED and c.fw.armed


def test_a_malformed_fence_upload_is_refused_and_the_old_one_kept():
    c = Client()
    good = [item(c, 0, C.MAV_CMD_NAV_FENCE_CIRCLE_INCLUSION, 0.0, 0.0, 0, p1=100.0, mtype=1)]
    assert upload(c, good, mtype=1).type == C.MAV_MISSION_ACCEPTED
    cut = [item(c, i, C.MAV_CMD_NAV_FENCE_POLYGON_VERTEX_INCLUSION, n, e, 0, p1=4, mtype=1)
           for i, (n, e) in enumerate(SQUARE[:3])]
    assert upload(c, cut, mtype=1).type == C.MAV_MISSION_INVALID
    c.step(1)
    said = "".join(c.texts())                                  # long texts come in 50-character chunks
    assert "Fence upload refused: fence item 0: polygon of 4 vertices is cut short" in said
    assert c.fw.missions.count(1) == 1


def test_fence_status_only_while_enabled():
    c = Client()
    c.run(3.0)
    assert not c.of_type("FENCE_STATUS")
    c.command_long(C.MAV_CMD_DO_FENCE_ENABLE, 1)
    assert c.wait("FENCE_STATUS", 2.0).breach_status == 0
    c.command_long(C.MAV_CMD_REQUEST_MESSAGE, C.MAVLINK_MSG_ID_FENCE_STATUS)
    assert c.wait("COMMAND_ACK", 0.1).result == C.MAV_RESULT_ACCEPTED
