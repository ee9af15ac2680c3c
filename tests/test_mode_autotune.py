"""AUTOTUNE (15) closed-loop, lockstep: ArduCopter's refusals, the twitch tests to "AutoTune: Success" from a
mistuned vehicle, the gains it flies and saves, the pilot's override, leaving early."""

import math

import pytest
from mavclient import Client
from pymavlink.dialects.v20 import ardupilotmega as mavlink
from test_stick_modes import airborne, hold_rc

from autopilot.modes.autotune import Axis, State, gain_names
from autopilot.params import ParameterRegistry
from sitl.analysis.step_response import AXES, run_step

TUNED = [name for body in range(3) for name in gain_names(body).values()]
GOALS = {"altitude": 2.0, "x": 3.0, "y": 3.0, "heading": 1.5}       # settling [s]; overshoot <= 5 % on all


def texts(c):
    return [t for _, _, t in c.fw.events]


def mistuned(scale: float = 1.0, **params) -> Client:
    """A vehicle with its rate gains scaled, hovering at 10 m in LOITER with the sticks centred."""
    c = Client()
    p = c.fw.params
    for axis in ("RLL", "PIT", "YAW"):
        for term in ("P", "I", "D"):
            p.set(f"ATC_RAT_{axis}_{term}", p[f"ATC_RAT_{axis}_{term}"] * scale)
    p.update(params)
    airborne(c, 5)
    return c


def tune(c, limit_s: float = 360.0) -> float:
    """Enter AUTOTUNE and fly, sticks centred, until it finishes or fails: the simulated time it took [s]."""
    assert c.fw.set_mode(15) == (True, None)
    start = c.fw.time_us
    mode = c.fw.mode
    while mode.state is State.TUNING and c.fw.time_us - start < limit_s * 1e6:
        hold_rc(c, 1.0, roll=1500, pitch=1500, throttle=1500, yaw=1500)
    return (c.fw.time_us - start) * 1e-6


def values(c, names=TUNED):
    return {n: c.fw.params[n] for n in names}


def test_autotune_is_refused_on_the_ground_from_guided_and_with_the_throttle_down():
    c = Client(mode=None)
    c.run(1.0)
    assert c.fw.set_mode(15) == (False, "Mode change to AUTOTUNE failed: init failed")    # disarmed, landed
    c = Client()
    c.command_long(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.command_long(mavlink.MAV_CMD_NAV_TAKEOFF, p7=10)
    c.run(8.0)
    hold_rc(c, 0.3, roll=1500, pitch=1500, throttle=1500, yaw=1500)
    assert c.fw.mode.name == "GUIDED" and not c.fw.land_complete
    assert c.fw.set_mode(15)[0] is False                       # GUIDED does not allow it (Mode::allows_autotune)
    assert "Mode change to AUTOTUNE failed: init failed" in texts(c)
    c.fw.set_mode(5)
    hold_rc(c, 0.3, roll=1500, pitch=1500, throttle=1000, yaw=1500)
    assert c.fw.set_mode(15)[0] is False                       # the throttle at its minimum (ap.throttle_zero)
    hold_rc(c, 0.3, roll=1500, pitch=1500, throttle=1500, yaw=1500)
    assert c.fw.set_mode(15) == (True, None) and "AutoTune: Started" in texts(c)


@pytest.mark.parametrize("scale", [1.0, 3.0])
def test_from_mistuned_rate_gains_it_tunes_every_axis_saves_them_on_disarm_and_they_meet_the_goals(scale):
    c = mistuned(scale)
    original = values(c)
    took = tune(c)
    said = texts(c)
    assert c.fw.mode.state is State.FINISHED and "AutoTune: Success" in said, said[-5:]
    assert took <= 360.0                                       # the budget: 6 min of flight
    for name in ("Roll", "Pitch", "Yaw(E)"):
        assert f"AutoTune: {name} complete" in said
    hold_rc(c, 0.2, roll=1500, pitch=1500, throttle=1500, yaw=1500)
    assert values(c) == original                               # after Success the original gains fly (for landing)
    assert c.fw.armed and -c.fw.est.z > 7.0                    # held its height through the twitches
    hold_rc(c, 12.0, roll=1500, pitch=1500, throttle=1000, yaw=1500)      # land in AUTOTUNE...
    assert c.fw.land_complete
    assert c.fw.disarm()[0]                                    # ...and disarm: the tune is saved
    assert "AutoTune: Saved gains for Roll Pitch Yaw(E)" in texts(c)
    tuned = values(c)
    assert tuned != original and tuned["ATC_RAT_RLL_I"] == tuned["ATC_RAT_RLL_P"]     # I = P (PI_RATIO_FINAL)
    assert c.fw.storage.load()["ATC_ANG_RLL_P"] == tuned["ATC_ANG_RLL_P"]             # in the eeprom
    for axis in AXES:                                          # and the step responses fly within the goals
        p = ParameterRegistry.from_defaults()
        p.update(tuned)
        m = run_step(axis, params=p).metrics
        assert m.settle_s <= GOALS[axis] and m.overshoot_pct <= 5.0, (axis, m)


def test_from_a_third_of_the_rate_gains_the_twitch_cannot_be_sized_on_this_airframe():
    """Table 1's rotational drag (K_r) holds a rate step's response below 63 % of the step when the rate P is
    this low, so every twitch reaches its angle limit still rising and is abandoned smaller, as
    AC_AutoTune_Multi::twitching_abort_rate does, until it gives up: nothing is tuned or saved."""
    c = mistuned(0.3)
    original = values(c)
    took = tune(c)
    assert c.fw.mode.state is State.FAILED and "AutoTune: Twitch Size Determination Failed" in texts(c)
    assert took < 120.0 and values(c) == original
    hold_rc(c, 12.0, roll=1500, pitch=1500, throttle=1000, yaw=1500)
    assert c.fw.disarm()[0] and values(c) == original
    assert not any(t.startswith("AutoTune: Saved gains") for t in texts(c))


def test_leaving_early_restores_the_original_gains_and_coming_back_goes_on_where_it_was():
    c = mistuned()
    original = values(c)
    assert c.fw.set_mode(15) == (True, None)
    changed = False
    for _ in range(40):                                        # 20 s: the roll twitches under way
        hold_rc(c, 0.5, roll=1500, pitch=1500, throttle=1500, yaw=1500)
        changed = changed or values(c) != original
    mode = c.fw.mode
    assert changed and mode.axis is Axis.ROLL and mode.tuned[0] != mode.orig[0]     # the roll gains moved
    where = (mode.axis, mode.tune_index, [vars(g) for g in mode.tuned])
    assert c.fw.set_mode(5) == (True, None)
    assert values(c) == original and "AutoTune: Stopped" in texts(c)
    assert c.fw.set_mode(15) == (True, None)
    assert texts(c).count("AutoTune: Started") == 2 and (mode.axis, mode.tune_index, [vars(g) for g in mode.tuned]) == where


def test_the_sticks_pause_it_on_the_original_gains_and_released_it_goes_on():
    c = mistuned()
    original = values(c)
    assert c.fw.set_mode(15) == (True, None)
    hold_rc(c, 3.0, roll=1500, pitch=1500, throttle=1500, yaw=1500)
    hold_rc(c, 1.5, roll=1700, pitch=1500, throttle=1500, yaw=1500)
    assert "AutoTune: pilot overrides active" in texts(c) and values(c) == original
    assert c.fw.est.roll > math.radians(5.0)                   # the pilot's roll, flown
    hold_rc(c, 3.0, roll=1500, pitch=1500, throttle=1500, yaw=1500)
    assert not c.fw.mode.pilot_override and c.fw.mode.state is State.TUNING


def test_disarming_in_another_mode_forgets_the_tune():
    c = mistuned()
    original = values(c)
    tune(c, limit_s=15.0)
    mode = c.fw.mode
    mode.axes_completed = Axis.ROLL.bit                        # (as if roll were done)
    assert c.fw.set_mode(5) == (True, None)
    c.fw.disarm(force=True)
    assert mode.state is State.UNINITIALISED and mode.axes_completed == 0 and values(c) == original
    assert not any(t.startswith("AutoTune: Saved gains") for t in texts(c))


def test_an_rc_switch_with_option_17_selects_autotune_and_low_goes_back_to_the_mode_switch():
    c = mistuned(RC7_OPTION=17, FLTMODE6=2)                    # the mode switch (ch5 at 1800: position 6)
    for pwm, name in ((1900, "AUTOTUNE"), (1100, "ALT_HOLD")):
        for _ in range(10):
            c.send(mavlink.MAVLink_rc_channels_override_message(1, 1, 1500, 1500, 1500, 1500, 0, 0, pwm, 0))
            c.run(0.1)
        assert c.fw.mode.name == name
    assert "AutoTune: Started" in texts(c) and "AutoTune: Stopped" in texts(c)


def test_set_mode_by_name_as_pymavlink_and_mavproxy_send_it():
    from pymavlink import mavutil

    c = mistuned()
    number = {name: n for n, name in mavutil.mode_mapping_acm.items()}["AUTOTUNE"]     # (pymavlink's mode_mapping())
    c.send(mavlink.MAVLink_set_mode_message(1, mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, number))
    c.run(1.5)
    assert c.fw.mode.name == "AUTOTUNE" and c.of_type("HEARTBEAT")[-1].custom_mode == 15


def test_gains_out_of_their_parameters_range_are_kept_within_it_and_zero_gains_size_the_biggest_twitch():
    from autopilot.modes.autotune import max_rate_step

    assert max_rate_step(0.0, 0.0, 20.0, 0.45, 0.0025) == math.inf      # (C++'s float division: the cap applies)
    c = mistuned()
    assert c.fw.set_mode(15) == (True, None)
    hold_rc(c, 1.0, roll=1500, pitch=1500, throttle=1500, yaw=1500)
    mode = c.fw.mode
    mode.tuned[0].accel = 1e9                                  # a measured acceleration past ATC_ACCEL_R_MAX's range
    mode.axes_completed = Axis.ROLL.bit
    assert c.fw.disarm(force=True)[0]                          # saved in the mode: no refused value, no exception
    top = c.fw.params.spec("ATC_ACCEL_R_MAX").max
    assert c.fw.params["ATC_ACCEL_R_MAX"] == top and c.fw.storage.load()["ATC_ACCEL_R_MAX"] == top
