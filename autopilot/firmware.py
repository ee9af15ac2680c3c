"""The emulated flight controller: ArduCopter's vehicle layer over the control cascade.

``Firmware.update(readings)`` is one main-loop iteration (400 Hz): it takes the
sensor readings, runs the due tasks of :data:`TASKS` in table order and
returns rotor speed commands.  It never reads a clock: time comes in the
readings and each task receives its own period ``dt``.  Parameter changes made
between two ``update`` calls take effect in the second.

Vehicle behaviour follows ArduCopter: arming with pre-arm checks, flight modes
by number (:mod:`autopilot.modes`), a land detector, auto-disarm, home, and a
MAVLink ground-station interface (:mod:`autopilot.mavlink`) on any number of
links that a HAL (the simulator) connects.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping

from autopilot import core, rc_aux
from autopilot.battery import CRITICAL, LEVEL_NAMES, Battery
from autopilot.control import STOPPED, Cascade
from autopilot.estimator import Estimator, configure_filter
from autopilot.fence import ALT_MAX, GIVE_UP_DISTANCE, Fence, kind_names
from autopilot.follow import FollowTarget
from autopilot.geo import Location, global_to_ned, ned_to_global
from autopilot.hal import (
    ActuatorCommands,
    KeyStorage,
    LogStore,
    MemoryStorage,
    MissionStorage,
    SensorReadings,
    Storage,
    flat_readings,
)
from autopilot.interfaces import Vehicle
from autopilot.logger import EV_LAND_COMPLETE, LoggedVehicle, Logger
from autopilot.mavlink import signing
from autopilot.mavlink.gcs import GCS
from autopilot.mission import FENCE, RALLY, MissionItem, MissionStore, position_ned
from autopilot.mixer import MixerOutput
from autopilot.modes.auto import Auto
from autopilot.modes.base import NEVER_US, Mode, ModeVehicle
from autopilot.modes.guided import Guided, GuidedSub
from autopilot.modes.numbers import ARDUCOPTER_MODES, ModeNumber
from autopilot.modes.registry import make_modes
from autopilot.motor_test import MotorTest
from autopilot.navigation import Descent, StraightLinePath, descent_speeds
from autopilot.params import ParameterError, ParameterRegistry, ParamSource
from autopilot.persistence import Done, Persistence, reject_stored
from autopilot.rc import RADIO_TIMEOUT_US, RCInput, SwitchDebounce
from autopilot.rc_aux import AuxSwitches
from autopilot.rotation import attitude_error
from autopilot.scheduler import Scheduler, Task
from autopilot.servo_events import ServoRelayEvents
from autopilot.severity import SEV_CRITICAL, SEV_EMERGENCY, SEV_INFO, SEV_WARNING
from autopilot.smartrtl import Breadcrumbs

LOOP_RATE_HZ = 400

#: (task name, rate [Hz]) in execution order, like ArduCopter's scheduler_tasks[].
TASKS = (
    ("gcs_receive", 400),   # decode and handle MAVLink from every link
    ("mode", 100),          # the flight mode writes the control targets
    ("land_detector", 100),  # touchdown detection
    ("fence", 25),          # geofence breaches and their action
    ("smart_rtl", 4),       # the breadcrumbs of the path flown, for SMART_RTL
    ("smart_rtl_cleanup", 100),   # their clean-up, a slice at a time (AP_SmartRTL's background thread)
    ("servo_relay_events", 50),   # DO_REPEAT_SERVO / DO_REPEAT_RELAY toggles
    ("vehicle", 10),        # auto-disarm, battery monitor
    ("logger", 10),         # the onboard log's periodic records (ArduCopter's ten_hz_logging_loop)
    ("gcs_send", 400),      # telemetry streams, parameter lists, queued replies
    # last, so that the compiled flight core can run them with the physics (autopilot/core.py): the tasks
    # above see the controllers' output of the period before, as ArduCopter's, whose fast loop runs the
    # rate controller and the motors first
    ("position_xy", 50),    # position -> velocity -> acceleration -> lean angles
    ("altitude", 100),      # altitude -> climb rate -> vertical acceleration -> throttle; hover learning
    ("attitude", 200),      # angles -> body-rate targets
    ("rate", 400),          # body rates -> normalised roll/pitch/yaw, throttle with the angle boost, motors
)

#: the tasks the compiled flight core runs in a quiet loop period (autopilot/core.py), and those that may be
#: left out of one when they have nothing to do (GCS.quiet_until_us)
CORE_TASKS = frozenset({"position_xy", "altitude", "attitude", "rate"})
IDLE_TASKS = frozenset({"gcs_receive", "gcs_send"})

# the boot mode, the modes failsafes switch to
STABILIZE, RTL, LAND, BRAKE, SMART_RTL = (ModeNumber.STABILIZE, ModeNumber.RTL, ModeNumber.LAND, ModeNumber.BRAKE,
                                         ModeNumber.SMART_RTL)
MODE_SWITCH_TOPS = (1230, 1360, 1490, 1620, 1749)       # upper PWM of switch positions 1-5 (6 above)
# failsafe action -> the modes to try in order (LAND if none can be entered), as ArduCopter's parameter docs
FS_THR_MODES = {1: (RTL,), 3: (LAND,), 4: (SMART_RTL, RTL), 5: (SMART_RTL,), 6: (RTL,), 7: (BRAKE,)}
BATT_FS_MODES = {1: (LAND,), 2: (RTL,), 3: (SMART_RTL, RTL), 4: (SMART_RTL,), 6: (RTL,), 7: (BRAKE,)}
FENCE_ACTION_MODES = {1: (RTL,), 2: (LAND,), 3: (SMART_RTL, RTL), 4: (BRAKE,), 5: (SMART_RTL,)}
MOTORS, SERVO_CHANNELS, RELAYS = 4, 16, 6     # outputs 1-4 drive the motors; ArduPilot's relay count

#: the CMAC field, ArduPilot's usual SITL home
DEFAULT_HOME = Location(-35.363261, 149.165230, 584.0)

# MAV_SEVERITY

LAND_DETECT_S = 1.0        # ArduCopter's LAND_DETECTOR_TRIGGER_SEC
EKF_CHECK_ITERATIONS_MAX = 10          # ekf_check.cpp: 1 s of bad checks at 10 Hz is a failure
EKF_CHECK_WARNING_US = 30_000_000      # "EKF variance" at most every 30 s
FS_EKF_REPORT_ONLY, FS_EKF_LAND, FS_EKF_ALTHOLD, FS_EKF_LAND_ALWAYS = 0, 1, 2, 3    # FS_EKF_ACTION
CRASH_CHECK_TRIGGER_S = 2.0            # crash_check.cpp
CRASH_CHECK_ANGLE_DEG = 30.0
CRASH_CHECK_ANGLE_RAD = math.radians(CRASH_CHECK_ANGLE_DEG)
CRASH_CHECK_ACCEL_MAX = 3.0            # [m/s^2]
CRASH_CHECK_AIRBORNE_M = 0.5           # the check starts once the vehicle has climbed this far above home
MAG_FIELD_MIN, MAG_FIELD_MAX = 185, 874   # AP_Arming's COMPASS_MIN_FIELD / COMPASS_MAX_FIELD [mGauss]


class Firmware:
    def __init__(self, params: ParameterRegistry | None = None, origin: Location = DEFAULT_HOME,
                 storage: Storage | None = None, loop_rate_hz: int = LOOP_RATE_HZ, unix_epoch_us: int = 0,
                 mission_storage: MissionStorage | None = None, key_storage: KeyStorage | None = None,
                 signing_key: bytes | None = None,
                 log_store: LogStore | None = None):
        """``origin``: EKF origin and initial home (local NED (0, 0, 0)); ``storage``: where saved
        parameters live (the eeprom); ``mission_storage``: where missions live (default: ``storage``
        if it keeps missions too); ``unix_epoch_us``: the real-time clock at boot, for SYSTEM_TIME and
        signing; ``key_storage``: where the MAVLink signing key lives (default: ``storage`` if it keeps one);
        ``signing_key``: a key to sign with from boot on (the command line's ``--signing-key``);
        ``log_store``: where the onboard DataFlash logs go (None: no onboard logs)."""
        self.params = params if params is not None else ParameterRegistry.from_defaults()
        self.storage = storage if storage is not None else MemoryStorage()
        self.persistence = Persistence()
        self._param_pending: dict[str, float | int] = {}      # validated, being saved, not yet applied
        self._plan_pending: dict[int, list[MissionItem]] = {}              # mission type -> items being saved
        self._saved_view: dict[str, float | int] = {}         # what the eeprom holds (loaded, then saved)
        self.boot_messages: list[str] = []
        self._load_saved_params()
        self.sysid = int(self.params["SYSID_THISMAV"])
        self.origin = origin
        self.home = origin
        self.home_ned = (0.0, 0.0, 0.0)
        self.unix_epoch_us = unix_epoch_us
        self.est = Estimator()
        self.cascade = Cascade(self.est)
        self.targets = self.cascade.targets
        self.rc = RCInput()
        self.aux_switches = AuxSwitches()
        if mission_storage is None and isinstance(self.storage, MissionStorage):
            mission_storage = self.storage     # one store for all (the emulator's files, MemoryStorage)
        self.missions = MissionStore(mission_storage)
        self.boot_messages.extend(self.missions.warnings)
        self.modes = make_modes()
        guided = self.modes[ModeNumber.GUIDED]
        assert isinstance(guided, Guided)
        self.guided: Guided = guided
        auto = self.modes[ModeNumber.AUTO]
        assert isinstance(auto, Auto)
        self.auto: Auto = auto
        self.follow = FollowTarget()       # AP_Follow: the lead vehicle FOLLOW flies after
        self._rc_failsafe = False
        self._ekf_failsafe = False          # Copter's failsafe.ekf
        self._ekf_failsafe_acted = False    # (AP_Notify's failsafe_ekf: its action was taken, say when it clears)
        self._ekf_bad = False
        self._ekf_fail_count = 0
        self._ekf_warned_us: int | None = None
        self._filter_events: tuple[float, ...] = (0.0, 0.0, 0.0, 0.0)
        self._ekf_ready = -1                 # the parameters' version ekf_ready was last found true with
        self._crash_s = 0.0
        self._crash_accel = (0.0, 0.0, 0.0)
        self._crash_airborne = False
        self.mode = self._boot = self._boot_mode()
        self._mode_switch = SwitchDebounce()    # the flight-mode switch (not read yet)
        self.armed = False
        self.land_complete = True
        self.time_us = 0
        self.reboot_requested = False
        self._yaw_initialised = False      # heading target taken from the first valid readings
        self._land_timer = 0.0
        self._core_path: StraightLinePath | Descent | None = None   # the mode's path the flight core flies in the quiet periods to come
        self._breadcrumb_watch = False  # and whether it watches for a breadcrumb to record
        self._location_key: tuple[float, float, float, Location] | None = None   # (location()'s last question)
        self._location = self.origin
        self._disarm_timer = 0.0
        self._nav_override: dict[str, float] = {}
        self.events: list[tuple[int, int, str]] = []     # (time_us, severity, text), the STATUSTEXT history
        self.events_total = 0                              # STATUSTEXTs ever sent (the history keeps 200)
        self.logger = Logger(log_store)
        self.battery = Battery()
        self.servo_pwm = [0] * SERVO_CHANNELS          # outputs 1..16 [us]; 1-4 are the motors (0 = not driven)
        self.relays = [False] * RELAYS
        self.servo_events = ServoRelayEvents()
        self.motor_test = MotorTest()
        self.fence = Fence()
        self.breadcrumbs = Breadcrumbs()
        self._fence_plan_version = -1      # the mission store's version the fence zones were loaded from
        self.gcs = GCS(self)
        if key_storage is None and isinstance(self.storage, KeyStorage):
            key_storage = self.storage
        self.key_storage = key_storage
        self._load_signing_key(signing_key)
        functions = self._task_functions()
        if set(functions) != {name for name, _ in TASKS}:
            raise ValueError(f"the task table and the task functions differ: {sorted(set(functions) ^ {n for n, _ in TASKS})}")
        self.scheduler = Scheduler(loop_rate_hz, [Task(name, rate, functions[name]) for name, rate in TASKS])
        self.cascade.set_periods(self.scheduler)
        self._params_version = -1
        # what a parameter change reconfigures: only the subsystems whose names changed (each callback runs
        # when a name it read the last time has changed); the modes and tasks read theirs when they run
        self._param_subscriptions = [self.params.subscribe(self._configure_cascade),
                                     self.params.subscribe(self._configure_filter),
                                     self.params.subscribe(self.fence.configure),
                                     *self.gcs.param_subscriptions()]
        self.apply_param_changes()
        self.targets.hold((0.0, 0.0, 0.0), 0.0)

    # --- parameters -----------------------------------------------------------
    def _load_saved_params(self) -> None:
        """Saved values go through the same validation as a PARAM_SET; one refused value makes the whole
        file suspect: it is set aside and the vehicle starts at its defaults.  Names this version does not
        have are ignored with a warning (ArduPilot does the same after an upgrade)."""
        saved = self.storage.load()
        unknown = sorted(n for n in saved if n not in self.params)
        for name in unknown:
            self.boot_messages.append(f"Saved parameter {name} is unknown here: ignored")
        try:
            known = {n: v for n, v in saved.items() if n in self.params}
            self.params.update(known)
            self._saved_view = {n: self.params[n] for n in known}
        except ParameterError as exc:
            reject_stored(self.storage, f"saved parameters not loaded ({exc}); starting at the defaults",
                          self.boot_messages)

    def _saved_values(self) -> dict[str, float | int]:
        """What the eeprom should hold: what it holds, with the pending PARAM_SETs, less the defaults.
        Values changed in memory only (DO_FENCE_ENABLE's FENCE_ENABLE, as in ArduPilot) are not saved."""
        p = self.params
        values = {**self._saved_view, **self._param_pending}
        return {n: v for n, v in values.items() if v != p.spec(n).default}

    def save_params(self, done: Done | None = None) -> None:
        """Write :meth:`_saved_values` to storage (the eeprom); ``done(error)`` after."""
        self.persistence.save(self.storage, "save", self._saved_values(), done or self._log_save_error)

    def _log_save_error(self, error: str | None) -> None:
        if error is not None:
            self.statustext(SEV_WARNING, f"Parameters not saved: {error}")

    def param_pending(self, name: str) -> bool:
        return name in self._param_pending

    def set_param_durably(self, name: str, value: float | int, done: Done) -> None:
        """Save ``name = value`` (already validated) and only then apply it; ``done(error)`` runs after,
        with None when the value is applied, or why it was not saved (memory then stays unchanged)."""
        self.set_params_durably({name: value}, done)

    def set_params_durably(self, values: Mapping[str, float | int], done: Done) -> None:
        """:meth:`set_param_durably` of several values at once (validated here, all or none): one save."""
        values = {name: self.params.spec(name).coerce(v) for name, v in values.items()}
        self._param_pending.update(values)

        def finished(error: str | None) -> None:
            for name, value in values.items():
                if self._param_pending.get(name) == value:
                    del self._param_pending[name]
            if error is None:
                for name, value in values.items():
                    self.params.set(name, value)
                    self._saved_view[name] = value
                    self.logger.param(self, name)
            else:
                self.save_params(lambda e: None)     # the disk must not keep what memory refused (said once)
            done(error)

        self.save_params(finished)

    # --- MAVLink signing ------------------------------------------------------------
    def _load_signing_key(self, given: bytes | None) -> None:
        stored = self.key_storage.load_key() if self.key_storage is not None else None
        # ArduPilot restarts a minute past the stored timestamp (saved every 30 s): no replay window
        ts = stored[1] + signing.ONE_MINUTE if stored else 0
        ts = max(ts, signing.timestamp_of(self.unix_epoch_us))
        key = given if given is not None else (stored[0] if stored else None)
        if key is not None:
            self.gcs.signing.activate(key, ts)
            if self.gcs.signing.active:
                self.boot_messages.append("MAVLink signing on: unsigned messages are refused"
                                          + (" (key from the command line)" if given is not None else ""))

    def setup_signing(self, key: bytes, timestamp: int) -> None:
        """SETUP_SIGNING: save the key, then sign with it (all zeros and timestamp 0: signing off)."""
        def saved(error: str | None) -> None:
            if error is not None:
                self.statustext(SEV_WARNING, f"Signing key not saved ({error}); signing unchanged")
                return
            self.gcs.signing.activate(key, timestamp)
            self.gcs.heartbeat_now()
        if self.key_storage is None:
            saved(None)
        else:
            self.persistence.save(self.key_storage, "save_key", (key, timestamp), saved)

    def save_signing_key(self) -> None:
        """Save the current key with its timestamp (every 30 s, so a restart cannot reopen old timestamps)."""
        s = self.gcs.signing
        if self.key_storage is not None and s.key is not None:
            self.persistence.save(self.key_storage, "save_key", (s.key, s.timestamp), lambda error: None)

    def store_plans(self, plans: dict[int, list[MissionItem]], done: Done) -> None:
        """Save flight plans (mission type -> items) and only then make them current; ``done(error)``."""
        store = self.missions.storage
        if store is None:
            for t, items in plans.items():
                self.missions.replace(t, items)
            done(None)
            return
        self._plan_pending.update(plans)

        def finished(error: str | None) -> None:
            for t, items in plans.items():
                if self._plan_pending.get(t) is items:
                    del self._plan_pending[t]
                if error is None:
                    self.missions.replace(t, items)
            if error is not None:
                self.persistence.save(store, "save_missions", self.missions.snapshot(self._plan_pending),
                                      lambda e: None)
            done(error)

        self.persistence.save(store, "save_missions", self.missions.snapshot(self._plan_pending), finished)

    def apply_pending_params(self) -> None:
        """Parameter changes since the last loop period applied now (before a flight core's estimate)."""
        if self.params.version != self._params_version:
            self.apply_param_changes()

    def apply_param_changes(self) -> None:
        """Reconfigure the subsystems whose parameters changed since the last call (all of them at the first)."""
        self._params_version = self.params.version
        for sub in self._param_subscriptions:
            sub.apply()

    def _configure_cascade(self, params: ParamSource) -> None:
        """Each value is valid alone; a combination that is not (MOT_SPIN_MIN above MOT_SPIN_MAX) keeps
        the controller as it was, says so once, and blocks arming through the pre-arm checks."""
        try:
            self.cascade.configure(params)
        except ValueError as exc:
            self.statustext(SEV_WARNING, f"Parameters not applied: {exc}")

    def _configure_filter(self, params: ParamSource) -> None:
        configure_filter(self.fast, params, self.origin)

    # --- status ---------------------------------------------------------------
    @property
    def mixer_out(self) -> MixerOutput:
        return self.cascade.out

    @property
    def flying(self) -> bool:
        return self.armed and not self.land_complete

    @property
    def ekf_ready(self) -> bool:
        """The estimate has started (the filter aligned) and SIM_EKF_DELAY has passed: once so, so until a
        parameter changes (the filter never goes back to uninitialised, the clock never back; asked tens of
        thousands of times a flight)."""
        version = self.params.version
        if self._ekf_ready == version:
            return True
        ready = (self.est.valid and self.est.status.initialised()
                 and self.time_us >= self.params["SIM_EKF_DELAY"] * 1e6)
        self._ekf_ready = version if ready else -1
        return ready

    @property
    def position_ok(self) -> bool:
        """An absolute horizontal position to fly on (ArduCopter's position_ok: the EKF's, not in failsafe)."""
        return self.ekf_ready and self.est.status.has_position() and not self._ekf_failsafe

    def statustext(self, severity: int, text: str) -> None:
        self.events.append((self.time_us, severity, text))
        self.events_total += 1
        del self.events[:-200]
        self.logger.message(self.time_us, text)
        self.gcs.statustext(severity, text)

    def location(self) -> Location:
        """Where the estimate is (made once per estimate: telemetry and the log ask several times a period)."""
        e = self.est
        key = (e.x, e.y, e.z, self.origin)
        last = self._location_key
        if last is None or key[3] is not last[3] or key != last:
            self._location_key = key
            self._location = ned_to_global(self.origin, e.x, e.y, e.z)
        return self._location

    def nav_speeds(self) -> tuple[float, float, float, float, float]:
        """(horizontal, up, down [m/s], horizontal, vertical acceleration [m/s^2]) for paths."""
        p = self.params
        o = self._nav_override
        return (o.get("xy", p.scaled("WPNAV_SPEED")), o.get("up", p.scaled("WPNAV_SPEED_UP")),
                o.get("dn", p.scaled("WPNAV_SPEED_DN")), p.scaled("WPNAV_ACCEL"), p.scaled("WPNAV_ACCEL_Z"))

    def set_nav_speed(self, kind: str, speed: float) -> None:
        """DO_CHANGE_SPEED: ``kind`` xy | up | dn, ``speed`` [m/s]; lasts until the next mode change."""
        self._nav_override[kind] = speed

    def reset_nav_speeds(self) -> None:
        self._nav_override = {}

    def waypoint_ned(self) -> tuple[float, float, float] | None:
        """Where the current mode is flying to (local NED), as ArduCopter's ``flightmode->get_wp``: the end
        of a path (GUIDED, AUTO, RTL), a GUIDED position target; None when the mode has no waypoint."""
        wp = self.mode.wp_ned(self)
        if wp is not None:
            return wp
        end = self.mode.path_end()
        if end is not None:
            return end
        if self.mode is self.guided and self.guided.sub in (GuidedSub.POS, GuidedSub.TAKEOFF, GuidedSub.RAW):
            return self.guided.target_pos
        return None

    def nav_distance(self) -> float:
        """Horizontal distance [m] to where the current mode is going."""
        goal = self.mode.wp_ned(self) or self.mode.path_end()
        if goal is None:                                                   # a circle has no end: its target
            goal = self.targets.pos_ned
        return math.hypot(goal[0] - self.est.x, goal[1] - self.est.y)

    def specific_force(self) -> tuple[float, float, float]:
        """The IMU's last specific-force reading [m/s^2], body frame."""
        return self.est.accel_frd

    # --- arming ---------------------------------------------------------------
    def prearm_failure(self) -> str | None:
        """Why arming would fail now, in the current mode (None: it would succeed)."""
        if not self.ekf_ready:
            return "PreArm: EKF still initialising"
        if self.params["ARMING_CHECK"] == 0:
            return None
        if not self.rc.ever_seen:
            return "PreArm: RC not found"                  # AP_Arming::rc_calibration_checks
        if self._rc_failsafe:
            return "PreArm: Radio failsafe on"             # AP_Arming::manual_transmitter_checks
        if not self.mode.arming_allowed(self):
            return f"Arm: Mode {self.mode.name} not armable"
        why = self.mode.throttle_check(self)
        if why:
            return why
        lean = math.radians(self.params.scaled("ANGLE_MAX"))
        if abs(self.est.roll) > lean or abs(self.est.pitch) > lean:
            return "PreArm: Leaning"
        p = self.params
        if p["MOT_SPIN_ARM"] > p["MOT_SPIN_MIN"]:                       # AP_MotorsMulticopter::arming_checks
            return "PreArm: Motors: MOT_SPIN_ARM > MOT_SPIN_MIN"
        if p["MOT_SPIN_MIN"] >= p["MOT_SPIN_MAX"]:
            return "PreArm: Motors: MOT_SPIN_MIN >= MOT_SPIN_MAX"
        if self.battery.failsafe:
            return f"PreArm: Battery failsafe (battery 1 {LEVEL_NAMES[self.battery.failsafe]})"
        why = self._sensor_prearm_failure()
        if why:
            return why
        why = self._fence_synced().prearm_failure()
        if why:
            return f"PreArm: Fence: {why}"
        return None

    def _sensor_prearm_failure(self) -> str | None:
        """AP_Arming's compass and GPS checks and AP_Arming_Copter's mandatory_gps_checks, for a mode that needs
        a position: a 3D fix, the HDOP, a position estimate, no GPS glitch, the EKF's variances."""
        status = self.est.status
        if not status.baro_healthy():
            return "PreArm: Barometer not healthy"          # AP_Arming::barometer_checks
        _, _, mag, _, _ = status.sensors()
        field_mgauss = 1000.0 * math.sqrt(mag[0] ** 2 + mag[1] ** 2 + mag[2] ** 2)
        if not status.simulated and not MAG_FIELD_MIN <= field_mgauss <= MAG_FIELD_MAX:
            return f"PreArm: Check mag field: {field_mgauss:4.0f}, max {MAG_FIELD_MAX}, min {MAG_FIELD_MIN}"
        if not self.mode.requires_position:
            return None
        fix = status.gps()
        if fix is None or fix.fix_type < 3:
            return "PreArm: GPS 1: Bad fix"
        if fix.hdop * 100.0 > self.params["GPS_HDOP_GOOD"]:
            return "PreArm: High GPS HDOP"
        if not self.position_ok:
            return "PreArm: Need Position Estimate"
        thresh = self.params["FS_EKF_THRESH"]
        if thresh > 0.0:
            vel, pos, hgt, mag_var = status.variances()
            for value, what in ((mag_var, "compass"), (pos, "position"), (vel, "velocity"), (hgt, "height")):
                if value >= thresh:
                    return f"PreArm: EKF {what} variance"
        return None

    def arm(self, force: bool = False) -> tuple[bool, str | None]:
        """Arm the motors; returns (armed, reason refused)."""
        if self.armed:
            return True, None
        reason = self.prearm_failure()
        if reason is not None and not (force and self.est.valid):
            self.statustext(SEV_CRITICAL, reason)
            return False, reason
        self.armed = True
        self.logger.armed(self, True, force and reason is not None)
        self.cascade.reset()
        self._disarm_timer = 0.0
        if self.land_complete:
            self.home = self.location()
            self.home_ned = (self.est.x, self.est.y, self.est.z)
        if self.params["SRTL_POINTS"] > 0:
            self.breadcrumbs.start((self.est.x, self.est.y, self.est.z))
        self.targets.hold((self.est.x, self.est.y, self.est.z), self.est.yaw)
        self.statustext(SEV_INFO, "Arming motors")
        self.gcs.heartbeat_now()
        return True, None

    def disarm(self, reason: str = "", force: bool = True) -> tuple[bool, str | None]:
        if not self.armed:
            return True, None
        if not force and not self.land_complete:
            why = "Disarm: vehicle is flying (force with 21196)"
            self.statustext(SEV_WARNING, why)
            return False, why
        self.armed = False
        self.logger.armed(self, False, force and not self.land_complete)
        self.land_complete = True          # as ArduCopter: disarmed means landed
        self.cascade.stop()
        self._save_learned_hover()         # AP_MotorsMulticopter::save_params_on_disarm
        for mode in self.modes.values():   # Copter's disarm: AUTOTUNE saves its gains or forgets its tune
            mode.disarmed(self, mode is self.mode)
        self.statustext(SEV_INFO, "Disarming motors" + (f": {reason}" if reason else ""))
        self.gcs.heartbeat_now()
        return True, None

    # --- modes ------------------------------------------------------------------
    def set_mode(self, number: int) -> tuple[bool, str | None]:
        mode = self.modes.get(number)
        if mode is None:
            name = ARDUCOPTER_MODES.get(number)
            # AP_Vehicle::notify_no_such_mode for numbers ArduCopter SITL has no mode for (AUTOROTATE is helicopters')
            why = f"Mode {name} ({number}) is not available in xquad-sitl yet" if name and number != 26 \
                else f"No such mode {number}"
            self.statustext(SEV_WARNING, why)
            return False, why
        if mode is self.mode:
            return True, None
        if not self.est.valid or (mode.requires_position and not self.position_ok):
            why = f"Mode change to {mode.name} failed: requires position"     # ArduCopter's Copter::set_mode
            self.statustext(SEV_WARNING, why)
            return False, why
        reason = mode.enter(self)
        if reason is not None:
            # Copter::set_mode: a mode whose init fails says why if it does ("" : silent), then
            # "Mode change to X failed: init failed"
            if reason:
                self.statustext(SEV_WARNING, reason)
            if mode.init_failure_is_final:
                return False, reason
            failed = f"Mode change to {mode.name} failed: init failed"
            self.statustext(SEV_WARNING, failed)
            return False, reason or failed
        self._switch_to(mode)
        self.statustext(SEV_INFO, f"Mode {mode.name}")
        self.gcs.heartbeat_now()
        # as ArduCopter: any mode change during a breach may be someone flying back, so give them 10 s
        self.fence.manual_recovery_start(self.time_us)
        return True, None

    def _switch_to(self, mode: Mode) -> None:
        """The mode entered (its ``enter`` done) takes over: the old one exits (ArduCopter's exit_mode)."""
        self.mode.exit(self)
        self.mode = mode
        self.logger.mode(self)

    def takeoff(self, alt_above_home: float) -> tuple[bool, str | None]:
        if self.mode is not self.guided:
            why = f"Takeoff: needs GUIDED (in {self.mode.name})"
            self.statustext(SEV_WARNING, why)
            return False, why
        refused = self.guided.start_takeoff(self, alt_above_home)
        if refused:
            self.statustext(SEV_WARNING, refused)
            return False, refused
        return True, None

    def goto(self, pos_ned: tuple[float, float, float], yaw: float | None = None) -> str | None:
        """GUIDED position target, flown along a WPNAV-shaped path; returns why it was refused (outside the fence)."""
        return self.guided.set_position(self, pos_ned, yaw)

    def set_servo(self, channel: int, pwm: int) -> str | None:
        """DO_SET_SERVO: drive output ``channel`` (1-based) at ``pwm`` [us]; returns why refused."""
        if not MOTORS < channel <= SERVO_CHANNELS:
            return f"servo {channel}: outputs 1-{MOTORS} are the motors, {MOTORS + 1}-{SERVO_CHANNELS} are free"
        if not 0 <= pwm <= 65535:
            return f"servo {channel}: PWM {pwm} out of range"
        self.servo_pwm[channel - 1] = pwm
        return None

    def set_relay(self, instance: int, on: bool) -> str | None:
        """DO_SET_RELAY: switch relay ``instance`` (0-based); returns why refused."""
        if not 0 <= instance < RELAYS:
            return f"relay {instance}: there are relays 0-{RELAYS - 1}"
        self.relays[instance] = on
        return None

    def repeat_servo(self, channel: int, pwm: int, cycles: int, cycle_time_s: float) -> str | None:
        """DO_REPEAT_SERVO (AP_ServoRelayEvents::do_repeat_servo); returns why refused."""
        why = self.set_servo(channel, pwm)
        if why:
            return why
        self.servo_events.start("servo", channel, pwm, cycles, int(cycle_time_s * 1e6))
        self.servo_events.update(self, self.time_us)
        return None

    def repeat_relay(self, instance: int, cycles: int, cycle_time_s: float) -> str | None:
        """DO_REPEAT_RELAY (AP_ServoRelayEvents::do_repeat_relay); returns why refused."""
        if not 0 <= instance < RELAYS:
            return f"relay {instance}: there are relays 0-{RELAYS - 1}"
        self.servo_events.start("relay", instance, 0, cycles, int(cycle_time_s * 1e6))
        self.servo_events.update(self, self.time_us)
        return None

    def rtl_destination(self) -> tuple[tuple[float, float], float, str]:
        """Where RTL returns: ((north, east) from the origin [m], altitude of the rally point above home [m], 0 for
        home, and a name), as ArduPilot's calc_best_rally_or_home_location."""
        hn, he, hd = self.home_ned
        x, y = self.est.x, self.est.y
        limit_m = self.params["RALLY_LIMIT_KM"] * 1000.0
        best = None
        for item in self.missions.items[RALLY]:
            n, e, d = position_ned(item, self.origin, self.home, self.home_ned, (x, y))
            alt = hd - d
            if limit_m > 0.0 and math.hypot(n - hn, e - he) > limit_m:
                continue                                  # too far from home to be meant for this flight
            distance = math.hypot(n - x, e - y)
            if best is None or distance < best[0]:
                best = (distance, (n, e), alt, f"rally point {item.seq + 1}")
        if best is not None and (not self.params["RALLY_INCL_HOME"] or best[0] < math.hypot(hn - x, he - y)):
            return best[1], best[2], best[3]
        return (hn, he), 0.0, "home"

    def fence_refuses(self, pos_ned: tuple[float, float, float]) -> str | None:
        """Why a GUIDED destination (local NED from the origin) is refused: outside an active fence."""
        hn, he, hd = self.home_ned
        n, e, d = pos_ned
        if self.fence.destination_allowed(n - hn, e - he, hd - d, n, e):
            return None
        return "Guided target outside the fence"

    def start_in_flight(self, readings: SensorReadings, pos_ned: tuple[float, float, float], yaw: float) -> None:
        """A test set-up (the paper's experiment): the vehicle is already where ``readings`` put it -- the
        estimate taken from them, in flight unless on the ground -- armed, and holding ``pos_ned``."""
        fast = self.fast
        if self.est.update(readings) and fast.g[core.G_EKF_TYPE] != core.EKF_TYPE_SIM:
            core.nav_converged(fast.f, fast.g, fast.readings(flat_readings(readings)))     # (the filter converged)
            self.est.take(readings.time_us)
        self.land_complete = pos_ned[2] >= 0.0
        self.arm(force=True)
        self.set_position_target(pos_ned, yaw)

    def set_position_target(self, pos_ned: tuple[float, float, float], yaw: float,
                            vel_ff_ned: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> None:
        """Give the controller a raw position target (no path shaping), as the paper's experiment does."""
        values = (*pos_ned, yaw, *vel_ff_ned)
        if not all(math.isfinite(v) for v in values):
            raise ValueError(f"position target must be finite, got {values!r}")
        if self.mode is not self.guided:
            self.guided.enter(self)
            self._switch_to(self.guided)
        p, v = pos_ned, vel_ff_ned
        self.guided.set_raw(self, (float(p[0]), float(p[1]), float(p[2])), float(yaw),
                            (float(v[0]), float(v[1]), float(v[2])))

    @property
    def pos_target(self) -> tuple[float, float, float]:
        return self.targets.pos_ned

    @property
    def yaw_target(self) -> float:
        return self.targets.yaw

    def set_home(self, location: Location) -> None:
        self.home = location
        self.home_ned = global_to_ned(self.origin, location.lat_deg, location.lon_deg, location.alt_amsl)
        self.statustext(SEV_INFO, f"Home set to {location.lat_deg:.7f} {location.lon_deg:.7f} "
                                  f"{location.alt_amsl:.2f} m")

    # --- the command facade (interfaces.VehicleCommands): what the link layer asks of the modes ---------
    def guided_position(self, pos_ned: tuple[float, float, float], yaw: float | None = None,
                        yaw_rate: float | None = None,
                        vel_ned: tuple[float, float, float] | None = None) -> str | None:
        """GUIDED's position target (with ``vel_ned``: a moving one); why it is refused, or None."""
        return self.guided.set_position(self, pos_ned, yaw, yaw_rate, vel_ned=vel_ned)

    def guided_velocity(self, vel_ned: tuple[float, float, float] | None,
                        accel_ned: tuple[float, float, float] | None = None, yaw: float | None = None,
                        yaw_rate: float | None = None) -> None:
        """GUIDED's velocity (and acceleration) target."""
        self.guided.set_velocity(self, vel_ned, accel_ned, yaw, yaw_rate)

    def set_attitude_target(self, roll: float, pitch: float, yaw: float, climb_rate: float,
                            body_rates: tuple[float, float, float] | None = None) -> None:
        """SET_ATTITUDE_TARGET for the current mode, which accepts attitude targets (GUIDED, GUIDED_NOGPS)."""
        mode = self.mode
        assert isinstance(mode, Guided), "attitude targets in a mode that takes none"
        mode.set_attitude(self, roll, pitch, yaw, climb_rate, body_rates)

    def set_yaw_target(self, yaw: float, rate: float = 0.0) -> None:
        """CONDITION_YAW for the current mode (ignored by a mode without yaw targets)."""
        self.mode.set_yaw(self, yaw, rate)

    def set_roi_target(self, roi_ne: tuple[float, float] | None) -> None:
        """DO_SET_ROI_LOCATION (None: DO_SET_ROI_NONE) for the current mode."""
        self.mode.set_roi(self, roi_ne)

    def mission_start(self, first: int | None = None) -> None:
        """AUTO (re)starts its mission, at ``first`` or the current item (the vehicle is in AUTO)."""
        self.auto.start(self, first)

    def mission_restart_at(self, seq: int) -> None:
        """MISSION_SET_CURRENT in a started AUTO: fly from ``seq`` (else only the current item moves)."""
        self.missions.current = seq
        if self.mode is self.auto and self.auto.started:
            self.auto.start(self, seq)

    def motor_test_start(self, seq: int, kind: int, value: int, timeout_s: float, count: int) -> bool:
        """MAV_CMD_DO_MOTOR_TEST (Copter::mavlink_motor_test_start): True if it started."""
        return self.motor_test.start(self, seq, kind, value, timeout_s, count)

    def aux_function(self, function: int, pos: int) -> bool:
        """MAV_CMD_DO_AUX_FUNCTION: an RCn_OPTION function at a switch position, as an RC switch would."""
        return rc_aux.run(self, function, pos)

    def pause(self) -> bool:
        """DO_PAUSE_CONTINUE 0: True if the current mode stopped to hold."""
        return self.mode.pause(self)

    def resume(self) -> bool:
        """DO_PAUSE_CONTINUE 1: True if a paused movement goes on."""
        return self.mode.resume(self)

    def landed_state(self) -> int:
        """MAV_LANDED_STATE, as the current mode says."""
        return self.mode.landed_state(self)

    def mission_item_reached(self, seq: int) -> None:
        """AUTO reached mission item ``seq``: MISSION_ITEM_REACHED and MISSION_CURRENT to every link."""
        self.gcs.mission_item_reached(seq)

    def request_reboot(self) -> None:
        self.reboot_requested = True

    # --- main loop ----------------------------------------------------------------
    def update(self, readings: SensorReadings) -> ActuatorCommands:
        self._start_period(readings.time_us, readings.rc_pwm)
        if not self.est.update(readings) and not self.est.valid:
            self._run_tasks(controls=True)
            return ActuatorCommands(readings.time_us, STOPPED, False)
        self._initialise_yaw()
        self._run_tasks(controls=True)
        return ActuatorCommands(readings.time_us, self.cascade.rotor_speed, self.motors_armed())

    def _start_period(self, time_us: int, rc_pwm: tuple[int, ...]) -> None:
        """A loop period begins: parameters changed since the last one applied, the clock, an RC frame."""
        self.apply_pending_params()
        self.time_us = time_us
        if rc_pwm:
            self.rc.receive(rc_pwm, time_us)

    def _initialise_yaw(self) -> None:
        """The heading target taken from the first valid estimate (and the position held there)."""
        if not self._yaw_initialised:
            self._yaw_initialised = True
            self.targets.hold((self.est.x, self.est.y, self.est.z), self.est.yaw)
            self.guided.target_pos = self.targets.pos_ned

    def _run_tasks(self, controls: bool) -> bool:
        """The loop period's due tasks in table order: those before the control loops, then the mode's
        targets prepared for the control loops (CORE_TASKS, last in the table), then -- with ``controls``, or
        during a motor test -- those too.  Returns True when the control loops are left to the caller (the
        flight core)."""
        sched = self.scheduler
        sched.tick(skip=CORE_TASKS)
        self.cascade.prepare(self._motors_active())
        if controls or self.motor_test.active:
            sched.run_due(CORE_TASKS, sched.ticks - 1)
            return False
        return True

    # --- the compiled flight core's quiet loop periods ---------------------------------------------------
    def quiet_ticks(self, limit: int) -> int:
        """How many of the next loop periods (at most ``limit``) are quiet: only the estimate and the
        control loops have work, which the flight core can run (:func:`autopilot.core.fast_tick`)
        with exactly the arithmetic of the tasks; every other task is not due or has nothing to do."""
        if (limit <= 0 or self.motor_test.active or not self.est.valid or not self._yaw_initialised
                or self.params.version != self._params_version or self.persistence.busy
                or self.reboot_requested):
            return 0
        idle, until, watch = self._idle_tasks()
        quiet = self.scheduler.quiet_ticks(CORE_TASKS | IDLE_TASKS | idle, limit)
        if quiet:
            period = self.scheduler.period_us
            until = min(until, self.gcs.quiet_until_us())
            idle_for = (until - self.time_us + period - 1) // period - 1
            quiet = min(quiet, max(0, idle_for))
        fast = self.fast
        # the flight core stops before a land-detector period in which it would see touchdown, and before a
        # SmartRTL period that would record a breadcrumb
        g = fast.g
        g[core.G_LAND_WATCH] = 1.0 if watch else 0.0
        crumbs = quiet and self._breadcrumb_watch
        g[core.G_SRTL_WATCH] = 1.0 if crumbs else 0.0
        if crumbs:
            g[core.G_SRTL_ACCURACY] = self.params["SRTL_ACCURACY"]
            fast.configure(core.G_SRTL_LAST, self.breadcrumbs.points[-1])
        # and flies the mode's path or descent at the mode task's turns, if that is all the mode would do
        path = self._core_path if quiet else None
        self._core_path = path
        if path is None:
            g[core.G_PATH] = core.PATH_NONE
        elif isinstance(path, Descent):
            g[core.G_PATH] = core.PATH_DESCENT
            high, low_alt, slow = descent_speeds(self.params)
            g[core.G_DESCENT_HOME_D], g[core.G_DESCENT_LOW_ALT] = self.home_ned[2], low_alt
            g[core.G_DESCENT_HIGH], g[core.G_DESCENT_SLOW] = high, slow
        else:
            g[core.G_PATH] = core.PATH_LINE
            fast.set(core.PATH0, path.q)
        return quiet

    def _idle_tasks(self) -> tuple[frozenset[str], int, bool]:
        """The tasks that would do nothing in the loop periods to come (while only the flight core runs),
        until when [us] at most, and whether the flight core must watch for the land detector's trigger."""
        until = NEVER_US
        self._breadcrumb_watch = False
        if not self._mode_task_idle():
            return frozenset(), until, False      # the mode task every 10 ms: no slower task is due before it
        if self._core_path is None and self.est.valid:
            until = self.mode.quiet_until_us(self)     # (a hold that ends)
        idle = {"mode"}
        rc = self.rc
        if rc.receiver_us is not None:              # (until the receiver would time out)
            until = min(until, rc.receiver_us + RADIO_TIMEOUT_US)
        watch = False
        if self._land_timer == 0.0:
            idle.add("land_detector")             # not flying: nothing; flying: nothing until it sees touchdown
            watch = self.flying
        if not self.fence.enabled and self._fence_plan_version == self.missions.version:
            idle.add("fence")
        # SmartRTL's recording does nothing until the vehicle is SRTL_ACCURACY from the last point: the flight
        # core watches for that (else it records nothing at all)
        idle.add("smart_rtl")
        self._breadcrumb_watch = (self.armed and not self.land_complete and self.mode is not self.modes[SMART_RTL]
                                  and self.breadcrumbs.recording)
        if self.breadcrumbs.cleanup is None:
            idle.add("smart_rtl_cleanup")
        if self.servo_events.idle:
            idle.add("servo_relay_events")
        return frozenset(idle), until, watch

    def _mode_task_idle(self) -> bool:
        """_task_mode would change nothing -- or only advance the mode's path, which the flight core can do
        (Mode.core_path, kept in ``_core_path``): no RC override to expire, the mode switch where it was acted
        on, the aux switches too, and a mode whose run writes what is there (Mode.quiet) or flies a path."""
        self._core_path = path = None
        if self.est.valid and not self.mode.quiet(self):
            path = self.mode.core_path(self)
            if path is None:
                return False
        rc = self.rc
        if any(rc.override_pwm):
            return False
        position = self._mode_switch_position()
        if position is not None and self._mode_switch.position != position:
            return False
        if not rc_aux.quiet(self):
            return False
        self._core_path = path
        return True

    @property
    def fast(self) -> core.FastLoop:
        """The 400 Hz path's state and configuration arrays (the estimate, the control loops, the mixer)."""
        return self.cascade.fast

    def update_sensed(self, time_us: int, rc_pwm: tuple[int, ...]) -> bool:
        """:meth:`update` for a loop period whose readings the flight core has already turned into the
        estimate (in :attr:`fast`): every due task but the control loops (CORE_TASKS), which the core runs next
        (True) with the cascade's targets prepared -- or which this ran too (False: a motor test drives
        the motors)."""
        self._start_period(time_us, rc_pwm)
        self.est.take(time_us)
        self._initialise_yaw()
        return self._run_tasks(controls=False)

    def run_control_tasks(self) -> None:
        """The control loops of a loop period :meth:`update_sensed` left to its caller, run as tasks."""
        self.scheduler.run_due(CORE_TASKS, self.scheduler.ticks - 1)

    def rc_frame(self, frame: tuple[int, ...], time_us: int) -> None:
        """An RC receiver frame that arrived at ``time_us`` (at or before the firmware's time): the one a run
        of quiet loop periods took last, delivered before the next period the firmware runs."""
        self.rc.receive(frame, time_us)

    def core_done(self, ticks: int) -> None:
        """After the flight core ran the control loops of the last loop period and ``ticks`` quiet
        ones after it (:meth:`quiet_ticks`): the clock moved on, the estimate shown."""
        if not ticks:
            return
        self.scheduler.ticks += ticks
        self.time_us += ticks * self.scheduler.period_us
        self.est.take(self.time_us)
        if self._core_path is not None:
            self._take_core_path()
        if self.fast.g[core.G_ACTIVE] == 0.0:
            self._motors_active()       # the tasks' resets, redone with the last estimate as each period did

    def _take_core_path(self) -> None:
        """The mode's path as the flight core left it, and the targets it gave (:meth:`quiet_ticks`)."""
        path, self._core_path = self._core_path, None
        fast = self.fast
        t = self.targets
        if isinstance(path, Descent):
            t.pos_ned = (t.pos_ned[0], t.pos_ned[1], fast.settings(core.G_POS_T + 2, core.G_POS_T + 3)[0])
            t.vel_ned = (0.0, 0.0, fast.settings(core.G_VEL_FF + 2, core.G_VEL_FF + 3)[0])
            return
        assert path is not None, "no path was flown in the core"
        q = path.q
        q[:] = fast.values(core.PATH0, core.PATH0 + core.PATH_LEN)
        t.pos_ned = (q[core.Q_POS], q[core.Q_POS + 1], q[core.Q_POS + 2])
        t.vel_ned = (q[core.Q_VEL], q[core.Q_VEL + 1], q[core.Q_VEL + 2])
        t.accel_ne = (q[core.Q_ACCEL], q[core.Q_ACCEL + 1])

    def _task_functions(self) -> dict[str, Callable[[float], None]]:
        """The function of each task of :data:`TASKS` (each takes the task's period [s])."""
        return {"gcs_receive": self._task_gcs_receive, "mode": self._task_mode,
                "land_detector": self._task_land_detector, "fence": self._task_fence,
                "smart_rtl": self._task_smart_rtl, "smart_rtl_cleanup": self._task_smart_rtl_cleanup,
                "servo_relay_events": self._task_servo_relay_events, "vehicle": self._task_vehicle,
                "logger": self._task_logger, "gcs_send": self._task_gcs_send,
                "position_xy": self._task_position_xy, "altitude": self._task_altitude,
                "attitude": self._task_attitude, "rate": self._task_rate}

    def _task_gcs_receive(self, dt: float) -> None:
        self.gcs.receive()

    def _task_gcs_send(self, dt: float) -> None:
        self.persistence.poll()
        self.gcs.send()

    def _task_mode(self, dt: float) -> None:
        self.rc.update(self.time_us)
        self._read_mode_switch()
        self.aux_switches.update(self)
        if self.est.valid:
            self.mode.run(self, dt)

    def _boot_mode(self) -> Mode:
        """INITIAL_MODE if it can be entered without a position (ArduCopter's init_ardupilot: a mode that
        needs one fails there, the EKF not being ready at boot), else STABILIZE."""
        mode = self.modes.get(int(self.params["INITIAL_MODE"]))
        if mode is None or mode.requires_position:
            mode = self.modes[STABILIZE]
        return mode

    def reset_mode_switch(self) -> None:
        """RC_Channel::reset_mode_switch: the flight-mode switch's position is acted on again (once debounced)."""
        self._mode_switch.reset()

    def _mode_switch_position(self) -> int | None:
        """Where the flight-mode switch on FLTMODE_CH is (0-5), or None: no such channel, no RC input, or a
        PWM out of 900..2200."""
        channel = int(self.params["FLTMODE_CH"])
        if not channel or not self.rc.present():
            return None
        pwm = self.rc.pwm[channel - 1]
        if pwm <= 900 or pwm >= 2200:
            return None
        for i, top in enumerate(MODE_SWITCH_TOPS):
            if pwm <= top:
                return i
        return 5

    def _read_mode_switch(self) -> None:
        """The flight-mode switch on FLTMODE_CH (RC_Channel::read_mode_switch): a position held 200 ms that
        differs from the last one acted on selects FLTMODEn; the position at boot is acted on at once."""
        position = self._mode_switch_position()
        if position is None:
            return
        switch = self._mode_switch
        if switch.position is None:
            # ArduPilot reads the switch during boot (reset_mode_switch), before a ground station can talk;
            # here the first frame can come after a mode was set (a test harness): that mode then stays
            switch.position = position
            if self.mode is self._boot:
                self.set_mode(int(self.params[f"FLTMODE{position + 1}"]))
            return
        if switch.settled(position, self.time_us):
            self.set_mode(int(self.params[f"FLTMODE{position + 1}"]))

    def _motors_active(self) -> bool:
        """True when the cascade flies the vehicle; otherwise the motors are stopped or idling."""
        c = self.cascade
        if not self.armed or self.mode.motors_stopped(self):
            c.stop()
            return False
        if self.land_complete:
            c.reset()
            assert c.motors is not None, "the cascade is configured at construction"
            c.out = c.motors.idle()
            return False
        return True

    def _task_position_xy(self, dt: float) -> None:
        if self._motors_active():
            self.cascade.position_xy(dt)

    def _task_altitude(self, dt: float) -> None:
        if self._motors_active():
            self.cascade.altitude(dt)

    def _save_learned_hover(self) -> None:
        p = self.params
        value = round(self.cascade.throttle_hover, 4)
        if p["MOT_HOVER_LEARN"] == 2 and value != p["MOT_THST_HOVER"]:
            self.set_param_durably("MOT_THST_HOVER", p.spec("MOT_THST_HOVER").coerce(value), lambda error: None)

    def _task_attitude(self, dt: float) -> None:
        if self._motors_active():
            self.cascade.attitude_task(dt)

    def _task_rate(self, dt: float) -> None:
        if self.motor_test.active and self._motor_test_output():
            return
        if self._motors_active():
            self.cascade.rate(dt)

    def _motor_test_output(self) -> bool:
        """MAV_CMD_DO_MOTOR_TEST's PWM to the motors this loop (True), or the test just ended (False)."""
        pwm = self.motor_test.output(self)
        if pwm is None:
            self.cascade.stop()
            return False
        lo, hi = self.params["MOT_PWM_MIN"], self.params["MOT_PWM_MAX"]
        a1, a2, a3, a4 = (min(1.0, max(0.0, (v - lo) / (hi - lo))) if hi > lo else 0.0 for v in pwm[:4])
        w = self.params["MOT_OMEGA_MAX"]
        self.cascade.out = MixerOutput((a1 * w, a2 * w, a3 * w, a4 * w), False, False, 0, (a1, a2, a3, a4))
        return True

    def motors_armed(self) -> bool:
        """The motors are armed: the vehicle is, or a motor test runs (what the HEARTBEAT reports)."""
        return self.armed or self.motor_test.active

    def _task_land_detector(self, dt: float) -> None:
        """ArduCopter's land detector: thrust at its lower limit and no vertical motion for 1 s."""
        if not self.flying:
            self._land_timer = 0.0
            return
        c = self.cascade
        low_thrust = c.limit_thrust == -1 or c.throttle < 0.25 * c.throttle_hover
        still = abs(self.est.vz) < 0.5 and abs(self.est.vx) < 1.0 and abs(self.est.vy) < 1.0
        if low_thrust and still:
            self._land_timer += dt
            if self._land_timer >= LAND_DETECT_S:
                self.land_complete = True
                self._land_timer = 0.0
                self.logger.event(self, EV_LAND_COMPLETE)
                self.statustext(SEV_INFO, "Landed")
        else:
            self._land_timer = 0.0

    def _check_rc_failsafe(self) -> None:
        """ArduCopter's radio failsafe: RC seen, then no new input (receiver or override) or the throttle below
        FS_THR_VALUE."""
        p = self.params
        action = int(p["FS_THR_ENABLE"])
        if not action or not self.rc.ever_seen:
            self._rc_failsafe = False
            return
        throttle = self.rc.channel_pwm(p, int(p["RCMAP_THROTTLE"]))
        lost = self.rc.lost() or (self.rc.throttle_present(p) and throttle < p["FS_THR_VALUE"])
        if lost and not self._rc_failsafe:
            self._rc_failsafe = True
            self.statustext(SEV_CRITICAL, "Radio failsafe")
            if not self.armed:
                return
            if self.land_complete:
                self.disarm("radio failsafe")
            elif action == 2 and self.mode.number == ModeNumber.AUTO:
                pass                                            # continue the mission
            else:
                self._set_mode_or_land(*FS_THR_MODES.get(action, (RTL,)))
        elif not lost and self._rc_failsafe:
            self._rc_failsafe = False
            self.statustext(SEV_INFO, "Radio failsafe cleared")

    def _set_mode_or_land(self, *numbers: int) -> None:
        """A failsafe's mode change: the first of ``numbers`` that can be entered, else LAND (ArduCopter's
        set_mode_SmartRTL_or_RTL and friends)."""
        for number in numbers:
            if number != LAND and self.set_mode(number)[0]:
                return
        self.set_mode(LAND)

    def _check_battery_failsafe(self, dt: float) -> None:
        """ArduCopter's battery failsafe: warn, then BATT_FS_LOW_ACT / BATT_FS_CRT_ACT once per level."""
        b = self.battery
        level = b.check_failsafe(self.params, dt)
        if not level:
            return
        self.statustext(SEV_CRITICAL, f"Battery 1 is {LEVEL_NAMES[level]} {b.voltage:.2f}V used "
                                      f"{b.consumed_mah:.0f} mAh")
        action = int(self.params["BATT_FS_CRT_ACT" if level == CRITICAL else "BATT_FS_LOW_ACT"])
        if not self.armed or not action:
            return
        if self.land_complete or action == 5:
            self.disarm("battery failsafe")
        else:
            self._set_mode_or_land(*BATT_FS_MODES.get(action, (RTL,)))

    def _fence_synced(self) -> Fence:
        """The fence, with the zones of the stored FENCE plan (reloaded when the plan has changed)."""
        if self._fence_plan_version != self.missions.version:
            self._fence_plan_version = self.missions.version
            why = self.fence.load(self.missions.items[FENCE], self.origin)
            if why:
                self.statustext(SEV_WARNING, f"Fence: {why}")
        return self.fence

    def _task_fence(self, dt: float) -> None:
        """ArduCopter's fence_check: breaches are tracked armed or not (pre-arm needs them); acted on armed."""
        fence = self._fence_synced()
        if not fence.enabled or not self.est.valid:
            return
        hn, he, hd = self.home_ned
        est = self.est
        new = fence.check(est.x - hn, est.y - he, hd - est.z, est.x, est.y, self.time_us)
        if not new or not self.armed:
            return
        if not self.land_complete:
            self.statustext(SEV_CRITICAL, f"Fence breached: {kind_names(new)}")
        if fence.action == 0:
            return
        manual_idle = (self.mode.number == ModeNumber.STABILIZE and not self.rc.throttle_raised(self.params) and not self._rc_failsafe
                       and not fence.breaches & ALT_MAX)
        if self.land_complete or manual_idle:
            self.disarm("fence breach")
        elif fence.breach_distance(new) > GIVE_UP_DISTANCE:
            self._set_mode_or_land(LAND)
        else:
            self._set_mode_or_land(*FENCE_ACTION_MODES.get(fence.action, (RTL,)))

    def _task_smart_rtl(self, dt: float) -> None:
        """Keep the path flown while armed and flying (AP_SmartRTL's update, at 4 Hz here, 3 Hz there)."""
        if not self.armed or self.land_complete or not self.est.valid or self.mode is self.modes[SMART_RTL]:
            return
        p = self.params
        why = self.breadcrumbs.record((self.est.x, self.est.y, self.est.z), p["SRTL_ACCURACY"],
                                      int(p["SRTL_POINTS"]))
        if why:
            self.statustext(SEV_WARNING, why)

    def _task_smart_rtl_cleanup(self, dt: float) -> None:
        self.breadcrumbs.work()

    def _task_servo_relay_events(self, dt: float) -> None:
        self.servo_events.update(self, self.time_us)

    def _task_logger(self, dt: float) -> None:
        self.logger.update(self)

    def shutdown(self) -> None:
        """Before the process exits or the vehicle reboots: what the log buffered reaches its store."""
        self.logger.finish(self)

    def output_pwm(self) -> list[int]:
        """Outputs 1-16 [us]: the motors between MOT_PWM_MIN and MOT_PWM_MAX (disarmed: MOT_PWM_MIN), then
        the servos as DO_SET_SERVO left them."""
        lo, hi = self.params["MOT_PWM_MIN"], self.params["MOT_PWM_MAX"]
        motors = [int(round(lo + (hi - lo) * a)) for a in self.cascade.out.actuator]
        return motors + self.servo_pwm[len(motors):]

    def _filter_messages(self, events: tuple[float, ...]) -> None:
        """The navigation filter's news, as EKF3 tells it (``events``: FilterStatus.events' counts)."""
        seen = self._filter_events
        if events == seen:
            return
        self._filter_events = events
        if events[0] > seen[0]:
            self.statustext(SEV_INFO, "EKF3 IMU0 tilt alignment complete")
            self.statustext(SEV_INFO, "EKF3 IMU0 MAG0 initial yaw alignment complete")
        if events[1] > seen[1]:
            if seen[1] == 0:
                self.statustext(SEV_INFO, "EKF3 IMU0 origin set")
            self.statustext(SEV_INFO, "EKF3 IMU0 is using GPS")
        if events[2] > seen[2]:
            self.statustext(SEV_INFO, "EKF3 IMU0 has stopped aiding")

    @staticmethod
    def _ekf_over_threshold(thresh: float, vel: float, pos: float, mag: float) -> bool:
        """Copter::ekf_over_threshold: two of compass, velocity and position variances over FS_EKF_THRESH (the
        velocity over twice counts as two), or the position with one of them."""
        over = 1 if mag >= thresh else 0
        if vel >= 2.0 * thresh:
            over += 2
        elif vel >= thresh:
            over += 1
        return (pos >= thresh and over >= 1) or over >= 2

    def _check_ekf(self, check: tuple[bool, float, float, float, float]) -> None:
        """Copter::ekf_check at 10 Hz: 10 failed checks in a row (over the threshold, or no position) make the
        EKF failsafe; the count coming back down to 0 clears it.  ``check``: FilterStatus.check's answer."""
        if not self.ekf_ready:
            return
        thresh = self.params["FS_EKF_THRESH"]
        if not self.armed or thresh <= 0.0:
            if self._ekf_fail_count or self._ekf_bad or self._ekf_failsafe:
                self._ekf_fail_count = 0
                self._ekf_bad = False
                self._ekf_failsafe_off()
            return
        has_position, vel, pos, _, mag = check
        if self._ekf_over_threshold(thresh, vel, pos, mag) or not has_position:
            if not self._ekf_bad:
                self._ekf_fail_count += 1
                if self._ekf_fail_count >= EKF_CHECK_ITERATIONS_MAX:
                    self._ekf_fail_count = EKF_CHECK_ITERATIONS_MAX
                    self._ekf_bad = True
                    if self._ekf_warned_us is None or self.time_us - self._ekf_warned_us > EKF_CHECK_WARNING_US:
                        self.statustext(SEV_CRITICAL, "EKF variance")
                        self._ekf_warned_us = self.time_us
                    self._ekf_failsafe_event()
        elif self._ekf_fail_count > 0:
            self._ekf_fail_count -= 1
            if self._ekf_bad and self._ekf_fail_count == 0:
                self._ekf_bad = False
                self._ekf_failsafe_off()

    def _ekf_failsafe_event(self) -> None:
        """Copter::failsafe_ekf_event: FS_EKF_ACTION in a mode that needs a position (or every mode with 3)."""
        if self._ekf_failsafe:
            return
        self._ekf_failsafe = True
        if not self.armed:
            return
        action = int(self.params["FS_EKF_ACTION"])
        if self.mode.number == LAND:
            return                          # LAND lands without a position from now on (do_not_use_GPS)
        if action == FS_EKF_REPORT_ONLY or (not self.mode.requires_position and action != FS_EKF_LAND_ALWAYS):
            return
        if action == FS_EKF_ALTHOLD and not self._rc_failsafe and self.set_mode(ModeNumber.ALT_HOLD)[0]:
            pass
        else:
            self.set_mode(LAND)
        self._ekf_failsafe_acted = True
        self.statustext(SEV_CRITICAL, f"EKF Failsafe: changed to {self.mode.name} Mode")

    def _ekf_failsafe_off(self) -> None:
        if not self._ekf_failsafe:
            return
        self._ekf_failsafe = False
        if self._ekf_failsafe_acted:
            self._ekf_failsafe_acted = False
            self.statustext(SEV_CRITICAL, "EKF Failsafe Cleared")

    def _crash_check(self, dt: float) -> None:
        """Copter::crash_check: armed, not landed, in a mode that checks, the 1 Hz filtered acceleration under
        3 m/s^2 and the attitude 30 degrees from its target for 2 s: disarm."""
        e = self.est
        alpha = core.lowpass_alpha(1.0, dt)
        a = self._crash_accel
        acc = (a[0] + alpha * (e.ax - a[0]), a[1] + alpha * (e.ay - a[1]), a[2] + alpha * (e.az - a[2]))
        self._crash_accel = acc
        if self.armed and not self.land_complete and self.home_ned[2] - e.z > CRASH_CHECK_AIRBORNE_M:
            self._crash_airborne = True
        elif not self.armed or self.land_complete:
            self._crash_airborne = False
        if not self._crash_airborne or not self.params["FS_CRASH_CHECK"] or not self.mode.crash_check_enabled:
            # (ArduCopter's land_complete stays set until its takeoff is under way; this one's clears at the
            # takeoff command, so the check waits until the vehicle has left the ground)
            self._crash_s = 0.0
            return
        accel = math.sqrt(acc[0] ** 2 + acc[1] ** 2 + acc[2] ** 2)
        if accel >= CRASH_CHECK_ACCEL_MAX:
            self._crash_s = 0.0
            return
        # the lean's error: ArduCopter's attitude target turns towards a new heading at the slew rate, so its
        # error is the lean's; this controller's heading target is the mode's, reached the same way
        c = self.cascade.horizontal
        if abs(c.roll_target - e.roll) + abs(c.pitch_target - e.pitch) <= CRASH_CHECK_ANGLE_RAD:
            self._crash_s = 0.0                 # (the error is no more than that sum: no need to compute it)
            return
        error = math.degrees(attitude_error(c.roll_target, c.pitch_target, e.yaw, e.roll, e.pitch, e.yaw))
        if error <= CRASH_CHECK_ANGLE_DEG:
            self._crash_s = 0.0
            return
        self._crash_s += dt
        if self._crash_s >= CRASH_CHECK_TRIGGER_S:
            self.statustext(SEV_EMERGENCY, f"Crash: Disarming: AngErr={error:.0f}>{CRASH_CHECK_ANGLE_DEG:.0f}, "
                                           f"Accel={accel:.1f}<{CRASH_CHECK_ACCEL_MAX:.1f}")
            self.disarm()
            self._crash_s = 0.0

    def _task_vehicle(self, dt: float) -> None:
        events, check, voltage, current = self.est.status.vehicle_checks()
        self._filter_messages(events)
        self._check_ekf(check)
        self._crash_check(dt)
        self.battery.update(voltage, current, dt)
        self._check_battery_failsafe(dt)
        self._check_rc_failsafe()
        delay = self.params["DISARM_DELAY"]
        if self.armed and self.land_complete and delay > 0 and self.mode.auto_disarm:
            self._disarm_timer += dt
            if self._disarm_timer >= delay:
                self.disarm("auto-disarm after landing")
        else:
            self._disarm_timer = 0.0


def as_vehicle(fw: Firmware) -> tuple[Vehicle, LoggedVehicle, ModeVehicle]:
    """The firmware as the link layer, the logger and the modes see it (typed: mypy checks here that it
    satisfies the three protocols, member by member)."""
    return fw, fw, fw
