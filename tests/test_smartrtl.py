"""SmartRTL: the breadcrumb path, its clean-up, and SMART_RTL flying it back (lockstep)."""

import math

import pytest

from autopilot.smartrtl import Breadcrumbs, prune_loops, simplify
from sitl import Simulator


def test_simplify_keeps_only_the_corners():
    line = [(float(i), 0.0, -10.0) for i in range(11)] + [(10.0, float(j), -10.0) for j in range(1, 11)]
    assert simplify(line, 1.0) == [(0.0, 0.0, -10.0), (10.0, 0.0, -10.0), (10.0, 10.0, -10.0)]
    wiggle = [(float(i), 0.3 * (-1) ** i, -10.0) for i in range(20)]
    assert len(simplify(wiggle, 1.0)) == 2                  # within the tolerance: a straight line


def test_prune_loops_cuts_where_the_path_comes_back_to_itself():
    out_and_back = [(0, 0, -10), (20, 0, -10), (20, 20, -10), (0, 20, -10), (0, 1, -10), (-20, 1, -10)]
    # the last leg passes 1 m from the first: the whole loop and the way back to the start are cut
    assert prune_loops(out_and_back, 2.0) == [(0, 0, -10), (-20, 1, -10)]
    no_loop = [(0, 0, -10), (20, 0, -10), (20, 20, -10)]
    assert prune_loops(no_loop, 2.0) == no_loop


def test_breadcrumbs_space_points_and_deactivate_when_no_room_can_be_made():
    b = Breadcrumbs()
    b.start((0.0, 0.0, 0.0))
    for i in range(1, 50):
        b.record((i * 0.5, 0.0, -5.0), accuracy=2.0, max_points=100)
    gaps = [math.dist(a, c) for a, c in zip(b.points[1:], b.points[2:])]
    assert b.active and gaps and all(2.0 < g <= 2.5 + 1e-9 for g in gaps)     # a point once 2 m are passed
    b = Breadcrumbs()
    b.start((0.0, 0.0, 0.0))
    said = None
    for i in range(1, 40):                                      # a zig-zag: every point is a corner
        said = b.record((i * 5.0, 10.0 * (i % 2), -5.0), accuracy=2.0, max_points=10) or said
    assert not b.active and said == "SmartRTL deactivated: buffer full"
    assert not b.request_route((0, 0, -5), 2.0)                 # no route to fly back: SMART_RTL is refused


def fly_pattern(params=None):
    sim = Simulator(params=params)
    sim.set_mode("GUIDED")
    sim.arm()
    sim.takeoff(10.0)
    sim.run(8.0)
    for n, e in ((30, 0), (30, 30), (0, 30), (-20, 40)):
        sim.goto(n, e, -10)
        sim.run(15.0)
    return sim


def test_smart_rtl_retraces_the_path_and_lands_where_it_armed():
    sim = fly_pattern()
    sim.set_mode("SMART_RTL")
    near = {(0, 30): 1e9, (30, 30): 1e9, (30, 0): 1e9}
    for _ in range(150 * 4):
        sim.run(0.25)
        for corner in near:
            near[corner] = min(near[corner], math.hypot(sim.state.x - corner[0], sim.state.y - corner[1]))
        if not sim.armed:
            break
    assert not sim.armed and sim.on_ground
    assert math.hypot(sim.state.x, sim.state.y) < 0.5
    assert max(near.values()) < 2.5                             # back through the corners it flew


def test_without_a_path_smart_rtl_is_refused_and_a_failsafe_falls_back_to_rtl():
    sim = fly_pattern({"SRTL_POINTS": 0})
    with pytest.raises(RuntimeError, match="SmartRTL unavailable"):
        sim.set_mode("SMART_RTL")
    sim.set_param("BATT_CAPACITY", int(sim.firmware.battery.consumed_mah) + 5)
    sim.set_param("BATT_LOW_MAH", 100)
    sim.set_param("BATT_FS_LOW_ACT", 3)                         # SmartRTL or RTL
    sim.run(1.0)
    assert sim.mode == "RTL"


def test_segment_distance_is_exact_closest_approach():
    import random

    from autopilot.smartrtl import _segment_distance, _segments_distance
    rnd = random.Random(4)
    for _ in range(300):
        a, b, c, d = ([rnd.uniform(-10, 10) for _ in range(3)] for _ in range(4))
        fine = min(_segment_distance([x + (y - x) * i / 400 for x, y in zip(a, b)], c, d) for i in range(401))
        exact = _segments_distance(a, b, c, d)
        assert exact <= fine + 1e-9 and exact >= fine - 0.05     # never more than the sampled, barely less
    assert _segments_distance((0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0)) == pytest.approx(1.0)   # parallel
    assert _segments_distance((0, 0, 0), (0, 0, 0), (1, 0, 0), (1, 0, 0)) == pytest.approx(1.0)   # two points


def test_the_clean_up_runs_in_slices_from_the_task_not_all_at_once_in_record():
    from autopilot.smartrtl import CLEANUP_MARGIN, Breadcrumbs
    b = Breadcrumbs()
    b.start((0.0, 0.0, -10.0))
    max_points = 120
    angle = 0.0
    for _ in range(max_points - CLEANUP_MARGIN + 5):           # a spiral: nothing to simplify away, few loops
        r = 5.0 + angle
        angle += 0.6
        b.record((r * math.cos(angle), r * math.sin(angle), -10.0), 2.0, max_points)
    assert b.cleanup is not None and b.cleanup.result is None  # started, not run inside record()
    before = len(b.points)
    calls = 0
    while b.cleanup is not None:
        b.work(1)
        calls += 1
    assert calls > 10 and len(b.points) <= before               # many small slices, then applied
    assert b.active
