"""The air around the vehicle: a steady wind with optional turbulence, as ArduPilot SITL's SIM_WIND_*.

``SIM_WIND_SPD`` [m/s] blowing from ``SIM_WIND_DIR`` [deg, the direction it comes from, as a weather
report gives it: 180 is a southerly wind blowing north], plus on each horizontal axis and (half as
strong) vertically a first-order Gauss-Markov gust of standard deviation ``SIM_WIND_TURB`` [m/s] and
correlation time :data:`GUST_TIME_S`.  The gust noise comes from a seeded ``numpy.random.Generator``,
drawn in blocks, so runs repeat exactly.  The wind reaches the physics as the air velocity in the drag
term (:mod:`sitl.world.dynamics`).
"""

from __future__ import annotations

import math

import numpy as np

GUST_TIME_S = 2.0          # correlation time of the turbulence [s]
_BLOCK = 1024              # normal samples drawn at a time (a call per step would cost more than the physics)


GUST_SCALE = (1.0, 1.0, 0.5)     # the gusts' strength per NED axis: vertically half as strong


def wind_ned(speed: float, from_deg: float) -> tuple[float, float, float]:
    """The air's velocity NED [m/s] of a wind of ``speed`` [m/s] blowing from ``from_deg`` [deg]."""
    towards = math.radians(from_deg) + math.pi
    return (speed * math.cos(towards), speed * math.sin(towards), 0.0)


def gust_coefficients(dt: float, turbulence: float) -> tuple[float, float]:
    """(decay, kick) of the gusts' first-order Gauss-Markov step over ``dt`` [s]: ``g = decay g + kick
    GUST_SCALE n`` with n standard normal keeps each axis's standard deviation at ``turbulence`` [m/s]."""
    decay = math.exp(-dt / GUST_TIME_S)
    return decay, turbulence * math.sqrt(1.0 - decay * decay)


class Wind:
    def __init__(self, rng: np.random.Generator | None = None):
        self.rng = rng if rng is not None else np.random.default_rng(0)
        self.mean_ned = (0.0, 0.0, 0.0)
        self.turbulence = 0.0
        self.gust = [0.0, 0.0, 0.0]
        self._noise: list[list[float]] = []
        self._next = _BLOCK
        # (buffer, wind, first step, steps): where fill() wrote a steady wind last (its callers write only step 0)
        self._calm: tuple[object, tuple[float, float, float], int, int] | None = None

    def configure(self, speed: float, from_deg: float, turbulence: float) -> None:
        """Steady wind ``speed`` [m/s] from ``from_deg`` [deg], gusts of ``turbulence`` [m/s] (std).  As SITL's
        SIM_WIND_SPD, a negative speed blows the other way; the turbulence is a magnitude."""
        if not (math.isfinite(speed) and math.isfinite(turbulence) and math.isfinite(from_deg)):
            raise ValueError(f"wind needs finite values, got {speed!r}, {turbulence!r}, {from_deg!r}")
        turbulence = abs(turbulence)
        self.mean_ned = wind_ned(speed, from_deg)
        self.turbulence = turbulence
        if turbulence == 0.0:
            self.gust = [0.0, 0.0, 0.0]

    def snapshot(self):
        """The gusts' state, to :meth:`restore` (a run of steps taken back)."""
        rng_state = self.rng.bit_generator.state if self.turbulence else None    # a new block may be drawn
        return (list(self.gust), self._noise, self._next, rng_state)

    def restore(self, saved) -> None:
        gust, self._noise, self._next, rng_state = saved
        self.gust = list(gust)
        if rng_state is not None:
            self.rng.bit_generator.state = rng_state

    def step(self, dt: float) -> tuple[float, float, float]:
        """Advance the gusts by ``dt`` [s]; returns the air velocity NED [m/s]."""
        if self.turbulence == 0.0:
            return self.mean_ned
        if self._next >= _BLOCK:
            self._noise = self.rng.standard_normal((_BLOCK, 3)).tolist()
            self._next = 0
        noise = self._noise[self._next]
        self._next += 1
        decay, kick = gust_coefficients(dt, self.turbulence)
        g = self.gust
        for i, scale in enumerate(GUST_SCALE):
            g[i] = decay * g[i] + scale * kick * noise[i]
        m = self.mean_ned
        return m[0] + g[0], m[1] + g[1], m[2] + g[2]

    def fill(self, out, first: int, n: int, dt: float) -> None:
        """:meth:`step` ``n`` times, the air velocities into ``out[3 * first:3 * (first + n)]`` (NED, three
        values a step); a steady wind at once."""
        if self.turbulence == 0.0:
            calm = self._calm          # the same steady wind in the same steps of ``out`` already: nothing to do
            if calm is None or calm[0] is not out or calm[1] != self.mean_ned or calm[2] != first or calm[3] < n:
                out[3 * first:3 * (first + n)] = self.mean_ned * n
                self._calm = (out, self.mean_ned, first, n)
            return
        self._calm = None
        for j in range(first, first + n):
            out[3 * j], out[3 * j + 1], out[3 * j + 2] = self.step(dt)
