"""AP_Arming_Copter and motors.cpp: the pre-arm checks (their texts as ArduCopter's), arming and disarming,
and the auto-disarm after landing (DISARM_DELAY)."""

from __future__ import annotations

import math

from autopilot.battery import LEVEL_NAMES
from autopilot.copter.vehicle import Copter
from autopilot.core.layout import CK0, CK_DISARM_S
from autopilot.severity import SEV_CRITICAL, SEV_INFO, SEV_WARNING

MAG_FIELD_MIN, MAG_FIELD_MAX = 185, 874   # AP_Arming's COMPASS_MIN_FIELD / COMPASS_MAX_FIELD [mGauss]


class Arming:
    def __init__(self, fw: Copter) -> None:
        self.fw = fw

    def prearm_failure(self) -> str | None:
        """Why arming would fail now, in the current mode (None: it would succeed)."""
        fw = self.fw
        if not fw.ekf_ready:
            return "PreArm: EKF still initialising"
        p = fw.params
        if p["ARMING_CHECK"] == 0:
            return None
        if not fw.rc.ever_seen:
            return "PreArm: RC not found"                  # AP_Arming::rc_calibration_checks
        if fw.radio_failsafe:
            return "PreArm: Radio failsafe on"             # AP_Arming::manual_transmitter_checks
        if not fw.mode.arming_allowed(fw):
            return f"Arm: Mode {fw.mode.name} not armable"
        why = fw.mode.throttle_check(fw)
        if why:
            return why
        lean = math.radians(p.scaled("ANGLE_MAX"))
        if abs(fw.est.roll) > lean or abs(fw.est.pitch) > lean:
            return "PreArm: Leaning"
        if p["MOT_SPIN_ARM"] > p["MOT_SPIN_MIN"]:                       # AP_MotorsMulticopter::arming_checks
            return "PreArm: Motors: MOT_SPIN_ARM > MOT_SPIN_MIN"
        if p["MOT_SPIN_MIN"] >= p["MOT_SPIN_MAX"]:
            return "PreArm: Motors: MOT_SPIN_MIN >= MOT_SPIN_MAX"
        if fw.battery.failsafe:
            return f"PreArm: Battery failsafe (battery 1 {LEVEL_NAMES[fw.battery.failsafe]})"
        why = self._sensor_failure()
        if why:
            return why
        why = fw.fence_zones().prearm_failure()
        if why:
            return f"PreArm: Fence: {why}"
        return None

    def _sensor_failure(self) -> str | None:
        """AP_Arming's compass and GPS checks and AP_Arming_Copter's mandatory_gps_checks, for a mode that needs
        a position: a 3D fix, the HDOP, a position estimate, no GPS glitch, the EKF's variances."""
        fw = self.fw
        status = fw.est.status
        if not status.baro_healthy():
            return "PreArm: Barometer not healthy"          # AP_Arming::barometer_checks
        _, _, mag, _, _ = status.sensors()
        field_mgauss = 1000.0 * math.sqrt(mag[0] ** 2 + mag[1] ** 2 + mag[2] ** 2)
        if not status.simulated and not MAG_FIELD_MIN <= field_mgauss <= MAG_FIELD_MAX:
            return f"PreArm: Check mag field: {field_mgauss:4.0f}, max {MAG_FIELD_MAX}, min {MAG_FIELD_MIN}"
        if not fw.mode.requires_position:
            return None
        fix = status.gps()
        if fix is None or fix.fix_type < 3:
            return "PreArm: GPS 1: Bad fix"
        if fix.hdop * 100.0 > fw.params["GPS_HDOP_GOOD"]:
            return "PreArm: High GPS HDOP"
        if not fw.position_ok:
            return "PreArm: Need Position Estimate"
        thresh = fw.params["FS_EKF_THRESH"]
        if thresh > 0.0:
            vel, pos, hgt, mag_var = status.variances()
            for value, what in ((mag_var, "compass"), (pos, "position"), (vel, "velocity"), (hgt, "height")):
                if value >= thresh:
                    return f"PreArm: EKF {what} variance"
        return None

    def arm(self, force: bool = False) -> tuple[bool, str | None]:
        """Arm the motors; returns (armed, reason refused)."""
        fw = self.fw
        if fw.armed:
            return True, None
        reason = self.prearm_failure()
        est = fw.est
        if reason is not None and not (force and est.valid):
            fw.statustext(SEV_CRITICAL, reason)
            return False, reason
        fw.armed = True
        fw.logger.armed(fw, True, force and reason is not None)
        fw.cascade.reset()
        fw.fast.f[CK0 + CK_DISARM_S] = 0.0
        if fw.land_complete:
            fw.home = fw.location()
            fw.home_ned = (est.x, est.y, est.z)
            fw.missions.home_written = True
        if fw.params["SRTL_POINTS"] > 0:
            fw.breadcrumbs.start((est.x, est.y, est.z))
        fw.targets.hold((est.x, est.y, est.z), est.yaw)
        fw.statustext(SEV_INFO, "Arming motors")
        fw.gcs.heartbeat_now()
        return True, None

    def disarm(self, reason: str = "", force: bool = True) -> tuple[bool, str | None]:
        fw = self.fw
        if not fw.armed:
            return True, None
        if not force and not fw.land_complete:
            why = "Disarm: vehicle is flying (force with 21196)"
            fw.statustext(SEV_WARNING, why)
            return False, why
        fw.armed = False
        fw.logger.armed(fw, False, force and not fw.land_complete)
        fw.land_complete = True          # as ArduCopter: disarmed means landed
        fw.cascade.stop()
        self._save_learned_hover()         # AP_MotorsMulticopter::save_params_on_disarm
        for mode in fw.modes.values():   # Copter's disarm: AUTOTUNE saves its gains or forgets its tune
            mode.disarmed(fw, mode is fw.mode)
        fw.statustext(SEV_INFO, "Disarming motors")      # (AP_Arming's text, whatever the reason)
        fw.gcs.heartbeat_now()
        return True, None

    def _save_learned_hover(self) -> None:
        fw = self.fw
        p = fw.params
        value = round(fw.cascade.throttle_hover, 4)
        if p["MOT_HOVER_LEARN"] == 2 and value != p["MOT_THST_HOVER"]:
            fw.set_param_durably("MOT_THST_HOVER", p.spec("MOT_THST_HOVER").coerce(value), lambda error: None)

    def auto_disarm_check(self, dt: float) -> None:
        """motors.cpp's auto_disarm_check at 10 Hz: armed on the ground for DISARM_DELAY in a mode that
        disarms (THROW's does not): the timer is the flight core's (:func:`autopilot.core.checks.auto_disarm`,
        configured in ``g`` by the vehicle task)."""
        fast = self.fw.fast
        if fast.auto_disarm(fast.f, fast.g, dt):
            self.fw.disarm("auto-disarm after landing")
