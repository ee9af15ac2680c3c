"""The composition root: runs the emulated firmware against the simulated vehicle.

``Harness.step()`` advances one firmware loop period (2.5 ms at 400 Hz) through the objects:
sensors are read from the vehicle, the firmware answers with rotor commands,
and the physics integrates ``physics_multiple`` fixed sub-steps with those
commands held.  ``Harness.advance()`` gives the same flight faster: the firmware's Python tasks of a
period, then its control loops, the physics and the quiet periods after it in the compiled flight core
(:mod:`sitl.core.flightcore`).  Both serve both drivers of :mod:`sitl.app.clock`: lockstep (as fast as
possible, or paced at N x real time) and real-time pacing.  Simulated time is an integer count of
microseconds.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from autopilot.control import HOVER_MAX, HOVER_MIN
from autopilot.firmware import Firmware
from autopilot.hal import READINGS_LEN, ActuatorCommands
from autopilot.mixer import Motors
from autopilot.params import ParameterRegistry
from sitl.core import flightcore
from sitl.world import dynamics
from sitl.world.airframe import Airframe, load_airframe
from sitl.world.battery import UPDATE_PERIODS, SimBattery, battery_tick
from sitl.world.dynamics import State
from sitl.world.environment import Wind
from sitl.world.sensors import RC_FAIL_NEUTRAL, RC_FAIL_NO_PULSES, RC_NEUTRAL, RC_REST_PWM, Sensors, readings_from_flat
from sitl.world.vehicle import Vehicle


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
    # the share of the rotors' top thrust a hover takes, on the battery's voltage at hover (a full default battery
    # sagging under the hover's current: the rotors' top speed follows it)
    weight = airframe.mass * airframe.gravity
    hover_speed = (weight / (4.0 * airframe.thrust_coefficient)) ** 0.5
    battery = SimBattery()
    battery.configure(params)              # (the simulated battery those parameters give)
    battery.update([hover_speed] * 4, airframe.moment_coefficient, 0.0)
    hover_fraction = weight / (4.0 * airframe.thrust_coefficient * (airframe.rotor_speed_max * battery.supply) ** 2)
    (params.override_defaults if as_defaults else params.update)({
        "FRAME_TYPE": 1 if geometry == "x" else 0,
        "MOT_OMEGA_MAX": airframe.rotor_speed_max,
        "MOT_THST_HOVER": round(min(HOVER_MAX, max(HOVER_MIN, motors.hover_throttle(hover_fraction))), 4),
    })
    return params


MAX_CHUNK = flightcore.MAX_CHUNK      # the most loop periods advance() runs at once
SENSOR_STREAM = 0x5E75               # (the sensors' generator: seeded by [seed, this])
AHEAD_NONE, AHEAD_ESTIMATED, AHEAD_BAD = 0.0, 1.0, 2.0   # sitl.core.flightcore's T_AHEAD


class Harness:
    """One vehicle in lockstep with its firmware.

    ``firmware_airframe`` is the airframe the firmware is configured for
    (default: the simulated one); set it to the nominal airframe to fly a
    perturbed vehicle with unchanged firmware settings.
    """

    def __init__(self, airframe: Airframe | None = None, params: ParameterRegistry | None = None,
                 physics_multiple: int = 1, initial_state: State | None = None,
                 firmware_airframe: Airframe | None = None, configure_firmware: bool = True,
                 sensors: Sensors | None = None, rng=None, seed: int = 0, **firmware_options):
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
        # the sensors' noise: its own generator, seeded by ``seed`` (the gusts draw from ``rng``)
        self.sensors = sensors if sensors is not None else Sensors(
            np.random.default_rng([seed, SENSOR_STREAM]), self.firmware.origin, self.period_us * 1e-6,
            self.airframe.gravity)
        self._ahead = AHEAD_NONE             # the next loop period already sensed (and estimated) by the flight core
        self.battery = SimBattery()
        self._battery_update()
        self.wind = Wind(rng)                 # SIM_WIND_* from the parameters; rng: the gusts' numpy Generator
        self._world_version = -1
        # the weather, the receiver and a shove are parameters: scripts change them in flight
        self._world_params = self.firmware.params.subscribe(self._configure_world)
        self._shove_end_us = 0                # while a SIM_SHOVE_* push lasts: when it ends [us]
        self.time_us = 0
        self._commands: ActuatorCommands | None = ActuatorCommands(0, (0.0, 0.0, 0.0, 0.0), False)
        self._bufs: tuple | None = None
        self._no_rows = np.zeros(1)          # (the rows argument when no truth is written)
        self._frame_sent: tuple[int, ...] | None = None              # the last RC frame the firmware got
        self._folded = None                  # (frame, time) the last quiet periods took, for the firmware

    @property
    def commands(self) -> ActuatorCommands:
        """What the firmware commanded in the last loop period."""
        if self._commands is None:
            fw = self.firmware
            self._commands = ActuatorCommands(fw.time_us, fw.cascade.rotor_speed, fw.motors_armed())
        return self._commands

    @property
    def params(self) -> ParameterRegistry:
        return self.firmware.params

    def start_hover(self, pos_ned=(0.0, 0.0, -10.0), yaw: float = 0.0) -> None:
        """Place the vehicle in hover equilibrium at ``pos_ned``, armed, holding there."""
        w = self.airframe.hover_rotor_speed
        self.vehicle = Vehicle(self.airframe, State(psi=yaw, x=pos_ned[0], y=pos_ned[1], z=pos_ned[2]),
                               rotor_speed=(w, w, w, w))
        self.firmware.start_in_flight(self.sensors.read(self.vehicle, self.time_us), tuple(pos_ned), yaw)

    def _configure_world(self, p) -> None:
        """The SIM_* parameters of the world that a change applies to at once (only when one of them changed)."""
        self.wind.configure(p["SIM_WIND_SPD"], p["SIM_WIND_DIR"], p["SIM_WIND_TURB"])
        self.sensors.set_wind(self.wind.mean_ned)
        self.sensors.receiver.fail = int(p["SIM_RC_FAIL"])
        self.sensors.configure(p, self.airframe.rotor_speed_max)
        self.battery.configure(p)
        failed, factor = int(p["SIM_ENGINE_FAIL"]), p["SIM_ENGINE_MUL"]
        f = [factor if failed & (1 << i) else 1.0 for i in range(4)]
        self.vehicle.motor_factor = (f[0], f[1], f[2], f[3])
        if p["SIM_SHOVE_TIME"] and not self._shove_end_us:
            self._shove_end_us = self.time_us + int(p["SIM_SHOVE_TIME"]) * 1000

    def _battery_update(self, dt: float = 0.0) -> None:
        v = self.vehicle
        battery_tick(self.battery.b, v.s, v.k, v.u, self.sensors.w, dt)

    def _update_world(self) -> None:
        # the battery's update at its period numbers -- unless the flight core sensed this period already (its
        # run stopped there), having updated the battery before it
        if (self.time_us // self.period_us) % UPDATE_PERIODS == 0 and self.time_us > 0 and self._ahead == AHEAD_NONE:
            self._battery_update(UPDATE_PERIODS * self.period_us * 1e-6)
        p = self.firmware.params
        if p.version != self._world_version:
            self._world_version = p.version
            self._world_params.apply()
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
        self._step_objects()
        self.firmware.wake.now()          # (every task ran: an advance after this plans afresh)

    def _deliver_folded_frame(self) -> None:
        """The last RC frame the quiet periods took at once (identical to the one before: only its time is
        news), to the firmware before its next period, as reading it in its own period would have left it."""
        if self._folded is not None:
            frame, time_us = self._folded
            self._folded = None
            self.firmware.rc_frame(frame, time_us)

    def _step_objects(self) -> None:
        """The loop period through the objects: sensors, firmware, physics."""
        self._deliver_folded_frame()
        ahead, self._ahead = self._ahead, AHEAD_NONE
        fw = self.firmware
        if ahead == AHEAD_ESTIMATED:          # the flight core sensed this period and made its estimate
            frame = self.sensors.receiver.read(self.time_us)
            if frame:
                self._frame_sent = frame
            if fw.update_sensed(self.time_us, frame):
                fw.run_control_tasks()
            cmds = ActuatorCommands(self.time_us, fw.cascade.rotor_speed, fw.motors_armed())
        else:
            if ahead == AHEAD_BAD:            # sensed, readings the estimate refused: the firmware's own handling
                assert self._bufs is not None, "only the flight core (its buffers) senses ahead"
                rd = self._bufs[1]
                readings = readings_from_flat(rd, self.time_us, self.sensors.receiver.read(self.time_us))
            else:
                readings = self.sensors.read(self.vehicle, self.time_us)
            if readings.rc_pwm:
                self._frame_sent = readings.rc_pwm
            cmds = fw.update(readings)
        self._commands = cmds
        dt = self.physics_dt
        for _ in range(self.physics_multiple):
            self.vehicle.step(cmds.rotor_speed, dt)
        self.time_us += self.period_us

    def _compiled(self) -> dict | None:
        """The compiled flight core once ready, the firmware's arrays handed over to it."""
        compiled = flightcore.compiled
        if not compiled:
            return None
        fast = self.firmware.fast
        if not fast.compiled:
            fast.use_compiled(compiled, np.array)
            self.firmware.gcs.use_compiled(compiled)
        return compiled

    def _buffers(self, compiled: bool) -> tuple:
        """The readings, physics inputs, trigonometry and winds the flight core works in, kept between calls
        (the readings and the trigonometry carried over when the kind of array changes)."""
        if self._bufs is None or self._bufs[0] != compiled:
            make = np.zeros if compiled else (lambda n: [0.0] * n)
            bufs = (compiled, make(READINGS_LEN), make(dynamics.U_LEN), make(dynamics.T_LEN), make(3 * MAX_CHUNK))
            if self._bufs is not None:
                for old, new in ((self._bufs[1], bufs[1]), (self._bufs[3], bufs[3])):
                    for i in range(len(new)):
                        new[i] = float(old[i])
            self._bufs = bufs
        return self._bufs[1:]

    def advance(self, max_steps: int = MAX_CHUNK, truth=None, resume: bool = False) -> int:
        """Up to ``max_steps`` loop periods (at most :data:`MAX_CHUNK`) -- the same flight as that many
        :meth:`step` calls, faster: the firmware's Python tasks only in the periods its wake table names
        (:meth:`autopilot.copter.wake.WakeTable.plan`), everything else in the flight core
        (:mod:`sitl.core.flightcore`).  Returns the loop periods advanced.  ``resume``: nothing changed the
        firmware from outside since the last call (a loop of calls, as :meth:`run_for`'s), so a period the wake
        table leaves to the flight core is the core's from its start; without it the first period is the
        firmware's, which plans anew.  ``truth``: ``(rows, row)``, a flat float64 array and the row from which to
        write a truth-log row per period (:func:`sitl.core.flightcore.truth_row`; room for ``max_steps`` rows)."""
        v, sensors, fw = self.vehicle, self.sensors, self.firmware
        compiled = self._compiled()
        if not resume:
            fw.wake.now()
        self._update_world()
        if self._shove_end_us or v.shove_frd != (0.0, 0.0, 0.0) or self._ahead == AHEAD_BAD:
            fw.wake.now()
            return self._one_step(truth, self._step_objects)
        fast = fw.fast
        fw.apply_pending_params()             # (what the estimate is made with, before it is made)
        rd, u, t, winds = self._buffers(compiled is not None)
        s, k = v.arrays(compiled is not None)
        row = sensors.rows(MAX_CHUNK)
        if self._ahead == AHEAD_NONE:
            sense = compiled["sense_estimate"] if compiled else flightcore.sense_estimate
            sensors.cursor = row + 1
            if not sense(s, k, sensors.w, sensors.noise[row], fast.f, fast.g, rd, t):
                self._ahead = AHEAD_BAD           # readings the estimate refuses: the firmware's own handling
                fw.wake.now()
                return self._one_step(truth, self._step_objects)
        self._ahead = AHEAD_NONE
        period = self.period_us
        receiver = sensors.receiver
        if receiver.next_frame_us <= self.time_us and not self._frames_repeat():
            fw.wake.now("rc_frame")                # a new receiver frame: the firmware reads it
        tick = self.time_us // period
        if fw.persistence.busy and fw.wake.take_saves(self.time_us):
            fw.wake.now("persistence")             # a save finished: its acknowledgement is the period's
        if self._folded is not None and fw.wake.waits_for_receiver():
            self._deliver_folded_frame()           # (the receiver kept sending: no timeout to wake for)
            fw.wake.frame_delivered()
        if fw.gcs.input_pending() and not fw.wake.take_inputs(self.time_us):
            fw.wake.now("input")                   # what is left is the period's round's (gcs_receive)
        event_due = compiled["event_due"] if compiled else flightcore.event_due
        resumed = not fw.wake.needs_round()
        if not resumed and fw.wake.only_telemetry_due():
            # the period's only Python work is the GCS's timed sends: its events (and its vehicle task's turn,
            # which comes before them) checked first, then the sends, the rest of the period the core's
            if event_due(fast.f, fast.g, tick):
                fw.wake.now("event")
            else:
                self._deliver_folded_frame()       # (its time moves the receiver's entry on)
                fw.send_telemetry(self.time_us)
                resumed = True
        elif resumed and event_due(fast.f, fast.g, tick):
            fw.wake.now("event")                   # the firmware sees what this period holds before the core
            resumed = False
        if not resumed:
            self._deliver_folded_frame()
            frame = receiver.read(self.time_us)
            if frame:
                self._frame_sent = frame
            if not fw.update_sensed(self.time_us, frame):

                def motor_test():                 # the firmware drove the motors itself
                    for _ in range(self.physics_multiple):
                        v.step(fw.cascade.rotor_speed, self.physics_dt)
                    self.time_us += period
                    self._commands = None
                fw.wake.now()
                return self._one_step(truth, motor_test)
            fw.wake.plan()
        # the periods before the firmware's next wake; the RC frames due meanwhile are taken at once when they
        # repeat the last one (only their time is news), else the next one ends them
        n = min(max_steps, MAX_CHUNK, max(1, fw.wake.tick - tick))
        if not self._frames_repeat():
            n = min(n, max(1, -(-(receiver.next_frame_us - self.time_us) // period)))
        wind = self.wind
        saved = wind.snapshot() if n > 1 else None
        w = v.wind_ned
        winds[0], winds[1], winds[2] = w
        dt = period * 1e-6
        wind.fill(winds, 1, n - 1, dt)
        u[dynamics.U_ALPHA] = v.lag_alpha(self.physics_dt)
        u[dynamics.U_DT] = self.physics_dt
        factors = v.motor_factor
        for i in range(4):
            u[dynamics.U_MOTOR + i] = factors[i]
        u[dynamics.U_SUPPLY] = v.supply
        run: Any = compiled["run_chunk"] if compiled else flightcore.run_chunk
        rows, row0 = truth if truth is not None else (self._no_rows, 0)
        nz0 = sensors.cursor
        gcs = fw.gcs
        gcs.prepare_streamed()
        done = run(s, k, fast.f, fast.g, rd, u, t, winds, sensors.noise, nz0, sensors.w, n, tick,
                   self.physics_multiple, rows, 0 if truth is None else 1, row0, self.time_us, period,
                   float(fw.mode.number), 1.0 if fw.armed else 0.0, *gcs.core_arguments(), resumed,
                   self.battery.b, UPDATE_PERIODS * period * 1e-6, fast.log_rows)
        gcs.collect_streamed()
        v.supply = float(u[dynamics.U_SUPPLY])      # (the battery's, as the core's last update of it left it)
        ahead = float(t[dynamics.T_AHEAD])
        sensors.cursor = nz0 + done - 1 + (1 if ahead != AHEAD_NONE else 0)
        self._ahead = ahead
        if float(t[dynamics.T_STOP]) == flightcore.STOP_EVENT:
            fw.wake.now("event")                   # the firmware sees what stopped the run
        if done < n and saved is not None:    # stopped early: the gusts not used are drawn again for the periods
            wind.restore(saved)               # that come
            for _ in range(done - 1):
                wind.step(dt)
        v.wind_ned = (float(winds[3 * done - 3]), float(winds[3 * done - 2]), float(winds[3 * done - 1]))
        if done > 1 or resumed:
            self._folded = receiver.fold(self.time_us + (done - 1) * period)
        fw.wake.core_done(done if resumed else done - 1)
        self.time_us += done * period
        self._commands = None                # made when asked for: the firmware's output of the last period
        return done

    def _frames_repeat(self) -> bool:
        """The receiver's next frames repeat the last one the firmware got (or there are none)."""
        receiver = self.sensors.receiver
        if receiver.fail == RC_FAIL_NO_PULSES:
            return True
        return (RC_NEUTRAL if receiver.fail == RC_FAIL_NEUTRAL else RC_REST_PWM) is self._frame_sent

    def _one_step(self, truth, step) -> int:
        """One loop period through ``step``, its truth-log row written (``truth``: see :meth:`advance`)."""
        step()
        if truth is not None:
            rows, row = truth
            flightcore.truth_row_of(rows, row * flightcore.TRUTH_LEN, self)
        return 1

    def run_for(self, seconds: float, every_step=None) -> None:
        """Lockstep for ``seconds`` of simulated time, calling ``every_step(self)`` after each step (without
        it, the quiet periods run in the flight core: the same flight)."""
        end = self.time_us + int(round(seconds * 1e6))
        period = self.period_us
        resumed = False                   # (the first call plans afresh: the caller may have changed the firmware)
        while self.time_us < end:
            if every_step is not None:
                self.step()
                every_step(self)
            else:
                self.advance(min(MAX_CHUNK, (end - self.time_us + period - 1) // period), resume=resumed)
                resumed = True

    def guided_reference(self, offset_ned: tuple[float, float, float], seconds: float) -> tuple[list, list]:
        """GUIDED's shaped path for a position target ``offset_ned`` [m] from where the vehicle is, alone (the
        path the mode would fly, advanced at the mode task's rate with no vehicle following it): the times
        [s] from the target and the reference's offsets NED [m].  Nothing is flown or changed."""
        fw = self.firmware
        e = fw.est
        start = (e.x, e.y, e.z)
        path = fw.guided.shaped_path(fw, start, (start[0] + offset_ned[0], start[1] + offset_ned[1],
                                                 start[2] + offset_ned[2]))
        dt = fw.scheduler.dt("mode")
        t, pos = [], []
        for k in range(1, int(round(seconds / dt)) + 1):
            p, _ = path.advance(dt)
            t.append(k * dt)
            pos.append((p[0] - start[0], p[1] - start[1], p[2] - start[2]))
        return t, pos

    def mixer_saturated(self) -> bool:
        """True when the firmware's mixer limited any demand in the last loop period."""
        out = self.firmware.mixer_out
        return bool(out.limit_rp or out.limit_yaw or out.limit_thrust)

    def is_finite(self) -> bool:
        return all(math.isfinite(v) for v in self.vehicle.state)
