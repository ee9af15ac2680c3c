"""Paths: the straight line's reference keeps its speed and acceleration limits and stops at its end; the
circle keeps its radius and rate; the limits along a slanted line follow the components'."""

import math

import pytest

from autopilot.navigation import CirclePath, StraightLinePath, component_limit

DT = 0.01


def fly(path, seconds):
    prev_v, speeds, accels, positions = 0.0, [], [], []
    for _ in range(int(seconds / DT)):
        pos, vel = path.advance(DT)
        v = math.sqrt(sum(c * c for c in vel))
        speeds.append(v)
        accels.append((v - prev_v) / DT)
        prev_v = v
        positions.append(pos)
    return speeds, accels, positions


def test_a_straight_line_accelerates_cruises_and_stops_at_its_end_within_its_limits():
    path = StraightLinePath((0.0, 0.0, -10.0), (30.0, 0.0, -10.0), 5.0, 2.5, 1.5, 2.0, 1.0)
    speeds, accels, positions = fly(path, 25.0)
    assert max(speeds) == pytest.approx(5.0, abs=0.01) and max(speeds) <= 5.0 + 1e-9
    assert max(accels) <= 2.0 + 1e-6                            # speeding up within accel_xy
    assert path.done and path.arrived()
    assert positions[-1] == pytest.approx((30.0, 0.0, -10.0), abs=1e-3) and speeds[-1] < 0.05
    assert all(p[1] == 0.0 and p[2] == -10.0 for p in positions)   # on the line
    assert all(b[0] >= a[0] - 1e-9 for a, b in zip(positions, positions[1:]))   # never backwards


def test_a_climb_is_limited_by_the_climb_speed_and_a_descent_by_the_descent_speed():
    up = StraightLinePath((0.0, 0.0, 0.0), (0.0, 0.0, -20.0), 5.0, 2.5, 1.5, 2.0, 1.0)
    down = StraightLinePath((0.0, 0.0, -20.0), (0.0, 0.0, 0.0), 5.0, 2.5, 1.5, 2.0, 1.0)
    assert max(fly(up, 30.0)[0]) == pytest.approx(2.5, abs=0.01)
    assert max(fly(down, 30.0)[0]) == pytest.approx(1.5, abs=0.01)
    # a slanted line: the horizontal and vertical components each stay within their own limit
    unit = (0.6, 0.0, -0.8)                                     # 3-4-5 climbing
    limit = component_limit(unit, 5.0, 2.5, 1.5)
    assert limit * 0.6 <= 5.0 + 1e-9 and limit * 0.8 <= 2.5 + 1e-9
    assert limit == pytest.approx(min(5.0 / 0.6, 2.5 / 0.8))


def test_a_line_flown_through_keeps_its_end_speed_and_a_paused_line_stops_on_it():
    through = StraightLinePath((0.0, 0.0, -10.0), (20.0, 0.0, -10.0), 5.0, 2.5, 1.5, 2.0, 1.0, end_speed=3.0)
    speeds, _, _ = fly(through, 10.0)
    assert through.done and speeds[-1] == pytest.approx(3.0, abs=0.05)
    paused = StraightLinePath((0.0, 0.0, -10.0), (100.0, 0.0, -10.0), 5.0, 2.5, 1.5, 2.0, 1.0)
    fly(paused, 5.0)
    paused.paused = True
    speeds, _, positions = fly(paused, 6.0)
    assert speeds[-1] < 0.01 and not paused.done and positions[-1][0] < 100.0


def test_a_jerk_limited_line_passes_its_end_and_comes_back_as_arducopters_guided_target():
    """GUIDED's shaped target (AC_PosControl::input_pos_xyz -> shape_pos_vel_accel_xy, PSC_JERK_XY 5 m/s^3,
    WPNAV_ACCEL 2.5 m/s^2): underdamped as ArduCopter's -- a 1 m move passes the end by ~4 % (ArduCopter 4.7
    SITL's logged PSCE target: 4.2-4.4 %), turns back smoothly (no jump to the end at speed), and is done
    only once it arrives at rest on the end."""
    line = StraightLinePath((0.0, 0.0, -10.0), (1.0, 0.0, -10.0), 5.0, 2.5, 1.5, 2.5, 1.0, jerk_xy=5.0)
    north, v_north, done = [], [], []
    for _ in range(int(10.0 / DT)):
        pos, vel = line.advance(DT)
        north.append(pos[0])
        v_north.append(vel[0])
        done.append(line.done)
    assert 1.035 <= max(north) <= 1.05 and min(v_north) < -0.02     # past the end, then back towards it
    passed = next(i for i, n in enumerate(north) if n > 1.0)
    assert v_north[passed] > 0.05 and not done[passed]               # it crossed the end moving, not snapped
    steps = [abs(b - a) for a, b in zip(north, north[1:])]
    assert max(steps) <= 0.7 * DT                                    # no jump anywhere: at most its speed
    first_done = done.index(True)
    assert all(done[first_done:]) and abs(north[first_done] - 1.0) <= 0.005    # at rest within 5 mm: done,
    assert north[first_done + 1] == 1.0 and v_north[first_done + 1] == 0.0    # and on the end from then on
    assert line.arrived() and north[-1] == 1.0 and v_north[-1] == 0.0


def test_a_circle_keeps_its_radius_and_its_rate_within_speed_and_acceleration():
    c = CirclePath((10.0, 5.0), 20.0, math.radians(20.0), 5.0, 1.0, start_angle=0.0)
    for _ in range(int(60 / DT)):
        (n, e), vel, _ = c.advance(DT)
        assert math.hypot(n - 10.0, e - 5.0) == pytest.approx(20.0, abs=1e-9)
    w = abs(c.rate)
    assert w <= math.sqrt(1.0 / 20.0) + 1e-12 and w * 20.0 <= 5.0 + 1e-9   # centripetal and speed limits
    assert c.angle_total > 0                                                # positive rate: clockwise
    with pytest.raises(ValueError):
        CirclePath((0.0, 0.0), -1.0, 1.0, 5.0, 1.0, 0.0)
