"""Running the emulator as a user does (a subprocess on loopback ports) for end-to-end tests."""

import os
import re
import signal
import socket
import subprocess
import sys
import threading
import time

from pymavlink import mavutil

from sitl.api.testing import free_port

SPEEDUP = 10
WALL_TIMEOUT = 60.0


def free_udp_port() -> int:
    return free_port(socket.SOCK_DGRAM)


def free_tcp_port() -> int:
    return free_port(socket.SOCK_STREAM)


class Emu:
    """``--in`` and ``--serve`` on ports the OS assigns (port 0: read back from what the emulator prints once
    bound, so two tests can never take the same one); ``--out`` to a port a client binds itself."""

    def __init__(self, tmp_path, *extra, out_port=None, speedup=SPEEDUP):
        self.port = out_port or free_udp_port()
        self.workdir = tmp_path
        self.args = [sys.executable, "-m", "sitl", "--speedup", str(speedup), "--workdir", str(tmp_path),
                     "--out", f"udp:127.0.0.1:{self.port}", "--in", "udp:127.0.0.1:0",
                     "--serve", "tcp:127.0.0.1:0", *extra]
        self.proc = subprocess.Popen(self.args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                     start_new_session=True)
        self._ports: dict[str, int] = {}   # what -> the port it was bound to
        self._out: list[str] = []
        self._err: list[str] = []
        self._readers = [threading.Thread(target=self._read, args=(stream, lines), daemon=True)
                         for stream, lines in ((self.proc.stdout, self._out), (self.proc.stderr, self._err))]
        for t in self._readers:
            t.start()

    @staticmethod
    def _read(stream, lines: list[str]) -> None:
        for line in stream:
            lines.append(line)

    def _bound_port(self, what: str) -> int:
        """The port of ``MAVLink <what>:127.0.0.1:PORT`` the emulator printed once it had bound it (read once)."""
        if what in self._ports:
            return self._ports[what]
        pattern = re.compile(rf"MAVLink {re.escape(what)}:127\.0\.0\.1:(\d+)")
        end = time.monotonic() + WALL_TIMEOUT
        while time.monotonic() < end:
            for line in list(self._out):
                m = pattern.search(line)
                if m:
                    port = self._ports[what] = int(m.group(1))
                    return port
            if self.proc.poll() is not None and not any(t.is_alive() for t in self._readers):
                break                                    # exited, everything it printed read
            time.sleep(0.02)
        raise AssertionError(f"the emulator printed no {what} port:\n{''.join(self._out)}{''.join(self._err)}")

    @property
    def in_port(self) -> int:
        return self._bound_port("in udp")

    @property
    def tcp_port(self) -> int:
        return self._bound_port("serve tcp")

    def tcp_connection(self, source_system: int = 255):
        """A pymavlink TCP client, once the emulator listens (its start-up, imports included, can outlast
        pymavlink's own three one-second connect retries on a loaded machine)."""
        end = time.monotonic() + WALL_TIMEOUT
        while True:
            assert self.proc.poll() is None, "the emulator exited before it listened"
            try:
                socket.create_connection(("127.0.0.1", self.tcp_port), timeout=1.0).close()
                break
            except OSError:
                if time.monotonic() > end:
                    raise
                time.sleep(0.1)
        return mavutil.mavlink_connection(f"tcp:127.0.0.1:{self.tcp_port}", source_system=source_system)

    def stop(self) -> tuple[int, str, str]:
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
        try:
            self.proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(self.proc.pid, signal.SIGKILL)
            self.proc.wait()
        for t in self._readers:
            t.join(timeout=10)
        return self.proc.returncode, "".join(self._out), "".join(self._err)


def assert_clean_exit(rc: int, out: str, err: str) -> None:
    """An emulator run ended well: exit code 0, no traceback, and no internal error -- the exit report's
    count of messages refused because handling them raised, and of telemetry that failed to build."""
    assert rc == 0, err
    assert "Traceback" not in err and "Traceback" not in out, err
    found = re.findall(r"errors:\s+(\d+) internal \(messages refused\), (\d+) in telemetry", out + err)
    assert found, f"no exit report with the error counts:\n{out}\n{err}"
    assert found[-1] == ("0", "0"), f"internal errors in the run: {found[-1]}\n{err}"


def connect(port: int):
    m = mavutil.mavlink_connection(f"udpin:127.0.0.1:{port}", source_system=255)
    hb = m.wait_heartbeat(timeout=WALL_TIMEOUT)
    assert hb is not None, "no heartbeat from the emulator"
    return m


def wait_for(m, msg_type, cond=lambda msg: True, timeout=WALL_TIMEOUT):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        msg = m.recv_match(type=msg_type, blocking=True, timeout=1.0)
        if msg is not None and cond(msg):
            return msg
    raise AssertionError(f"timed out waiting for {msg_type}")


