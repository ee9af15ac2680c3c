"""The running emulator: vehicle + firmware + UDP endpoints, paced in simulated time.

One loop iteration: receive datagrams into the links, advance the harness one
firmware period (the GCS tasks run inside it, in simulated time), send what
the firmware wrote, then wait for the wall clock (real time or N x).  A reboot
requested over MAVLink rebuilds vehicle and firmware on the ground with the
saved parameters; the endpoints stay open so clients keep their connection.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from autopilot.firmware import DEFAULT_HOME as FIRMWARE_HOME
from autopilot.geo import Location, ned_to_global
from autopilot.hal import TrafficReceiver
from autopilot.modes.numbers import ARDUCOPTER_MODES
from autopilot.params import ParameterRegistry
from autopilot.severity import SEV_WARNING
from sitl.app.clock import Pacer
from sitl.app.harness import Harness, firmware_params_for
from sitl.link.logs import DEFAULT_MAX_BYTES, FlightLog
from sitl.link.network import Readiness, TcpServer, UdpIn, UdpOut
from sitl.link.paramfile import apply_param_file
from sitl.link.storage import BackgroundWriter, FileLogStore, FileStorage, KeyFile, MissionFile
from sitl.world.airframe import Airframe, load_airframe
from sitl.world.dynamics import State

#: lat [deg], lon [deg], alt AMSL [m], heading [deg]: the firmware's default origin (ArduPilot's CMAC field)
#: facing as ArduPilot SITL's CMAC location does
_log = logging.getLogger("xquad.emulator")

DEFAULT_HOME = (FIRMWARE_HOME.lat_deg, FIRMWARE_HOME.lon_deg, FIRMWARE_HOME.alt_amsl, 353.0)
# Default telemetry outputs of instance N: the ground-station port shifts by 10 N (ArduPilot's sim_vehicle -I N),
# the MAVSDK / offboard-API port by N (PX4's multi-vehicle rule).  Shifting both by 10 N would make instance
# N + 1's 14540 + 10 (N + 1) the same port as instance N's 14550 + 10 N: one client would see two vehicles.
GCS_PORT, API_PORT, DEFAULT_HOST = 14550, 14540, "127.0.0.1"
MAX_DEFAULT_INSTANCE = 9        # from 10 on, 14540 + N would meet the GCS ports of lower instances
#: loop periods a step runs in lockstep at most: the sockets are read every 160 ms of simulated time
LOCKSTEP_CHUNK = 64
DEFAULT_SERVE = ("127.0.0.1", 5760)


@dataclass
class EmulatorConfig:
    airframe: str | None = None
    params_file: str | None = None
    home: tuple[float, float, float, float] = DEFAULT_HOME   # lat [deg], lon [deg], alt AMSL [m], heading [deg]
    sysid: int | None = None
    instance: int = 0
    outs: list[tuple[str, int]] | None = None                # None: the defaults, shifted by the instance
    ins: list[tuple[str, int]] = field(default_factory=list)
    serves: list[tuple[str, int]] | None = None              # None: 127.0.0.1:5760 shifted by the instance
    speedup: float | None = 1.0                               # None: as fast as possible
    workdir: str = "."
    wipe: bool = False
    log_dir: str | None = None                                # None: no flight logs
    truth_log: bool = True                                    # with the .tlog, the ground-truth log (-truth.f64)
    log_max_mb: float = DEFAULT_MAX_BYTES / 1e6               # both logs of a run together
    signing_key: bytes | None = None                          # sign from boot on with this key
    signing_exempt: list[str] = field(default_factory=list)   # endpoint specs that take unsigned messages
    seed: int = 0                                             # of the sensors' noise and the gusts

    def out_endpoints(self) -> list[tuple[str, int]]:
        if self.outs is not None:
            return list(self.outs)
        if not 0 <= self.instance <= MAX_DEFAULT_INSTANCE:
            raise ValueError(f"instance {self.instance}: the default telemetry ports exist for instances 0.."
                             f"{MAX_DEFAULT_INSTANCE} (14550+10N and 14540+N); give --out udp:HOST:PORT for more")
        return [(DEFAULT_HOST, GCS_PORT + 10 * self.instance), (DEFAULT_HOST, API_PORT + self.instance)]

    def serve_endpoints(self) -> list[tuple[str, int]]:
        if self.serves is not None:
            return list(self.serves)
        return [(DEFAULT_SERVE[0], DEFAULT_SERVE[1] + 10 * self.instance)]

    def system_id(self) -> int:
        return self.sysid if self.sysid is not None else self.instance + 1


class Emulator:
    MONITOR_STEPS = 40      # run(monitor=...) calls the monitor every 40 loop periods (0.1 s simulated)

    def __init__(self, config: EmulatorConfig, log: Callable[[str], None] | None = None,
                 warn: Callable[[str], None] | None = None, readiness: Readiness | None = None):
        """``log(text)`` receives the emulator's messages (a client connected, ready to arm, ...) and
        ``warn(text)`` its warnings; by default both go to ``logging`` (the logger ``xquad.emulator``, at
        INFO and WARNING), which the CLI's console shows and a library user configures as any other.
        ``readiness``: a selector shared with other emulators in this process (a swarm's), refreshed by its
        owner once a round (``step(refresh=False)``) and not closed with this emulator."""
        self.config = config
        self.log = log if log is not None else _log.info
        self.warn = warn if warn is not None else _log.warning
        self.airframe: Airframe = load_airframe(config.airframe)
        lat, lon, alt, heading = config.home
        self.origin = Location(lat, lon, alt)
        self.heading = math.radians(heading)
        try:
            Path(config.workdir).mkdir(parents=True, exist_ok=True)     # saved parameters must have a home
        except OSError as exc:
            raise OSError(f"--workdir {config.workdir}: cannot create it: {exc.strerror}") from None
        self.writer = BackgroundWriter()        # saves run off the loop; acknowledged once durable
        self.storage = FileStorage(Path(config.workdir) / f"eeprom-{config.instance}.parm", self.writer)
        self.mission_file = MissionFile(Path(config.workdir) / f"mission-{config.instance}.json", self.writer)
        self.key_file = KeyFile(Path(config.workdir) / f"signing-{config.instance}.key", self.writer)
        logs = "logs" if config.instance == 0 else f"logs-{config.instance}"
        self.log_store = FileLogStore(Path(config.workdir) / logs)     # the onboard .BIN logs, as ArduPilot SITL
        if config.wipe:
            self.storage.wipe()
            self.mission_file.wipe()          # the signing key stays: --wipe is no way around signing
        self._check_params()                    # fail early, before any socket is opened
        self.endpoints: list[UdpOut | UdpIn] = []
        self.servers: list[TcpServer] = []
        self._own_readiness = readiness is None
        self.readiness = Readiness() if readiness is None else readiness   # one OS call a tick: which have input
        try:
            self.endpoints += [UdpOut(h, p) for h, p in config.out_endpoints()]
            self.endpoints += [UdpIn(h, p) for h, p in config.ins]
            self.servers += [TcpServer(h, p) for h, p in config.serve_endpoints()]
            for watched in (*self.endpoints, *self.servers):
                watched.watch(self.readiness)
            self._mark_signing_exempt(config.signing_exempt)
        except Exception:
            self.close()
            raise
        self.boots = 0
        self.worst_step_s = 0.0
        self.flight_log = FlightLog(config.log_dir, max_bytes=int(config.log_max_mb * 1e6),
                                    mode_names=ARDUCOPTER_MODES, truth=config.truth_log) \
            if config.log_dir else None
        self._log_stop_reported = False
        self._tlog_out_link = None
        self.traffic_receiver: TrafficReceiver | None = None     # an ADS-B receiver (a swarm's), every boot's
        if self.flight_log is not None:
            for ep in self.endpoints:
                self._tap(ep.link)
        self.harness = self._boot()
        self._resume = False                  # (the first advance plans afresh)
        self.ready_announced = False
        self.stop_requested = False
        self.pacer = Pacer(config.speedup)

    def _mark_signing_exempt(self, specs: list[str]) -> None:
        """The links the user named take unsigned messages even with signing on (ArduPilot's channel 0)."""
        for spec in specs:
            hits: list = [ep.link for ep in self.endpoints if spec == f"udp:{ep.host}:{ep.port}"]
            hits += [s for s in self.servers if spec == f"tcp:{s.host}:{s.port}"]
            if not hits:
                raise ValueError(f"--signing-exempt {spec}: no --out, --in or --serve endpoint is {spec}")
            for hit in hits:
                hit.signing_exempt = True

    def _registry(self) -> ParameterRegistry:
        reg = firmware_params_for(self.airframe, ParameterRegistry.from_defaults(), as_defaults=True)
        if self.config.params_file:
            apply_param_file(reg, self.config.params_file, as_defaults=True)
        reg.override_defaults({"SYSID_THISMAV": self.config.system_id()})
        return reg

    def _check_params(self) -> None:
        self._registry()

    def _boot(self) -> Harness:
        params = self._registry()
        harness = Harness(self.airframe, params, configure_firmware=False,
                          initial_state=State(psi=self.heading), origin=self.origin, storage=self.storage,
                          mission_storage=self.mission_file, key_storage=self.key_file,
                          signing_key=self.config.signing_key, log_store=self.log_store,
                          unix_epoch_us=int(time.time() * 1e6), seed=self.config.seed,
                          rng=np.random.default_rng(self.config.seed))
        fw = harness.firmware
        fw.traffic_receiver = self.traffic_receiver
        if self.config.sysid is not None and fw.sysid != self.config.sysid:
            fw.params.set("SYSID_THISMAV", self.config.sysid)     # --sysid wins over a saved value
            fw.sysid = self.config.sysid
        for ep in self.endpoints:
            fw.gcs.add_link(ep.link)
        for server in self.servers:
            for link in server.links():
                fw.gcs.add_link(link)
        files = (self.storage, self.mission_file, self.key_file)
        for text in [w for f in files for w in f.warnings] + fw.boot_messages:
            self.warn(text)
        for f in files:
            f.warnings.clear()
        self.boots += 1
        self._events_seen = 0
        return harness

    def attach_traffic(self, receiver: TrafficReceiver | None) -> None:
        """The ADS-B receiver this vehicle hears traffic on, now and after every reboot."""
        self.traffic_receiver = receiver
        self.harness.firmware.traffic_receiver = receiver

    def _tap(self, link) -> None:
        """Log what ``link`` accepted; and what the vehicle sent on it if no other link's output is logged
        yet: the .tlog shows one link's telemetry (as the ground station's own log would), not every copy of
        each message with the same time stamp, which would double the rates and break mavloss's count."""
        assert self.flight_log is not None, "tapping a link with no log"
        link.on_accept = self.flight_log.incoming
        if self._tlog_out_link is None:
            self._tlog_out_link = link
            link.on_write = self.flight_log.outgoing
            link.on_write_frames = self.flight_log.outgoing_frames

    @property
    def firmware(self):
        return self.harness.firmware

    @property
    def time_us(self) -> int:
        """The vehicle's simulated time since its last boot [us]."""
        return self.harness.time_us

    def describe_endpoints(self) -> list[str]:
        return [ep.describe() for ep in self.endpoints] + [s.describe() for s in self.servers]

    @property
    def chunk_steps(self) -> int:
        """Loop periods one step may simulate: in lockstep as fast as possible, up to LOCKSTEP_CHUNK (the flight
        core runs the quiet ones; the sockets are read between steps, every 160 ms of simulated time); paced at
        N x real time, one up to 20x -- the sockets are read every loop period, as ArduCopter SITL reads them,
        so a command reaches the vehicle within 2.5 ms of its own time -- then N / 10 (a quarter of a
        millisecond of wall time)."""
        speedup = self.config.speedup
        return LOCKSTEP_CHUNK if speedup is None else max(1, min(LOCKSTEP_CHUNK, int(speedup // 10)))

    def idle(self) -> bool:
        """Nothing from outside waits for this vehicle: none of its sockets has input (as the shared selector
        last saw them), none is buffered, no save is under way -- a swarm may leave it behind for a while."""
        if self.sockets_ready():
            return False
        fw = self.harness.firmware
        return not fw.gcs.input_pending() and not fw.persistence.busy

    def sockets_ready(self) -> bool:
        """One of its sockets has input, as the shared selector last saw them (what can change for a vehicle
        left behind: nothing else of it moves until it is stepped)."""
        ready = self.readiness.ready
        if ready:
            for ep in self.endpoints:
                if ep.sock in ready:
                    return True
            for server in self.servers:
                if server.sock in ready or any(c.sock in ready for c in server.clients):
                    return True
        return False

    def step(self, max_steps: int = LOCKSTEP_CHUNK, resume: bool = False, refresh: bool = True,
             receive: bool = True) -> int:
        """Receive, simulate up to ``max_steps`` loop periods (:meth:`sitl.app.harness.Harness.advance`: the
        firmware's Python where its wake table says, the flight core in between), send.  Returns the loop
        periods simulated.  ``resume``: nothing but this loop changed the firmware since the last call;
        ``refresh``: ask the OS which sockets have input (False: the owner of a shared selector has);
        ``receive``: False, read nothing (a swarm catching a vehicle up to the time its input is read at)."""
        fw = self.harness.firmware
        if refresh:
            self.readiness.refresh()
        if receive:
            self._accept()
        log = self.flight_log
        if log is not None:
            log.sim_us = self.harness.time_us
        if receive:
            for ep in self.endpoints:
                ep.poll(self.harness.time_us)
        truth = log.truth_room(max_steps) if log is not None else None
        done = self.harness.advance(max_steps, truth, resume=resume and self._resume)
        self._resume = True
        if truth is not None and log is not None:
            log.truth_written(done)
            if log.stopped is not None and not self._log_stop_reported:
                self._log_stop_reported = True       # the flight goes on; say so once, to the GCS too
                fw.statustext(SEV_WARNING, f"Logging stopped: {log.stopped}")
                self.warn(f"flight logging stopped: {log.stopped}; the flight goes on")
        for ep in self.endpoints:
            ep.flush()
        for server in self.servers:
            server.flush()
            for client in server.reap():
                if client.link is self._tlog_out_link:
                    self._tlog_out_link = None                # the next link to connect takes over the .tlog
                fw.gcs.remove_link(client.link)
                fw.wake.now()
                self.log(f"TCP client {client.addr[0]}:{client.addr[1]} disconnected")
        if not self.ready_announced and fw.prearm_failure() is None:
            self.ready_announced = True
            self.log(f"vehicle {fw.sysid} ready to arm (simulated time {fw.time_us / 1e6:.2f} s)")
        if fw.reboot_requested:
            self.log("reboot requested: restarting the vehicle on the ground with its saved parameters")
            self.writer.flush()      # what the old firmware saved is on disk before the new one reads it
            fw.shutdown()            # and its onboard log is complete
            for ep in self.endpoints:
                ep.link.read()       # drop what arrived for the old firmware
            for server in self.servers:
                for link in server.links():
                    link.read()
            self.harness = self._boot()
            self._resume = False
            self.ready_announced = False
            self.pacer.start(self.harness.time_us)      # simulated time starts again at boot
        return done

    def _accept(self) -> None:
        """New TCP clients, and what the TCP clients' sockets have."""
        fw = self.harness.firmware
        for server in self.servers:
            for client in server.accept():
                if self.flight_log is not None:
                    self._tap(client.link)
                fw.gcs.add_link(client.link)
                fw.wake.now()               # (a new channel: its streams, its heartbeat)
                self.log(f"TCP client {client.addr[0]}:{client.addr[1]} connected to port {server.port}")
            server.poll(self.harness.time_us)

    def run(self, duration: float | None = None, monitor=None) -> None:
        """Run until :meth:`stop` (or for ``duration`` simulated seconds).

        ``monitor(emulator)``, if given, is called every :attr:`MONITOR_STEPS` loop periods (the console's
        status line and messages), and once more at the end; it must be quick.
        """
        steps = None if duration is None else int(duration * 1e6) // self.harness.period_us
        self.pacer.start(self.harness.time_us)
        countdown = self.MONITOR_STEPS
        clock = time.perf_counter
        resume = False                   # (the first period plans afresh: the caller may have changed the firmware)
        while not self.stop_requested and (steps is None or steps > 0):
            t0 = clock()
            chunk = self.chunk_steps
            done = self.step(chunk if steps is None else min(chunk, steps), resume)
            resume = True
            spent = clock() - t0
            if spent > self.worst_step_s:
                self.worst_step_s = spent           # the longest single step (<= 10 ms simulated), for the report
            self.pacer.wait(self.harness.time_us)
            if steps is not None:
                steps -= done
            countdown -= done
            if countdown <= 0:
                countdown = self.MONITOR_STEPS
                if monitor is not None:
                    monitor(self)
        if monitor is not None:
            monitor(self)                # what happened since the last call, before the caller reports the end

    # --- what the console shows -------------------------------------------------------------
    def new_events(self) -> list[tuple[int, int, str]]:
        """The vehicle's STATUSTEXTs (time_us, severity, text) since the last call."""
        fw = self.harness.firmware
        n = min(fw.events_total - self._events_seen, len(fw.events))
        self._events_seen = fw.events_total
        return fw.events[-n:] if n > 0 else []

    def _where(self):
        """True state, (north, east, up) [m] from home, heading [deg], ground speed [m/s]."""
        s = self.harness.vehicle.state
        hn, he, hd = self.harness.firmware.home_ned
        return s, (s.x - hn, s.y - he, hd - s.z), math.degrees(s.psi) % 360.0, math.hypot(s.vx, s.vy)

    def status_line(self) -> str:
        """One line: simulated time, mode, armed, altitude, position, heading, ground speed, speed-up."""
        fw = self.harness.firmware
        _, (north, east, up), heading, speed = self._where()
        return (f"t {self.harness.time_us / 1e6:7.1f} s {self.pacer.recent_speedup():6.2f}x | {fw.mode.name:<9s} "
                f"{'ARMED' if fw.armed else 'disarmed':8s} | alt {up:6.1f} m | N {north:7.1f} E {east:7.1f} m"
                f" | hdg {heading:3.0f} | gs {speed:4.1f} m/s")

    def report(self) -> str:
        """The run's timing and the vehicle's state, like PX4's ``sih status``."""
        fw, h, pacer = self.harness.firmware, self.harness, self.pacer
        s, (north, east, up), heading, speed = self._where()
        here = ned_to_global(self.origin, s.x, s.y, s.z)
        target = pacer.describe()
        clients = sum(len(server.clients) for server in self.servers)
        links = ", ".join(self.describe_endpoints()) or "none"
        return "\n".join((
            f"status of vehicle {fw.sysid} ({self.airframe.name}, {self.airframe.geometry}, "
            f"{self.airframe.fidelity} physics)",
            f"  timing:   {target}; achieved {pacer.achieved_speedup():.2f}x over {pacer.wall_elapsed():.1f} s "
            f"of wall time, {pacer.recent_speedup():.2f}x recently; longest step {self.worst_step_s * 1e3:.2f} ms",
            f"  clock:    simulated {h.time_us / 1e6:.2f} s, loop {1e6 / h.period_us:.0f} Hz, physics "
            f"{1e6 / h.period_us * h.physics_multiple:.0f} Hz RK4, boot {self.boots}",
            f"  vehicle:  {fw.mode.name}, {'armed' if fw.armed else 'disarmed'}, "
            f"{'flying' if not self.harness.vehicle.on_ground else 'on the ground'}, "
            f"battery {fw.battery.voltage:.2f} V {fw.battery.consumed_mah:.0f} mAh used",
            f"  position: N {north:.2f} E {east:.2f} D {0.0 - up:.2f} m from home, lat {here.lat_deg:.7f} "
            f"lon {here.lon_deg:.7f} alt {here.alt_amsl:.2f} m AMSL, heading {heading:.1f} deg, "
            f"ground speed {speed:.2f} m/s",
            f"  links:    {links}; {clients} TCP client(s)",
            f"  errors:   {fw.gcs.internal_errors} internal (messages refused), {fw.gcs.build_errors} in telemetry",
        ))

    def stop(self) -> None:
        self.stop_requested = True

    def close(self) -> None:
        if getattr(self, "harness", None) is not None:
            self.harness.firmware.shutdown()
        for ep in getattr(self, "endpoints", []) + getattr(self, "servers", []):
            ep.close()
        if getattr(self, "writer", None) is not None:
            self.writer.close()          # every submitted save completes before the process ends
        flight_log = getattr(self, "flight_log", None)
        if flight_log is not None:
            flight_log.close()
        if getattr(self, "readiness", None) is not None and getattr(self, "_own_readiness", True):
            self.readiness.close()
