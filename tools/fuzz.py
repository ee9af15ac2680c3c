#!/usr/bin/env python3
"""Fuzz the vehicle: the fuzz suite's lockstep run at scale (default 10^6 frames), and optionally the real
``xquad-sitl`` process over UDP and TCP.

Lockstep (default): fuzzed datagrams (every message of the dialect with random and extreme values, mutated
frames, noise), one a loop tick, into a vehicle flying at 10 m and one on the ground, several seeds.  Prints
per run: frames, messages decoded, stored changes (each acknowledged), internal errors, problems.

``--process N``: start ``xquad-sitl --speedup 1`` and send N fuzzed datagrams (900 a second, within the
endpoint's input budget) to its ``--in`` UDP port and a quarter of them over a TCP connection while a
ground station watches its heartbeat; prints whether it lived, the
heartbeats seen and the saved files' state.  A tool, not a test: it exits 1 when anything went wrong.
"""

from __future__ import annotations

import argparse
import json
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from sitl.analysis.fuzzing import Fuzzer, fuzz_lockstep  # noqa: E402
from sitl.api.testing import free_port  # noqa: E402


def lockstep(frames: int, seeds: int) -> bool:
    per = frames // seeds
    total = {"frames": 0, "messages": 0, "stored_changes": 0, "internal_errors": 0, "problems": 0}
    ok = True
    for seed in range(seeds):
        r = fuzz_lockstep(1000 + seed, per, fly=seed % 4 != 3)
        ok &= not r.problems and not r.internal_errors and not r.build_errors
        print(f"seed {1000 + seed}: {r.frames} frames, {r.messages} messages, {r.replies} replies, "
              f"{r.stored_changes} acknowledged stored changes, {r.internal_errors} internal errors, "
              f"{r.build_errors} telemetry errors, {len(r.problems)} problems, {r.sim_s:.0f} s simulated "
              f"in {r.wall_s:.1f} s", flush=True)
        for p in r.problems:
            print("   ", p)
        for k in total:
            total[k] += len(r.problems) if k == "problems" else getattr(r, k)
    print("total:", json.dumps(total))
    return ok


def process(frames: int, rate: float = 900.0) -> bool:
    from pymavlink import mavutil
    workdir = Path(tempfile.mkdtemp(prefix="xquad-fuzz-"))
    gcs_port, in_port, tcp_port = free_port(), free_port(), free_port(socket.SOCK_STREAM)
    proc = subprocess.Popen([sys.executable, "-m", "sitl", "--speedup", "1", "--workdir", str(workdir),
                             "--out", f"udp:127.0.0.1:{gcs_port}", "--in", f"udp:127.0.0.1:{in_port}",
                             "--serve", f"tcp:127.0.0.1:{tcp_port}", "--quiet"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    gcs = mavutil.mavlink_connection(f"udpin:127.0.0.1:{gcs_port}", source_system=255)
    if gcs.wait_heartbeat(timeout=30) is None:
        print("no heartbeat from the emulator")
        proc.kill()
        return False
    udp = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    tcp = socket.create_connection(("127.0.0.1", tcp_port))
    tcp.setblocking(False)
    # no SETUP_SIGNING: a random key would (rightly) shut the fuzzer out after its first few seconds
    fz = Fuzzer(4242, exclude=("SETUP_SIGNING",))
    t0 = time.monotonic()
    first_ms = last_ms = None
    heartbeats = 0
    for i in range(frames):
        data = fz.datagram()
        udp.sendto(data, ("127.0.0.1", in_port))
        if i % 4 == 0:
            try:
                tcp.send(data)
                tcp.recv(65536)
            except (BlockingIOError, OSError):
                pass
        while (m := gcs.recv_match(blocking=False)) is not None:
            if m.get_type() == "HEARTBEAT":
                heartbeats += 1
            if hasattr(m, "time_boot_ms"):
                first_ms = m.time_boot_ms if first_ms is None else first_ms
                last_ms = m.time_boot_ms
        while time.monotonic() < t0 + i / rate:       # within the endpoint's input budget: every one is read
            time.sleep(0.0005)
    wall = time.monotonic() - t0
    alive = proc.poll() is None
    proc.terminate()
    out, err = proc.communicate(timeout=30)
    files = sorted(p.name for p in workdir.iterdir())
    sim = (last_ms - first_ms) / 1000 if first_ms is not None and last_ms is not None else 0.0
    print(f"process: {frames} datagrams in {wall:.1f} s; alive at the end: {alive}; exit code {proc.returncode}; "
          f"{heartbeats} heartbeats over {sim:.1f} s of simulated time; traceback: {'Traceback' in err}")
    print(f"workdir: {files}")
    return alive and proc.returncode == 0 and "Traceback" not in err and heartbeats >= int(sim) - 1


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--frames", type=int, default=1_000_000, help="lockstep frames in all (default 10^6)")
    ap.add_argument("--seeds", type=int, default=20, help="split over this many seeds")
    ap.add_argument("--process", type=int, default=0, metavar="N",
                    help="also fuzz the real process with N datagrams")
    args = ap.parse_args()
    ok = lockstep(args.frames, args.seeds) if args.frames else True
    if args.process:
        ok &= process(args.process)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
