"""Workloads a ground station puts on a vehicle, flown side by side on xquad-sitl and ArduCopter SITL.

Each workload is what one pymavlink ground station asks of a vehicle flying GUIDED (or AUTO): the streams
it requests, the messages it sends and how often, and whether its link is signed.  :func:`measure` starts
a vehicle (``xquad-sitl --speedup max`` with the default shape, or ArduPilot's own ArduCopter SITL binary at
``-s 1000``), arms it, takes off, applies the workload and measures the vehicle's real-time factor: the
simulated time its messages carry (``time_boot_ms``) against the wall clock, while the workload runs.

The client keeps up with what it receives: it reads whole datagrams, finds the frames in them by their
headers and decodes with pymavlink only those it uses (the clock, acknowledgements, the mission protocol),
so that its own parsing never sets the pace of the vehicle it measures (a ground station in C++ parses
tens of thousands of messages a second; pymavlink in Python does not).  It sends its periodic messages on the vehicle's simulated clock (estimated from the last message heard and
the rate measured so far), so a 50 Hz setpoint stream is 50 messages per simulated second at any speed.
"""

from __future__ import annotations

import math
import os

os.environ.setdefault("MAVLINK20", "1")       # (pymavlink's mavutil speaks MAVLink 2: SETUP_SIGNING, signing)
import re
import select
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pymavlink import mavutil  # noqa: E402
from pymavlink.dialects.v20 import ardupilotmega as mavlink  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
PEER_SCRIPT = ROOT.parent / "shared" / "peer" / "arducopter-sitl"
SIGNING_KEY = bytes(range(32))
TAKEOFF_ALT = 10.0
ARM_TIMEOUT_S = 60.0


@dataclass(frozen=True)
class Workload:
    """What the ground station asks: ``intervals`` (message name -> interval [us], SET_MESSAGE_INTERVAL),
    ``data_stream_hz`` (REQUEST_DATA_STREAM(ALL) at this rate), ``send`` (one of the periodic senders of
    :data:`SENDERS`, with its interval [ms of simulated time]), ``signed``, ``mission`` (fly AUTO over a
    square instead of GUIDED legs) and ``vehicles`` (how many are flown at once, each by its own client)."""

    title: str
    intervals: dict[str, int] = field(default_factory=dict)
    data_stream_hz: float = 0.0
    send: str | None = None
    send_interval_ms: int = 20
    signed: bool = False
    mission: bool = False
    vehicles: int = 1
    #: when the workload asks for nothing, the clock ArduCopter is read by (it streams nothing unasked)
    peer_clock: dict[str, int] = field(default_factory=lambda: {"SYSTEM_TIME": 1_000_000})


WORKLOADS: dict[str, Workload] = {
    "default": Workload("nothing (the vehicle's default streams)"),
    "mavproxy": Workload("REQUEST_DATA_STREAM(ALL) 4 Hz, as MAVProxy", data_stream_hz=4.0),
    "mavros": Workload("REQUEST_DATA_STREAM(ALL) 10 Hz, as mavros", data_stream_hz=10.0),
    "attitude": Workload("ATTITUDE 50 Hz + LOCAL_POSITION_NED 10 Hz",
                         intervals={"ATTITUDE": 20_000, "LOCAL_POSITION_NED": 100_000}),
    "offboard": Workload("ATTITUDE + LOCAL_POSITION_NED 50 Hz and a position-velocity target every 20 ms",
                         intervals={"ATTITUDE": 20_000, "LOCAL_POSITION_NED": 20_000}, send="position_target"),
    "imu": Workload("HIGHRES_IMU 200 Hz + ATTITUDE 100 Hz", intervals={"HIGHRES_IMU": 5_000, "ATTITUDE": 10_000}),
    "rc_override": Workload("RC_CHANNELS_OVERRIDE every 20 ms", send="rc_override"),
    "signed": Workload("a MAVLink 2 signed link, REQUEST_DATA_STREAM(ALL) 4 Hz", data_stream_hz=4.0, signed=True),
    "mission": Workload("a mission flown in AUTO, REQUEST_DATA_STREAM(ALL) 4 Hz", data_stream_hz=4.0, mission=True),
    "swarm": Workload("a swarm: 3 vehicles at once, each its own ground station at 4 Hz", data_stream_hz=4.0,
                      vehicles=3),
}


def peer_binary() -> Path | None:
    """ArduCopter SITL's start script: ``$ARDUPILOT_SITL`` if set, else ``../shared/peer/arducopter-sitl``."""
    given = os.environ.get("ARDUPILOT_SITL")
    path = Path(given) if given else PEER_SCRIPT
    return path if path.exists() else None


def _free_port(kind: int = socket.SOCK_DGRAM) -> int:
    s = socket.socket(socket.AF_INET, kind)
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


class Vehicle:
    """A vehicle process under test: ``kind`` "xquad" or "arducopter"; its telemetry comes to ``port`` (and, with
    ``spare_output``, to a second port nobody reads, as the default shape's second output)."""

    def __init__(self, kind: str, port: int, instance: int = 0, spare_output: bool = True):
        self.kind = kind
        self.port = port
        self.workdir = tempfile.mkdtemp(prefix=f"bench-{kind}-")
        spare = _free_port() if spare_output else None
        if kind == "xquad":
            tcp = _free_port(socket.SOCK_STREAM)
            args = [sys.executable, "-m", "sitl", "--speedup", "max", "--workdir", self.workdir,
                    "--out", f"udp:127.0.0.1:{port}", *(["--out", f"udp:127.0.0.1:{spare}"] if spare else []),
                    "--serve", f"tcp:127.0.0.1:{tcp}", "--sysid", str(instance + 1)]
            self.proc: subprocess.Popen[str] | None = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                         cwd=str(ROOT))
            self.pid = self.proc.pid
        else:
            script = peer_binary()
            assert script is not None, "no ArduCopter SITL here"
            out = subprocess.run([str(script), "-s", "1000", "-I", str(instance), "-d", self.workdir,
                                  "-o", f"127.0.0.1:{port}", *(["-o", f"127.0.0.1:{spare}"] if spare else []),
                                  "--", "--sysid", str(instance + 1)],
                                 capture_output=True, text=True, timeout=60)
            m = re.search(r"PID=(\d+)", out.stdout)
            if m is None:
                raise RuntimeError(f"ArduCopter SITL did not start: {out.stdout} {out.stderr}")
            self.proc = None
            self.pid = int(m.group(1))
        self.sysid = instance + 1

    def stop(self) -> None:
        try:
            os.kill(self.pid, signal.SIGTERM)
        except ProcessLookupError:
            pass
        if self.proc is not None:
            try:
                self.proc.communicate(timeout=30)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.communicate()
        else:
            for _ in range(100):
                try:
                    os.kill(self.pid, 0)
                except ProcessLookupError:
                    break
                time.sleep(0.05)
        shutil.rmtree(self.workdir, ignore_errors=True)


class Client:
    """One pymavlink ground station listening on ``port`` (udpin), system 255."""

    def __init__(self, port: int, target_system: int):
        self.conn = mavutil.mavlink_connection(f"udpin:127.0.0.1:{port}", source_system=255)
        self.sock: socket.socket = self.conn.port
        # room for what arrives while the client is busy (a burst of high-rate telemetry would otherwise push a
        # COMMAND_ACK out of a full receive buffer); the kernel caps it at net.core.rmem_max
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 24)
        self.sock.setblocking(False)
        self.mav = self.conn.mav
        self.target = target_system
        self.time_ms: int | None = None      # the vehicle's clock from the last message that carried it
        self.heard_wall = 0.0                # when that message arrived [s of wall time]
        self.samples: list[tuple[float, int]] = []   # (wall [s], vehicle time [ms]) while measuring
        self.measuring = False
        self.messages = 0
        self.last: dict[str, Any] = {}        # message type -> the last one decoded

    def close(self) -> None:
        self.conn.close()

    def _heard(self, addr: tuple) -> None:
        """Answer ``addr`` (what mavudp.recv does with a sender; its recv is bypassed for whole datagrams)."""
        conn = self.conn
        if hasattr(conn, "clients"):
            conn.clients.add(addr)
            conn.clients_last_alive[addr] = time.time()
        conn.last_address = addr

    def sign(self) -> None:
        """SETUP_SIGNING to the vehicle, then sign everything sent."""
        self.mav.setup_signing_send(self.target, 1, SIGNING_KEY, int((time.time() - 1420070400) * 1e5))
        self.mav.signing.secret_key = SIGNING_KEY
        self.mav.signing.sign_outgoing = True
        self.mav.signing.link_id = 1
        self.mav.signing.timestamp = int((time.time() - 1420070400) * 1e5)

    def pump(self, timeout: float = 0.05) -> None:
        """Everything that arrived (waiting up to ``timeout`` for the first datagram)."""
        ready, _, _ = select.select([self.sock], [], [], timeout)
        if not ready:
            return
        while True:
            try:
                data, addr = self.sock.recvfrom(65535)
            except BlockingIOError:
                return
            self._heard(addr)
            now = time.perf_counter()
            frames = list(_frames(data))
            self.messages += len(frames)
            last_clock = max((i for i, (msgid, _) in enumerate(frames) if msgid in _CLOCKS), default=-1)
            for i, (msgid, frame) in enumerate(frames):
                # in the order sent (a signed link's timestamps only go up: pymavlink refuses one that does not),
                # the datagram's last clock among them
                if msgid in _DECODED or i == last_clock:
                    self._decode(frame, now)

    def _decode(self, frame: bytes, now: float) -> None:
        try:
            m = self.mav.decode(bytearray(frame))
        except mavutil.mavlink.MAVError:          # (the dialect mavutil loaded: a frame signed wrongly, or not)
            return
        kind = m.get_type()
        self.last[kind] = m
        t = getattr(m, "time_boot_ms", None)
        if t is None and kind == "HIGHRES_IMU":
            t = m.time_usec // 1000
        if t is not None and kind in _CLOCK_NAMES:
            self.time_ms, self.heard_wall = int(t), now
            if self.measuring:
                self.samples.append((now, int(t)))

    def sim_now_ms(self, rtf: float) -> float | None:
        """The vehicle's clock now, estimated from the last message and a real-time factor."""
        if self.time_ms is None:
            return None
        return self.time_ms + (time.perf_counter() - self.heard_wall) * rtf * 1000.0

    def command(self, cmd: int, *params: float, wait: float = 2.0) -> int | None:
        self.mav.command_long_send(self.target, 1, cmd, 0, *params, *([0.0] * (7 - len(params))))
        end = time.perf_counter() + wait
        self.last.pop("COMMAND_ACK", None)
        while time.perf_counter() < end:
            self.pump()
            ack = self.last.get("COMMAND_ACK")
            if ack is not None and ack.command == cmd:
                return int(ack.result)
        return None

    def request(self, workload: Workload, peer: bool) -> None:
        intervals = dict(workload.intervals)
        if peer and not intervals and not workload.data_stream_hz:
            intervals = dict(workload.peer_clock)
        for name, us in intervals.items():
            self.mav.command_long_send(self.target, 1, mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, 0,
                                       getattr(mavlink, f"MAVLINK_MSG_ID_{name}"), us, 0, 0, 0, 0, 0)
        if workload.data_stream_hz:
            self.mav.request_data_stream_send(self.target, 1, mavlink.MAV_DATA_STREAM_ALL,
                                              int(workload.data_stream_hz), 1)


_CLOCK_NAMES = ("ATTITUDE", "SYSTEM_TIME", "GLOBAL_POSITION_INT", "LOCAL_POSITION_NED", "HIGHRES_IMU", "VFR_HUD")
_CLOCKS = frozenset(getattr(mavlink, f"MAVLINK_MSG_ID_{n}") for n in _CLOCK_NAMES if n != "VFR_HUD")
_DECODED = frozenset(getattr(mavlink, f"MAVLINK_MSG_ID_{n}") for n in (
    "HEARTBEAT", "COMMAND_ACK", "STATUSTEXT", "MISSION_REQUEST", "MISSION_REQUEST_INT", "MISSION_ACK",
    "MISSION_CURRENT"))


def _frames(data: bytes):
    """(message id, frame) of each MAVLink frame in a datagram, by its header (no checksum checked)."""
    i, n = 0, len(data)
    while i + 8 <= n:
        stx = data[i]
        if stx == 0xFD:
            size = 12 + data[i + 1] + (13 if data[i + 2] & 1 else 0)
            yield data[i + 7] | data[i + 8] << 8 | data[i + 9] << 16, data[i:i + size]
        elif stx == 0xFE:
            size = 8 + data[i + 1]
            yield data[i + 5], data[i:i + size]
        else:
            i += 1
            continue
        i += size


def _sender(kind: str | None) -> Callable[[Client, float], None] | None:
    if kind is None:
        return None
    if kind == "position_target":
        def position_target(client: Client, t_ms: float) -> None:
            # a target on a 30 m circle moving at 5 m/s, its position and velocity (an offboard controller's
            # setpoint, as MAVSDK's set_position_velocity_ned sends it)
            angle = t_ms * 1e-3 * 5.0 / 30.0
            client.mav.set_position_target_local_ned_send(
                0, client.target, 1, mavlink.MAV_FRAME_LOCAL_NED, 0b110111000000, 30 * math.cos(angle) - 30,
                30 * math.sin(angle), -TAKEOFF_ALT, -5 * math.sin(angle), 5 * math.cos(angle), 0, 0, 0, 0, 0, 0)
        return position_target
    if kind == "rc_override":
        def rc_override(client: Client, t_ms: float) -> None:
            client.mav.rc_channels_override_send(client.target, 1, 1500, 1500, 1500, 1500, 0, 0, 0, 0)
        return rc_override
    raise ValueError(kind)


def _upload_square(client: Client, size: float = 30.0) -> None:
    """A takeoff and a square of waypoints at TAKEOFF_ALT, then around again (DO_JUMP), as MISSION_ITEM_INT."""
    gpi = None
    end = time.perf_counter() + 20.0
    while gpi is None and time.perf_counter() < end:
        client.mav.command_long_send(client.target, 1, mavlink.MAV_CMD_REQUEST_MESSAGE, 0,
                                     mavlink.MAVLINK_MSG_ID_GLOBAL_POSITION_INT, 0, 0, 0, 0, 0, 0)
        client.pump(0.2)
        gpi = client.last.get("GLOBAL_POSITION_INT")
    if gpi is None:
        raise RuntimeError("no position to plan a mission around")
    lat0, lon0 = gpi.lat * 1e-7, gpi.lon * 1e-7
    m_per_deg = 111_319.5
    corners = [(size, 0.0), (size, size), (0.0, size), (0.0, 0.0)]
    items = [(mavlink.MAV_CMD_NAV_WAYPOINT, lat0, lon0, 0.0)]                      # home (seq 0)
    items.append((mavlink.MAV_CMD_NAV_TAKEOFF, lat0, lon0, TAKEOFF_ALT))
    for n, e in corners:
        items.append((mavlink.MAV_CMD_NAV_WAYPOINT, lat0 + n / m_per_deg,
                      lon0 + e / (m_per_deg * math.cos(math.radians(lat0))), TAKEOFF_ALT))
    items.append((mavlink.MAV_CMD_DO_JUMP, 0.0, 0.0, 0.0))
    client.mav.mission_count_send(client.target, 1, len(items), 0)
    end = time.perf_counter() + 30.0
    done = False
    while not done and time.perf_counter() < end:
        client.pump(0.2)
        for kind in ("MISSION_REQUEST_INT", "MISSION_REQUEST"):
            req = client.last.pop(kind, None)
            if req is not None:
                seq = int(req.seq)
                cmd, lat, lon, alt = items[seq]
                p1, p2 = (2.0, 1000.0) if cmd == mavlink.MAV_CMD_DO_JUMP else (0.0, 0.0)
                client.mav.mission_item_int_send(client.target, 1, seq,
                                                 mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT, cmd, 0, 1,
                                                 p1, p2, 0, 0, int(lat * 1e7), int(lon * 1e7), alt, 0)
        if client.last.pop("MISSION_ACK", None) is not None:
            done = True
    if not done:
        raise RuntimeError("the mission upload did not finish")


def _fly(client: Client, workload: Workload, rtf_hint: float) -> None:
    """Arm (retrying while the vehicle is not ready), then take off in GUIDED or start the mission."""
    client.mav.heartbeat_send(mavlink.MAV_TYPE_GCS, mavlink.MAV_AUTOPILOT_INVALID, 0, 0, 0)
    if workload.mission:
        _upload_square(client)
    mode = 4
    client.command(mavlink.MAV_CMD_DO_SET_MODE, 1, mode)
    end = time.perf_counter() + ARM_TIMEOUT_S
    while client.command(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1, wait=1.0) != 0:
        client.mav.heartbeat_send(mavlink.MAV_TYPE_GCS, mavlink.MAV_AUTOPILOT_INVALID, 0, 0, 0)
        if time.perf_counter() > end:
            raise RuntimeError("the vehicle never armed")
        client.pump(0.2)
    client.command(mavlink.MAV_CMD_NAV_TAKEOFF, 0, 0, 0, 0, 0, 0, TAKEOFF_ALT)
    if workload.mission:
        client.command(mavlink.MAV_CMD_DO_SET_MODE, 1, 3)          # AUTO flies the square from the takeoff on


def measure(kind: str, workload: Workload, seconds: float = 6.0, settle_s: float = 1.5) -> dict:
    """The real-time factor of ``workload.vehicles`` vehicles of ``kind`` under ``workload``: the mean of
    the vehicles' factors, and each."""
    vehicles: list[Vehicle] = []
    clients: list[Client] = []
    try:
        for i in range(workload.vehicles):
            port = _free_port()
            client = Client(port, i + 1)
            clients.append(client)
            vehicles.append(Vehicle(kind, port, i))
        t0 = time.perf_counter()
        for client in clients:
            while client.time_ms is None and "HEARTBEAT" not in client.last:
                client.pump(0.2)
                if time.perf_counter() - t0 > 60:
                    raise RuntimeError(f"no heartbeat from {kind}")
        for client in clients:
            if workload.signed:
                client.sign()
                time.sleep(0.05)
            client.request(workload, kind != "xquad")
            _fly(client, workload, 20.0)
        send = _sender(workload.send)
        legs = [(20.0, 0.0), (20.0, 20.0), (0.0, 20.0), (0.0, 0.0)]
        next_send: list[float | None] = [None] * len(clients)
        next_leg: list[float | None] = [None] * len(clients)
        leg_index = [0] * len(clients)
        rtf = [20.0] * len(clients)

        def run(duration: float) -> None:
            end = time.perf_counter() + duration
            while time.perf_counter() < end:
                for i, client in enumerate(clients):
                    client.pump(0.002)
                    now_ms = client.sim_now_ms(rtf[i])
                    if now_ms is None:
                        continue
                    if len(client.samples) > 10:
                        (w0, t0_), (w1, t1) = client.samples[0], client.samples[-1]
                        if w1 > w0:
                            rtf[i] = max(1.0, (t1 - t0_) * 1e-3 / (w1 - w0))
                    if send is not None:
                        due = next_send[i]
                        if due is None or now_ms >= due:
                            send(client, now_ms)
                            following = (now_ms if due is None else due) + workload.send_interval_ms
                            if following < now_ms:              # (fallen behind: the grid from now)
                                following = now_ms + workload.send_interval_ms
                            next_send[i] = following
                    elif not workload.mission:
                        due = next_leg[i]
                        if due is None or now_ms >= due:       # a new GUIDED leg every 4 s simulated
                            n, e = legs[leg_index[i] % len(legs)]
                            leg_index[i] += 1
                            client.mav.set_position_target_local_ned_send(
                                0, client.target, 1, mavlink.MAV_FRAME_LOCAL_NED, 0b110111111000, n, e,
                                -TAKEOFF_ALT, 0, 0, 0, 0, 0, 0, 0, 0)
                            next_leg[i] = now_ms + 4000.0

        run(settle_s)                               # the climb and the first legs, not measured
        for client in clients:
            client.samples.clear()
            client.measuring = True
        run(seconds)
        factors = []
        for client in clients:
            s = client.samples
            if len(s) < 2 or s[-1][0] <= s[0][0]:
                factors.append(float("nan"))
            else:
                factors.append((s[-1][1] - s[0][1]) * 1e-3 / (s[-1][0] - s[0][0]))
        return {"rtf": sum(factors) / len(factors), "each": factors,
                "messages_per_s": sum(c.messages for c in clients) / max(1e-9, time.perf_counter() - t0)}
    finally:
        for client in clients:
            client.close()
        for vehicle in vehicles:
            vehicle.stop()
