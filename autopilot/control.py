"""The control cascade of the paper's section VI, in ArduCopter's units: targets in, rotor speeds out.

The rate loops output normalised roll, pitch and yaw commands and the altitude
loop a throttle (0..1, ArduCopter's AC_PosControl), which the motors
(:class:`~autopilot.mixer.Motors`, AP_MotorsMatrix) mix into rotor-speed
commands; no mass or inertia model is used (the hover throttle MOT_THST_HOVER
is learned in flight, as ArduCopter's MOT_HOVER_LEARN).

:class:`Targets` is what the flight mode asks for each tick; :class:`Cascade`
owns the controllers and runs the four control tasks of the firmware's task
table (``position_xy``, ``altitude``, ``attitude``, ``rate``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from enum import IntEnum
from typing import NamedTuple

from autopilot import core
from autopilot.attitude import AttitudeController, wrap_pi
from autopilot.estimator import Estimator
from autopilot.mixer import FRAME_TYPES, MixerOutput, Motors, output_from, write_output
from autopilot.params import ParamSource
from autopilot.position import HorizontalController, VerticalController
from autopilot.scheduler import Scheduler

STOPPED = (0.0, 0.0, 0.0, 0.0)


class XY(IntEnum):
    """The horizontal target's kind (:attr:`Targets.xy`), numbered as the flight core's ``G_XY``."""
    POS = int(core.XY_POS)
    VEL = int(core.XY_VEL)
    ANGLE = int(core.XY_ANGLE)
    RATE = int(core.XY_RATE)


class Z(IntEnum):
    """The vertical target's kind (:attr:`Targets.z`), numbered as the flight core's ``G_Z``."""
    POS = int(core.Z_POS)
    VEL = int(core.Z_VEL)
    THRUST = int(core.Z_THRUST)


class Setpoint(NamedTuple):
    """What the control loops fly for one loop period: the mode's :class:`Targets` as published to them
    (immutable: a controller cannot change what the mode asked for, and what was flown is kept as
    :attr:`Cascade.setpoint`).  The fields mean what :class:`Targets`' do."""

    xy: XY
    z: Z
    pos_ned: tuple[float, float, float]
    vel_ned: tuple[float, float, float]
    accel_ne: tuple[float, float]
    roll: float
    pitch: float
    yaw: float
    yaw_rate: float
    thrust: float
    rate_frd: tuple[float, float, float]
    boost: bool


class Targets:
    """What the flight mode wants: the mode's builder of the :class:`Setpoint` the control loops fly.
    Mutable, rewritten by the mode each tick; published once a loop period (:meth:`publish`).

    Horizontal (``xy``): ``XY.POS`` -- track ``pos_ned[:2]`` with ``vel_ned[:2]``
    and ``accel_ne`` as feed-forward; ``XY.VEL`` -- fly ``vel_ned[:2]`` plus
    ``accel_ne``; ``XY.ANGLE`` -- fly ``roll``/``pitch`` [rad] directly.
    Vertical (``z``): ``Z.POS`` -- hold ``pos_ned[2]`` with ``vel_ned[2]`` as
    feed-forward; ``Z.VEL`` -- climb at ``vel_ned[2]`` (NED, down positive);
    ``Z.THRUST`` -- the pilot's ``thrust`` (throttle 0..1, tilt-compensated unless ``boost`` is False), no
    altitude control.  ``XY.RATE``: fly the body rates ``rate_frd`` [rad/s] (ACRO), no angle loop.
    Heading: ``yaw`` [rad] with ``yaw_rate`` [rad/s] as feed-forward.
    """

    __slots__ = ("xy", "z", "pos_ned", "vel_ned", "accel_ne", "roll", "pitch", "yaw", "yaw_rate", "thrust",
                 "rate_frd", "boost")

    def __init__(self) -> None:
        self.xy: XY = XY.POS
        self.z: Z = Z.POS
        self.pos_ned = (0.0, 0.0, 0.0)
        self.vel_ned = (0.0, 0.0, 0.0)
        self.accel_ne = (0.0, 0.0)
        self.roll = 0.0
        self.pitch = 0.0
        self.yaw = 0.0
        self.yaw_rate = 0.0
        self.thrust = 0.0
        self.rate_frd = (0.0, 0.0, 0.0)
        self.boost = True

    def publish(self) -> Setpoint:
        """The targets as they are now, frozen for the control loops."""
        return Setpoint(self.xy, self.z, self.pos_ned, self.vel_ned, self.accel_ne, self.roll, self.pitch, self.yaw,
                        self.yaw_rate, self.thrust, self.rate_frd, self.boost)

    def hold(self, pos_ned: Sequence[float], yaw: float) -> None:
        """Hold a position and heading, at rest."""
        self.xy, self.z = XY.POS, Z.POS
        self.pos_ned = (pos_ned[0], pos_ned[1], pos_ned[2])
        self.vel_ned = (0.0, 0.0, 0.0)
        self.accel_ne = (0.0, 0.0)
        self.yaw = wrap_pi(yaw)
        self.yaw_rate = 0.0
        self.boost = True

    def holds(self, pos_ned: Sequence[float], yaw: float) -> bool:
        """:meth:`hold` of these would change nothing."""
        return (self.xy is XY.POS and self.z is Z.POS and self.pos_ned == tuple(pos_ned)
                and self.vel_ned == (0.0, 0.0, 0.0) and self.accel_ne == (0.0, 0.0) and self.yaw == wrap_pi(yaw)
                and self.yaw_rate == 0.0 and self.boost)


THR_MIX_MAX = core.THR_MIX_MAX   # ArduCopter's ATC_THR_MIX_MAX: attitude over throttle while flying
HOVER_MIN, HOVER_MAX = core.HOVER_MIN, core.HOVER_MAX     # AP_MOTORS_THST_HOVER_MIN / _MAX


class Cascade:
    """The controllers, their state and the mixer output.  The attitude and rate loops and the mixer run on
    the firmware's flight-core arrays (:class:`autopilot.core.FastLoop`, shared with the estimator); the
    position and altitude loops are objects."""

    def __init__(self, est: Estimator) -> None:
        self.est = est
        self.fast = est.fast
        self.targets = Targets()
        self.setpoint: Setpoint = self.targets.publish()   # what the control loops flew in the last period
        self.attitude = AttitudeController(self.fast)
        self.horizontal = HorizontalController(self.fast)
        self.vertical = VerticalController(self.fast)
        self.throttle_hover = 0.35
        self._hover_param: float | None = None   # MOT_THST_HOVER when last applied
        self.motors: Motors | None = None
        self.stop()

    # the mixer's output and the throttle (after the angle boost) live in the flight-core state
    @property
    def out(self) -> MixerOutput:
        return output_from(self.fast.f)

    @out.setter
    def out(self, value: MixerOutput) -> None:
        write_output(self.fast.f, value)

    @property
    def limit_thrust(self) -> int:
        """The mixer's thrust limit in the last loop period (:attr:`MixerOutput.limit_thrust`)."""
        return int(self.fast.f[core.O_LIMIT_THRUST])

    @property
    def rotor_speed(self) -> tuple[float, float, float, float]:
        """The rotor-speed commands of the last loop period (:attr:`MixerOutput.rotor_speed`)."""
        v = self.fast.values(core.O_ROTOR, core.O_ROTOR + 4)
        return v[0], v[1], v[2], v[3]

    @property
    def throttle_hover(self) -> float:
        """The hover throttle: MOT_THST_HOVER, then what the altitude loop learned (MOT_HOVER_LEARN)."""
        return float(self.fast.f[core.HOVER])

    @throttle_hover.setter
    def throttle_hover(self, value: float) -> None:
        self.fast.f[core.HOVER] = value

    @property
    def throttle(self) -> float:
        """The throttle sent to the motors (after the angle boost)."""
        return float(self.fast.f[core.O_THROTTLE])

    @throttle.setter
    def throttle(self, value: float) -> None:
        self.fast.f[core.O_THROTTLE] = value

    @property
    def rate_dt(self) -> float:
        """The rate loop's period [s] (the loop period)."""
        return float(self.fast.g[core.G_DT])

    @property
    def sysid_mix(self) -> tuple[float, float, float]:
        """Added to the roll, pitch, yaw commands (SYSTEMID's mixer axes)."""
        v = self.fast.settings(core.G_SYSID_MIX, core.G_SYSID_MIX + 3)
        return v[0], v[1], v[2]

    @sysid_mix.setter
    def sysid_mix(self, value: tuple[float, float, float]) -> None:
        self.fast.configure(core.G_SYSID_MIX, value)

    def configure(self, p: ParamSource) -> None:
        frame_type = int(p["FRAME_TYPE"])
        if frame_type not in FRAME_TYPES:
            raise ValueError(f"FRAME_TYPE {frame_type} is not one of {', '.join(map(str, FRAME_TYPES))}")
        geometry = FRAME_TYPES[frame_type]
        motors = self.motors if self.motors is not None and self.motors.geometry == geometry else Motors(geometry)
        motors.configure_from(p, p["MOT_OMEGA_MAX"])
        self.attitude.configure(p)
        self.horizontal.configure(p)
        self.vertical.configure(p)
        self.motors = motors
        motors.write_config(self.fast.g)
        hover = float(p["MOT_THST_HOVER"])
        if hover != self._hover_param:                      # a new value replaces what was learned
            self._hover_param = hover
            self.throttle_hover = min(HOVER_MAX, max(HOVER_MIN, hover))
        self.fast.g[core.G_COS_TILT_MIN] = math.cos(self.horizontal.lean_max) * 0.9
        self.fast.g[core.G_HOVER_LEARN] = p["MOT_HOVER_LEARN"]

    def set_periods(self, scheduler: Scheduler) -> None:
        """The control tasks' periods [s] and dividers of the loop rate, from the firmware's scheduler."""
        g = self.fast.g
        g[core.G_DT] = scheduler.dt("rate")
        g[core.G_DT_ATT], g[core.G_ATT_DIV] = scheduler.dt("attitude"), float(scheduler.divider("attitude"))
        g[core.G_DT_XY], g[core.G_XY_DIV] = scheduler.dt("position_xy"), float(scheduler.divider("position_xy"))
        g[core.G_DT_Z], g[core.G_Z_DIV] = scheduler.dt("altitude"), float(scheduler.divider("altitude"))
        g[core.G_LAND_DIV] = float(scheduler.divider("land_detector"))
        g[core.G_SRTL_DIV] = float(scheduler.divider("smart_rtl"))
        g[core.G_MODE_DIV] = float(scheduler.divider("mode"))
        g[core.G_DT_MODE] = scheduler.dt("mode")

    def reset(self) -> None:
        """Forget integrators and filters (on arming)."""
        self.attitude.reset()
        self.horizontal.reset()
        self.vertical.reset(self.est.az if self.est.valid else 0.0)
        self.out = MixerOutput(STOPPED, False, False, 0)

    def stop(self) -> None:
        self.out = MixerOutput(STOPPED, False, False, 0)
        self.throttle = 0.0

    # --- tasks: autopilot/core.py's arithmetic over the flight-core arrays --------------------------------
    def prepare(self, active: bool) -> None:
        """What the control loops take from the mode, into the flight-core configuration: the targets
        (:meth:`publish`) and whether the cascade flies the vehicle (:meth:`set_active`)."""
        self.publish()
        self.set_active(active)

    def publish(self) -> None:
        """The mode's targets, frozen (:attr:`setpoint`) and into the flight-core configuration: the kinds of
        target, the targets, whether the angle boost applies (only ACRO's pilot throttle goes without).  Once a
        loop period, before its control tasks (the firmware's task table runs them last: nothing changes the
        targets between them)."""
        t = self.setpoint = self.targets.publish()
        g = self.fast.g
        g[core.G_XY] = float(t.xy)
        g[core.G_Z] = z = float(t.z)
        pos, vel, accel, rate = t.pos_ned, t.vel_ned, t.accel_ne, t.rate_frd
        g[core.G_POS_T], g[core.G_POS_T + 1], g[core.G_POS_T + 2] = pos
        g[core.G_VEL_FF], g[core.G_VEL_FF + 1], g[core.G_VEL_FF + 2] = vel
        g[core.G_ACCEL_FF], g[core.G_ACCEL_FF + 1] = accel
        g[core.G_ROLL_T] = t.roll
        g[core.G_PITCH_T] = t.pitch
        g[core.G_YAW_T] = t.yaw
        g[core.G_YAW_RATE_FF] = t.yaw_rate
        g[core.G_RATE_FRD], g[core.G_RATE_FRD + 1], g[core.G_RATE_FRD + 2] = rate
        g[core.G_BOOST] = 1.0 if t.boost or z != core.Z_THRUST else 0.0
        g[core.G_THRUST] = t.thrust

    def set_active(self, active: bool) -> None:
        """``active``: the cascade flies the vehicle (else the mixer's output stays what the firmware set)."""
        self.fast.g[core.G_ACTIVE] = 1.0 if active else 0.0

    def position_xy(self, dt: float) -> None:
        """Position -> velocity -> acceleration -> lean angles (:func:`autopilot.core.position_xy`)."""
        fast = self.fast
        fast.position_xy(fast.f, fast.g, dt)

    def altitude(self, dt: float) -> None:
        """Altitude -> climb rate -> acceleration -> throttle, hover learning (:func:`autopilot.core.altitude`)."""
        fast = self.fast
        fast.altitude(fast.f, fast.g, dt)

    def attitude_task(self, dt: float) -> None:
        """Angles -> body-rate targets (:func:`autopilot.core.attitude`)."""
        fast = self.fast
        fast.attitude(fast.f, fast.g, dt)

    def rate(self, dt: float) -> None:
        """Body rates -> the mixer (:func:`autopilot.core.rate`)."""
        fast = self.fast
        fast.rate(fast.f, fast.g, dt)


