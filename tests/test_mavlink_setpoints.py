"""Guided setpoints -- without sockets (lockstep)."""

import math

import pytest
from mavclient import Client
from pymavlink.dialects.v20 import ardupilotmega as mavlink

from autopilot.geo import ned_to_global
from sitl.analysis.step_response import step_metrics
from sitl.analysis.tuning import GOALS

POS_ONLY = 3576          # what pymavlink scripts send
POS_YAW = 2552           # MAVSDK offboard position + yaw
VEL_ONLY = 0b110111000111
ACC_ONLY = 0b110000111111


def flying(alt=10.0) -> Client:
    c = Client()
    c.command_long(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.command_long(mavlink.MAV_CMD_NAV_TAKEOFF, p7=alt)
    c.run(alt / 2.5 + 4.0)
    return c


def local(c, frame, mask, x=0, y=0, z=0, vx=0, vy=0, vz=0, ax=0, ay=0, az=0, yaw=0, yaw_rate=0):
    c.send(mavlink.MAVLink_set_position_target_local_ned_message(0, 1, 1, frame, mask, x, y, z, vx, vy, vz,
                                                                 ax, ay, az, yaw, yaw_rate))


def test_position_target_flies_a_square_without_overshoot():
    c = flying(5.0)
    corners = [(10, 0), (10, 10), (0, 10), (0, 0)]
    for n, e in corners:
        local(c, mavlink.MAV_FRAME_LOCAL_NED, POS_ONLY, n, e, -5.0)
        worst = 0.0
        start = (c.fw.est.x, c.fw.est.y)
        for _ in range(12 * 400):
            c.step(1)
            # distance beyond the corner along the leg
            leg = (n - start[0], e - start[1])
            length = math.hypot(*leg)
            along = ((c.fw.est.x - start[0]) * leg[0] + (c.fw.est.y - start[1]) * leg[1]) / length
            worst = max(worst, along - length)
        assert (c.fw.est.x, c.fw.est.y, c.fw.est.z) == pytest.approx((n, e, -5.0), abs=0.1)
        assert worst <= 0.05 * 10.0


@pytest.mark.parametrize("axis", [0, 1])
def test_a_1_m_position_step_from_the_estimate_overshoots_under_5_percent_and_follows_its_reference(axis):
    """The issue's probe over MAVLink (lockstep): hover at 10 m, then LOCAL_POSITION_NED + 1 m north or east
    by SET_POSITION_TARGET_LOCAL_NED; as the script sees it (LOCAL_POSITION_NED: the estimate), its peak and its
    settling into the 2 % band, Table 2's figures (ArduCopter's default tune: 4.5 %; this vehicle's unjerked
    shaping of before: 18.7 %), settled within FLOWN_TRACKING_S of GUIDED's shaped reference alone (which
    passes the target by 4.3 %, as ArduCopter's, and settles in ~4.4 s); the truth's peak too (it differs by
    the navigation error: the GPS's 1 cm resolution, the filter's lag behind the gyros' drift)."""
    c = flying(10.0)
    c.run(10.0)
    e = c.fw.est
    target = [e.x, e.y, e.z]
    target[axis] += 1.0
    start = (e.x, e.y)[axis]
    truth0 = (c.h.vehicle.state.x, c.h.vehicle.state.y)[axis]
    local(c, mavlink.MAV_FRAME_LOCAL_NED, POS_ONLY, *target)
    t, trace, truth = [], [], []
    for i in range(12 * 400):
        c.step(1)
        t.append((i + 1) / 400)
        trace.append((e.x, e.y)[axis])
        truth.append((c.h.vehicle.state.x, c.h.vehicle.state.y)[axis])
    m = step_metrics(t, trace, start, 1.0)
    assert m.overshoot_pct <= 5.0 and m.settle_s <= GOALS[f"{('x', 'y')[axis]} flown"] and m.sse_pct <= 2.0, m
    assert step_metrics(t, truth, truth0, 1.0).overshoot_pct <= 5.0


def test_long_moves_are_flown_at_the_speed_limit():
    c = flying(10.0)
    c.fw.params.set("WPNAV_SPEED", 800)
    local(c, mavlink.MAV_FRAME_LOCAL_NED, POS_YAW, 150.0, 0.0, -10.0, yaw=0.0)
    speeds = []
    for _ in range(40 * 400):
        c.step(1)
        speeds.append(c.fw.est.vx)
    assert max(speeds) == pytest.approx(8.0, rel=0.06)
    assert sum(1 for v in speeds if v > 7.8) / 400 > 10.0          # at the limit for over 10 s
    assert c.fw.est.x == pytest.approx(150.0, abs=0.1)
    assert max(c.of_type("GLOBAL_POSITION_INT"), key=lambda m: m.vx).vx == pytest.approx(800, rel=0.06)


def test_climb_and_descent_limits():
    c = flying(10.0)
    local(c, mavlink.MAV_FRAME_LOCAL_NED, POS_ONLY, 0, 0, -40.0)
    up = 0.0
    for _ in range(20 * 400):
        c.step(1)
        up = max(up, -c.fw.est.vz)
    assert up == pytest.approx(2.5, rel=0.05)
    local(c, mavlink.MAV_FRAME_LOCAL_NED, POS_ONLY, 0, 0, -10.0)
    down = 0.0
    for _ in range(30 * 400):
        c.step(1)
        down = max(down, c.fw.est.vz)
    assert down == pytest.approx(1.5, rel=0.05)


def test_velocity_target_moves_then_stops_when_not_refreshed():
    c = flying(10.0)
    local(c, mavlink.MAV_FRAME_LOCAL_NED, VEL_ONLY, vx=2.0, vy=-1.0)
    c.run(2.5)
    assert (c.fw.est.vx, c.fw.est.vy) == pytest.approx((2.0, -1.0), abs=0.1)
    c.run(3.0)                                        # > GUID_TIMEOUT (3 s) after the last setpoint
    assert math.hypot(c.fw.est.vx, c.fw.est.vy) < 0.1
    x = c.fw.est.x
    c.run(3.0)
    assert c.fw.est.x == pytest.approx(x, abs=0.1)


def test_body_frames_rotate_by_heading_and_offsets_add_to_position():
    c = flying(10.0)
    c.command_long(mavlink.MAV_CMD_CONDITION_YAW, 90, 0, 1, 0)
    c.run(5.0)
    local(c, mavlink.MAV_FRAME_BODY_OFFSET_NED, POS_ONLY, 5.0, 0.0, 0.0)    # 5 m forward = 5 m east
    c.run(10.0)
    assert (c.fw.est.x, c.fw.est.y) == pytest.approx((0.0, 5.0), abs=0.15)
    local(c, mavlink.MAV_FRAME_LOCAL_OFFSET_NED, POS_ONLY, -2.0, 0.0, -3.0)
    c.run(10.0)
    assert (c.fw.est.x, c.fw.est.y, c.fw.est.z) == pytest.approx((-2.0, 5.0, -13.0), abs=0.15)


def test_acceleration_target():
    c = flying(10.0)
    local(c, mavlink.MAV_FRAME_LOCAL_NED, ACC_ONLY, ax=1.0)
    c.run(1.0)
    assert c.fw.est.vx > 0.5


def test_yaw_rate_target():
    c = flying(10.0)
    mask = VEL_ONLY & ~(1 << 11) | (1 << 10)           # velocity + yaw rate
    for _ in range(20):
        local(c, mavlink.MAV_FRAME_LOCAL_NED, mask, yaw_rate=0.3)
        c.run(0.1)
    assert c.fw.est.r == pytest.approx(0.3, abs=0.05)


def test_global_int_targets_relative_and_amsl():
    c = flying(10.0)
    goal = ned_to_global(c.fw.origin, 20.0, 10.0, 0.0)
    c.send(mavlink.MAVLink_set_position_target_global_int_message(
        0, 1, 1, mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT, POS_ONLY, int(goal.lat_deg * 1e7),
        int(goal.lon_deg * 1e7), 12.0, 0, 0, 0, 0, 0, 0, 0, 0))
    c.run(12.0)
    assert (c.fw.est.x, c.fw.est.y, c.fw.est.z) == pytest.approx((20.0, 10.0, -12.0), abs=0.1)
    c.send(mavlink.MAVLink_set_position_target_global_int_message(
        0, 1, 1, mavlink.MAV_FRAME_GLOBAL_INT, POS_ONLY, int(goal.lat_deg * 1e7), int(goal.lon_deg * 1e7),
        584.0 + 20.0, 0, 0, 0, 0, 0, 0, 0, 0))
    c.run(8.0)
    assert c.fw.est.z == pytest.approx(-20.0, abs=0.1)


def test_attitude_target_tilts_and_thrust_half_holds_altitude():
    c = flying(10.0)
    roll = math.radians(10)
    q = [math.cos(roll / 2), math.sin(roll / 2), 0.0, 0.0]
    for _ in range(10):
        c.send(mavlink.MAVLink_set_attitude_target_message(0, 1, 1, 0b00000111, q, 0, 0, 0, 0.5))
        c.run(0.1)
    assert c.fw.est.roll == pytest.approx(roll, abs=0.02)
    assert c.fw.est.z == pytest.approx(-10.0, abs=0.3)
    assert c.fw.est.vy > 0.5                                  # rolled right: accelerating east


@pytest.mark.parametrize("kind", ["nan", "inf", "far", "below", "mask", "frame", "fast"])
def test_bad_setpoints_never_reach_the_controller(kind):
    c = flying(10.0)
    before = c.fw.targets.pos_ned
    frame, mask, x, vx = mavlink.MAV_FRAME_LOCAL_NED, POS_ONLY, 5.0, 0.0
    z = -10.0
    if kind == "nan":
        x = math.nan
    elif kind == "inf":
        x = math.inf
    elif kind == "far":
        x = 5_000_000.0
    elif kind == "below":
        z = 30.0
    elif kind == "mask":
        mask = 0b111111111111 & ~(1 << 9)
    elif kind == "frame":
        frame = mavlink.MAV_FRAME_MISSION
    elif kind == "fast":
        mask, vx = VEL_ONLY, 500.0
    local(c, frame, mask, x, 0.0, z, vx=vx)
    c.run(2.0)
    assert c.fw.targets.pos_ned == pytest.approx(before, abs=1e-6)
    assert (c.fw.est.x, c.fw.est.y, c.fw.est.z) == pytest.approx((0.0, 0.0, -10.0), abs=0.05)
    assert any(t.startswith("Setpoint ignored") for t in c.texts())


def test_setpoints_outside_guided_are_ignored():
    c = flying(10.0)
    c.command_long(mavlink.MAV_CMD_DO_SET_MODE, 1, 17)
    c.step(1)
    local(c, mavlink.MAV_FRAME_LOCAL_NED, POS_ONLY, 10.0, 0.0, -10.0)
    c.run(3.0)
    assert abs(c.fw.est.x) < 0.05
    assert any("not in GUIDED" in t for t in c.texts())


def test_repeated_bad_setpoints_are_reported_at_a_limited_rate():
    c = flying(10.0)
    for _ in range(40):                   # 20 Hz for 2 s
        local(c, mavlink.MAV_FRAME_LOCAL_NED, POS_ONLY, math.nan, 0, -10)
        c.run(0.05)
    assert 1 <= sum(t.startswith("Setpoint ignored") for t in c.texts()) <= 2


def test_guided_nogps_flies_attitude_targets_from_the_ground_and_levels_when_they_stop():
    import math

    from mavclient import Client
    from pymavlink.dialects.v20 import ardupilotmega as mavlink
    c = Client()
    c.command_long(mavlink.MAV_CMD_DO_SET_MODE, 1, 20)
    c.step(1)
    assert c.fw.mode.name == "GUIDED_NOGPS"
    c.command_long(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.command_long(mavlink.MAV_CMD_NAV_TAKEOFF, p7=5)                 # no takeoff command without GUIDED
    c.step(2)
    assert [a.result for a in c.acks()[-2:]] == [mavlink.MAV_RESULT_ACCEPTED, mavlink.MAV_RESULT_FAILED]

    def attitude(roll_deg, thrust):
        half = math.radians(roll_deg) / 2
        q = [math.cos(half), math.sin(half), 0.0, 0.0]
        c.send(mavlink.MAVLink_set_attitude_target_message(0, 1, 1, 0b0000_0111, q, 0, 0, 0, thrust))

    for _ in range(10):                                                # thrust above 0.5: climb off the ground
        attitude(0.0, 0.8)
        c.run(0.5)
    assert c.fw.est.z < -3.0 and not c.fw.land_complete
    for _ in range(4):
        attitude(8.0, 0.5)                                             # roll 8 deg, hold the altitude
        c.run(0.5)
    assert math.degrees(c.fw.est.roll) == pytest.approx(8.0, abs=0.5) and c.fw.est.vy > 0.5
    z = c.fw.est.z
    c.send(mavlink.MAVLink_set_position_target_local_ned_message(0, 1, 1, mavlink.MAV_FRAME_LOCAL_NED, 3576,
                                                                 0, 0, -20, 0, 0, 0, 0, 0, 0, 0, 0))
    c.run(4.0)                                                         # ignored; then GUID_TIMEOUT: level out
    assert "Setpoint ignored: not in GUIDED (GUIDED_NOGPS)" in c.texts()
    assert abs(math.degrees(c.fw.est.roll)) < 0.5 and c.fw.est.z == pytest.approx(z, abs=0.5)


def test_do_pause_continue_in_guided_stops_on_the_line_and_goes_on():
    c = flying(10.0)
    local(c, mavlink.MAV_FRAME_LOCAL_NED, POS_YAW, 60.0, 0.0, -10.0, yaw=0.0)
    c.run(5.0)
    assert 5.0 < c.fw.est.x < 50.0
    c.command_long(mavlink.MAV_CMD_DO_PAUSE_CONTINUE, 0)
    c.run(8.0)
    held = c.fw.est.x
    c.run(2.0)
    assert abs(c.fw.est.vx) < 0.05 and c.fw.est.x == pytest.approx(held, abs=0.15) and held < 59.0
    c.command_long(mavlink.MAV_CMD_DO_PAUSE_CONTINUE, 1)
    c.run(20.0)
    assert c.fw.est.x == pytest.approx(60.0, abs=0.1)
    assert [a.result for a in c.acks(mavlink.MAV_CMD_DO_PAUSE_CONTINUE)] == [mavlink.MAV_RESULT_ACCEPTED] * 2
