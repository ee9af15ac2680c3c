"""crash_check.cpp: armed, flying, in a mode that checks, the vehicle far from its attitude target with too
little acceleration for 2 s has crashed: disarm."""

from __future__ import annotations

import math

from autopilot import core
from autopilot.copter.vehicle import Copter
from autopilot.rotation import thrust_error_angle
from autopilot.severity import SEV_EMERGENCY

CRASH_CHECK_TRIGGER_S = 2.0
CRASH_CHECK_ANGLE_DEG = 30.0
CRASH_CHECK_ANGLE_RAD = math.radians(CRASH_CHECK_ANGLE_DEG)
CRASH_CHECK_ACCEL_MAX = 3.0            # [m/s^2]
CRASH_CHECK_AIRBORNE_M = 0.5           # the check starts once the vehicle has climbed this far above home


class CrashCheck:
    def __init__(self, fw: Copter) -> None:
        self.fw = fw
        self._crash_s = 0.0
        self._accel = (0.0, 0.0, 0.0)
        self._airborne = False

    def update(self, dt: float) -> None:
        """Copter::crash_check: armed, not landed, in a mode that checks, the 1 Hz filtered acceleration under
        3 m/s^2 and the attitude 30 degrees from its target for 2 s: disarm."""
        fw = self.fw
        e = fw.est
        alpha = core.lowpass_alpha(1.0, dt)
        a = self._accel
        acc = (a[0] + alpha * (e.ax - a[0]), a[1] + alpha * (e.ay - a[1]), a[2] + alpha * (e.az - a[2]))
        self._accel = acc
        if fw.armed and not fw.land_complete and fw.home_ned[2] - e.z > CRASH_CHECK_AIRBORNE_M:
            self._airborne = True
        elif not fw.armed or fw.land_complete:
            self._airborne = False
        if not self._airborne or not fw.params["FS_CRASH_CHECK"] or not fw.mode.crash_check_enabled:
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
        c = fw.cascade.horizontal
        if abs(c.roll_target - e.roll) + abs(c.pitch_target - e.pitch) <= CRASH_CHECK_ANGLE_RAD:
            self._crash_s = 0.0                 # (the error is no more than that sum: no need to compute it)
            return
        error = math.degrees(thrust_error_angle(c.roll_target, c.pitch_target, e.yaw, e.roll, e.pitch, e.yaw))
        if error <= CRASH_CHECK_ANGLE_DEG:
            self._crash_s = 0.0
            return
        self._crash_s += dt
        if self._crash_s >= CRASH_CHECK_TRIGGER_S:
            fw.statustext(SEV_EMERGENCY, f"Crash: Disarming: AngErr={error:.0f}>{CRASH_CHECK_ANGLE_DEG:.0f}, "
                                         f"Accel={accel:.1f}<{CRASH_CHECK_ACCEL_MAX:.1f}")
            fw.disarm()
            self._crash_s = 0.0
