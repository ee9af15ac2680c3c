"""The flight core: the firmware's quiet loop periods and the world's physics as one function over flat
arrays, plain Python or compiled by numba (issue 11).

A loop period is *quiet* when only the estimate and the attitude and rate loops have work
(:meth:`autopilot.firmware.Firmware.quiet_ticks`): no other task due, nothing arrived or queued for the
ground station.  Between two of the firmware's Python tasks -- at most a mode period, 10 ms -- the
harness runs those periods here: per period the noise-free sensors (:func:`sitl.kernel.sense`), the
firmware's fast path (:func:`autopilot.core.fast_tick`) and the physics (:func:`sitl.kernel.physics_step`),
with the gusts of :class:`sitl.environment.Wind` drawn beforehand.  Every function is the arithmetic of
the objects it stands for, so a flight gives the same bits run this way, period by period through the
objects, or compiled (``tests/test_flightcore.py``).

This module couples the two sides (it imports the firmware's core and the world's kernel): a composition
root, as the harness is.
"""

from __future__ import annotations

from autopilot import core
from autopilot.core import O_ROTOR, core_tasks, estimate, fast_tick
from sitl import kernel
from sitl.kernel import U_WIND, physics_step, sense

#: values recorded per period for the truth log: the 12 states, the 4 rotor speeds, the 4 commands
ROW_LEN = 20
SIGNATURE = ("int64(float64[::1], float64[::1], float64[::1], float64[::1], float64[::1], float64[::1], "
             "float64[::1], int64, int64, int64, float64[::1], int64)")
SENSE_SIGNATURE = "boolean(float64[::1], float64[::1], float64[::1], float64[::1])"


def sense_estimate(s, k, f, rd) -> bool:
    """The noise-free sensors' readings of the world's state ``s`` turned into the firmware's estimate in
    ``f`` (False, ``f`` untouched, if they are not finite)."""
    sense(s, k, rd)
    return estimate(f, rd)


def run_chunk(s, k, f, g, rd, u, winds, n, tick0, multiple, rows, record):
    """Loop period number ``tick0`` from its attitude and rate tasks on (its estimate made and its other
    tasks run by the firmware) and the ``n`` - 1 quiet periods after it; returns how many periods ran
    (fewer when the readings stop being finite: that period is left to the objects, nothing of it changed).

    ``s``: the world's state (:data:`sitl.kernel.STATE_LEN`), ``k`` its coefficients; ``f``, ``g``: the
    firmware's state and configuration (:mod:`autopilot.core`); ``rd``: room for the readings; ``u``: the
    physics inputs (:data:`sitl.kernel.U_LEN`) with the motor lag and the physics step set, no push;
    ``winds``: the air's velocity NED per period (3 values each); ``multiple``: physics steps per period;
    ``rows``: with ``record``, :data:`ROW_LEN` values per period for the truth log."""
    for j in range(n):
        if j == 0:
            core_tasks(f, g, tick0)
        else:
            sense(s, k, rd)
            if not fast_tick(f, g, rd, tick0 + j):
                return j
        for i in range(4):
            u[i] = f[O_ROTOR + i]
        for i in range(3):
            u[U_WIND + i] = winds[3 * j + i]
        physics_step(s, u, k, multiple)
        if record:
            b = ROW_LEN * j
            for i in range(16):
                rows[b + i] = s[i]
            for i in range(4):
                rows[b + 16 + i] = u[i]
    return n


BATCH_SIGNATURE = ("void(float64[:, ::1], float64[:, ::1], float64[:, ::1], float64[:, ::1], float64[:, ::1], "
                   "float64[:, ::1], float64[:, ::1], float64[::1], int64, int64, int64)")


def run_batch(S, K, F, G, RD, U, W, ok, n, tick0, multiple):
    """``n`` loop periods from period number ``tick0`` of every vehicle ``i`` with ``ok[i]`` != 0: per
    period the noise-free sensors, the firmware's estimate and control loops (:func:`autopilot.core.fast_tick`)
    and the physics, each vehicle in its rows of the (vehicles, ...) arrays -- ``S`` the world's state,
    ``K`` its coefficients, ``F``/``G`` the firmware's state and configuration, ``RD`` room for the readings,
    ``U`` the physics inputs (lag and step set), ``W`` the steady wind NED.  A vehicle whose readings stop
    being finite stops there, ``ok[i]`` = 0."""
    for i in range(S.shape[0]):
        if ok[i] == 0.0:
            continue
        s, k, f, g, rd, u = S[i], K[i], F[i], G[i], RD[i], U[i]
        for q in range(3):
            u[U_WIND + q] = W[i, q]
        for j in range(n):
            sense(s, k, rd)
            if not fast_tick(f, g, rd, tick0 + j):
                ok[i] = 0.0
                break
            for q in range(4):
                u[q] = f[O_ROTOR + q]
            physics_step(s, u, k, multiple)


compiled: dict = {}          # name -> compiled function, once ready: run_chunk, sense_estimate and the firmware's
                             # core functions (for autopilot.core.FastLoop.use_compiled)
_HELPERS = (kernel._derivatives, kernel.physics_step, kernel.sense, *core.COMPILED)
_ENTRIES = ((sense_estimate, SENSE_SIGNATURE), (run_chunk, SIGNATURE), (run_batch, BATCH_SIGNATURE))


class _Job(kernel.CompileJob):
    """The helpers once, then both entries over them; published together when all are compiled."""

    def __init__(self) -> None:
        super().__init__(run_chunk, _HELPERS, SIGNATURE, None)

    def compile(self, numba, cache: bool) -> None:
        done: dict = {}
        digest = kernel.sources_digest((*self.helpers, *(fn for fn, _ in _ENTRIES)))
        for fn in self.helpers:
            done[fn.__name__] = numba.njit(cache=cache, error_model="numpy")(kernel.plain_copy(fn, done, digest))
        for fn, signature in _ENTRIES:
            done[fn.__name__] = numba.njit(signature, cache=cache, error_model="numpy")(kernel.plain_copy(fn, done, digest))
        global compiled
        compiled = done


kernel.JOBS.append(_Job())
