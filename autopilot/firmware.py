"""The emulated flight controller: task table, cascade, mixer.

``Firmware.update(readings)`` is one main-loop iteration (400 Hz): it takes the
sensor readings, runs the due tasks of :data:`TASKS` in order and returns rotor
speed commands.  It never reads a clock: time comes in the readings and each
task receives its own period ``dt``.  Parameter changes made between two
``update`` calls take effect in the second.
"""

from __future__ import annotations

import math

from autopilot.attitude import AttitudeController
from autopilot.estimator import GRAVITY, Estimator
from autopilot.hal import ActuatorCommands, SensorReadings
from autopilot.mixer import FRAME_TYPES, Mixer, MixerOutput
from autopilot.params import ParameterRegistry
from autopilot.position import HorizontalController, VerticalController
from autopilot.scheduler import Scheduler, Task

LOOP_RATE_HZ = 400

#: (task name, rate [Hz]) in execution order, like ArduCopter's scheduler_tasks[].
TASKS = (
    ("position_xy", 50),    # position -> velocity -> acceleration -> lean angles
    ("altitude", 100),      # altitude -> climb rate -> vertical acceleration
    ("attitude", 200),      # angles -> body-rate targets
    ("rate", 400),          # body rates -> U2..U4, U1 with tilt compensation, mixer
)

_STOPPED = (0.0, 0.0, 0.0, 0.0)


class Firmware:
    def __init__(self, params: ParameterRegistry | None = None, loop_rate_hz: int = LOOP_RATE_HZ):
        self.params = params if params is not None else ParameterRegistry.from_defaults()
        self.est = Estimator()
        self.attitude = AttitudeController()
        self.horizontal = HorizontalController()
        self.vertical = VerticalController()
        self.scheduler = Scheduler(loop_rate_hz, [Task(name, rate, getattr(self, "_task_" + name))
                                                  for name, rate in TASKS])
        self.armed = False
        self.time_us = 0
        # setpoint (NED [m], yaw [rad]) and velocity feed-forward [m/s]
        self.pos_target = (0.0, 0.0, 0.0)
        self.vel_ff = (0.0, 0.0, 0.0)
        self.yaw_target = 0.0
        self.u = (0.0, 0.0, 0.0, 0.0)           # U1 [N], U2 [N], U3 [N], U4 [N m]
        self.mixer_out = MixerOutput(_STOPPED, False, False, 0)
        self._params_version = -1
        self._apply_params()

    # --- configuration ----------------------------------------------------
    def _apply_params(self) -> None:
        p = self.params
        self.attitude.configure(p)
        self.horizontal.configure(p)
        self.vertical.configure(p)
        self.mass = p["MDL_MASS"]
        self.inertia = (p["MDL_IXX"], p["MDL_IYY"], p["MDL_IZZ"])
        self.arm_length = p["MDL_ARM_LEN"]
        self.cos_tilt_min = math.cos(self.horizontal.lean_max) * 0.9
        key = (FRAME_TYPES[int(p["FRAME_TYPE"])], p["MDL_KF"], p["MDL_KM"], p["MOT_OMEGA_MIN"], p["MOT_OMEGA_MAX"])
        if getattr(self, "_mixer_key", None) != key:
            self.mixer = Mixer(*key)
            self._mixer_key = key
        self._params_version = p.version

    # --- commands -----------------------------------------------------------
    def arm(self) -> None:
        if not self.armed:
            self.armed = True
            self.attitude.reset()
            self.horizontal.reset()
            self.vertical.reset(self.est.az if self.est.valid else 0.0)

    def disarm(self) -> None:
        self.armed = False

    def set_position_target(self, pos_ned: tuple[float, float, float], yaw: float,
                            vel_ff_ned: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> None:
        values = (*pos_ned, yaw, *vel_ff_ned)
        if not all(math.isfinite(v) for v in values):
            raise ValueError(f"position target must be finite, got {values!r}")
        self.pos_target = tuple(float(v) for v in pos_ned)
        self.vel_ff = tuple(float(v) for v in vel_ff_ned)
        self.yaw_target = float(yaw)

    # --- main loop ----------------------------------------------------------
    def update(self, readings: SensorReadings) -> ActuatorCommands:
        if self.params.version != self._params_version:
            self._apply_params()
        self.time_us = readings.time_us
        if not self.est.update(readings) and not self.est.valid:
            return ActuatorCommands(readings.time_us, _STOPPED, False)
        if self.armed:
            self.scheduler.tick()
            speeds = self.mixer_out.rotor_speed
        else:
            self.scheduler.ticks += 1
            self.mixer_out = MixerOutput(_STOPPED, False, False, 0)
            speeds = _STOPPED
        return ActuatorCommands(readings.time_us, speeds, self.armed)

    def _task_position_xy(self, dt: float) -> None:
        self.horizontal.update(self.est, self.pos_target[:2], self.vel_ff[:2], dt)

    def _task_altitude(self, dt: float) -> None:
        self.vertical.update(self.est, self.pos_target[2], self.vel_ff[2], dt, self.mixer_out.limit_thrust)

    def _task_attitude(self, dt: float) -> None:
        h = self.horizontal
        self.attitude.update_angle(self.est, h.roll_target, h.pitch_target, self.yaw_target, dt)

    def _task_rate(self, dt: float) -> None:
        est = self.est
        out = self.mixer_out
        ap, aq, ar = self.attitude.update_rate(est, dt, out.limit_rp, out.limit_yaw or out.limit_rp)
        ixx, iyy, izz = self.inertia
        tilt = max(self.cos_tilt_min, est.cos_roll * est.cos_pitch)
        u1 = max(0.0, self.mass * (GRAVITY - self.vertical.accel_cmd) / tilt)
        l = self.arm_length
        self.u = (u1, ixx * ap / l, iyy * aq / l, izz * ar)
        self.mixer_out = self.mixer.mix(*self.u)
