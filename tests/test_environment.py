"""The simulated air: steady wind and seeded gusts (SIM_WIND_*), and the vehicle holding position in it."""

import math

import numpy as np
import pytest

from sitl import Simulator
from sitl.world.environment import Wind


def test_wind_direction_is_where_it_comes_from():
    w = Wind()
    w.configure(5.0, 180.0, 0.0)                       # a southerly: blows north
    assert w.step(0.0025) == pytest.approx((5.0, 0.0, 0.0), abs=1e-12)
    w.configure(5.0, 270.0, 0.0)                       # a westerly: blows east
    assert w.step(0.0025) == pytest.approx((0.0, 5.0, 0.0), abs=1e-12)
    w.configure(-5.0, 180.0, 0.0)                      # as SITL's SIM_WIND_SPD: negative blows the other way
    assert w.step(0.0025) == pytest.approx((-5.0, 0.0, 0.0), abs=1e-12)
    with pytest.raises(ValueError, match="finite"):
        w.configure(math.nan, 0.0, 0.0)


def test_gusts_have_the_asked_strength_and_repeat_with_the_seed():
    def samples(seed):
        w = Wind(np.random.default_rng(seed))
        w.configure(0.0, 0.0, 2.0)
        return np.array([w.step(0.0025) for _ in range(400 * 600)])      # 10 simulated minutes
    a = samples(1)
    assert a[:, :2].std(axis=0) == pytest.approx([2.0, 2.0], rel=0.25)
    assert a[:, 2].std() == pytest.approx(1.0, rel=0.25)
    assert abs(a.mean()) < 0.5
    lag = 400                                                            # 1 s apart: correlated, not equal
    r = np.corrcoef(a[:-lag, 0], a[lag:, 0])[0, 1]
    assert r == pytest.approx(math.exp(-1.0 / 2.0), abs=0.15)
    assert np.array_equal(a, samples(1)) and not np.array_equal(a, samples(2))


def test_a_hovering_vehicle_leans_into_a_steady_wind_and_holds_its_position():
    sim = Simulator()
    sim.set_mode("GUIDED")
    sim.arm()
    sim.takeoff(10.0)
    sim.run(8.0)
    sim.set_param("SIM_WIND_SPD", 8.0)                 # set in flight, like PARAM_SET from a script
    sim.set_param("SIM_WIND_DIR", 270.0)               # from the west: pushes the vehicle east
    sim.run(3.0)
    pushed = sim.state.y
    sim.run(30.0)
    s = sim.state
    af = sim.airframe
    expected_roll = -math.atan(af.drag_translational[1] * 8.0 / (af.mass * af.gravity))   # lean west
    assert pushed > 0.05                                # it was blown east at first ...
    assert abs(s.y) < 0.1 and abs(s.x) < 0.1            # ... and the position loop took it back
    assert s.phi == pytest.approx(expected_roll, abs=math.radians(0.5))
    assert abs(s.vy) < 0.02


def test_in_gusts_the_vehicle_stays_near_its_hover_point_and_runs_repeat():
    def fly():
        sim = Simulator(params={"SIM_WIND_SPD": 3.0, "SIM_WIND_TURB": 1.5})
        sim.set_mode("GUIDED")
        sim.arm()
        sim.takeoff(10.0)
        sim.run(8.0)
        worst = 0.0
        for _ in range(60):
            sim.run(0.5)
            worst = max(worst, math.hypot(sim.state.x, sim.state.y))
        return worst, sim.state
    worst, state = fly()
    assert 0.02 < worst < 1.5
    assert fly()[1] == state                            # seeded gusts: the same flight bit for bit
