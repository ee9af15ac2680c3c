"""The fidelity scenarios, lockstep and deterministic: the firmware flies on its navigation filter over the
simulated sensors, and faults injected with ArduPilot SITL's SIM_* parameters give ArduCopter's reactions --
observed as a ground station would see them (modes, STATUSTEXTs, EKF_STATUS_REPORT, positions)."""

import math

import pytest

from autopilot.estimator import EKF_CONST_POS_MODE, EKF_POS_HORIZ_ABS
from autopilot.geo import LAT_M_PER_DEG
from autopilot.mavlink import streamed, telemetry
from autopilot.modes.numbers import ModeNumber
from sitl.app.harness import Harness


def texts(fw):
    return [text for _, _, text in fw.events]


def fly_to(h, alt, seconds=12.0):
    fw = h.firmware
    while not fw.ekf_ready:
        h.step()
    assert fw.set_mode(ModeNumber.GUIDED)[0] and fw.arm()[0] and fw.takeoff(alt)[0]
    h.run_for(seconds)
    assert h.vehicle.state.z == pytest.approx(-alt, abs=0.5)


def ekf_report(fw):
    return telemetry.msg_EKF_STATUS_REPORT(fw)


def test_gps_lost_at_20_m_ekf_failsafe_lands():
    h = Harness()
    fw = h.firmware
    fly_to(h, 20.0, 15.0)
    assert ekf_report(fw).flags & EKF_POS_HORIZ_ABS
    h.params.set("SIM_GPS1_ENABLE", 0)
    lost_at = h.time_us
    while "EKF variance" not in texts(fw) and h.time_us - lost_at < 15_000_000:
        h.run_for(0.1)
    waited = (h.time_us - lost_at) * 1e-6
    # EKF3 gives the position up after 7 s without a fix (its retry time); Copter's ekf_check needs 1 s more
    assert 7.5 < waited < 9.0
    report = ekf_report(fw)
    assert not report.flags & EKF_POS_HORIZ_ABS
    assert telemetry.msg_GPS_RAW_INT(fw).fix_type < 3
    assert fw.mode.number == ModeNumber.LAND
    assert "EKF Failsafe: changed to LAND Mode" in texts(fw)
    assert telemetry.msg_HEARTBEAT(fw).custom_mode == ModeNumber.LAND
    # position modes are refused without a position
    assert not fw.set_mode(ModeNumber.LOITER)[0]
    assert "Mode change to LOITER failed: requires position" in texts(fw)
    # LAND without a position: level, descending, down and disarmed
    h.run_for(60.0)
    assert not fw.armed and h.vehicle.state.z == 0.0
    drift = math.hypot(h.vehicle.state.x, h.vehicle.state.y)
    assert drift < 5.0


def test_gps_glitch_of_30_m_is_rejected_without_a_jump():
    h = Harness()
    fw = h.firmware
    fly_to(h, 10.0)
    h.params.set("SIM_GPS1_GLTCH_X", 30.0 / LAT_M_PER_DEG)        # 30 m north, in degrees of latitude
    worst = 0.0
    worst_variance = 0.0
    for _ in range(50):                                           # 5 s of glitch: inside EKF3's 7 s retry time
        h.run_for(0.1)
        worst = max(worst, abs(fw.est.x - h.vehicle.state.x))
        worst_variance = max(worst_variance, ekf_report(fw).pos_horiz_variance)
    assert worst < 0.5                                            # the estimate never followed the glitch
    assert abs(h.vehicle.state.x) < 0.5                           # nor did the vehicle
    assert worst_variance > 1.0                                   # rejected by the innovation gate
    assert fw.mode.number == ModeNumber.GUIDED and "EKF variance" not in texts(fw)
    h.params.set("SIM_GPS1_GLTCH_X", 0.0)
    h.run_for(2.0)
    assert ekf_report(fw).pos_horiz_variance < 0.3 and ekf_report(fw).flags & EKF_POS_HORIZ_ABS


def test_a_long_gps_glitch_resets_to_the_gps_after_the_retry_time():
    h = Harness()
    fw = h.firmware
    fly_to(h, 10.0)
    h.params.set("SIM_GPS1_GLTCH_X", 30.0 / LAT_M_PER_DEG)
    h.run_for(6.5)
    assert abs(fw.est.x - h.vehicle.state.x) < 0.5                # still rejected
    h.run_for(1.5)
    # EKF3: rejected for 7 s, then the position is reset to the GPS -- the vehicle flies back to its target
    # by the (wrong) GPS, so it ends up 30 m south of it
    assert fw.est.x == pytest.approx(h.vehicle.state.x + 30.0, abs=1.0)
    h.run_for(15.0)
    assert h.vehicle.state.x == pytest.approx(-30.0, abs=1.0)


def test_one_motor_out_crashes_and_disarms():
    h = Harness()
    fw = h.firmware
    fly_to(h, 20.0, 15.0)
    h.params.update({"SIM_ENGINE_FAIL": 1, "SIM_ENGINE_MUL": 0.0})
    h.run_for(15.0)
    assert h.vehicle.crashed and h.vehicle.state.z == 0.0
    assert not fw.armed
    crash = [t for t in texts(fw) if t.startswith("Crash: Disarming: AngErr=")]
    assert crash and crash[0].endswith("<3.0")
    # broken where it lies: whatever the firmware does, it does not fly again
    h.params.update({"SIM_ENGINE_FAIL": 0})
    lying = tuple(h.vehicle.state)
    if fw.set_mode(ModeNumber.GUIDED)[0] and fw.arm()[0]:
        fw.takeoff(5.0)
    h.run_for(5.0)
    assert h.vehicle.state.z == 0.0 and (h.vehicle.state.phi, h.vehicle.state.theta) == (lying[0], lying[2])


def test_a_weakened_motor_is_flown_around():
    h = Harness()
    fw = h.firmware
    fly_to(h, 10.0)
    h.params.update({"SIM_ENGINE_FAIL": 2, "SIM_ENGINE_MUL": 0.8})
    h.run_for(10.0)
    s = h.vehicle.state
    assert fw.armed and not h.vehicle.crashed
    assert math.hypot(s.x, s.y) < 1.0 and s.z == pytest.approx(-10.0, abs=0.5)


def test_compass_noise_keeps_the_heading_within_tolerance():
    h = Harness()
    h.params.update({"SIM_MAG_RND": 50.0})                  # 50 mGauss on a ~580 mGauss field
    fw = h.firmware
    fly_to(h, 10.0)
    fw.goto((0.0, 0.0, -10.0), math.radians(90.0))
    h.run_for(8.0)
    worst = 0.0
    for _ in range(50):
        h.run_for(0.1)
        worst = max(worst, abs(math.remainder(h.vehicle.state.psi - fw.est.yaw, 2 * math.pi)))
    assert math.degrees(worst) < 3.0
    assert h.vehicle.state.psi == pytest.approx(math.radians(90.0), abs=math.radians(3.0))


def test_legs_flown_round_and_round_for_five_minutes_keep_the_attitude_and_the_heading():
    """GUIDED legs of 20 m every 4 s round a square (the vehicle never settles, always turning the same way, as
    a ground station's probe flies it): the filter's gyro bias stays where the gyros drift, the heading and
    the lean within a degree of the truth, the EKF's variances low -- no EKF failsafe, no crash.  (The filter
    used to take the manoeuvres' accelerations for tilt and bias, and lost the attitude after three minutes.)"""
    from autopilot import core

    h = Harness()
    fw = h.firmware
    fly_to(h, 10.0, 8.0)
    worst_tilt = worst_yaw = 0.0
    for k in range(75):
        n, e = ((20.0, 0.0), (20.0, 20.0), (0.0, 20.0), (0.0, 0.0))[k % 4]
        assert fw.guided_position((n, e, -10.0)) is None
        for _ in range(4):
            h.run_for(1.0)
            s = h.vehicle.state
            worst_tilt = max(worst_tilt, abs(s.phi - fw.est.roll), abs(s.theta - fw.est.pitch))
            worst_yaw = max(worst_yaw, abs(math.remainder(s.psi - fw.est.yaw, 2 * math.pi)))
    assert fw.mode.number == ModeNumber.GUIDED and fw.armed and "EKF variance" not in texts(fw)
    assert math.degrees(worst_tilt) < 1.0 and math.degrees(worst_yaw) < 1.0
    assert max(fw.est.status.variances()) < 0.1
    bias = [abs(math.degrees(fw.fast.f[core.K_BIAS + i])) for i in range(3)]
    assert max(bias) < 0.5                       # [deg/s] (SIM_DRIFT_SPEED ramps the true drift to 0.25)
    assert abs(h.vehicle.state.psi) > 8 * math.pi          # (it kept turning the same way: more than four turns)


def test_prearm_needs_a_gps_fix_in_a_position_mode_but_not_in_stabilize():
    h = Harness()
    h.params.set("SIM_GPS1_ENABLE", 0)
    fw = h.firmware
    h.run_for(2.0)
    report = ekf_report(fw)
    assert report.flags & EKF_CONST_POS_MODE and not report.flags & EKF_POS_HORIZ_ABS
    assert not fw.set_mode(ModeNumber.LOITER)[0]
    assert fw.set_mode(ModeNumber.ALT_HOLD)[0]
    assert fw.arm()[0]
    assert fw.disarm()[0]


def test_prearm_gps_bad_fix_and_hdop():
    h = Harness()
    h.params.set("SIM_GPS1_LCKTIME", 5.0)
    fw = h.firmware
    h.run_for(1.0)
    assert fw.set_mode(ModeNumber.STABILIZE)[0]
    assert telemetry.msg_GPS_RAW_INT(fw).fix_type == 1
    # LOITER cannot even be entered before the first fix; with it entered, arming is refused until then
    h.run_for(5.0)
    assert fw.set_mode(ModeNumber.LOITER)[0] and fw.arm()[0]
    assert fw.disarm()[0]
    h.params.set("GPS_HDOP_GOOD", 100)               # SITL's receiver reports HDOP 1.21
    ok, why = fw.arm()
    assert not ok and why == "PreArm: High GPS HDOP"


def test_the_sensors_are_noisy_and_the_same_seed_flies_the_same_flight():
    def hover(seed):
        h = Harness(seed=seed)
        fly_to(h, 5.0, 8.0)
        fw = h.firmware
        samples = []
        for _ in range(10):
            h.run_for(0.05)
            samples.append((telemetry.msg_RAW_IMU(fw).zacc, telemetry.msg_SCALED_PRESSURE(fw).press_abs))
        return samples, tuple(h.vehicle.state)

    a, b, c = hover(1), hover(1), hover(2)
    assert a == b
    assert a != c
    pressures = [p for _, p in a[0]]
    assert len(set(pressures)) > 5                      # SIM_BARO_RND's 0.2 m shows in the pressure
    report = telemetry.msg_VIBRATION(Harness().firmware)
    assert report.vibration_x == 0.0                    # (nothing measured before the first reading)


def test_the_simulators_state_is_reported_as_simstate_and_ahrs2():
    h = Harness()
    fly_to(h, 5.0, 8.0)
    fw = h.firmware
    sim = telemetry.msg_SIMSTATE(fw)
    ahrs2 = telemetry.msg_AHRS2(fw)
    s = h.vehicle.state
    assert sim.roll == pytest.approx(s.phi, abs=1e-3) and ahrs2.yaw == pytest.approx(s.psi, abs=1e-3)
    assert ahrs2.altitude == pytest.approx(fw.origin.alt_amsl - s.z, abs=0.05)


def test_ekf_type_10_flies_on_the_simulators_state():
    h = Harness()
    h.params.set("AHRS_EKF_TYPE", 10)
    fly_to(h, 5.0, 8.0)
    fw = h.firmware
    sim = fw.est.status.sim_state()                  # the simulator's state the last readings carried
    assert (fw.est.roll, fw.est.yaw, fw.est.x, fw.est.z, fw.est.vz) == (sim[0], sim[2], sim[9], sim[11], sim[14])
    assert ekf_report(fw).velocity_variance == 0.0
    assert abs(fw.est.z - h.vehicle.state.z) < 0.01


def test_flying_around_a_circle_keeps_the_altitude():
    """A GUIDED target on a 30 m circle round the vehicle, moved every 0.5 s (the benchmark's "always on a
    path"): out to the circle and after the target, the heading turning all the time, this frame's weak yaw
    (k_M, K_r of Table 1) saturated for seconds.  The mixer keeps yaw before throttle around half throttle
    (AP_MotorsMatrix), so with a hover above half throttle (rotors topping at 312 rad/s: MOT_THST_HOVER 0.566)
    the vehicle sank -- 2 m here, into the ground over a longer flight; with the shipped airframe (350 rad/s,
    hover at 0.45) it holds its 10 m all the way round."""
    h = Harness()
    fw = h.firmware
    fly_to(h, 10.0)
    start = h.time_us
    lowest = highest = -h.vehicle.state.z
    for _ in range(80):                     # 40 s: most of a lap
        angle = (h.time_us - start) * 1e-6 * 5.0 / 30.0 + 8.0 / 30.0
        assert not fw.goto((30.0 * math.cos(angle), 30.0 * math.sin(angle), -10.0), None)
        h.run_for(0.5)
        up = -h.vehicle.state.z
        lowest, highest = min(lowest, up), max(highest, up)
    s = h.vehicle.state
    assert fw.armed and fw.mode.number == ModeNumber.GUIDED
    assert 9.0 < lowest and highest < 11.0
    assert math.hypot(s.vx, s.vy) > 3.0                # still going round


def _baro_height(h, **params):
    """The height [m] the barometer's next reading gives (SIM_BARO_RND 0) with ``params`` set."""
    from autopilot.atmosphere import baro_altitude
    from autopilot.hal import R_BARO_NEW, R_PRESSURE, READINGS_LEN
    from sitl.world import dynamics

    h.params.update({"SIM_BARO_RND": 0.0, **params})
    h.sensors.configure(h.params, h.airframe.rotor_speed_max)
    rd, t = [0.0] * READINGS_LEN, [0.0] * dynamics.T_LEN
    h.sensors.sense_flat(h.vehicle, rd, t)
    return baro_altitude(rd[R_PRESSURE], 101325.0), rd[R_BARO_NEW]


def test_barometer_glitch_freeze_disable_and_airflow_error_as_ap_baro_sitl():
    from sitl.world.dynamics import State
    from sitl.world.vehicle import Vehicle

    h = Harness()
    base, new = _baro_height(h)
    assert new == 1.0
    assert _baro_height(h, SIM_BARO_GLITCH=10.0)[0] == pytest.approx(base + 10.0, abs=0.01)
    frozen, _ = _baro_height(h, SIM_BARO_GLITCH=0.0, SIM_BARO_FREEZE=1)
    h.vehicle = Vehicle(h.airframe, State(z=-20.0))            # climbed 20 m: the frozen barometer did not see it
    assert _baro_height(h)[0] == pytest.approx(frozen, abs=0.01)
    assert _baro_height(h, SIM_BARO_FREEZE=0)[0] == pytest.approx(base + 20.0, abs=0.01)
    assert _baro_height(h, SIM_BARO_DISABLE=1)[1] == 0.0       # no sample: the last pressure held
    # flying forward at 10 m/s with SIM_BARO_WCF_FWD 1: 0.5 rho v^2 = 61 Pa more static pressure, ~5 m lower
    h.params.set("SIM_BARO_DISABLE", 0)
    h.vehicle = Vehicle(h.airframe, State(z=-20.0, vx=10.0))
    still = _baro_height(h)[0]
    dynamic = _baro_height(h, SIM_BARO_WCF_FWD=1.0)[0]
    assert still - dynamic == pytest.approx(0.5 * 1.225 * 100.0 / 12.0, rel=0.1)
    assert _baro_height(h, SIM_BARO_WCF_FWD=0.0, SIM_BARO_WCF_BAK=1.0)[0] == pytest.approx(still, abs=0.01)


def test_the_compass_samples_at_100_hz_and_holds_between_as_ap_compass_sitl():
    from autopilot.hal import R_MAG, R_MAG_NEW, READINGS_LEN
    from sitl.world import dynamics

    h = Harness()
    h.params.set("SIM_MAG_RND", 50.0)                    # (noise: every sample differs)
    h.sensors.configure(h.params, h.airframe.rotor_speed_max)
    rd, t = [0.0] * READINGS_LEN, [0.0] * dynamics.T_LEN
    seen = []
    for _ in range(12):                                  # 30 ms at 400 Hz
        h.sensors.sense_flat(h.vehicle, rd, t)
        seen.append((rd[R_MAG_NEW], tuple(rd[R_MAG:R_MAG + 3])))
    assert [new for new, _ in seen] == [1.0, 0.0, 0.0, 0.0] * 3
    for i in range(0, 12, 4):
        assert seen[i][1] == seen[i + 1][1] == seen[i + 2][1] == seen[i + 3][1]     # held
    assert len({m for _, m in seen}) == 3


def test_a_disabled_barometer_is_unhealthy_after_half_a_second_and_refuses_arming():
    """AP_Baro: no sample for BARO_TIMEOUT_MS (500 ms), unhealthy; AP_Arming::barometer_checks: "PreArm:
    Barometer not healthy"; SYS_STATUS's absolute-pressure bit cleared."""
    h = Harness()
    fw = h.firmware
    while not fw.ekf_ready:
        h.step()
    baro = streamed.S_BARO
    assert telemetry.msg_SYS_STATUS(fw).onboard_control_sensors_health & baro
    h.params.set("SIM_BARO_DISABLE", 1)
    h.run_for(0.4)
    assert fw.est.status.baro_healthy()                  # (within the timeout)
    h.run_for(0.2)
    assert not fw.est.status.baro_healthy()
    assert not telemetry.msg_SYS_STATUS(fw).onboard_control_sensors_health & baro
    assert fw.arm() == (False, "PreArm: Barometer not healthy")
    h.params.set("SIM_BARO_DISABLE", 0)
    h.run_for(0.1)
    assert fw.est.status.baro_healthy() and telemetry.msg_SYS_STATUS(fw).onboard_control_sensors_health & baro


def test_gps_fixes_carry_the_receivers_integers_and_simstate_truncates_as_arducopter():
    """SIM_GPS_UBLOX packs a fix into NAV-PVT's integers (1e-7 deg, mm, mm/s; C truncates towards zero), and
    SIMSTATE's latitude and longitude are the truth's, truncated to int32 1e-7 deg likewise."""
    from autopilot.geo import ned_to_lla

    h = Harness()
    fly_to(h, 5.0, 8.0)
    fw = h.firmware
    fix = fw.est.status.gps()
    assert fix is not None and fix.fix_type == 3
    for value, per_unit in ((fix.lat_deg, 1e7), (fix.lon_deg, 1e7), (fix.alt_amsl, 1e3), *((v, 1e3) for v in fix.vel_ned)):
        counts = value * per_unit
        assert counts == pytest.approx(round(counts), abs=1e-5), (value, per_unit)
    sim = telemetry.msg_SIMSTATE(fw)
    s = h.vehicle.state
    lat, lon, _ = ned_to_lla(fw.origin.lat_deg, fw.origin.lon_deg, fw.origin.alt_amsl, s.x, s.y, s.z)
    assert (sim.lat, sim.lng) == (int(lat * 1e7), int(lon * 1e7))       # (-35.x: towards zero is up)


#: ArduCopter SITL's hover (GUIDED at 10 m, 10 s after reaching it, 20 s windows sampled at 10 Hz): the north
#: sigma of SIMSTATE (the truth, in its 1e-7 deg integers) and of LOCAL_POSITION_NED (the estimate), and the
#: distinct GPS_RAW_INT fixes in 100 samples -- the figures measured against ArduCopter; measured again side by side (2026-12-24,
#: 4.7.0-dev, five runs over MAVLink): 5.4 mm, 2.0 mm, 5.2 fixes (this vehicle: 5.3, 1.6, 3.9)
ARDUCOPTER_HOVER = {"simstate_mm": 5.0, "estimate_mm": 2.0, "fixes": 5.0}


def test_a_hover_moves_as_arducopters_within_twice_its_figures():
    """What moves ArduPilot SITL's hovering vehicle is its navigation filter's answer to the GPS's 1 cm steps
    (SIM_GPS_UBLOX's integers) and to the gyros' drift (SIM_DRIFT_SPEED): with both, this one's hover wanders
    as ArduCopter's, within twice each of its figures -- not still, as a script that waits for a position
    to stop changing might assume -- and the same seed gives the same hover."""
    from autopilot.geo import ned_to_lla

    def hover():
        h = Harness()
        fly_to(h, 10.0, 10.0)
        fw = h.firmware
        o = fw.origin
        rows = []
        for _ in range(600):                                 # three windows of 20 s at 10 Hz
            h.run_for(0.1)
            s, fix = h.vehicle.state, fw.est.status.gps()
            lat, _, _ = ned_to_lla(o.lat_deg, o.lon_deg, o.alt_amsl, s.x, s.y, s.z)
            rows.append((int(lat * 1e7) * 1e-7 * LAT_M_PER_DEG, fw.est.x, (fix.lat_deg, fix.lon_deg)))
        return rows

    rows = hover()
    figures = {"simstate_mm": [], "estimate_mm": [], "fixes": []}
    for w in range(3):
        window = rows[200 * w:200 * (w + 1)]
        for key, column in (("simstate_mm", 0), ("estimate_mm", 1)):
            values = [r[column] for r in window]
            mean = sum(values) / len(values)
            figures[key].append(1e3 * math.sqrt(sum((v - mean) ** 2 for v in values) / len(values)))
        figures["fixes"].append(len({r[2] for r in window[-100:]}))
    for key, reference in ARDUCOPTER_HOVER.items():
        mean = sum(figures[key]) / len(figures[key])
        assert reference / 2.0 <= mean <= reference * 2.0, (key, figures[key])
    assert hover() == rows


def test_the_filters_process_noises_are_taken_as_ekf3_constrains_them_not_by_their_documented_ranges():
    """EK3_GYRO_P_NSE and EK3_GBIAS_P_NSE reach the filter as EKF3 constrains them (0..1); their documented ranges
    are a ground station's metadata, as ArduCopter's (a value past them is stored and flown)."""
    from autopilot import core

    h = Harness()
    fw = h.firmware
    fw.params.update({"EK3_GYRO_P_NSE": 0.5, "EK3_GBIAS_P_NSE": 0.005})
    fw.apply_param_changes()
    g = fw.fast.g
    assert g[core.G_GYRO_NSE] == pytest.approx(0.5) and g[core.G_GBIAS_NSE] == pytest.approx(0.005)
    fw.params.update({"EK3_GYRO_P_NSE": 3.0, "EK3_GBIAS_P_NSE": -1.0})
    fw.apply_param_changes()
    assert (g[core.G_GYRO_NSE], g[core.G_GBIAS_NSE]) == (1.0, 0.0)
