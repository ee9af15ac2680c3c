#!/usr/bin/env python3
"""The paper's experiment: four step responses from hover, in Table 2's layout.

    python tools/step_response.py                 # tables: ours beside the paper's, stepped and flown
    python tools/step_response.py --json          # the same as JSON (the flown rows with "flown": true)
    python tools/step_response.py --plot out.png  # Figs. 13-16 (needs the `plot` extra)

Two tables: the paper's steps (the raw target handed to the position controller, the controllers on the
simulator's state as the paper's model) and the same steps flown as users command them (a GUIDED position
target 1 m from the estimate, through GUIDED's shaping, with the default sensors and navigation filter:
what SET_POSITION_TARGET_LOCAL_NED does), measured on the estimate (LOCAL_POSITION_NED), the truth beside.
Lockstep simulation: the figures are deterministic and independent of the machine.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))   # run from a checkout without installing

from autopilot.params import ParameterError, ParameterRegistry  # noqa: E402
from sitl.analysis.step_response import AXES, PAPER_TABLE2, STEP_SIZE, reference_step, run_step  # noqa: E402
from sitl.link.paramfile import apply_param_file  # noqa: E402
from sitl.world.airframe import FIDELITIES, GEOMETRIES, AirframeError, load_airframe  # noqa: E402

# which gains shape each row (the paper lists k_p, k_i, k_d per row; our cascade has one per loop)
GAINS = {
    "altitude": ("PSC_POSZ_P", "PSC_VELZ_P", "PSC_ACCZ_P", "PSC_ACCZ_I"),
    "x": ("PSC_POSXY_P", "PSC_VELXY_P", "PSC_VELXY_I", "ATC_ANG_PIT_P", "ATC_RAT_PIT_P"),
    "y": ("PSC_POSXY_P", "PSC_VELXY_P", "PSC_VELXY_I", "ATC_ANG_RLL_P", "ATC_RAT_RLL_P"),
    "heading": ("ATC_ANG_YAW_P", "ATC_RAT_YAW_P", "ATC_RAT_YAW_I"),
}
LABEL = {"altitude": "Altitude", "x": "X-Position", "y": "Y-Position", "heading": "Heading"}


def _fmt(v: float, spec: str) -> str:
    return "inf" if math.isinf(v) else format(v, spec)


def flown_table(runs, params: ParameterRegistry | None = None) -> str:
    """The flown steps against the flight-quality goals (sitl.analysis.tuning.flown_goal_s, 5 % overshoot), their
    reference's own figures beside (reference_step: the shaped path alone, which no gain outruns), then the
    truth's."""
    from sitl.analysis.tuning import OVERSHOOT_GOAL_PCT, flown_goal_s
    head = (f"{'':12s} {'Desired':>8s} | {'Settling [sec]':^18s} | {'Over-shooting':^18s} | {'Rising [sec]':>12s} | "
            f"{'reference':^14s} | {'truth':^23s}")
    sub = (f"{'':12s} {'value':>8s} | {'flown':>8s} {'goal':>9s} | {'flown':>8s} {'goal':>8s} | {'flown':>12s} | "
           f"{'settle':>6s} {'over':>7s} | {'settle':>7s} {'over':>6s} {'SS err':>8s}")
    lines = [head, sub, "-" * len(head)]
    for r in runs:
        m, p, t, ref = r.metrics, PAPER_TABLE2[r.axis], r.truth, reference_step(r.axis, params)
        reference = (f"{'-':>6s} {'-':>7s}" if ref is None
                     else f"{_fmt(ref.settle_s, '6.2f')} {_fmt(ref.overshoot_pct, '6.1f')}%")
        lines.append(f"{LABEL[r.axis]:12s} {p['step']:>8s} | {_fmt(m.settle_s, '8.2f')} "
                     f"{'<= ' + format(flown_goal_s(r.axis, ref), '.2f'):>9s} | "
                     f"{_fmt(m.overshoot_pct, '7.1f')}% {'<= ' + format(OVERSHOOT_GOAL_PCT, 'g') + '%':>8s} | "
                     f"{_fmt(m.rise_s, '12.2f')} | {reference} | {_fmt(t.settle_s, '7.2f')} "
                     f"{_fmt(t.overshoot_pct, '5.1f')}% {_fmt(t.sse_pct, '7.2f')}%")
    return "\n".join(lines)


def table(runs, params: ParameterRegistry) -> str:
    head = (f"{'':12s} {'Desired':>8s} | {'Settling Time [sec]':^21s} | {'Over-shooting':^19s} | "
            f"{'Rising Time [sec]':^19s} | {'SS error':>8s}")
    sub = f"{'':12s} {'value':>8s} | {'ours':>9s} {'paper':>11s} | {'ours':>8s} {'paper':>10s} | " \
          f"{'ours':>8s} {'paper':>10s} | {'ours':>8s}"
    lines = [head, sub, "-" * len(head)]
    for r in runs:
        m, p = r.metrics, PAPER_TABLE2[r.axis]
        lines.append(
            f"{LABEL[r.axis]:12s} {p['step']:>8s} | {_fmt(m.settle_s, '9.2f')} {p['settle_s']:11.2f} | "
            f"{_fmt(m.overshoot_pct, '7.1f')}% {p['overshoot_pct']:9.1f}% | "
            f"{_fmt(m.rise_s, '8.2f')} {p['rise_s']:10.2f} | {m.sse_pct:7.2f}%")
    lines.append("")
    lines.append("Gains (ours: cascaded loops in ArduCopter's units; the paper's single-loop k_p, k_i, k_d):")
    for r in runs:
        ours = ", ".join(f"{n}={params[n]:g}" for n in GAINS[r.axis])
        p = PAPER_TABLE2[r.axis]
        lines.append(f"  {LABEL[r.axis]:12s} {ours}")
        lines.append(f"  {'':12s} paper: k_p={p['kp']:g}, k_i={p['ki']:g}, k_d={p['kd']:g}")
    lines.append("")
    lines.append("Rotor commands during the steps [rad/s]: " + ", ".join(
        f"{r.axis} {r.rotor_min:.0f}..{r.rotor_max:.0f}" for r in runs))
    return "\n".join(lines)


def plot(runs, path: str, title: str) -> None:
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise SystemExit("--plot needs matplotlib: pip install 'xquad-sitl[plot]'") from None
    fig, axes = plt.subplots(2, 2, figsize=(11, 7), constrained_layout=True)
    units = {"altitude": "altitude [m]", "x": "x [m]", "y": "y [m]", "heading": "heading [deg]"}
    for ax, r, fig_no in zip(axes.flat, runs, (13, 15, 16, 14)):
        ax.plot(r.t, r.y, label="response")
        ax.axhline(r.target, color="k", lw=0.8, ls="--", label="target")
        band = 0.02 * STEP_SIZE[r.axis]
        ax.axhspan(r.target - band, r.target + band, color="g", alpha=0.15, label="2 % band")
        m = r.metrics
        ax.set_title(f"{LABEL[r.axis]} (cf. Fig. {fig_no}): settle {m.settle_s:.2f} s, "
                     f"overshoot {m.overshoot_pct:.1f} %")
        ax.set_xlabel("time from step [s]")
        ax.set_ylabel(units[r.axis])
        ax.grid(True, alpha=0.3)
        ax.legend(loc="lower right", fontsize=8)
    fig.suptitle(title)
    fig.savefig(path, dpi=110)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print the rows as JSON")
    ap.add_argument("--plot", metavar="FILE.png", help="draw the four responses (needs matplotlib)")
    ap.add_argument("--airframe", default=None, help="airframe YAML file or shipped name (default table1_x)")
    ap.add_argument("--params", default=None, help="parameter overrides (YAML mapping or MAVProxy .parm)")
    ap.add_argument("--fidelity", choices=FIDELITIES, help="override the airframe's model fidelity")
    ap.add_argument("--geometry", choices=GEOMETRIES, help="override the airframe's rotor geometry")
    ap.add_argument("--duration", type=float, default=15.0, help="seconds recorded after each step (default 15)")
    args = ap.parse_args(argv)
    try:
        airframe = load_airframe(args.airframe)
        if args.fidelity or args.geometry:
            airframe = airframe.replace(fidelity=args.fidelity or airframe.fidelity,
                                        geometry=args.geometry or airframe.geometry)

        def params():
            reg = ParameterRegistry.from_defaults()
            if args.params:
                apply_param_file(reg, args.params)
            return reg

        params()  # validate the overrides once, before flying
        runs = [run_step(axis, airframe, params(), duration=args.duration) for axis in AXES]
        flown = [run_step(axis, airframe, params(), duration=args.duration, flown=True) for axis in AXES]
    except (AirframeError, ParameterError, OSError) as exc:
        print(f"step_response: {exc}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps([r.row() for r in runs] + [{**r.row(), "flown": True} for r in flown], indent=2))
    else:
        print(f"Step responses from hover: airframe {airframe.name}, geometry {airframe.geometry}, "
              f"fidelity {airframe.fidelity}, lockstep at 400 Hz\n")
        shown = params()
        from sitl.app.harness import firmware_params_for
        print(table(runs, firmware_params_for(airframe, shown)))
        print("\nThe same steps flown as users command them (GUIDED position targets from the estimate, "
              "shaped as\nArduCopter shapes them; the default sensors and navigation filter; measured on the "
              "estimate, the\nshaped reference alone and the truth beside):\n")
        print(flown_table(flown, shown))
    if args.plot:
        plot(runs, args.plot, f"xquad-sitl step responses ({airframe.name}, {airframe.geometry}, {airframe.fidelity})")
        if not args.json:
            print(f"\nplot written to {args.plot}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
