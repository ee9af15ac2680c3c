"""RC input and the stick-driven modes -- without sockets (lockstep)."""

import math

import pytest
from mavclient import Client
from pymavlink.dialects.v20 import ardupilotmega as mavlink

C = mavlink
IGNORE = 65535


def rc(c, roll=IGNORE, pitch=IGNORE, throttle=IGNORE, yaw=IGNORE):
    c.send(C.MAVLink_rc_channels_override_message(1, 1, roll, pitch, throttle, yaw, IGNORE, IGNORE, IGNORE, IGNORE))


def hold_rc(c, seconds, **sticks):
    """Keep sending the overrides at 10 Hz (as MAVProxy and joysticks do) while time passes."""
    for _ in range(int(seconds * 10)):
        rc(c, **sticks)
        c.run(0.1)


def mode(c, number):
    c.command_long(C.MAV_CMD_DO_SET_MODE, 1, number)
    c.step(1)
    assert c.fw.mode.number == number


def airborne(c, number, alt=10.0):
    """Take off in GUIDED, then switch to the stick mode with the sticks centred."""
    c.command_long(C.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.command_long(C.MAV_CMD_NAV_TAKEOFF, p7=alt)
    c.run(alt / 2.5 + 4.0)
    hold_rc(c, 0.2, roll=1500, pitch=1500, throttle=1500, yaw=1500)
    mode(c, number)


def test_the_receiver_reads_sticks_centred_throttle_low_and_a_lapsed_override_falls_back_to_it():
    c = Client(mode=None)
    c.run(1.0)
    ch = c.of_type("RC_CHANNELS")[-1]
    assert (ch.chan1_raw, ch.chan2_raw, ch.chan4_raw) == (1500, 1500, 1500) and ch.chan3_raw == 1000
    assert (ch.chan5_raw, ch.chan8_raw) == (1800, 1800) and ch.rssi == 254     # ArduPilot SITL's receiver
    rc(c, throttle=1300)
    c.run(0.6)
    assert c.of_type("RC_CHANNELS")[-1].chan3_raw == 1300
    c.run(3.0)                                     # RC_OVERRIDE_TIME: the override expires
    assert c.of_type("RC_CHANNELS")[-1].chan3_raw == 1000
    assert "Radio failsafe" not in c.texts()


def test_the_vehicle_boots_in_stabilize_and_the_mode_switch_selects_fltmode():
    c = Client(mode=None)
    c.run(0.5)
    assert c.fw.mode.name == "STABILIZE"
    c.command_long(C.MAV_CMD_NAV_TAKEOFF, p7=10)             # ArduCopter: takeoff needs GUIDED
    c.step(2)
    assert c.acks()[-1].result == C.MAV_RESULT_FAILED
    c.fw.params.set("FLTMODE2", 2)                           # ALT_HOLD on switch position 2 (1231-1360)
    c.send(C.MAVLink_rc_channels_override_message(1, 1, IGNORE, IGNORE, IGNORE, IGNORE, 1300, IGNORE, IGNORE,
                                                  IGNORE))
    c.run(0.1)
    assert c.fw.mode.name == "STABILIZE"                    # debounced: held 200 ms first
    c.run(0.2)
    assert c.fw.mode.name == "ALT_HOLD"
    c.command_long(C.MAV_CMD_DO_SET_MODE, 1, 4)
    c.run(1.0)
    assert c.fw.mode.name == "GUIDED"                        # the switch acts only when it moves


def test_initial_mode_that_needs_a_position_falls_back_to_stabilize():
    from autopilot.params import ParameterRegistry
    from sitl.app.harness import Harness
    for initial, expected in ((2, "ALT_HOLD"), (4, "STABILIZE")):
        p = ParameterRegistry.from_defaults()
        p.update({"INITIAL_MODE": initial, "FLTMODE_CH": 0})
        c = Client(Harness(params=p), mode=None)
        c.run(0.1)
        assert c.fw.mode.name == expected


def test_arming_needs_a_receiver():
    c = Client(mode=None)
    c.fw.params.set("SIM_RC_FAIL", 1)                        # no transmitter from boot on
    c.run(1.0)
    c.command_long(C.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.step(2)
    assert not c.fw.armed and "PreArm: RC not found" in c.texts() and "Radio failsafe" not in c.texts()
    c1 = Client(mode=None)
    c1.run(0.5)
    c1.fw.params.set("SIM_RC_FAIL", 1)                       # seen, then lost
    c1.run(1.0)
    c1.command_long(C.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c1.step(2)
    assert not c1.fw.armed and "PreArm: Radio failsafe on" in c1.texts()
    c2 = Client(mode=None)
    c2.fw.params.set("FS_THR_VALUE", 1050)                   # the receiver's throttle (1000) is below it
    c2.run(0.1)
    c2.command_long(C.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c2.step(2)
    texts = [t for t in c2.texts() if not t.startswith(("EKF3 ", "Field Elevation"))]   # (the start-up's apart)
    assert not c2.fw.armed and texts == ["Radio failsafe", "PreArm: Radio failsafe on"]


def test_stabilize_arming_needs_throttle_low_then_throttle_flies():
    c = Client()
    mode(c, 0)
    rc(c, throttle=1600)
    c.command_long(C.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.step(2)
    assert not c.fw.armed and any("Throttle too high" in t for t in c.texts())
    rc(c, throttle=1100)
    c.command_long(C.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.step(2)
    assert c.fw.armed
    hold_rc(c, 2.0, throttle=1100)
    assert c.h.vehicle.on_ground
    hold_rc(c, 2.0, throttle=1750)
    assert c.fw.est.z < -1.0 and c.fw.est.vz < 0                 # climbing on throttle above hover
    hold_rc(c, 1.0, roll=1900, throttle=1500)
    assert math.degrees(c.fw.est.roll) == pytest.approx(30.0, abs=2.0)   # full stick = ANGLE_MAX


def test_alt_hold_holds_altitude_centred_and_climbs_on_throttle():
    c = Client()
    airborne(c, 2)
    z0 = c.fw.est.z
    hold_rc(c, 4.0, roll=1700, throttle=1500)
    assert c.fw.est.z == pytest.approx(z0, abs=0.3)
    assert c.fw.est.roll > math.radians(10) and c.fw.est.vy > 1.0
    hold_rc(c, 4.0, roll=1500, throttle=1900)
    assert -c.fw.est.vz == pytest.approx(2.5, rel=0.05)          # PILOT_SPEED_UP at full throttle


@pytest.mark.parametrize("number,name", [(C.COPTER_MODE_LOITER, "LOITER"), (C.COPTER_MODE_CIRCLE, "CIRCLE"),
                                         (C.COPTER_MODE_ALT_HOLD, "ALT_HOLD")])
def test_the_throttle_low_descends_at_pilot_speed_up_when_pilot_speed_dn_is_0(number, name):
    """Asked of ArduCopter SITL: 2.5 m/s down with the throttle stick low in LOITER and CIRCLE (PILOT_SPEED_DN 0
    is PILOT_SPEED_UP, 250 cm/s), not WPNAV_SPEED_DN's 1.5 m/s; GUIDED's descent keeps WPNAV_SPEED_DN."""
    c = Client()
    airborne(c, number, alt=30.0)
    hold_rc(c, 4.0, roll=1500, pitch=1500, throttle=1000, yaw=1500)
    assert c.fw.est.vz == pytest.approx(2.5, abs=0.1), name
    assert c.fw.params["PILOT_SPEED_DN"] == 0 and c.fw.params["WPNAV_SPEED_DN"] == 150


def test_a_vehicle_circle_puts_on_the_ground_is_not_landed_and_rtl_climbs_away():
    """Asked of ArduCopter SITL: CIRCLE, throttle low to the ground: the circle's lean requests keep its land
    detector from declaring a landing, so RTL then climbs, returns and lands (it does not disarm there).  (Left
    on the ground leaning at the limit, the crash check disarms it after 2 s, here as there.)"""
    c = Client()
    airborne(c, C.COPTER_MODE_CIRCLE, alt=10.0)
    for _ in range(100):                                          # down at 2.5 m/s, circling
        hold_rc(c, 0.1, roll=1500, pitch=1500, throttle=1000, yaw=1500)
        if -c.h.vehicle.state.z < 0.01:
            break
    hold_rc(c, 1.5, roll=1500, pitch=1500, throttle=1000, yaw=1500)   # past the land detector's 1 s
    assert -c.h.vehicle.state.z < 0.01 and c.fw.armed and not c.fw.land_complete
    mode(c, C.COPTER_MODE_RTL)
    hold_rc(c, 8.0, roll=1500, pitch=1500, throttle=1500, yaw=1500)
    assert c.fw.armed and -c.fw.est.z > 5.0                       # climbing back to RTL_ALT


def test_guided_descends_at_wpnav_speed_dn():
    c = Client()
    c.command_long(C.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.command_long(C.MAV_CMD_NAV_TAKEOFF, p7=30)
    c.run(16.0)
    c.send(C.MAVLink_set_position_target_local_ned_message(0, 1, 1, C.MAV_FRAME_LOCAL_NED, 0b110111111000,
                                                           0, 0, -2, 0, 0, 0, 0, 0, 0, 0, 0))
    c.run(6.0)
    assert c.fw.est.vz == pytest.approx(1.5, abs=0.1)


def test_loiter_flies_stick_velocity_and_holds_when_released():
    c = Client()
    airborne(c, 5)
    hold_rc(c, 6.0, pitch=1100, throttle=1500)                   # full forward stick
    assert c.fw.est.vx == pytest.approx(12.5, rel=0.05)         # LOIT_SPEED 1250 cm/s, heading north
    hold_rc(c, 6.0, pitch=1500, throttle=1500)
    x = c.fw.est.x
    assert math.hypot(c.fw.est.vx, c.fw.est.vy) < 0.1
    hold_rc(c, 3.0, pitch=1500, throttle=1500)
    assert c.fw.est.x == pytest.approx(x, abs=0.2) and c.fw.est.z == pytest.approx(-10.0, abs=0.3)


def test_poshold_leans_on_stick_and_brakes_to_a_hold():
    c = Client()
    airborne(c, 16)
    hold_rc(c, 3.0, roll=1900, throttle=1500)
    assert math.degrees(c.fw.est.roll) == pytest.approx(30.0, abs=3.0)
    hold_rc(c, 5.0, roll=1500, throttle=1500)
    y = c.fw.est.y
    hold_rc(c, 3.0, roll=1500, throttle=1500)
    assert abs(c.fw.est.vy) < 0.1 and c.fw.est.y == pytest.approx(y, abs=0.3)


def test_yaw_stick_turns_at_a_rate():
    c = Client()
    airborne(c, 2)
    yaw0 = c.fw.est.yaw
    hold_rc(c, 1.0, yaw=1700, throttle=1500)
    assert c.fw.est.r > 0.3 and c.fw.est.yaw != yaw0


def test_manual_control_drives_the_sticks():
    c = Client()
    airborne(c, 5)
    for _ in range(50):
        c.send(C.MAVLink_manual_control_message(1, 1000, 0, 500, 0, 0))   # full forward, throttle mid
        c.run(0.1)
    assert c.fw.est.vx > 10.0


def test_rc_failsafe_rtl_when_the_pilot_goes_away():
    c = Client()
    airborne(c, 5)
    hold_rc(c, 1.0, throttle=1500)
    c.fw.params.set("SIM_RC_FAIL", 1)            # the transmitter is switched off: no pulses
    c.run(0.9)
    assert "Radio failsafe" not in c.texts()     # with overrides active: 1 s without new input
    c.run(0.2)
    assert "Radio failsafe" in c.texts() and c.fw.mode.name == "RTL"
    c.fw.params.set("SIM_RC_FAIL", 0)
    c.run(0.1)
    assert "Radio failsafe cleared" in c.texts()


def test_low_throttle_pwm_triggers_failsafe_land_when_configured():
    c = Client()
    c.fw.params.set("FS_THR_ENABLE", 3)
    airborne(c, 2)
    hold_rc(c, 1.0, throttle=950)
    assert c.fw.mode.name == "LAND"


def test_stick_modes_take_off_only_when_the_pilot_climbs():
    c = Client()
    mode(c, 2)
    rc(c, throttle=1100)
    c.command_long(C.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    hold_rc(c, 2.0, throttle=1500)
    assert c.h.vehicle.on_ground
    hold_rc(c, 3.0, throttle=1900)
    assert c.fw.est.z < -2.0


def test_circle_mode_circles_a_centre_ahead_facing_it_and_the_throttle_climbs():
    import math

    from mavclient import Client
    from pymavlink.dialects.v20 import ardupilotmega as mavlink
    c = Client()
    c.command_long(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.command_long(mavlink.MAV_CMD_NAV_TAKEOFF, p7=10)
    c.run(8.0)
    c.command_long(mavlink.MAV_CMD_DO_SET_MODE, 1, 7)                   # CIRCLE
    c.step(1)
    assert c.fw.mode.name == "CIRCLE"
    center = c.fw.mode.path.center
    yaw0 = c.fw.est.yaw
    assert center == pytest.approx((10.0 * math.cos(yaw0), 10.0 * math.sin(yaw0)), abs=0.2)   # CIRCLE_RADIUS ahead
    radii, speeds, facing = [], [], []
    for _ in range(40):                         # throttle centred: the altitude holds (low, it would descend)
        c.send(mavlink.MAVLink_rc_channels_override_message(1, 1, 1500, 1500, 1500, 1500, 0, 0, 0, 0))
        c.run(0.5)
        e = c.fw.est
        radii.append(math.hypot(e.x - center[0], e.y - center[1]))
        speeds.append(math.hypot(e.vx, e.vy))
        bearing_to_centre = math.atan2(center[1] - e.y, center[0] - e.x)
        facing.append(abs(math.remainder(e.yaw - bearing_to_centre, 2 * math.pi)))
    assert max(abs(r - 10.0) for r in radii[6:]) < 0.3
    assert speeds[-1] == pytest.approx(10.0 * math.radians(20.0), abs=0.1)    # CIRCLE_RATE 20 deg/s
    assert max(facing[6:]) < math.radians(3.0)
    assert c.fw.est.z == pytest.approx(-10.0, abs=0.2)
    for _ in range(8):                                                         # throttle up: it climbs
        c.send(mavlink.MAVLink_rc_channels_override_message(1, 1, 1500, 1500, 1800, 1500, 0, 0, 0, 0))
        c.run(0.5)
    assert c.fw.est.z < -11.0
    c.command_long(mavlink.MAV_CMD_DO_SET_MODE, 1, 9)
    c.step(1)
    c.command_long(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 0, 21196)
    c.command_long(mavlink.MAV_CMD_DO_SET_MODE, 1, 7)
    c.step(1)
    c.command_long(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1)                   # CIRCLE is not an arming mode
    assert c.wait("COMMAND_ACK", 0.1).result == mavlink.MAV_RESULT_FAILED


def test_acro_sticks_command_body_rates_and_the_trainer_levels_and_limits():
    c = Client()
    airborne(c, 1, alt=40.0)                               # ACRO, sticks centred, throttle mid
    assert c.fw.mode.name == "ACRO"
    hold_rc(c, 0.3, roll=1700, pitch=1500, throttle=1500, yaw=1500)
    stick = (1700 - 1500 - 20) / (1900 - 1500 - 20)         # past the dead zone
    expo = 0.3
    want = (1 - expo) * stick / (1 - expo * stick) * 360.0
    p_deg, command = math.degrees(c.fw.est.p), math.degrees(c.fw.cascade.attitude.rate_target_frd[0])
    assert command == pytest.approx(want, rel=0.25)        # the stick's rate (the trainer easing it as it banks)
    assert p_deg == pytest.approx(command, rel=0.25)       # flown (Table 1's K_r drags it below the command)
    hold_rc(c, 1.5, roll=1900, pitch=1500, throttle=1500, yaw=1500)   # full stick: the trainer's limit stops the
    # (ACRO_LEVEL_MAX_OVERSHOOT's square-root pull-back at ATC_ACCEL_R_MAX balances 360 deg/s near 80 deg)
    assert 60.0 < math.degrees(abs(c.fw.est.roll)) < 85.0 and abs(c.fw.est.p) < 0.2
    hold_rc(c, 4.0, roll=1500, pitch=1500, throttle=1500, yaw=1500)   # released: the trainer levels it
    assert abs(math.degrees(c.fw.est.roll)) < 3.0 and abs(math.degrees(c.fw.est.pitch)) < 3.0
    mode(c, 2)                                             # the banks cost height: climb back in ALT_HOLD
    hold_rc(c, 8.0, roll=1500, pitch=1500, throttle=1900, yaw=1500)
    hold_rc(c, 2.0, roll=1500, pitch=1500, throttle=1500, yaw=1500)
    mode(c, 1)
    c.fw.params.set("ACRO_TRAINER", 0)                     # trainer off: an attitude stays where it is put
    hold_rc(c, 0.25, roll=1700, pitch=1500, throttle=1500, yaw=1500)
    hold_rc(c, 1.0, roll=1500, pitch=1500, throttle=1500, yaw=1500)
    kept = c.fw.est.roll
    hold_rc(c, 1.0, roll=1500, pitch=1500, throttle=1500, yaw=1500)
    assert abs(math.degrees(kept)) > 10.0 and c.fw.est.roll == pytest.approx(kept, abs=math.radians(2.0))
    assert c.fw.flying


def test_sport_sticks_roll_at_a_rate_levels_when_released_and_holds_the_altitude():
    c = Client()
    airborne(c, 13, alt=40.0)                             # SPORT (high: the bank below costs 20 m)
    assert c.fw.mode.name == "SPORT"
    hold_rc(c, 0.2, roll=1700, pitch=1500, throttle=1500, yaw=1500)
    assert math.degrees(c.fw.est.p) > 60.0                 # a rate, not an angle: still rolling
    hold_rc(c, 2.0, roll=1900, pitch=1500, throttle=1500, yaw=1500)
    assert 30.0 < math.degrees(c.fw.est.roll) < 85.0 and abs(c.fw.est.p) < 0.2   # held by the lean limit
    hold_rc(c, 5.0, roll=1500, pitch=1500, throttle=1500, yaw=1500)
    assert abs(math.degrees(c.fw.est.roll)) < 3.0          # released: it levels itself
    hold_rc(c, 10.0, roll=1500, pitch=1500, throttle=1500, yaw=1500)   # the height the bank cost comes back:
    assert c.fw.est.z == pytest.approx(-40.0, abs=0.5) and c.fw.flying  # centred throttle holds the altitude
    hold_rc(c, 2.0, roll=1500, pitch=1500, throttle=1900, yaw=1500)
    assert c.fw.est.vz < -1.0                              # throttle up: it climbs


def test_flip_rolls_a_full_turn_and_returns_to_the_mode_it_came_from():
    c = Client()
    c.command_long(C.MAV_CMD_DO_SET_MODE, 1, 14)                       # from GUIDED on the ground: refused
    c.step(2)
    assert c.fw.mode.name == "GUIDED" and "Mode change to FLIP failed: init failed" in [t for _, _, t in c.fw.events]
    airborne(c, 2, alt=30.0)                                          # ALT_HOLD, sticks centred
    hold_rc(c, 1.0, roll=1500, pitch=1500, throttle=1500, yaw=1500)
    mode(c, 14)
    rolls, modes = [], []
    for _ in range(30):
        rc(c, roll=1500, pitch=1500, throttle=1500, yaw=1500)
        c.run(0.1)
        rolls.append(math.degrees(c.fw.est.roll))
        modes.append(c.fw.mode.name)
    assert max(abs(r) for r in rolls) > 150.0                         # it went over the top ...
    assert "FLIP" in modes and modes[-1] == "ALT_HOLD"                 # ... and came back to ALT_HOLD
    assert modes.index("ALT_HOLD") * 0.1 <= 2.5                        # within FLIP_TIMEOUT_MS
    hold_rc(c, 3.0, roll=1500, pitch=1500, throttle=1500, yaw=1500)
    assert abs(math.degrees(c.fw.est.roll)) < 3.0 and c.fw.flying and c.fw.est.z < -10.0     # some height lost
    rc(c, roll=1500, pitch=1700, throttle=1500, yaw=1500)           # a pitch flip: not in this model
    c.step(1)
    c.command_long(C.MAV_CMD_DO_SET_MODE, 1, 14)
    c.step(2)
    assert c.fw.mode.name == "ALT_HOLD" and any("pitch flips cannot be simulated" in t for t in c.texts())


def test_drift_turns_with_the_roll_stick_and_brakes_when_released():
    c = Client()
    airborne(c, 11, alt=20.0)                                        # DRIFT
    assert c.fw.mode.name == "DRIFT"
    yaw0 = c.fw.est.yaw
    hold_rc(c, 3.0, roll=1500, pitch=1300, throttle=1500, yaw=1500)   # pitch forward: speed up
    fwd = c.fw.est.vx * math.cos(c.fw.est.yaw) + c.fw.est.vy * math.sin(c.fw.est.yaw)
    assert fwd > 3.0
    hold_rc(c, 2.0, roll=1700, pitch=1300, throttle=1500, yaw=1500)   # roll stick: it turns right ...
    turned = math.remainder(c.fw.est.yaw - yaw0, 2 * math.pi)
    assert math.degrees(turned) > 20.0
    right = -c.fw.est.vx * math.sin(c.fw.est.yaw) + c.fw.est.vy * math.cos(c.fw.est.yaw)
    fwd = c.fw.est.vx * math.cos(c.fw.est.yaw) + c.fw.est.vy * math.sin(c.fw.est.yaw)
    assert math.degrees(turned) > 60.0 and fwd > 2.0 and abs(right) < fwd     # ... banked, a drift, not a skid
    hold_rc(c, 8.0, roll=1500, pitch=1500, throttle=1500, yaw=1500)   # released: brakes to a stop
    assert math.hypot(c.fw.est.vx, c.fw.est.vy) < 0.5 and c.fw.flying
    assert abs(c.fw.est.z + 20.0) < 3.0                              # the throttle assist holds roughly level
