"""Pacing simulated time against a (fake) wall clock."""

import pytest

from sitl.app.clock import Pacer


class FakeWall:
    def __init__(self):
        self.t = 100.0
        self.sleeps = []

    def clock(self):
        return self.t

    def sleep(self, s):
        self.sleeps.append(s)
        self.t += s


def run(pacer, wall, seconds, step_us=2500, cost_s=0.0):
    sim = 0
    pacer.start(sim)
    for _ in range(int(seconds * 1e6) // step_us):
        sim += step_us
        wall.t += cost_s
        pacer.wait(sim)
    return sim


def test_paced_runs_hold_the_speedup_with_absolute_deadlines():
    wall = FakeWall()
    p = Pacer(10.0, clock=wall.clock, sleep=wall.sleep)
    run(p, wall, 30.0, cost_s=20e-6)
    assert wall.t - 100.0 == pytest.approx(3.0, rel=1e-3)
    assert p.achieved_speedup() == pytest.approx(10.0, rel=1e-3)
    assert p.recent_speedup() == pytest.approx(10.0, rel=1e-2)
    assert p.wall_elapsed() == pytest.approx(3.0, rel=1e-3)


def test_unpaced_runs_report_what_the_machine_achieved():
    wall = FakeWall()
    p = Pacer(None, clock=wall.clock, sleep=wall.sleep)
    run(p, wall, 10.0, cost_s=25e-6)                   # 25 us per 2.5 ms step: 100x
    assert not wall.sleeps
    assert p.achieved_speedup() == pytest.approx(100.0, rel=1e-6)
    assert p.recent_speedup() == pytest.approx(100.0, rel=1e-2)


def test_recent_speedup_follows_a_slowdown_the_overall_figure_averages():
    wall = FakeWall()
    p = Pacer(None, clock=wall.clock, sleep=wall.sleep)
    sim = run(p, wall, 40.0, cost_s=25e-6)              # 0.4 s wall at 100x
    for _ in range(4000):                               # then 10 s simulated at 1x: 10 s wall
        sim += 2500
        wall.t += 2.5e-3
        p.wait(sim)
    assert p.recent_speedup() == pytest.approx(1.0, rel=1e-2)
    assert p.achieved_speedup() == pytest.approx(50.0 / 10.4, rel=1e-3)


def test_a_stall_is_not_made_up_for_with_a_burst():
    wall = FakeWall()
    p = Pacer(1.0, clock=wall.clock, sleep=wall.sleep)
    p.start(0)
    p.wait(2500)
    wall.t += 5.0                                       # a debugger stop
    p.wait(5000)
    wall.sleeps.clear()
    p.wait(7500)                                        # paced again from the stall on
    assert wall.sleeps and wall.sleeps[-1] == pytest.approx(2.5e-3, rel=1e-3)


def test_speedup_must_be_positive():
    for bad in (0, -1.0):
        with pytest.raises(ValueError, match="positive"):
            Pacer(bad)
