"""sitl/core/batch.py: N vehicles on the flight core, each flying the flight it would fly alone."""

import dataclasses

import numpy as np
import pytest

from autopilot import core
from sitl.app.harness import Harness
from sitl.core import flightcore, jit
from sitl.core.batch import Batch
from sitl.world.airframe import load_airframe


def _harness_flight(start, target, yaw, seconds=3.0, airframe=None, params=None):
    """The harness in GUIDED with a raw position target given after a second of hover (advance()'s chunks), on
    the simulator's state and an unsagging battery, as a batch flies (AHRS_EKF_TYPE 10)."""
    h = Harness(airframe)
    h.params.update({"AHRS_EKF_TYPE": 10, "SIM_BATT_RESIST": 0.0, **(params or {})})    # (a stiff battery)
    h.start_hover(start)
    for second in range(int(seconds)):
        if second == 1:
            h.firmware.set_position_target(target, yaw)
        end = h.time_us + 1_000_000
        while h.time_us < end:
            h.advance(min(4, (end - h.time_us) // h.period_us))
    return h


def _batch_flight(b: Batch, targets, yaws, seconds=3.0):
    for second in range(int(seconds)):
        if second == 1:
            b.set_targets(targets, yaws)
        b.run(1.0)


@pytest.mark.parametrize("compiled", [False, True])
def test_a_batch_of_one_flies_the_harness_flight_bit_for_bit(compiled, monkeypatch):
    jit.start_compiling(wait=True)
    h = _harness_flight((0.0, 0.0, -10.0), (4.0, -2.0, -12.0), 0.7)
    if not compiled:
        monkeypatch.setattr(flightcore, "compiled", {})
    b = Batch(1, compiled=compiled)
    _batch_flight(b, [(4.0, -2.0, -12.0)], 0.7)
    assert b.state(0) == tuple(h.vehicle.state)
    assert tuple(b.rotor_speeds[0]) == h.vehicle.rotor_speed
    assert abs(b.positions_ned[0, 0] - 4.0) < 1.0          # it flew there (2 s after the step)


def test_each_vehicle_of_a_batch_flies_its_own_flight():
    heavy = dataclasses.replace(load_airframe(), mass=load_airframe().mass * 1.2)
    starts = [(0.0, 0.0, -10.0), (3.0, 1.0, -8.0), (0.0, 0.0, -10.0)]
    targets = [(4.0, -2.0, -12.0), (0.0, 5.0, -8.0), (-3.0, 0.0, -10.0)]
    yaws = [0.7, -2.0, 3.0]
    airframes = [load_airframe(), load_airframe(), heavy]
    params = [{}, {"PSC_POSXY_P": 0.8}, {}]
    b = Batch(3, airframes=airframes, params=params, positions=starts, yaws=[0.0, 0.0, 0.0])
    _batch_flight(b, targets, yaws)
    for i in range(3):
        h = _harness_flight(starts[i], targets[i], yaws[i], airframe=airframes[i], params=params[i])
        assert b.state(i) == tuple(h.vehicle.state), i
    assert not b.failed.any()


def test_a_vehicle_that_blows_up_is_frozen_and_flagged():
    b = Batch(2)
    b.S[1, 7] = np.nan
    b.run(0.5)
    assert b.failed.tolist() == [False, True]
    assert np.isfinite(b.S[0]).all() and abs(b.positions_ned[0, 2] + 10.0) < 0.05


def test_bad_batch_arguments_are_refused():
    with pytest.raises(ValueError):
        Batch(0)
    with pytest.raises(ValueError):
        Batch(2, positions=[(0.0, 0.0, 1.0)] * 2)        # under ground
    with pytest.raises(ValueError):
        Batch(2, params=[{}])                           # one dict for two vehicles
    with pytest.raises(ValueError):
        Batch(2, params={"NO_SUCH_PARAM": 1.0})
    with pytest.raises(ValueError):
        Batch(2, params={"PSC_POSXY_P": float("nan")})
    b = Batch(2)
    with pytest.raises(ValueError):
        b.set_targets([(np.inf, 0.0, -10.0)] * 2)
    assert (b.G[:, core.G_POS_T:core.G_POS_T + 3] == [0.0, 0.0, -10.0]).all()    # nothing changed


def test_a_sensed_batch_of_one_flies_the_harness_flight_on_its_sensors_and_filter():
    """With ``sensors`` a vehicle has the harness's sensors (their noise from the same generator) and flies on
    the navigation filter: the harness's default flight (to a few millimetres: the harness's firmware also
    runs its Python tasks on the readings, which the batch leaves out)."""
    from sitl.app.harness import SENSOR_STREAM

    h = Harness()
    h.params.update({"SIM_BATT_RESIST": 0.0})
    h.start_hover((0.0, 0.0, -10.0))
    for second in range(3):
        if second == 1:
            h.firmware.set_position_target((4.0, -2.0, -12.0), 0.7)
        end = h.time_us + 1_000_000
        while h.time_us < end:
            h.advance(min(4, (end - h.time_us) // h.period_us))
    b = Batch(1, sensors=True, seeds=[[0, SENSOR_STREAM]])
    assert b.G[0, core.G_EKF_TYPE] != core.EKF_TYPE_SIM
    _batch_flight(b, [(4.0, -2.0, -12.0)], 0.7)
    s, hs = b.state(0), h.vehicle.state
    assert np.allclose((s.x, s.y, s.z), (hs.x, hs.y, hs.z), atol=0.005)
    quiet = Batch(1)                                        # the noise-free flight is further off
    _batch_flight(quiet, [(4.0, -2.0, -12.0)], 0.7)
    q = quiet.state(0)
    assert abs(q.x - hs.x) + abs(q.y - hs.y) + abs(q.z - hs.z) > abs(s.x - hs.x) + abs(s.y - hs.y) + abs(s.z - hs.z)


def test_gusts_shake_each_vehicle_with_its_own_seed_and_the_same_seed_repeats():
    runs = []
    for seeds in ([1, 2], [1, 3]):
        b = Batch(2, turbulence=[2.0, 2.0], winds_ned=[(3.0, 0.0, 0.0)] * 2, seeds=seeds)
        b.run(2.0)
        runs.append(b.positions_ned)
    assert (runs[0][0] == runs[1][0]).all() and (runs[0][1] != runs[1][1]).any()    # vehicle 0: seed 1 both times
    assert 0.01 < np.abs(runs[0][0] - (0.0, 0.0, -10.0)).max() < 2.0                   # pushed about, still holding
    with pytest.raises(ValueError):
        Batch(2, turbulence=[-1.0, 0.0])
