#!/usr/bin/env python3
"""Benchmark: a 60 s scripted flight in lockstep, without MAVLink; ``--process``: the real emulator.

``--process`` measures what users run: ``xquad-sitl --speedup max`` in a subprocess with the default
shape (two UDP outputs, a TCP server, the .tlog, truth CSV and onboard .BIN logs), flown GUIDED by a
pymavlink ground station in this process.  It reports the wall time to the first HEARTBEAT and to an
accepted arm, the real-time factor on the ground and flying (the vehicle's ``time_boot_ms`` against the
wall clock), the longest single loop step (from the emulator's closing report) and the emulator's peak
resident memory.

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

from sitl import kernel  # noqa: E402
from sitl.harness import CHUNK_STEPS, Harness  # noqa: E402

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
    kernel.start_compiling(wait=True)      # the compiled flight core, when numba is there (not timed)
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
            steps += h.advance(min(CHUNK_STEPS, (end_us - h.time_us) // h.period_us))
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


def spiral(minutes: float = 10.0) -> dict:
    """The worst single step while SmartRTL keeps the path of a slow outward spiral (GUIDED targets every second,
    1 m further out per turn): its clean-up must never stall the loop."""
    h = Harness()
    fw = h.firmware
    while not fw.ekf_ready:
        h.step()
    fw.set_mode(4)
    fw.arm()
    fw.takeoff(10.0)
    h.run_for(8.0)
    worst = 0.0
    clock = time.perf_counter
    steps = 0
    t_end = h.time_us + int(minutes * 60e6)
    angle = 0.0
    while h.time_us < t_end:
        radius = 5.0 + angle / (2 * math.pi) * 3.0
        fw.goto((radius * math.cos(angle), radius * math.sin(angle), -10.0))
        angle += 4.0 / max(radius, 1.0)              # about 4 m along the spiral a second
        end = h.time_us + 1_000_000
        while h.time_us < end:
            t0 = clock()
            done = h.advance(min(CHUNK_STEPS, (end - h.time_us) // h.period_us))
            spent = clock() - t0
            if spent > worst:
                worst = spent
            steps += done
    return {"minutes": minutes, "worst_step_ms": worst * 1e3, "points": len(fw.breadcrumbs.points),
            "smartrtl_active": fw.breadcrumbs.active, "steps": steps}


def process(ground_s: float = 4.0, flying_s: float = 8.0, settle_s: float = 2.0) -> dict:
    """The real emulator at --speedup max, flown from a pymavlink ground station (see the module docstring)."""
    import signal
    import socket
    import subprocess
    import tempfile

    from pymavlink import mavutil

    from sitl.testing import free_port, process_status_mb

    gcs_port, second_port = free_port(socket.SOCK_DGRAM), free_port(socket.SOCK_DGRAM)
    tcp_port = free_port(socket.SOCK_STREAM)
    with tempfile.TemporaryDirectory() as workdir:
        import os
        profile = ["-m", "cProfile", "-o", os.environ["BENCH_PROFILE"]] if os.environ.get("BENCH_PROFILE") else []
        args = [sys.executable, *profile, "-m", "sitl", "--speedup", "max", "--workdir", workdir,
                "--out", f"udp:127.0.0.1:{gcs_port}", "--out", f"udp:127.0.0.1:{second_port}",
                "--serve", f"tcp:127.0.0.1:{tcp_port}"]
        gcs = mavutil.mavlink_connection(f"udpin:127.0.0.1:{gcs_port}", source_system=255)
        t0 = time.perf_counter()
        proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            hb = gcs.wait_heartbeat(timeout=60)
            if hb is None:
                raise RuntimeError("no heartbeat from the emulator")
            first_heartbeat_s = time.perf_counter() - t0

            def rtf_over(seconds: float, every=None) -> float:
                """Simulated time per wall second over ``seconds`` of wall time, from time_boot_ms."""
                first = last = None
                end = time.perf_counter() + seconds
                next_call = 0.0
                while time.perf_counter() < end:
                    now = time.perf_counter()
                    if every is not None and now >= next_call:
                        every()
                        next_call = now + 0.5
                    m = gcs.recv_match(type=["ATTITUDE", "SYSTEM_TIME", "GLOBAL_POSITION_INT"], blocking=True,
                                       timeout=0.2)
                    if m is None:
                        continue
                    sample = (time.perf_counter(), m.time_boot_ms)
                    if first is None:
                        first = sample
                    last = sample
                if first is None or last[0] <= first[0]:
                    return float("nan")
                return (last[1] - first[1]) * 1e-3 / (last[0] - first[0])

            def command(cmd, *params) -> int | None:
                gcs.mav.command_long_send(1, 1, cmd, 0, *params, *([0] * (7 - len(params))))
                ack = gcs.recv_match(type="COMMAND_ACK", blocking=True, timeout=2.0,
                                     condition=f"COMMAND_ACK.command=={cmd}")
                return None if ack is None else ack.result

            command(mavutil.mavlink.MAV_CMD_DO_SET_MODE, 1, 4)
            armable_s = None
            while time.perf_counter() - t0 < 60:
                if command(mavutil.mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1) == 0:
                    armable_s = time.perf_counter() - t0
                    break
            command(mavutil.mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 0)
            rtf_over(settle_s)           # the first seconds: numba loads (or compiles) the physics step meanwhile
            ground_rtf = rtf_over(ground_s)                    # disarmed on the ground
            command(mavutil.mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1)
            command(mavutil.mavlink.MAV_CMD_NAV_TAKEOFF, 0, 0, 0, 0, 0, 0, 10)
            rtf_over(1.0)                                      # the climb (many simulated seconds)
            legs = iter([(20, 0), (20, 20), (0, 20), (0, 0)] * 100)

            def new_leg():
                n, e = next(legs)
                gcs.mav.set_position_target_local_ned_send(0, 1, 1, mavutil.mavlink.MAV_FRAME_LOCAL_NED,
                                                           0b110111111000, n, e, -10, 0, 0, 0, 0, 0, 0, 0, 0)
            flying_rtf = rtf_over(flying_s, every=new_leg)
            rss = process_status_mb(proc.pid, "VmHWM")
        finally:
            proc.send_signal(signal.SIGTERM)
            try:
                _out, err = proc.communicate(timeout=30)
            except subprocess.TimeoutExpired:
                proc.kill()
                _out, err = proc.communicate()
            gcs.close()
    longest = float("nan")
    for line in (_out + err).splitlines():
        if "longest step" in line:
            longest = float(line.rsplit("longest step", 1)[1].split()[0])
    return {"first_heartbeat_s": first_heartbeat_s, "armable_s": armable_s, "ground_rtf": ground_rtf,
            "flying_rtf": flying_rtf, "longest_step_ms": longest, "peak_rss_mb": rss}


def _emit(args, result: dict, lines) -> int:
    """``result`` as JSON with --json, else the lines ``lines(result)`` makes of it."""
    print(json.dumps(result) if args.json else "\n".join(lines(result)))
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print {rtf, steps_per_s, peak_rss_mb} as JSON")
    ap.add_argument("--duration", type=float, default=60.0, help="simulated seconds (default 60)")
    ap.add_argument("--physics-multiple", type=int, default=1, help="physics steps per firmware loop (default 1)")
    ap.add_argument("--pacing", type=float, metavar="N",
                    help="instead: run the emulator paced at N x real time and report the speed-up achieved")
    ap.add_argument("--spiral", type=float, metavar="MIN",
                    help="instead: the worst single step over a MIN-minute outward spiral (SmartRTL's clean-up)")
    ap.add_argument("--process", action="store_true",
                    help="instead: the real xquad-sitl --speedup max process flown from a pymavlink ground station")
    args = ap.parse_args(argv)
    if args.spiral:
        return _emit(args, spiral(args.spiral), lambda r: [
            f"{r['minutes']:g} min outward spiral: worst single step {r['worst_step_ms']:.2f} ms "
            f"(SmartRTL {'active' if r['smartrtl_active'] else 'deactivated'}, {r['points']} points kept)"])
    if args.process:
        return _emit(args, process(), lambda r: [
            "xquad-sitl --speedup max (two UDP outputs, a TCP server, .tlog, truth CSV and .BIN logs), "
            "one pymavlink ground station",
            f"first HEARTBEAT after {r['first_heartbeat_s']:.2f} s wall, armable after {r['armable_s']:.2f} s",
            f"real-time factor on the ground: {r['ground_rtf']:.1f}x; flying GUIDED: {r['flying_rtf']:.1f}x",
            f"longest single step: {r['longest_step_ms']:.2f} ms; peak memory (RSS): {r['peak_rss_mb']:.1f} MB"])
    if args.pacing:
        return _emit(args, pacing(args.pacing, args.duration), lambda r: [
            f"paced at {r['speedup']:g}x for {args.duration:g} simulated s: achieved {r['achieved']:.3f}x "
            f"({r['error_pct']:+.2f} %)"])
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
