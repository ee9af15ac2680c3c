"""The fuzz suite: every message of the dialect with random and extreme values, mutated frames and
noise, into a flying vehicle in lockstep.  The loop must live and keep its rate, the state must stay finite,
no handler may fail internally, and nothing stored may change unless an accepted change was acknowledged.
``tools/fuzz.py`` runs the same at 10^6 frames."""

import time

import pytest
from mavclient import Client
from pymavlink.dialects.v20 import ardupilotmega as mavlink

from autopilot.hal import MemoryStorage
from autopilot.mavlink.commands import COMMANDS
from sitl.analysis.fuzzing import Fuzzer, _finite, _stored, fuzz_lockstep, unexplained_change
from sitl.app.harness import Harness


def assert_clean(report):
    assert report.problems == []
    assert report.internal_errors == 0 and report.build_errors == 0
    assert report.heartbeats >= int(report.sim_s) - 1           # 1 Hz of simulated time throughout
    assert report.messages > report.frames / 2                   # the fuzzer reached the handlers


@pytest.mark.parametrize("seed", [1, 2, 3, 4])
def test_fuzzed_frames_into_a_flying_vehicle(seed):
    assert_clean(fuzz_lockstep(seed, 12_000))


def test_fuzzed_frames_into_a_vehicle_on_the_ground():
    assert_clean(fuzz_lockstep(11, 12_000, fly=False))


def test_every_message_of_the_dialect_with_extreme_values():
    storage = MemoryStorage()
    c = Client(Harness(storage=storage, unix_epoch_us=int(time.time() * 1e6)))
    c.link.signing_exempt = True
    fz = Fuzzer(7, sysid=1, commands=COMMANDS, param_names=c.fw.params.names())
    for cls in fz.classes:
        for _ in range(4):
            msg = fz.message(cls)
            before = _stored(storage)
            c.link.deliver(fz.frame(msg))
            assert unexplained_change(before, _stored(storage), [msg], c.step(1)) is None
    assert c.fw.gcs.internal_errors == 0 and c.fw.gcs.build_errors == 0
    assert _finite(c.h)


def test_the_checker_catches_an_unacknowledged_change():
    """The fuzz suite's own check must be able to fail."""
    before = ({"A": 1.0}, "{}", None)
    assert unexplained_change(before, ({"A": 2.0}, "{}", None), [], []) is not None
    assert unexplained_change(before, ({"A": 1.0}, "{'0': []}", None), [], []) is not None


def test_every_parameter_at_the_ends_of_its_type_by_param_set_into_a_flying_vehicle():
    """ArduCopter stores any finite PARAM_SET (an integer clamped to its type, the documented range only
    metadata), so every subsystem must take every such value: set each parameter to the ends of its type
    (floats to +-3e38) and to 0 over MAVLink in flight, with the streams on, then back; nothing may fail inside, the
    state stays finite, the loop runs on and each value is echoed."""
    from autopilot.params import _INT_RANGES

    c = Client()
    c.send(mavlink.MAVLink_request_data_stream_message(1, 1, 0, 10, 1))
    c.command_long(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.command_long(mavlink.MAV_CMD_NAV_TAKEOFF, p7=10)
    c.run(6.0)
    params = c.fw.params
    for name in params.names():
        spec = params.spec(name)
        lo, hi = _INT_RANGES[spec.type] if spec.is_integer else (-3e38, 3e38)
        default = params[name]
        for value in (lo, 0, hi, default):
            c.send(mavlink.MAVLink_param_set_message(1, 1, name.encode(), float(value), spec.mav_type))
            t0 = c.fw.time_us
            echoes = [m for m in c.step(40) if m.get_type() == "PARAM_VALUE" and m.param_id == name]
            assert c.fw.time_us > t0
            assert echoes, f"{name} = {value}: no echo"
        assert params[name] == default, name
        assert c.fw.gcs.internal_errors == 0 and c.fw.gcs.build_errors == 0, name
        assert _finite(c.h), f"{name}: the state is not finite"
