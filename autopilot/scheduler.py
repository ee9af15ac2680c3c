"""Fixed-rate task scheduler on an integer microsecond clock.

Like ArduCopter's ``scheduler_tasks[]``: one table declares every task and its
rate; the table is checked at construction (every rate divides the loop rate,
and the loop period is a whole number of microseconds).  Each loop tick runs
the due tasks in table order, passing each its own period ``dt`` in seconds.
Nothing here reads the wall clock.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any


class SchedulerConfigError(ValueError):
    """The loop rate or a task rate cannot be scheduled."""


@dataclass(frozen=True, slots=True)
class Task:
    name: str
    rate_hz: int
    run: Callable[[float], None]   # called with the task's period dt [s]


class Scheduler:
    def __init__(self, loop_rate_hz: int, tasks: Sequence[Task]):
        if not isinstance(loop_rate_hz, int) or loop_rate_hz <= 0:
            raise SchedulerConfigError(f"loop rate must be a positive whole number of Hz, got {loop_rate_hz!r}")
        if 1_000_000 % loop_rate_hz:
            raise SchedulerConfigError(f"loop rate {loop_rate_hz} Hz has no whole-microsecond period")
        names = set()
        plan = []
        for task in tasks:
            if task.name in names:
                raise SchedulerConfigError(f"task {task.name!r} is listed twice")
            names.add(task.name)
            if not isinstance(task.rate_hz, int) or task.rate_hz <= 0:
                raise SchedulerConfigError(f"task {task.name!r}: rate must be a positive whole number of Hz, got {task.rate_hz!r}")
            if loop_rate_hz % task.rate_hz:
                raise SchedulerConfigError(
                    f"task {task.name!r}: {task.rate_hz} Hz does not divide the {loop_rate_hz} Hz loop rate")
            divider = loop_rate_hz // task.rate_hz
            plan.append((divider, task.run, divider / loop_rate_hz))
        self.loop_rate_hz = loop_rate_hz
        self.period_us = 1_000_000 // loop_rate_hz
        self.tasks = tuple(tasks)
        self._plan = tuple(plan)
        self._cache: dict[tuple[str, frozenset[str]], Any] = {}
        self.ticks = 0

    def _plan_except(self, names: frozenset[str]) -> tuple[tuple[int, Callable[[float], None], float], ...]:
        found = self._cache.get(("plan", names))
        if found is None:
            found = self._cache[("plan", names)] = tuple(
                step for task, step in zip(self.tasks, self._plan) if task.name not in names)
        return found

    def next_turns(self, tick: int) -> dict[str, int]:
        """Each task's next turn at or after loop tick number ``tick``."""
        return {task.name: tick + (-tick % divider) for task, (divider, _, _) in zip(self.tasks, self._plan)}

    def divider(self, name: str) -> int:
        """The task's turn comes every this many ticks."""
        for task, (divider, _, _) in zip(self.tasks, self._plan):
            if task.name == name:
                return divider
        raise KeyError(name)

    def dt(self, name: str) -> float:
        """The period ``dt`` [s] the task is called with."""
        for task, (_, _, dt) in zip(self.tasks, self._plan):
            if task.name == name:
                return dt
        raise KeyError(name)

    def tick(self, skip: frozenset[str] = frozenset()) -> None:
        """Run one loop iteration: every task whose turn it is, in table order (but those named in
        ``skip``: the caller runs them, :meth:`run_due`)."""
        n = self.ticks
        for divider, run, dt in (self._plan_except(skip) if skip else self._plan):
            if n % divider == 0:
                run(dt)
        self.ticks = n + 1

    def run_due(self, names: frozenset[str], tick: int) -> None:
        """Run the tasks named in ``names`` whose turn tick number ``tick`` is, in table order."""
        for task, (divider, run, dt) in zip(self.tasks, self._plan):
            if tick % divider == 0 and task.name in names:
                run(dt)
