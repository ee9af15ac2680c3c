"""A swarm beside MAVLink: N vehicles in lockstep, each a :class:`~sitl.api.simulator.Simulator`.

    from sitl import Swarm
    swarm = Swarm(3, spacing_m=10.0)       # three vehicles 10 m apart on a line east of home
    for sim in swarm:
        sim.set_mode("GUIDED"); sim.arm(); sim.takeoff(10.0)
    swarm.run(10.0)                         # every vehicle 10 simulated seconds, in step with the others
    print([round(-sim.state.z, 1) for sim in swarm])

Vehicle i is what ``Simulator(home=...)`` would be with its home moved (``spacing_m`` along
``bearing_deg``, or ``offsets``: east, north, up [m] per vehicle), its system id i + 1
(``SYSID_THISMAV``); each has its own state view and the same commands.  :meth:`Swarm.run` advances them
together in slices of ``slice_s`` of simulated time, so a script that reads one and commands another
sees them at the same moment to within a slice.  Deterministic: the same calls give the same flights.
The vehicles hear each other as ADS-B traffic, as ``xquad-sitl --count N``'s do (:mod:`sitl.world.traffic`;
kept with ADSB_TYPE set, avoided with AVD_ENABLE).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path

from autopilot.geo import Location
from sitl.api.simulator import Simulator
from sitl.app.emulator import DEFAULT_HOME
from sitl.app.swarm import line_offsets, offset_home
from sitl.world.airframe import Airframe
from sitl.world.traffic import BROADCAST_US, Airspace


class Swarm:
    SLICE_S = 0.1            # run() advances every vehicle this long before the next one [s]

    def __init__(self, count: int, airframe: str | Path | Airframe | None = None, params: dict | str | Path | None = None,
                 home: tuple[float, float, float, float] = DEFAULT_HOME, spacing_m: float = 0.0,
                 bearing_deg: float = 90.0, offsets: Sequence[tuple[float, float, float]] | None = None,
                 seed: int = 0, slice_s: float = SLICE_S):
        """``count`` vehicles (1..255, SYSID_THISMAV i + 1); ``spacing_m`` apart along ``bearing_deg`` from
        ``home`` (sim_vehicle's --auto-offset-line), or at ``offsets`` (east, north, up [m] from home, one per vehicle); ``airframe``,
        ``params``, ``seed``: each vehicle's, as :class:`Simulator`'s."""
        if not 1 <= count <= 255:
            raise ValueError(f"count must be 1..255 (system ids 1..255), got {count!r}")
        if offsets is not None and len(offsets) != count:
            raise ValueError(f"offsets: one (east, north, up) per vehicle, {count} of them; got {len(offsets)}")
        if not (math.isfinite(spacing_m) and math.isfinite(bearing_deg) and slice_s > 0):
            raise ValueError("spacing_m and bearing_deg must be finite, slice_s positive")
        line = line_offsets(range(count), bearing_deg, spacing_m)
        self.slice_s = slice_s
        self.vehicles: list[Simulator] = []
        self.homes: list[Location] = []
        self.airspace = Airspace()
        for i in range(count):
            east, north, up = offsets[i] if offsets is not None else line[i][:3]
            lat, lon, alt, hdg = offset_home(home, east, north, up)
            self.homes.append(Location(lat, lon, alt))
            sim = Simulator(airframe, params, home=(lat, lon, alt, hdg), seed=seed, sysid=i + 1)
            sim.firmware.traffic_receiver = self.airspace.receiver(i)
            self.vehicles.append(sim)

    def __len__(self) -> int:
        return len(self.vehicles)

    def __getitem__(self, i: int) -> Simulator:
        return self.vehicles[i]

    def __iter__(self) -> Iterator[Simulator]:
        return iter(self.vehicles)

    @property
    def time_s(self) -> float:
        return self.vehicles[0].time_s

    def run(self, seconds: float, until: Callable[[Swarm], bool] | None = None) -> bool:
        """Advance every vehicle ``seconds`` of simulated time, slice by slice, or until ``until(swarm)`` is true
        after a slice (returns whether it was)."""
        period_us = self.vehicles[0].harness.period_us
        left = int(round(seconds * 1e6 / period_us))
        per_slice = max(1, int(round(self.slice_s * 1e6 / period_us)))
        while left > 0:
            n = min(per_slice, left)
            before = self.vehicles[0].harness.time_us
            for sim in self.vehicles:
                sim.step(n)
            left -= n
            if self.vehicles[0].harness.time_us // BROADCAST_US != before // BROADCAST_US:
                self.broadcast_traffic()
            if until is not None and until(self):
                return True
        return until is None

    def broadcast_traffic(self) -> None:
        """Every vehicle's ADS-B report, from where it is now, to the others' receivers."""
        self.airspace.broadcast_states((i, self.homes[i], sim.harness.vehicle.state)
                                       for i, sim in enumerate(self.vehicles))

    def close(self) -> None:
        for sim in self.vehicles:
            sim.close()

    def __enter__(self) -> Swarm:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
