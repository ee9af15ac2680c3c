"""The one rotation module: Euler <-> quaternion <-> R_ned_frd agree with each other and with the frames."""

import math
import random

import pytest

from autopilot.rotation import dcm_ned_frd, euler_to_quat, frd_to_ned, ned_to_frd, quat_to_euler


def _angles(rng):
    return rng.uniform(-math.pi, math.pi), rng.uniform(-1.5, 1.5), rng.uniform(-math.pi, math.pi)


def test_euler_quaternion_round_trip_and_unit_norm():
    rng = random.Random(7)
    for _ in range(500):
        roll, pitch, yaw = _angles(rng)
        q = euler_to_quat(roll, pitch, yaw)
        assert math.fsum(c * c for c in q) == pytest.approx(1.0, abs=1e-12)
        assert quat_to_euler(*q) == pytest.approx((roll, pitch, yaw), abs=1e-9)


def test_the_matrix_is_a_rotation_and_its_transpose_undoes_it():
    rng = random.Random(8)
    for _ in range(200):
        r = dcm_ned_frd(*_angles(rng))
        for i in range(3):
            for j in range(3):
                dot = sum(r[i][k] * r[j][k] for k in range(3))
                assert dot == pytest.approx(1.0 if i == j else 0.0, abs=1e-12)
        v = (rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5))
        assert ned_to_frd(r, frd_to_ned(r, v)) == pytest.approx(v, abs=1e-12)


def test_frames_and_signs():
    # nose 90 deg right (yaw east): body forward is east
    assert frd_to_ned(dcm_ned_frd(0.0, 0.0, math.pi / 2), (1.0, 0.0, 0.0)) == pytest.approx((0.0, 1.0, 0.0), abs=1e-12)
    # nose up 30 deg: body forward points up (negative down)
    fwd = frd_to_ned(dcm_ned_frd(0.0, math.radians(30), 0.0), (1.0, 0.0, 0.0))
    assert fwd == pytest.approx((math.cos(math.radians(30)), 0.0, -0.5), abs=1e-12)
    # rolled right 90 deg: body right points down
    assert frd_to_ned(dcm_ned_frd(math.pi / 2, 0.0, 0.0), (0.0, 1.0, 0.0)) == pytest.approx((0.0, 0.0, 1.0), abs=1e-12)
    # the quaternion of a yaw is about the z axis
    w, x, y, z = euler_to_quat(0.0, 0.0, math.pi / 2)
    assert (w, x, y, z) == pytest.approx((math.cos(math.pi / 4), 0.0, 0.0, math.sin(math.pi / 4)))
