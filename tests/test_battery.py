"""Battery monitor and ArduCopter's battery failsafe (BATT_LOW_*, BATT_CRT_*, BATT_FS_*_ACT)."""

from mavclient import Client
from pymavlink.dialects.v20 import ardupilotmega as mavlink

from autopilot.battery import CRITICAL, LOW, OK, Battery
from autopilot.params import ParameterRegistry

C = mavlink


def params(**values):
    p = ParameterRegistry.from_defaults()
    p.update(values)
    return p


def test_a_voltage_must_stay_low_for_the_timer_and_the_level_never_goes_back():
    p = params(BATT_LOW_VOLT=12.0, BATT_CRT_VOLT=11.0, BATT_LOW_TIMER=10)
    b = Battery()
    b.voltage = 11.9
    assert all(b.check_failsafe(p, 0.1) == OK for _ in range(95))     # 9.5 s below: a sag, not a failsafe
    b.voltage = 12.3
    assert b.check_failsafe(p, 0.1) == OK and b.failsafe == OK          # recovered: the timer restarts
    b.voltage = 11.9
    levels = [b.check_failsafe(p, 0.1) for _ in range(101)]
    assert levels.count(LOW) == 1 and b.failsafe == LOW
    b.voltage = 12.6                                                    # a rested battery reads higher ...
    assert b.check_failsafe(p, 0.1) == OK and b.failsafe == LOW         # ... but stays failed, as ArduPilot
    b.voltage = 10.9
    assert max(b.check_failsafe(p, 0.1) for _ in range(101)) == CRITICAL and b.failsafe == CRITICAL


def test_remaining_charge_thresholds():
    p = params(BATT_CAPACITY=1000, BATT_LOW_MAH=300, BATT_CRT_MAH=100, BATT_LOW_VOLT=0.0)
    b = Battery()
    b.voltage = 12.0
    b.consumed_mah = 650.0
    assert b.check_failsafe(p, 0.1) == OK
    b.consumed_mah = 701.0
    assert b.check_failsafe(p, 0.1) == LOW
    b.consumed_mah = 950.0
    assert b.check_failsafe(p, 0.1) == CRITICAL


def test_low_battery_returns_home_critical_lands_and_arming_is_refused_after():
    c = Client()
    c.fw.params.update({"BATT_CAPACITY": 400, "BATT_LOW_MAH": 330, "BATT_FS_LOW_ACT": 2,
                        "BATT_CRT_MAH": 300, "BATT_FS_CRT_ACT": 1, "SIM_BATT_CAP_AH": 0.4})
    c.command_long(C.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.step(1)
    c.command_long(C.MAV_CMD_NAV_TAKEOFF, p7=10)
    low = c.wait("STATUSTEXT", 120.0, lambda t: t.text.startswith("Battery 1 is low"))
    assert low is not None and c.fw.mode.name == "RTL"
    assert c.wait("BATTERY_STATUS", 2.0).charge_state == C.MAV_BATTERY_CHARGE_STATE_LOW
    assert not c.wait("SYS_STATUS", 1.0).onboard_control_sensors_health & C.MAV_SYS_STATUS_SENSOR_BATTERY
    crit = c.wait("STATUSTEXT", 120.0, lambda t: t.text.startswith("Battery 1 is critical"))
    assert crit is not None and c.fw.mode.name == "LAND"
    assert c.wait("HEARTBEAT", 120.0, lambda h: not h.base_mode & C.MAV_MODE_FLAG_SAFETY_ARMED) is not None
    c.command_long(C.MAV_CMD_DO_SET_MODE, 1, 4)
    c.step(1)
    c.command_long(C.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    assert c.wait("COMMAND_ACK", 0.1).result == C.MAV_RESULT_FAILED
    c.step(1)
    assert "PreArm: Battery failsafe (battery 1 critical)" in c.texts()


def test_warn_only_by_default():
    c = Client()
    c.fw.params.update({"BATT_CAPACITY": 200, "BATT_LOW_MAH": 190})
    c.command_long(C.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.step(1)
    c.command_long(C.MAV_CMD_NAV_TAKEOFF, p7=5)
    assert c.wait("STATUSTEXT", 60.0, lambda t: t.text.startswith("Battery 1 is low")) is not None
    assert c.fw.mode.name == "GUIDED" and c.fw.armed


def climb(drained: bool):
    """Full throttle in STABILIZE for 1.5 s from the ground: the height reached [m] and the voltage read."""
    from autopilot.modes.numbers import ModeNumber
    from sitl.app.harness import Harness
    h = Harness()
    h.params.set("SIM_BATT_CAP_AH", 1.0)
    h.run_for(0.5)
    if drained:
        h.battery.used_ah = 0.9                      # (the world's battery, 90 % used)
    fw = h.firmware
    assert fw.set_mode(ModeNumber.STABILIZE)[0] and fw.arm()[0]
    for _ in range(15):
        fw.rc.override([0, 0, 2000, 0], fw.time_us, 1_000_000)
        h.run_for(0.1)
    return -h.vehicle.state.z, fw.battery.voltage


def test_a_sagging_battery_loses_climb_rate():
    fresh, fresh_v = climb(False)
    tired, tired_v = climb(True)
    assert fresh > 5.0
    assert tired < 0.75 * fresh                     # the rotors' top speed follows the voltage
    assert tired_v < fresh_v - 1.5                  # and the monitor reads the lower voltage
