import math

import pytest

from autopilot.pid import PID


def test_proportional_integral_feedforward_terms():
    pid = PID(kp=2.0, ki=1.0, ff=0.5)
    out = pid.update(1.0, 0.0, 0.1)
    assert out == pytest.approx(2.0 * 1.0 + 1.0 * 1.0 * 0.1 + 0.5 * 1.0)


def test_derivative_is_on_measurement_so_a_target_step_does_not_kick():
    pid = PID(kd=1.0)
    pid.update(0.0, 0.0, 0.01)
    assert pid.update(10.0, 0.0, 0.01) == 0.0            # target jumped, measurement did not
    out = pid.update(10.0, 0.1, 0.01)                     # measurement rising -> negative D
    assert out == pytest.approx(-10.0)


def test_derivative_low_pass_smooths_a_measurement_step():
    raw, filt = PID(kd=1.0), PID(kd=1.0, d_cutoff_hz=5.0)
    for p in (raw, filt):
        p.update(0.0, 0.0, 0.01)
    assert abs(filt.update(0.0, 1.0, 0.01)) < abs(raw.update(0.0, 1.0, 0.01)) / 3


def test_integrator_limit():
    pid = PID(ki=10.0, imax=0.5)
    for _ in range(100):
        pid.update(1.0, 0.0, 0.1)
    assert pid.integrator == pytest.approx(0.5)


def test_anti_windup_stops_integration_while_output_saturates():
    pid = PID(kp=1.0, ki=1.0, out_max=1.0)
    for _ in range(1000):
        out = pid.update(5.0, 0.0, 0.01)
    assert out == 1.0 and pid.saturated
    assert pid.integrator == pytest.approx(0.0)           # P alone saturates: nothing wound up
    # an external limit (downstream saturation) lets the integrator only shrink
    pid2 = PID(ki=1.0)
    pid2.update(1.0, 0.0, 0.5)
    held = pid2.integrator
    pid2.update(1.0, 0.0, 0.5, limit=True)
    assert pid2.integrator == held
    pid2.update(-1.0, 0.0, 0.5, limit=True)
    assert pid2.integrator < held


def test_recovers_from_saturation_without_windup():
    pid = PID(kp=0.1, ki=5.0, out_min=-1.0, out_max=1.0)
    for _ in range(500):
        pid.update(10.0, 0.0, 0.01)
    # once the error reverses the output leaves saturation immediately
    assert pid.update(-1.0, 0.0, 0.01) < 1.0


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_inputs_hold_the_last_good_output(bad):
    pid = PID(kp=1.0, ki=1.0, kd=0.1)
    good = pid.update(1.0, 0.2, 0.01)
    state = (pid.integrator, pid.derivative)
    assert pid.update(bad, 0.2, 0.01) == good
    assert pid.update(1.0, bad, 0.01) == good
    assert pid.update(1.0, 0.2, bad) == good
    assert pid.update(1.0, 0.2, 0.0) == good
    assert (pid.integrator, pid.derivative) == state


def test_gain_validation():
    with pytest.raises(ValueError):
        PID(kp=math.nan)
    with pytest.raises(ValueError):
        PID(imax=-1.0)
    with pytest.raises(ValueError):
        PID(out_min=1.0, out_max=0.0)
