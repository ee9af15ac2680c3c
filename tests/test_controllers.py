"""The estimator and the cascade's loops, one loop at a time on a firmware whose estimate is set by hand (it
flies on the readings' simulator state: AHRS_EKF_TYPE 10): each answers an error in the right direction, in
proportion, and within its limits."""

import math

import pytest

from autopilot import core
from autopilot.control import XY, Z
from autopilot.estimator import GRAVITY, Estimator
from autopilot.firmware import Firmware
from autopilot.hal import SensorReadings
from autopilot.params import ParameterRegistry


def readings(t_us=0, roll=0.0, pitch=0.0, yaw=0.0, pos=(0.0, 0.0, -10.0), vel=(0.0, 0.0, 0.0), rate=(0.0, 0.0, 0.0)):
    return SensorReadings(t_us, roll, pitch, yaw, rate, (0.0, 0.0, -GRAVITY), pos, vel)


def test_the_estimate_takes_finite_readings_and_keeps_the_last_good_one():
    e = Estimator()
    e.fast.g[core.G_EKF_TYPE] = core.EKF_TYPE_SIM
    assert not e.valid
    assert e.update(readings(1000, roll=0.1, pitch=-0.2, yaw=3.0, pos=(1.0, 2.0, -3.0), vel=(0.5, 0.0, -0.1)))
    assert e.valid and e.time_us == 1000
    assert (e.roll, e.pitch, e.yaw, e.x, e.y, e.z, e.vx, e.vz) == pytest.approx((0.1, -0.2, 3.0, 1.0, 2.0, -3.0, 0.5, -0.1))
    assert (e.cos_yaw, e.sin_yaw) == pytest.approx((math.cos(3.0), math.sin(3.0)))
    assert not e.update(readings(2000, pos=(math.nan, 0.0, 0.0)))   # refused: the old estimate stays
    assert e.time_us == 1000 and e.x == pytest.approx(1.0)


def sim_firmware():
    params = ParameterRegistry.from_defaults()
    params.set("AHRS_EKF_TYPE", 10)
    return Firmware(params)


def hovering(pos=(0.0, 0.0, -10.0), yaw=0.0):
    fw = sim_firmware()
    fw.start_in_flight(readings(pos=pos, yaw=yaw), pos, yaw)
    return fw


def horizontal(fw, target):
    t = fw.targets
    t.xy, t.z, t.pos_ned = XY.POS, Z.POS, target
    c = fw.cascade
    c.prepare(True)
    for _ in range(5):
        c.position_xy(0.02)
    return c.horizontal.roll_target, c.horizontal.pitch_target


def test_a_position_error_leans_the_vehicle_towards_the_target_within_angle_max():
    north = horizontal(hovering(), (0.3, 0.0, -10.0))
    east = horizontal(hovering(), (0.0, 0.3, -10.0))
    assert north[1] < -0.01 and abs(north[0]) < 1e-9                # nose down to go north, no roll
    assert east[0] > 0.01 and abs(east[1]) < 1e-9                   # roll right to go east
    facing_east = horizontal(hovering(yaw=math.pi / 2), (0.0, 0.3, -10.0))
    assert facing_east[1] < -0.01 and abs(facing_east[0]) < 1e-9    # the body frame follows the heading
    fw = hovering()
    far = horizontal(fw, (5000.0, 0.0, -10.0))
    lean_max = math.radians(fw.params["ANGLE_MAX"] * 0.01)
    assert abs(far[1]) <= lean_max + 1e-9 and abs(far[1]) > abs(north[1])


def test_an_altitude_error_moves_the_throttle_off_hover_and_back_to_it_at_rest():
    def throttle(target_z):
        fw = hovering()
        fw.targets.xy, fw.targets.z, fw.targets.pos_ned = XY.POS, Z.POS, (0.0, 0.0, target_z)
        c = fw.cascade
        c.prepare(True)
        for _ in range(5):
            c.altitude(0.01)
        return c.vertical.throttle, c.throttle_hover
    up, hover = throttle(-15.0)
    down, _ = throttle(-5.0)
    level, _ = throttle(-10.0)
    assert up > hover > down
    assert level == pytest.approx(hover, abs=0.02)


def test_an_angle_error_asks_for_a_body_rate_towards_the_target():
    def rates(roll_t, pitch_t, yaw_t, steps=1):
        fw = hovering()
        t = fw.targets
        t.xy, t.z, t.roll, t.pitch, t.yaw, t.yaw_rate = XY.ANGLE, Z.POS, roll_t, pitch_t, yaw_t, 0.0
        c = fw.cascade
        c.prepare(True)
        c.position_xy(0.02)                          # (an angle target passes the horizontal loop as it is)
        for _ in range(steps):
            c.attitude_task(0.005)
        return c.attitude.rate_target_frd
    p, q, r = rates(math.radians(10), 0.0, 0.0)
    assert p > 0.0 and abs(q) < 1e-9 and abs(r) < 1e-9
    p, q, r = rates(0.0, math.radians(-10), 0.0)
    assert q < 0.0 and abs(p) < 1e-9
    p, q, r = rates(0.0, 0.0, math.radians(30))
    assert r > 0.0 and abs(p) < 1e-9 and abs(q) < 1e-9
    # the rate target slews at the axis' acceleration limit towards ATC_ANG_RLL_P times the error
    small, big = rates(math.radians(2), 0.0, 0.0, 200)[0], rates(math.radians(20), 0.0, 0.0, 200)[0]
    assert 0.0 < small < big
    fw = hovering()
    assert small == pytest.approx(fw.params["ATC_ANG_RLL_P"] * math.radians(2), rel=0.05)


def test_the_loops_fly_a_frozen_setpoint_published_from_the_modes_targets():
    fw = hovering()
    t, c = fw.targets, fw.cascade
    t.xy, t.z, t.pos_ned, t.yaw = XY.POS, Z.POS, (1.0, 2.0, -11.0), 0.3
    c.prepare(True)
    sp = c.setpoint
    assert (sp.xy, sp.z, sp.pos_ned, sp.yaw) == (XY.POS, Z.POS, (1.0, 2.0, -11.0), 0.3)
    with pytest.raises(AttributeError):
        sp.pos_ned = (0.0, 0.0, 0.0)                                # the controllers cannot change it
    t.pos_ned = (5.0, 5.0, -5.0)                                    # the mode's next targets ...
    assert c.setpoint.pos_ned == (1.0, 2.0, -11.0)                  # ... reach the loops only when published
    c.prepare(True)
    assert c.setpoint.pos_ned == (5.0, 5.0, -5.0)
