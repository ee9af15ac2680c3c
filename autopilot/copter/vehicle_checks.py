"""The vehicle task: ArduCopter's 10 Hz checks -- EKF3's messages and ekf_check, crash_check, the battery
monitor and its failsafe, the radio failsafe, the auto-disarm -- and whether the flight core may run them.

Their arithmetic is the flight core's (:mod:`autopilot.core.checks`, over the ``CK0`` block of ``f``), their
configuration the firmware's, written into ``g`` here (:meth:`VehicleChecks.configure`) before the task or
the core runs them.  In the firmware's rounds the task runs them and acts on what they find; between rounds
-- when nothing but that arithmetic could happen at the task's turns (:meth:`VehicleChecks.core_runs`) --
the flight core runs them (:func:`autopilot.core.checks.vehicle_task`) and hands back a turn that has news.
"""

from __future__ import annotations

from typing import Protocol

from autopilot.battery import Battery, configure_levels
from autopilot.copter.arming import Arming
from autopilot.copter.crash_check import CrashCheck
from autopilot.copter.ekf_check import EkfCheck
from autopilot.copter.events import Failsafes
from autopilot.copter.vehicle import Copter
from autopilot.core.layout import (
    G_ARMED,
    G_CK_DIV,
    G_CK_WATCH,
    G_CRASH_ON,
    G_DISARM_DELAY,
    G_DISARM_ON,
    G_DT_CK,
    G_EKF_THRESH,
    G_EKF_WATCH,
    G_EV_SEEN,
    G_HOME_D,
    G_LANDED,
)


class ChecksVehicle(Copter, Protocol):
    """The vehicle as its checks read it: the Copter's files, and the objects that hold their state."""

    @property
    def battery(self) -> Battery: ...
    @property
    def arming(self) -> Arming: ...
    @property
    def crash_check(self) -> CrashCheck: ...
    @property
    def ekf_check(self) -> EkfCheck: ...
    @property
    def failsafes(self) -> Failsafes: ...


class VehicleChecks:
    def __init__(self, fw: ChecksVehicle) -> None:
        self.fw = fw

    def started(self, divider: int, dt: float) -> None:
        """The task's divider of the loop rate and its period [s], for the flight core's turns."""
        g = self.fw.fast.g
        g[G_CK_DIV], g[G_DT_CK] = divider, dt

    def configure(self) -> None:
        """The checks' configuration into ``g``: armed, landed, home, the mode's and the parameters' switches
        and thresholds, the filter's events told so far."""
        fw = self.fw
        p = fw.params
        g = fw.fast.g
        self._states()
        g[G_HOME_D] = fw.home_ned[2]
        configure_levels(g, p)
        g[G_DISARM_DELAY] = p["DISARM_DELAY"]
        g[G_EKF_THRESH] = p["FS_EKF_THRESH"]
        seen = fw.ekf_check.events_seen
        for i in range(4):
            g[G_EV_SEEN + i] = seen[i]

    def _states(self) -> None:
        """What a check's action changes (armed, landed, the mode) into ``g``."""
        fw = self.fw
        g = fw.fast.g
        g[G_ARMED] = 1.0 if fw.armed else 0.0
        g[G_LANDED] = 1.0 if fw.land_complete else 0.0
        g[G_CRASH_ON] = 1.0 if fw.params["FS_CRASH_CHECK"] and fw.mode.crash_check_enabled else 0.0
        g[G_DISARM_ON] = 1.0 if fw.mode.auto_disarm else 0.0

    def run(self, dt: float) -> None:
        """The task's turn: the checks in ArduCopter's order, each one's action taken before the next."""
        fw = self.fw
        events, check = fw.est.status.vehicle_checks()
        fw.ekf_check.filter_messages(events)
        fw.ekf_check.update(check)
        self.configure()
        fw.crash_check.update(dt)
        fw.failsafes.check_battery(dt)
        fw.failsafes.check_radio()
        self._states()
        fw.arming.auto_disarm_check(dt)

    def core_runs(self) -> bool:
        """The flight core may run the task's turns until the firmware's next round (and ``g`` is set for it):
        the EKF ready, ekf_check with nothing to count down or clear, the radio failsafe with nothing to change.
        Every other check's news the core finds itself (:func:`autopilot.core.checks.vehicle_task`)."""
        fw = self.fw
        g = fw.fast.g
        # (before the EKF is ready ekf_check does nothing, and a disarmed vehicle's stays so once it is)
        watch = fw.ekf_check.core_watch() if fw.ekf_ready or not fw.armed else None
        if watch is None or not fw.failsafes.radio_idle():
            g[G_CK_WATCH] = 0.0
            return False
        self.configure()
        g[G_EKF_WATCH] = 0.0 if fw.est.status.simulated else watch
        g[G_CK_WATCH] = 1.0
        return True
