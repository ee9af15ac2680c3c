#!/usr/bin/env python3
"""Benchmark: a 60 s scripted flight in lockstep, without MAVLink.

Takeoff to 5 m, steps in x, y, altitude and heading, hover.  Prints the
real-time factor (simulated seconds per wall second) and firmware loop steps
(each with its physics) per wall second.  ``--json`` prints
``{"rtf": ..., "steps_per_s": ..., "peak_rss_mb": ...}`` (peak resident memory of the process).  A benchmark, not a test: the figures
depend on the machine and its load.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from sitl.harness import Harness  # noqa: E402

#: (time [s], NED target [m], yaw [deg]) of the scripted flight
SCRIPT = (
    (0.0, (0.0, 0.0, -5.0), 0.0),
    (10.0, (5.0, 0.0, -5.0), 0.0),
    (20.0, (5.0, 5.0, -5.0), 0.0),
    (30.0, (5.0, 5.0, -8.0), 0.0),
    (40.0, (5.0, 5.0, -8.0), 90.0),
    (50.0, (0.0, 0.0, -5.0), 0.0),
)


def fly(duration: float = 60.0, physics_multiple: int = 1) -> dict:
    h = Harness(physics_multiple=physics_multiple)
    fw = h.firmware
    steps = 0
    t_wall = time.perf_counter()
    for i, (t_s, target, yaw_deg) in enumerate(SCRIPT):
        if t_s >= duration:
            break
        if i == 0:
            while not fw.ekf_ready:
                h.step()
                steps += 1
            fw.set_mode(4)                 # GUIDED: the vehicle boots in STABILIZE
            fw.arm()
            fw.takeoff(-target[2])
        else:
            fw.goto(target, math.radians(yaw_deg))
        end_s = SCRIPT[i + 1][0] if i + 1 < len(SCRIPT) else duration
        end_us = int(min(end_s, duration) * 1e6)
        while h.time_us < end_us:
            h.step()
            steps += 1
    wall = time.perf_counter() - t_wall
    sim = h.time_us * 1e-6
    return {"rtf": sim / wall, "steps_per_s": steps / wall, "sim_s": sim, "wall_s": wall,
            "loop_hz": h.firmware.scheduler.loop_rate_hz,
            "physics_hz": h.firmware.scheduler.loop_rate_hz * physics_multiple,
            "final_position_ned": [round(v, 3) for v in (h.vehicle.state.x, h.vehicle.state.y, h.vehicle.state.z)]}


def peak_rss_mb() -> float:
    """Peak resident memory of this process [MB] (interpreter, numpy, pymavlink and the vehicle)."""
    import resource
    kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss      # kilobytes on Linux
    return kb / 1024.0


def pacing(speedup: float, duration: float) -> dict:
    """Run the whole emulator (firmware, GCS, no endpoints) paced at ``speedup``; measure what it achieved."""
    import tempfile

    from sitl.emulator import Emulator, EmulatorConfig
    with tempfile.TemporaryDirectory() as workdir:
        emu = Emulator(EmulatorConfig(outs=[], serves=[], speedup=speedup, workdir=workdir), log=lambda text: None)
        t0 = time.perf_counter()
        emu.run(duration)
        wall = time.perf_counter() - t0
        emu.close()
    achieved = duration / wall
    return {"speedup": speedup, "achieved": achieved, "error_pct": (achieved / speedup - 1.0) * 100.0}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print {rtf, steps_per_s, peak_rss_mb} as JSON")
    ap.add_argument("--duration", type=float, default=60.0, help="simulated seconds (default 60)")
    ap.add_argument("--physics-multiple", type=int, default=1, help="physics steps per firmware loop (default 1)")
    ap.add_argument("--pacing", type=float, metavar="N",
                    help="instead: run the emulator paced at N x real time and report the speed-up achieved")
    args = ap.parse_args(argv)
    if args.pacing:
        r = pacing(args.pacing, args.duration)
        if args.json:
            print(json.dumps(r))
        else:
            print(f"paced at {r['speedup']:g}x for {args.duration:g} simulated s: achieved {r['achieved']:.3f}x "
                  f"({r['error_pct']:+.2f} %)")
        return 0
    r = fly(args.duration, args.physics_multiple)
    r["peak_rss_mb"] = peak_rss_mb()
    if args.json:
        print(json.dumps({"rtf": r["rtf"], "steps_per_s": r["steps_per_s"], "peak_rss_mb": r["peak_rss_mb"]}))
    else:
        print(f"simulated {r['sim_s']:.1f} s in {r['wall_s']:.3f} s wall "
              f"(firmware {r['loop_hz']} Hz, physics {r['physics_hz']} Hz)")
        print(f"real-time factor: {r['rtf']:.1f}x")
        print(f"steps per second: {r['steps_per_s']:.0f}")
        print(f"final position NED [m]: {r['final_position_ned']}")
        print(f"peak memory (RSS) of the process: {r['peak_rss_mb']:.1f} MB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
