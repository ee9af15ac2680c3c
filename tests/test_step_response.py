"""The paper's experiment: metrics checked against analytic responses, then the
closed-loop step responses against the figures the issue asks for."""

import math

import pytest

from sitl.analysis.step_response import AXES, reference_step, run_step, step_metrics
from sitl.analysis.tuning import FLOWN_TRACKING_S, GOALS, flown_goal_s
from sitl.world.airframe import load_airframe

DT = 1e-3


def first_order(tau, t_end=20.0):
    t = [i * DT for i in range(int(t_end / DT))]
    return t, [1.0 - math.exp(-ti / tau) for ti in t]


def second_order(zeta, wn, t_end=20.0):
    wd = wn * math.sqrt(1 - zeta ** 2)
    phi = math.acos(zeta)
    t = [i * DT for i in range(int(t_end / DT))]
    y = [1.0 - math.exp(-zeta * wn * ti) * math.sin(wd * ti + phi) / math.sqrt(1 - zeta ** 2) for ti in t]
    return t, y


def test_first_order_rise_and_settle_are_tau_ln9_and_tau_ln50():
    tau = 0.7
    t, y = first_order(tau)
    m = step_metrics(t, y, 0.0, 1.0)
    assert m.rise_s == pytest.approx(tau * math.log(9), abs=2 * DT)
    assert m.settle_s == pytest.approx(tau * math.log(50), abs=2 * DT)
    assert m.overshoot_pct == pytest.approx(0.0, abs=1e-6)     # (measured against the mean of the last 10 %)
    assert m.sse_pct == pytest.approx(0.0, abs=1e-6)


@pytest.mark.parametrize("zeta", [0.3, 0.5, 0.7])
def test_second_order_overshoot_and_settling_envelope(zeta):
    wn = 4.0
    t, y = second_order(zeta, wn)
    m = step_metrics(t, y, 0.0, 1.0)
    assert m.overshoot_pct == pytest.approx(100 * math.exp(-zeta * math.pi / math.sqrt(1 - zeta ** 2)), rel=1e-3)
    envelope = -math.log(0.02 * math.sqrt(1 - zeta ** 2)) / (zeta * wn)
    assert m.settle_s <= envelope + DT
    assert m.settle_s >= envelope - math.pi / (wn * math.sqrt(1 - zeta ** 2)) - DT  # within one half period


def test_metrics_scale_with_offset_and_step_sign():
    t, y = first_order(0.5)
    up = step_metrics(t, y, 0.0, 1.0)
    down = step_metrics(t, [10.0 - 2.0 * v for v in y], 10.0, -2.0)
    assert down.rise_s == pytest.approx(up.rise_s)
    assert down.settle_s == pytest.approx(up.settle_s)
    assert down.sse_pct == pytest.approx(up.sse_pct, abs=1e-9)


def test_steady_state_error_and_never_settling():
    t = [i * 0.01 for i in range(1000)]
    # settled short of the target: settled (at its final value, as stepinfo), the error apart
    m = step_metrics(t, [min(0.95, ti) for ti in t], 0.0, 1.0)
    assert m.sse_pct == pytest.approx(5.0)
    assert m.settle_s == pytest.approx(0.95 * 0.98, abs=0.011) and m.overshoot_pct == 0.0
    # still swinging at the end: never settled
    m = step_metrics(t, [1.0 + 0.1 * math.cos(2.0 * math.pi * ti) for ti in t], 0.0, 1.0)
    assert math.isinf(m.settle_s) and m.overshoot_pct == pytest.approx(10.0, abs=0.5)
    # short of half the step: not answered, measured against the step
    m = step_metrics(t, [0.5] * len(t), 0.0, 1.0)
    assert math.isinf(m.rise_s) and math.isinf(m.settle_s) and m.sse_pct == pytest.approx(50.0)
    with pytest.raises(ValueError):
        step_metrics(t, t, 0.0, 0.0)


# --- closed loop -------------------------------------------------------------------------

LIMITS = {"altitude": 2.0, "x": 3.0, "y": 3.0, "heading": 1.5}   # settling [s]: the flight goals


@pytest.fixture(scope="module")
def nominal_runs():
    return {axis: run_step(axis) for axis in AXES}


@pytest.mark.parametrize("axis", AXES)
def test_default_gains_meet_the_targets(axis, nominal_runs):
    run = nominal_runs[axis]
    m = run.metrics
    assert m.settle_s <= LIMITS[axis]
    assert m.overshoot_pct <= 5.0
    assert m.sse_pct < 1.0
    af = load_airframe()
    assert af.rotor_speed_min <= run.rotor_min and run.rotor_max <= af.rotor_speed_max
    assert run.saturated_steps <= 0.005 * len(run.t)            # the tuner's goal: a limit <= 0.5 % of the time


def test_guideds_reference_alone_passes_a_1_m_target_and_comes_back_as_arducopters():
    """The shaped path of a GUIDED position target 1 m off (no vehicle): AP_Math's shape_pos_vel_accel, whose
    speed loop is twice as fast as its position loop, passes the target by 4.3 % and settles into the 2 %
    band in ~4.4 s -- ArduCopter 4.7 SITL's logged target (PSCE): 4.2-4.4 % past at 3.4 s -- and no vehicle
    that follows it settles sooner, so the flown x and y steps are held to it (tuning.flown_goal_s); the
    vertical one is not jerk-limited and ends in an exponential tail."""
    for axis in ("x", "y"):
        ref = reference_step(axis)
        assert ref is not None and 4.0 <= ref.overshoot_pct <= 4.6 and 4.1 <= ref.settle_s <= 4.6, ref
        assert flown_goal_s(axis, ref) == pytest.approx(ref.settle_s + FLOWN_TRACKING_S)
        assert GOALS[f"{axis} flown"] == flown_goal_s(axis, ref)             # (the tuner's goal)
    up = reference_step("altitude")
    assert up is not None and up.overshoot_pct == 0.0 and flown_goal_s("altitude", up) == LIMITS["altitude"]
    assert reference_step("heading") is None and flown_goal_s("heading", None) == LIMITS["heading"]


@pytest.mark.parametrize("axis", AXES)
def test_the_steps_flown_as_users_command_them_meet_the_targets(axis):
    """A GUIDED position target 1 m from the estimate (what SET_POSITION_TARGET_LOCAL_NED does), through
    GUIDED's jerk-limited shaping, on the default sensors and navigation filter, measured on the estimate
    (LOCAL_POSITION_NED): within 5 % overshoot (the unshaped path of before overshot x and y by 18 %,
    ArduCopter's default tune 4.5 %, its reference alone 4.3 %), the truth's overshoot too, and settled
    within FLOWN_TRACKING_S of the reference (x, y) or Table 2's goals (altitude, heading)."""
    run = run_step(axis, flown=True)
    m = run.metrics
    assert m.settle_s <= flown_goal_s(axis, reference_step(axis))
    assert m.overshoot_pct <= 5.0 and run.truth is not None and run.truth.overshoot_pct <= 5.0
    assert m.sse_pct < 1.0 and run.truth.sse_pct < 2.5           # (the truth: within the GPS's 1 cm steps)


def test_we_beat_the_paper(nominal_runs):
    from sitl.analysis.step_response import PAPER_TABLE2
    for axis, run in nominal_runs.items():
        assert run.metrics.settle_s < PAPER_TABLE2[axis]["settle_s"]
        assert run.metrics.overshoot_pct < PAPER_TABLE2[axis]["overshoot_pct"]


def _variants():
    base = load_airframe()
    inertia = lambda k: dict(inertia_xx=base.inertia_xx * k, inertia_yy=base.inertia_yy * k,  # noqa: E731
                             inertia_zz=base.inertia_zz * k)
    return {
        "mass+20%": (base.replace(mass=base.mass * 1.2), base),
        "mass-20%": (base.replace(mass=base.mass * 0.8), base),
        "inertia+20%": (base.replace(**inertia(1.2)), base),
        "inertia-20%": (base.replace(**inertia(0.8)), base),
        "plus": (load_airframe("table1_plus"), None),
    }


@pytest.mark.parametrize("variant", list(_variants()))
@pytest.mark.parametrize("axis", AXES)
def test_defaults_stay_stable_on_perturbed_vehicles(variant, axis):
    """Firmware configured for the nominal airframe flies a vehicle 20 % off (or the plus frame)."""
    airframe, firmware_airframe = _variants()[variant]
    run = run_step(axis, airframe, firmware_airframe=firmware_airframe)
    m = run.metrics
    assert m.settle_s <= 1.5 * LIMITS[axis]
    assert m.sse_pct < 1.0
    assert airframe.rotor_speed_min <= run.rotor_min and run.rotor_max <= airframe.rotor_speed_max


def test_paper_fidelity_flies_too():
    run = run_step("x", load_airframe().replace(fidelity="paper"))
    assert run.metrics.settle_s <= LIMITS["x"] and run.metrics.overshoot_pct <= 5.0
