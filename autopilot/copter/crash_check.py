"""crash_check.cpp: armed, flying, in a mode that checks, the vehicle far from its attitude target with too
little acceleration for 2 s has crashed: disarm.  The check's arithmetic and state are the flight core's
(:func:`autopilot.core.checks.crash_check`); this says so and disarms."""

from __future__ import annotations

from autopilot.copter.vehicle import Copter
from autopilot.core.checks import CRASH_CHECK_ACCEL_MAX, CRASH_CHECK_ANGLE_DEG
from autopilot.core.layout import CK0, CK_CRASH_ACC, CK_CRASH_ERR
from autopilot.severity import SEV_EMERGENCY


class CrashCheck:
    def __init__(self, fw: Copter) -> None:
        self.fw = fw

    def update(self, dt: float) -> None:
        """Copter::crash_check (its configuration in the flight core's ``g`` as the vehicle task left it)."""
        fw = self.fw
        fast = fw.fast
        if fast.crash_check(fast.f, fast.g, dt):
            f = fast.f
            error, accel = float(f[CK0 + CK_CRASH_ERR]), float(f[CK0 + CK_CRASH_ACC])
            fw.statustext(SEV_EMERGENCY, f"Crash: Disarming: AngErr={error:.0f}>{CRASH_CHECK_ANGLE_DEG:.0f}, "
                                         f"Accel={accel:.1f}<{CRASH_CHECK_ACCEL_MAX:.1f}")
            fw.disarm()
