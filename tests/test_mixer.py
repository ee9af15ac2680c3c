"""The motors (AP_MotorsMatrix): ArduCopter's factors, priorities and thrust curve, and agreement with the physics."""

import math

import pytest
from test_dynamics import wrench

from autopilot.mixer import LAYOUTS, Motors, thrust_curve
from sitl.world.dynamics import ROTOR_LAYOUTS

OMEGA_MAX = 312.0


def motors(geometry="x", expo=0.65, spin_min=0.15, spin_max=0.95, spin_arm=0.10, headroom=0.2):
    m = Motors(geometry)
    m.configure(expo, spin_min, spin_max, spin_arm, headroom, OMEGA_MAX)
    return m


def test_firmware_and_physics_agree_on_every_layout():
    assert set(LAYOUTS) == set(ROTOR_LAYOUTS)
    for name in LAYOUTS:
        for a, b in zip(LAYOUTS[name], ROTOR_LAYOUTS[name]):
            assert a == pytest.approx(b)


def test_quad_x_factors_are_ardupilots():
    m = Motors("x")
    # AP_MotorsMatrix quad X after normalise_rpy_factors: motor 1 front right CCW, 2 back left CCW,
    # 3 front left CW, 4 back right CW
    assert m.roll_factor == pytest.approx((-0.5, 0.5, 0.5, -0.5))
    assert m.pitch_factor == pytest.approx((0.5, -0.5, 0.5, -0.5))
    assert m.yaw_factor == pytest.approx((0.5, 0.5, -0.5, -0.5))
    p = Motors("plus")
    assert p.roll_factor == pytest.approx((0.0, -0.5, 0.0, 0.5)) and p.pitch_factor == pytest.approx((0.5, 0, -0.5, 0))


@pytest.mark.parametrize("geometry,airframe", [("x", "table1"), ("plus", "table1_plus")])
def test_each_command_turns_the_simulated_vehicle_about_its_own_axis_only(geometry, airframe, request):
    af = request.getfixturevalue(airframe)
    m = motors(geometry)
    base = wrench(af, m.output(0.0, 0.0, 0.0, 0.5, 0.5).rotor_speed)
    for axis in range(3):
        cmd = [0.0, 0.0, 0.0]
        cmd[axis] = 0.1
        out = m.output(*cmd, 0.5, 0.5)
        assert not (out.limit_rp or out.limit_yaw or out.limit_thrust)
        _, mx, my, mz, _ = wrench(af, out.rotor_speed)
        moments = (mx, my, mz)
        assert moments[axis] > 1e-3                                   # roll right, nose up, nose right
        for other in range(3):              # the thrust curve is not exactly linear: a trace of coupling
            if other != axis:
                assert abs(moments[other] - base[1 + other]) < 0.01 * moments[axis]


def test_yaw_gives_way_first_and_roll_pitch_keep_priority():
    m = motors()
    out = m.output(0.4, 0.0, 1.0, 0.5, 0.5)                          # huge yaw demand with some roll
    assert out.limit_yaw and not out.limit_rp
    assert all(m.spin_min - 1e-9 <= a <= m.spin_max + 1e-9 for a in out.actuator)
    inverse = [_thrust_of(m, a) for a in out.actuator]
    # the roll part survives whole: left motors (2, 3) minus right motors (1, 4) = 2 x 0.4 in thrust
    assert (inverse[1] + inverse[2] - inverse[0] - inverse[3]) / 2 == pytest.approx(0.4, abs=1e-9)


def _thrust_of(m, actuator):
    """Invert thrust_to_actuator (what the mixer meant each motor to give)."""
    r = (actuator - m.spin_min) / (m.spin_max - m.spin_min)
    return (1.0 - m.expo) * r + m.expo * r * r


def test_extreme_demands_stay_in_the_spin_range_and_say_which_limit():
    m = motors()
    for cmd in [(0, 0, 0, -1.0), (5.0, -5.0, 3.0, 2.0), (-5.0, 5.0, -1.0, 0.0), (20.0, 20.0, 0.0, 0.5)]:
        out = m.output(*cmd, max(0.0, cmd[3]))
        assert all(m.spin_min - 1e-9 <= a <= m.spin_max + 1e-9 and math.isfinite(a) for a in out.actuator)
    assert m.output(0, 0, 0, 1.5, 1.5).limit_thrust == 1
    assert m.output(0, 0, 0, 0.0, 0.0).limit_thrust == -1
    assert m.output(2.0, 2.0, 0.0, 0.5, 0.5).limit_rp
    assert m.idle().actuator == (0.1,) * 4 and m.idle().rotor_speed == pytest.approx((31.2,) * 4)


def test_the_thrust_curve_linearises_a_quadratic_motor_exactly_with_expo_1():
    m = motors(expo=1.0, spin_min=0.0, spin_max=1.0, spin_arm=0.0)
    for t in (0.0, 0.1, 0.35, 0.8, 1.0):
        assert m.motor_thrust(m.actuator(t)) == pytest.approx(t, abs=1e-12)
    assert thrust_curve(0.3, 0.0) == 0.3 and thrust_curve(2.0, 0.65) == pytest.approx(1.0)
    d = motors()
    h = d.hover_throttle(0.5)
    assert d.motor_thrust(d.actuator(h)) == pytest.approx(0.5, abs=1e-9) and 0.5 < h < 0.6


def test_bad_motor_configuration_is_rejected():
    with pytest.raises(ValueError, match="geometry"):
        Motors("hexa")
    with pytest.raises(ValueError, match="MOT_SPIN"):
        motors(spin_min=0.5, spin_max=0.4)
    with pytest.raises(ValueError, match="MOT_SPIN"):
        motors(spin_arm=0.2, spin_min=0.15)
