"""Mission microservice and AUTO -- without sockets (lockstep)."""

import math

import pytest
from mavclient import Client
from pymavlink.dialects.v20 import ardupilotmega as mavlink

from autopilot.geo import ned_to_global
from autopilot.hal import MemoryStorage
from sitl.app.harness import Harness

C = mavlink
REL = C.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT


def item(c, seq, command, n=0.0, e=0.0, alt=0.0, p1=0.0, p2=0.0, p3=0.0, p4=0.0, frame=REL, mtype=0):
    loc = ned_to_global(c.fw.origin, n, e, 0.0)
    x, y = (int(round(loc.lat_deg * 1e7)), int(round(loc.lon_deg * 1e7))) if (n or e) else (0, 0)
    if frame == C.MAV_FRAME_MISSION:
        x = y = 0
    return C.MAVLink_mission_item_int_message(1, 1, seq, frame, command, 0, 1, p1, p2, p3, p4, x, y, alt, mtype)


def upload(c, items, mtype=0, answer=True):
    """Run the upload protocol as a ground station; returns the final MISSION_ACK (or None)."""
    c.send(C.MAVLink_mission_count_message(1, 1, len(items), mtype))
    for _ in range(400 * 5):
        for m in c.step(1):
            if m.get_type() in ("MISSION_REQUEST_INT", "MISSION_REQUEST") and answer:
                c.send(items[m.seq])
            elif m.get_type() == "MISSION_ACK":
                return m
    return None


def download(c, mtype=0, legacy=False):
    c.send(C.MAVLink_mission_request_list_message(1, 1, mtype))
    count = c.wait("MISSION_COUNT", 0.1).count
    out = []
    for seq in range(count):
        if legacy:
            c.send(C.MAVLink_mission_request_message(1, 1, seq, mtype))
            out.append(c.wait("MISSION_ITEM", 0.1))
        else:
            c.send(C.MAVLink_mission_request_int_message(1, 1, seq, mtype))
            out.append(c.wait("MISSION_ITEM_INT", 0.1))
    c.send(C.MAVLink_mission_ack_message(1, 1, 0, mtype))
    return out


def plan(c):
    return [item(c, 0, C.MAV_CMD_NAV_WAYPOINT),
            item(c, 1, C.MAV_CMD_NAV_TAKEOFF, alt=10),
            item(c, 2, C.MAV_CMD_NAV_WAYPOINT, 20, 0, 10),
            item(c, 3, C.MAV_CMD_NAV_WAYPOINT, 20, 20, 12, p1=2.0, p2=1.0),
            item(c, 4, C.MAV_CMD_NAV_RETURN_TO_LAUNCH)]


def test_upload_download_round_trip_with_home_at_zero():
    c = Client()
    items = plan(c)
    ack = upload(c, items)
    assert ack.type == C.MAV_MISSION_ACCEPTED and (ack.target_system, ack.target_component) == (255, 190)
    got = download(c)
    assert len(got) == 5
    home = got[0]
    assert (home.x, home.y) == (-353632610, 1491652300) and home.z == pytest.approx(584.0)
    for sent, back in zip(items[1:], got[1:]):
        assert (back.command, back.x, back.y, back.z, back.param1, back.param2) == \
            (sent.command, sent.x, sent.y, sent.z, sent.param1, sent.param2)
    legacy = download(c, legacy=True)
    assert legacy[2].x == pytest.approx(items[2].x * 1e-7, abs=5e-6)      # float32 degrees
    assert legacy[2].frame == C.MAV_FRAME_GLOBAL_RELATIVE_ALT


def test_legacy_mission_item_upload():
    c = Client()
    loc = ned_to_global(c.fw.origin, 30.0, 0.0, 0.0)
    items = [C.MAVLink_mission_item_message(1, 1, 0, 0, 16, 0, 1, 0, 0, 0, 0, 0, 0, 0),
             C.MAVLink_mission_item_message(1, 1, 1, 3, 22, 0, 1, 0, 0, 0, 0, 0, 0, 10),
             C.MAVLink_mission_item_message(1, 1, 2, 3, 16, 0, 1, 0, 0, 0, 0, loc.lat_deg, loc.lon_deg, 10)]
    assert upload(c, items).type == C.MAV_MISSION_ACCEPTED
    assert c.fw.missions.items[0][2].x == pytest.approx(loc.lat_deg * 1e7, abs=50)   # float32 degrees


@pytest.mark.parametrize("bad,result", [
    ("command", C.MAV_MISSION_UNSUPPORTED),
    ("frame", C.MAV_MISSION_UNSUPPORTED_FRAME),
    ("lat", C.MAV_MISSION_INVALID_PARAM5_X),
    ("alt", C.MAV_MISSION_INVALID_PARAM7),
    ("nan", C.MAV_MISSION_INVALID_PARAM1),
    ("inf", C.MAV_MISSION_INVALID_PARAM4),
])
def test_items_that_cannot_be_flown_are_refused_at_upload_and_the_old_plan_kept(bad, result):
    c = Client()
    assert upload(c, plan(c)).type == C.MAV_MISSION_ACCEPTED
    before = list(c.fw.missions.items[0])
    items = plan(c)
    if bad == "command":
        items[2] = item(c, 2, C.MAV_CMD_DO_DIGICAM_CONTROL, frame=C.MAV_FRAME_MISSION)
    elif bad == "frame":
        items[2] = item(c, 2, C.MAV_CMD_NAV_WAYPOINT, 20, 0, 10, frame=C.MAV_FRAME_BODY_FRD)
    elif bad == "lat":
        items[2] = C.MAVLink_mission_item_int_message(1, 1, 2, REL, 16, 0, 1, 0, 0, 0, 0, 1_000_000_000, 0, 10, 0)
    elif bad == "alt":
        items[2] = item(c, 2, C.MAV_CMD_NAV_WAYPOINT, 20, 0, math.nan)
    elif bad == "nan":                                   # NaN only in param4 of WAYPOINT, LAND, TAKEOFF
        items[2] = item(c, 2, C.MAV_CMD_DO_JUMP, p1=math.nan, p2=1, frame=C.MAV_FRAME_MISSION)
    elif bad == "inf":                                   # infinity nowhere
        items[2] = item(c, 2, C.MAV_CMD_NAV_WAYPOINT, 20, 0, 10, p4=math.inf)
    assert upload(c, items).type == result
    assert c.fw.missions.items[0] == before


def test_unanswered_requests_are_repeated_then_the_upload_is_abandoned():
    c = Client()
    assert upload(c, plan(c)).type == C.MAV_MISSION_ACCEPTED
    before = list(c.fw.missions.items[0])
    c.received.clear()
    c.send(C.MAVLink_mission_count_message(1, 1, 3, 0))
    c.run(5.0)
    requests = [m for m in c.received if m.get_type() in ("MISSION_REQUEST_INT", "MISSION_REQUEST")]
    assert 5 <= len(requests) <= 7 and all(m.seq == 0 for m in requests)
    assert {m.get_type() for m in requests} == {"MISSION_REQUEST"}     # as MissionItemProtocol sends them
    c.run(27.0)
    ack = c.of_type("MISSION_ACK")[-1]
    assert ack.type == C.MAV_MISSION_OPERATION_CANCELLED
    assert c.fw.missions.items[0] == before


def test_an_out_of_order_item_is_refused_and_asked_for_again():
    c = Client()
    items = plan(c)
    c.send(C.MAVLink_mission_count_message(1, 1, len(items), 0))
    c.step(1)
    c.send(items[1])                          # seq 1 while 0 is expected
    assert c.wait("MISSION_ACK", 0.01).type == C.MAV_MISSION_INVALID_SEQUENCE     # as MissionItemProtocol
    assert c.wait("MISSION_REQUEST", 1.1).seq == 0                               # and asked for again
    c.send(items[0])
    assert c.wait("MISSION_REQUEST", 0.01).seq == 1


def test_clear_all_count_zero_and_fence_rally_types():
    c = Client()
    upload(c, plan(c))
    c.send(C.MAVLink_mission_clear_all_message(1, 1, 0))
    assert c.wait("MISSION_ACK", 0.01).type == C.MAV_MISSION_ACCEPTED
    # as ArduCopter SITL (asked): count 0 after a clear, until home is written again (DO_SET_HOME, arming)
    assert download(c) == []
    c.send(C.MAVLink_command_long_message(1, 1, C.MAV_CMD_DO_SET_HOME, 0, 1, 0, 0, 0, 0, 0, 0))
    assert c.wait("COMMAND_ACK", 0.01).result == C.MAV_RESULT_ACCEPTED
    assert [i.seq for i in download(c)] == [0]                  # home only
    fence = [item(c, i, C.MAV_CMD_NAV_FENCE_POLYGON_VERTEX_INCLUSION, n, e, 0, p1=4, mtype=1)
             for i, (n, e) in enumerate([(50, 50), (50, -50), (-50, -50), (-50, 50)])]
    assert upload(c, fence, mtype=1).type == C.MAV_MISSION_ACCEPTED
    rally = [item(c, 0, C.MAV_CMD_NAV_RALLY_POINT, 10, 10, 20, mtype=2)]
    assert upload(c, rally, mtype=2).type == C.MAV_MISSION_ACCEPTED
    assert len(download(c, mtype=1)) == 4 and len(download(c, mtype=2)) == 1
    bad_fence = [item(c, 0, C.MAV_CMD_NAV_WAYPOINT, 1, 1, 10, mtype=1)]
    assert upload(c, bad_fence, mtype=1).type == C.MAV_MISSION_UNSUPPORTED
    c.send(C.MAVLink_mission_count_message(1, 1, 2, 7))
    assert c.wait("MISSION_ACK", 0.01).type == C.MAV_MISSION_UNSUPPORTED
    assert upload(c, [], mtype=1).type == C.MAV_MISSION_ACCEPTED and c.fw.missions.count(1) == 0


def test_missions_survive_a_restart():
    storage = MemoryStorage()
    c = Client(Harness(storage=storage))
    upload(c, plan(c))
    h2 = Harness(storage=storage)
    assert [i.command for i in h2.firmware.missions.items[0]] == [16, 22, 16, 16, 20]


def run_until_disarmed(c, seconds):
    for _ in range(int(seconds)):
        c.run(1.0)
        if not c.fw.armed:
            return True
    return False


def test_auto_flies_takeoff_waypoints_hold_and_rtl():
    c = Client()
    upload(c, plan(c))
    c.command_long(C.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.step(1)
    c.command_long(C.MAV_CMD_MISSION_START)
    c.step(1)
    assert c.acks(C.MAV_CMD_MISSION_START)[-1].result == 0 and c.fw.mode.name == "AUTO"
    closest = {2: 1e9, 3: 1e9}
    hold_seen = 0
    for _ in range(int(120 * 400)):
        c.step(1)
        e = c.fw.est
        for seq, (n, east, alt) in ((2, (20, 0, 10)), (3, (20, 20, 12))):
            closest[seq] = min(closest[seq], math.sqrt((e.x - n) ** 2 + (e.y - east) ** 2 + (-e.z - alt) ** 2))
        if c.fw.missions.current == 3 and math.hypot(e.vx, e.vy) < 0.05 and math.hypot(e.x - 20, e.y - 20) < 1:
            hold_seen += 1
        if not c.fw.armed:
            break
    assert not c.fw.armed and c.h.vehicle.on_ground
    reached = [m.seq for m in c.of_type("MISSION_ITEM_REACHED")]
    assert reached == [1, 2, 3, 4]
    assert closest[2] <= 2.0 and closest[3] <= 1.0           # within each item's acceptance radius
    assert hold_seen / 400 >= 1.5                              # held ~2 s at item 3
    assert math.hypot(c.fw.est.x, c.fw.est.y) < 0.5            # RTL brought it home
    assert "Reached command #4" in c.texts()
    # AP_Mission::start_command's text as each item starts (ArduCopter SITL, asked 2026-12-24)
    assert [t for t in c.texts() if t.startswith("Mission: ")][:4] == ["Mission: 1 Takeoff", "Mission: 2 WP",
                                                                       "Mission: 3 WP", "Mission: 4 RTL"]


def test_waypoints_are_passed_through_at_wpnav_speed():
    c = Client()
    items = [item(c, 0, 16), item(c, 1, 22, alt=10), item(c, 2, 16, 100, 0, 10), item(c, 3, 16, 200, 0, 10),
             item(c, 4, 16, 200, 10, 10)]
    upload(c, items)
    c.command_long(C.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.command_long(C.MAV_CMD_MISSION_START)
    speed_at_wp2 = None
    for _ in range(60 * 400):
        c.step(1)
        if speed_at_wp2 is None and c.fw.est.x >= 100.0:
            speed_at_wp2 = c.fw.est.vx
    assert speed_at_wp2 == pytest.approx(10.0, rel=0.05)           # WPNAV_SPEED 1000 cm/s, not stopping
    assert [m.seq for m in c.of_type("MISSION_ITEM_REACHED")][:3] == [1, 2, 3]


def test_do_jump_repeats_and_change_speed_and_condition_yaw():
    c = Client()
    items = [item(c, 0, 16), item(c, 1, 22, alt=10),
             item(c, 2, C.MAV_CMD_DO_CHANGE_SPEED, p1=1, p2=3.0, frame=C.MAV_FRAME_MISSION),
             item(c, 3, 16, 15, 0, 10),
             item(c, 4, C.MAV_CMD_CONDITION_YAW, p1=90, p2=45, p3=1, p4=0, frame=C.MAV_FRAME_MISSION),
             item(c, 5, 16, 0.01, 0, 10),                     # home (0, 0 would mean "here")
             item(c, 6, C.MAV_CMD_DO_JUMP, p1=3, p2=1, frame=C.MAV_FRAME_MISSION),
             item(c, 7, C.MAV_CMD_NAV_LOITER_TIME, 0, 0, 10, p1=3)]
    upload(c, items)
    c.command_long(C.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.command_long(C.MAV_CMD_MISSION_START)
    vmax = 0.0
    for _ in range(80 * 400):
        c.step(1)
        vmax = max(vmax, math.hypot(c.fw.est.vx, c.fw.est.vy))
        if c.fw.auto.complete:
            break
    reached = [m.seq for m in c.of_type("MISSION_ITEM_REACHED")]
    assert reached == [1, 3, 5, 3, 5, 7]                      # the jump repeated 3 -> 5 once
    assert 2.7 < vmax < 3.6                                   # DO_CHANGE_SPEED (default is 10 m/s)
    assert math.degrees(c.fw.est.yaw) == pytest.approx(90.0, abs=2.0)
    assert c.fw.armed and c.fw.flying                         # mission ended in the air: it hovers
    c.run(3.0)
    assert math.hypot(c.fw.est.vx, c.fw.est.vy) < 0.1


def test_auto_on_the_ground_waits_for_mission_start_and_land_item_disarms():
    c = Client()
    items = [item(c, 0, 16), item(c, 1, 22, alt=5), item(c, 2, C.MAV_CMD_NAV_LAND, 10, 0, 0)]
    upload(c, items)
    c.command_long(C.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.command_long(C.MAV_CMD_DO_SET_MODE, 1, 3)
    c.run(3.0)
    assert c.fw.mode.name == "AUTO" and c.fw.armed and c.h.vehicle.on_ground   # no throttle, no start
    c.command_long(C.MAV_CMD_MISSION_START)
    assert run_until_disarmed(c, 60)
    e = c.h.vehicle.state
    assert (e.x, e.y, e.z) == pytest.approx((10.0, 0.0, 0.0), abs=0.3)
    assert [m.seq for m in c.of_type("MISSION_ITEM_REACHED")] == [1, 2]


def test_arming_in_auto_follows_auto_options():
    c = Client()
    upload(c, plan(c))
    c.command_long(C.MAV_CMD_DO_SET_MODE, 1, 3)
    c.command_long(C.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.step(2)
    assert not c.fw.armed and any("not armable" in t for t in c.texts())
    c.fw.params.set("AUTO_OPTIONS", 3)
    c.command_long(C.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.run(3.0)
    assert c.fw.armed and c.fw.est.z < -1.0                 # option 2: takes off without throttle


def test_set_current_and_mission_current_stream():
    c = Client()
    upload(c, plan(c))
    c.send(C.MAVLink_mission_set_current_message(1, 1, 3))
    mc = c.wait("MISSION_CURRENT", 0.01)
    assert mc.seq == 3 and mc.total == 4
    c.command_long(C.MAV_CMD_DO_SET_MISSION_CURRENT, 2)
    c.step(1)
    assert c.acks(C.MAV_CMD_DO_SET_MISSION_CURRENT)[-1].result == 0 and c.fw.missions.current == 2
    c.command_long(C.MAV_CMD_DO_SET_MISSION_CURRENT, 42)
    c.step(1)
    assert c.acks(C.MAV_CMD_DO_SET_MISSION_CURRENT)[-1].result == C.MAV_RESULT_DENIED
    c.received.clear()
    c.run(3.0)
    assert len(c.of_type("MISSION_CURRENT")) >= 3


def test_dronekit_simple_goto_mission_item_current_2():
    c = Client()
    c.command_long(C.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.command_long(C.MAV_CMD_NAV_TAKEOFF, p7=10)
    c.run(8.0)
    loc = ned_to_global(c.fw.origin, 15.0, -5.0, 0.0)
    c.send(C.MAVLink_mission_item_message(1, 1, 0, 3, 16, 2, 0, 0, 0, 0, 0, loc.lat_deg, loc.lon_deg, 10))
    assert c.wait("MISSION_ACK", 0.01).type == C.MAV_MISSION_ACCEPTED
    c.run(10.0)
    assert (c.fw.est.x, c.fw.est.y) == pytest.approx((15.0, -5.0), abs=1.0)   # float32 lat/lon: ~1 m


def test_a_first_waypoint_in_slot_zero_is_flown_not_dropped():
    """MAVSDK's Mission plugin puts its first waypoint at seq 0 (MAVSDK's GitHub issue 2023)."""
    c = Client()
    items = [item(c, 0, 16, 0, 20, 10), item(c, 1, 16, 20, 20, 10), item(c, 2, 20)]
    assert upload(c, items).type == C.MAV_MISSION_ACCEPTED
    got = download(c)
    assert (got[0].x, got[0].y) == (items[0].x, items[0].y)        # not replaced by home
    c.command_long(C.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.command_long(C.MAV_CMD_NAV_TAKEOFF, p7=10)
    c.run(8.0)
    c.command_long(C.MAV_CMD_DO_SET_MODE, 1, 3)
    assert run_until_disarmed(c, 120)
    assert [m.seq for m in c.of_type("MISSION_ITEM_REACHED")] == [0, 1, 2]
    # an ordinary home placeholder (absolute frame) at seq 0 is still ignored, as ArduPilot does
    c2 = Client()
    home = item(c2, 0, 16, 0, 20, 10, frame=C.MAV_FRAME_GLOBAL_INT)
    upload(c2, [home, item(c2, 1, 16, 20, 20, 10)])
    assert c2.fw.missions.first_seq() == 1


def _fly_to(c, n, e, alt):
    c.command_long(C.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.step(1)
    c.command_long(C.MAV_CMD_NAV_TAKEOFF, p7=alt)
    c.run(8.0)
    c.fw.goto((n, e, -alt))
    c.run(20.0)
    assert math.hypot(c.fw.est.x - n, c.fw.est.y - e) < 0.5


@pytest.mark.parametrize("params,expected", [
    ({}, (30.0, 40.0)),                                   # the rally point is nearer than home: land there
    ({"RALLY_LIMIT_KM": 0.01}, (0.0, 0.0)),               # 50 m from home, beyond a 10 m limit: home
])
def test_rtl_returns_to_the_nearest_rally_point_and_lands_there(params, expected):
    c = Client()
    rally = [item(c, 0, C.MAV_CMD_NAV_RALLY_POINT, 30.0, 40.0, 25.0, mtype=2),
             item(c, 1, C.MAV_CMD_NAV_RALLY_POINT, -200.0, 0.0, 25.0, mtype=2)]
    assert upload(c, rally, mtype=2).type == C.MAV_MISSION_ACCEPTED
    c.fw.params.update(params)
    _fly_to(c, 40.0, 40.0, 10.0)
    c.command_long(C.MAV_CMD_NAV_RETURN_TO_LAUNCH)
    peak = 0.0
    for _ in range(120 * 4):
        c.step(100)
        peak = max(peak, -c.fw.est.z)
        if not c.fw.armed:
            break
    assert not c.fw.armed and c.h.vehicle.on_ground
    assert (c.fw.est.x, c.fw.est.y) == pytest.approx(expected, abs=0.5)
    if expected == (0.0, 0.0):
        assert peak == pytest.approx(15.0, abs=0.3)             # RTL_ALT
    else:
        assert peak == pytest.approx(25.0, abs=0.3)             # the rally point's altitude


def test_rtl_goes_home_when_home_is_nearer_than_any_rally_point_unless_told_not_to():
    c = Client()
    rally = [item(c, 0, C.MAV_CMD_NAV_RALLY_POINT, 100.0, 0.0, 10.0, mtype=2)]
    assert upload(c, rally, mtype=2).type == C.MAV_MISSION_ACCEPTED
    _fly_to(c, 20.0, 0.0, 10.0)
    assert c.fw.rtl_destination()[2] == "home"
    c.fw.params.set("RALLY_INCL_HOME", 0)
    (n, e), alt, where = c.fw.rtl_destination()
    assert where == "rally point 1" and (n, e) == pytest.approx((100.0, 0.0), abs=0.01) and alt == pytest.approx(10.0)


def test_auto_runs_servo_relay_and_roi_items():
    c = Client()
    items = [item(c, 0, C.MAV_CMD_NAV_WAYPOINT),
             item(c, 1, C.MAV_CMD_NAV_TAKEOFF, alt=10),
             item(c, 2, C.MAV_CMD_DO_SET_ROI_LOCATION, 0.0, 40.0, 0.0),            # look 40 m east
             item(c, 3, C.MAV_CMD_NAV_WAYPOINT, 30, 0, 10, p1=3.0),
             item(c, 4, C.MAV_CMD_DO_SET_SERVO, p1=10, p2=1800, frame=C.MAV_FRAME_MISSION),   # drop the payload
             item(c, 5, C.MAV_CMD_DO_SET_RELAY, p1=1, p2=1, frame=C.MAV_FRAME_MISSION),
             item(c, 6, C.MAV_CMD_DO_SET_ROI_NONE, frame=C.MAV_FRAME_MISSION),
             item(c, 7, C.MAV_CMD_NAV_WAYPOINT, 30, 30, 10)]
    assert upload(c, items).type == C.MAV_MISSION_ACCEPTED
    c.command_long(C.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.step(1)
    c.command_long(C.MAV_CMD_MISSION_START)
    arrived = None
    for _ in range(60 * 40):
        c.step(10)
        if arrived is None and c.fw.missions.current == 3 and math.hypot(c.fw.est.x - 30, c.fw.est.y) < 0.3:
            arrived = math.degrees(c.fw.est.yaw)
            assert c.fw.servo_pwm[9] == 0                       # not before the waypoint is reached
        if c.fw.missions.current == 7:
            break
    assert arrived == pytest.approx(math.degrees(math.atan2(40, -30)), abs=2.0)     # facing the ROI
    assert c.fw.servo_pwm[9] == 1800 and c.fw.relays[1]
    assert c.wait("SERVO_OUTPUT_RAW", 1.0).servo10_raw == 1800


def test_loiter_turns_flies_to_the_edge_and_goes_round_counter_clockwise():
    c = Client()
    items = [item(c, 0, C.MAV_CMD_NAV_WAYPOINT),
             item(c, 1, C.MAV_CMD_NAV_TAKEOFF, alt=10),
             item(c, 2, C.MAV_CMD_NAV_LOITER_TURNS, 30, 0, 10, p1=2, p3=-8.0),     # 2 turns CCW, 8 m
             item(c, 3, C.MAV_CMD_NAV_WAYPOINT, 0.01, 0, 10)]
    assert upload(c, items).type == C.MAV_MISSION_ACCEPTED
    c.command_long(C.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.step(1)
    c.command_long(C.MAV_CMD_MISSION_START)
    radii, angle, swept = [], None, 0.0
    for _ in range(120 * 40):
        c.step(10)
        e = c.fw.est
        if c.fw.mode.stage.value == "circle":
            radii.append(math.hypot(e.x - 30.0, e.y))
            a = math.atan2(e.y, e.x - 30.0)
            if angle is not None:
                swept += math.remainder(a - angle, 2 * math.pi)
            angle = a
        if c.fw.missions.current == 3:
            break
    assert c.fw.missions.current == 3
    assert radii and max(abs(r - 8.0) for r in radii[20:]) < 0.3
    assert swept == pytest.approx(-4 * math.pi, abs=0.3)          # two turns, counter-clockwise
    assert [m.seq for m in c.of_type("MISSION_ITEM_REACHED")] == [1, 2]


def test_missions_arducopter_stores_are_stored_and_altitude_0_keeps_the_altitude():
    """AP_Mission's sanity_check_params and nothing stricter (a CONDITION_YAW of 640 deg from ArduPilot's own
    copter_mission.txt, a DO_JUMP past the end, NaN yaw of a waypoint), and loc_from_cmd's altitude 0."""
    c = Client()
    items = [item(c, 0, 16), item(c, 1, 22, alt=10),
             item(c, 2, C.MAV_CMD_CONDITION_YAW, p1=640, p2=20, p3=1, p4=0, frame=C.MAV_FRAME_MISSION),
             item(c, 3, 16, 20, 0, 0.0, p4=math.nan),              # altitude 0: keep the current one
             item(c, 4, C.MAV_CMD_CONDITION_DELAY, p1=-1, frame=C.MAV_FRAME_MISSION),
             item(c, 5, 16, 20, 20, 0.0),
             item(c, 6, C.MAV_CMD_DO_JUMP, p1=50, p2=1, frame=C.MAV_FRAME_MISSION)]
    assert upload(c, items).type == C.MAV_MISSION_ACCEPTED
    c.command_long(C.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.command_long(C.MAV_CMD_MISSION_START)
    lowest = -math.inf                                             # the greatest z (NED) once under way
    for _ in range(90 * 400):
        c.step(1)
        if 5 in [m.seq for m in c.of_type("MISSION_ITEM_REACHED")]:
            break
        if c.fw.est.x > 1.0:
            lowest = max(lowest, c.fw.est.z)
    assert [m.seq for m in c.of_type("MISSION_ITEM_REACHED")][:3] == [1, 3, 5]
    assert lowest < -9.0                                           # never flown down towards the ground
    assert (c.fw.est.x, c.fw.est.y, c.fw.est.z) == pytest.approx((20.0, 20.0, -10.0), abs=0.5)


def test_do_pause_continue_stops_auto_between_waypoints_and_resumes():
    c = Client()
    items = [item(c, 0, 16), item(c, 1, 22, alt=10), item(c, 2, 16, 100, 0, 10)]
    assert upload(c, items).type == C.MAV_MISSION_ACCEPTED
    c.command_long(C.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.command_long(C.MAV_CMD_MISSION_START)
    c.run(12.0)
    assert 5.0 < c.fw.est.x < 60.0 and c.fw.est.vx > 3.0                 # on the way to waypoint 2
    c.command_long(C.MAV_CMD_DO_PAUSE_CONTINUE, 0)
    c.step(2)
    assert c.acks(C.MAV_CMD_DO_PAUSE_CONTINUE)[-1].result == C.MAV_RESULT_ACCEPTED
    c.run(8.0)
    stopped_at = c.fw.est.x
    c.run(3.0)
    assert abs(c.fw.est.vx) < 0.05 and c.fw.est.x == pytest.approx(stopped_at, abs=0.15) and stopped_at < 95.0
    c.command_long(C.MAV_CMD_DO_PAUSE_CONTINUE, 0)                       # already paused
    c.step(2)
    assert c.acks(C.MAV_CMD_DO_PAUSE_CONTINUE)[-1].result == C.MAV_RESULT_FAILED and "Failed to pause" in c.texts()
    c.command_long(C.MAV_CMD_DO_PAUSE_CONTINUE, 2)
    c.step(2)
    assert c.acks(C.MAV_CMD_DO_PAUSE_CONTINUE)[-1].result == C.MAV_RESULT_DENIED
    c.command_long(C.MAV_CMD_DO_PAUSE_CONTINUE, 1)
    c.step(2)
    assert c.acks(C.MAV_CMD_DO_PAUSE_CONTINUE)[-1].result == C.MAV_RESULT_ACCEPTED
    assert c.wait("MISSION_ITEM_REACHED", 40.0, lambda m: m.seq == 2) is not None
    c.command_long(C.MAV_CMD_DO_SET_MODE, 1, 0)                          # STABILIZE has nothing to pause
    c.command_long(C.MAV_CMD_DO_PAUSE_CONTINUE, 0)
    c.step(2)
    assert c.acks(C.MAV_CMD_DO_PAUSE_CONTINUE)[-1].result == C.MAV_RESULT_FAILED


def test_mission_write_partial_list_replaces_a_range_and_keeps_the_rest():
    c = Client()
    items = plan(c)
    assert upload(c, items).type == C.MAV_MISSION_ACCEPTED
    before = list(c.fw.missions.items[0])
    new = item(c, 2, 16, 33, 0, 12)
    c.send(C.MAVLink_mission_write_partial_list_message(1, 1, 2, 2, 0))
    req = c.wait("MISSION_REQUEST", 0.01)
    assert req is not None and req.seq == 2
    c.send(new)
    ack = c.wait("MISSION_ACK", 0.1)
    assert ack.type == C.MAV_MISSION_ACCEPTED
    after = c.fw.missions.items[0]
    assert len(after) == len(before) and after[2].z == 12.0
    assert [a for i, a in enumerate(after) if i != 2] == [b for i, b in enumerate(before) if i != 2]
    c.send(C.MAVLink_mission_write_partial_list_message(1, 1, 3, 2, 0))          # end before start
    assert c.wait("MISSION_ACK", 0.01).type == C.MAV_MISSION_ERROR
    c.send(C.MAVLink_mission_write_partial_list_message(1, 1, 1, len(after) + 1, 0))   # past the end
    assert c.wait("MISSION_ACK", 0.01).type == C.MAV_MISSION_ERROR
    assert "Flight plan update rejected" in c.texts() and c.fw.missions.items[0] == after


def test_auto_rtl_flies_the_landing_sequence_nearest_the_vehicle():
    c = Client()
    plain = [item(c, 0, 16), item(c, 1, 22, alt=10), item(c, 2, 16, 40, 0, 10)]
    assert upload(c, plain).type == C.MAV_MISSION_ACCEPTED
    c.command_long(C.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.command_long(C.MAV_CMD_NAV_TAKEOFF, p7=10)
    c.run(6.0)
    c.command_long(C.MAV_CMD_DO_SET_MODE, 1, 27)                         # no DO_LAND_START: refused
    c.step(2)
    assert c.fw.mode.name == "GUIDED" and c.acks(C.MAV_CMD_DO_SET_MODE)[-1].result == C.MAV_RESULT_FAILED
    assert "Mode change to AUTO RTL failed: No landing sequence found" in [t for _, _, t in c.fw.events]
    items = [item(c, 0, 16), item(c, 1, 22, alt=10), item(c, 2, 16, 40, 0, 10),
             item(c, 3, C.MAV_CMD_DO_LAND_START, 60, 0, 0),              # far away
             item(c, 4, 16, 60, 10, 10), item(c, 5, C.MAV_CMD_NAV_LAND, 60, 10, 0),
             item(c, 6, C.MAV_CMD_DO_LAND_START, 5, 0, 0),               # near
             item(c, 7, 16, 0, 15, 10), item(c, 8, C.MAV_CMD_NAV_LAND, 0, 15, 0)]
    assert upload(c, items).type == C.MAV_MISSION_ACCEPTED
    c.command_long(C.MAV_CMD_DO_LAND_START)                              # the command: AUTO_RTL
    c.step(2)
    assert c.acks(C.MAV_CMD_DO_LAND_START)[-1].result == C.MAV_RESULT_ACCEPTED and c.fw.mode.number == 27
    assert c.wait("HEARTBEAT", 1.5).custom_mode == 27
    assert c.wait("HEARTBEAT", 60.0, lambda h: not h.base_mode & C.MAV_MODE_FLAG_SAFETY_ARMED) is not None
    assert (c.fw.est.x, c.fw.est.y) == pytest.approx((0.0, 15.0), abs=0.5)       # landed where item 8 says
    assert [m.seq for m in c.of_type("MISSION_ITEM_REACHED")][-2:] == [7, 8]
    c.fw.params.set("AUTO_OPTIONS", 1)                                   # arming in AUTO allowed, not AUTO_RTL
    c.command_long(C.MAV_CMD_DO_SET_MODE, 1, 27)
    c.command_long(C.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.step(2)
    assert c.fw.mode.number == 27 and not c.fw.armed and "Arm: Mode AUTO_RTL not armable" in c.texts()


def test_items_for_hardware_the_vehicle_lacks_are_taken_and_flown_past_as_arducopter_sitl():
    """DO_MOUNT_CONTROL (no mount), DO_WINCH (no winch), DO_GUIDED_LIMITS (no NAV_GUIDED_ENABLE flown) and the
    DO_RETURN_PATH_START marker: ModeAuto::start_command runs them, changing nothing here; an upload takes
    them (refusing them would refuse plans ArduCopter flies) and AUTO goes on to the next waypoint."""
    c = Client()
    items = [item(c, 0, C.MAV_CMD_NAV_WAYPOINT), item(c, 1, C.MAV_CMD_NAV_TAKEOFF, alt=10),
             item(c, 2, C.MAV_CMD_DO_MOUNT_CONTROL, p1=-30.0, frame=C.MAV_FRAME_MISSION),
             item(c, 3, C.MAV_CMD_DO_WINCH, p1=1, p2=1, p3=2.0, frame=C.MAV_FRAME_MISSION),
             item(c, 4, C.MAV_CMD_DO_GUIDED_LIMITS, p1=30, p2=5, p3=50, p4=100, frame=C.MAV_FRAME_MISSION),
             item(c, 5, C.MAV_CMD_DO_RETURN_PATH_START, frame=C.MAV_FRAME_MISSION),
             item(c, 6, C.MAV_CMD_NAV_WAYPOINT, 15, 0, 10), item(c, 7, C.MAV_CMD_NAV_LAND)]
    assert upload(c, items).type == C.MAV_MISSION_ACCEPTED
    assert [i.command for i in c.fw.missions.items[0]][2:6] == [205, 42600, 222, 188]
    c.command_long(C.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.command_long(C.MAV_CMD_MISSION_START)
    assert run_until_disarmed(c, 90)
    assert [m.seq for m in c.of_type("MISSION_ITEM_REACHED")] == [1, 6, 7]
    assert math.hypot(c.fw.est.x - 15, c.fw.est.y) < 1.0
    assert not any("Mission" in t and "fail" in t.lower() for t in c.texts())


def test_the_statustexts_of_a_flight_are_arducopter_sitls():
    """The texts ArduCopter SITL sent for the same flight (asked 2026-12-24: a mission uploaded, GUIDED, armed,
    a takeoff to 10 m, RTL until disarmed, then a fence uploaded): no text for a mode change, a takeoff, a
    touchdown or RTL's stages; "Disarming motors" with no reason; AP_Baro's "Field Elevation Set" when the
    EKF's origin is set."""
    c = Client(mode=None)
    upload(c, plan(c))
    c.command_long(C.MAV_CMD_DO_SET_MODE, 1, 4)
    c.command_long(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.step(1)
    c.command_long(mavlink.MAV_CMD_NAV_TAKEOFF, p7=10)
    c.run(10.0)
    c.command_long(mavlink.MAV_CMD_DO_SET_MODE, 1, 6)
    for _ in range(60):
        c.run(1.0)
        if not c.fw.armed:
            break
    c.run(1.0)
    corners = [(20.0, 20.0), (20.0, -20.0), (-20.0, -20.0), (-20.0, 20.0)]
    fence = []
    for i, (n, e) in enumerate(corners):
        loc = ned_to_global(c.fw.origin, n, e, 0.0)
        fence.append(mavlink.MAVLink_mission_item_int_message(
            1, 1, i, mavlink.MAV_FRAME_GLOBAL_INT, mavlink.MAV_CMD_NAV_FENCE_POLYGON_VERTEX_INCLUSION, 0, 1, 4, 0, 0,
            0, int(loc.lat_deg * 1e7), int(loc.lon_deg * 1e7), 0, 1))
    upload(c, fence, mtype=1)
    said = [t for t in c.texts() if not t.startswith(("EKF3", "GPS", "PreArm"))]
    # (ArduCopter SITL set its field elevation 20 s into its boot, after the upload; here the origin is set
    # at once, before it)
    assert said == ["Field Elevation Set: 584m", "Flight plan received", "Arming motors", "Disarming motors",
                    "Fence Indexed OK"]


def test_every_command_a_mission_takes_has_its_ap_mission_name():
    from autopilot import mission
    taken = mission.NAV_COMMANDS | mission.DO_COMMANDS | mission.CONDITION_COMMANDS
    assert taken - set(mission.COMMAND_TYPES) == set()
