"""Run the emulator in the background of a test, on free ports, as your own ground-station code sees it.

    from sitl.api.testing import running_emulator
    from pymavlink import mavutil

    with running_emulator(speedup=10) as emu:
        m = mavutil.mavlink_connection(emu.udp_url)       # 'udpin:127.0.0.1:<port>'
        m.wait_heartbeat()
        ...

With pytest, the fixture ``xquad_emulator`` (registered by this package's
pytest plugin) gives the same object and stops the emulator after the test.
"""

from __future__ import annotations

import contextlib
import socket
import tempfile
import threading
from pathlib import Path

from sitl.app.emulator import Emulator, EmulatorConfig


def process_status_mb(pid: int, field: str) -> float:
    """A memory figure of a running process from /proc/PID/status (``VmRSS``, ``VmHWM``) [MB]; NaN off Linux."""
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith(field + ":"):
                return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return float("nan")


def free_port(kind: int = socket.SOCK_DGRAM) -> int:
    s = socket.socket(socket.AF_INET, kind)
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


class RunningEmulator:
    def __init__(self, emulator: Emulator, udp_port: int, tcp_port: int):
        self.emulator = emulator
        self.udp_port = udp_port
        self.tcp_port = tcp_port
        self.udp_url = f"udpin:127.0.0.1:{udp_port}"       # pymavlink: listen where the vehicle sends
        self.tcp_url = f"tcp:127.0.0.1:{tcp_port}"         # pymavlink / MAVProxy: connect to its server
        self.mavsdk_url = f"udpin://0.0.0.0:{udp_port}"     # MAVSDK

    @property
    def firmware(self):
        """The emulated firmware, for inspection (its state changes under you while it runs)."""
        return self.emulator.firmware


@contextlib.contextmanager
def running_emulator(speedup: float = 10.0, airframe: str | None = None, params_file: str | None = None,
                     workdir: str | None = None, sysid: int | None = None):
    """Start an emulator paced at ``speedup`` in a background thread; stop it on exit."""
    with contextlib.ExitStack() as stack:
        if workdir is None:
            workdir = stack.enter_context(tempfile.TemporaryDirectory(prefix="xquad-"))
        udp_port, tcp_port = free_port(), free_port(socket.SOCK_STREAM)
        config = EmulatorConfig(airframe=airframe, params_file=params_file, sysid=sysid, speedup=speedup,
                                outs=[("127.0.0.1", udp_port)], serves=[("127.0.0.1", tcp_port)], workdir=workdir)
        emu = Emulator(config, log=lambda text: None)   # (quiet: the caller has the emulator in hand)
        errors: list[BaseException] = []

        def loop():
            try:
                emu.run()
            except BaseException as exc:  # noqa: BLE001 - reported to the caller at the end
                errors.append(exc)

        thread = threading.Thread(target=loop, name="xquad-sitl", daemon=True)
        thread.start()
        try:
            yield RunningEmulator(emu, udp_port, tcp_port)
        finally:
            emu.stop()
            thread.join(timeout=10)
            emu.close()
        if errors:
            raise RuntimeError("the emulator loop failed") from errors[0]
