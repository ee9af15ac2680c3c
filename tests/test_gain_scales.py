"""ArduCopter's gain scales: its own default gains fly this airframe, the hover throttle is learned and
saved, and a commanded yaw rate is not capped by default (ATC_RATE_Y_MAX 0)."""

import math

import pytest

from sitl import Simulator

# ArduCopter 4.5's defaults (AC_AttitudeControl_Multi, AC_PosControl, AP_MotorsMulticopter)
ARDUCOPTER_DEFAULTS = {
    "ATC_RAT_RLL_P": 0.135, "ATC_RAT_RLL_I": 0.135, "ATC_RAT_RLL_D": 0.0036, "ATC_RAT_RLL_IMAX": 0.5,
    "ATC_RAT_PIT_P": 0.135, "ATC_RAT_PIT_I": 0.135, "ATC_RAT_PIT_D": 0.0036, "ATC_RAT_PIT_IMAX": 0.5,
    "ATC_RAT_YAW_P": 0.18, "ATC_RAT_YAW_I": 0.018, "ATC_RAT_YAW_D": 0.0, "ATC_RAT_YAW_IMAX": 0.5,
    "ATC_ANG_RLL_P": 4.5, "ATC_ANG_PIT_P": 4.5, "ATC_ANG_YAW_P": 4.5,
    "PSC_POSXY_P": 1.0, "PSC_VELXY_P": 2.0, "PSC_VELXY_I": 1.0, "PSC_VELXY_D": 0.5, "PSC_VELXY_IMAX": 1000.0,
    "PSC_POSZ_P": 1.0, "PSC_VELZ_P": 5.0, "PSC_ACCZ_P": 0.5, "PSC_ACCZ_I": 1.0, "PSC_ACCZ_IMAX": 800.0,
    "MOT_THST_HOVER": 0.35, "MOT_SPIN_MIN": 0.15, "MOT_SPIN_MAX": 0.95, "MOT_THST_EXPO": 0.65,
}


def fly_move(params):
    sim = Simulator(params=params)
    sim.set_mode("GUIDED")
    sim.arm()
    sim.takeoff(10.0)
    sim.run(12.0)
    sim.goto(10.0, 0.0, -10.0)
    pitch, alt = [], []

    def record(s):
        pitch.append(abs(s.state.theta))
        alt.append(-s.state.z)
        return False
    sim.run(20.0, until=record)
    return sim, max(pitch), alt


def test_arducopters_default_gains_fly_a_10_m_move_stably():
    sim, max_pitch, alt = fly_move(ARDUCOPTER_DEFAULTS)
    s = sim.state
    assert (s.x, s.y, -s.z) == pytest.approx((10.0, 0.0, 10.0), abs=0.3)
    assert math.degrees(max_pitch) < 30.0 and max(alt) - min(alt) < 1.0
    assert math.hypot(s.vx, s.vy) < 0.1 and abs(s.theta) < math.radians(1.0)     # at rest, no oscillation


def test_the_hover_throttle_is_learned_in_flight_and_saved_on_disarm():
    sim = Simulator(params={"MOT_THST_HOVER": 0.35})       # ArduCopter's default; this airframe needs ~0.45
    sim.set_mode("GUIDED")
    sim.arm()
    sim.takeoff(10.0)
    sim.run(60.0)
    learned = sim.firmware.cascade.throttle_hover
    assert learned == pytest.approx(sim.firmware.cascade.throttle, abs=0.01) and learned > 0.42
    assert sim.get_param("MOT_THST_HOVER") == pytest.approx(0.35)
    sim.set_mode("LAND")
    sim.run(30.0, until=lambda s: not s.armed)
    assert not sim.armed and sim.get_param("MOT_THST_HOVER") == pytest.approx(learned, abs=0.01)


def test_a_commanded_yaw_rate_is_not_capped_by_default():
    sim = Simulator()
    sim.set_mode("GUIDED")
    sim.arm()
    sim.takeoff(5.0)
    sim.run(8.0)
    rates = []
    guided = sim.firmware.guided
    yaw = sim.firmware.est.yaw
    for _ in range(40):                          # GUIDED attitude target with a 60 deg/s body yaw rate
        guided.set_attitude(sim.firmware, 0.0, 0.0, yaw, 0.0, body_rates=(0.0, 0.0, math.radians(60.0)))
        sim.run(0.1)
        yaw = guided.attitude[2]
        rates.append(math.degrees(sim.firmware.est.r))
    target = math.degrees(sim.firmware.cascade.attitude.rate_target_frd[2])
    assert target >= 59.0                       # the request (and the heading correction), uncapped
    # the vehicle gets within what Table 1's yaw drag (K_r = 0.15 N m s) leaves the motors: above 45 deg/s
    assert sum(rates[-10:]) / 10 > 45.0
