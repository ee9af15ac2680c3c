"""A Python API beside MAVLink: one vehicle and its firmware in lockstep, without sockets.

    from sitl import Simulator
    sim = Simulator()                      # Table 1 airframe, X geometry, default parameters
    sim.set_mode("GUIDED")                 # it boots in STABILIZE, as ArduCopter
    sim.arm()
    sim.takeoff(10.0)
    sim.run(8.0)                           # simulated seconds, as fast as the machine goes
    sim.goto(20.0, 10.0, -10.0)            # local NED [m], flown like a GUIDED position target
    sim.run(10.0)
    print(sim.state.x, sim.state.y, -sim.state.z)

Everything is deterministic: the same calls give the same flight, bit for bit.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from autopilot.geo import Location
from autopilot.modes.numbers import ARDUCOPTER_MODES
from autopilot.params import ParameterRegistry
from sitl.app.emulator import DEFAULT_HOME
from sitl.app.harness import MAX_CHUNK, Harness, firmware_params_for
from sitl.link.logs import FlightLog
from sitl.link.paramfile import apply_param_file
from sitl.world.airframe import Airframe, load_airframe
from sitl.world.dynamics import State

_MODE_NUMBERS = {name: number for number, name in ARDUCOPTER_MODES.items()}


class Simulator:
    def __init__(self, airframe: str | Path | Airframe | None = None, params: dict | str | Path | None = None,
                 home: tuple[float, float, float, float] = DEFAULT_HOME, physics_multiple: int = 1,
                 log_dir: str | Path | None = None, seed: int = 0, sysid: int | None = None):
        """``airframe``: a file, a shipped name or an :class:`Airframe`; ``params``: a mapping of
        parameter values or a YAML / ``.parm`` file; ``home``: latitude, longitude [deg], altitude AMSL [m],
        heading [deg]; ``log_dir``: write the ground-truth log (``<date>-truth.f64``, the emulator's format,
        read by ``tools/plot_flight.py`` and :func:`sitl.link.logs.read_truth`) there; close the simulator (or use
        it in a ``with`` block) to flush it; ``seed``: of the numpy Generators behind the simulated sensors' noise and gusts
        (``SIM_WIND_TURB``), so a flight repeats exactly; ``sysid``: SYSID_THISMAV's default (a swarm's vehicle i + 1)."""
        self.airframe = airframe if isinstance(airframe, Airframe) else load_airframe(airframe)
        registry = firmware_params_for(self.airframe, ParameterRegistry.from_defaults(), as_defaults=True)
        if isinstance(params, (str, Path)):
            apply_param_file(registry, params, as_defaults=True)
        elif params:
            registry.update(params)
        if sysid is not None:
            registry.override_defaults({"SYSID_THISMAV": sysid})
        lat, lon, alt, heading = home
        self.harness = Harness(self.airframe, registry, physics_multiple, configure_firmware=False,
                               initial_state=State(psi=math.radians(heading)), origin=Location(lat, lon, alt),
                               rng=np.random.default_rng(seed), seed=seed)
        self.firmware = self.harness.firmware
        self.flight_log = FlightLog(log_dir, tlog=False, mode_names=ARDUCOPTER_MODES) if log_dir is not None else None
        self._advance()                      # boot: the firmware has its first sensor readings

    def __enter__(self) -> Simulator:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        """Flush and close the ground-truth log (if any)."""
        if self.flight_log is not None:
            self.flight_log.close()
            self.flight_log = None

    def _advance(self, max_steps: int = 1, resume: bool = False) -> int:
        """Up to ``max_steps`` loop periods (all but the firmware's wakes in the flight core); returns how many.
        ``resume``: a call of a loop that changed nothing in between (:meth:`sitl.app.harness.Harness.advance`)."""
        log = self.flight_log
        truth = log.truth_room(max_steps) if log is not None else None
        done = self.harness.advance(max_steps, truth, resume)
        if truth is not None and log is not None:
            log.truth_written(done)
        return done

    # --- time ---------------------------------------------------------------------------
    @property
    def time_s(self) -> float:
        return self.harness.time_us * 1e-6

    def step(self, n: int = 1) -> None:
        """Advance ``n`` firmware loop periods (2.5 ms each)."""
        resume = False
        while n > 0:
            n -= self._advance(min(n, MAX_CHUNK), resume)
            resume = True

    def run(self, seconds: float, until=None) -> bool:
        """Advance ``seconds`` of simulated time, or until ``until(sim)`` is true (returns whether it was)."""
        steps = int(round(seconds * 1e6 / self.harness.period_us))
        if until is None:
            resume = False
            while steps > 0:
                steps -= self._advance(min(steps, MAX_CHUNK), resume)
                resume = True
            return True
        for _ in range(steps):
            self._advance()
            if until(self):
                return True
        return False

    # --- ground truth ---------------------------------------------------------------------
    @property
    def state(self) -> State:
        """The simulated vehicle's true state (NED [m], [m/s]; ZYX Euler angles [rad]; body rates [rad/s])."""
        return self.harness.vehicle.state

    @property
    def rotor_speeds(self) -> tuple[float, ...]:
        return self.harness.vehicle.rotor_speed

    @property
    def on_ground(self) -> bool:
        return self.harness.vehicle.on_ground

    @property
    def armed(self) -> bool:
        return self.firmware.armed

    @property
    def mode(self) -> str:
        return self.firmware.mode.name

    # --- commands (the same paths MAVLink commands take) ---------------------------------------
    def arm(self, force: bool = False) -> None:
        ok, why = self.firmware.arm(force)
        if not ok:
            raise RuntimeError(why)

    def disarm(self, force: bool = False) -> None:
        ok, why = self.firmware.disarm(force=force)
        if not ok:
            raise RuntimeError(why)

    def set_mode(self, mode: str | int) -> None:
        number = _MODE_NUMBERS.get(mode.upper()) if isinstance(mode, str) else mode
        if number is None:
            raise ValueError(f"unknown mode {mode!r}")
        ok, why = self.firmware.set_mode(number)
        if not ok:
            raise RuntimeError(why)

    def takeoff(self, altitude: float) -> None:
        ok, why = self.firmware.takeoff(altitude)
        if not ok:
            raise RuntimeError(why)

    def goto(self, north: float, east: float, down: float, yaw_deg: float | None = None) -> None:
        """GUIDED position target, local NED relative to home [m]."""
        values = (north, east, down) + (() if yaw_deg is None else (yaw_deg,))
        self._check_guided("goto", values)
        why = self.firmware.goto((north, east, down), None if yaw_deg is None else math.radians(yaw_deg))
        if why:
            raise RuntimeError(why)

    def set_velocity(self, north: float, east: float, down: float, yaw_deg: float | None = None) -> None:
        """GUIDED velocity target, local NED [m/s] (as SET_POSITION_TARGET_LOCAL_NED with a velocity mask).

        Like ArduCopter, the vehicle stops if it is not refreshed for ``GUID_TIMEOUT`` (3 s) of simulated time.
        """
        values = (north, east, down) + (() if yaw_deg is None else (yaw_deg,))
        self._check_guided("set_velocity", values)
        self.firmware.guided.set_velocity(self.firmware, (north, east, down),
                                          yaw=None if yaw_deg is None else math.radians(yaw_deg))

    def set_attitude(self, roll_deg: float, pitch_deg: float, yaw_deg: float, climb_rate: float = 0.0) -> None:
        """GUIDED attitude target [deg] with a climb rate [m/s, up positive] (as SET_ATTITUDE_TARGET).

        Lean is limited to ``ANGLE_MAX``; not refreshed for ``GUID_TIMEOUT`` the vehicle stops.
        """
        self._check_guided("set_attitude", (roll_deg, pitch_deg, yaw_deg, climb_rate))
        self.firmware.guided.set_attitude(self.firmware, math.radians(roll_deg), math.radians(pitch_deg),
                                          math.radians(yaw_deg), climb_rate)

    def _check_guided(self, what: str, values: tuple) -> None:
        if not all(isinstance(v, (int, float)) and math.isfinite(v) for v in values):
            raise ValueError(f"{what}: values must be finite numbers, got {values!r}")
        if self.firmware.mode is not self.firmware.guided:
            raise RuntimeError(f"{what} needs GUIDED (in {self.mode})")

    def set_param(self, name: str, value: float) -> float:
        """Validate and set a parameter (raises ParameterError); returns the stored value."""
        return self.firmware.params.set(name, value)

    def get_param(self, name: str) -> float:
        return self.firmware.params[name]
