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

from autopilot.attitude import AttitudeController, wrap_pi
from autopilot.estimator import Estimator
from autopilot.mixer import FRAME_TYPES, MixerOutput, Motors
from autopilot.position import HorizontalController, VerticalController

STOPPED = (0.0, 0.0, 0.0, 0.0)


class Targets:
    """What the flight mode wants.  Mutable, rewritten by the mode each tick.

    Horizontal (``xy``): ``"pos"`` -- track ``pos_ned[:2]`` with ``vel_ned[:2]``
    and ``accel_ne`` as feed-forward; ``"vel"`` -- fly ``vel_ned[:2]`` plus
    ``accel_ne``; ``"angle"`` -- fly ``roll``/``pitch`` [rad] directly.
    Vertical (``z``): ``"pos"`` -- hold ``pos_ned[2]`` with ``vel_ned[2]`` as
    feed-forward; ``"vel"`` -- climb at ``vel_ned[2]`` (NED, down positive);
    ``"thrust"`` -- the pilot's ``thrust`` (throttle 0..1, tilt-compensated unless ``boost`` is False), no
    altitude control.  ``xy`` ``"rate"``: fly the body rates ``rate_frd`` [rad/s] (ACRO), no angle loop.
    Heading: ``yaw`` [rad] with ``yaw_rate`` [rad/s] as feed-forward.
    """

    __slots__ = ("xy", "z", "pos_ned", "vel_ned", "accel_ne", "roll", "pitch", "yaw", "yaw_rate", "thrust",
                 "rate_frd", "boost")

    def __init__(self) -> None:
        self.xy = "pos"
        self.z = "pos"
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

    def hold(self, pos_ned, yaw: float) -> None:
        """Hold a position and heading, at rest."""
        self.xy = self.z = "pos"
        self.pos_ned = tuple(pos_ned)
        self.vel_ned = (0.0, 0.0, 0.0)
        self.accel_ne = (0.0, 0.0)
        self.yaw = wrap_pi(yaw)
        self.yaw_rate = 0.0
        self.boost = True


THR_MIX_MAX = 0.5            # ArduCopter's ATC_THR_MIX_MAX: attitude over throttle while flying
HOVER_TC_S = 10.0            # AP_MOTORS_THST_HOVER_TC: time constant of the hover-throttle learning
HOVER_MIN, HOVER_MAX = 0.125, 0.6875     # AP_MOTORS_THST_HOVER_MIN / _MAX


class Cascade:
    def __init__(self, est: Estimator) -> None:
        self.est = est
        self.targets = Targets()
        self.attitude = AttitudeController()
        self.horizontal = HorizontalController()
        self.vertical = VerticalController()
        self.throttle = 0.0                     # the throttle sent to the motors (after the angle boost)
        self.throttle_hover = 0.35
        self._hover_param = None
        self.out = MixerOutput(STOPPED, False, False, 0)
        self.motors: Motors | None = None
        self.sysid_mix = (0.0, 0.0, 0.0)        # added to the roll, pitch, yaw commands (SYSTEMID's mixer axes)

    def configure(self, p) -> None:
        geometry = FRAME_TYPES[int(p["FRAME_TYPE"])]
        motors = self.motors if self.motors is not None and self.motors.geometry == geometry else Motors(geometry)
        motors.configure_from(p, p["MOT_OMEGA_MAX"])
        self.attitude.configure(p)
        self.horizontal.configure(p)
        self.vertical.configure(p)
        self.motors = motors
        if p["MOT_THST_HOVER"] != self._hover_param:        # a new value replaces what was learned
            self._hover_param = p["MOT_THST_HOVER"]
            self.throttle_hover = min(HOVER_MAX, max(HOVER_MIN, self._hover_param))
        self.cos_tilt_min = math.cos(self.horizontal.lean_max) * 0.9

    def reset(self) -> None:
        """Forget integrators and filters (on arming)."""
        self.attitude.reset()
        self.horizontal.reset()
        self.vertical.reset(self.est.az if self.est.valid else 0.0)
        self.out = MixerOutput(STOPPED, False, False, 0)

    def stop(self) -> None:
        self.out = MixerOutput(STOPPED, False, False, 0)
        self.throttle = 0.0

    def learn_hover(self, dt: float) -> None:
        """AP_MotorsMulticopter::update_throttle_hover: follow the throttle while hovering steadily."""
        self.throttle_hover = min(HOVER_MAX, max(HOVER_MIN, self.throttle_hover + dt / (dt + HOVER_TC_S)
                                                 * (self.throttle - self.throttle_hover)))

    # --- tasks --------------------------------------------------------------
    def position_xy(self, dt: float) -> None:
        t = self.targets
        h = self.horizontal
        if t.xy == "rate":
            h.vel_target = (self.est.vx, self.est.vy)
            return
        if t.xy == "angle":
            h.roll_target, h.pitch_target = t.roll, t.pitch
            h.vel_target = (self.est.vx, self.est.vy)
            return
        pos = t.pos_ned[:2] if t.xy == "pos" else None
        h.update(self.est, pos, t.vel_ned[:2], dt, t.accel_ne)

    def altitude(self, dt: float) -> None:
        t = self.targets
        if t.z == "thrust":
            self.vertical.reset(self.est.az)
            return
        z = t.pos_ned[2] if t.z == "pos" else None
        self.vertical.update(self.est, z, t.vel_ned[2], dt, self.out.limit_thrust, self.throttle_hover)

    def attitude_task(self, dt: float) -> None:
        h = self.horizontal
        t = self.targets
        if t.xy == "rate":
            self.attitude.set_body_rate_target(t.rate_frd, dt)
            return
        self.attitude.update_angle(self.est, h.roll_target, h.pitch_target, t.yaw, dt, t.yaw_rate)

    def rate(self, dt: float) -> None:
        est = self.est
        out = self.out
        roll, pitch, yaw = self.attitude.update_rate(est, dt, out.limit_rp, out.limit_yaw or out.limit_rp)
        if self.sysid_mix != (0.0, 0.0, 0.0):           # AC_AttitudeControl's actuator_*_sysid
            roll, pitch, yaw = roll + self.sysid_mix[0], pitch + self.sysid_mix[1], yaw + self.sysid_mix[2]
        boost = self.targets.boost or self.targets.z != "thrust"       # only ACRO's pilot throttle goes without
        tilt = max(self.cos_tilt_min, est.cos_roll * est.cos_pitch) if boost else 1.0
        throttle_in = self.targets.thrust if self.targets.z == "thrust" else self.vertical.throttle
        self.throttle = throttle = max(0.0, throttle_in) / tilt      # the angle boost
        avg_max = max(throttle, throttle * (1.0 - THR_MIX_MAX) + self.throttle_hover * THR_MIX_MAX)
        self.out = self.motors.output(roll, pitch, yaw, throttle, avg_max)
