"""The base of every flight mode (ArduCopter's mode.h / mode.cpp): the capability hooks, and the helpers
several modes share (stopping, facing a point, straight-line paths and landing descents in the flight core).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from enum import Enum
from typing import NamedTuple, Protocol

from autopilot import core
from autopilot.attitude import wrap_pi
from autopilot.control import XY, Z
from autopilot.follow import FollowTarget, FollowVehicle
from autopilot.geo import Location
from autopilot.hal import Vec3
from autopilot.modes.numbers import ModeNumber
from autopilot.navigation import CirclePath, CoreProgram, Descent, NavSpeeds, StraightLinePath, descent_speeds
from autopilot.smartrtl import Breadcrumbs

NEVER_US = 1 << 62           # a time that never comes [us]
# MAV_LANDED_STATE
LANDED_UNDEFINED, LANDED_ON_GROUND, LANDED_IN_AIR, LANDED_TAKEOFF, LANDED_LANDING = 0, 1, 2, 3, 4


class YawProgram(NamedTuple):
    """A mode's heading at its turns (:func:`autopilot.core.auto_yaw`'s arguments): the kind (``core.YAW_*``),
    the fixed heading [rad], the rate [rad/s] (a fixed heading's turn rate, or YAW_RATE's), the region of
    interest NE [m]."""

    kind: float
    goal: float = 0.0
    rate: float = 0.0
    roi_ne: tuple[float, float] = (0.0, 0.0)


KEEP_HEADING = YawProgram(core.YAW_KEEP)


class ModeWake(NamedTuple):
    """A mode's answer to the wake table (:meth:`Mode.wake`): ``at_us`` -- the time [us] from which its run
    has work the flight core cannot do (0: its next turn; :data:`NEVER_US`: none until a task or a message
    changes something, or ``path`` ends); ``path`` -- a straight-line path (:class:`StraightLinePath`) whose
    advance is all the run does until its end, where the core's run stops, a landing descent
    (:class:`Descent`, until touchdown), or GUIDED's moving target (:class:`TargetTrack`); ``yaw`` -- what the run does to the heading at its turns, which
    the core does too."""

    at_us: int = NEVER_US
    path: CoreProgram | None = None
    yaw: YawProgram = KEEP_HEADING


RUN_NOW = ModeWake(0)        # the run has work at its next turn
IDLE = ModeWake()            # the run writes what is there, until something changes


class Mode:
    number: ModeNumber            # each mode's own (ArduCopter's mode_number())
    name = "?"                    # the number's name, set from it (ArduCopter's name())
    # --- capability hooks (ArduCopter's Mode virtuals); the firmware and the link layer ask these, never the type
    allows_arming = False       # ArduCopter's allows_arming(): the vehicle may be armed in this mode
    is_autopilot = False        # ArduCopter's is_autopilot(): MAV_MODE_FLAG_GUIDED_ENABLED in the heartbeat
    requires_position = True    # ArduCopter's requires_GPS(): refused until the EKF has a position
    allows_flip = False         # ArduCopter's allows_flip(): FLIP can be entered from this mode
    allows_autotune = False     # ArduCopter's allows_autotune(): AUTOTUNE can be entered from this mode
    crash_check_enabled = True  # ArduCopter's crash_check_enabled(): the crash check runs in this mode
    has_manual_throttle = False  # ArduCopter's has_manual_throttle(): the pilot's stick is the throttle
    auto_disarm = True           # armed on the ground, disarm after DISARM_DELAY (THROW: never)
    init_failure_is_final = False  # a refusal of enter() is the whole text (no "init failed" after it)
    accepts_position_targets = False  # SET_POSITION_TARGET_* and DO_REPOSITION fly it (GUIDED)
    accepts_attitude_targets = False  # SET_ATTITUDE_TARGET flies it (GUIDED, GUIDED_NOGPS)
    accepts_yaw_targets = False       # CONDITION_YAW and DO_SET_ROI steer its heading (AutoYaw's modes)
    pilot_climb = False         # the climb rate is limited by PILOT_SPEED_UP/DN (the stick modes), else WPNAV's
    #: the path the mode flies now (a straight line or a circle), if any: its end is the mode's waypoint
    path: StraightLinePath | CirclePath | None = None

    def __init_subclass__(cls, **kwargs: object) -> None:
        super().__init_subclass__(**kwargs)
        if "number" in cls.__dict__:
            cls.name = cls.number.name

    def enter(self, fw: ModeVehicle) -> str | None:
        """Prepare the mode; return None on success, else what the mode says of it ("" for nothing; the firmware
        then says "Mode change to NAME failed: init failed", as Copter::set_mode)."""
        return None

    def arming_allowed(self, fw: ModeVehicle) -> bool:
        return self.allows_arming

    def throttle_check(self, fw: ModeVehicle) -> str | None:
        """Why arming is refused for the throttle in this mode (None: it is not)."""
        return None

    def set_yaw(self, fw: ModeVehicle, yaw: float, rate: float = 0.0) -> None:
        """CONDITION_YAW (modes with :attr:`accepts_yaw_targets`; the others ignore it, as ArduCopter)."""

    def set_roi(self, fw: ModeVehicle, roi_ne: tuple[float, float] | None) -> None:
        """DO_SET_ROI_LOCATION / _NONE (modes with :attr:`accepts_yaw_targets`)."""

    @property
    def line(self) -> StraightLinePath:
        """The straight-line path being flown, in a stage that flies one (an error in any other)."""
        path = self.path
        assert isinstance(path, StraightLinePath), f"{self.name}: no straight-line path now"
        return path

    def path_end(self) -> tuple[float, float, float] | None:
        """Where the straight-line path being flown ends (None: no such path; a circle has no end)."""
        path = self.path
        return path.end if isinstance(path, StraightLinePath) else None

    def exit(self, fw: ModeVehicle) -> None:
        pass

    def disarmed(self, fw: ModeVehicle, in_mode: bool) -> None:
        """The vehicle disarmed (``in_mode``: in this mode): what the mode keeps across flights (AUTOTUNE's
        tune) is saved or forgotten."""

    def motors_stopped(self, fw: ModeVehicle) -> bool:
        """True while the mode keeps the armed motors stopped (THROW waiting for its throw)."""
        return False

    def wp_ned(self, fw: ModeVehicle) -> tuple[float, float, float] | None:
        """Where the mode is going, if it says so itself (ArduCopter's get_wp); None: see the path."""
        return None

    #: run() does nothing while the vehicle is disarmed on the ground (it returns before touching anything)
    idle_when_landed = False

    def wake(self, fw: ModeVehicle) -> ModeWake:
        """The mode's entry in the firmware's wake table: from when its :meth:`run` has work again that the
        flight core cannot do for it, and what the core does for it until then -- fly a path or a descent
        (:class:`ModeWake`), turn the heading.  A wrong answer changes a flight (``tests/test_wake.py`` flies
        the same flights running the mode at every turn and by this).  By default: nothing until a task or
        a message changes something, while disarmed on the ground in a mode that does nothing there
        (:attr:`idle_when_landed`); else run() now."""
        return IDLE if self.landed_idle(fw) else RUN_NOW

    def landed_idle(self, fw: ModeVehicle) -> bool:
        """Disarmed on the ground in a mode whose run does nothing there (:attr:`idle_when_landed`)."""
        return self.idle_when_landed and fw.land_complete and not fw.armed

    def run(self, fw: ModeVehicle, dt: float) -> None:
        raise NotImplementedError

    def pause(self, fw: ModeVehicle) -> bool:
        """DO_PAUSE_CONTINUE 0 (ArduCopter's Mode::pause): True if the mode stopped to hold."""
        return False

    def resume(self, fw: ModeVehicle) -> bool:
        """DO_PAUSE_CONTINUE 1: True if a paused movement goes on."""
        return False

    def landed_state(self, fw: ModeVehicle) -> int:
        if not fw.armed or fw.land_complete:
            return LANDED_ON_GROUND
        return LANDED_IN_AIR


def speed_towards(fw: ModeVehicle, start: Vec3, end: Vec3) -> float:
    """The vehicle's speed along the line from ``start`` to ``end`` (0 if moving away) [m/s]."""
    d = [e - s for s, e in zip(start, end)]
    n = math.sqrt(sum(v * v for v in d))
    if n < 1e-6:
        return 0.0
    return max(0.0, (fw.est.vx * d[0] + fw.est.vy * d[1] + fw.est.vz * d[2]) / n)


def face(fw: ModeVehicle, start: Vec3, end: Vec3, current_yaw: float) -> float:
    """Heading from ``start`` to ``end`` if the move is long enough to have one, else ``current_yaw``."""
    dn, de = end[0] - start[0], end[1] - start[1]
    if math.hypot(dn, de) < 2.0:
        return current_yaw
    return math.atan2(de, dn)


class Stopper:
    """Brings the vehicle to rest at a fixed deceleration, then holds where it stopped."""

    def __init__(self, fw: ModeVehicle, decel: float):
        self.decel = decel
        self.vel = [fw.est.vx, fw.est.vy, fw.est.vz]
        self.stopped = False
        self.yaw = fw.est.yaw

    def run(self, fw: ModeVehicle, dt: float) -> None:
        t = fw.targets
        if not self.stopped:
            speed = math.sqrt(sum(v * v for v in self.vel))
            new_speed = max(0.0, speed - self.decel * dt)
            scale = new_speed / speed if speed > 1e-6 else 0.0
            self.vel = [v * scale for v in self.vel]
            if new_speed == 0.0:
                self.stopped = True
                t.hold((fw.est.x, fw.est.y, fw.est.z), self.yaw)
                return
            t.xy, t.z = XY.VEL, Z.VEL
            t.vel_ned = (self.vel[0], self.vel[1], self.vel[2])
            t.accel_ne = (0.0, 0.0)
            t.yaw, t.yaw_rate = self.yaw, 0.0


def path_at_end(fw: ModeVehicle, path: StraightLinePath | None) -> bool:
    """``path`` is at its end as advance() leaves it there (advancing it gives its end again) and the
    position targets are what it gives."""
    if path is None or not (path.arrived() and path.s == path.length and path.v == path.end_speed
                            and path.a == 0.0 and path.accel == (0.0, 0.0, 0.0)):
        return False                      # (not yet the state advance() leaves at the end)
    t, u, v = fw.targets, path.unit, path.v
    return (t.xy is XY.POS and t.z is Z.POS and t.pos_ned == path.end and t.accel_ne == (0.0, 0.0)
            and t.vel_ned == (u[0] * v, u[1] * v, u[2] * v))


def path_in_core(fw: ModeVehicle, path: StraightLinePath | None) -> StraightLinePath | None:
    """``path``, when the flight core may fly it for a mode (a :class:`ModeWake`'s): flying, position targets
    from it, not yet at its end; else None."""
    t = fw.targets
    if path is None or fw.land_complete or t.xy is not XY.POS or t.z is not Z.POS or path.near_end():
        return None
    return path


def fly_in_core(path: CoreProgram | None, yaw: YawProgram = KEEP_HEADING) -> ModeWake:
    """The wake of a mode whose run only advances ``path`` (and turns the heading by ``yaw``): the flight core
    flies it until its end; without a path, the run now."""
    return RUN_NOW if path is None else ModeWake(NEVER_US, path, yaw)


class AutoYaw(Enum):
    """How an autonomous mode steers its heading (ArduCopter's AutoYaw::Mode)."""
    HOLD = "hold"          # the heading held (AutoYaw::Mode::HOLD)
    FIXED = "fixed"        # a fixed heading, turned to at a rate (FIXED: CONDITION_YAW)
    RATE = "rate"          # a yaw rate (RATE)
    FACE = "face"          # face the direction of travel (LOOK_AT_NEXT_WP)
    ROI = "roi"            # face a region of interest (ROI: DO_SET_ROI)


class YawControl:
    """Heading for the autonomous modes: hold, a fixed target (at a rate), a rate, or face the travel."""

    accepts_yaw_targets = True
    yaw_mode = AutoYaw.HOLD
    yaw_target = 0.0
    yaw_rate = 0.0
    roi_ne = (0.0, 0.0)        # the region of interest to face [m], local NE from the origin

    def set_yaw(self, fw: ModeVehicle, yaw: float, rate: float = 0.0) -> None:
        """CONDITION_YAW: turn to ``yaw`` [rad] (at ``rate`` [rad/s] if > 0)."""
        self.yaw_mode, self.yaw_target, self.yaw_rate = AutoYaw.FIXED, wrap_pi(yaw), abs(rate)

    def set_roi(self, fw: ModeVehicle, roi_ne: tuple[float, float] | None) -> None:
        """DO_SET_ROI_LOCATION: keep facing ``roi_ne`` (None: DO_SET_ROI_NONE, hold the heading)."""
        if roi_ne is None:
            if self.yaw_mode is AutoYaw.ROI:
                self.yaw_mode, self.yaw_target = AutoYaw.HOLD, fw.targets.yaw
            return
        self.yaw_mode, self.roi_ne, self.yaw_rate = AutoYaw.ROI, (roi_ne[0], roi_ne[1]), 0.0

    def _set_yaw(self, fw: ModeVehicle, yaw: float | None, yaw_rate: float | None, start: Vec3 | None,
                 end: Vec3 | None) -> None:
        if yaw is None and yaw_rate is None and self.yaw_mode is AutoYaw.ROI:
            return                                      # as ArduCopter: a region of interest outlasts new targets
        if yaw is not None:
            self.yaw_mode, self.yaw_target, self.yaw_rate = AutoYaw.FIXED, wrap_pi(yaw), 0.0
        elif yaw_rate is not None:
            self.yaw_mode, self.yaw_target, self.yaw_rate = AutoYaw.RATE, fw.est.yaw, yaw_rate
        elif start is not None and end is not None and fw.params["WP_YAW_BEHAVIOR"] in (1, 2):
            self.yaw_mode, self.yaw_target = AutoYaw.FIXED, face(fw, start, end, fw.targets.yaw)
            self.yaw_rate = 0.0
        elif fw.params["WP_YAW_BEHAVIOR"] == 3 and start is not None:
            self.yaw_mode = AutoYaw.FACE
        elif self.yaw_mode in (AutoYaw.RATE, AutoYaw.FACE):
            self.yaw_mode, self.yaw_target = AutoYaw.HOLD, fw.est.yaw

    def yaw_program(self, fw: ModeVehicle) -> YawProgram:
        """The heading the mode's run gives at its turns (:meth:`_run_yaw`), for the flight core."""
        mode = self.yaw_mode
        if mode is AutoYaw.FIXED:
            return YawProgram(core.YAW_FIXED, self.yaw_target, self.yaw_rate)
        if mode is AutoYaw.RATE:
            return YawProgram(core.YAW_RATE, 0.0, self.yaw_rate)
        if mode is AutoYaw.FACE:
            return YawProgram(core.YAW_FACE)
        if mode is AutoYaw.ROI:
            return YawProgram(core.YAW_ROI, roi_ne=self.roi_ne)
        return KEEP_HEADING

    def _run_yaw(self, fw: ModeVehicle, dt: float) -> None:
        """The heading targets at the mode's turn (:func:`autopilot.core.auto_yaw`, which the flight core runs
        too)."""
        kind, goal, rate, roi = self.yaw_program(fw)
        if kind == core.YAW_KEEP:
            return
        t = fw.targets
        t.yaw, t.yaw_rate = core.auto_yaw(kind, goal, rate, roi[0], roi[1], fw.est.x, fw.est.y, t.vel_ned[0],
                                          t.vel_ned[1], t.yaw, t.yaw_rate, dt)


def descend(fw: ModeVehicle, hold_xy: tuple[float, float], dt: float) -> None:
    """Descend over ``hold_xy`` at LAND_SPEED_HIGH / WPNAV_SPEED_DN, then LAND_SPEED below LAND_ALT_LOW."""
    t = fw.targets
    high, low_alt, slow = descent_speeds(fw.params)
    t.xy, t.z = XY.POS, Z.VEL
    t.pos_ned = (hold_xy[0], hold_xy[1], fw.est.z)
    t.vel_ned = (0.0, 0.0, core.descent_speed(fw.home_ned[2] - fw.est.z, high, low_alt, slow))
    t.accel_ne = (0.0, 0.0)


def descent_in_core(fw: ModeVehicle, hold_xy: tuple[float, float]) -> Descent | None:
    """A :class:`Descent` over ``hold_xy`` when the flight core may fly it for a mode (a :class:`ModeWake`'s):
    flying, descending there already (the mode's run wrote its targets); else None."""
    t = fw.targets
    if (fw.land_complete or t.xy is not XY.POS or t.z is not Z.VEL or t.accel_ne != (0.0, 0.0)
            or t.pos_ned[0] != hold_xy[0] or t.pos_ned[1] != hold_xy[1] or t.vel_ned[0] != 0.0
            or t.vel_ned[1] != 0.0):
        return None
    return Descent((hold_xy[0], hold_xy[1]))


class ModeVehicle(FollowVehicle, Protocol):
    """The vehicle as a flight mode sees it: AP_Follow's view (the logger's too), what else a mode reads,
    the targets it writes (``targets``, and ``land_complete`` when it takes off or lands) and the commands
    it may give.  The firmware satisfies it (mypy checks so in ``autopilot.firmware.as_vehicle``)."""

    land_complete: bool                           # landed (the land detector's, or a mode's takeoff/touchdown)

    @property
    def flying(self) -> bool: ...
    @property
    def ekf_ready(self) -> bool: ...
    @property
    def position_ok(self) -> bool: ...
    @property
    def mode(self) -> Mode: ...
    @property
    def breadcrumbs(self) -> Breadcrumbs: ...
    @property
    def follow(self) -> FollowTarget: ...
    @property
    def home(self) -> Location: ...

    def nav_speeds(self) -> NavSpeeds: ...
    def reset_nav_speeds(self) -> None: ...
    def set_nav_speed(self, kind: str, speed: float) -> None: ...
    def rtl_destination(self) -> tuple[tuple[float, float], float, str]: ...
    def fence_refuses(self, pos_ned: tuple[float, float, float]) -> str | None: ...
    def disarm(self, reason: str = "", force: bool = True) -> tuple[bool, str | None]: ...
    def set_params_durably(self, values: dict[str, float], done: Callable[[str | None], None]) -> None: ...
    def set_mode(self, number: int, reason: int = 0) -> tuple[bool, str | None]: ...
    def set_home(self, location: Location) -> None: ...
    def set_servo(self, channel: int, pwm: int) -> str | None: ...
    def set_relay(self, instance: int, on: bool) -> str | None: ...
    def repeat_servo(self, channel: int, pwm: int, cycles: int, cycle_time_s: float) -> str | None: ...
    def repeat_relay(self, instance: int, cycles: int, cycle_time_s: float) -> str | None: ...
    def mission_item_reached(self, seq: int) -> None: ...
