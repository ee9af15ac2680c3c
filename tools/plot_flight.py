#!/usr/bin/env python3
"""Plot one flight from its ground-truth log: position, attitude, targets and rotor speeds against
time, and the top-down track, to a PNG (needs the `plot` extra: pip install 'xquad-sitl[plot]').

    python tools/plot_flight.py LOG                  # LOG: a -truth.f64 (or an older -truth.csv), its .tlog, or a folder (latest run)
    python tools/plot_flight.py LOG -o flight.png    # default: beside the log, <log>.png
    python tools/plot_flight.py LOG --start 10 --end 40

The shaded spans are the flight modes (labelled at the top); the grey background is disarmed time.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))   # run from a checkout without installing

from sitl.link.logs import TRUTH_SUFFIX, read_truth  # noqa: E402

MODE_COLOURS = ("#4c72b0", "#dd8452", "#55a868", "#c44e52", "#8172b3", "#937860", "#da8bc3", "#8c8c8c")


def find_truth(log: Path) -> Path:
    """The ground-truth log a user means by ``log`` (raises ``FileNotFoundError`` saying what it looked for)."""
    if log.is_dir():
        runs = sorted([*log.glob(f"*{TRUTH_SUFFIX}"), *log.glob("*-truth.csv")], key=lambda p: p.stat().st_mtime)
        if not runs:
            raise FileNotFoundError(f"{log}: no flight logs (*{TRUTH_SUFFIX}) in this folder")
        return runs[-1]
    if log.suffix == ".tlog":
        for suffix in (TRUTH_SUFFIX, "-truth.csv"):
            truth = log.with_name(log.stem + suffix)
            if truth.exists():
                return truth
        raise FileNotFoundError(f"{log}: its ground-truth log {log.stem + TRUTH_SUFFIX} is not beside it")
    if not log.exists():
        raise FileNotFoundError(f"{log}: no such file")
    return log


def mode_spans(t, modes):
    """[(start, end, mode)] of consecutive equal modes."""
    spans, start = [], 0
    for i in range(1, len(modes) + 1):
        if i == len(modes) or modes[i] != modes[start]:
            spans.append((t[start], t[min(i, len(t) - 1)], modes[start]))
            start = i
    return spans


def heading_deg(yaw_rad):
    """Yaw as a 0..360 heading, broken (NaN) where it wraps so the plot draws no vertical line."""
    import numpy as np

    h = np.degrees(yaw_rad) % 360.0
    out = h.copy()
    out[1:][np.abs(np.diff(h)) > 180.0] = np.nan
    return out


def plot(d: dict, path: Path, title: str) -> None:
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise SystemExit("plot_flight.py needs matplotlib: pip install 'xquad-sitl[plot]'") from None
    import numpy as np

    t = d["time_s"]
    deg = 180.0 / math.pi
    fig = plt.figure(figsize=(14, 10.5), constrained_layout=True)
    grid = fig.add_gridspec(5, 2, width_ratios=(2.2, 1), height_ratios=(0.18, 1, 1, 1, 1))
    strip = fig.add_subplot(grid[0, 0])
    axes = [fig.add_subplot(grid[i, 0], sharex=strip) for i in range(1, 5)]
    track = fig.add_subplot(grid[:, 1])

    colours: dict[str, str] = {}
    for start, end, mode in mode_spans(t, d["mode"]):
        colour = colours.setdefault(mode, MODE_COLOURS[len(colours) % len(MODE_COLOURS)])
        strip.axvspan(start, end, color=colour, alpha=0.6, lw=0)
        strip.text((start + end) / 2, 0.5, mode, ha="center", va="center", fontsize=8, clip_on=True)
        for ax in axes:
            ax.axvspan(start, end, color=colour, alpha=0.06, lw=0)
    strip.fill_between(t, 0, 0.25, where=d["armed"], color="k", lw=0, step="post")
    strip.set_yticks([])
    strip.set_ylim(0, 1)
    strip.set_ylabel("mode", rotation=0, ha="right", va="center")
    strip.tick_params(labelbottom=False)
    strip.set_title("flight mode (black bar: armed)", fontsize=9, loc="left")
    disarmed = ~d["armed"]
    for ax in axes:
        ax.fill_between(t, 0, 1, where=disarmed, transform=ax.get_xaxis_transform(), color="0.85", lw=0,
                        step="post")

    ax = axes[0]
    for col, label, c in (("x_m", "north", "C0"), ("y_m", "east", "C1")):
        ax.plot(t, d[col], c, label=label)
        ax.plot(t, d["target_" + col], c, ls="--", lw=0.9)
    ax.plot(t, -d["z_m"], "C2", label="altitude")
    ax.plot(t, -d["target_z_m"], "C2", ls="--", lw=0.9)
    ax.set_ylabel("position [m]")
    ax.legend(loc="upper left", fontsize=8, ncol=3, title="solid: truth, dashed: target", title_fontsize=8)

    ax = axes[1]
    speed = np.hypot(d["vx_mps"], d["vy_mps"])
    ax.plot(t, speed, "C0", label="ground speed")
    ax.plot(t, -d["vz_mps"], "C2", label="climb rate")
    ax.set_ylabel("velocity [m/s]")
    ax.legend(loc="upper left", fontsize=8, ncol=2)

    ax = axes[2]
    for col, label, c in (("roll_rad", "roll", "C0"), ("pitch_rad", "pitch", "C1")):
        ax.plot(t, d[col] * deg, c, label=label)
        ax.plot(t, d["target_" + col] * deg, c, ls="--", lw=0.9)
    ax.set_ylabel("roll, pitch [deg]")
    yaw = ax.twinx()
    yaw.plot(t, heading_deg(d["yaw_rad"]), "C3", lw=0.9, label="yaw")
    yaw.plot(t, heading_deg(d["target_yaw_rad"]), "C3", ls="--", lw=0.8)
    yaw.set_ylabel("yaw [deg]", color="C3")
    yaw.set_ylim(0, 360)
    lines = ax.get_legend_handles_labels()
    ylines = yaw.get_legend_handles_labels()
    ax.legend(lines[0] + ylines[0], lines[1] + ylines[1], loc="upper left", fontsize=8, ncol=3)

    ax = axes[3]
    for i in range(1, 5):
        ax.plot(t, d[f"rotor{i}_radps"], f"C{i - 1}", lw=0.9, label=f"rotor {i}")
        ax.plot(t, d[f"cmd{i}_radps"], f"C{i - 1}", ls=":", lw=0.7)
    ax.set_ylabel("rotor speed [rad/s]")
    ax.set_xlabel("simulated time [s]")
    ax.legend(loc="upper left", fontsize=8, ncol=4, title="solid: rotor, dotted: command", title_fontsize=8)
    for ax in axes[:-1]:
        ax.tick_params(labelbottom=False)
    for ax in axes:
        ax.grid(alpha=0.3)
    strip.set_xlim(t[0], t[-1])

    track.plot(d["y_m"], d["x_m"], "C0", label="track")
    track.plot(d["target_y_m"], d["target_x_m"], "k", ls="--", lw=0.8, label="target")
    track.plot(d["y_m"][0], d["x_m"][0], "go", label="start")
    track.plot(d["y_m"][-1], d["x_m"][-1], "rs", label="end")
    track.plot(0, 0, "k^", label="home")
    track.set_xlabel("east [m]")
    track.set_ylabel("north [m]")
    track.set_aspect("equal", adjustable="datalim")
    track.grid(alpha=0.3)
    track.legend(fontsize=8)
    track.set_title("top-down track")
    fig.suptitle(title)
    fig.savefig(path, dpi=100)
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    ap.add_argument("log", type=Path, help="a -truth.f64 (or -truth.csv), its .tlog, or a folder of logs (the latest run)")
    ap.add_argument("-o", "--output", type=Path, default=None, help="PNG to write (default: <log>.png)")
    ap.add_argument("--start", type=float, default=None, help="first simulated second to plot")
    ap.add_argument("--end", type=float, default=None, help="last simulated second to plot")
    args = ap.parse_args(argv)
    try:
        truth = find_truth(args.log)
        d = read_truth(truth)
    except (OSError, ValueError) as exc:
        print(f"plot_flight.py: error: {exc}", file=sys.stderr)
        return 2
    t = d["time_s"]
    keep = (t >= (args.start if args.start is not None else -math.inf)) & \
           (t <= (args.end if args.end is not None else math.inf))
    if keep.sum() < 2:
        print(f"plot_flight.py: error: {truth}: fewer than two rows between --start and --end "
              f"(the log spans {t[0]:.2f}..{t[-1]:.2f} s)", file=sys.stderr)
        return 2
    d = {k: v[keep] for k, v in d.items()}
    stem = truth.name
    for suffix in (TRUTH_SUFFIX, "-truth.csv", ".f64", ".csv"):
        stem = stem.removesuffix(suffix)
    out = args.output or truth.with_name(stem + ".png")
    plot(d, out, f"{truth.name}: {d['time_s'][0]:.1f}..{d['time_s'][-1]:.1f} s")
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
