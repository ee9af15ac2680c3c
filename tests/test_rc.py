"""RC input: sticks from PWM with trim, dead zone and range; overrides and their timeouts; the throttle."""

import pytest

from autopilot.params import ParameterRegistry
from autopilot.rc import RCInput, SwitchDebounce


@pytest.fixture
def params():
    return ParameterRegistry.from_defaults()


def frame(**pwm):
    channels = [1500] * 8
    channels[2] = 1000
    for ch, v in pwm.items():
        channels[int(ch[2:]) - 1] = v
    return tuple(channels)


def test_sticks_map_pwm_to_minus_one_one_with_the_dead_zone(params):
    rc = RCInput()
    assert rc.stick(params, "roll") == 0.0 and not rc.present()            # nothing received yet
    rc.receive(frame(ch1=2000, ch2=1000, ch4=1510), 0)
    assert rc.present() and rc.ever_seen
    assert rc.stick(params, "roll") == pytest.approx(1.0)
    assert rc.stick(params, "pitch") == pytest.approx(-1.0)
    assert rc.stick(params, "yaw") == 0.0                                  # within RC4_DZ of trim
    rc.receive(frame(ch1=1750), 1)
    half = (1750 - params["RC1_TRIM"] - params["RC1_DZ"]) / (params["RC1_MAX"] - params["RC1_TRIM"] - params["RC1_DZ"])
    assert rc.stick(params, "roll") == pytest.approx(half)


def test_the_throttle_and_whether_it_is_raised(params):
    rc = RCInput()
    rc.receive(frame(ch3=1000), 0)
    assert rc.stick(params, "throttle") == 0.0 and not rc.throttle_raised(params)
    rc.receive(frame(ch3=1500), 1)
    assert 0.4 < rc.stick(params, "throttle") < 0.6 and rc.throttle_raised(params)


def test_an_override_wins_until_it_times_out_and_out_of_range_pwm_is_no_input(params):
    rc = RCInput()
    rc.receive(frame(ch1=1500), 0)
    rc.override([1900] + [0] * 7, 0, 1_000_000)
    rc.update(500_000)
    assert rc.channel_pwm(params, 1) == 1900 and rc.overridden
    rc.update(1_500_001)
    assert rc.channel_pwm(params, 1) == 1500                               # back to the receiver
    rc.receive(frame(ch1=3000), 2_000_000)                                  # not a PWM: the channel is silent
    assert rc.channel_pwm(params, 1) == int(params["RC1_TRIM"])


def test_a_switch_position_counts_once_it_has_held():
    d = SwitchDebounce()
    times = range(0, 400_000, 20_000)
    results = [d.settled(3, t) for t in times]
    assert results.count(True) == 1                                        # acted on once
    assert times[results.index(True)] == 200_000 and d.position == 3       # after SWITCH_DEBOUNCE_TIME_MS
    assert not d.settled(4, 400_000) and not d.settled(3, 420_000)         # a bounce back: nothing new
    assert not d.settled(4, 440_000) and d.settled(4, 640_000)             # a new position waits again
