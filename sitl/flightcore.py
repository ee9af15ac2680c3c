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
from autopilot.core import O_ROTOR, fast_tick
from autopilot.hal import READINGS_LEN
from sitl import kernel
from sitl.kernel import U_WIND, physics_step, sense

#: values recorded per period for the truth log: the 12 states, the 4 rotor speeds, the 4 commands
ROW_LEN = 20
SIGNATURE = ("int64(float64[::1], float64[::1], float64[::1], float64[::1], float64[::1], float64[::1], "
             "float64[::1], int64, int64, int64, float64[::1], int64)")


def run_quiet(s, k, f, g, rd, u, winds, n, tick0, multiple, rows, record):
    """Run ``n`` quiet loop periods from period number ``tick0``; returns how many ran (fewer when the
    readings stop being finite: that period is left to the objects, nothing of it changed).

    ``s``: the world's state (:data:`sitl.kernel.STATE_LEN`), ``k`` its coefficients; ``f``, ``g``: the
    firmware's state and configuration (:mod:`autopilot.core`); ``rd``: room for the readings; ``u``: the
    physics inputs (:data:`sitl.kernel.U_LEN`) with the motor lag and the physics step set, no push;
    ``winds``: the air's velocity NED per period (3 values each); ``multiple``: physics steps per period;
    ``rows``: with ``record``, :data:`ROW_LEN` values per period for the truth log."""
    for j in range(n):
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


compiled_run = None           # run_quiet compiled, once ready


def _set_compiled_run(fn) -> None:
    global compiled_run
    compiled_run = fn


kernel.JOBS.append(kernel.CompileJob(run_quiet, (kernel._derivatives, kernel.physics_step, kernel.sense,
                                              *core.COMPILED), SIGNATURE, _set_compiled_run))

