"""Running the emulator as a user does (a subprocess on loopback ports) for end-to-end tests."""

import os
import signal
import socket
import subprocess
import sys
import time

from pymavlink import mavutil

from sitl.testing import free_port

SPEEDUP = 10
WALL_TIMEOUT = 60.0


def free_udp_port() -> int:
    return free_port(socket.SOCK_DGRAM)


def free_tcp_port() -> int:
    return free_port(socket.SOCK_STREAM)


class Emu:
    def __init__(self, tmp_path, *extra, out_port=None, speedup=SPEEDUP):
        self.port = out_port or free_udp_port()
        self.in_port = free_udp_port()
        self.tcp_port = free_tcp_port()
        self.workdir = tmp_path
        self.args = [sys.executable, "-m", "sitl", "--speedup", str(speedup), "--workdir", str(tmp_path),
                     "--out", f"udp:127.0.0.1:{self.port}", "--in", f"udp:127.0.0.1:{self.in_port}",
                     "--serve", f"tcp:127.0.0.1:{self.tcp_port}", *extra]
        self.proc = subprocess.Popen(self.args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                     start_new_session=True)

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
            out, err = self.proc.communicate(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(self.proc.pid, signal.SIGKILL)
            out, err = self.proc.communicate()
        return self.proc.returncode, out, err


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


