import pytest

from autopilot.firmware import LOOP_RATE_HZ, TASKS
from autopilot.scheduler import Scheduler, SchedulerConfigError, Task


def test_tasks_run_at_their_rates_in_table_order_with_their_period():
    calls = []
    tasks = [Task("slow", 100, lambda dt: calls.append(("slow", dt))),
             Task("fast", 400, lambda dt: calls.append(("fast", dt)))]
    s = Scheduler(400, tasks)
    assert s.period_us == 2500
    for _ in range(8):
        s.tick()
    assert [c for c in calls if c[0] == "slow"] == [("slow", 0.01)] * 2
    assert [c for c in calls if c[0] == "fast"] == [("fast", 0.0025)] * 8
    assert calls[0][0] == "slow" and calls[1][0] == "fast"


@pytest.mark.parametrize("loop,rate,match", [
    (400, 150, "does not divide"),
    (400, 0, "positive"),
    (400, 800, "does not divide"),
    (300, 100, "microsecond"),
    (0, 100, "positive"),
])
def test_bad_rates_are_rejected_at_construction(loop, rate, match):
    with pytest.raises(SchedulerConfigError, match=match):
        Scheduler(loop, [Task("t", rate, lambda dt: None)])


def test_duplicate_task_names_are_rejected():
    with pytest.raises(SchedulerConfigError, match="twice"):
        Scheduler(400, [Task("a", 100, lambda dt: None), Task("a", 50, lambda dt: None)])


def test_firmware_task_table_is_valid_and_rate_loop_runs_every_tick():
    assert dict(TASKS)["rate"] == LOOP_RATE_HZ == 400
    assert all(LOOP_RATE_HZ % rate == 0 for name, rate in TASKS)
    control = [dict(TASKS)[n] for n in ("position_xy", "altitude", "attitude")]
    assert all(rate < LOOP_RATE_HZ for rate in control)          # outer loops at lower integer divisions
