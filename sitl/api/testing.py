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
from sitl.app.swarm import EmulatorSwarm, swarm_configs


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
        udp_port = free_port()
        config = EmulatorConfig(airframe=airframe, params_file=params_file, sysid=sysid, speedup=speedup,
                                outs=[("127.0.0.1", udp_port)], serves=[("127.0.0.1", 0)], workdir=workdir)
        emu = Emulator(config, log=lambda text: None)   # (quiet: the caller has the emulator in hand)
        with _in_background(emu, "xquad-sitl"):         # (its TCP port the OS's pick, read back: no race)
            yield RunningEmulator(emu, udp_port, emu.servers[0].port)


@contextlib.contextmanager
def _in_background(runner, name: str):
    """``runner.run()`` (an Emulator or an EmulatorSwarm) in a daemon thread while the block runs; then stopped,
    joined and closed, and a failure of its loop raised here."""
    errors: list[BaseException] = []

    def loop():
        try:
            runner.run()
        except BaseException as exc:  # noqa: BLE001 - reported to the caller at the end
            errors.append(exc)

    thread = threading.Thread(target=loop, name=name, daemon=True)
    thread.start()
    try:
        yield runner
    finally:
        runner.stop()
        thread.join(timeout=10)
        runner.close()
    if errors:
        raise RuntimeError(f"the {name} loop failed") from errors[0]


class RunningSwarm:
    """A swarm in the background (:func:`running_swarm`): every vehicle sends to ``udp_url`` (one port, each
    with its system id i + 1); vehicle i also sends to ``own_udp_ports[i]`` (``own_mavsdk_urls[i]``: one
    MAVSDK ``System`` per vehicle, as MAVSDK's multiple-drones example) and serves ``tcp_urls[i]``."""

    def __init__(self, swarm: EmulatorSwarm, udp_port: int, tcp_ports: list[int], own_udp_ports: list[int]):
        self.swarm = swarm
        self.udp_port = udp_port
        self.udp_url = f"udpin:127.0.0.1:{udp_port}"
        self.mavsdk_url = f"udpin://0.0.0.0:{udp_port}"
        self.tcp_ports = tcp_ports
        self.tcp_urls = [f"tcp:127.0.0.1:{p}" for p in tcp_ports]
        self.own_udp_ports = own_udp_ports          # vehicle i also sends to own_udp_ports[i] (MAVSDK's shape)
        self.own_mavsdk_urls = [f"udpin://0.0.0.0:{p}" for p in own_udp_ports]

    def __len__(self) -> int:
        return len(self.swarm)

    def firmware(self, i: int):
        """Vehicle i's emulated firmware, for inspection (its state changes under you while it runs)."""
        return self.swarm[i].firmware


@contextlib.contextmanager
def running_swarm(count: int, speedup: float = 10.0, workdir: str | None = None, spacing_m: float = 10.0,
                  params_file: str | None = None):
    """Start ``count`` vehicles (``xquad-sitl --count``) on free loopback ports in a background thread, ``spacing_m``
    apart east of home; stop them on exit."""
    from sitl.app.swarm import line_offsets
    with contextlib.ExitStack() as stack:
        if workdir is None:
            workdir = stack.enter_context(tempfile.TemporaryDirectory(prefix="xquad-swarm-"))
        udp_port = free_port()
        base = EmulatorConfig(params_file=params_file, speedup=speedup, outs=[("127.0.0.1", udp_port)],
                              serves=[], workdir=workdir)
        configs = swarm_configs(base, count, line_offsets(range(count), 90.0, spacing_m))
        own_udp = []
        for c in configs:
            own_udp.append(free_port())
            c.serves = [("127.0.0.1", 0)]                # (the OS's pick, read back below: no race for it)
            c.outs = [("127.0.0.1", udp_port), ("127.0.0.1", own_udp[-1])]
        swarm = EmulatorSwarm(configs, log=lambda text: None)
        tcp_ports = [emu.servers[0].port for emu in swarm.emulators]
        with _in_background(swarm, "xquad-swarm"):
            yield RunningSwarm(swarm, udp_port, tcp_ports, own_udp)
