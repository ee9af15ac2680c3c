"""The emulated flight controller: ArduCopter's vehicle layer over the control cascade.

``Firmware.update(readings)`` is one main-loop iteration (400 Hz): it takes the
sensor readings, runs the due tasks of :data:`TASKS` in table order and
returns rotor speed commands.  It never reads a clock: time comes in the
readings and each task receives its own period ``dt``.  Parameter changes made
between two ``update`` calls take effect in the second.

Vehicle behaviour follows ArduCopter: arming with pre-arm checks, flight modes
by number (:mod:`autopilot.modes`), a land detector, auto-disarm, home, and a
MAVLink ground-station interface (:mod:`autopilot.mavlink`) on any number of
links that a HAL (the simulator) connects.  This module is ArduCopter's
Copter.cpp (the task table, the main loop), mode.cpp (set_mode) and the command
facade the link layer calls; the rest of the Copter class's files are
:mod:`autopilot.copter`'s modules, and the wake table that lets the flight core
run the quiet periods is :mod:`autopilot.copter.wake`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping

from autopilot import core, rc_aux
from autopilot.adsb import Adsb
from autopilot.battery import Battery
from autopilot.control import STOPPED, Cascade
from autopilot.copter.arming import Arming
from autopilot.copter.avoidance_adsb import CopterAvoidance
from autopilot.copter.crash_check import CrashCheck
from autopilot.copter.ekf_check import EkfCheck
from autopilot.copter.events import Failsafes
from autopilot.copter.fence import FenceCheck
from autopilot.copter.land_detector import LandDetector
from autopilot.copter.parameters import SavedState
from autopilot.copter.switches import ModeSwitch
from autopilot.copter.vehicle_checks import VehicleChecks
from autopilot.copter.wake import TELEMETRY_ENTRIES, WakeTable
from autopilot.core.checks import ekf_ready
from autopilot.core.motors import motor_pwm
from autopilot.estimator import Estimator, configure_filter
from autopilot.fence import Fence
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
    TrafficReceiver,
    TrafficReport,
    flat_readings,
)
from autopilot.interfaces import Vehicle
from autopilot.logger import LoggedVehicle, Logger
from autopilot.mavlink.gcs import GCS
from autopilot.mission import RALLY, MissionItem, MissionStore, position_ned
from autopilot.mixer import MixerOutput
from autopilot.modes.auto import Auto
from autopilot.modes.base import Mode, ModeVehicle
from autopilot.modes.guided import Guided, GuidedSub
from autopilot.modes.numbers import ARDUCOPTER_MODES, ModeNumber, ModeReason
from autopilot.modes.registry import make_modes
from autopilot.motor_test import MotorTest
from autopilot.params import ParameterRegistry, ParamSource
from autopilot.persistence import Done, Persistence
from autopilot.rc import RCInput
from autopilot.rc_aux import AuxSwitches
from autopilot.scheduler import Scheduler, Task
from autopilot.servo_events import ServoRelayEvents
from autopilot.severity import SEV_INFO, SEV_WARNING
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
    ("avoidance_adsb", 10),  # the ADS-B traffic heard, and its avoidance (idle with ADSB_TYPE and AVD_ENABLE 0)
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

#: the tasks the flight core runs in every loop period (autopilot/core/), the firmware's Python or not
CORE_TASKS = frozenset({"position_xy", "altitude", "attitude", "rate"})

STABILIZE, SMART_RTL = ModeNumber.STABILIZE, ModeNumber.SMART_RTL    # the boot mode's fallback; SmartRTL's recording
MOTORS, SERVO_CHANNELS, RELAYS = 4, 16, 6     # outputs 1-4 drive the motors; ArduPilot's relay count

#: the CMAC field, ArduPilot's usual SITL home
DEFAULT_HOME = Location(-35.363261, 149.165230, 584.0)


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
        self.saved = SavedState(self)
        self.boot_messages: list[str] = []
        self.saved.load_params()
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
        self.adsb = Adsb()                 # AP_ADSB: the traffic the ADS-B receiver hears
        self.traffic_receiver: TrafficReceiver | None = None    # the HAL's ADS-B receiver (None: no radio)
        # ArduCopter's files (autopilot/copter/): each one's state and checks
        self.arming = Arming(self)
        self.failsafes = Failsafes(self)
        self.ekf_check = EkfCheck(self)
        self.crash_check = CrashCheck(self)
        self.vehicle_checks = VehicleChecks(self)
        self.land_detector = LandDetector(self)
        self.mode_switch = ModeSwitch(self)
        self.avoidance = CopterAvoidance(self)
        self.wake = WakeTable(self, CORE_TASKS)
        self._ekf_ready = -1                 # the parameters' version ekf_ready was last found true with
        self.mode_reason = int(ModeReason.UNKNOWN)
        self.mode = self.boot_mode = self._boot_mode()
        self.cascade.vertical.use_pilot_speeds(self.mode.pilot_climb)
        self.armed = False
        self.land_complete = True
        self.time_us = 0
        self.reboot_requested = False
        self.yaw_initialised = False       # heading target taken from the first valid readings
        self.rounds = 0                 # loop periods the firmware's Python tasks ran in (the rest: the flight core's)
        self._location_key: tuple[float, float, float, Location] | None = None   # (location()'s last question)
        self._location = self.origin
        self._nav_override: dict[str, float] = {}
        self.events: list[tuple[int, int, str]] = []     # (time_us, severity, text), the STATUSTEXT history
        self.events_total = 0                              # STATUSTEXTs ever sent (the history keeps 200)
        self.logger = Logger(log_store)
        self.battery = Battery(self.cascade.fast)
        self.servo_pwm = [0] * SERVO_CHANNELS          # outputs 1..16 [us]; 1-4 are the motors (0 = not driven)
        self.relays = [False] * RELAYS
        self.servo_events = ServoRelayEvents()
        self.motor_test = MotorTest()
        self.fence = Fence()
        self.fence_check = FenceCheck(self, self.fence)
        self.breadcrumbs = Breadcrumbs()
        self.gcs = GCS(self)
        if key_storage is None and isinstance(self.storage, KeyStorage):
            key_storage = self.storage
        self.key_storage = key_storage
        self.saved.load_signing_key(signing_key)
        functions = self._task_functions()
        if set(functions) != {name for name, _ in TASKS}:
            raise ValueError(f"the task table and the task functions differ: {sorted(set(functions) ^ {n for n, _ in TASKS})}")
        self.scheduler = Scheduler(loop_rate_hz, [Task(name, rate, functions[name]) for name, rate in TASKS])
        self.wake.started()
        self.vehicle_checks.started(self.scheduler.divider("vehicle"), self.scheduler.dt("vehicle"))
        self.cascade.set_periods(self.scheduler)
        self.params_applied = -1        # the parameters' version the subsystems were last configured with
        # what a parameter change reconfigures: only the subsystems whose names changed (each callback runs
        # when a name it read the last time has changed); the modes and tasks read theirs when they run
        self._param_subscriptions = [self.params.subscribe(self._configure_cascade),
                                     self.params.subscribe(self._configure_filter),
                                     self.params.subscribe(self.fence.configure),
                                     self.params.subscribe(self.saved.follow_point_totals),
                                     *self.gcs.param_subscriptions()]
        self.apply_param_changes()
        self.targets.hold((0.0, 0.0, 0.0), 0.0)

    # --- parameters, plans and the signing key, kept durably (copter/parameters.py) --------------------
    def save_params(self, done: Done | None = None) -> None:
        self.saved.save_params(done)

    def param_pending(self, name: str) -> bool:
        return self.saved.param_pending(name)

    def set_param_durably(self, name: str, value: float | int, done: Done) -> None:
        """Apply ``name = value`` (already validated) at once and save it; ``done(error)`` runs after, with
        None once it is durable, or why it was not saved (memory then back to the disk's value)."""
        self.saved.set_params_durably({name: value}, done)

    def set_params_durably(self, values: Mapping[str, float | int], done: Done) -> None:
        self.saved.set_params_durably(values, done)

    def setup_signing(self, key: bytes, timestamp: int) -> None:
        self.saved.setup_signing(key, timestamp)

    def save_signing_key(self) -> None:
        self.saved.save_signing_key()

    def store_plans(self, plans: dict[int, list[MissionItem]], done: Done) -> None:
        self.saved.store_plans(plans, done)

    def apply_pending_params(self) -> None:
        """Parameter changes since the last loop period applied now (before a flight core's estimate)."""
        if self.params.version != self.params_applied:
            self.apply_param_changes()

    def apply_param_changes(self) -> None:
        """Reconfigure the subsystems whose parameters changed since the last call (all of them at the first)."""
        self.params_applied = self.params.version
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
        fast = self.fast
        ready = bool(ekf_ready(fast.f, fast.g, self.est.valid, self.params["SIM_EKF_DELAY"] * 1e6, self.time_us))
        self._ekf_ready = version if ready else -1
        return ready

    @property
    def position_ok(self) -> bool:
        """An absolute horizontal position to fly on (ArduCopter's position_ok: the EKF's, not in failsafe)."""
        return self.ekf_ready and self.est.status.has_position() and not self.ekf_check.failsafe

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

    def nav_goal_ned(self) -> tuple[float, float, float] | None:
        """Where the current mode is going (its waypoint, or its path's end; None: a circle has no end, nor a
        hold)."""
        return self.mode.wp_ned(self) or self.mode.path_end()

    def nav_distance(self) -> float:
        """Horizontal distance [m] to where the current mode is going (or to its target)."""
        goal = self.nav_goal_ned()
        if goal is None:                                                   # a circle has no end: its target
            goal = self.targets.pos_ned
        return math.hypot(goal[0] - self.est.x, goal[1] - self.est.y)

    def specific_force(self) -> tuple[float, float, float]:
        """The IMU's last specific-force reading [m/s^2], body frame."""
        return self.est.accel_frd

    # --- arming (copter/arming.py) -----------------------------------------------
    def prearm_failure(self) -> str | None:
        """Why arming would fail now, in the current mode (None: it would succeed)."""
        return self.arming.prearm_failure()

    def arm(self, force: bool = False) -> tuple[bool, str | None]:
        """Arm the motors; returns (armed, reason refused)."""
        return self.arming.arm(force)

    def disarm(self, reason: str = "", force: bool = True) -> tuple[bool, str | None]:
        return self.arming.disarm(reason, force)

    # --- modes ------------------------------------------------------------------
    def set_mode(self, number: int, reason: int = ModeReason.UNKNOWN) -> tuple[bool, str | None]:
        """Enter mode ``number`` (``reason``: ModeReason, logged and kept in :attr:`mode_reason`); returns
        (entered, why not)."""
        mode = self.modes.get(number)
        if mode is None:
            name = ARDUCOPTER_MODES.get(number)
            # AP_Vehicle::notify_no_such_mode for numbers ArduCopter SITL has no mode for (AUTOROTATE is helicopters')
            why = f"Mode {name} ({number}) is not available in xquad-sitl yet" if name and number != 26 \
                else f"No such mode {number}"
            self.statustext(SEV_WARNING, why)
            return False, why
        if mode is self.mode:
            self.mode_reason = int(reason)    # (ArduCopter's set_mode: already in it, the reason taken)
            return True, None
        if not self.est.valid or (mode.requires_position and not self.position_ok):
            why = f"Mode change to {mode.name} failed: requires position"     # ArduCopter's Copter::set_mode
            self.statustext(SEV_WARNING, why)
            return False, why
        refused = mode.enter(self)
        if refused is not None:
            # Copter::set_mode: a mode whose init fails says why if it does ("" : silent), then
            # "Mode change to X failed: init failed"
            if refused:
                self.statustext(SEV_WARNING, refused)
            if mode.init_failure_is_final:
                return False, refused
            failed = f"Mode change to {mode.name} failed: init failed"
            self.statustext(SEV_WARNING, failed)
            return False, refused or failed
        self._switch_to(mode, reason)
        self.gcs.heartbeat_now()          # (the heartbeat tells it: ArduCopter's set_mode sends no text)
        # as ArduCopter: any mode change during a breach may be someone flying back, so give them 10 s
        self.fence.manual_recovery_start(self.time_us)
        return True, None

    def _switch_to(self, mode: Mode, reason: int = ModeReason.UNKNOWN) -> None:
        """The mode entered (its ``enter`` done) takes over: the old one exits (ArduCopter's exit_mode)."""
        self.mode.exit(self)
        self.mode = mode
        self.mode_reason = int(reason)
        self.cascade.vertical.use_pilot_speeds(mode.pilot_climb)
        self.logger.mode(self, int(reason))

    def takeoff(self, alt_above_home: float) -> tuple[bool, str | None]:
        """GUIDED's takeoff; returns (started, why not) -- the reason for the caller only: ArduCopter's
        do_user_takeoff refuses without a text (the COMMAND_ACK's FAILED says it)."""
        if self.mode is not self.guided:
            return False, f"Takeoff: needs GUIDED (in {self.mode.name})"
        refused = self.guided.start_takeoff(self, alt_above_home)
        if refused:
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

    @property
    def radio_failsafe(self) -> bool:
        return self.failsafes.radio

    def fence_zones(self) -> Fence:
        """The fence, with the zones of the stored FENCE plan."""
        return self.fence_check.zones()

    def fence_refuses(self, pos_ned: tuple[float, float, float]) -> str | None:
        """Why a GUIDED destination (local NED from the origin) is refused: outside an active fence."""
        return self.fence_check.refuses(pos_ned)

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
        self.missions.home_written = True
        self.home_ned = global_to_ned(self.origin, location.lat_deg, location.lon_deg, location.alt_amsl)
        self.statustext(SEV_INFO, f"Home set to {location.lat_deg:.7f} {location.lon_deg:.7f} "
                                  f"{location.alt_amsl:.2f} m")

    # --- the command facade (interfaces.VehicleCommands): what the link layer asks of the modes ---------
    def guided_position(self, pos_ned: tuple[float, float, float], yaw: float | None = None,
                        yaw_rate: float | None = None,
                        vel_ned: tuple[float, float, float] | None = None) -> str | None:
        """GUIDED's position target (with ``vel_ned``: a moving one); why it is refused, or None."""
        self.wake.mode_changed()
        return self.guided.set_position(self, pos_ned, yaw, yaw_rate, vel_ned=vel_ned)

    def guided_velocity(self, vel_ned: tuple[float, float, float] | None,
                        accel_ned: tuple[float, float, float] | None = None, yaw: float | None = None,
                        yaw_rate: float | None = None) -> None:
        """GUIDED's velocity (and acceleration) target."""
        self.guided_mode_velocity(self.guided, vel_ned, accel_ned, yaw, yaw_rate)

    def traffic_report(self, report: TrafficReport) -> None:
        """An aircraft an ADSB_VEHICLE reports, to AP_ADSB (kept only when ADSB_TYPE has the receiver on)."""
        self.adsb.handle_report(report, self.time_us, self.params)

    def guided_mode_velocity(self, mode: Guided, vel_ned: tuple[float, float, float] | None,
                             accel_ned: tuple[float, float, float] | None = None, yaw: float | None = None,
                             yaw_rate: float | None = None) -> None:
        """A velocity target of a mode built on GUIDED's controller: GUIDED's own, AVOID_ADSB's (avoidance's)."""
        self.wake.mode_changed()
        mode.set_velocity(self, vel_ned, accel_ned, yaw, yaw_rate)

    def set_attitude_target(self, roll: float, pitch: float, yaw: float, climb_rate: float,
                            body_rates: tuple[float, float, float] | None = None) -> None:
        """SET_ATTITUDE_TARGET for the current mode, which accepts attitude targets (GUIDED, GUIDED_NOGPS)."""
        self.wake.mode_changed()
        mode = self.mode
        assert isinstance(mode, Guided), "attitude targets in a mode that takes none"
        mode.set_attitude(self, roll, pitch, yaw, climb_rate, body_rates)

    def set_yaw_target(self, yaw: float, rate: float = 0.0) -> None:
        """CONDITION_YAW for the current mode (ignored by a mode without yaw targets)."""
        self.wake.mode_changed()
        self.mode.set_yaw(self, yaw, rate)

    def set_roi_target(self, roi_ne: tuple[float, float] | None) -> None:
        """DO_SET_ROI_LOCATION (None: DO_SET_ROI_NONE) for the current mode."""
        self.wake.mode_changed()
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
        """A loop period begins: parameters changed since the last one applied, the clock (and the signing
        timestamp with it), an RC frame."""
        self.apply_pending_params()
        self.time_us = time_us
        self.gcs.begin_period()
        if rc_pwm:
            self.rc.receive(rc_pwm, time_us)

    def _initialise_yaw(self) -> None:
        """The heading target taken from the first valid estimate (and the position held there)."""
        if not self.yaw_initialised:
            self.yaw_initialised = True
            self.targets.hold((self.est.x, self.est.y, self.est.z), self.est.yaw)
            self.guided.target_pos = self.targets.pos_ned

    def _run_tasks(self, controls: bool) -> bool:
        """The loop period's due tasks in table order: those before the control loops, then the mode's
        targets prepared for the control loops (CORE_TASKS, last in the table), then -- with ``controls``, or
        during a motor test -- those too.  Returns True when the control loops are left to the caller (the
        flight core)."""
        sched = self.scheduler
        self.rounds += 1
        sched.tick(skip=CORE_TASKS)
        cascade = self.cascade
        cascade.publish()
        # the period's streamed telemetry, where gcs_send stands: the mode's targets published, the mixer's
        # output the last period's (the flight core packs its quiet periods' itself)
        self.gcs.pack_streamed()
        cascade.set_active(self.motors_active())
        if controls or self.motor_test.active:
            sched.run_due(CORE_TASKS, sched.ticks - 1)
            return False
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

    def send_telemetry(self, time_us: int) -> None:
        """The loop period at ``time_us`` (sensed, its estimate made) whose only Python work is the GCS's timed
        sends (:meth:`autopilot.copter.wake.WakeTable.only_telemetry_due`): those, as its ``gcs_send`` would
        make them; the table's entries they change read again; the rest of the period is the flight core's."""
        last = self.time_us
        self.time_us = time_us
        if self.est.time_us != time_us:
            self.est.take(time_us)
        self.gcs.begin_period()
        self.rounds += 1
        try:
            self._task_gcs_send(0.0)             # (it takes no dt)
        finally:
            self.time_us = last
        self.wake.inputs_changed(TELEMETRY_ENTRIES)

    def run_control_tasks(self) -> None:
        """The control loops of a loop period :meth:`update_sensed` left to its caller, run as tasks."""
        self.scheduler.run_due(CORE_TASKS, self.scheduler.ticks - 1)

    def rc_frame(self, frame: tuple[int, ...], time_us: int) -> None:
        """An RC receiver frame that arrived at ``time_us`` (at or before the firmware's time): the one a run
        of quiet loop periods took last, delivered before the next period the firmware runs."""
        self.rc.receive(frame, time_us)

    def _task_functions(self) -> dict[str, Callable[[float], None]]:
        """The function of each task of :data:`TASKS` (each takes the task's period [s])."""
        return {"gcs_receive": self._task_gcs_receive, "mode": self._task_mode,
                "land_detector": self.land_detector.update, "fence": self._task_fence,
                "smart_rtl": self._task_smart_rtl, "smart_rtl_cleanup": self._task_smart_rtl_cleanup,
                "servo_relay_events": self._task_servo_relay_events, "vehicle": self._task_vehicle,
                "avoidance_adsb": self._task_avoidance_adsb, "logger": self._task_logger, "gcs_send": self._task_gcs_send,
                "position_xy": self._task_position_xy, "altitude": self._task_altitude,
                "attitude": self._task_attitude, "rate": self._task_rate}

    def _task_gcs_receive(self, dt: float) -> None:
        self.gcs.receive()

    def _task_gcs_send(self, dt: float) -> None:
        self.persistence.poll()
        self.gcs.send()

    def _task_mode(self, dt: float) -> None:
        self.rc.update(self.time_us)
        self.mode_switch.read()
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
        self.mode_switch.reset()

    def motors_active(self) -> bool:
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
        if self.motors_active():
            self.cascade.position_xy(dt)

    def _task_altitude(self, dt: float) -> None:
        if self.motors_active():
            self.cascade.altitude(dt)

    def _task_attitude(self, dt: float) -> None:
        if self.motors_active():
            self.cascade.attitude_task(dt)

    def _task_rate(self, dt: float) -> None:
        if self.motor_test.active and self._motor_test_output():
            return
        if self.motors_active():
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

    def _task_fence(self, dt: float) -> None:
        self.fence_check.update()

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

    def _task_avoidance_adsb(self, dt: float) -> None:
        if not self.avoidance.idle():
            self.avoidance.update()

    def _task_logger(self, dt: float) -> None:
        self.logger.update(self)

    def shutdown(self) -> None:
        """Before the process exits or the vehicle reboots: what the log buffered reaches its store."""
        self.logger.finish(self)

    def output_pwm(self, actuator: tuple[float, ...] | None = None) -> list[int]:
        """Outputs 1-16 [us]: the motors between MOT_PWM_MIN and MOT_PWM_MAX (disarmed: MOT_PWM_MIN) -- the
        mixer's outputs now, or ``actuator`` (0..1 each) -- then the servos as DO_SET_SERVO left them."""
        lo, hi = self.params["MOT_PWM_MIN"], self.params["MOT_PWM_MAX"]
        act = self.cascade.out.actuator if actuator is None else actuator
        motors = [int(round(motor_pwm(lo, hi, a))) for a in act]
        return motors + self.servo_pwm[len(motors):]

    def _task_vehicle(self, dt: float) -> None:
        """ArduCopter's 10 Hz checks (:class:`autopilot.copter.vehicle_checks.VehicleChecks`)."""
        self.vehicle_checks.run(dt)


def as_vehicle(fw: Firmware) -> tuple[Vehicle, LoggedVehicle, ModeVehicle]:
    """The firmware as the link layer, the logger and the modes see it (typed: mypy checks here that it
    satisfies the three protocols, member by member)."""
    return fw, fw, fw
