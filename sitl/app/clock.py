"""Drivers of simulated time: lockstep as fast as possible, or paced at N x real time.

The pacer sleeps to absolute wall-clock deadlines computed from the simulated
time reached (sleeping a fixed ``dt`` each step drifts by the loop's own
cost).  Only this module and the transports read the wall clock.
"""

from __future__ import annotations

import time


class Pacer:
    """Keeps simulated time at ``speedup`` x wall time (``None``: no pacing, lockstep at full speed)."""

    RESYNC_S = 0.5        # further behind than this (a debugger, a stalled machine): start counting afresh
    WINDOW_S = 2.0        # the recent speed-up is measured over windows this long (wall time)

    def __init__(self, speedup: float | None, clock=time.monotonic, sleep=time.sleep):
        if speedup is not None and not speedup > 0:
            raise ValueError(f"speed-up must be positive, got {speedup!r}")
        self.speedup = speedup
        self.clock = clock
        self.sleep = sleep
        self._wall0: float | None = None
        self._sim0 = 0
        self._first_wall = None
        self._first_sim = 0
        self._last_wall = None
        self._last_sim = 0
        self._win_wall = None
        self._win_sim = 0
        self._recent = None

    def start(self, sim_us: int) -> None:
        now = self.clock()
        self._wall0, self._sim0 = now, sim_us
        self._first_wall, self._first_sim = now, sim_us
        self._win_wall, self._win_sim = now, sim_us
        self._recent = None

    def wait(self, sim_us: int) -> None:
        """Return when the wall clock has caught up with ``sim_us`` of simulated time."""
        if self._wall0 is None:
            self.start(sim_us)
        now = self.clock()
        self._last_wall, self._last_sim = now, sim_us
        if now - self._win_wall >= self.WINDOW_S:
            self._recent = (sim_us - self._win_sim) * 1e-6 / (now - self._win_wall)
            self._win_wall, self._win_sim = now, sim_us
        if self.speedup is None:
            return
        assert self._wall0 is not None, "paced before it started"
        deadline = self._wall0 + (sim_us - self._sim0) * 1e-6 / self.speedup
        ahead = deadline - now
        if ahead > 0.001:
            self.sleep(ahead)
        elif ahead < -self.RESYNC_S:
            self._wall0, self._sim0 = now, sim_us

    def describe(self) -> str:
        """The pacing asked for, as the status reports say it."""
        return "as fast as possible (lockstep)" if self.speedup is None else \
            f"lockstep paced at {self.speedup:g}x real time"

    def achieved_speedup(self) -> float:
        """Simulated seconds per wall second since start."""
        if self._first_wall is None or self._last_wall is None or self._last_wall <= self._first_wall:
            return 0.0
        return (self._last_sim - self._first_sim) * 1e-6 / (self._last_wall - self._first_wall)

    def recent_speedup(self) -> float:
        """Simulated seconds per wall second over the last complete window (since start until there is one)."""
        return self._recent if self._recent is not None else self.achieved_speedup()

    def wall_elapsed(self) -> float:
        """Wall seconds since start (to the last :meth:`wait`)."""
        if self._first_wall is None or self._last_wall is None:
            return 0.0
        return self._last_wall - self._first_wall
