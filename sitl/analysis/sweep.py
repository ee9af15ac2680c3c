"""Sweeps and Monte Carlo on Dask's distributed scheduler: a grid or a random sample of parameters
x perturbations, each flight one vehicle of the batch core, each task a batch of flights run by a worker.

A flight (:class:`Flight`) is one of Table 2's steps (altitude +1 m, x +1 m, y +1 m, heading +45 deg) from a
hover, flown for ``seconds`` in all, by the default airframe with its mass and inertia scaled, in a steady
wind with gusts, with some parameters set (gains, say).  Its row of the table: the flight's number, what it
was flown with (its parameters, perturbations and seed) and Table 2's figures (settling, overshoot, rise,
steady-state error) with its largest tilt, the share of the time after the step the mixer hit a limit, and
whether it failed.

>>> from sitl.analysis.sweep import grid, run_sweep
>>> flights = grid({"PSC_POSXY_P": [0.5, 1.0, 2.0]}, axes=["x"], mass=[0.8, 1.0, 1.2])
>>> rows = run_sweep(flights, workers=2)        # a local cluster of 2 worker processes

``scheduler="tcp://host:8786"`` sends the tasks to a running Dask scheduler instead (``dask scheduler``
and ``dask worker`` on the machines of a cluster, each with ``pip install 'xquad-sitl[sweep]'``).

Deterministic: a flight's random numbers (the sensors' noise, the gusts) come from the sweep's seed and the
flight's number alone, and every vehicle of a batch flies the flight it would fly alone, so the same seed
gives the same table on 1 worker or 20, in tasks of any size.
"""

from __future__ import annotations

import itertools
import math
import time
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from sitl.analysis.step_response import AXES

FIGURES = ("settle_s", "overshoot_pct", "rise_s", "sse_pct", "max_tilt_deg", "saturated_pct", "failed")


@dataclass(frozen=True)
class Flight:
    """One flight of a sweep: its number, the step flown, the perturbations and the parameters set."""
    index: int
    axis: str = "x"                      # altitude, x, y or heading
    mass: float = 1.0                    # scale of Table 1's mass
    inertia: float = 1.0                 # scale of Table 1's inertia (all three axes)
    wind_mps: float = 0.0                # a steady wind [m/s] from the north-east
    gusts_mps: float = 0.0               # the gusts' standard deviation [m/s] (SIM_WIND_TURB)
    params: tuple[tuple[str, float], ...] = ()
    seed: int = 0

    def row(self) -> dict:
        return {"flight": self.index, "axis": self.axis, "mass": self.mass, "inertia": self.inertia,
                "wind_mps": self.wind_mps, "gusts_mps": self.gusts_mps, **dict(self.params), "seed": self.seed}


def grid(params: Mapping[str, Sequence[float]] | None = None, *, axes: Sequence[str] = ("x",),
         mass: Sequence[float] = (1.0,), inertia: Sequence[float] = (1.0,), wind_mps: Sequence[float] = (0.0,),
         gusts_mps: Sequence[float] = (0.0,), repeats: int = 1, seed: int = 0) -> list[Flight]:
    """Every combination of the values given (and ``repeats`` flights of each, with their own noise)."""
    params = dict(params or {})
    names = sorted(params)
    flights = []
    worlds = itertools.product(axes, mass, inertia, wind_mps, gusts_mps)
    settings = list(itertools.product(*(params[n] for n in names)))
    combos = ((world, setting) for world in worlds for setting in settings for _ in range(repeats))
    for i, ((axis, m, j, w, g), setting) in enumerate(combos):
        values = tuple(zip(names, (float(v) for v in setting)))
        flights.append(Flight(i, _axis(axis), float(m), float(j), float(w), float(g), values, _seed(seed, i)))
    return flights


def sample(n: int, params: Mapping[str, tuple[float, float]] | None = None, *, axes: Sequence[str] = AXES,
           mass: tuple[float, float] = (0.8, 1.2), inertia: tuple[float, float] = (0.8, 1.2),
           wind_mps: tuple[float, float] = (0.0, 5.0), gusts_mps: tuple[float, float] = (0.0, 1.0),
           seed: int = 0) -> list[Flight]:
    """``n`` flights with every value drawn uniformly from its (low, high) range (a parameter's range in the
    logarithm when both ends are positive), the axis at random: Monte Carlo, repeatable from ``seed``."""
    rng = np.random.default_rng([seed, 0x5EE9])
    params = dict(params or {})
    names = sorted(params)
    flights = []
    for i in range(n):
        values = []
        for name in names:
            lo, hi = params[name]
            values.append((name, float(math.exp(rng.uniform(math.log(lo), math.log(hi)))
                                       if lo > 0 and hi > 0 else rng.uniform(lo, hi))))
        flights.append(Flight(i, _axis(axes[int(rng.integers(len(axes)))]), float(rng.uniform(*mass)),
                              float(rng.uniform(*inertia)), float(rng.uniform(*wind_mps)),
                              float(rng.uniform(*gusts_mps)), tuple(values), _seed(seed, i)))
    return flights


def _axis(axis: str) -> str:
    if axis not in AXES:
        raise ValueError(f"axis must be one of {', '.join(AXES)}, got {axis!r}")
    return axis


def _seed(seed: int, index: int) -> int:
    return int(np.random.SeedSequence([seed, index]).generate_state(1)[0])


def fly(flights: Sequence[Flight], seconds: float = 30.0, settle_before_s: float = 2.0,
        sensors: bool = False) -> list[dict]:
    """Fly ``flights`` as one batch (what a worker runs for a task): their rows, in their order."""
    from sitl.analysis.tuning import fly_steps, response_figures
    from sitl.core.batch import Batch
    from sitl.world.airframe import load_airframe
    from sitl.world.environment import wind_ned

    if not flights:
        return []
    if not seconds > settle_before_s >= 0.0:
        raise ValueError("a flight lasts longer than its hover before the step")
    nominal = load_airframe()
    airframes = {}
    for f in flights:
        if f.mass <= 0.0 or f.inertia <= 0.0 or f.wind_mps < 0.0 or f.gusts_mps < 0.0:
            raise ValueError(f"flight {f.index}: mass and inertia scales > 0, wind and gusts >= 0")
        key = (f.mass, f.inertia)
        if key not in airframes:
            airframes[key] = nominal.scaled(f.mass, f.inertia)
    n = len(flights)
    b = Batch(n, airframes=[airframes[(f.mass, f.inertia)] for f in flights], firmware_airframe=nominal,
              params=[dict(f.params) for f in flights], winds_ned=[wind_ned(f.wind_mps, 45.0) for f in flights],
              turbulence=[f.gusts_mps for f in flights], seeds=[f.seed for f in flights], sensors=sensors)
    b.run(settle_before_s)
    r = fly_steps(b, np.array([AXES.index(f.axis) for f in flights]), seconds - settle_before_s, tilt=True)
    assert r.max_tilt is not None
    settle, overshoot, rise, sse = response_figures(r.t, r.ys, r.y0, r.step)
    rows = []
    for i, f in enumerate(flights):
        bad = bool(r.failed[i])
        figures = dict(zip(FIGURES, (float(settle[i]), float(overshoot[i]), float(rise[i]), float(sse[i]),
                                     math.degrees(float(r.max_tilt[i])), float(r.saturated_pct[i]), bad)))
        if bad:
            figures.update({k: math.inf for k in FIGURES[:5]})
        rows.append({**f.row(), **figures})
    return rows


def _task(flights: Sequence[Flight], seconds: float, settle_before_s: float, sensors: bool) -> list[dict]:
    """A worker's task: compile the batch core once per process, then fly the task's batch."""
    from sitl.core import jit

    jit.start_compiling(wait=True)
    return fly(flights, seconds, settle_before_s, sensors)


@dataclass
class SweepResult:
    rows: list[dict]
    workers: int
    tasks: int
    wall_s: float                     # the flights' time: from the first task sent to the last row back
    startup_s: float                  # the cluster's start (and its workers' first compile)
    extra: dict = field(default_factory=dict)

    @property
    def flights_per_s(self) -> float:
        return len(self.rows) / self.wall_s if self.wall_s > 0 else math.inf


def run_sweep(flights: Sequence[Flight], *, seconds: float = 30.0, settle_before_s: float = 2.0,
              sensors: bool = False, workers: int = 2, scheduler: str | None = None,
              flights_per_task: int | None = None) -> SweepResult:
    """Fly ``flights`` on Dask: a local cluster of ``workers`` processes (one thread each), or the scheduler at
    ``scheduler``; tasks of ``flights_per_task`` flights (default: the flights shared evenly, four tasks a
    worker).  The rows come back in the flights' order."""
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError as exc:                 # (the optional extra)
        raise RuntimeError("sweeps need Dask: pip install 'xquad-sitl[sweep]'") from exc
    if workers < 1:
        raise ValueError("workers must be >= 1")
    flights = list(flights)
    began = time.monotonic()
    cluster = None
    if scheduler is None:
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=":0")        # (any free port: sweeps never collide)
        client = Client(cluster)
    else:
        client = Client(scheduler)
    try:
        count = len(client.scheduler_info()["workers"]) or workers
        client.run(_warm)                                         # every worker compiles (or loads) the core
        startup = time.monotonic() - began
        size = flights_per_task or max(1, math.ceil(len(flights) / (4 * count)))
        chunks = [flights[i:i + size] for i in range(0, len(flights), size)]
        start = time.monotonic()
        futures = client.map(_task, chunks, seconds=seconds, settle_before_s=settle_before_s, sensors=sensors,
                             pure=False)
        parts = client.gather(futures)
        wall = time.monotonic() - start
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    rows = [row for part in parts for row in part]
    rows.sort(key=lambda r: r["flight"])
    return SweepResult(rows, count, len(chunks), wall, startup)


def _warm() -> bool:
    from sitl.core import jit

    jit.start_compiling(wait=True)
    return True


def columns(rows: Iterable[dict]) -> list[str]:
    """The table's columns, in a fixed order: the flight, what it was flown with, then the figures."""
    names: list[str] = []
    for row in rows:
        for k in row:
            if k not in names:
                names.append(k)
    fixed = ["flight", "axis", "mass", "inertia", "wind_mps", "gusts_mps"]
    params = sorted(k for k in names if k not in fixed and k not in FIGURES and k != "seed")
    return fixed + params + ["seed", *FIGURES]


def csv_text(rows: Sequence[dict]) -> str:
    cols = columns(rows)
    lines = [",".join(cols)]
    for r in rows:
        lines.append(",".join(_cell(r.get(c, "")) for c in cols))
    return "\n".join(lines) + "\n"


def _cell(v: object) -> str:
    if isinstance(v, bool):
        return "1" if v else "0"
    if isinstance(v, float):
        return repr(v)
    return str(v)


def summary(rows: Sequence[dict], goals: Mapping[str, float] | None = None) -> str:
    """Per axis: flights, failed, settling time quantiles, and the share within the settling goal."""
    from sitl.analysis.tuning import GOALS

    goals = dict(goals or GOALS)
    out = [f"{'axis':10s} {'flights':>8s} {'failed':>7s} {'settle p50':>11s} {'p95':>7s} {'max':>7s} "
           f"{'within goal':>12s}"]
    for axis in AXES:
        sel = [r for r in rows if r["axis"] == axis]
        if not sel:
            continue
        s = np.array([r["settle_s"] for r in sel])
        fin = s[np.isfinite(s)]
        q = np.percentile(fin, [50, 95]) if len(fin) else [math.inf, math.inf]
        within = float(np.mean(s <= goals[axis])) * 100.0
        out.append(f"{axis:10s} {len(sel):8d} {sum(r['failed'] for r in sel):7d} {q[0]:11.2f} {q[1]:7.2f} "
                   f"{(fin.max() if len(fin) else math.inf):7.2f} {within:11.1f}%")
    return "\n".join(out)
