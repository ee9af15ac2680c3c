import math

import pytest

from autopilot.mixer import Motors
from sitl.world import dynamics
from sitl.world.airframe import AirframeError, load_airframe
from sitl.world.dynamics import S_ROTOR, STATE_LEN, U_LEN, U_MOTOR, U_SUPPLY, State
from sitl.world.vehicle import Vehicle

FIDELITIES = ["rigid_body", "paper"]


def wrench(af, speeds) -> tuple:
    """(thrust, M_x, M_y, M_z, Omega_r) of the airframe's rotors at these speeds (sitl.world.dynamics.rotor_wrench)."""
    s = [0.0] * STATE_LEN
    s[S_ROTOR:S_ROTOR + 4] = speeds
    u = [0.0] * U_LEN
    u[U_MOTOR:U_MOTOR + 4] = [1.0] * 4
    u[U_SUPPLY] = 1.0
    return dynamics.rotor_wrench(s, u, dynamics.coefficients(af).tolist())


def derivatives(af, state: State, w) -> tuple:
    """dX/dt of the airframe's fidelity at ``state`` under the wrench ``w`` (no wind)."""
    st = state
    return dynamics.derivatives(st.phi, st.p, st.theta, st.q, st.psi, st.r, st.vx, st.vy, st.vz, *w, 0.0, 0.0, 0.0,
                                dynamics.coefficients(af).tolist())


def test_table1_values_exactly(table1, table1_plus):
    for af in (table1, table1_plus):
        assert (af.inertia_xx, af.inertia_yy, af.inertia_zz) == (0.01, 0.01, 0.01)
        assert (af.mass, af.arm_length, af.rotor_inertia) == (0.62, 0.187, 6e-5)
        assert (af.thrust_coefficient, af.moment_coefficient) == (3.13e-5, 7.5e-7)
        assert af.drag_translational == (0.1, 0.1, 0.15)
        assert af.drag_rotational_as_printed == (0.1, 0.0, 0.15)
        assert (af.motor_resistance, af.motor_torque_constant) == (0.6, 5.2)
    assert (table1.geometry, table1_plus.geometry) == ("x", "plus")
    assert table1.thrust_to_weight == pytest.approx(2.52, abs=0.01)     # (rotor_speed_max: not in Table 1)


def test_airframe_errors_name_file_and_key(tmp_path):
    bad = tmp_path / "bad.yaml"
    from autopilot.params import shipped_data
    bad.write_text((shipped_data() / "airframes" / "table1_x.yaml").read_text()
                   .replace("mass: {value: 0.62", "mass: {value: -1"))
    with pytest.raises(AirframeError, match=r"bad\.yaml: mass"):
        load_airframe(bad)
    with pytest.raises(AirframeError, match="geometry"):
        load_airframe().replace(geometry="hexa")
    with pytest.raises(AirframeError, match="no such airframe"):
        load_airframe("nonexistent")


@pytest.mark.parametrize("fidelity", FIDELITIES)
@pytest.mark.parametrize("geometry", ["x", "plus"])
def test_hover_speed_gives_zero_acceleration(fidelity, geometry, table1):
    af = table1.replace(fidelity=fidelity, geometry=geometry)
    w = math.sqrt(af.mass * af.gravity / (4 * af.thrust_coefficient))
    assert w == pytest.approx(af.hover_rotor_speed)
    d = derivatives(af, State(z=-10.0), wrench(af, (w,) * 4))
    assert d == pytest.approx((0.0,) * 12, abs=1e-12)


@pytest.mark.parametrize("fidelity", FIDELITIES)
@pytest.mark.parametrize("geometry", ["x", "plus"])
def test_positive_roll_pitch_yaw_commands_give_positive_roll_pitch_yaw_acceleration(fidelity, geometry, table1):
    """Firmware motors -> physics rotors -> dynamics: the sign of every control channel."""
    af = table1.replace(fidelity=fidelity, geometry=geometry)
    motors = Motors(geometry)
    motors.configure(1.0, 0.0, 1.0, 0.0, 0.2, af.rotor_speed_max)      # a thrust curve exact for these rotors
    for channel, index in ((0, 1), (1, 3), (2, 5)):        # roll -> p_dot, pitch -> q_dot, yaw -> r_dot
        cmd = [0.0, 0.0, 0.0]
        cmd[channel] = 0.05
        d = derivatives(af, State(z=-10.0), wrench(af, motors.output(*cmd, 0.5, 0.5).rotor_speed))
        assert d[index] > 0.0
        others = [d[i] for i in (1, 3, 5) if i != index]
        assert others == pytest.approx([0.0, 0.0], abs=1e-9)


def test_free_fall_without_drag_is_exact(table1):
    af = table1.replace(drag_translational=(0.0, 0.0, 0.0))
    v = Vehicle(af, State(z=-1000.0))
    for _ in range(400):
        v.step((0.0,) * 4, 0.0025)
    assert v.state.vz == pytest.approx(af.gravity * 1.0, rel=1e-12)
    assert v.state.z == pytest.approx(-1000.0 + 0.5 * af.gravity, rel=1e-12)


@pytest.mark.parametrize("fidelity,expected", [("rigid_body", 0.62 * 9.81 / 0.15), ("paper", 9.81 / 0.15)])
def test_drag_limits_the_fall_to_terminal_velocity(fidelity, expected, table1):
    """rigid_body: v = m g / k_t (drag divided by mass); paper: v = g / k_t, as (46) is printed."""
    v = Vehicle(table1.replace(fidelity=fidelity), State(z=-1e6))
    for _ in range(int(80 / 0.01)):
        v.step((0.0,) * 4, 0.01)
    assert v.state.vz == pytest.approx(expected, rel=1e-3)


def test_gyroscopic_coupling_sign(table1):
    """Rotor angular momentum h along +z_frd (CW rotors faster): rolling right pitches up, w' = -w x h / J."""
    af = table1.replace(drag_rotational=(0.0, 0.0, 0.0))
    omega_r = 100.0
    h = af.rotor_inertia * omega_r
    d = derivatives(af, State(p=1.0, z=-10), (0.0, 0.0, 0.0, 0.0, omega_r))
    assert d[3] == pytest.approx(h / af.inertia_yy) and d[3] > 0
    d = derivatives(af, State(q=1.0, z=-10), (0.0, 0.0, 0.0, 0.0, omega_r))
    assert d[1] == pytest.approx(-h / af.inertia_xx) and d[1] < 0
    # the paper's (37) as printed has the opposite pitch sign (documented misprint)
    d = derivatives(af.replace(fidelity="paper"), State(p=1.0, z=-10), (0.0, 0.0, 0.0, 0.0, omega_r))
    assert d[3] < 0


def test_rotor_net_speed_follows_spin_directions(table1, table1_plus):
    w = (100.0, 110.0, 120.0, 130.0)
    assert wrench(table1_plus, w)[4] == pytest.approx(-100 + 110 - 120 + 130)   # (4)
    assert wrench(table1, w)[4] == pytest.approx(-100 - 110 + 120 + 130)        # quad-X spins


def _coast(af, state, seconds=0.5, dt=0.0025):
    v = Vehicle(af, state, rotor_speed=(af.hover_rotor_speed,) * 4)
    for _ in range(int(seconds / dt)):
        v.step((af.hover_rotor_speed,) * 4, dt)
    return v.state


def test_fidelities_agree_near_hover_and_diverge_at_large_angles(table1):
    no_drag = dict(drag_translational=(0.0, 0.0, 0.0), drag_rotational=(0.0, 0.0, 0.0),
                   drag_rotational_as_printed=(0.0, 0.0, 0.0))
    rigid = table1.replace(fidelity="rigid_body", **no_drag)
    paper = table1.replace(fidelity="paper", **no_drag)

    def attitude_gap(angle):
        start = State(phi=angle, theta=angle, q=0.05, r=0.05, z=-100)
        a, b = _coast(rigid, start), _coast(paper, start)
        return max(abs(a.phi - b.phi), abs(a.theta - b.theta), abs(a.psi - b.psi))

    assert attitude_gap(0.0) < 2e-3
    assert attitude_gap(0.9) > 0.02
    assert attitude_gap(0.9) > 10 * attitude_gap(0.0)


def test_ground_contact_rest_no_sinking_lift_off_only_above_weight(table1):
    v = Vehicle(table1)
    assert v.on_ground
    weight_speed = table1.hover_rotor_speed
    for _ in range(400):
        v.step((weight_speed * 0.99,) * 4, 0.0025)
    assert v.state.z == 0.0 and v.state.vz == 0.0 and v.on_ground
    for _ in range(400):
        v.step((weight_speed * 1.05,) * 4, 0.0025)
    assert v.state.z < -0.01 and not v.on_ground
    # cut the motors: it falls back and stops on the ground without going below it
    lowest = 0.0
    for _ in range(2000):
        v.step((0.0,) * 4, 0.0025)
        lowest = max(lowest, v.state.z)
    assert lowest == 0.0 and v.on_ground and v.state.vz == 0.0


def _lag(af, start, commands, dt):
    """The rotor speeds after one lag step of ``dt`` from ``start`` towards ``commands``."""
    s = [0.0] * STATE_LEN
    s[S_ROTOR:S_ROTOR + 4] = start
    u = [0.0] * U_LEN
    u[0:4] = commands
    u[dynamics.U_ALPHA] = dynamics.lag_alpha(af.motor_time_constant, dt)
    u[U_SUPPLY] = 1.0
    dynamics.rotor_lag(s, u, dynamics.coefficients(af).tolist())
    return s[S_ROTOR:S_ROTOR + 4]


def test_motor_lag_and_limits(table1):
    tau = table1.motor_time_constant
    assert _lag(table1, (0.0,) * 4, (200.0,) * 4, tau)[0] == pytest.approx(200.0 * (1 - math.exp(-1)))
    assert _lag(table1, (0.0,) * 4, (1e6,) * 4, 10.0)[0] == pytest.approx(table1.rotor_speed_max)
    assert _lag(table1, (300.0,) * 4, (1.0,) * 4, 10.0)[0] == pytest.approx(table1.rotor_speed_min)
    assert _lag(table1, (300.0,) * 4, (math.nan, -5.0, 0.0, 0.0), 10.0) == pytest.approx((0.0,) * 4, abs=1e-6)


def test_a_sagging_supply_and_a_failed_motor_weaken_the_rotors(table1):
    """U_SUPPLY scales every command (the battery's voltage), U_MOTOR a motor's thrust and torque."""
    s = [0.0] * STATE_LEN
    u = [0.0] * U_LEN
    u[0:4] = [300.0] * 4
    u[dynamics.U_ALPHA] = 1.0
    u[U_SUPPLY] = 0.9
    u[U_MOTOR:U_MOTOR + 4] = [1.0, 0.0, 1.0, 1.0]
    k = dynamics.coefficients(table1).tolist()
    dynamics.rotor_lag(s, u, k)
    assert s[S_ROTOR:S_ROTOR + 4] == pytest.approx([270.0] * 4)
    thrust = dynamics.rotor_wrench(s, u, k)[0]
    assert thrust == pytest.approx(3 * table1.thrust_coefficient * 270.0 ** 2)


def test_the_paper_equations_are_the_printed_ones(table1):
    """(36)-(38), (44)-(46) with the printed coefficients, against a transcription of the print."""
    import random
    af = table1.replace(fidelity="paper")
    k = dynamics.coefficients(af).tolist()
    rnd = random.Random(7)
    ixx, iyy, izz, jr = af.inertia_xx, af.inertia_yy, af.inertia_zz, af.rotor_inertia
    for _ in range(100):
        x = [rnd.uniform(-1.2, 1.2) for _ in range(12)]
        thrust, mx, my, mz, om = (rnd.uniform(0, 40), rnd.uniform(-2, 2), rnd.uniform(-2, 2), rnd.uniform(-0.5, 0.5),
                                  rnd.uniform(-300, 300))
        d = dynamics.derivatives(x[0], x[1], x[2], x[3], x[4], x[5], x[7], x[9], x[11], thrust, mx, my, mz, om,
                                 0.0, 0.0, 0.0, k)
        krx, kry, krz = af.drag_rotational_as_printed
        ktx, kty, ktz = af.drag_translational
        s1, c1, s3, c3, s5, c5 = (math.sin(x[0]), math.cos(x[0]), math.sin(x[2]), math.cos(x[2]), math.sin(x[4]),
                                  math.cos(x[4]))
        expected = (x[1], mx / ixx - jr / ixx * x[3] * om + (iyy - izz) / ixx * x[3] * x[5] - krx * x[1],
                    x[3], my / iyy - jr / iyy * x[1] * om + (izz - ixx) / iyy * x[1] * x[5] - kry * x[3],
                    x[5], mz / izz + (ixx - iyy) / izz * x[1] * x[3] - krz * x[5],
                    x[7], -thrust / af.mass * (s1 * s5 + c1 * c5 * s3) - ktx * x[7],
                    x[9], -thrust / af.mass * (c1 * s5 * s3 - c5 * s1) - kty * x[9],
                    x[11], af.gravity - thrust / af.mass * (c1 * c3) - ktz * x[11])
        assert d == pytest.approx(expected, rel=1e-12, abs=1e-12)
