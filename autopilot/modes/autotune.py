"""AUTOTUNE (15): twitch tests that tune the rate and angle gains in flight, as ArduCopter's AC_AutoTune_Multi
(AC_AutoTune.cpp, AC_AutoTune_Multi.cpp, mode_autotune.cpp of ArduPilot master).

Entered from STABILIZE, ALT_HOLD, LOITER or POSHOLD (Mode::allows_autotune), armed and flying, with the
throttle off its minimum ("Mode change to AUTOTUNE failed: init failed" otherwise); from LOITER or POSHOLD the
vehicle leans back towards where the tune started (up to 10 deg at 20 m off, get_poshold_attitude).  The
throttle stick is a climb rate as in ALT_HOLD.  Each axis of AUTOTUNE_AXES (1 roll, 2 pitch, 4 yaw, 8 yaw D) is
tuned in turn through Rate D Up, Rate D Down, Rate P Up, Angle P Down, Angle P Up: the vehicle levels (2.5 deg,
5 deg/s, for 250 ms), twitches -- a body-rate step of up to 180 deg/s (90 on yaw) or an angle step of a third
to a half of ANGLE_MAX -- and the peak and bounce-back of the response move the gains by 5-10 % until four
results agree (AUTOTUNE_SUCCESS_COUNT).  AUTOTUNE_AGGR is the bounce-back allowed, AUTOTUNE_MIN_D the lowest
rate D, AUTOTUNE_GMBK the margin taken off the gains found.

The sticks pause it ("AutoTune: pilot overrides active", the original gains fly); released for 500 ms the
test starts again.  Leaving the mode restores the original gains ("AutoTune: Stopped"); entered again the tune
goes on where it was.  After "AutoTune: Success" the original gains fly; entering the mode again flies the
tuned ones ("AutoTune: Pilot Testing gains for ...").  Disarming in AUTOTUNE saves the tuned gains of the
completed axes ("AutoTune: Saved gains for ..."); disarming in another mode forgets the tune.

Departures (README's compatibility table): the yaw rate PID here has no error filter (ATC_RAT_YAW_FLTE), which
ArduCopter's Yaw(E) Rate D steps tune; on Yaw(E) those two steps are skipped (Yaw(D), bit 8, tunes the yaw
rate D as ArduCopter).  The test runs in the 100 Hz mode task (ArduCopter's at the main loop rate), and acts
on a test's end in the period it ends (ArduCopter's at its next loop).  The RC function that switches between
tuned and original gains in flight (AUTOTUNE_TEST_GAINS) is not emulated.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from enum import Enum, IntEnum

from autopilot import core
from autopilot.attitude import wrap_pi
from autopilot.control import XY
from autopilot.core import lowpass_alpha
from autopilot.logger import (
    EV_AUTOTUNE_FAILED,
    EV_AUTOTUNE_INITIALISED,
    EV_AUTOTUNE_OFF,
    EV_AUTOTUNE_PILOT_TESTING,
    EV_AUTOTUNE_REACHED_LIMIT,
    EV_AUTOTUNE_RESTART,
    EV_AUTOTUNE_SAVEDGAINS,
    EV_AUTOTUNE_SUCCESS,
)
from autopilot.modes.base import ModeVehicle
from autopilot.modes.numbers import ModeNumber
from autopilot.modes.stick import StickMode, pilot_climb_rate, pilot_lean, pilot_yaw_rate, turn
from autopilot.severity import SEV_CRITICAL, SEV_INFO, SEV_NOTICE

# AC_AutoTune.cpp
PILOT_OVERRIDE_TIMEOUT_MS = 500
LEVEL_ANGLE_CD, LEVEL_RATE_RP_CDS, LEVEL_RATE_Y_CDS = 250.0, 500.0, 750.0
REQUIRED_LEVEL_TIME_MS, LEVEL_TIMEOUT_MS = 250, 2000
ANNOUNCE_INTERVAL_MS = 2000
SUCCESS_COUNT = 4
# AC_AutoTune_Multi.cpp
TESTING_STEP_TIMEOUT_MS = 2000
RD_STEP = RP_STEP = SP_STEP = 0.05               # the gains' relative steps
PI_RATIO_FOR_TESTING, PI_RATIO_FINAL, YAW_PI_RATIO_FINAL = 0.1, 1.0, 0.1
RD_MAX, RP_MIN, RP_MAX, SP_MAX, SP_MIN = 0.2, 0.01, 2.0, 40.0, 0.5
RP_ACCEL_MIN, Y_ACCEL_MIN = 4000.0, 1000.0       # [cdeg/s^2]
Y_FILT_FREQ = 10.0                               # [Hz] the yaw twitch's rate filter
D_UP_DOWN_MARGIN = 0.2
ACCEL_RP_BACKOFF = ACCEL_Y_BACKOFF = 1.0
TARGET_RATE_RLLPIT_CDS, TARGET_MIN_RATE_RLLPIT_CDS = 18000.0, 4500.0
TARGET_RATE_YAW_CDS, TARGET_MIN_RATE_YAW_CDS = 9000.0, 1500.0
# the twitch's angles, of ANGLE_MAX: the angle step's size (and the rate step's end), the tilt that aborts,
# the reverse response that aborts
TARGET_ANGLE_MAX_RP_SCALE, TARGET_ANGLE_MAX_Y_SCALE = 1.0 / 2.0, 1.0
TARGET_ANGLE_MIN_RP_SCALE, TARGET_ANGLE_MIN_Y_SCALE = 1.0 / 3.0, 1.0 / 6.0
ANGLE_ABORT_RP_SCALE, ANGLE_NEG_RP_SCALE = 2.5 / 3.0, 1.0 / 5.0
RATE_CONTROLLER_OUT_MAX = 1.0                    # AC_ATTITUDE_RATE_RP_CONTROLLER_OUT_MAX (and yaw's)
POSHOLD_ANGLE_MAX, POSHOLD_DIST_LIMIT_M, POSHOLD_YAW_DIST_M, POSHOLD_DEADBAND_M = math.radians(10.0), 20.0, 5.0, 0.1

_CD = 100.0 * 180.0 / math.pi                    # rad -> cdeg


class Axis(IntEnum):
    """AC_AutoTune::AxisType, with its AUTOTUNE_AXES bit."""
    ROLL = 0
    PITCH = 1
    YAW = 2          # Yaw(E): ArduCopter's D steps tune the yaw error filter
    YAW_D = 3        # Yaw(D): the yaw rate D

    @property
    def bit(self) -> int:
        return 1 << int(self)

    @property
    def body(self) -> int:
        """The body axis (0 roll, 1 pitch, 2 yaw)."""
        return min(int(self), 2)


AXIS_NAME = ("Roll", "Pitch", "Yaw(E)", "Yaw(D)")      # get_axis_name, report_final_gains


class Tune(Enum):
    """AC_AutoTune::TuneType (get_tune_type_name), with its number in the ATUN record."""
    RD_UP = ("Rate D Up", 0)
    RD_DOWN = ("Rate D Down", 1)
    RP_UP = ("Rate P Up", 2)
    SP_DOWN = ("Angle P Down", 4)
    SP_UP = ("Angle P Up", 5)
    COMPLETE = ("Tune Complete", 8)

    @property
    def text(self) -> str:
        return self.value[0]

    @property
    def angle_test(self) -> bool:
        return self in (Tune.SP_DOWN, Tune.SP_UP)


SEQUENCE = (Tune.RD_UP, Tune.RD_DOWN, Tune.RP_UP, Tune.SP_DOWN, Tune.SP_UP, Tune.COMPLETE)   # set_tune_sequence
#: Yaw(E): its D steps tune the yaw error filter, which the yaw PID here does not have (the module's departures)
YAW_E_SEQUENCE = (Tune.RP_UP, Tune.SP_DOWN, Tune.SP_UP, Tune.COMPLETE)


class Step(Enum):
    """AC_AutoTune::Step."""
    WAITING_FOR_LEVEL = 0
    EXECUTING_TEST = 1
    UPDATE_GAINS = 2
    ABORT = 3


class State(Enum):
    """AC_AutoTune::TuneMode."""
    UNINITIALISED = 0
    TUNING = 1
    FINISHED = 2
    FAILED = 3
    VALIDATING = 4


class Gains(Enum):
    """AC_AutoTune::GainType."""
    ORIGINAL = 0
    INTRA_TEST = 1
    TEST = 2
    TUNED = 3


@dataclass
class AxisGains:
    """One body axis's gains as AC_AutoTune keeps them: rate P, I, D, FF, angle P, acceleration limit
    [cdeg/s^2]."""
    rp: float
    ri: float
    rd: float
    rff: float
    sp: float
    accel: float


_PREFIX = ("ATC_RAT_RLL_", "ATC_RAT_PIT_", "ATC_RAT_YAW_")
_ANGLE_P = ("ATC_ANG_RLL_P", "ATC_ANG_PIT_P", "ATC_ANG_YAW_P")
_ACCEL = ("ATC_ACCEL_R_MAX", "ATC_ACCEL_P_MAX", "ATC_ACCEL_Y_MAX")
_FIELDS = ("rp", "ri", "rd", "rff", "sp", "accel")


def gain_names(body: int) -> dict[str, str]:
    """The parameter of each :class:`AxisGains` field of a body axis (0 roll, 1 pitch, 2 yaw)."""
    p = _PREFIX[body]
    return dict(zip(_FIELDS, (p + "P", p + "I", p + "D", p + "FF", _ANGLE_P[body], _ACCEL[body])))


def max_rate_step(kp: float, kd: float, d_cutoff_hz: float, hover: float, dt: float) -> float:
    """AC_AttitudeControl_Multi::max_rate_step_bf_roll/_pitch/_yaw: the body-rate step [rad/s] the rate loop
    answers with its whole output (twice the hover throttle), for its P and filtered D; ``dt`` the rate
    loop's period [s]."""
    alpha = min(1.0, lowpass_alpha(d_cutoff_hz, dt))
    rem = 1.0 - alpha
    hover = max(0.1, min(0.5, hover))
    den = rem * rem * rem * alpha * kd / dt + kp
    return 2.0 * hover * RATE_CONTROLLER_OUT_MAX / den if den > 0.0 else math.inf   # (P and D 0: C++'s inf)


class AutoTune(StickMode):
    number = ModeNumber.AUTOTUNE
    requires_position = False     # ModeAutoTune::requires_GPS
    idle_when_landed = False      # its clocks run every run

    def __init__(self) -> None:
        self.state = State.UNINITIALISED
        self.axes_completed = 0
        self.loaded: Gains | None = None
        self.orig: list[AxisGains] = []       # per body axis
        self.tuned: list[AxisGains] = []
        self.twitching = False

    # --- entry, exit, disarm (AutoTune::init, AC_AutoTune::init_internals / stop / disarmed) ----------------
    def enter(self, fw: ModeVehicle) -> str | None:
        if not fw.mode.allows_autotune or not fw.rc.throttle_raised(fw.params):
            return ""
        if not fw.armed or fw.land_complete:
            return ""
        super().enter(fw)
        self.use_poshold = fw.mode.number in (ModeNumber.LOITER, ModeNumber.POSHOLD)
        now = fw.time_us // 1000
        self.pilot_override = False
        self.override_time = self.last_override_warning = 0
        self.announce_time = now - ANNOUNCE_INTERVAL_MS
        self.desired_roll = self.desired_pitch = 0.0
        if self.state in (State.FAILED, State.UNINITIALISED):
            self._backup_gains_and_initialise(fw, now)
            self.state = State.TUNING
            fw.statustext(SEV_INFO, "AutoTune: Started")
        elif self.state is State.TUNING:
            self._restart_step(now)
            fw.logger.event(fw, EV_AUTOTUNE_RESTART)
            fw.statustext(SEV_INFO, "AutoTune: Started")
        else:
            self.state = State.VALIDATING
            fw.statustext(SEV_NOTICE, "AutoTune: Pilot Testing gains for " + self._axes_text())
            fw.logger.event(fw, EV_AUTOTUNE_PILOT_TESTING)
        self.have_position = False
        return None

    def exit(self, fw: ModeVehicle) -> None:
        self._twitch_off(fw)
        self._load(fw, Gains.ORIGINAL)
        fw.statustext(SEV_INFO, "AutoTune: Stopped")
        fw.logger.event(fw, EV_AUTOTUNE_OFF)

    def disarmed(self, fw: ModeVehicle, in_mode: bool) -> None:
        """AC_AutoTune::disarmed: in AUTOTUNE the completed axes' tuned gains are saved; in another mode the
        tune is forgotten (reset)."""
        if in_mode:
            self._save_tuning_gains(fw)
        self.state, self.axes_completed = State.UNINITIALISED, 0

    def _axes_text(self) -> str:
        done = self.axes_completed
        return "".join(text for axis, text in zip(Axis, ("Roll ", "Pitch ", "Yaw(E)", "Yaw(D)")) if done & axis.bit)

    def _save_tuning_gains(self, fw: ModeVehicle) -> None:
        """AC_AutoTune_Multi::save_tuning_gains: the completed axes' tuned gains to the eeprom (then they are
        the originals of a next tune)."""
        if self.axes_completed == 0:
            return
        values: dict[str, float] = {}
        for body in range(3):
            gains = self._tuned_gains(fw, body)
            if gains is not None:
                values.update(self._values(fw, body, gains))
                self.orig[body] = gains
        fw.set_params_durably(values, lambda error: None)
        fw.statustext(SEV_NOTICE, "AutoTune: Saved gains for " + self._axes_text())
        fw.logger.event(fw, EV_AUTOTUNE_SAVEDGAINS)

    # --- gains ------------------------------------------------------------------------------------------
    @staticmethod
    def _enabled(fw: ModeVehicle, axis: Axis) -> bool:
        return bool(int(fw.params["AUTOTUNE_AXES"]) & axis.bit)

    def _body_enabled(self, fw: ModeVehicle, body: int) -> bool:
        if body == 2:
            return self._enabled(fw, Axis.YAW) or self._enabled(fw, Axis.YAW_D)
        return self._enabled(fw, Axis(body))

    def _backup_gains_and_initialise(self, fw: ModeVehicle, now: int) -> None:
        p = fw.params
        self.orig = [AxisGains(**{f: float(p[n]) for f, n in gain_names(body).items()}) for body in range(3)]
        self.tuned = [replace(g) for g in self.orig]
        self.aggr = max(0.05, min(0.2, float(p["AUTOTUNE_AGGR"])))
        self.min_d = float(p["AUTOTUNE_MIN_D"])
        self.backoff = max(0.0, min(0.5, float(p["AUTOTUNE_GMBK"])))
        if self._enabled(fw, Axis.YAW_D) and self.tuned[2].rd == 0.0:
            self.tuned[2].rd = self.min_d
        enabled = [axis for axis in Axis if self._enabled(fw, axis)]
        self.axis = enabled[0] if enabled else Axis.ROLL
        self.axes_completed = 0
        self._reset_sequence()
        self.positive_direction = False
        self.step_scaler = 1.0
        self._restart_step(now)
        self.desired_yaw = fw.est.yaw
        self.loaded = None
        fw.logger.event(fw, EV_AUTOTUNE_INITIALISED)

    def _reset_sequence(self) -> None:
        self.sequence = YAW_E_SEQUENCE if self.axis is Axis.YAW else SEQUENCE
        self.tune_index = 0
        self.counter = 0
        self.ignore_next = False

    @property
    def tune_type(self) -> Tune:
        return self.sequence[self.tune_index]

    def _restart_step(self, now: int) -> None:
        self.step = Step.WAITING_FOR_LEVEL
        self.step_start_ms = self.level_start_ms = now
        self.step_timeout_ms = REQUIRED_LEVEL_TIME_MS

    @staticmethod
    def _values(fw: ModeVehicle, body: int, gains: AxisGains, fields: tuple[str, ...] = _FIELDS) -> dict[str, float]:
        """The parameters' values of ``gains``, each within its parameter's range (a measured acceleration can
        pass ATC_ACCEL_*_MAX's: kept within it, to fly and to save)."""
        names = gain_names(body)
        values = {}
        for f in fields:
            spec = fw.params.spec(names[f])
            values[names[f]] = min(float(spec.max), max(float(spec.min), float(getattr(gains, f))))
        return values

    def _tuned_gains(self, fw: ModeVehicle, body: int) -> AxisGains | None:
        """load_tuned_gains / save_tuning_gains: a completed axis's tuned gains (I from P; on yaw the D only if
        Yaw(D) is tuned), None for an axis not completed."""
        o, t = self.orig[body], self.tuned[body]
        if body == 2:
            done = ((self.axes_completed & Axis.YAW.bit and self._enabled(fw, Axis.YAW))
                    or (self.axes_completed & Axis.YAW_D.bit and self._enabled(fw, Axis.YAW_D)))
            if not done or not t.rp:
                return None
            rd = t.rd if self._enabled(fw, Axis.YAW_D) else o.rd
            return AxisGains(t.rp, t.rp * YAW_PI_RATIO_FINAL, rd, o.rff, t.sp, t.accel)
        if not (self.axes_completed & Axis(body).bit and self._enabled(fw, Axis(body)) and t.rp):
            return None
        return AxisGains(t.rp, t.rp * PI_RATIO_FINAL, t.rd, o.rff, t.sp, t.accel)

    def _load(self, fw: ModeVehicle, kind: Gains) -> None:
        """load_gains (nothing when these gains are loaded already)."""
        if self.loaded is kind or not self.orig:
            return
        self.loaded = kind
        values: dict[str, float] = {}
        if kind is Gains.TEST:                  # the axis under test only
            body, t = self.axis.body, self.tuned[self.axis.body]
            rd = 0.0 if self.axis is Axis.YAW else t.rd
            values = self._values(fw, body, AxisGains(t.rp, t.rp * 0.01, rd, 0.0, t.sp, 0.0), _FIELDS[:5])
        elif kind is Gains.TUNED:               # the completed axes
            for body in range(3):
                gains = self._tuned_gains(fw, body)
                if gains is not None:
                    values.update(self._values(fw, body, gains))
        else:                                   # the enabled axes: as they were, or I at a tenth of P between tests
            for body in range(3):
                if not self._body_enabled(fw, body):
                    continue
                o = self.orig[body]
                if kind is Gains.ORIGINAL:
                    values.update(self._values(fw, body, o))
                else:
                    values.update(self._values(fw, body, replace(o, ri=o.rp * PI_RATIO_FOR_TESTING), _FIELDS[:5]))
        fw.params.update(values)

    # --- the mode -----------------------------------------------------------------------------------------
    def run(self, fw: ModeVehicle, dt: float) -> None:
        self._climb(fw)
        if fw.land_complete:                 # ModeAutoTune::run landed: the pilot's sticks, nothing tested
            self._twitch_off(fw)
            return
        now = fw.time_us // 1000
        roll, pitch = pilot_lean(fw)
        yaw_rate = pilot_yaw_rate(fw)
        climb = pilot_climb_rate(fw)
        zero_rp = roll == 0.0 and pitch == 0.0
        if zero_rp:
            roll, pitch, self.desired_yaw = self._poshold_attitude(fw, self.desired_yaw)
        self.desired_roll, self.desired_pitch = roll, pitch
        if self.state is State.TUNING:
            if not zero_rp or yaw_rate != 0.0 or climb != 0.0:
                self.pilot_override = True
                self.override_time = now
                if not zero_rp:
                    self.have_position = False
            elif self.pilot_override and now - self.override_time > PILOT_OVERRIDE_TIMEOUT_MS:
                self.pilot_override = False
                self._restart_step(now)
                self.desired_yaw = fw.est.yaw
            if self.pilot_override:
                if now - self.last_override_warning > 1000:
                    fw.statustext(SEV_INFO, "AutoTune: pilot overrides active")
                    self.last_override_warning = now
                self._fly_pilot(fw, Gains.ORIGINAL, yaw_rate, dt)
            else:
                self._control_attitude(fw, now, dt)
                self._announce(fw, now)
        else:
            self._fly_pilot(fw, Gains.TUNED if self.state is State.VALIDATING else Gains.ORIGINAL, yaw_rate, dt)
        self._hold_altitude_when_centred(fw)

    def _fly_pilot(self, fw: ModeVehicle, gains: Gains, yaw_rate: float, dt: float) -> None:
        """input_euler_angle_roll_pitch_euler_rate_yaw of the pilot's (or the position hold's) lean."""
        self._twitch_off(fw)
        self._load(fw, gains)
        t = fw.targets
        t.xy = XY.ANGLE
        t.roll, t.pitch = self.desired_roll, self.desired_pitch
        turn(fw, yaw_rate, dt)

    def _twitch(self, fw: ModeVehicle, kind: float, rate: float = 0.0) -> None:
        """The attitude controller in a twitch on the axis under test (:meth:`AttitudeController.twitch`)."""
        self.twitching = True
        fw.cascade.attitude.twitch(kind, self.axis.body, rate)

    def _twitch_off(self, fw: ModeVehicle) -> None:
        if self.twitching:
            self.twitching = False
            fw.cascade.attitude.twitch(core.TWITCH_NONE)

    def _announce(self, fw: ModeVehicle, now: int) -> None:
        """do_gcs_announcements: the axis, the test and its progress every 2 s."""
        if now - self.announce_time < ANNOUNCE_INTERVAL_MS:
            return
        fw.statustext(SEV_INFO, f"AutoTune: {AXIS_NAME[self.axis]} {self.tune_type.text} "
                                f"{self.counter * (100 // SUCCESS_COUNT)}%")
        self.announce_time = now

    def _poshold_attitude(self, fw: ModeVehicle, yaw: float) -> tuple[float, float, float]:
        """get_poshold_attitude: lean back towards where the tune started (from LOITER or POSHOLD, with a
        position), up to 10 deg at 20 m; beyond 5 m also turn so the twitches are across the drift."""
        if not self.use_poshold or not fw.position_ok:
            return 0.0, 0.0, yaw
        e = fw.est
        if not self.have_position:
            self.have_position = True
            self.start_ne = (e.x, e.y)
        dn, de = e.x - self.start_ne[0], e.y - self.start_ne[1]
        dist = math.hypot(dn, de)
        if dist < POSHOLD_DEADBAND_M:
            return 0.0, 0.0, yaw
        scale = min(POSHOLD_ANGLE_MAX, POSHOLD_ANGLE_MAX * dist / POSHOLD_DIST_LIMIT_M) / dist
        an, ae = dn * scale, de * scale
        pitch = an * e.cos_yaw + ae * e.sin_yaw
        roll = an * e.sin_yaw - ae * e.cos_yaw
        if dist < POSHOLD_YAW_DIST_M:
            return roll, pitch, yaw
        target = math.atan2(de, dn) + (math.pi / 2.0 if self.axis is Axis.PITCH else 0.0)
        if abs(yaw - target) > math.radians(95.0):
            target += math.pi
        return roll, pitch, wrap_pi(target)

    def _currently_level(self, fw: ModeVehicle, now: int) -> bool:
        if now - self.level_start_ms > 3 * LEVEL_TIMEOUT_MS:
            fw.statustext(SEV_CRITICAL, "AutoTune: Failed to level, please tune manually")
            self._fail(fw)
        mul = max(0.0, min(2.0, (now - self.level_start_ms) / LEVEL_TIMEOUT_MS))
        e = fw.est
        # (the rates as ArduCopter compares them: signed)
        return (abs(e.roll - self.desired_roll) * _CD <= mul * LEVEL_ANGLE_CD
                and abs(e.pitch - self.desired_pitch) * _CD <= mul * LEVEL_ANGLE_CD
                and abs(wrap_pi(e.yaw - self.desired_yaw)) * _CD <= mul * LEVEL_ANGLE_CD
                and e.p * _CD <= mul * LEVEL_RATE_RP_CDS and e.q * _CD <= mul * LEVEL_RATE_RP_CDS
                and e.r * _CD <= mul * LEVEL_RATE_Y_CDS)

    def _fail(self, fw: ModeVehicle) -> None:
        self.state = State.FAILED
        fw.logger.event(fw, EV_AUTOTUNE_FAILED)

    def _hold(self, fw: ModeVehicle, roll: float, pitch: float, yaw: float) -> None:
        """input_euler_angle_roll_pitch_yaw: an attitude to hold."""
        t = fw.targets
        t.xy = XY.ANGLE
        t.roll, t.pitch = roll, pitch
        t.yaw, t.yaw_rate = yaw, 0.0

    def _control_attitude(self, fw: ModeVehicle, now: int, dt: float) -> None:
        """AC_AutoTune::control_attitude: level, twitch, update the gains (a step ended in this period is acted
        on in it)."""
        self.rotation_rate = self.lean_angle = 0.0
        e = fw.est
        if self.step is Step.WAITING_FOR_LEVEL:
            self._load(fw, Gains.INTRA_TEST)
            self._twitch_off(fw)
            self._hold(fw, self.desired_roll, self.desired_pitch, self.desired_yaw)
            if not self._currently_level(fw, now):
                self.step_start_ms = now
            if now - self.step_start_ms > REQUIRED_LEVEL_TIME_MS and self.state is State.TUNING:
                self.step = Step.EXECUTING_TEST
                self.step_start_ms = now
                self.step_timeout_ms = TESTING_STEP_TIMEOUT_MS
                body = self.axis.body
                self.start_rate = (e.p, e.q, e.r)[body] * _CD
                self.start_angle = (e.roll, e.pitch, e.yaw)[body] * _CD
                self._load(fw, Gains.TEST)
                self._test_init(fw, dt)
            return
        if self.step is Step.EXECUTING_TEST:
            self._load(fw, Gains.TEST)
            self._test_run(fw, 1.0 if self.positive_direction else -1.0, now)
            lean_max = float(fw.params["ANGLE_MAX"])
            tilt = math.degrees(math.acos(max(-1.0, min(1.0, e.cos_roll * e.cos_pitch)))) * 100.0
            if self.lean_angle <= -lean_max * ANGLE_NEG_RP_SCALE or tilt > lean_max * ANGLE_ABORT_RP_SCALE:
                self.step = Step.ABORT
            fw.logger.record("ATDE", fw.time_us, self.lean_angle * 0.01, self.rotation_rate * 0.01)
            if self.axis.body == 2:
                self.desired_yaw = e.yaw
        if self.step is Step.UPDATE_GAINS:
            self._update_gains(fw)
            self.step = Step.ABORT
        if self.step is Step.ABORT:          # (after a test, or a test abandoned): level again, the other way
            self._twitch_off(fw)
            self._hold(fw, self.desired_roll, self.desired_pitch, self.desired_yaw)
            self._load(fw, Gains.INTRA_TEST)
            self._restart_step(now)
            self.positive_direction = not self.positive_direction

    # --- the twitch (AC_AutoTune_Multi::test_init / test_run) ---------------------------------------------
    def _test_init(self, fw: ModeVehicle, sample_dt: float) -> None:
        """The twitch's size and the rate filter (``sample_dt``: the period it is sampled at [s])."""
        p = fw.params
        lean_max = float(p["ANGLE_MAX"])
        body = self.axis.body
        prefix = _PREFIX[body]
        dt = fw.cascade.rate_dt
        step = max_rate_step(float(p[prefix + "P"]), float(p[prefix + "D"]), float(p[prefix + "FLTD"]),
                             fw.cascade.throttle_hover, dt) * _CD
        angle_p = max(1e-6, float(p[_ANGLE_P[body]]))
        if body == 2:
            self.angle_abort = lean_max * TARGET_ANGLE_MAX_Y_SCALE
            top = max(TARGET_MIN_RATE_YAW_CDS, self.step_scaler * TARGET_RATE_YAW_CDS)
            self.target_rate = max(TARGET_MIN_RATE_YAW_CDS, min(top, step * 0.75))
            self.target_angle = max(lean_max * TARGET_ANGLE_MIN_Y_SCALE,
                                    min(lean_max * TARGET_ANGLE_MAX_Y_SCALE, step * 0.75 / angle_p))
            cutoff = p[prefix + "FLTD"] * 2.0 if self.axis is Axis.YAW_D else Y_FILT_FREQ
        else:
            self.angle_abort = lean_max * TARGET_ANGLE_MAX_RP_SCALE
            top = max(TARGET_MIN_RATE_RLLPIT_CDS, self.step_scaler * TARGET_RATE_RLLPIT_CDS)
            self.target_rate = max(TARGET_MIN_RATE_RLLPIT_CDS, min(top, step))
            self.target_angle = max(lean_max * TARGET_ANGLE_MIN_RP_SCALE,
                                    min(lean_max * TARGET_ANGLE_MAX_RP_SCALE, step / angle_p))
            cutoff = p[prefix + "FLTD"] * 2.0
        self.filter_alpha = lowpass_alpha(cutoff, sample_dt)
        self.rate_filtered = self.start_rate if self.tune_type.angle_test else 0.0
        self.angle_step_commanded = False
        self.test_rate_max = self.test_rate_min = self.test_angle_max = self.test_angle_min = 0.0
        self.accel_rate_max = self.test_accel_max = 0.0

    def _test_run(self, fw: ModeVehicle, sign: float, now: int) -> None:
        e = fw.est
        body = self.axis.body
        if self.tune_type.angle_test:
            if not self.angle_step_commanded:    # input_angle_step_bf_roll_pitch_yaw, then the target held
                self.angle_step_commanded = True
                t = fw.targets
                held = [t.roll, t.pitch, t.yaw]
                held[body] += sign * self.target_angle / _CD
                self.step_target = (held[0], held[1], wrap_pi(held[2]))
            self._hold(fw, *self.step_target)
            self._twitch(fw, core.TWITCH_ANGLE)
        else:
            self._twitch(fw, core.TWITCH_RATE, sign * (self.target_rate + self.start_rate) / _CD)
        gyro = (e.p, e.q, e.r)[body]
        if body == 2:
            self.lean_angle = sign * wrap_pi(e.yaw - self.start_angle / _CD) * _CD
        else:
            self.lean_angle = sign * ((e.roll, e.pitch)[body] * _CD - self.start_angle)
        value = sign * gyro * _CD if self.tune_type.angle_test else sign * (gyro * _CD - self.start_rate)
        self.rate_filtered += self.filter_alpha * (value - self.rate_filtered)
        self.rotation_rate = rate = self.rate_filtered
        elapsed = now - self.step_start_ms
        if self.tune_type.angle_test:
            self._test_angle(self.lean_angle, rate, self.target_angle * (1.0 + 0.5 * self.aggr), elapsed)
            self._measure_acceleration(rate - sign * self.start_rate, elapsed)
            return
        target = self.target_rate * (1.0 + 0.5 * self.aggr) if self.tune_type is Tune.RP_UP else self.target_rate
        self._test_rate(self.lean_angle, rate, target, elapsed)
        self._measure_acceleration(rate, elapsed)
        self._abort_rate(fw, self.lean_angle, rate, self.angle_abort)

    def _test_rate(self, angle: float, rate: float, target: float, elapsed: int) -> None:
        """twitching_test_rate: the peak and the bounce-back after it; the end of the twitch."""
        if rate > self.test_rate_max:
            self.test_rate_max = self.test_rate_min = rate
            self.test_angle_min = angle
        if rate < self.test_rate_min and self.test_rate_max > target * 0.25:
            self.test_rate_min = rate
            self.test_angle_min = angle
        if self.test_rate_max < target * 0.6321:
            self.step_timeout_ms = min(elapsed * 3, TESTING_STEP_TIMEOUT_MS)
        if (self.test_rate_max > target or self.test_rate_max - self.test_rate_min > self.test_rate_max * self.aggr
                or elapsed >= self.step_timeout_ms):
            self.step = Step.UPDATE_GAINS

    def _abort_rate(self, fw: ModeVehicle, angle: float, rate: float, angle_max: float) -> None:
        """twitching_abort_rate: the angle limit reached before the measurement was complete: a smaller
        twitch, again (or the twitch cannot be sized)."""
        if angle < angle_max:
            return
        if rate == self.test_rate_min or self.test_angle_min > 0.95 * angle_max:
            if self.step_scaler > 0.2:
                self.step_scaler *= 0.9
            else:
                self._limit_reached(fw)
                fw.statustext(SEV_CRITICAL, "AutoTune: Twitch Size Determination Failed")
                self._fail(fw)
            self.step = Step.ABORT
        else:
            self.step = Step.UPDATE_GAINS

    def _test_angle(self, angle: float, rate: float, target: float, elapsed: int) -> None:
        """twitching_test_angle."""
        if angle > self.test_angle_max:
            self.test_angle_max = self.test_angle_min = angle
        if angle < self.test_angle_min and self.test_angle_max > target * 0.25:
            self.test_angle_min = angle
        if rate > self.test_rate_max:
            self.test_rate_max = self.test_rate_min = rate
        if rate < self.test_rate_min:
            self.test_rate_min = rate
        if self.test_angle_max < target * 0.6321:
            self.step_timeout_ms = min(elapsed * 3, TESTING_STEP_TIMEOUT_MS)
        if (self.test_angle_max > target
                or self.test_angle_max - self.test_angle_min > self.test_angle_max * self.aggr
                or elapsed >= self.step_timeout_ms):
            self.step = Step.UPDATE_GAINS

    def _measure_acceleration(self, rate: float, elapsed: int) -> None:
        """twitching_measure_acceleration [cdeg/s^2]."""
        if self.accel_rate_max < rate:
            self.accel_rate_max = rate
            self.test_accel_max = 1000.0 * rate / max(1, elapsed)

    # --- the gains' updates (updating_*) -----------------------------------------------------------------
    def _update_gains(self, fw: ModeVehicle) -> None:
        axis, tune = self.axis, self.tune_type
        t = self.tuned[axis.body]
        if tune.angle_test:
            target, low, high = self.target_angle, self.test_angle_min, self.test_angle_max
        else:
            target, low, high = self.target_rate, self.test_rate_min, self.test_rate_max
        rd = t.rd if axis is not Axis.YAW else 0.0
        fw.logger.record("ATUN", fw.time_us, int(axis), tune.value[1], target * 0.01, low * 0.01, high * 0.01,
                         t.rp, rd, t.sp, self.test_accel_max)
        has_d = axis is not Axis.YAW
        if tune is Tune.RD_UP:
            self._rate_d_up(fw, t)
        elif tune is Tune.RD_DOWN:
            self._rate_d_down(fw, t)
        elif tune is Tune.RP_UP:
            self._rate_p_up_d_down(fw, t, has_d)
        elif tune is Tune.SP_DOWN:
            self._angle_p_down(fw, t)
        elif tune is Tune.SP_UP:
            self._angle_p_up(fw, t)
        if self.counter < SUCCESS_COUNT:
            return
        self.counter = 0
        self.step_scaler = 1.0
        self._backoff(t, axis, tune)
        self.tune_index += 1
        if self.tune_type is not Tune.COMPLETE:
            return
        self._report_final_gains(fw, axis)
        self.axes_completed |= axis.bit
        following = [a for a in Axis if a > axis and self._enabled(fw, a)]
        if following:
            self.axis = following[0]
            self._reset_sequence()
            return
        self._reset_sequence()
        self.state = State.FINISHED
        fw.statustext(SEV_NOTICE, "AutoTune: Success")
        fw.logger.event(fw, EV_AUTOTUNE_SUCCESS)
        self._load(fw, Gains.ORIGINAL)            # (for landing)

    def _limit_reached(self, fw: ModeVehicle) -> None:
        fw.logger.event(fw, EV_AUTOTUNE_REACHED_LIMIT)

    def _min_d_reached(self, fw: ModeVehicle, t: AxisGains) -> None:
        t.rd = self.min_d
        self.counter = SUCCESS_COUNT
        self._limit_reached(fw)
        fw.statustext(SEV_INFO, "AutoTune: Min Rate D limit reached")

    def _peak_in_band(self, fw: ModeVehicle, t: AxisGains) -> bool:
        """What updating_rate_d_up and _down do first: P moved until the peak is within 80-100 % of the
        target; True once it is (the bounce-back then counts)."""
        if self.test_rate_max > self.target_rate:
            t.rp -= t.rp * RP_STEP
            if t.rp < RP_MIN:
                t.rp = RP_MIN
                t.rd -= t.rd * RD_STEP
                if t.rd <= self.min_d:
                    self._min_d_reached(fw, t)
            return False
        if self.test_rate_max < self.target_rate * (1.0 - D_UP_DOWN_MARGIN) and t.rp <= RP_MAX:
            t.rp += t.rp * RP_STEP
            if t.rp >= RP_MAX:
                t.rp = RP_MAX
                self._limit_reached(fw)
            return False
        return True

    def _bounce(self) -> float:
        return self.test_rate_max - self.test_rate_min

    def _counted(self, fw: ModeVehicle, t: AxisGains, passed: bool, gain: str, step: float, top: float) -> None:
        """The up steps' rule: a result that passes counts (and the next that does not is ignored); one that
        does not uncounts and raises ``gain`` by ``step``, to ``top`` at most (which ends the step)."""
        if passed:
            self.ignore_next = True
            self.counter += 1
        elif not self.ignore_next:
            self.counter = max(0, self.counter - 1)
            value = float(getattr(t, gain))
            value += value * step
            if value >= top:
                value = top
                self.counter = SUCCESS_COUNT
                self._limit_reached(fw)
            setattr(t, gain, value)
        else:
            self.ignore_next = False

    def _rate_d_up(self, fw: ModeVehicle, t: AxisGains) -> None:
        if self._peak_in_band(fw, t):
            self._counted(fw, t, self._bounce() > self.test_rate_max * self.aggr, "rd", RD_STEP * 2.0, RD_MAX)

    def _counted_down(self, t: AxisGains, passed: bool, gain: str, step: float, floor: float) -> bool:
        """The down steps' rule: a result that passes counts (unless it is to be ignored); one that does not
        uncounts, has the next ignored, and lowers ``gain`` by ``step``: True when that reaches ``floor``."""
        if passed:
            if not self.ignore_next:
                self.counter += 1
            else:
                self.ignore_next = False
            return False
        self.ignore_next = True
        self.counter = max(0, self.counter - 1)
        value = float(getattr(t, gain))
        value -= value * step
        setattr(t, gain, value)
        return value <= floor

    def _rate_d_down(self, fw: ModeVehicle, t: AxisGains) -> None:
        if (self._peak_in_band(fw, t)
                and self._counted_down(t, self._bounce() < self.test_rate_max * self.aggr, "rd", RD_STEP,
                                       self.min_d)):
            self._min_d_reached(fw, t)

    def _rate_p_up_d_down(self, fw: ModeVehicle, t: AxisGains, has_d: bool) -> None:
        target, peak = self.target_rate, self.test_rate_max
        passed = peak > target * (1.0 + 0.5 * self.aggr)
        if (not passed and has_d and target * (1.0 - D_UP_DOWN_MARGIN) < peak < target
                and self._bounce() > peak * self.aggr and t.rd > self.min_d):
            self.counter = max(0, self.counter - 1)
            t.rd -= t.rd * RD_STEP
            if t.rd <= self.min_d:
                t.rd = self.min_d
                self._limit_reached(fw)
                fw.statustext(SEV_CRITICAL, "AutoTune: Rate D Gain Determination Failed")
                self._fail(fw)
            t.rp -= t.rp * RP_STEP
            if t.rp <= RP_MIN:
                t.rp = RP_MIN
                fw.statustext(SEV_CRITICAL, "AutoTune: Rate P Gain Determination Failed")
                self._fail(fw)
        else:
            self._counted(fw, t, passed, "rp", RP_STEP, RP_MAX)

    def _angle_p_down(self, fw: ModeVehicle, t: AxisGains) -> None:
        if self._counted_down(t, self.test_angle_max < self.target_angle * (1.0 + 0.5 * self.aggr), "sp", SP_STEP,
                              SP_MIN):
            t.sp = SP_MIN
            self._limit_reached(fw)
            fw.statustext(SEV_CRITICAL, "AutoTune: Angle P Gain Determination Failed")
            self._fail(fw)

    def _angle_p_up(self, fw: ModeVehicle, t: AxisGains) -> None:
        target, peak = self.target_angle, self.test_angle_max
        passed = (peak > target * (1.0 + 0.5 * self.aggr)
                  or (peak > target and self.test_rate_min < -self.test_rate_max * self.aggr))
        self._counted(fw, t, passed, "sp", SP_STEP, SP_MAX)

    def _backoff(self, t: AxisGains, axis: Axis, tune: Tune) -> None:
        """set_tuning_gains_with_backoff: AUTOTUNE_GMBK off the rate gains after Rate P Up and off the angle P
        (with AUTOTUNE_AGGR) after Angle P Up, which also sets the acceleration limit from the twitches."""
        keep = 1.0 - self.backoff
        if tune is Tune.RP_UP:
            t.rp *= keep
            if axis is not Axis.YAW:
                t.rd *= keep
        elif tune is Tune.SP_UP:
            t.sp *= keep * (1.0 - self.aggr)
            if axis.body == 2:
                t.accel = max(Y_ACCEL_MIN, self.test_accel_max * ACCEL_Y_BACKOFF)
            else:
                t.accel = max(RP_ACCEL_MIN, self.test_accel_max * ACCEL_RP_BACKOFF)

    def _report_final_gains(self, fw: ModeVehicle, axis: Axis) -> None:
        t = self.tuned[axis.body]
        name = AXIS_NAME[axis]
        ri = t.rp * (YAW_PI_RATIO_FINAL if axis.body == 2 else PI_RATIO_FINAL)
        rd = 0.0 if axis is Axis.YAW else t.rd
        fw.statustext(SEV_NOTICE, f"AutoTune: {name} complete")
        fw.statustext(SEV_NOTICE, f"AutoTune: {name} Rate: P:{t.rp:0.3f}, I:{ri:0.3f}, D:{rd:0.4f}")
        fw.statustext(SEV_NOTICE, f"AutoTune: {name} Angle P:{t.sp:0.3f}, Max Accel:{t.accel:0.0f}")
