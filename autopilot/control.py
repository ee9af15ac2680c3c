"""The control cascade of the paper's section VI: targets in, U1..U4 and rotor speeds out.

:class:`Targets` is what the flight mode asks for each tick; :class:`Cascade`
owns the controllers and runs the four control tasks of the firmware's task
table (``position_xy``, ``altitude``, ``attitude``, ``rate``).
"""

from __future__ import annotations

import math

from autopilot.attitude import AttitudeController, wrap_pi
from autopilot.estimator import GRAVITY, Estimator
from autopilot.mixer import FRAME_TYPES, Mixer, MixerOutput
from autopilot.position import HorizontalController, VerticalController

STOPPED = (0.0, 0.0, 0.0, 0.0)


class Targets:
    """What the flight mode wants.  Mutable, rewritten by the mode each tick.

    Horizontal (``xy``): ``"pos"`` -- track ``pos_ned[:2]`` with ``vel_ned[:2]``
    and ``accel_ne`` as feed-forward; ``"vel"`` -- fly ``vel_ned[:2]`` plus
    ``accel_ne``; ``"angle"`` -- fly ``roll``/``pitch`` [rad] directly.
    Vertical (``z``): ``"pos"`` -- hold ``pos_ned[2]`` with ``vel_ned[2]`` as
    feed-forward; ``"vel"`` -- climb at ``vel_ned[2]`` (NED, down positive);
    ``"thrust"`` -- the pilot's ``thrust`` [N] (tilt-compensated), no altitude control.
    Heading: ``yaw`` [rad] with ``yaw_rate`` [rad/s] as feed-forward.
    """

    __slots__ = ("xy", "z", "pos_ned", "vel_ned", "accel_ne", "roll", "pitch", "yaw", "yaw_rate", "thrust")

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

    def hold(self, pos_ned, yaw: float) -> None:
        """Hold a position and heading, at rest."""
        self.xy = self.z = "pos"
        self.pos_ned = tuple(pos_ned)
        self.vel_ned = (0.0, 0.0, 0.0)
        self.accel_ne = (0.0, 0.0)
        self.yaw = wrap_pi(yaw)
        self.yaw_rate = 0.0


class Cascade:
    def __init__(self, est: Estimator) -> None:
        self.est = est
        self.targets = Targets()
        self.attitude = AttitudeController()
        self.horizontal = HorizontalController()
        self.vertical = VerticalController()
        self.u = (0.0, 0.0, 0.0, 0.0)           # U1 [N], U2 [N], U3 [N], U4 [N m]
        self.out = MixerOutput(STOPPED, False, False, 0)
        self._mixer_key = None
        self.mixer: Mixer | None = None

    def configure(self, p) -> None:
        self.attitude.configure(p)
        self.horizontal.configure(p)
        self.vertical.configure(p)
        self.mass = p["MDL_MASS"]
        self.inertia = (p["MDL_IXX"], p["MDL_IYY"], p["MDL_IZZ"])
        self.arm_length = p["MDL_ARM_LEN"]
        self.cos_tilt_min = math.cos(self.horizontal.lean_max) * 0.9
        key = (FRAME_TYPES[int(p["FRAME_TYPE"])], p["MDL_KF"], p["MDL_KM"], p["MOT_OMEGA_MIN"], p["MOT_OMEGA_MAX"])
        if self._mixer_key != key:
            self.mixer = Mixer(*key)
            self._mixer_key = key

    @property
    def hover_thrust(self) -> float:
        return self.mass * GRAVITY

    def reset(self) -> None:
        """Forget integrators and filters (on arming)."""
        self.attitude.reset()
        self.horizontal.reset()
        self.vertical.reset(self.est.az if self.est.valid else 0.0)
        self.out = MixerOutput(STOPPED, False, False, 0)

    def stop(self) -> None:
        self.out = MixerOutput(STOPPED, False, False, 0)
        self.u = (0.0, 0.0, 0.0, 0.0)

    # --- tasks --------------------------------------------------------------
    def position_xy(self, dt: float) -> None:
        t = self.targets
        h = self.horizontal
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
        self.vertical.update(self.est, z, t.vel_ned[2], dt, self.out.limit_thrust)

    def attitude_task(self, dt: float) -> None:
        h = self.horizontal
        t = self.targets
        self.attitude.update_angle(self.est, h.roll_target, h.pitch_target, t.yaw, dt, t.yaw_rate)

    def rate(self, dt: float) -> None:
        est = self.est
        out = self.out
        ap, aq, ar = self.attitude.update_rate(est, dt, out.limit_rp, out.limit_yaw or out.limit_rp)
        ixx, iyy, izz = self.inertia
        tilt = max(self.cos_tilt_min, est.cos_roll * est.cos_pitch)
        if self.targets.z == "thrust":
            u1 = max(0.0, self.targets.thrust / tilt)
        else:
            u1 = max(0.0, self.mass * (GRAVITY - self.vertical.accel_cmd) / tilt)
        arm = self.arm_length
        self.u = (u1, ixx * ap / arm, iyy * aq / arm, izz * ar)
        self.out = self.mixer.mix(*self.u)
