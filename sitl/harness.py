"""The composition root: runs the emulated firmware against the simulated vehicle.

``Harness.step()`` advances one firmware loop period (2.5 ms at 400 Hz):
sensors are read from the vehicle, the firmware answers with rotor commands,
and the physics integrates ``physics_multiple`` fixed sub-steps with those
commands held.  The same ``step()`` serves both drivers of
:mod:`sitl.clock`: lockstep (as fast as possible, or paced at N x real time)
and real-time pacing.  Simulated time is an integer count of microseconds.
"""

from __future__ import annotations

import math

from autopilot.control import HOVER_MAX, HOVER_MIN
from autopilot.firmware import Firmware
import numpy as np

from autopilot.hal import READINGS_LEN, ActuatorCommands
from autopilot.mixer import Motors
from autopilot.params import ParameterRegistry
from sitl.airframe import Airframe, load_airframe
from sitl import flightcore, kernel
from sitl.dynamics import State
from sitl.environment import Wind
from sitl.sensors import Sensors
from sitl.vehicle import Vehicle


def firmware_params_for(airframe: Airframe, params: ParameterRegistry | None = None,
                        as_defaults: bool = False) -> ParameterRegistry:
    """Configure the firmware's frame and motor parameters for ``airframe``.

    This is what a user does when setting up a real flight controller for a
    frame (FRAME_TYPE, the ESC range) and what ArduCopter learns on its first
    hover (MOT_THST_HOVER).  Returns ``params`` (a new default registry if None).
    """
    params = params if params is not None else ParameterRegistry.from_defaults()
    geometry = airframe.geometry
    motors = Motors(geometry)
    motors.configure_from(params, airframe.rotor_speed_max)
    hover_fraction = airframe.mass * airframe.gravity / (4.0 * airframe.thrust_coefficient
                                                          * airframe.rotor_speed_max ** 2)
    (params.override_defaults if as_defaults else params.update)({
        "FRAME_TYPE": 1 if geometry == "x" else 0,
        "MOT_OMEGA_MAX": airframe.rotor_speed_max,
        "MOT_THST_HOVER": round(min(HOVER_MAX, max(HOVER_MIN, motors.hover_throttle(hover_fraction))), 4),
        "MDL_KM": airframe.moment_coefficient,
    })
    return params


CHUNK_STEPS = 4          # loop periods per advance(): the mode task's period, the longest run without Python


class Harness:
    """One vehicle in lockstep with its firmware.

    ``firmware_airframe`` is the airframe the firmware is configured for
    (default: the simulated one); set it to the nominal airframe to fly a
    perturbed vehicle with unchanged firmware settings.
    """

    def __init__(self, airframe: Airframe | None = None, params: ParameterRegistry | None = None,
                 physics_multiple: int = 1, initial_state: State | None = None,
                 firmware_airframe: Airframe | None = None, configure_firmware: bool = True,
                 sensors: Sensors | None = None, rng=None, **firmware_options):
        self.airframe = airframe if airframe is not None else load_airframe()
        if configure_firmware:
            params = firmware_params_for(firmware_airframe or self.airframe, params, as_defaults=True)
        self.firmware = Firmware(params, **firmware_options)
        if not isinstance(physics_multiple, int) or physics_multiple < 1:
            raise ValueError(f"physics_multiple must be a whole number >= 1, got {physics_multiple!r}")
        self.physics_multiple = physics_multiple
        self.period_us = self.firmware.scheduler.period_us
        self.physics_dt = self.period_us * 1e-6 / physics_multiple
        self.vehicle = Vehicle(self.airframe, initial_state)
        self.sensors = sensors if sensors is not None else Sensors()
        self.wind = Wind(rng)                 # SIM_WIND_* from the parameters; rng: the gusts' numpy Generator
        self._world_version = -1
        self._shove_end_us = 0                # while a SIM_SHOVE_* push lasts: when it ends [us]
        self.time_us = 0
        self.commands = ActuatorCommands(0, (0.0, 0.0, 0.0, 0.0), False)
        self.recorded: list | tuple = ()     # the truth of the quiet periods of the last advance(record=True)

    @property
    def params(self) -> ParameterRegistry:
        return self.firmware.params

    def start_hover(self, pos_ned=(0.0, 0.0, -10.0), yaw: float = 0.0) -> None:
        """Place the vehicle in hover equilibrium at ``pos_ned``, armed, holding there."""
        w = self.airframe.hover_rotor_speed
        self.vehicle = Vehicle(self.airframe, State(psi=yaw, x=pos_ned[0], y=pos_ned[1], z=pos_ned[2]),
                               rotor_speed=(w, w, w, w))
        self.vehicle.accel_ned = (0.0, 0.0, 0.0)
        fw = self.firmware
        fw.est.update(self.sensors.read(self.vehicle, self.time_us))
        fw.land_complete = pos_ned[2] >= 0.0     # a test set-up: the vehicle is already flying
        fw.arm(force=True)
        fw.set_position_target(pos_ned, yaw)

    def _update_world(self) -> None:
        p = self.firmware.params
        if p.version != self._world_version:      # the weather is a parameter: scripts change it in flight
            self._world_version = p.version
            self.wind.configure(p["SIM_WIND_SPD"], p["SIM_WIND_DIR"], p["SIM_WIND_TURB"])
            self.sensors.receiver.fail = int(p["SIM_RC_FAIL"])
            if p["SIM_SHOVE_TIME"] and not self._shove_end_us:
                self._shove_end_us = self.time_us + int(p["SIM_SHOVE_TIME"]) * 1000
        if self._shove_end_us:
            # the push lasts SIM_SHOVE_TIME, then SIM_SHOVE_TIME goes back to 0 (SIM_Aircraft::add_shove_forces)
            if self.time_us < self._shove_end_us:
                self.vehicle.shove_frd = (p["SIM_SHOVE_X"], p["SIM_SHOVE_Y"], p["SIM_SHOVE_Z"])
            else:
                self.vehicle.shove_frd = (0.0, 0.0, 0.0)
                self._shove_end_us = 0
                p.set("SIM_SHOVE_TIME", 0)
        self.vehicle.wind_ned = self.wind.step(self.period_us * 1e-6)

    def step(self) -> None:
        """Advance one firmware loop period."""
        self._update_world()
        readings = self.sensors.read(self.vehicle, self.time_us)
        self.commands = cmds = self.firmware.update(readings)
        dt = self.physics_dt
        for _ in range(self.physics_multiple):
            self.vehicle.step(cmds.rotor_speed, dt)
        self.time_us += self.period_us

    def advance(self, max_steps: int = CHUNK_STEPS, record: bool = False) -> int:
        """:meth:`step`, then the quiet loop periods after it (at most ``max_steps`` - 1) in the flight core
        (:mod:`sitl.flightcore`): the same flight as that many :meth:`step` calls, faster.  Returns the loop
        periods advanced.  ``record``: keep each quiet period's truth in :attr:`recorded` (rows of
        :data:`sitl.flightcore.ROW_LEN` values: the 12 states, rotor speeds, rotor commands)."""
        self.step()
        self.recorded = ()
        n = self._quiet_steps(max_steps - 1)
        return 1 + (self._run_core(n, record) if n else 0)

    def _quiet_steps(self, limit: int) -> int:
        """How many of the next loop periods the flight core may run (0: the next needs the objects)."""
        v = self.vehicle
        sensors = self.sensors
        if (limit <= 0 or v._flat_k is None or self._shove_end_us or v.shove_frd != (0.0, 0.0, 0.0)
                or (sensors.rng is not None and (sensors.gyro_noise or sensors.accel_noise))):
            return 0
        period = self.period_us
        frame_in = (sensors.receiver.next_frame_us - self.time_us + period - 1) // period
        return self.firmware.quiet_ticks(min(limit, frame_in))

    def _run_core(self, n: int, record: bool) -> int:
        fw = self.firmware
        compiled = flightcore.compiled_run
        run = compiled if compiled is not None else flightcore.run_quiet
        v = self.vehicle
        wind = self.wind
        saved = wind.snapshot()
        dt = self.period_us * 1e-6
        winds = [w for _ in range(n) for w in wind.step(dt)]
        f, g = fw.core_arrays()
        s = v.flat_state(compiled is not None)
        k = v.flat_coefficients(compiled is not None)
        u = [0.0] * kernel.U_LEN
        u[kernel.U_ALPHA] = v.rotors.lag_alpha(self.physics_dt)
        u[kernel.U_DT] = self.physics_dt
        rows = [0.0] * (flightcore.ROW_LEN * n) if record else [0.0]
        rd = [0.0] * READINGS_LEN
        if compiled is not None:
            f, g, rd, u, winds, rows = (np.array(a) for a in (f, g, rd, u, winds, rows))
        done = run(s, k, f, g, rd, u, winds, n, fw.scheduler.ticks, self.physics_multiple, rows, record)
        if done < n:                       # the readings went bad: those periods go through the objects
            wind.restore(saved)
            for _ in range(done):
                wind.step(dt)
        if done:
            v.adopt_flat_state(s)
            v.wind_ned = tuple(winds[3 * done - 3:3 * done])
            fw.core_done(f.tolist() if compiled is not None else f, done)
            self.time_us += done * self.period_us
            self.commands = ActuatorCommands(fw.time_us, fw.cascade.out.rotor_speed, fw.motors_armed())
            if record:
                flat = rows.tolist() if compiled is not None else rows
                self.recorded = [flat[i:i + flightcore.ROW_LEN] for i in range(0, done * flightcore.ROW_LEN,
                                                                                 flightcore.ROW_LEN)]
        return done

    def run_for(self, seconds: float, every_step=None) -> None:
        """Lockstep for ``seconds`` of simulated time, calling ``every_step(self)`` after each step (without
        it, the quiet periods run in the flight core: the same flight)."""
        end = self.time_us + int(round(seconds * 1e6))
        period = self.period_us
        while self.time_us < end:
            if every_step is not None:
                self.step()
                every_step(self)
            else:
                self.advance(min(CHUNK_STEPS, (end - self.time_us + period - 1) // period))

    def mixer_saturated(self) -> bool:
        """True when the firmware's mixer limited any demand in the last loop period."""
        out = self.firmware.mixer_out
        return bool(out.limit_rp or out.limit_yaw or out.limit_thrust)

    def is_finite(self) -> bool:
        return all(math.isfinite(v) for v in self.vehicle.state)
