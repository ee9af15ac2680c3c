"""The simulated sensors' arithmetic (sitl.world.sensorkernel)."""

import math

import pytest

from sitl.world.sensorkernel import ubx_integer


def test_ubx_integers_truncate_towards_zero_and_pass_what_no_integer_holds():
    assert ubx_integer(-35.36326149, 1e7) == pytest.approx(-35.3632614, abs=1e-12)       # towards zero: up
    assert ubx_integer(149.16523019, 1e7) == pytest.approx(149.1652301, abs=1e-12)       # ... and down
    assert ubx_integer(0.0129, 1e3) == pytest.approx(0.012) and ubx_integer(-0.0129, 1e3) == pytest.approx(-0.012)
    for odd in (math.inf, -math.inf, 1e300):
        assert ubx_integer(odd, 1e7) == odd
    assert math.isnan(ubx_integer(math.nan, 1e7))
