#!/usr/bin/env python3
"""Benchmark: what the flight core buys, in the configurations users run.

Default: the in-process figures -- a 60 s scripted GUIDED flight of a :class:`sitl.Simulator` in lockstep
(no MAVLink, no sockets) and :class:`sitl.core.batch.Batch` at N = 1, 10, 100, 1000 and 10000 vehicles
(vehicle loop periods per wall second, the whole cascade and physics each).  Takeoff to 5 m, steps in
x, y, altitude and heading, hover.

``--process`` measures what users run: ``xquad-sitl --speedup max`` in a subprocess with the default
shape (two UDP outputs, a TCP server, the .tlog, truth log and onboard .BIN logs), flown GUIDED by a
pymavlink ground station in this process.  It reports the wall time to the first HEARTBEAT and to an
accepted arm, the real-time factor (the vehicle's ``time_boot_ms`` against the wall clock) on the ground,
flying to a new target every 0.5 s of wall time (at these speeds mostly holding at it) and always on a
path (a target moved along a circle every 0.5 s of simulated time), the longest single step (from the
emulator's closing report) and the emulator's peak resident memory.  ``--clients``: the cost of each more UDP client (µs per loop period); ``--spiral``:
the worst step over a SmartRTL spiral; ``--pacing N``: the speed-up achieved when paced; ``--all``: every
figure.  ``--json`` prints them as JSON.  A benchmark, not a test: the figures depend on the machine and
its load.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from sitl.app.harness import MAX_CHUNK, Harness  # noqa: E402
from sitl.core import jit  # noqa: E402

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
    """The scripted flight of a Simulator in lockstep (the compiled flight core ready beforehand)."""
    from sitl import Simulator
    jit.start_compiling(wait=True)      # the compiled flight core, when numba is there (not timed)
    sim = Simulator(physics_multiple=physics_multiple)
    fw = sim.firmware
    t_wall = time.perf_counter()
    for i, (t_s, target, yaw_deg) in enumerate(SCRIPT):
        if t_s >= duration:
            break
        if i == 0:
            sim.run(2.0, until=lambda s: s.firmware.ekf_ready)
            sim.set_mode("GUIDED")                 # the vehicle boots in STABILIZE
            sim.arm()
            sim.takeoff(-target[2])
        else:
            sim.goto(*target, yaw_deg)
        end_s = min(SCRIPT[i + 1][0] if i + 1 < len(SCRIPT) else duration, duration)
        sim.run(end_s - sim.time_s)
    wall = time.perf_counter() - t_wall
    h = sim.harness
    steps = h.firmware.scheduler.ticks
    return {"rtf": sim.time_s / wall, "steps_per_s": steps / wall, "sim_s": sim.time_s, "wall_s": wall,
            "loop_hz": fw.scheduler.loop_rate_hz, "physics_hz": fw.scheduler.loop_rate_hz * physics_multiple,
            "final_position_ned": [round(v, 3) for v in (h.vehicle.state.x, h.vehicle.state.y, h.vehicle.state.z)]}


def batch(sizes=(1, 10, 100, 1000, 10000), vehicle_steps: int = 2_000_000) -> dict:
    """Vehicle loop periods per wall second of :class:`sitl.core.batch.Batch` at each size: every vehicle
    flies a 3 m step from hover (``vehicle_steps`` in all per size, at least 100 periods)."""
    from sitl.core.batch import Batch
    jit.start_compiling(wait=True)
    out = {}
    for n in sizes:
        b = Batch(n, positions=[(0.0, 0.0, -10.0)] * n)
        b.set_targets((3.0, 1.0, -11.0), 0.5)
        b.step(4)                               # (the first call of a size is not timed)
        periods = max(100, vehicle_steps // n)
        t0 = time.perf_counter()
        b.step(periods)
        wall = time.perf_counter() - t0
        out[n] = n * periods / wall
    return out


def peak_rss_mb() -> float:
    """Peak resident memory of this process [MB] (interpreter, numpy, pymavlink and the vehicle)."""
    import resource
    kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss      # kilobytes on Linux
    return kb / 1024.0


def pacing(speedup: float, duration: float) -> dict:
    """Run the whole emulator (firmware, GCS, no endpoints) paced at ``speedup``; measure what it achieved."""
    import tempfile

    from sitl.app.emulator import Emulator, EmulatorConfig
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
            done = h.advance(min(MAX_CHUNK, (end - h.time_us) // h.period_us))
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

    from sitl.api.testing import free_port, process_status_mb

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

            def rtf_over(seconds: float, every=None, every_sim=None) -> float:
                """Simulated time per wall second over ``seconds`` of wall time, from time_boot_ms;
                ``every()`` called every 0.5 s of wall time, ``every_sim(ms)`` every 0.5 s of simulated time."""
                first: tuple[float, int] | None = None
                last: tuple[float, int] | None = None
                end = time.perf_counter() + seconds
                next_call = 0.0
                next_sim_ms = None
                while time.perf_counter() < end:
                    now = time.perf_counter()
                    if every is not None and now >= next_call:
                        every()
                        next_call = now + 0.5
                    m = gcs.recv_match(type=["ATTITUDE", "SYSTEM_TIME", "GLOBAL_POSITION_INT"], blocking=True,
                                       timeout=0.2)
                    if m is None:
                        continue
                    if every_sim is not None and (next_sim_ms is None or m.time_boot_ms >= next_sim_ms):
                        every_sim(m.time_boot_ms)
                        next_sim_ms = m.time_boot_ms + 500
                    sample = (time.perf_counter(), m.time_boot_ms)
                    if first is None:
                        first = sample
                    last = sample
                if first is None or last is None or last[0] <= first[0]:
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

            def along_a_circle(time_ms: int) -> None:
                """A target 8 m ahead on a circle of 30 m flown at 5 m/s: the vehicle never arrives."""
                angle = time_ms * 1e-3 * 5.0 / 30.0 + 8.0 / 30.0
                gcs.mav.set_position_target_local_ned_send(0, 1, 1, mavutil.mavlink.MAV_FRAME_LOCAL_NED,
                                                           0b110111111000, 30 * math.cos(angle),
                                                           30 * math.sin(angle), -10, 0, 0, 0, 0, 0, 0, 0, 0)
            path_rtf = rtf_over(flying_s, every_sim=along_a_circle)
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
            "flying_rtf": flying_rtf, "path_rtf": path_rtf, "longest_step_ms": longest, "peak_rss_mb": rss}


def clients(counts=(1, 5), seconds: float = 30.0, kind: str = "udp") -> dict:
    """The wall time per loop period of the emulator (in this process, lockstep, logs off, hovering in
    GUIDED) with each number of clients in ``counts`` -- UDP outputs to sockets bound here, or TCP
    connections to its server (``kind``), never read: the sending is what costs -- and the cost of each
    additional client [us per loop period] from the first and last count."""
    import socket
    import tempfile

    from sitl.api.testing import free_port
    from sitl.app.emulator import Emulator, EmulatorConfig
    jit.start_compiling(wait=True)
    per_step = {}
    for count in counts:
        sockets = []
        with tempfile.TemporaryDirectory() as workdir:
            if kind == "udp":
                sockets = [socket.socket(socket.AF_INET, socket.SOCK_DGRAM) for _ in range(count)]
                for sink in sockets:
                    sink.bind(("127.0.0.1", 0))
                config = EmulatorConfig(outs=[("127.0.0.1", sink.getsockname()[1]) for sink in sockets], serves=[],
                                        speedup=None, workdir=workdir)
            else:
                port = free_port(socket.SOCK_STREAM)
                config = EmulatorConfig(outs=[], serves=[("127.0.0.1", port)], speedup=None, workdir=workdir)
            emu = Emulator(config, log=lambda text: None)
            if kind == "tcp":
                for _ in range(count):
                    client = socket.create_connection(("127.0.0.1", port))
                    client.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 22)
                    sockets.append(client)
            emu.run(1.0)
            fw = emu.firmware
            fw.set_mode(4)
            fw.arm()
            fw.takeoff(5.0)
            emu.run(5.0)
            t0 = time.perf_counter()
            emu.run(seconds)
            wall = time.perf_counter() - t0
            channels = len(fw.gcs.channels)
            emu.close()
        for sock in sockets:
            sock.close()
        if channels != count:
            raise RuntimeError(f"{count} {kind} clients asked for, {channels} channels served")
        per_step[count] = wall / (seconds * 1e6 / emu.harness.period_us) * 1e6
    lo, hi = counts[0], counts[-1]
    return {"kind": kind, "us_per_step": per_step, "us_per_extra_client": (per_step[hi] - per_step[lo]) / (hi - lo)}


# --- the side-by-side benchmark: the workloads against ArduCopter SITL, and the goals, in one results file -------
RESULTS = Path(__file__).resolve().parent / "bench_results.json"
README = Path(__file__).resolve().parent.parent / "README.md"
PAGE = Path(__file__).resolve().parent.parent / "docs" / "benchmark.md"
TABLE_BEGIN, TABLE_END = "<!-- benchmark-table: generated by tools/bench.py --readme from tools/bench_results.json -->", \
    "<!-- /benchmark-table -->"
RATIO_GOAL = 3.0          # each workload: at least this many times ArduCopter SITL's real-time factor


def side_by_side(names=None, seconds: float = 5.0) -> dict:
    """Each workload of :data:`tools.workloads.WORKLOADS` (``names``: some of them) flown on ``xquad-sitl
    --speedup max`` and, where ArduCopter SITL is here (``../shared/peer/arducopter-sitl`` or
    ``$ARDUPILOT_SITL``), on it, one after the other: name -> title, both real-time factors, their ratio."""
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import workloads as w

    jit.start_compiling(wait=True)            # (numba's cache written: the emulator loads it at once)
    peer = w.peer_binary()
    out = {}
    for name in names or list(w.WORKLOADS):
        workload = w.WORKLOADS[name]
        xquad = w.measure("xquad", workload, seconds)["rtf"]
        arducopter = w.measure("arducopter", workload, seconds)["rtf"] if peer is not None else None
        out[name] = {"title": workload.title, "xquad": xquad, "arducopter": arducopter,
                     "ratio": xquad / arducopter if arducopter else None}
    return out


def input_cost(seconds: float = 10.0) -> dict:
    """The cheap input path (:meth:`autopilot.copter.wake.WakeTable.take_inputs`): the wall time per message of
    a 50 Hz stream of each kind a ground station streams at a vehicle hovering in GUIDED, in process (decode,
    handler, the wake table's entries read again) -- and the firmware's rounds per simulated second meanwhile."""
    from pymavlink.dialects.v20 import ardupilotmega as mavlink

    from autopilot.copter import wake
    from autopilot.hal import Link

    jit.start_compiling(wait=True)
    c = mavlink
    kinds = {
        "SET_POSITION_TARGET_LOCAL_NED (position)": lambda t: c.MAVLink_set_position_target_local_ned_message(
            0, 1, 1, c.MAV_FRAME_LOCAL_NED, 0b110111111000, 30 * math.cos(t / 6e3) - 30, 30 * math.sin(t / 6e3),
            -10.0, 0, 0, 0, 0, 0, 0, 0, 0),
        "SET_POSITION_TARGET_LOCAL_NED (position and velocity)": lambda t: c.MAVLink_set_position_target_local_ned_message(
            0, 1, 1, c.MAV_FRAME_LOCAL_NED, 0b110111000000, 30 * math.cos(t / 6e3) - 30, 30 * math.sin(t / 6e3),
            -10.0, -5 * math.sin(t / 6e3), 5 * math.cos(t / 6e3), 0, 0, 0, 0, 0, 0),
        "SET_ATTITUDE_TARGET": lambda t: c.MAVLink_set_attitude_target_message(
            0, 1, 1, 0b111, [1.0, 0.0, 0.0, 0.0], 0, 0, 0, 0.5),
        "RC_CHANNELS_OVERRIDE": lambda t: c.MAVLink_rc_channels_override_message(1, 1, 1500, 1500, 1500, 1500, 0, 0,
                                                                                 0, 0),
        "HEARTBEAT": lambda t: c.MAVLink_heartbeat_message(6, 8, 0, 0, 0, 3),
    }
    out = {}
    for name, make in kinds.items():
        h = Harness()
        fw = h.firmware
        link = Link("bench")
        fw.gcs.add_link(link)
        enc = mavlink.MAVLink(None, srcSystem=255, srcComponent=190)
        h.run_for(2.0)
        fw.set_mode(4)
        fw.arm()
        fw.takeoff(10.0)
        h.run_for(8.0)
        spent, calls = 0.0, 0
        take = wake.WakeTable.take_inputs
        clock = time.perf_counter
        rounds0, t0 = fw.rounds, h.time_us
        end = h.time_us + int(seconds * 1e6)
        next_ms = h.time_us // 1000
        while h.time_us < end:
            now_ms = h.time_us // 1000
            if now_ms >= next_ms:
                link.deliver(make(now_ms).pack(enc))
                next_ms += 20
                w0 = clock()
                take(fw.wake, h.time_us)        # (what advance() does with it first)
                spent += clock() - w0
                calls += 1
            h.advance(max(1, min(MAX_CHUNK, (next_ms * 1000 - h.time_us) // h.period_us)), resume=True)
            link.drain()
        out[name] = {"us_per_message": spent / calls * 1e6,
                     "rounds_per_s": (fw.rounds - rounds0) / ((h.time_us - t0) * 1e-6)}
    return out


def machine() -> dict:
    """What the figures were measured on."""
    import os
    import platform
    cpu = platform.processor() or "?"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return {"cpu": cpu, "cores": os.cpu_count(), "python": platform.python_version(), "system": platform.system()}


def goals(seconds: float = 5.0, spiral_min: float = 10.0) -> dict:
    """Every figure the README's table reports, measured in one sitting."""
    import datetime
    import os
    import subprocess
    results: dict = {"date": datetime.date.today().isoformat(), "machine": machine(),
                     "workloads": side_by_side(None, seconds)}
    results["inputs"] = input_cost()
    results["process"] = process()
    results["simulator"] = fly(60.0, 1)
    results["spiral"] = spiral(spiral_min)
    results["pacing"] = [dict(pacing(x, 20.0), duration_s=20.0) for x in (1.0, 10.0)]
    plain = subprocess.run([sys.executable, str(Path(__file__).resolve()), "--json", "--duration", "20",
                            "--batch-sizes", "1"], capture_output=True, text=True, check=True,
                           env=dict(os.environ, XQUAD_JIT="0"))
    results["plain_simulator"] = json.loads(plain.stdout)["rtf"]
    return results


def _x(value: float | None, unit: str = "x", digits: int = 0) -> str:
    return "--" if value is None else f"{value:.{digits}f}{unit}"


def _met(ok: bool) -> str:
    return " (met)" if ok else " (**not met**)"


#: the workloads of the README's small table (the documentation's benchmark page has them all)
README_ROWS = ("default", "mavproxy", "offboard", "signed", "swarm")


def render_small_table(r: dict) -> str:
    """The README's table: a few of the workloads side by side, from a results file's contents."""
    m = r["machine"]
    lines = [f"Measured {r['date']} on {m['cpu']} ({m['cores']} cores), both at full speed, one pymavlink ground "
             "station each:", "", "| workload | xquad-sitl | ArduCopter SITL | ratio |", "|---|---|---|---|"]
    for name in README_ROWS:
        row = r["workloads"][name]
        lines.append(f"| {row['title']} | {_x(row['xquad'])} | {_x(row['arducopter'])} | {_x(row['ratio'], 'x', 1)} |")
    return "\n".join(lines)


def render_table(r: dict) -> str:
    """The documentation's Benchmark table from a results file's contents."""
    m = r["machine"]
    lines = [f"Measured {r['date']} on {m['cpu']} ({m['cores']} cores, Python {m['python']}): `python tools/bench.py "
             "--all --save` measures every figure of this table and writes `tools/bench_results.json`, "
             "`python tools/bench.py --readme` puts it here.", "",
             "| figure | xquad-sitl | ArduCopter SITL | ratio | goal |", "|---|---|---|---|---|"]
    for name, row in r["workloads"].items():
        ratio = row["ratio"]
        said = "" if ratio is None else _met(ratio >= RATIO_GOAL)
        lines.append(f"| {row['title']} (`{name}`) | {_x(row['xquad'])} | {_x(row['arducopter'])} | "
                     f"{_x(ratio, 'x', 1)} | >= {RATIO_GOAL:g}x{said} |")
    p = r["process"]
    sim, spiral_r, plain = r["simulator"], r["spiral"], r["plain_simulator"]
    pace = {round(x["speedup"]): x for x in r["pacing"]}
    met = _met
    lines += [
        f"| `Simulator` in lockstep (no MAVLink), the default sensors and filter | {_x(sim['rtf'])} | | | "
        f">= 1000x{met(sim['rtf'] >= 1000)} |",
        f"| the same, plain Python (`XQUAD_JIT=0`) | {_x(plain)} | | | |",
        *(f"| a {name} between runs, a 50 Hz stream (in process) | {row['us_per_message']:.0f} us a message, "
          f"{row['rounds_per_s']:.0f} rounds/s | | | <= 20 us{met(row['us_per_message'] <= 20.0)}, <= 15 rounds/s"
          f"{met(row['rounds_per_s'] <= 15.0)} |" for name, row in r["inputs"].items()),
        f"| first HEARTBEAT / armable, wall | {p['first_heartbeat_s']:.2f} s / {p['armable_s']:.2f} s | | | "
        f"<= 1 s{met(p['first_heartbeat_s'] <= 1.0)} |",
        f"| worst single step over a {spiral_r['minutes']:g}-minute SmartRTL spiral | {spiral_r['worst_step_ms']:.1f} ms | "
        f"| | <= 5 ms{met(spiral_r['worst_step_ms'] <= 5.0)} |",
        f"| paced at 1x / 10x for 20 s | {pace[1]['achieved']:.4f}x / {pace[10]['achieved']:.3f}x | | | within 0.1 %"
        f"{met(abs(pace[1]['error_pct']) <= 0.1 and abs(pace[10]['error_pct']) <= 0.1)} |",
        f"| peak memory (RSS) of `xquad-sitl --speedup max` | {p['peak_rss_mb']:.0f} MB | | | |",
    ]
    return "\n".join(lines)


def update_pages(results_path: Path = RESULTS, check: bool = False) -> int:
    """The full table into the documentation's benchmark page, the small one into the README (``check``: only
    say whether they are there already; 1 if not)."""
    return max(update_readme(results_path, PAGE, check), update_readme(results_path, README, check, small=True))


def update_readme(results_path: Path = RESULTS, readme_path: Path = PAGE, check: bool = False,
                  small: bool = False) -> int:
    """Put the table of ``results_path`` between a page's markers (``small``: the README's few rows;
    ``check``: only say whether it is there already; 1 if not)."""
    results = json.loads(results_path.read_text())
    table = render_small_table(results) if small else render_table(results)
    text = readme_path.read_text()
    begin, end = text.find(TABLE_BEGIN), text.find(TABLE_END)
    if begin < 0 or end < begin:
        print(f"{readme_path}: no benchmark table markers", file=sys.stderr)
        return 2
    new = text[:begin + len(TABLE_BEGIN)] + "\n" + table + "\n" + text[end:]
    if check:
        if new != text:
            print(f"{readme_path}'s benchmark table is not {results_path.name}'s: run tools/bench.py --readme",
                  file=sys.stderr)
            return 1
        return 0
    readme_path.write_text(new)
    return 0


def _lines_workloads(r: dict) -> list[str]:
    return [f"{name:12s} xquad-sitl {row['xquad']:7.1f}x   ArduCopter SITL "
            f"{'--' if row['arducopter'] is None else format(row['arducopter'], '6.1f') + 'x'}   ratio "
            f"{'--' if row['ratio'] is None else format(row['ratio'], '5.2f')}   {row['title']}"
            for name, row in r.items()]


def _emit(args, result, lines) -> int:
    """``result`` as JSON with --json, else the lines ``lines(result)`` makes of it."""
    print(json.dumps(result) if args.json else "\n".join(lines(result)))
    return 0


def _lines_in_process(r: dict) -> list[str]:
    return [f"Simulator in lockstep (no MAVLink): {r['sim_s']:.1f} simulated s in {r['wall_s']:.3f} s wall "
            f"(firmware {r['loop_hz']} Hz, physics {r['physics_hz']} Hz): real-time factor {r['rtf']:.0f}x, "
            f"{r['steps_per_s']:.0f} loop periods/s; final position NED [m] {r['final_position_ned']}",
            "Batch (the whole cascade and physics per vehicle, one core): " + ", ".join(
                f"N={n}: {rate / 1e6:.2f}M" for n, rate in r["batch"].items()) + " vehicle-steps/s",
            f"peak memory (RSS) of this process: {r['peak_rss_mb']:.1f} MB"]


def _lines_process(r: dict) -> list[str]:
    return ["xquad-sitl --speedup max (two UDP outputs, a TCP server, .tlog, truth log and .BIN logs), "
            "one pymavlink ground station",
            f"first HEARTBEAT after {r['first_heartbeat_s']:.2f} s wall, armable after {r['armable_s']:.2f} s",
            f"real-time factor on the ground: {r['ground_rtf']:.1f}x; flying GUIDED to a new target every 0.5 s "
            f"of wall time: {r['flying_rtf']:.1f}x; always on a path (a new target every 0.5 s of simulated "
            f"time): {r['path_rtf']:.1f}x",
            f"longest single step: {r['longest_step_ms']:.2f} ms; peak memory (RSS): {r['peak_rss_mb']:.1f} MB"]


def _lines_clients(results: list) -> list[str]:
    lines = []
    for r in results:
        kind = r["kind"].upper()
        lines += [f"emulator with {n} {kind} client(s): {us:.2f} us per loop period" for n, us in r["us_per_step"].items()]
        lines.append(f"each additional {kind} client (its default telemetry included): "
                     f"{r['us_per_extra_client']:.2f} us per loop period")
    return lines


def _lines_spiral(r: dict) -> list[str]:
    return [f"{r['minutes']:g} min outward spiral: worst single step {r['worst_step_ms']:.2f} ms "
            f"(SmartRTL {'active' if r['smartrtl_active'] else 'deactivated'}, {r['points']} points kept)"]


def _lines_pacing(r: dict) -> list[str]:
    return [f"paced at {r['speedup']:g}x for {r['duration_s']:g} simulated s: achieved {r['achieved']:.3f}x "
            f"({r['error_pct']:+.2f} %)"]


def swarm(count: int, seconds: float = 20.0, flown: int = 3) -> dict:
    """``xquad-sitl --count N`` in this process as the CLI builds it (sitl.app.swarm: the shared UDP output, a
    TCP server, a .tlog per vehicle -- no truth log, the default of --count N > 1 -- each in its own folder), a
    ground station draining the shared port: the wall time until every vehicle is ready to arm, then -- all
    armed and hovering at 10 m in GUIDED, ``flown`` of them sent to a new target 20 m away every 5 s of
    simulated time -- the real-time factor over ``seconds`` of simulated time, and the resident memory each
    vehicle adds."""
    import os
    import socket
    import tempfile
    import threading

    from sitl.api.testing import process_status_mb
    from sitl.app.emulator import EmulatorConfig
    from sitl.app.swarm import EmulatorSwarm, line_offsets, swarm_configs
    jit.start_compiling(wait=True)
    drain = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    drain.bind(("127.0.0.1", 0))
    drain.settimeout(0.2)
    stop = threading.Event()

    def read() -> None:
        while not stop.is_set():
            try:
                drain.recv(65536)
            except OSError:
                pass

    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    with tempfile.TemporaryDirectory(prefix="xquad-bench-swarm-") as workdir:
        warm = EmulatorSwarm(swarm_configs(EmulatorConfig(speedup=None, workdir=str(Path(workdir) / "warm"),
                                                          outs=[drain.getsockname()], serves=[]), 1))
        warm.step(40)
        warm.close()
        rss0 = process_status_mb(os.getpid(), "VmRSS")
        base = EmulatorConfig(speedup=None, workdir=workdir, log_dir=workdir, outs=[drain.getsockname()],
                              serves=[("127.0.0.1", 0)], truth_log=count == 1)   # (the CLI's default)
        t0 = time.perf_counter()
        sw = EmulatorSwarm(swarm_configs(base, count, line_offsets(range(count), 90.0, 10.0)))
        while any(e.firmware.prearm_failure() is not None for e in sw.emulators):
            sw.step()
        ready_s = time.perf_counter() - t0
        try:
            for e in sw.emulators:
                fw = e.firmware
                for ok, why in (fw.set_mode(4), fw.arm(False), fw.takeoff(10.0)):
                    if not ok:
                        raise RuntimeError(f"vehicle {fw.sysid}: {why}")
                fw.wake.now()
            while any(-e.harness.vehicle.state.z < 9.5 for e in sw.emulators):
                sw.step()
            sim0, t1, leg = sw.time_us, time.perf_counter(), 0
            while sw.time_us - sim0 < seconds * 1e6:
                if sw.time_us - sim0 >= leg * 5_000_000:
                    sw.sync()                   # (the vehicles left behind brought up: commanded at the clock)
                    for e in sw.emulators[:flown]:
                        est = e.firmware.est
                        e.firmware.guided_position((est.x + (20.0 if leg % 2 == 0 else -20.0), est.y, -10.0))
                        e.firmware.wake.now()      # (a change from outside, not from a link: the next period is
                        #                            the firmware's, as after a MAVLink command)
                    leg += 1
                sw.step(lazy=True)              # (as xquad-sitl --count N's loop steps it: EmulatorSwarm.run)
            sw.sync()
            wall = time.perf_counter() - t1
            rss1 = process_status_mb(os.getpid(), "VmRSS")
            sim_s = (sw.time_us - sim0) * 1e-6
        finally:
            sw.close()
            stop.set()
            reader.join(timeout=2)
            drain.close()
    return {"vehicles": count, "flown": min(flown, count), "ready_to_arm_s": ready_s, "sim_s": sim_s,
            "wall_s": wall, "rtf": sim_s / wall, "vehicle_rtf": count * sim_s / wall,
            "mb_per_vehicle": (rss1 - rss0) / count}


def _lines_swarm(r: dict) -> list[str]:
    return [f"xquad-sitl --count {r['vehicles']} in one process (shared UDP output, a TCP server, a .tlog "
            f"each): every vehicle ready to arm {r['ready_to_arm_s']:.2f} s wall after start; all hovering at "
            f"10 m in GUIDED, {r['flown']} flying 20 m legs: {r['sim_s']:.0f} simulated s in {r['wall_s']:.2f} s "
            f"wall, real-time factor {r['rtf']:.2f}x ({r['vehicle_rtf']:.0f} vehicle-seconds per wall second); "
            f"{r['mb_per_vehicle']:.1f} MB resident memory per vehicle"]


def swarm_side_by_side(count: int, seconds: float = 20.0) -> dict:
    """``xquad-sitl --count N --speedup max`` (one process) and N ArduCopter SITL processes (``-s 1000 -I i``,
    system ids 1..N) one after the other, every vehicle's telemetry to one UDP port and each vehicle asked by its
    system id for REQUEST_DATA_STREAM(ALL) at 4 Hz, switched to GUIDED, armed and taken off to 10 m, where it
    hovers: each vehicle's real-time factor is its ``time_boot_ms`` against the wall clock over ``seconds`` of
    wall time, from 5 s after the last vehicle reached 9 m."""
    import shutil
    import socket
    import subprocess
    import tempfile

    sys.path.insert(0, str(Path(__file__).resolve().parent))
    import workloads as w
    from pymavlink.dialects.v20 import ardupilotmega as mavlink

    jit.start_compiling(wait=True)            # (numba's cache written: the emulator loads it at once)
    clocks = {mavlink.MAVLINK_MSG_ID_ATTITUDE, mavlink.MAVLINK_MSG_ID_SYSTEM_TIME,
              mavlink.MAVLINK_MSG_ID_GLOBAL_POSITION_INT}
    heartbeat, ack = mavlink.MAVLINK_MSG_ID_HEARTBEAT, mavlink.MAVLINK_MSG_ID_COMMAND_ACK
    enc = mavlink.MAVLink(None, srcSystem=255, srcComponent=190)
    dec = mavlink.MAVLink(None)

    def fly(start, stop) -> dict:
        sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        sock.bind(("127.0.0.1", 0))
        sock.settimeout(0.1)
        port = sock.getsockname()[1]
        handle = start(port)
        addrs: dict[int, tuple] = {}
        first: dict[int, tuple[float, int]] = {}
        last: dict[int, tuple[float, int]] = {}
        armed: dict[int, bool] = {}
        up: set[int] = set()
        asked, t_all, t0 = 0.0, None, time.perf_counter()

        def send(addr, msg) -> None:
            sock.sendto(msg.pack(enc), addr)

        try:
            while True:
                now = time.perf_counter()
                if t_all is None and now - t0 > 600:
                    raise RuntimeError(f"{len(addrs)} of {count} vehicles heard, {len(up)} at 10 m in 600 s")
                if now - asked > 1.0:
                    asked = now
                    for sysid, addr in addrs.items():
                        send(addr, enc.request_data_stream_encode(sysid, 1, 0, 4, 1))
                        if sysid in up:
                            continue
                        if not armed.get(sysid):          # (the takeoff follows the arm's ACK at once: at
                            send(addr, enc.command_long_encode(sysid, 1, mavlink.MAV_CMD_DO_SET_MODE, 0, 1, 4, 0,
                                                               0, 0, 0, 0))          # full speed 10 s of
                            send(addr, enc.command_long_encode(sysid, 1, mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 0,
                                                               1, 0, 0, 0, 0, 0, 0))  # auto-disarm pass quickly)
                if t_all is None and len(up) == count:
                    t_all = now
                since = -1.0 if t_all is None else now - t_all      # (every vehicle up this long)
                measuring = since > 5.0
                if since > 5.0 + seconds:
                    break
                try:
                    data, addr = sock.recvfrom(65535)
                except TimeoutError:
                    continue
                for msgid, frame in w._frames(data):
                    sysid = frame[5] if frame[0] == 0xFD else frame[3]
                    addrs.setdefault(sysid, addr)
                    if msgid in clocks or msgid == heartbeat or msgid == ack:
                        try:
                            m = dec.decode(bytearray(frame))
                        except mavlink.MAVError:
                            continue
                        if msgid == ack:
                            if m.command == mavlink.MAV_CMD_COMPONENT_ARM_DISARM and m.result == 0:
                                armed[sysid] = True
                                send(addr, enc.command_long_encode(sysid, 1, mavlink.MAV_CMD_NAV_TAKEOFF, 0, 0, 0,
                                                                   0, 0, 0, 0, 10.0))
                            continue
                        if msgid == heartbeat:
                            if m.get_srcComponent() == 1:
                                armed[sysid] = bool(m.base_mode & mavlink.MAV_MODE_FLAG_SAFETY_ARMED)
                            continue
                        if msgid == mavlink.MAVLINK_MSG_ID_GLOBAL_POSITION_INT and m.relative_alt > 9000:
                            up.add(sysid)
                        sample = (time.perf_counter(), int(m.time_boot_ms))
                        last[sysid] = sample
                        if measuring:
                            first.setdefault(sysid, sample)
        finally:
            stop(handle)
            sock.close()
        rtfs = [(last[k][1] - first[k][1]) * 1e-3 / (last[k][0] - first[k][0]) for k in first if last[k] != first[k]]
        return {"rtf": sum(rtfs) / len(rtfs), "min_rtf": min(rtfs), "vehicles_measured": len(rtfs)}

    def start_xquad(port: int):
        workdir = tempfile.mkdtemp(prefix="bench-swarm-xquad-")
        proc = subprocess.Popen([sys.executable, "-m", "sitl", "--count", str(count), "--speedup", "max",
                                 "--workdir", workdir, "--out", f"udp:127.0.0.1:{port}", "--serve", "none"],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=str(ROOT))
        return proc, workdir

    def stop_xquad(handle) -> None:
        proc, workdir = handle
        proc.terminate()
        try:
            proc.wait(timeout=60)
        except subprocess.TimeoutExpired:
            proc.kill()
        shutil.rmtree(workdir, ignore_errors=True)

    def start_peers(port: int) -> list:
        # (as sim_vehicle.py --count N starts them, one output each: workloads.Vehicle's start and stop)
        return [w.Vehicle("arducopter", port, i, spare_output=False) for i in range(count)]

    def stop_peers(peers: list) -> None:
        for peer in peers:
            peer.stop()

    ours = fly(start_xquad, stop_xquad)
    theirs = fly(start_peers, stop_peers) if w.peer_binary() is not None else None
    out: dict = {"vehicles": count, "seconds": seconds, "xquad": ours, "arducopter": theirs}
    if theirs is not None:
        out["ratio"] = ours["rtf"] / theirs["rtf"]
    return out


def _lines_swarm_side_by_side(r: dict) -> list[str]:
    x, a = r["xquad"], r["arducopter"]
    lines = [f"{r['vehicles']} vehicles hovering at 10 m in GUIDED, REQUEST_DATA_STREAM(ALL) 4 Hz each, {r['seconds']:g} s of "
             f"wall time: xquad-sitl --count {r['vehicles']} (one process) {x['rtf']:.2f}x real time per vehicle "
             f"(slowest {x['min_rtf']:.2f}x)"]
    if a is None:
        lines.append("ArduCopter SITL: not here (../shared/peer/arducopter-sitl or $ARDUPILOT_SITL)")
    else:
        lines.append(f"ArduCopter SITL, {r['vehicles']} processes: {a['rtf']:.2f}x per vehicle (slowest "
                     f"{a['min_rtf']:.2f}x); ratio {r['ratio']:.1f}x")
    return lines


def in_process(duration: float, physics_multiple: int, sizes=(1, 10, 100, 1000, 10000)) -> dict:
    r = fly(duration, physics_multiple)
    r["batch"] = batch(sizes)
    r["peak_rss_mb"] = peak_rss_mb()
    return r


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print the figures as JSON")
    ap.add_argument("--duration", type=float, default=None,
                    help="simulated seconds (default 60; 20 with --swarm)")
    ap.add_argument("--physics-multiple", type=int, default=1, help="physics steps per firmware loop (default 1)")
    ap.add_argument("--batch-sizes", default="1,10,100,1000,10000", help="batch sizes (default 1,10,100,1000,10000)")
    ap.add_argument("--pacing", type=float, metavar="N",
                    help="instead: run the emulator paced at N x real time and report the speed-up achieved")
    ap.add_argument("--spiral", type=float, metavar="MIN",
                    help="instead: the worst single step over a MIN-minute outward spiral (SmartRTL's clean-up)")
    ap.add_argument("--process", action="store_true",
                    help="instead: the real xquad-sitl --speedup max process flown from a pymavlink ground station")
    ap.add_argument("--clients", action="store_true", help="instead: the cost of each additional UDP and TCP client")
    ap.add_argument("--swarm", type=int, metavar="N",
                    help="instead: N vehicles in one process (xquad-sitl --count N): start-up, real-time factor, "
                         "memory per vehicle (over --duration simulated seconds)")
    ap.add_argument("--swarm-side-by-side", type=int, metavar="N",
                    help="instead: xquad-sitl --count N (one process) and N ArduCopter SITL processes, each "
                         "vehicle hovering at 10 m in GUIDED with every stream at 4 Hz, their real-time factors "
                         "(over --duration wall seconds, default 20)")
    ap.add_argument("--workloads", nargs="?", const="", metavar="NAMES",
                    help="instead: the ground-station workloads (comma-separated names; all by default) on "
                         "xquad-sitl --speedup max and ArduCopter SITL side by side, and each ratio")
    ap.add_argument("--inputs", action="store_true",
                    help="instead: the cheap input path's cost per message of each kind a ground station streams")
    ap.add_argument("--seconds", type=float, default=5.0, help="wall seconds each workload is measured (default 5)")
    ap.add_argument("--all", action="store_true",
                    help="every figure of the benchmark page's table: the workloads side by side, the Simulator, the first "
                         "HEARTBEAT, a 10-minute spiral, pacing at 1x and 10x, the plain-Python fallback")
    ap.add_argument("--save", nargs="?", const=str(RESULTS), metavar="FILE",
                    help=f"with --all: write the figures to FILE (default {RESULTS.relative_to(ROOT)})")
    ap.add_argument("--readme", action="store_true",
                    help="instead: put the results file's tables into docs/benchmark.md and README.md")
    ap.add_argument("--check", action="store_true", help="with --readme: only check that both have them")
    args = ap.parse_args(argv)
    duration = 60.0 if args.duration is None else args.duration
    sizes = tuple(int(v) for v in args.batch_sizes.split(","))
    if args.readme:
        return update_pages(check=args.check)
    if args.all:
        results = goals(args.seconds)
        if args.save:
            Path(args.save).write_text(json.dumps(results, indent=1) + "\n")
        return _emit(args, results, lambda r: render_table(r).splitlines())
    if args.inputs:
        return _emit(args, input_cost(), lambda r: [f"{n}: {row['us_per_message']:.1f} us a message, "
                                                   f"{row['rounds_per_s']:.1f} rounds/s" for n, row in r.items()])
    if args.workloads is not None:
        names = [n for n in args.workloads.split(",") if n] or None
        return _emit(args, side_by_side(names, args.seconds), _lines_workloads)
    if args.spiral:
        return _emit(args, spiral(args.spiral), _lines_spiral)
    if args.swarm_side_by_side:
        return _emit(args, swarm_side_by_side(args.swarm_side_by_side, 20.0 if args.duration is None else args.duration),
                     _lines_swarm_side_by_side)
    if args.swarm:
        return _emit(args, swarm(args.swarm, 20.0 if args.duration is None else args.duration), _lines_swarm)
    if args.process:
        return _emit(args, process(), _lines_process)
    if args.clients:
        return _emit(args, [clients(kind="udp"), clients(kind="tcp")], _lines_clients)
    if args.pacing:
        return _emit(args, dict(pacing(args.pacing, duration), duration_s=duration), _lines_pacing)
    return _emit(args, in_process(duration, args.physics_multiple, sizes), _lines_in_process)


if __name__ == "__main__":
    sys.exit(main())
