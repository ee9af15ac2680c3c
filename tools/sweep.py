#!/usr/bin/env python3
"""Sweeps and Monte Carlo across a Dask cluster (sitl/analysis/sweep.py): a table of one row per flight and a summary.

    pip install '.[sweep]'
    python tools/sweep.py --flights 10000                       # Monte Carlo on a local cluster of 2 workers
    python tools/sweep.py --grid PSC_POSXY_P=0.5,1,2 --grid PSC_VELXY_P=2,3,4 --axes x,y --csv grid.csv
    python tools/sweep.py --flights 2000 --param ATC_ANG_RLL_P=4:12 --plot sweep.png
    python tools/sweep.py --flights 10000 --scheduler tcp://10.0.0.5:8786    # a running Dask cluster
    python tools/sweep.py --flights 10000 --compare-workers 1,2               # throughput by worker count

Monte Carlo (default) draws each flight's mass and inertia (0.8-1.2x), wind (0-5 m/s), gusts (0-1 m/s),
step axis and any --param (NAME=LOW:HIGH) at random from --seed; --grid (NAME=V1,V2,...) flies every
combination instead.  The same --seed gives the same table on any number of workers.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))   # run from a checkout without installing

from autopilot.params import ParameterError, ParameterRegistry  # noqa: E402
from sitl.analysis.step_response import AXES  # noqa: E402
from sitl.analysis.sweep import csv_text, grid, run_sweep, sample, summary  # noqa: E402


def _pair(text: str, ap: argparse.ArgumentParser, kind: str) -> tuple[str, str]:
    name, sep, value = text.partition("=")
    if not sep or not name or not value:
        ap.error(f"--{kind} NAME={'LOW:HIGH' if kind == 'param' else 'V1,V2,...'}, got {text!r}")
    return name, value


def _check(registry: ParameterRegistry, name: str, values: list[float], ap: argparse.ArgumentParser) -> None:
    try:
        for v in values:
            registry.spec(name).coerce(v)
    except ParameterError as exc:
        ap.error(str(exc))


def plot(rows: list[dict], path: str) -> None:
    """Settling time against each swept quantity, one colour per axis."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    keys = [k for k in ("mass", "inertia", "wind_mps", "gusts_mps") if len({r[k] for r in rows}) > 1]
    keys += [k for k in rows[0] if k not in ("flight", "axis", "mass", "inertia", "wind_mps", "gusts_mps",
                                               "seed", "settle_s", "overshoot_pct", "rise_s", "sse_pct",
                                               "max_tilt_deg", "failed")]
    keys = keys or ["flight"]
    fig, axes = plt.subplots(1, len(keys), figsize=(4.5 * len(keys), 4), squeeze=False)
    for ax, key in zip(axes[0], keys):
        for axis in AXES:
            sel = [r for r in rows if r["axis"] == axis and math.isfinite(r["settle_s"])]
            ax.scatter([r[key] for r in sel], [r["settle_s"] for r in sel], s=3, label=axis)
        ax.set_xlabel(key)
        ax.set_ylabel("settling time [s]")
        ax.grid(True)
    axes[0][0].legend()
    fig.suptitle(f"tools/sweep.py: {len(rows)} flights")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--flights", type=int, default=10000, help="Monte Carlo flights (ignored with --grid)")
    ap.add_argument("--param", action="append", default=[], help="NAME=LOW:HIGH, drawn per flight")
    ap.add_argument("--grid", action="append", default=[], help="NAME=V1,V2,...: every combination")
    ap.add_argument("--axes", default=",".join(AXES), help="the steps flown (altitude,x,y,heading)")
    ap.add_argument("--repeats", type=int, default=1, help="flights per grid point")
    ap.add_argument("--seconds", type=float, default=30.0, help="simulated seconds per flight")
    ap.add_argument("--sensors", action="store_true",
                    help="fly on the sensors and the navigation filter (about half the speed)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--workers", type=int, default=2, help="local cluster size")
    ap.add_argument("--scheduler", help="a running Dask scheduler's address (tcp://HOST:PORT)")
    ap.add_argument("--flights-per-task", type=int)
    ap.add_argument("--compare-workers", help="run once per worker count (e.g. 1,2) and report the throughput")
    ap.add_argument("--csv", help="write the table (one row per flight) here")
    ap.add_argument("--plot", metavar="PNG", help="plot settling time against the swept values")
    args = ap.parse_args(argv)
    axes = [a.strip() for a in args.axes.split(",") if a.strip()]
    if not axes or any(a not in AXES for a in axes):
        ap.error(f"--axes from {', '.join(AXES)}")
    if args.flights < 1 or args.repeats < 1 or args.workers < 1 or not args.seconds > 2.0:
        ap.error("--flights, --repeats, --workers >= 1 and --seconds > 2")
    registry = ParameterRegistry.from_defaults()
    if args.grid:
        values = {}
        for text in args.grid:
            name, value = _pair(text, ap, "grid")
            try:
                values[name] = [float(v) for v in value.split(",")]
            except ValueError:
                ap.error(f"--grid {text!r}: numbers")
            _check(registry, name, values[name], ap)
        flights = grid(values, axes=axes, repeats=args.repeats, seed=args.seed)
    else:
        ranges = {}
        for text in args.param:
            name, value = _pair(text, ap, "param")
            try:
                lo, hi = (float(v) for v in value.split(":"))
            except ValueError:
                ap.error(f"--param {text!r}: LOW:HIGH")
            if not lo <= hi:
                ap.error(f"--param {text!r}: LOW <= HIGH")
            _check(registry, name, [lo, hi], ap)
            ranges[name] = (lo, hi)
        flights = sample(args.flights, ranges, axes=axes, seed=args.seed)
    counts = [int(w) for w in args.compare_workers.split(",")] if args.compare_workers else [args.workers]
    result = None
    for w in counts:
        result = run_sweep(flights, seconds=args.seconds, sensors=args.sensors, workers=w,
                           scheduler=args.scheduler, flights_per_task=args.flights_per_task)
        print(f"{len(result.rows)} flights x {args.seconds:g} s on {result.workers} worker(s), {result.tasks} tasks: "
              f"{result.wall_s:.1f} s wall ({result.flights_per_s:.0f} flights/s, "
              f"{result.flights_per_s * args.seconds:.0f}x real time); cluster start {result.startup_s:.1f} s")
    assert result is not None
    print()
    print(summary(result.rows))
    if args.csv:
        Path(args.csv).write_text(csv_text(result.rows))
        print(f"\nwrote {args.csv}")
    if args.plot:
        plot(result.rows, args.plot)
        print(f"wrote {args.plot}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
