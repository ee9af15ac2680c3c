"""ekf_check.cpp: the navigation filter's variances checked at 10 Hz, the EKF failsafe (FS_EKF_ACTION,
FS_EKF_THRESH), and EKF3's news as it tells it (alignment, origin, aiding)."""

from __future__ import annotations

from autopilot.copter.vehicle import Copter
from autopilot.core.checks import ekf_over_threshold
from autopilot.modes.numbers import ModeNumber, ModeReason
from autopilot.severity import SEV_CRITICAL, SEV_INFO

EKF_CHECK_ITERATIONS_MAX = 10          # 1 s of bad checks at 10 Hz is a failure
EKF_CHECK_WARNING_US = 30_000_000      # "EKF variance" at most every 30 s
FS_EKF_REPORT_ONLY, FS_EKF_LAND, FS_EKF_ALTHOLD, FS_EKF_LAND_ALWAYS = 0, 1, 2, 3    # FS_EKF_ACTION


class EkfCheck:
    """Copter's ekf_check state and its failsafe (``failsafe``: Copter's failsafe.ekf)."""

    def __init__(self, fw: Copter) -> None:
        self.fw = fw
        self.failsafe = False
        self._acted = False              # (AP_Notify's failsafe_ekf: its action was taken, say when it clears)
        self._bad = False
        self._fail_count = 0
        self._warned_us: int | None = None
        self._events: tuple[float, ...] = (0.0, 0.0, 0.0, 0.0)

    @property
    def events_seen(self) -> tuple[float, ...]:
        """The filter's event counts its messages have been told for."""
        return self._events

    def core_watch(self) -> float | None:
        """How the flight core may run ekf_check's turns (:func:`autopilot.core.checks.vehicle_task`): 0.0,
        nothing to do (disarmed or FS_EKF_THRESH 0, nothing to clear); 1.0, a passing check does nothing and a
        failing one is the firmware's; None, the check has state to count down or clear (the firmware's turns).
        Asked once the EKF is ready, or disarmed (before, an armed vehicle's turns stay the firmware's)."""
        if not self.fw.armed or self.fw.params["FS_EKF_THRESH"] <= 0.0:
            return None if self._fail_count or self._bad or self.failsafe else 0.0
        return 1.0 if self._fail_count == 0 and not self._bad else None

    def filter_messages(self, events: tuple[float, ...]) -> None:
        """The navigation filter's news, as EKF3 tells it (``events``: FilterStatus.events' counts)."""
        seen = self._events
        if events == seen:
            return
        self._events = events
        say = self.fw.statustext
        if events[0] > seen[0]:
            say(SEV_INFO, "EKF3 IMU0 tilt alignment complete")
            say(SEV_INFO, "EKF3 IMU0 MAG0 initial yaw alignment complete")
        if events[1] > seen[1]:
            if seen[1] == 0:
                say(SEV_INFO, "EKF3 IMU0 origin set")
                if not self.fw.armed:             # AP_Baro's field elevation, taken from the new origin
                    say(SEV_INFO, f"Field Elevation Set: {self.fw.origin.alt_amsl:.0f}m")
            say(SEV_INFO, "EKF3 IMU0 is using GPS")
        if events[2] > seen[2]:
            say(SEV_INFO, "EKF3 IMU0 has stopped aiding")

    def update(self, check: tuple[bool, float, float, float, float]) -> None:
        """Copter::ekf_check at 10 Hz: 10 failed checks in a row (over the threshold, or no position) make the
        EKF failsafe; the count coming back down to 0 clears it.  ``check``: FilterStatus.check's answer."""
        fw = self.fw
        if not fw.ekf_ready:
            return
        thresh = fw.params["FS_EKF_THRESH"]
        if not fw.armed or thresh <= 0.0:
            if self._fail_count or self._bad or self.failsafe:
                self._fail_count = 0
                self._bad = False
                self._failsafe_off()
            return
        has_position, vel, pos, _, mag = check
        if ekf_over_threshold(thresh, vel, pos, mag) or not has_position:
            if not self._bad:
                self._fail_count += 1
                if self._fail_count >= EKF_CHECK_ITERATIONS_MAX:
                    self._fail_count = EKF_CHECK_ITERATIONS_MAX
                    self._bad = True
                    if self._warned_us is None or fw.time_us - self._warned_us > EKF_CHECK_WARNING_US:
                        fw.statustext(SEV_CRITICAL, "EKF variance")
                        self._warned_us = fw.time_us
                    self._failsafe_event()
        elif self._fail_count > 0:
            self._fail_count -= 1
            if self._bad and self._fail_count == 0:
                self._bad = False
                self._failsafe_off()

    def _failsafe_event(self) -> None:
        """Copter::failsafe_ekf_event: FS_EKF_ACTION in a mode that needs a position (or every mode with 3)."""
        if self.failsafe:
            return
        self.failsafe = True
        fw = self.fw
        if not fw.armed:
            return
        action = int(fw.params["FS_EKF_ACTION"])
        if fw.mode.number == ModeNumber.LAND:
            return                          # LAND lands without a position from now on (do_not_use_GPS)
        if action == FS_EKF_REPORT_ONLY or (not fw.mode.requires_position and action != FS_EKF_LAND_ALWAYS):
            return
        if action == FS_EKF_ALTHOLD and not fw.radio_failsafe and fw.set_mode(ModeNumber.ALT_HOLD, ModeReason.EKF_FAILSAFE)[0]:
            pass
        else:
            fw.set_mode(ModeNumber.LAND, ModeReason.EKF_FAILSAFE)
        self._acted = True
        fw.statustext(SEV_CRITICAL, f"EKF Failsafe: changed to {fw.mode.name} Mode")

    def _failsafe_off(self) -> None:
        if not self.failsafe:
            return
        self.failsafe = False
        if self._acted:
            self._acted = False
            self.fw.statustext(SEV_CRITICAL, "EKF Failsafe Cleared")
