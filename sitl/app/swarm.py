"""A swarm in one process: N emulated vehicles, each what ``xquad-sitl --instance i`` runs, in one loop.

Vehicle i (0-based) is instance ``first + i``: system id instance + 1 (MAVLink's system id is one byte: from
instance 255 on the ids repeat, instance % 255 + 1, each block of 255 instances on its own shared port,
14550 + instance // 255), its own TCP server (5760 + 10 x instance), its own folder ``<workdir>/<instance>/``
(eeprom, mission, signing key, onboard logs, .tlog; the truth log with ``--truth-log``) -- as
ArduPilot's ``sim_vehicle.py --count N`` gives each instance a folder named by its number -- and its own home,
offset from the first one's as sim_vehicle's ``--auto-offset-line BEARING,DISTANCE`` or ``--swarm FILE``
(swarminit.txt: ``INSTANCE=EAST,NORTH,UP,HEADING`` per line, metres and degrees) place them.  Telemetry:
every vehicle sends to the same UDP port (the default 127.0.0.1:14550, or the ``--out`` endpoints), each with
its own system id, so one ground station listening there (QGroundControl, MAVProxy, a pymavlink script, a
MAVSDK ``udpin``) sees them all and its replies reach each vehicle's own socket; or, with
``outputs="instance"``, each vehicle sends to the ports ``--instance`` would (14550 + 10 i and 14540 + i: for
instances 0..9 only, as those ports are).

One loop: a round asks the OS once which of all the swarm's sockets have input, then advances every vehicle
by the same number of loop periods (the flight core runs each one's quiet periods, its Python only where its
own wake table says), so they stay in step with each other in simulated time, and paces the round against
the wall clock as one emulator does.  In lockstep (no pacing) a vehicle that nothing from outside waits for
(:meth:`sitl.app.emulator.Emulator.idle`: no input on its sockets) is left behind, its periods owed, and run
in one go when it has input -- caught up to the round first, its sockets then read as in every round -- or
when the vehicles' positions are broadcast (once a simulated second), or at the end of a run
(:meth:`EmulatorSwarm.sync`): a vehicle's flight is the same either way (its inputs are read at the rounds
they arrive in), and a quiet vehicle costs a few runs of its flight core a second, not one a round.  A
vehicle's bad input, reboot or full disk touches only that vehicle.

The vehicles see each other as ADS-B traffic (:mod:`sitl.world.traffic`): every second of simulated time
each one's position and velocity is broadcast, and every other vehicle's ADS-B receiver hears it -- kept
with ADSB_TYPE set, avoided with AVD_ENABLE (both 0 by default, as ArduCopter's: then nothing is heard).
"""

from __future__ import annotations

import logging
import math
import os
import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import replace
from pathlib import Path

from autopilot.geo import Location, ned_to_global
from sitl.app.clock import Pacer
from sitl.app.emulator import API_PORT, DEFAULT_HOST, GCS_PORT, MAX_DEFAULT_INSTANCE, Emulator, EmulatorConfig
from sitl.link.network import Readiness
from sitl.world.battery import UPDATE_PERIODS
from sitl.world.traffic import BROADCAST_US, Airspace

_log = logging.getLogger("xquad.swarm")

#: the shared telemetry output of a swarm by default: the ground stations' port (of the first block of
#: SYSIDS vehicles; block b's: GCS_PORT + b)
SHARED_OUT = (DEFAULT_HOST, GCS_PORT)
#: the system ids one MAVLink network holds (one byte, 0 reserved): vehicle instance i has id i % SYSIDS + 1,
#: so the ids repeat from the 256th vehicle on, each block of SYSIDS vehicles on its own shared port
SYSIDS = 255
MAX_COUNT = 1020               # four blocks of system ids (a TCP server each: 5760 + 10 x instance)
OUTPUTS = ("shared", "instance")
#: loop periods a round advances every vehicle by at least (10 ms simulated): a round's fixed costs (the
#: selector, each vehicle's socket polls) are paid once per this much of every vehicle's flight
MIN_ROUND_PERIODS = 4
#: in lockstep a round ends where the 10 Hz work falls (every 40 loop periods at 400 Hz): where a vehicle's
#: 10 Hz tasks are its Python's (an RC override active, a check counting down), its round is one run of the
#: flight core after them -- not two, split at that boundary; the sockets are read every 0.1 s simulated
ROUND_ALIGN = UPDATE_PERIODS
#: threads a round of the loop steps its vehicles in (at most the machine's cores): one vehicle's flight core
#: runs without the GIL while another's Python runs
WORKERS = 2


#: instance -> (east, north, up [m], heading [deg] or None: the first vehicle's): where each one's home is
Offsets = dict[int, tuple[float, float, float, float | None]]


class SwarmError(ValueError):
    """A swarm that cannot be set up as asked (its ports, ids or homes)."""


def read_swarm_file(path: str | Path) -> Offsets:
    """sim_vehicle.py's swarminit.txt: ``INSTANCE=EAST,NORTH,UP[,HEADING]`` per line (metres, degrees; ``#``
    starts a comment) -> instance -> (east, north, up, heading or None: the first vehicle's).  A line
    that is not that form is refused with its number."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise SwarmError(f"--swarm {path}: cannot read it: {exc}") from None
    offsets: Offsets = {}
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        key, _, value = line.partition("=")
        try:
            instance, parts = int(key), [float(v) for v in value.split(",")]
        except ValueError:
            instance, parts = -1, []
        if not 3 <= len(parts) <= 4 or not all(math.isfinite(v) for v in parts) or instance < 0:
            raise SwarmError(f"--swarm {path}:{number}: expected INSTANCE=EAST,NORTH,UP[,HEADING], got {raw!r}")
        if instance not in offsets:                  # (the first line for an instance wins, as sim_vehicle's)
            offsets[instance] = (parts[0], parts[1], parts[2], parts[3] if len(parts) == 4 else None)
    return offsets


def line_offsets(instances: range, bearing_deg: float, spacing_m: float) -> Offsets:
    """sim_vehicle.py's ``--auto-offset-line BEARING,DISTANCE``: vehicle k of the swarm ``spacing_m`` x k
    from the first along ``bearing_deg`` (east, north, up, heading None)."""
    b = math.radians(bearing_deg)
    first = instances.start
    return {i: (math.sin(b) * spacing_m * (i - first), math.cos(b) * spacing_m * (i - first), 0.0, None)
            for i in instances}


def offset_home(home: tuple[float, float, float, float], east: float, north: float, up: float,
                heading: float | None = None) -> tuple[float, float, float, float]:
    """``home`` (latitude, longitude [deg], altitude AMSL [m], heading [deg]) moved ``east``, ``north`` and
    ``up`` [m], its heading ``heading`` (None: home's)."""
    lat, lon, alt, hdg = home
    here = ned_to_global(Location(lat, lon, alt), north, east, -up)
    return here.lat_deg, here.lon_deg, here.alt_amsl, hdg if heading is None else heading


def swarm_configs(base: EmulatorConfig, count: int, offsets: Offsets | None = None,
                  outputs: str = "shared") -> list[EmulatorConfig]:
    """The configuration of each of ``count`` vehicles from the first one's (``base``: its instance, home,
    parameters, speed-up, ...); ``offsets`` (instance -> east, north, up [m], heading [deg] or None) move
    each one's home from the first one's (an instance missing there: at the first one's home).  See the
    module's docstring for ids, ports and folders."""
    if not 1 <= count <= MAX_COUNT:
        raise SwarmError(f"--count {count}: must be 1..{MAX_COUNT} (each vehicle's system id is its instance + 1; "
                         f"MAVLink's system id is one byte, so past {SYSIDS} vehicles the ids repeat, each "
                         f"block of {SYSIDS} on its own shared port)")
    if outputs not in OUTPUTS:
        raise SwarmError(f"swarm outputs must be one of {', '.join(OUTPUTS)}, got {outputs!r}")
    instances = range(base.instance, base.instance + count)
    if base.sysid is not None and count > 1:
        raise SwarmError("--sysid with --count: each vehicle's system id is its instance + 1 (as sim_vehicle's "
                         "--auto-sysid); drop --sysid or use --instance to move them")
    if base.ins and count > 1:
        raise SwarmError("--in with --count: every vehicle would listen on the same port; use the shared "
                         "--out port or each vehicle's TCP server")
    if outputs == "instance" and base.outs is None and instances.stop - 1 > MAX_DEFAULT_INSTANCE:
        raise SwarmError(f"per-instance outputs exist for instances 0..{MAX_DEFAULT_INSTANCE} (14550+10N and "
                         f"14540+N); {count} vehicles from instance {base.instance} need the shared output")
    serves = base.serve_endpoints()
    configs = []
    for i in instances:
        home = offset_home(base.home, *(offsets or {}).get(i, (0.0, 0.0, 0.0, None)))
        if base.outs is not None:
            outs = list(base.outs)
        elif outputs == "shared":
            outs = [(SHARED_OUT[0], SHARED_OUT[1] + i // SYSIDS)]     # (a block of system ids a port)
        else:
            outs = [(DEFAULT_HOST, GCS_PORT + 10 * i), (DEFAULT_HOST, API_PORT + i)]
        shift = 10 * (i - base.instance)
        own_serves = [(h, p + shift if p else 0) for h, p in serves]     # (port 0: each one the OS's pick)
        if any(p > 65535 for _, p in own_serves):
            raise SwarmError(f"vehicle {i}: its TCP server port would pass 65535; give fewer vehicles or "
                             "--serve none")
        workdir = str(Path(base.workdir) / str(i)) if count > 1 else base.workdir
        log_dir = None if base.log_dir is None else (str(Path(base.log_dir) / str(i)) if count > 1 else base.log_dir)
        configs.append(replace(base, instance=i, home=home, outs=outs, serves=own_serves, workdir=workdir,
                               log_dir=log_dir, sysid=base.sysid if base.sysid is not None else i % SYSIDS + 1))
    return configs


def _prefixed(say: Callable[[str], None] | None, prefix: str) -> Callable[[str], None] | None:
    """``say`` with each text after ``prefix`` (which vehicle said it); None stays None (logging's default)."""
    if say is None:
        return None
    return lambda text: say(prefix + text)


class EmulatorSwarm:
    """N emulators stepped together in one loop (see the module's docstring)."""

    MONITOR_ROUNDS_S = 0.1      # run(monitor=...) calls the monitor every 0.1 s of simulated time

    def __init__(self, configs: list[EmulatorConfig], log: Callable[[str], None] | None = None,
                 warn: Callable[[str], None] | None = None):
        if not configs:
            raise SwarmError("a swarm needs at least one vehicle")
        speeds = {c.speedup for c in configs}
        if len(speeds) != 1:
            raise SwarmError("every vehicle of a swarm runs at the same speed-up")
        self.speedup = configs[0].speedup
        self.readiness = Readiness()
        self.emulators: list[Emulator] = []
        try:
            for config in configs:
                prefix = f"[{config.instance + 1}] "      # (its system id, in the first block of them)
                self.emulators.append(Emulator(config, log=_prefixed(log, prefix), warn=_prefixed(warn, prefix),
                                               readiness=self.readiness))
        except Exception:
            self.close()
            raise
        self.airspace = Airspace()         # the vehicles' ADS-B out, heard by the others
        for emu in self.emulators:
            emu.attach_traffic(self.airspace.receiver(emu.config.instance))
        self.pacer = Pacer(self.speedup)
        self.stop_requested = False
        self.time_us = 0                   # the swarm's own clock: loop periods advanced x the period
        self.owed = [0] * len(self.emulators)   # loop periods each vehicle is behind the clock (lockstep)
        self._quiet = [False] * len(self.emulators)   # found idle and left behind since
        self.workers = min(WORKERS, os.cpu_count() or 1)   # threads a lazy round steps the vehicles in
        self._executor: ThreadPoolExecutor | None = None
        self.rounds = 0
        self.worst_round_s = 0.0

    def __len__(self) -> int:
        return len(self.emulators)

    def __getitem__(self, i: int) -> Emulator:
        return self.emulators[i]

    @property
    def period_us(self) -> int:
        return self.emulators[0].harness.period_us

    @property
    def round_periods(self) -> int:
        """Loop periods the next round advances each vehicle by: one emulator's chunk at this speed-up, at
        least MIN_ROUND_PERIODS; in lockstep (a chunk of ROUND_ALIGN or more), to the next multiple of
        ROUND_ALIGN of the swarm's clock."""
        chunk = max(MIN_ROUND_PERIODS, self.emulators[0].chunk_steps)
        if chunk < ROUND_ALIGN:
            return chunk
        return ROUND_ALIGN - (self.time_us // self.period_us) % ROUND_ALIGN

    def step(self, periods: int | None = None, resume: bool = True, lazy: bool = False) -> int:
        """One round: the sockets asked once, then every vehicle advanced by ``periods`` loop periods (default
        :attr:`round_periods`) -- with ``lazy``, in lockstep, those nothing waits for left behind, as
        :meth:`run` does (see the module's docstring; :meth:`sync` brings them up).  Returns the periods
        advanced."""
        n = self.round_periods if periods is None else periods
        self.readiness.refresh()
        before = self.time_us
        self.time_us += n * self.period_us
        broadcast = self.time_us // BROADCAST_US != before // BROADCAST_US
        lazy = lazy and self.speedup is None
        todo = []
        quiet = self._quiet
        for i, emu in enumerate(self.emulators):
            # (one found idle and left behind since stays so until one of its sockets has input: nothing else
            # of it moves while it is not stepped)
            if lazy and not broadcast and (not emu.sockets_ready() if quiet[i] else emu.idle()):
                self.owed[i] += n                  # (left behind: nothing waits for it)
                quiet[i] = True
            else:
                todo.append(i)
                quiet[i] = False
        if lazy and len(todo) > 1 and self.workers > 1:
            # two threads, each its share of the vehicles: one's Python runs while the other's flight core does
            # (the core runs without the GIL); each vehicle is one thread's, its flight the same either way
            shares = [todo[k::self.workers] for k in range(self.workers)]
            for future in [self._pool().submit(self._bring, share, n, resume) for share in shares]:
                future.result()
        else:
            self._bring(todo, n, resume)
        self.rounds += 1
        if broadcast:
            self.broadcast_traffic()
        return n

    def _bring(self, vehicles: list[int], n: int, resume: bool) -> None:
        """Each of ``vehicles`` caught up to the round, then through it (``n`` loop periods, its sockets read)."""
        for i in vehicles:
            self._catch_up(i, resume)
            emu = self.emulators[i]
            left = n
            first = True
            while left > 0:
                done = emu.step(left, resume=resume, refresh=not first)
                first = False
                left -= done if done > 0 else left

    def _pool(self) -> ThreadPoolExecutor:
        if self._executor is None:
            self._executor = ThreadPoolExecutor(max_workers=self.workers, thread_name_prefix="xquad-swarm")
        return self._executor

    def _catch_up(self, i: int, resume: bool = True) -> None:
        """Vehicle ``i`` run up to the start of the round, its sockets not read (they are read at the round)."""
        emu = self.emulators[i]
        if self.owed[i] > 0:
            self._quiet[i] = False                 # (its Python runs: idle() asks it afresh next round)
        while self.owed[i] > 0:
            done = emu.step(self.owed[i], resume=resume, refresh=False, receive=False)
            self.owed[i] -= done if done > 0 else self.owed[i]

    def sync(self) -> None:
        """Every vehicle run up to the swarm's clock (those left behind: see the module's docstring)."""
        for i in range(len(self.emulators)):
            self._catch_up(i)

    def broadcast_traffic(self) -> None:
        """Every vehicle's ADS-B report, from where it is now, to the others' receivers."""
        self.airspace.broadcast_states((e.config.instance, e.origin, e.harness.vehicle.state) for e in self.emulators)

    def run(self, duration: float | None = None, monitor: Callable[[EmulatorSwarm], None] | None = None) -> None:
        """Run until :meth:`stop` (or for ``duration`` simulated seconds); ``monitor(swarm)`` every 0.1 s of
        simulated time and once at the end."""
        left = None if duration is None else int(duration * 1e6) // self.period_us
        self.pacer.start(self.time_us)
        every = int(self.MONITOR_ROUNDS_S * 1e6) // self.period_us
        countdown = every
        clock = time.perf_counter
        first = True
        while not self.stop_requested and (left is None or left > 0):
            t0 = clock()
            n = self.round_periods if left is None else min(self.round_periods, left)
            self.step(n, resume=not first, lazy=True)
            first = False
            spent = clock() - t0
            self.worst_round_s = max(self.worst_round_s, spent)
            self.pacer.wait(self.time_us)
            if left is not None:
                left -= n
            countdown -= n
            if countdown <= 0:
                countdown = every
                if monitor is not None:
                    monitor(self)
        self.sync()
        if monitor is not None:
            monitor(self)

    def stop(self) -> None:
        self.stop_requested = True

    def close(self) -> None:
        if self._executor is not None:
            self._executor.shutdown(wait=True)
            self._executor = None
        for emu in self.emulators:
            try:
                emu.close()
            except Exception:                    # one vehicle's failing close must not leak the others'
                _log.exception("closing a vehicle of the swarm")
        self.readiness.close()

    def status_line(self) -> str:
        armed = sum(1 for e in self.emulators if e.firmware.armed)
        flying = sum(1 for e in self.emulators if not e.harness.vehicle.on_ground)
        return (f"t {self.time_us / 1e6:7.1f} s {self.pacer.recent_speedup():6.2f}x | {len(self)} vehicles, "
                f"{armed} armed, {flying} flying")

    def report(self) -> str:
        target = self.pacer.describe()
        first, last = self.emulators[0].firmware.sysid, self.emulators[-1].firmware.sysid
        blocks = len({e.config.instance // SYSIDS for e in self.emulators})
        ids = f"system ids {first}..{last}" if blocks == 1 else \
            f"system ids from {first}, repeating past {SYSIDS}: {blocks} blocks, each on its own shared port"
        return "\n".join((
            f"swarm of {len(self)} vehicles ({ids})",
            f"  timing:   {target}; achieved {self.pacer.achieved_speedup():.2f}x over "
            f"{self.pacer.wall_elapsed():.1f} s of wall time, {self.pacer.recent_speedup():.2f}x recently; "
            f"{self.rounds} rounds, longest {self.worst_round_s * 1e3:.2f} ms",
            f"  clock:    simulated {self.time_us / 1e6:.2f} s",
        ))
