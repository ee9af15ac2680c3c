"""AUTO_RTL (27, mode_auto.cpp's AUTO RTL): a mission's DO_LAND_START sequence flown as a mode of its own.
"""

from __future__ import annotations

import math

from pymavlink.dialects.v20 import ardupilotmega as mavlink

from autopilot.modes.auto import Auto
from autopilot.modes.base import ModeVehicle
from autopilot.modes.numbers import ModeNumber


class AutoRTL(Auto):
    """AUTO_RTL (27): AUTO flown from the mission's landing sequence, the DO_LAND_START nearest the vehicle
    (ModeAuto::jump_to_landing_sequence_auto_RTL); refused when the mission has none."""

    number = ModeNumber.AUTO_RTL
    init_failure_is_final = True   # Copter::set_mode's special case: AUTO in disguise, jumped to, no init

    def arming_allowed(self, fw: ModeVehicle) -> bool:
        return False                           # ModeAutoRTL::allows_arming, whatever AUTO_OPTIONS says

    def landing_sequence(self, fw: ModeVehicle) -> int | None:
        """The seq of the DO_LAND_START nearest the vehicle (one without a location counts as here)."""
        best = None
        for item in self.items(fw):
            if item.command != mavlink.MAV_CMD_DO_LAND_START:
                continue
            n, e, _ = self._location(fw, item)
            d = math.hypot(n - fw.est.x, e - fw.est.y)
            if best is None or d < best[0]:
                best = (d, item.seq)
        return None if best is None else best[1]

    def enter(self, fw: ModeVehicle) -> str | None:
        seq = self.landing_sequence(fw)
        if seq is None:
            return "Mode change to AUTO RTL failed: No landing sequence found"
        before, fw.missions.current = fw.missions.current, seq      # AUTO then starts from there
        why = super().enter(fw)
        if why:
            fw.missions.current = before
        return why
