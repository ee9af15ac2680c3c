"""Commands, modes, arming and the flight modes they start -- without sockets (lockstep)."""

import math

import pytest
from mavclient import Client
from pymavlink.dialects.v20 import ardupilotmega as mavlink

ARM = mavlink.MAV_CMD_COMPONENT_ARM_DISARM
MODE = mavlink.MAV_CMD_DO_SET_MODE
TAKEOFF = mavlink.MAV_CMD_NAV_TAKEOFF


def flying_client(alt=10.0) -> Client:
    c = Client()
    c.command_long(ARM, 1)
    c.command_long(TAKEOFF, p7=alt)
    c.run(alt / 2.5 + 4.0)
    assert c.fw.est.z == pytest.approx(-alt, abs=0.1)
    return c


def test_every_command_gets_exactly_one_ack_addressed_to_the_requester():
    c = Client(sysid=245, compid=190)
    for cmd in (ARM, MODE, 31999, mavlink.MAV_CMD_REQUEST_MESSAGE):
        c.command_long(cmd, 1, 4)
    c.run(1.0)
    acks = c.acks()
    assert [a.command for a in acks] == [ARM, MODE, 31999, mavlink.MAV_CMD_REQUEST_MESSAGE]
    assert all((a.target_system, a.target_component) == (245, 190) for a in acks)
    assert all(a.get_srcComponent() == 1 for a in acks)
    assert acks[2].result == mavlink.MAV_RESULT_UNSUPPORTED


def test_ack_comes_within_one_loop_tick():
    c = Client()
    c.command_long(ARM, 1)
    c.step(1)
    assert c.acks(ARM)[0].result == mavlink.MAV_RESULT_ACCEPTED


def test_a_retransmission_is_acknowledged_not_executed_twice():
    c = Client()
    c.command_long(ARM, 1)
    c.step(1)
    c.fw.disarm()
    c.command_long(ARM, 1, confirmation=1)          # the retry of the arm we already did
    c.step(1)
    assert [a.result for a in c.acks(ARM)] == [0, 0]
    assert not c.fw.armed
    c.command_long(ARM, 1, confirmation=0)          # a new request is executed
    c.step(1)
    assert c.fw.armed


def test_set_mode_ignores_the_armed_bit_some_clients_copy():
    c = Client()
    c.command_long(MODE, 129, 9)                    # SAFETY_ARMED | CUSTOM, LAND, while disarmed
    c.step(1)
    assert c.acks(MODE)[-1].result == 0 and c.fw.mode.number == 9 and not c.fw.armed
    c.command_long(MODE, 1, 4)
    c.command_long(ARM, 1)
    c.step(1)
    assert c.fw.armed
    c.command_long(MODE, 1, 4)                      # p1 without the armed bit does not disarm
    c.step(1)
    assert c.fw.armed


def test_set_mode_message_is_acknowledged_like_arducopter():
    c = Client()
    c.send(mavlink.MAVLink_set_mode_message(1, 1, 9))
    c.step(1)
    ack = c.acks(mavlink.MAVLINK_MSG_ID_SET_MODE)[-1]
    assert ack.result == 0 and c.fw.mode.name == "LAND"


@pytest.mark.parametrize("mode,result", [(15, mavlink.MAV_RESULT_FAILED), (99, mavlink.MAV_RESULT_FAILED),
                                         (3, mavlink.MAV_RESULT_FAILED)])   # AUTO without a mission
def test_unavailable_and_unknown_modes_are_refused_with_a_reason(mode, result):
    c = Client()
    c.command_long(MODE, 1, mode)
    c.step(1)
    assert c.acks(MODE)[-1].result == result
    assert c.fw.mode.number == 4
    assert any("mode" in t.lower() for t in c.texts())


def test_prearm_failure_refuses_arming_with_the_reason():
    c = Client()
    c.fw.params.set("SIM_EKF_DELAY", 5.0)
    c.command_long(ARM, 1)
    c.step(2)
    assert c.acks(ARM)[-1].result == mavlink.MAV_RESULT_FAILED and not c.fw.armed    # as AP_Arming
    assert any(t.startswith("PreArm:") for t in c.texts())
    c.command_long(ARM, 1, 21196)        # forced arming bypasses the checks
    c.step(1)
    assert c.acks(ARM)[-1].result == 0 and c.fw.armed
    c.command_long(ARM, 0)
    c.run(5.0)
    assert not c.fw.armed
    c.command_long(MODE, 1, 9)           # LAND is not armable
    c.command_long(ARM, 1)
    c.step(2)
    assert c.acks(ARM)[-1].result == mavlink.MAV_RESULT_FAILED and not c.fw.armed
    assert any("not armable" in t for t in c.texts())


def test_takeoff_is_denied_unless_guided_armed_and_on_the_ground():
    c = Client()
    c.command_long(TAKEOFF, p7=5)
    c.step(2)
    assert c.acks(TAKEOFF)[-1].result == mavlink.MAV_RESULT_FAILED          # as ArduCopter's handler
    # the ACK alone, as ArduCopter SITL (asked 2026-12-24): no text but the start-up's (EKF, field elevation)
    assert [t for t in c.texts() if not t.startswith(("EKF3", "Field Elevation"))] == []
    c = flying_client(5.0)
    c.command_long(TAKEOFF, p7=8)
    c.step(1)
    assert c.acks(TAKEOFF)[-1].result == mavlink.MAV_RESULT_FAILED


def test_takeoff_reports_landed_states():
    c = Client()
    c.command_long(ARM, 1)
    c.run(0.5)
    assert c.of_type("EXTENDED_SYS_STATE")[-1].landed_state == mavlink.MAV_LANDED_STATE_ON_GROUND
    c.command_long(TAKEOFF, p7=10)
    c.run(1.0)
    assert c.of_type("EXTENDED_SYS_STATE")[-1].landed_state == mavlink.MAV_LANDED_STATE_TAKEOFF
    c.run(8.0)
    assert c.of_type("EXTENDED_SYS_STATE")[-1].landed_state == mavlink.MAV_LANDED_STATE_IN_AIR
    assert not any("akeoff" in t for t in c.texts())        # (ArduCopter says nothing of a takeoff)


def test_land_descends_detects_touchdown_and_disarms():
    c = flying_client(12.0)
    c.command_long(mavlink.MAV_CMD_NAV_LAND, p4=math.nan)
    c.run(2.0)
    assert c.fw.mode.name == "LAND"
    assert c.of_type("EXTENDED_SYS_STATE")[-1].landed_state == mavlink.MAV_LANDED_STATE_LANDING
    for _ in range(60):
        c.run(1.0)
        if not c.fw.armed:
            break
    assert not c.fw.armed and c.h.vehicle.on_ground
    hb = c.of_type("HEARTBEAT")[-1]
    assert not hb.base_mode & mavlink.MAV_MODE_FLAG_SAFETY_ARMED
    # the touchdown detected, then "Disarming motors" alone, as ArduCopter SITL says it (asked 2026-12-24)
    assert c.fw.land_detector.touchdown_us > 0 and c.texts()[-1] == "Disarming motors"


def test_rtl_climbs_returns_lands_and_disarms():
    c = flying_client(5.0)
    c.fw.goto((40.0, 30.0, -5.0))
    c.run(15.0)
    c.command_long(mavlink.MAV_CMD_NAV_RETURN_TO_LAUNCH)
    peak = 0.0
    for _ in range(120):
        c.run(1.0)
        peak = max(peak, -c.fw.est.z)
        if not c.fw.armed:
            break
    assert peak == pytest.approx(15.0, abs=0.3)       # RTL_ALT 1500 cm
    assert not c.fw.armed
    s = c.h.vehicle.state
    assert math.hypot(s.x, s.y) < 0.5 and s.z == 0.0


def test_brake_stops_a_moving_vehicle():
    c = flying_client(10.0)
    c.fw.goto((200.0, 0.0, -10.0))
    c.run(12.0)
    assert c.fw.est.vx > 8.0
    c.command_long(MODE, 1, 17)
    c.run(6.0)
    x_stop = c.fw.est.x
    assert abs(c.fw.est.vx) < 0.1
    c.run(3.0)
    assert c.fw.est.x == pytest.approx(x_stop, abs=0.2)


def test_auto_disarm_after_disarm_delay_on_the_ground():
    c = Client()
    c.fw.params.set("DISARM_DELAY", 3)
    c.command_long(ARM, 1)
    c.run(2.5)
    assert c.fw.armed
    c.run(1.0)
    assert not c.fw.armed


def test_disarm_in_flight_needs_force():
    c = flying_client(5.0)
    c.command_long(ARM, 0)
    c.step(1)
    assert c.acks(ARM)[-1].result == mavlink.MAV_RESULT_DENIED and c.fw.armed
    c.command_long(ARM, 0, 21196)
    c.step(1)
    assert c.acks(ARM)[-1].result == 0 and not c.fw.armed


def test_reposition_flies_to_an_amsl_location_in_both_mavsdk_frames():
    from autopilot.geo import ned_to_global
    for frame in (mavlink.MAV_FRAME_GLOBAL, mavlink.MAV_FRAME_GLOBAL_INT):
        c = flying_client(10.0)
        goal = ned_to_global(c.fw.origin, 30.0, -20.0, -15.0)
        c.command_int(mavlink.MAV_CMD_DO_REPOSITION, frame, p1=-1, p2=1, p4=math.nan,
                      x=int(goal.lat_deg * 1e7), y=int(goal.lon_deg * 1e7), z=goal.alt_amsl)
        c.run(20.0)
        assert c.acks(mavlink.MAV_CMD_DO_REPOSITION)[-1].result == 0
        e = c.fw.est
        assert (e.x, e.y, e.z) == pytest.approx((30.0, -20.0, -15.0), abs=0.1)
    c.command_long(mavlink.MAV_CMD_DO_REPOSITION, -1, 1, 0, 0, 1.0, 2.0, 100.0)
    c.step(1)
    assert c.acks(mavlink.MAV_CMD_DO_REPOSITION)[-1].result == mavlink.MAV_RESULT_UNSUPPORTED


def test_reposition_far_away_is_denied_and_changes_nothing():
    c = flying_client(10.0)
    c.command_int(mavlink.MAV_CMD_DO_REPOSITION, mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT, p2=1,
                  x=int(10.0 * 1e7), y=int(10.0 * 1e7), z=10.0)
    c.run(3.0)
    assert c.acks(mavlink.MAV_CMD_DO_REPOSITION)[-1].result == mavlink.MAV_RESULT_DENIED
    assert math.hypot(c.fw.est.x, c.fw.est.y) < 0.1


def test_condition_yaw_and_change_speed():
    c = flying_client(10.0)
    c.command_long(mavlink.MAV_CMD_CONDITION_YAW, 90, 30, 1, 0)
    c.run(6.0)
    assert math.degrees(c.fw.est.yaw) == pytest.approx(90.0, abs=1.0)
    c.command_long(mavlink.MAV_CMD_DO_CHANGE_SPEED, 1, 3.0)
    c.step(1)
    c.fw.goto((100.0, 0.0, -10.0), yaw=math.radians(90))
    c.run(20.0)
    assert c.fw.est.vx == pytest.approx(3.0, abs=0.15)
    assert c.acks(mavlink.MAV_CMD_DO_CHANGE_SPEED)[-1].result == 0


def test_set_home_moves_home_position():
    c = Client()
    c.command_long(mavlink.MAV_CMD_DO_SET_HOME, 0, 0, 0, 0, -35.36, 149.17, 600.0)
    c.command_long(mavlink.MAV_CMD_GET_HOME_POSITION)
    c.step(2)
    hp = c.of_type("HOME_POSITION")[-1]
    # COMMAND_LONG carries float32 degrees: about 1e-6 deg of resolution
    assert (hp.latitude, hp.longitude, hp.altitude) == pytest.approx((-353600000, 1491700000, 600000), abs=20)
    c.command_long(mavlink.MAV_CMD_DO_SET_HOME, 0, 0, 0, 0, 91.0, 0.0, 0.0)
    c.step(1)
    assert c.acks(mavlink.MAV_CMD_DO_SET_HOME)[-1].result == mavlink.MAV_RESULT_DENIED


def test_reboot_is_refused_when_armed_and_requested_when_disarmed():
    c = Client()
    c.command_long(ARM, 1)
    c.command_long(mavlink.MAV_CMD_PREFLIGHT_REBOOT_SHUTDOWN, 1)
    c.step(1)
    assert c.acks(mavlink.MAV_CMD_PREFLIGHT_REBOOT_SHUTDOWN)[-1].result == mavlink.MAV_RESULT_DENIED
    c.fw.disarm()
    c.command_long(mavlink.MAV_CMD_PREFLIGHT_REBOOT_SHUTDOWN, 1, confirmation=0)
    c.step(1)
    assert c.acks(mavlink.MAV_CMD_PREFLIGHT_REBOOT_SHUTDOWN)[-1].result == 0 and c.fw.reboot_requested


def test_non_finite_command_parameters_never_crash_the_loop():
    from autopilot.mavlink.commands import COMMANDS
    c = Client()
    before = dict(c.fw.params.values())
    for cmd in COMMANDS:                                         # every command the vehicle knows
        c.command_long(cmd, math.nan, math.inf, math.nan, math.nan, math.nan, -math.inf, math.nan)
        c.command_int(cmd, 0, math.nan, math.inf, math.nan, math.nan, 0, 0, math.nan)
    c.run(1.0)
    acks = c.acks()
    assert sorted(a.command for a in acks) == sorted(list(COMMANDS) * 2)      # one answer each
    accepted = {a.command for a in acks if a.result == mavlink.MAV_RESULT_ACCEPTED}
    assert accepted <= {mavlink.MAV_CMD_DO_CHANGE_SPEED, mavlink.MAV_CMD_DO_SET_ROI_NONE, mavlink.MAV_CMD_NAV_LAND,
                        mavlink.MAV_CMD_NAV_RETURN_TO_LAUNCH,
                        mavlink.MAV_CMD_PREFLIGHT_REBOOT_SHUTDOWN, mavlink.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES,
                        mavlink.MAV_CMD_GET_HOME_POSITION, mavlink.MAV_CMD_DO_SEND_BANNER,
                        mavlink.MAV_CMD_RUN_PREARM_CHECKS}  # read no number
    assert not c.fw.armed and c.h.is_finite() and not c.fw.reboot_requested
    assert c.fw.params.values() == before                        # nothing changed
    assert c.fw.home_ned == (0.0, 0.0, 0.0) and c.fw.servo_pwm == [0] * 16


def test_set_servo_and_relay_drive_the_spare_outputs():
    c = Client()
    c.command_long(mavlink.MAV_CMD_DO_SET_SERVO, 9, 1900)
    c.command_long(mavlink.MAV_CMD_DO_SET_SERVO, 5, 1100)
    c.command_long(mavlink.MAV_CMD_DO_SET_SERVO, 2, 1500)            # a motor output: refused
    c.command_long(mavlink.MAV_CMD_DO_SET_RELAY, 0, 1)
    c.command_long(mavlink.MAV_CMD_DO_SET_RELAY, 9, 1)
    c.step(1)
    assert [a.result for a in c.acks()] == [mavlink.MAV_RESULT_ACCEPTED, mavlink.MAV_RESULT_ACCEPTED,
                                            mavlink.MAV_RESULT_FAILED, mavlink.MAV_RESULT_ACCEPTED,
                                            mavlink.MAV_RESULT_FAILED]
    out = c.wait("SERVO_OUTPUT_RAW", 1.0)
    assert (out.servo5_raw, out.servo9_raw, out.servo10_raw) == (1100, 1900, 0)
    assert c.fw.relays[0] and not any(c.fw.relays[1:])
    assert any("outputs 1-4 are the motors" in t for t in c.texts())


def test_roi_keeps_the_vehicle_facing_a_location_while_it_moves():
    c = flying_client()
    roi = c.fw.location()
    lat, lon = roi.lat_deg, roi.lon_deg + 30.0 / (111319.49 * math.cos(math.radians(roi.lat_deg)))   # 30 m east
    c.command_long(mavlink.MAV_CMD_DO_SET_ROI_LOCATION, p5=lat, p6=lon, p7=0.0)
    c.run(6.0)
    assert c.acks()[-1].result == mavlink.MAV_RESULT_ACCEPTED
    assert math.degrees(c.fw.est.yaw) == pytest.approx(90.0, abs=1.5)
    c.send(mavlink.MAVLink_set_position_target_local_ned_message(0, 1, 1, mavlink.MAV_FRAME_LOCAL_NED, 3576,
                                                                 -30.0, 0, -10, 0, 0, 0, 0, 0, 0, 0, 0))
    c.run(15.0)
    assert c.fw.est.x == pytest.approx(-30.0, abs=0.3)
    assert math.degrees(c.fw.est.yaw) == pytest.approx(45.0, abs=1.5)         # still looking at the ROI
    c.command_long(mavlink.MAV_CMD_DO_SET_ROI, mavlink.MAV_ROI_NONE)
    c.run(3.0)
    assert math.degrees(c.fw.est.yaw) == pytest.approx(45.0, abs=1.5)         # released: the heading holds
    c.command_long(MODE, 1, 9)                                                # LAND has no ROI
    c.command_long(mavlink.MAV_CMD_DO_SET_ROI_LOCATION, p5=lat, p6=lon)
    c.step(1)
    assert c.acks()[-1].result == mavlink.MAV_RESULT_DENIED


def test_do_repeat_servo_and_relay_toggle_as_ap_servo_relay_events():
    c = Client()
    c.command_long(mavlink.MAV_CMD_DO_REPEAT_SERVO, 6, 1900, 3, 1.0)      # output 6, 3 cycles of 1 s
    c.step(1)
    assert c.acks(mavlink.MAV_CMD_DO_REPEAT_SERVO)[-1].result == mavlink.MAV_RESULT_ACCEPTED
    seen = []
    for _ in range(40):
        c.run(0.1)
        seen.append(c.fw.servo_pwm[5])
    changes = [b for a, b in zip(seen, seen[1:]) if a != b]
    assert seen[0] == 1900 and changes == [1500, 1900, 1500, 1900, 1500] and seen[-1] == 1500
    c.command_long(mavlink.MAV_CMD_DO_REPEAT_SERVO, 2, 1900, 3, 1.0)      # a motor output: refused
    c.step(1)
    assert c.acks(mavlink.MAV_CMD_DO_REPEAT_SERVO)[-1].result == mavlink.MAV_RESULT_FAILED
    c.command_long(mavlink.MAV_CMD_DO_REPEAT_RELAY, 1, 2, 0.4)           # relay 1, 2 cycles of 0.4 s
    states = []
    for _ in range(12):
        c.run(0.1)
        states.append(c.fw.relays[1])
    assert sum(1 for a, b in zip(states, states[1:]) if a != b) == 3 and states[-1] is False
    c.command_long(mavlink.MAV_CMD_DO_REPEAT_RELAY, 9, 2, 0.4)
    c.step(1)
    assert c.acks(mavlink.MAV_CMD_DO_REPEAT_RELAY)[-1].result == mavlink.MAV_RESULT_FAILED


def test_modes_that_need_a_position_wait_for_the_ekf_others_do_not():
    c = Client(mode=None)
    c.fw.params.set("SIM_EKF_DELAY", 5.0)
    c.run(1.0)
    c.command_long(MODE, 1, 4)                                  # GUIDED needs a position (requires_GPS)
    c.step(2)
    assert c.acks(MODE)[-1].result == mavlink.MAV_RESULT_FAILED and c.fw.mode.name == "STABILIZE"
    assert "Mode change to GUIDED failed: requires position" in c.texts()
    c.command_long(MODE, 1, 2)                                  # ALT_HOLD does not
    c.step(2)
    assert c.acks(MODE)[-1].result == mavlink.MAV_RESULT_ACCEPTED and c.fw.mode.name == "ALT_HOLD"
    c.run(4.5)
    c.command_long(MODE, 1, 4)
    c.step(2)
    assert c.acks(MODE)[-1].result == mavlink.MAV_RESULT_ACCEPTED and c.fw.mode.name == "GUIDED"


def test_run_prearm_checks_says_why_arming_would_fail_and_is_rejected_armed():
    c = Client()
    c.fw.params.set("SIM_EKF_DELAY", 5.0)
    c.command_long(mavlink.MAV_CMD_RUN_PREARM_CHECKS)
    c.step(2)
    assert c.acks(mavlink.MAV_CMD_RUN_PREARM_CHECKS)[-1].result == mavlink.MAV_RESULT_ACCEPTED
    assert "PreArm: EKF still initialising" in c.texts() and not c.fw.armed
    c.run(5.0)
    assert c.fw.arm() == (True, None)
    c.command_long(mavlink.MAV_CMD_RUN_PREARM_CHECKS)
    c.step(2)
    assert c.acks(mavlink.MAV_CMD_RUN_PREARM_CHECKS)[-1].result == mavlink.MAV_RESULT_TEMPORARILY_REJECTED


def test_flight_termination_disarms_at_once_even_flying():
    c = Client()
    c.run(1.0)
    assert c.fw.arm() == (True, None) and c.fw.takeoff(10.0) == (True, None)
    c.run(6.0)
    c.command_long(mavlink.MAV_CMD_DO_FLIGHTTERMINATION, 0.0)
    c.step(2)
    assert c.acks(mavlink.MAV_CMD_DO_FLIGHTTERMINATION)[-1].result == mavlink.MAV_RESULT_FAILED and c.fw.armed
    c.command_long(mavlink.MAV_CMD_DO_FLIGHTTERMINATION, 1.0)
    c.step(2)
    assert c.acks(mavlink.MAV_CMD_DO_FLIGHTTERMINATION)[-1].result == mavlink.MAV_RESULT_ACCEPTED
    assert not c.fw.armed and c.h.vehicle.state.z < -5.0           # motors off in the air: it falls


def test_battery_reset_sets_the_charge_left():
    c = Client()
    c.fw.battery.consumed_mah = 3000.0
    c.command_long(mavlink.MAV_CMD_BATTERY_RESET, 1, 80.0)
    c.command_long(mavlink.MAV_CMD_BATTERY_RESET, 2, 50.0)          # no second battery
    c.step(2)
    assert [a.result for a in c.acks(mavlink.MAV_CMD_BATTERY_RESET)] == [mavlink.MAV_RESULT_ACCEPTED,
                                                                         mavlink.MAV_RESULT_FAILED]
    assert c.fw.battery.consumed_mah == pytest.approx(0.2 * c.fw.params["BATT_CAPACITY"])


def test_motor_test_spins_one_motor_in_test_order_then_the_next():
    c = Client(mode=None)
    c.run(1.0)
    c.command_long(mavlink.MAV_CMD_DO_MOTOR_TEST, 2, 0, 30, 1.0, 2)      # from test-order motor 2, 30 %, 1 s, two
    c.step(2)
    assert c.acks(mavlink.MAV_CMD_DO_MOTOR_TEST)[-1].result == mavlink.MAV_RESULT_ACCEPTED
    c.run(0.5)
    speeds = c.h.vehicle.rotor_speed
    assert speeds[3] > 50.0 and speeds[0] == speeds[1] == speeds[2] == 0.0   # quad X test order 2: back right
    assert c.of_type("HEARTBEAT")[-1].base_mode & mavlink.MAV_MODE_FLAG_SAFETY_ARMED and not c.fw.armed
    pwm = c.of_type("SERVO_OUTPUT_RAW")[-1]
    assert pwm.servo4_raw == 1000 + 300 and pwm.servo1_raw == 1000
    c.run(1.0)                                                            # half the time at minimum, then no. 3
    c.run(0.3)
    speeds = c.h.vehicle.rotor_speed
    assert speeds[1] > 50.0 and speeds[3] < 10.0                         # test order 3: back left
    c.run(1.5)
    assert "finished motor test" in c.texts() and not c.fw.motor_test.active
    assert c.h.vehicle.rotor_speed[1] < 1.0 and c.h.vehicle.on_ground
    assert not c.of_type("HEARTBEAT")[-1].base_mode & mavlink.MAV_MODE_FLAG_SAFETY_ARMED


def test_motor_test_is_refused_in_the_air():
    c = Client()
    c.run(1.0)
    assert c.fw.arm() == (True, None) and c.fw.takeoff(5.0) == (True, None)
    c.run(5.0)
    c.command_long(mavlink.MAV_CMD_DO_MOTOR_TEST, 1, 0, 30, 1.0, 1)
    c.step(2)
    assert c.acks(mavlink.MAV_CMD_DO_MOTOR_TEST)[-1].result == mavlink.MAV_RESULT_FAILED
    assert "Motor Test: vehicle not landed" in c.texts() and c.fw.armed
