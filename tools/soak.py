#!/usr/bin/env python3
"""Soak and fault scripts against the real ``xquad-sitl`` process: floods, kill -9 during saves, a full
disk, many clients.  Each prints what was tried and what was lost.  A tool, not a test: figures depend on
the machine and its load.

  tools/soak.py flood [--rate 25000] [--seconds 30] [--speedup 1|max]
                                                      every flood kind while a GCS holds a 10 m hover
  tools/soak.py kill9 [--runs 100]                    kill -9 during PARAM_SET and mission-upload storms
  tools/soak.py disk-full                             the work folder on a 256 kB tmpfs (needs root)
  tools/soak.py clients [--connects 1000]             idle TCP connections beyond the limit
"""

from __future__ import annotations

import argparse
import json
import os
import random
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from pymavlink import mavutil  # noqa: E402
from pymavlink.dialects.v20 import ardupilotmega as mavlink  # noqa: E402

from sitl.api.testing import free_port, process_status_mb  # noqa: E402
from sitl.link.paramfile import parse_parm  # noqa: E402


class Vehicle:
    """``xquad-sitl`` in a subprocess, a ground station on its --out port, a flood port (--in) and TCP."""

    def __init__(self, workdir: Path, speedup="1", extra=()):
        self.gcs_port, self.in_port, self.tcp_port = free_port(), free_port(), free_port(socket.SOCK_STREAM)
        self.proc = subprocess.Popen(
            [sys.executable, "-m", "sitl", "--speedup", speedup, "--workdir", str(workdir), "--quiet",
             "--out", f"udp:127.0.0.1:{self.gcs_port}", "--in", f"udp:127.0.0.1:{self.in_port}",
             "--serve", f"tcp:127.0.0.1:{self.tcp_port}", *extra],
            stdout=open(workdir.parent / f"{workdir.name}.out", "w"), stderr=subprocess.STDOUT, text=True)
        self.output = workdir.parent / f"{workdir.name}.out"      # never a pipe nobody reads
        self.gcs = mavutil.mavlink_connection(f"udpin:127.0.0.1:{self.gcs_port}", source_system=255)
        if self.gcs.wait_heartbeat(timeout=30) is None:
            raise SystemExit("no heartbeat from the emulator")
        self.gcs.target_system, self.gcs.target_component = 1, 1

    def rss_mb(self) -> float:
        return process_status_mb(self.proc.pid, "VmRSS")

    def command(self, cmd, *p):
        p = list(p) + [0] * (7 - len(p))
        self.gcs.mav.command_long_send(1, 1, cmd, 0, *p)

    def take_off(self, alt=10.0):
        self.command(mavlink.MAV_CMD_DO_SET_MODE, 1, 4)       # GUIDED (the vehicle boots in STABILIZE)
        self.gcs.recv_match(type="COMMAND_ACK", blocking=True, timeout=10)
        self.command(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1)
        self.gcs.recv_match(type="COMMAND_ACK", blocking=True, timeout=10)   # at --speedup max, no sleeping:
        self.command(mavlink.MAV_CMD_NAV_TAKEOFF, 0, 0, 0, 0, 0, 0, alt)   # DISARM_DELAY passes in 0.1 s
        end = time.monotonic() + 30
        while time.monotonic() < end:
            m = self.gcs.recv_match(type="GLOBAL_POSITION_INT", blocking=True, timeout=1)
            if m is not None and abs(m.relative_alt / 1000 - alt) < 0.1 and abs(m.vz) < 10:
                return
        raise SystemExit("takeoff did not reach its altitude")

    def watch(self, seconds: float) -> dict:
        """Heartbeats, simulated time and the hover over ``seconds`` of wall time."""
        end = time.monotonic() + seconds
        hb, t_first, t_last, alt, north, east = 0, None, None, [], [], []
        w0 = time.monotonic()
        while time.monotonic() < end:
            m = self.gcs.recv_match(blocking=True, timeout=0.5)
            if m is None:
                continue
            kind = m.get_type()
            if kind == "HEARTBEAT":
                hb += 1
            elif kind == "LOCAL_POSITION_NED":
                alt.append(-m.z)
                north.append(m.x)
                east.append(m.y)
            if hasattr(m, "time_boot_ms"):
                t_first = m.time_boot_ms if t_first is None else t_first
                t_last = m.time_boot_ms
        wall = time.monotonic() - w0
        sim = (t_last - t_first) / 1000 if t_first is not None else 0.0
        dev = max([abs(a - 10.0) for a in alt] + [abs(n - north[0]) for n in north] +
                  [abs(e - east[0]) for e in east] or [float("nan")])
        return {"heartbeats": hb, "sim_s": round(sim, 2), "rtf": round(sim / wall, 3),
                "hb_per_sim_s": round(hb / sim, 2) if sim else 0.0, "hover_dev_m": round(dev, 3),
                "rss_mb": round(self.rss_mb(), 1)}

    def stop(self):
        """Stop it; returns (exit code, what it printed)."""
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
        try:
            self.proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        return self.proc.returncode, self.output.read_text()


def flood_frames(kind: str, n: int) -> list[bytes]:
    enc = mavlink.MAVLink(None, srcSystem=250, srcComponent=190)
    rng = random.Random(1)
    msgs = {
        "heartbeat": lambda i: mavlink.MAVLink_heartbeat_message(6, 8, 0, 0, 0, 3),
        "param_set": lambda i: mavlink.MAVLink_param_set_message(1, 1, b"RTL_LOIT_TIME", 5000 + i % 2, 6),
        "param_request_list": lambda i: mavlink.MAVLink_param_request_list_message(1, 1),
        "command_long": lambda i: mavlink.MAVLink_command_long_message(1, 1, 512, 0, 33, 0, 0, 0, 0, 0, 0),
        "refused_command": lambda i: mavlink.MAVLink_command_long_message(1, 1, 183, 0, 2, 1500 + i, 0, 0, 0,
                                                                          0, 0),
        "request_data_stream": lambda i: mavlink.MAVLink_request_data_stream_message(1, 1, 0, 50, i % 2),
        "set_message_interval": lambda i: mavlink.MAVLink_command_long_message(1, 1, 511, 0, 30 + i % 8, 1, 0, 0,
                                                                               0, 0, 0),
        "mission_count": lambda i: mavlink.MAVLink_mission_count_message(1, 1, 5, 0),
        "setpoint": lambda i: mavlink.MAVLink_set_position_target_local_ned_message(
            0, 1, 1, 1, 0b110111111000, 1e6 + i, 0, -10, 0, 0, 0, 0, 0, 0, 0, 0),
    }
    if kind == "garbage":
        return [bytes(rng.randrange(256) for _ in range(rng.randint(1, 280))) for _ in range(min(n, 5000))]
    return [bytes(msgs[kind](i).pack(enc)) for i in range(min(n, 5000))]


FLOOD_KINDS = ("heartbeat", "param_set", "param_request_list", "command_long", "refused_command",
               "request_data_stream", "set_message_interval", "mission_count", "setpoint", "garbage")


def flood(args) -> None:
    """Each kind against a fresh vehicle (what one flood asked for, streams at 400 Hz say, must not weigh on
    the next measurement), hovering at 10 m, from a second socket on the --in port."""
    base: dict = {}
    for kind in ["none", *(args.kinds or FLOOD_KINDS)]:
        workdir = Path(tempfile.mkdtemp(prefix="xquad-soak-"))
        v = Vehicle(workdir, speedup=args.speedup)
        try:
            v.take_off()
            v.watch(1.0)
            if kind == "none":
                base = v.watch(args.seconds)
                print(f"no flood: {json.dumps(base)}", flush=True)
                continue
            frames = flood_frames(kind, 5000)
            stop = threading.Event()
            sent = [0]

            def sender(stop=stop, frames=frames, sent=sent, port=v.in_port):
                s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
                t0, i = time.monotonic(), 0
                while not stop.is_set():
                    due = int((time.monotonic() - t0) * args.rate)
                    while i < due:
                        try:
                            s.sendto(frames[i % len(frames)], ("127.0.0.1", port))
                        except OSError:
                            pass
                        i += 1
                    time.sleep(0.001)
                sent[0] = i

            th = threading.Thread(target=sender, daemon=True)
            th.start()
            got = v.watch(args.seconds)
            stop.set()
            th.join()
            ok = got["hb_per_sim_s"] >= 0.9 and got["hover_dev_m"] <= 0.1 and got["rtf"] >= 0.8 * base["rtf"]
            print(f"flood {kind}: {sent[0] / args.seconds:.0f} msg/s for {args.seconds:g} s -> {json.dumps(got)}, "
                  f"{100 * got['rtf'] / base['rtf']:.0f} % of the unflooded speed, alive "
                  f"{v.proc.poll() is None}: {'ok' if ok else 'BELOW GOAL'}", flush=True)
        finally:
            rc, printed = v.stop()
            if rc != 0 or "Traceback" in printed:
                print(f"   exit code {rc}; traceback: {'Traceback' in printed}")


def kill9(args) -> None:
    workdir = Path(tempfile.mkdtemp(prefix="xquad-kill9-"))
    names = ["RTL_LOIT_TIME", "CIRCLE_RADIUS", "LAND_SPEED_HIGH", "RTL_ALT_FINAL", "WPNAV_SPEED"]
    acked: dict[str, float | None] = {n: None for n in names}
    value = {n: 0 for n in names}
    bases = {"RTL_LOIT_TIME": 1000, "CIRCLE_RADIUS": 100, "LAND_SPEED_HIGH": 0, "RTL_ALT_FINAL": 0,
             "WPNAV_SPEED": 100}
    last_plan = 0
    lost = corrupt = acks = plans_acked = 0
    rng = random.Random(9)
    for run in range(args.runs):
        v = Vehicle(workdir)
        plan_acked = None
        end = time.monotonic() + rng.uniform(0.2, 1.0)
        n_plan = last_plan
        while time.monotonic() < end:
            for n in names:
                value[n] += 1
                v.gcs.mav.param_set_send(1, 1, n.encode(), bases[n] + value[n], 9)
            n_plan = n_plan % 20 + 2
            v.gcs.mav.mission_count_send(1, 1, n_plan, 0)
            for seq in range(n_plan):
                v.gcs.mav.mission_item_int_send(1, 1, seq, 3, 16, 0, 1, 0, 0, 0, 0, -353632610 + seq, 1491652300,
                                                10.0 + run, 0)
            t = time.monotonic() + 0.02
            while time.monotonic() < t:
                m = v.gcs.recv_match(blocking=True, timeout=0.005)
                if m is None:
                    continue
                if m.get_type() == "PARAM_VALUE" and m.param_id in acked:
                    acked[m.param_id] = max(acked[m.param_id] or 0, m.param_value)
                    acks += 1
                elif m.get_type() == "MISSION_ACK" and m.type == 0:
                    plan_acked = 10.0 + run
                    plans_acked += 1
        os.kill(v.proc.pid, signal.SIGKILL)
        v.proc.wait()
        try:
            saved = parse_parm((workdir / "eeprom-0.parm").read_text(), "eeprom-0.parm")
            for n, a in acked.items():
                if a is not None and saved.get(n, 0) < a:
                    lost += 1
                    print(f"run {run}: {n} acknowledged {a} but saved {saved.get(n)}")
            if (workdir / "mission-0.json").exists():
                plans = json.loads((workdir / "mission-0.json").read_text())
                if plan_acked is not None and plans["0"] and plans["0"][0]["z"] < plan_acked:
                    lost += 1
                    print(f"run {run}: plan at {plan_acked} m acknowledged, {plans['0'][0]['z']} m saved")
        except (OSError, ValueError, KeyError) as exc:
            corrupt += 1
            print(f"run {run}: saved files unreadable: {exc}")
    bad = sorted(p.name for p in workdir.iterdir() if ".bad-" in p.name or p.name.endswith(".tmp"))
    print(f"kill -9 x {args.runs} during PARAM_SET and mission storms ({acks} PARAM_SETs and {plans_acked} "
          f"uploads acknowledged): {corrupt} unreadable files, "
          f"{lost} acknowledged values lost, files set aside or left as temporaries: {bad or 'none'}")


def disk_full(args) -> None:
    mnt = Path(tempfile.mkdtemp(prefix="xquad-full-"))
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=256k", "tmpfs", str(mnt)],
                      capture_output=True).returncode != 0:
        print("disk-full: cannot mount a tmpfs here (needs root and mount rights); nothing tried")
        return
    try:
        v = Vehicle(mnt)
        v.take_off()
        with open(mnt / "filler", "wb", buffering=0) as f:          # fill what is left
            try:
                while True:
                    f.write(b"\0" * 512)
            except OSError:
                pass
        v.gcs.mav.param_set_send(1, 1, b"RTL_LOIT_TIME", 7777, 6)
        texts, echo = [], None
        end = time.monotonic() + 10
        while time.monotonic() < end:
            m = v.gcs.recv_match(type=["STATUSTEXT", "PARAM_VALUE"], blocking=True, timeout=0.5)
            if m is None:
                continue
            if m.get_type() == "STATUSTEXT":
                texts.append(m.text)
            elif m.param_id == "RTL_LOIT_TIME":
                echo = m.param_value
        hover = v.watch(3.0)
        alive = v.proc.poll() is None
        rc, printed = v.stop()
        stopped = [line for line in printed.splitlines() if "logging stopped" in line]
        print(f"disk full: {stopped or 'logging never stopped'}; PARAM_SET echo {echo} (7777 would be a lie); "
              f"texts {[t for t in texts if 'not saved' in t]}; hover {json.dumps(hover)}; alive {alive}")
        print(f"exit code {rc}; traceback: {'Traceback' in printed}")
    finally:
        subprocess.run(["umount", str(mnt)], capture_output=True)


def clients(args) -> None:
    """Idle TCP clients up to the limit (each a full telemetry channel: that costs), then ``--connects``
    more attempts, which must be refused at no cost."""
    from sitl.link.network import MAX_TCP_CLIENTS
    workdir = Path(tempfile.mkdtemp(prefix="xquad-clients-"))
    v = Vehicle(workdir, speedup="max", extra=("--no-log",))

    def connect(n):
        socks, refused = [], 0
        for _ in range(n):
            try:
                s = socket.create_connection(("127.0.0.1", v.tcp_port), timeout=2)
                s.setblocking(False)
                socks.append(s)
            except OSError:
                refused += 1
        time.sleep(1.0)
        closed = 0
        for s in socks:
            try:
                while True:
                    data = s.recv(65536)
                    if data == b"":
                        closed += 1
                        break
            except BlockingIOError:
                pass
            except OSError:
                closed += 1
        return socks, refused + closed

    try:
        alone = v.watch(5.0)
        kept, _ = connect(MAX_TCP_CLIENTS)
        full = v.watch(5.0)
        extra, refused = connect(args.connects)
        after = v.watch(5.0)
        print(f"real-time factor at --speedup max, --no-log: {alone['rtf']} with one UDP ground station; "
              f"{full['rtf']} with {MAX_TCP_CLIENTS} idle TCP clients too (the limit, each a telemetry channel); "
              f"{after['rtf']} after {args.connects} more connects, of which {refused} were refused or closed "
              f"by the emulator; RSS {after['rss_mb']} MB")
        for s in kept + extra:
            s.close()
    finally:
        v.stop()


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="what", required=True)
    f = sub.add_parser("flood")
    f.add_argument("--rate", type=float, default=25000.0)
    f.add_argument("--seconds", type=float, default=30.0)
    f.add_argument("--kinds", nargs="*", choices=FLOOD_KINDS)
    f.add_argument("--speedup", default="1", help="the emulator's --speedup (max: throughput under a flood)")
    k = sub.add_parser("kill9")
    k.add_argument("--runs", type=int, default=100)
    sub.add_parser("disk-full")
    c = sub.add_parser("clients")
    c.add_argument("--connects", type=int, default=1000)
    args = ap.parse_args()
    {"flood": flood, "kill9": kill9, "disk-full": disk_full, "clients": clients}[args.what](args)
    return 0


if __name__ == "__main__":
    sys.exit(main())
