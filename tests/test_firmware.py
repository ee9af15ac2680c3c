"""The firmware in closed loop (lockstep): live parameter changes, arming, bad input."""

import math

import pytest

from autopilot.firmware import Firmware
from autopilot.hal import SensorReadings
from autopilot.params import ParameterRegistry
from sitl.app.harness import Harness


def roll_rate_response(p_gain=None, change_at=None, at_tick_100=None):
    """Step the y target and record roll rate; optionally change ATC_RAT_RLL_P mid-flight
    or call ``at_tick_100(harness)`` before the 100th tick."""
    h = Harness()
    h.start_hover()
    h.run_for(2.0)
    h.firmware.set_position_target((0.0, 1.0, -10.0), 0.0)
    trace = []
    for i in range(400):
        if change_at is not None and i == change_at:
            h.params.set("ATC_RAT_RLL_P", p_gain)
        if at_tick_100 is not None and i == 100:
            at_tick_100(h)
        h.step()
        trace.append(h.vehicle.state.p)
    return h, trace


def test_a_rate_gain_set_in_flight_changes_the_response_from_the_next_tick():
    _, base = roll_rate_response()
    _, tuned = roll_rate_response(p_gain=5.0, change_at=100)
    assert tuned[:100] == base[:100]           # identical before the change
    assert tuned[100] != base[100]             # the very next tick flies with the new gain
    assert max(abs(a - b) for a, b in zip(base[100:], tuned[100:])) > 0.01


def test_rejected_parameter_leaves_the_flight_unchanged():
    _, base = roll_rate_response()

    def reject(h):
        with pytest.raises(ValueError):
            h.params.set("ATC_RAT_RLL_P", math.nan)
    _, trace = roll_rate_response(at_tick_100=reject)
    assert trace == base


def test_disarmed_firmware_stops_the_motors_and_the_vehicle_stays_on_the_ground():
    h = Harness()
    h.run_for(1.0)
    assert h.commands.rotor_speed == (0.0, 0.0, 0.0, 0.0) and not h.commands.armed
    assert h.vehicle.on_ground


def test_takeoff_from_the_ground_and_hold():
    h = Harness()
    h.run_for(1.0)
    fw = h.firmware
    assert fw.mode.name == "STABILIZE"                 # ArduCopter's boot mode
    assert fw.set_mode(4) == (True, None)
    assert fw.arm() == (True, None)
    h.run_for(1.0)
    assert h.vehicle.on_ground                         # armed, idling: no takeoff without a command
    assert fw.takeoff(5.0) == (True, None)
    h.run_for(8.0)
    s = h.vehicle.state
    assert s.z == pytest.approx(-5.0, abs=0.05)
    assert abs(s.x) < 0.05 and abs(s.y) < 0.05
    assert fw.guided.sub.name == "HOLD"                # the takeoff done, holding at its altitude


def test_non_finite_sensor_readings_are_ignored():
    params = ParameterRegistry.from_defaults()
    params.set("AHRS_EKF_TYPE", 10)          # (the estimate is the readings' simulator state)
    fw = Firmware(params)
    good = SensorReadings(0, 0.0, 0.0, 0.0, (0.0, 0.0, 0.0), (0.0, 0.0, -9.81), (0.0, 0.0, -10.0), (0.0, 0.0, 0.0))
    fw.update(good)
    fw.set_position_target((0.0, 0.0, -10.0), 0.0)
    fw.arm(force=True)
    fw.land_complete = False
    out1 = fw.update(good)
    bad = SensorReadings(2500, math.nan, 0.0, 0.0, (0.0, 0.0, 0.0), (0.0, 0.0, -9.81), (0.0, 0.0, -10.0),
                         (0.0, 0.0, 0.0))
    out2 = fw.update(bad)
    assert all(math.isfinite(v) for v in out2.rotor_speed)
    assert fw.est.roll == 0.0
    assert out1.armed and out2.armed


def test_non_finite_imu_readings_are_ignored_by_the_navigation_filter():
    h = Harness()
    h.run_for(1.0)
    fw = h.firmware
    before = (fw.est.roll, fw.est.x, fw.est.z)
    bad = SensorReadings(fw.time_us + 2500, 0.0, 0.0, 0.0, (0.0, 0.0, 0.0), (0.0, 0.0, -9.81), (0.0, 0.0, 0.0),
                         (0.0, 0.0, 0.0), gyro_frd=(math.nan, 0.0, 0.0), imu_accel_frd=(0.0, 0.0, -9.81))
    fw.update(bad)
    assert (fw.est.roll, fw.est.x, fw.est.z) == before and fw.est.valid


def test_invalid_setpoint_is_rejected_and_the_old_one_kept():
    fw = Firmware()
    fw.set_position_target((1.0, 2.0, -3.0), 0.5)
    with pytest.raises(ValueError):
        fw.set_position_target((math.nan, 0.0, 0.0), 0.0)
    assert fw.pos_target == (1.0, 2.0, -3.0) and fw.yaw_target == 0.5


def test_lockstep_is_deterministic():
    def fly():
        h = Harness()
        h.start_hover()
        h.firmware.set_position_target((3.0, -2.0, -12.0), 1.0)
        h.run_for(3.0)
        return tuple(h.vehicle.state)
    assert fly() == fly()
