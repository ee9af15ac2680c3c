import math

import numpy as np
import pytest

from autopilot.mixer import LAYOUTS, Mixer, allocation_matrix
from sitl.rotors import ROTOR_LAYOUTS, RotorSet

KF, KM = 3.13e-5, 7.5e-7


def test_firmware_and_physics_agree_on_every_layout():
    assert set(LAYOUTS) == set(ROTOR_LAYOUTS)
    for name in LAYOUTS:
        for a, b in zip(LAYOUTS[name], ROTOR_LAYOUTS[name]):
            assert a == pytest.approx(b)


def test_plus_allocation_is_equation_24_and_its_inverse_is_25():
    a = np.array(allocation_matrix("plus", KF, KM))
    expected_24 = np.array([[KF, KF, KF, KF], [0, -KF, 0, KF], [KF, 0, -KF, 0], [KM, -KM, KM, -KM]])
    assert a == pytest.approx(expected_24)
    f, m = 1 / (4 * KF), 1 / (4 * KM)
    h = 1 / (2 * KF)
    expected_25 = np.array([[f, 0, h, m], [f, -h, 0, -m], [f, 0, -h, m], [f, h, 0, -m]])
    inv = np.array(Mixer("plus", KF, KM, 0.0, 1000.0).inverse_matrix())
    assert inv == pytest.approx(expected_25, rel=1e-12)


@pytest.mark.parametrize("geometry,airframe", [("x", "table1"), ("plus", "table1_plus")])
def test_round_trip_physics_24_after_mixer_25_is_identity(geometry, airframe, request):
    af = request.getfixturevalue(airframe)
    mixer = Mixer(geometry, af.thrust_coefficient, af.moment_coefficient, 0.0, 1e4)
    rotors = RotorSet(af)
    for u in [(6.0, 0.0, 0.0, 0.0), (6.0, 0.3, -0.2, 0.01), (4.0, -0.5, 0.4, -0.02)]:
        out = mixer.mix(*u)
        assert not (out.limit_rp or out.limit_yaw or out.limit_thrust)
        thrust, mx, my, mz, _ = rotors.wrench(out.rotor_speed)
        l = af.arm_length
        assert (thrust, mx / l, my / l, mz) == pytest.approx(u, abs=1e-12)


def test_x_geometry_arms_contribute_l_over_sqrt2():
    a = allocation_matrix("x", KF, KM)
    for row in (a[1], a[2]):
        assert [abs(v) for v in row] == pytest.approx([KF / math.sqrt(2)] * 4)
    # ArduCopter quad-X: motors 1 and 2 spin CCW (positive yaw moment), 3 and 4 CW
    assert [math.copysign(1, v) for v in a[3]] == [1, 1, -1, -1]


def test_yaw_gives_way_first_and_roll_pitch_keep_priority():
    mixer = Mixer("x", KF, KM, 40.0, 312.0)
    hover = 0.62 * 9.81
    out = mixer.mix(hover, 0.4, 0.0, 0.5)              # huge yaw demand with some roll
    assert out.limit_yaw and not out.limit_rp
    w = out.rotor_speed
    assert all(40.0 - 1e-9 <= v <= 312.0 + 1e-9 for v in w)
    # the roll part survives: right rotors (1, 4) vs left rotors (2, 3) still differ as demanded
    rotors_roll = KF / math.sqrt(2) * (-w[0] ** 2 + w[1] ** 2 + w[2] ** 2 - w[3] ** 2)
    assert rotors_roll == pytest.approx(0.4, rel=1e-6)


def test_extreme_demands_never_leave_the_limits_or_root_a_negative():
    mixer = Mixer("plus", KF, KM, 40.0, 312.0)
    for u in [(-10.0, 0, 0, 0), (100.0, 50.0, -50.0, 10.0), (0.0, -5.0, 5.0, -1.0), (6.0, 20.0, 20.0, 0.0)]:
        out = mixer.mix(*u)
        assert all(40.0 - 1e-9 <= v <= 312.0 + 1e-9 and math.isfinite(v) for v in out.rotor_speed)
    assert mixer.mix(100.0, 0, 0, 0).limit_thrust == 1
    assert mixer.mix(-10.0, 0, 0, 0).limit_thrust == -1
    assert mixer.mix(6.0, 20.0, 20.0, 0.0).limit_rp


def test_bad_mixer_configuration_is_rejected():
    with pytest.raises(ValueError, match="geometry"):
        Mixer("hexa", KF, KM, 0, 100)
    with pytest.raises(ValueError, match="limits"):
        Mixer("x", KF, KM, 100, 50)
