#!/usr/bin/env python3
"""Robust offline tuning: the cascade's gains that keep the worst vehicle of a robust set within the flight
goals, searched on the batch core (sitl/analysis/tuning.py), written as an ArduPilot .parm file.

    python tools/tune.py                           # the full robust set, ~1.5 min; writes tuned.parm
    python tools/tune.py --params mistuned.parm    # start from a file's gains (MAVProxy .parm or YAML)
    python tools/tune.py --set quick --generations 8 --out quick.parm
    python tools/tune.py --plot tune.png           # the worst member's steps before and after (plot extra)
    python tools/tune.py --fix ATC_RAT_RLL_P,ATC_RAT_RLL_D,ATC_RAT_YAW_P   # the rate loops left to AUTOTUNE

Prints, for each member of the set, Table 2's figures before and after; the goals are settling <= 2 s
(altitude), <= 3 s (x, y), <= 1.5 s (heading) -- the x and y flown as users command them within 0.5 s of
their GUIDED-shaped reference's own 4.36 s (sitl.analysis.tuning.flown_goal_s) --, overshoot <= 5 %,
steady-state error <= 2 %, the mixer at a limit for at most 0.5 % of the time.  The .parm is
read by ``xquad-sitl --params FILE`` and by MAVProxy's ``param load FILE``.  Deterministic generation by
generation (the same --seed, the same candidates); --budget stops it on wall time, so --budget inf
--generations N repeats a run exactly.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))   # run from a checkout without installing

from autopilot.params import ParameterError, ParameterRegistry  # noqa: E402
from sitl.analysis.step_response import AXES  # noqa: E402
from sitl.analysis.tuning import (  # noqa: E402
    GOALS,
    OVERSHOOT_GOAL_PCT,
    SATURATION_GOAL_PCT,
    SSE_GOAL_PCT,
    TUNED_NAMES,
    Figures,
    TuneResult,
    parm_text,
    ratios,
    robust_set,
    tune,
)
from sitl.core import jit  # noqa: E402
from sitl.link.paramfile import apply_param_file  # noqa: E402

LABEL = {"altitude": "Altitude", "x": "X-Position", "y": "Y-Position", "heading": "Heading"}
STEP = {"altitude": "1 m", "x": "1 m", "y": "1 m", "heading": "45 deg"}


def _f(v: float, spec: str) -> str:
    return "inf" if not math.isfinite(v) else format(v, spec)


def member_table(name: str, before: Figures, after: Figures, mi: int) -> str:
    """Table 2's layout for one member: settling, overshoot, rise, SS error, before -> after."""
    head = (f"{name}\n{'':12s} {'Desired':>8s} | {'Settling Time [sec]':^19s} | {'Over-shooting':^17s} | "
            f"{'Rising Time [sec]':^17s} | {'SS error':^15s}")
    sub = (f"{'':12s} {'value':>8s} | {'before':>8s} {'after':>8s}  | {'before':>7s} {'after':>7s}  | "
           f"{'before':>7s} {'after':>7s}  | {'before':>6s} {'after':>6s}")
    lines = [head, sub]
    for ai, axis in enumerate(AXES):
        b = (before.settle_s[0, mi, ai], before.overshoot_pct[0, mi, ai], before.rise_s[0, mi, ai],
             before.sse_pct[0, mi, ai])
        a = (after.settle_s[0, mi, ai], after.overshoot_pct[0, mi, ai], after.rise_s[0, mi, ai],
             after.sse_pct[0, mi, ai])
        sat = after.saturated_pct[0, mi, ai]
        within = (a[0] <= GOALS[axis] and a[1] <= OVERSHOOT_GOAL_PCT and a[3] <= SSE_GOAL_PCT
                  and sat <= SATURATION_GOAL_PCT)
        ok = "" if within else "  <- outside the goals"
        ok += f" (the mixer at a limit {sat:.1f} % of the time)" if sat > 0.0 else ""
        lines.append(f"{LABEL[axis]:12s} {STEP[axis]:>8s} | {_f(b[0], '8.2f')} {_f(a[0], '8.2f')}  | "
                     f"{_f(b[1], '6.1f')}% {_f(a[1], '6.1f')}%  | {_f(b[2], '7.2f')} {_f(a[2], '7.2f')}  | "
                     f"{_f(b[3], '5.2f')}% {_f(a[3], '5.2f')}%{ok}")
    return "\n".join(lines)


def report(result: TuneResult) -> str:
    out = [member_table(m.name, result.start_figures, result.best_figures, i) for i, m in enumerate(result.members)]
    worst = ratios(result.best_figures).max()
    out.append("")
    out.append(f"worst ratio to a goal over the set: before {ratios(result.start_figures).max():.2f}, "
               f"after {worst:.2f} ({'every member within the goals' if worst <= 1.0 else 'NOT within the goals'})")
    out.append(f"cost {result.start_cost:.3f} -> {result.best_cost:.3f} in {result.generations} generations, "
               f"{result.wall_s:.1f} s wall")
    out.append("")
    out.append("gains: " + ", ".join(f"{n} {result.start[n]:.4g} -> {result.best[n]:.4g}" for n in TUNED_NAMES
                                     if result.start[n] != result.best[n]))
    return "\n".join(out)


def plot(result: TuneResult, path: str, duration_s: float, settle_before_s: float, seed: int) -> None:
    """The worst member's four steps before and after (re-flown, recording the responses)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from sitl.analysis.tuning import evaluate_traces

    r = ratios(result.best_figures)[0].max(axis=(1, 2))
    mi = int(r.argmax())
    member = result.members[mi]
    fig, axes = plt.subplots(2, 2, figsize=(10, 7))
    for label, gains in (("before", result.start), ("after", result.best)):
        t, ys = evaluate_traces(gains, member, duration_s, settle_before_s, seed)
        for ai, axis in enumerate(AXES):
            ax = axes.flat[ai]
            ax.plot(t, ys[ai], label=label)
            ax.set_title(f"{LABEL[axis]} step ({STEP[axis]})")
            ax.set_xlabel("time from the step [s]")
            ax.grid(True)
    for ai, axis in enumerate(AXES):
        step = 45.0 if axis == "heading" else 1.0
        axes.flat[ai].axhline(step * 1.02, color="grey", lw=0.5)
        axes.flat[ai].axhline(step * 0.98, color="grey", lw=0.5)
        axes.flat[ai].legend()
    fig.suptitle(f"tools/tune.py: the worst member ({member.name}), before and after")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--params", help="start from this file's gains (.parm or YAML); default: the shipped gains")
    ap.add_argument("--set", default="full", choices=("full", "quick", "nominal"), help="the robust set")
    ap.add_argument("--generations", type=int, default=40)
    ap.add_argument("--population", type=int, default=10)
    ap.add_argument("--sigma", type=float, default=0.25, help="the first step, in log gain")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--budget", type=float, default=110.0, help="stop after this many seconds of wall time")
    ap.add_argument("--duration", type=float, default=9.0, help="seconds flown after each step")
    ap.add_argument("--settle-before", type=float, default=6.0, help="seconds of hover before each step")
    ap.add_argument("--fix", default="", help="gains held where they start (comma-separated names: each holds "
                                              "its dimension, e.g. ATC_RAT_RLL_P,ATC_RAT_RLL_D,ATC_RAT_YAW_P)")
    ap.add_argument("--out", default="tuned.parm", help="the .parm file written (the tuned gains)")
    ap.add_argument("--plot", metavar="PNG", help="plot the worst member's steps before and after")
    ap.add_argument("--quiet", action="store_true")
    args = ap.parse_args(argv)
    if args.generations < 0 or args.population < 1 or not args.sigma > 0.0:
        ap.error("--generations >= 0, --population >= 1, --sigma > 0")
    start = None
    if args.params:
        registry = ParameterRegistry.from_defaults()
        try:
            apply_param_file(registry, args.params)
        except (OSError, ParameterError, ValueError) as exc:
            print(f"tune: {args.params}: {exc}", file=sys.stderr)
            return 2
        start = {n: float(registry[n]) for n in TUNED_NAMES}
    jit.start_compiling(wait=True)
    began = time.monotonic()

    def progress(g: int, c: float, step: float) -> None:
        if not args.quiet:
            print(f"generation {g:3d}: cost {c:.3f} (step {step:.2f}, {time.monotonic() - began:.0f} s)",
                  file=sys.stderr)

    fixed = [n.strip() for n in args.fix.split(",") if n.strip()]
    if set(fixed) - set(TUNED_NAMES):
        ap.error(f"--fix: not a tuned gain: {', '.join(sorted(set(fixed) - set(TUNED_NAMES)))}")
    result = tune(start, robust_set(args.set), generations=args.generations, population=args.population,
                  sigma=args.sigma, seed=args.seed, budget_s=args.budget, duration_s=args.duration,
                  settle_before_s=args.settle_before, fixed=fixed, progress=progress)
    print(report(result))
    # (the command that repeats the run: its start, its settings, and the generations it reached whatever the budget)
    settings = "".join(f" --{name.replace('_', '-')} {getattr(args, name)}" for name in ("population", "sigma", "duration",
                                                                                      "settle_before")
                       if getattr(args, name) != ap.get_default(name))
    header = [f"tools/tune.py --set {args.set} --seed {args.seed}" + (f" --params {args.params}" if args.params else "")
              + (f" --fix {','.join(fixed)}" if fixed else "") + settings
              + f" --budget inf --generations {result.generations}: worst ratio to a goal "
              f"{ratios(result.best_figures).max():.3f} over {len(result.members)} members"]
    Path(args.out).write_text(parm_text(result.best, header))
    print(f"\nwrote {args.out} ({len(TUNED_NAMES)} parameters)")
    if args.plot:
        plot(result, args.plot, args.duration, args.settle_before, args.seed)
        print(f"wrote {args.plot}")
    return 0 if result.within_goals else 1


if __name__ == "__main__":
    sys.exit(main())
