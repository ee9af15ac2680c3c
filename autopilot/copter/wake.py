"""The wake table (xquad-sitl's own, in ArduCopter's scheduler's place): when the firmware's Python is next
needed, and what the flight core does until then.

Every subsystem says from which loop period it next has work (:meth:`WakeTable.table`): a task's next turn
unless it is idle, a time (a hold that ends, an RC override that lapses, a Python-built message due), or
a threshold the flight core watches instead (the land detector's touchdown, SmartRTL's next breadcrumb, the end
of the mode's path), so the core stops where it is crossed.  The run before the first entry is the core's:
the estimate, the control loops, the streamed telemetry and -- while that is all its run would do -- the
mode's path and heading (:meth:`autopilot.modes.base.Mode.wake`).  Between runs, a message that only moves a
target or refreshes an input is taken without a round (:meth:`WakeTable.take_inputs`), and only the entries an
input changes are read again.  ``tests/test_wake.py`` flies the same flights woken every period and by this
table and compares them to the bit.
"""

from __future__ import annotations

from typing import Protocol

from autopilot import core, rc_aux
from autopilot.copter.avoidance_adsb import CopterAvoidance
from autopilot.copter.fence import FenceCheck
from autopilot.copter.land_detector import LandDetector
from autopilot.copter.switches import ModeSwitch
from autopilot.copter.vehicle import Copter
from autopilot.copter.vehicle_checks import VehicleChecks
from autopilot.mavlink.gcs import INPUT_MESSAGES
from autopilot.modes.base import IDLE, NEVER_US, RUN_NOW, ModeWake
from autopilot.modes.numbers import ModeNumber
from autopilot.navigation import AttitudeTarget, CoreProgram, Descent, TargetTrack, descent_speeds
from autopilot.rc import RADIO_TIMEOUT_US


class WakeVehicle(Copter, rc_aux.AuxVehicle, Protocol):
    """The vehicle as the wake table reads it: the Copter's files, and the state of some of them."""

    @property
    def avoidance(self) -> CopterAvoidance: ...
    @property
    def fence_check(self) -> FenceCheck: ...
    @property
    def land_detector(self) -> LandDetector: ...
    @property
    def mode_switch(self) -> ModeSwitch: ...
    @property
    def vehicle_checks(self) -> VehicleChecks: ...


#: the tasks whose work is their own entries' (:meth:`WakeTable._input_wakes`), not their turns
OWN_ENTRIES = frozenset({"gcs_receive", "gcs_send", "mode", "vehicle"})
#: the entries an input can change (:meth:`WakeTable._input_wakes`)
INPUT_ENTRIES = ("mode", "vehicle", "rc_receiver", "rc_override", "gcs")
#: those a target or a heartbeat taken between runs can change (not the vehicle task's: no RC input changed)
TARGET_ENTRIES = tuple(name for name in INPUT_ENTRIES if name != "vehicle")
#: those a receiver frame delivered between runs can change (the same frame again: only its time is news)
FRAME_ENTRIES = ("rc_receiver", "rc_override")
#: those the GCS's timed sends between runs change (Firmware.send_telemetry: the receiver's last frame
#: delivered, the sends made)
TELEMETRY_ENTRIES = ("rc_receiver", "rc_override", "gcs")


class WakeTable:
    def __init__(self, fw: WakeVehicle, core_tasks: frozenset[str]) -> None:
        self.fw = fw
        self.core_tasks = core_tasks    # the tasks the flight core runs in every loop period
        self.tick = 0                   # the first loop period that needs the firmware's tasks
        self.reason = "boot"            # whose entry of the table that is
        self._table: dict[str, int] | None = None    # the last plan's table
        self._mode_wake = IDLE          # the mode task's answer (_input_wakes)
        self._mode_divider = 1
        self._vehicle_divider = 1
        self._log_watch = False         # whether the flight core records the logger's turns
        self._turns: list[tuple[str, int]] = []   # (task, its divider) of the tasks whose turns are entries
        self.core_path: CoreProgram | None = None   # what the flight core flies for the mode
        self._core_yaw = False          # and whether it turns the mode's heading (ModeWake.yaw)
        self._breadcrumb_watch = False  # whether it watches for a breadcrumb to record
        self._land_watch = False        # or for the land detector's trigger
        self._mode_changes = 0          # the mode's targets changed by a command (a plan must read the mode again)

    def started(self) -> None:
        """The task table is up: each task's period (but the flight core's), in table order."""
        sched = self.fw.scheduler
        self._mode_divider = sched.divider("mode")
        self._vehicle_divider = sched.divider("vehicle")
        self.fw.fast.g[core.G_LOG_DIV] = sched.divider("logger")
        self._turns = [(task.name, sched.divider(task.name)) for task in sched.tasks
                       if task.name not in self.core_tasks and task.name not in OWN_ENTRIES]

    def mode_changed(self) -> None:
        """A command changed the mode's targets: the mode's entry is read again before the next run."""
        self._mode_changes += 1

    # --- the table ------------------------------------------------------------------------
    def table(self) -> dict[str, int]:
        """When each subsystem next needs the firmware's Python: the number of the loop period it first has
        work in, from the next one on (the next one: now).  Every entry is one subsystem's answer, so a
        wrong one shows by name."""
        fw = self.fw
        sched = fw.scheduler
        now = sched.ticks                      # the next loop period's number
        if fw.motor_test.active:
            return {"motor_test": now}
        if not fw.est.valid or not fw.yaw_initialised:
            return {"estimate": now}
        if fw.params.version != fw.params_applied:
            return {"parameters": now}
        if fw.reboot_requested:
            return {"reboot": now}
        table: dict[str, int] = {}
        idle = set()
        self._land_watch = False
        if fw.land_detector.timer_s == 0.0:
            idle.add("land_detector")             # not flying: nothing; flying: nothing until it sees touchdown
            self._land_watch = fw.flying
        if not fw.fence.enabled and fw.fence_check.synced:
            idle.add("fence")
        # SmartRTL's recording does nothing until the vehicle is SRTL_ACCURACY from the last point: the flight
        # core watches for that (else it records nothing at all)
        idle.add("smart_rtl")
        self._breadcrumb_watch = (fw.armed and not fw.land_complete and fw.mode.number != ModeNumber.SMART_RTL
                                  and fw.breadcrumbs.recording)
        if fw.breadcrumbs.cleanup is None:
            idle.add("smart_rtl_cleanup")
        if fw.servo_events.idle:
            idle.add("servo_relay_events")
        if fw.avoidance.idle():
            idle.add("avoidance_adsb")
        # the logger: its turns the flight core records while a log is open (the rows formatted after each
        # run), or nothing to do; a log to start or to finish is the firmware's, at its next turn
        records = fw.logger.core_records(fw)
        self._log_watch = bool(records)
        if records is not False:
            idle.add("logger")
        for name, divider in self._turns:
            if name not in idle:
                table[name] = now + (-now % divider)       # (the task's next turn)
        table.update(self._input_wakes(now))
        return table

    def _input_wakes(self, now: int, names: tuple[str, ...] = INPUT_ENTRIES) -> dict[str, int]:
        """The entries an input can change -- the mode's (its task, a hold that ends; its path and heading for
        the flight core), the vehicle task's (its turns, unless the flight core runs them:
        :meth:`autopilot.copter.vehicle_checks.VehicleChecks.core_runs`), the RC input's (a receiver going
        silent, an override lapsing) and the GCS's -- from loop period ``now`` on; only those of ``names``."""
        fw = self.fw
        period = fw.scheduler.period_us

        def at(time_us: int) -> int:
            """The first loop period (from ``now``) that starts at or after ``time_us``."""
            return max(now, -(-time_us // period))

        def turn(tick: int) -> int:
            """The mode task's first turn at or after loop period ``tick``."""
            return tick + (-tick % self._mode_divider)

        table: dict[str, int] = {}
        if "mode" in names:
            wake = self._mode_wake = self._mode_task_wake()
            if wake.at_us == 0:
                table["mode"] = turn(now)
            elif wake.at_us < NEVER_US:
                table["mode"] = turn(at(wake.at_us))                     # (a hold that ends, a target gone stale)
        if "vehicle" in names and not fw.vehicle_checks.core_runs():
            table["vehicle"] = now + (-now % self._vehicle_divider)   # (its next turn; else the core's turns)
        rc = fw.rc
        if "rc_receiver" in names and rc.receiver_us is not None:
            table["rc_receiver"] = at(rc.receiver_us + RADIO_TIMEOUT_US)      # (it would time out)
        if "rc_override" in names:
            expiries = [t for t, pwm in zip(rc.expires_us, rc.override_pwm) if pwm]
            if expiries:
                table["rc_override"] = at(min(expiries))                       # (an override would lapse)
        if "gcs" in names:
            until = fw.gcs.wake_us()
            table["gcs"] = now if until == 0 else at(until)
        return table

    def _mode_task_wake(self) -> ModeWake:
        """The mode task's answer: its next turn while the flight-mode switch or an aux switch has work (a
        position not yet acted on; an RC override's lapse is the table's own entry); else the mode's own
        (:meth:`autopilot.modes.base.Mode.wake`) -- or nothing, without a valid estimate (the task does not
        run the mode then)."""
        fw = self.fw
        if fw.mode_switch.moved() or not rc_aux.idle(fw):
            return RUN_NOW
        return fw.mode.wake(fw) if fw.est.valid else IDLE

    # --- the plan: the table read, the flight core set up ----------------------------------------------
    def plan(self) -> None:
        """After the firmware ran its tasks: the table read (:attr:`tick`, its first entry, and
        :attr:`reason`, whose it is) and the flight core set up for the periods before it -- the thresholds
        it watches and the mode's path and heading it flies."""
        table = self._table = self.table()
        self._apply(table)

    def _apply(self, table: dict[str, int]) -> None:
        """The table's first entry kept, and the flight core set up for the periods before it."""
        fw = self.fw
        reason = min(table, key=lambda name: table[name])
        self.tick, self.reason = table[reason], reason
        quiet = self.tick > fw.scheduler.ticks
        fast = fw.fast
        g = fast.g
        watched = quiet and self._land_watch
        g[core.G_LAND_WATCH] = 1.0 if watched else 0.0
        crumbs = quiet and self._breadcrumb_watch
        g[core.G_SRTL_WATCH] = 1.0 if crumbs else 0.0
        g[core.G_LOG_WATCH] = 1.0 if self._log_watch else 0.0
        if crumbs:
            g[core.G_SRTL_ACCURACY] = fw.params["SRTL_ACCURACY"]
            fast.configure(core.G_SRTL_LAST, fw.breadcrumbs.points[-1])
        # the mode's path or descent and its heading, flown at the mode task's turns, if that is all the mode
        # would do
        wake = self._mode_wake if quiet else RUN_NOW
        path = self.core_path = wake.path
        kind, goal, rate, roi = wake.yaw
        self._core_yaw = kind != core.YAW_KEEP
        g[core.G_YAW_PROGRAM], g[core.G_YAW_GOAL], g[core.G_YAW_SLEW] = kind, goal, rate
        g[core.G_ROI], g[core.G_ROI + 1] = roi
        if path is None:
            g[core.G_PATH] = core.PATH_NONE
        elif isinstance(path, TargetTrack):
            g[core.G_PATH] = core.PATH_POSVEL if path.posvel else core.PATH_VEL
            fast.set(core.PATH0, path.q)
        elif isinstance(path, AttitudeTarget):
            g[core.G_PATH] = core.PATH_ATTITUDE
            fast.set(core.PATH0, path.q)
        elif isinstance(path, Descent):
            g[core.G_PATH] = core.PATH_DESCENT
            high, low_alt, slow = descent_speeds(fw.params)
            g[core.G_DESCENT_HOME_D], g[core.G_DESCENT_LOW_ALT] = fw.home_ned[2], low_alt
            g[core.G_DESCENT_HIGH], g[core.G_DESCENT_SLOW] = high, slow
        else:
            g[core.G_PATH] = core.PATH_LINE
            fast.set(core.PATH0, path.q)

    def take_inputs(self, time_us: int) -> bool:
        """Between the flight core's runs, before loop period ``time_us`` (sensed, its estimate made): the
        messages that only move a target or refresh an input (:data:`autopilot.mavlink.gcs.INPUT_MESSAGES`),
        handled as the period's ``gcs_receive`` would, in order, as long as the next one is such a message --
        then the table read again, not a round of every task (a period whose only other Python work is the
        GCS's timed sends takes them as well: :meth:`only_telemetry_due`).  True when all input was taken; else
        the rest is the period's round's."""
        if self.needs_round() and not self.only_telemetry_due():
            return False
        fw = self.fw
        last = fw.time_us
        fw.time_us = time_us                 # (the handlers see the period they belong to, as in a round)
        if fw.est.time_us != time_us:
            fw.est.take(time_us)
        fw.gcs.begin_period()
        rc_before, overrides, changes = fw.rc.pwm, fw.rc.overrides, self._mode_changes
        try:
            done = fw.gcs.receive(INPUT_MESSAGES)
        finally:
            fw.time_us = last
        if self._table is None:
            self.plan()
        elif fw.rc.pwm != rc_before or fw.rc.overrides != overrides:
            self.inputs_changed()              # (the RC input: the radio failsafe's check is read again too)
        elif self._mode_changes != changes or fw.gcs.wake_us() == 0:
            # (only what an input changes is read again: the rest of the table stands; an override refreshed
            # with the same values leaves the plan as it was -- its earlier lapse a wake that finds nothing)
            self.inputs_changed(TARGET_ENTRIES)
        return done

    def inputs_changed(self, names: tuple[str, ...] = INPUT_ENTRIES) -> None:
        """Between the flight core's runs, an input changed (a message taken, a receiver frame delivered, the
        GCS's timed sends made): the entries it can change (``names``, of :data:`INPUT_ENTRIES`) read again,
        the rest of the table as it stands."""
        table = self._table
        if table is None:
            self.plan()
            return
        table = dict(table)
        for name in names:
            table.pop(name, None)
        table.update(self._input_wakes(self.fw.scheduler.ticks, names))
        self._table = table
        self._apply(table)

    def only_telemetry_due(self) -> bool:
        """The next loop period is the firmware's only for the GCS's timed sends -- messages built in Python
        that a stream has due (one asked for by SET_MESSAGE_INTERVAL; the default streams and the heartbeat
        are the flight core's), a disarmed vehicle's SYS_STATUS, the signing timestamp's save (the ``gcs``
        entry, with nothing waiting:
        :meth:`autopilot.mavlink.gcs.GCS.wake_us`) -- every other entry later: the sends alone
        (:meth:`autopilot.firmware.Firmware.send_telemetry`) are the period's Python; every other task of it
        would do nothing the flight core does not (the table's premise)."""
        fw = self.fw
        table, tick = self._table, self.tick
        if self.reason != "gcs" or table is None or fw.params.version != fw.params_applied:
            return False
        if any(at <= tick for name, at in table.items() if name != "gcs"):
            return False
        return fw.gcs.wake_us() != 0

    def frame_delivered(self) -> None:
        """Between runs, the receiver's last frame delivered (:meth:`autopilot.firmware.Firmware.rc_frame`): its
        entries read again (the same frame: only its time is news)."""
        self.inputs_changed(FRAME_ENTRIES)

    def waits_for_receiver(self) -> bool:
        """The next loop period is the firmware's only for the receiver's timeout (the ``rc_receiver`` entry):
        a receiver frame the flight core's runs took since, delivered (:meth:`autopilot.firmware.Firmware.rc_frame`)
        with :meth:`frame_delivered`, moves that entry on -- the period the flight core's."""
        fw = self.fw
        return (self.reason == "rc_receiver" and self._table is not None and fw.scheduler.ticks >= self.tick
                and fw.params.version == fw.params_applied)

    def take_saves(self, time_us: int) -> bool:
        """Between the flight core's runs, before loop period ``time_us``: the saves under way that have
        finished (the background writer's, in wall time), their callbacks run -- the acknowledgement, the
        value applied -- as the period's ``gcs_send`` would run them; True if any did (the period is then the
        firmware's).  A save in progress wakes nothing: it takes wall time, the flight core runs meanwhile."""
        fw = self.fw
        last = fw.time_us
        fw.time_us = time_us
        try:
            return fw.persistence.poll() > 0
        finally:
            fw.time_us = last

    def now(self, reason: str = "outside") -> None:
        """The next loop period is the firmware's (something changed it from outside, or the flight core
        stopped at an event: it plans anew there)."""
        self.tick, self.reason = self.fw.scheduler.ticks, reason
        self._table = None

    def needs_round(self) -> bool:
        """The next loop period needs the firmware's tasks (the table's first entry is due, or a change it does
        not know of yet: new parameters)."""
        fw = self.fw
        return fw.scheduler.ticks >= self.tick or fw.params.version != fw.params_applied

    # --- after the flight core's run ---------------------------------------------------------------------
    def core_done(self, ticks: int) -> None:
        """After the flight core ran ``ticks`` loop periods past the firmware's current one (which the firmware
        ran, or the core continued): the clock moved on, the estimate shown, the mode's path and heading as
        the core left them, the log's turns it recorded formatted (so that nothing changed between runs -- a
        command from a script, an input -- reaches the values of a turn before it)."""
        if not ticks:
            return
        fw = self.fw
        fw.logger.catch_up(fw)
        fw.scheduler.ticks += ticks
        fw.time_us += ticks * fw.scheduler.period_us
        fw.est.take(fw.time_us)
        if self.core_path is not None:
            self._take_core_path()
        g = fw.fast.g
        if self._core_yaw:
            fw.targets.yaw, fw.targets.yaw_rate = float(g[core.G_YAW_T]), float(g[core.G_YAW_RATE_FF])
        if g[core.G_ACTIVE] == 0.0:
            fw.motors_active()       # the tasks' resets, redone with the last estimate as each period did

    def _take_core_path(self) -> None:
        """The mode's path as the flight core left it, and the targets it gave at the mode's turns (the
        targets as published, when no turn came)."""
        path = self.core_path
        fast = self.fw.fast
        t = self.fw.targets
        pos, vel = fast.settings(core.G_POS_T, core.G_POS_T + 3), fast.settings(core.G_VEL_FF, core.G_VEL_FF + 3)
        if isinstance(path, Descent):
            t.pos_ned = (t.pos_ned[0], t.pos_ned[1], pos[2])
            t.vel_ned = (0.0, 0.0, vel[2])
            return
        assert path is not None, "no path was flown in the core"
        path.q[:] = fast.values(core.PATH0, core.PATH0 + core.PATH_LEN)
        if isinstance(path, AttitudeTarget):
            g = fast.g
            t.roll, t.pitch, t.yaw = float(g[core.G_ROLL_T]), float(g[core.G_PITCH_T]), float(g[core.G_YAW_T])
            t.yaw_rate = float(g[core.G_YAW_RATE_FF])
            t.vel_ned = (vel[0], vel[1], vel[2])
            return
        accel = fast.settings(core.G_ACCEL_FF, core.G_ACCEL_FF + 2)
        t.pos_ned = (pos[0], pos[1], pos[2])
        t.vel_ned = (vel[0], vel[1], vel[2])
        t.accel_ne = (accel[0], accel[1])
