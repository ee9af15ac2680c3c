"""FLOWHOLD (22): ArduCopter's ModeFlowHold holds position on an optical-flow sensor; its init fails without
a healthy one, as on ArduPilot SITL's default set-up (no flow sensor): "Mode change to FLOWHOLD failed:
init failed".  No optical flow is simulated.
"""

from __future__ import annotations

from autopilot.modes.base import Mode, ModeVehicle
from autopilot.modes.numbers import ModeNumber


class FlowHold(Mode):
    number = ModeNumber.FLOWHOLD
    requires_position = False

    def enter(self, fw: ModeVehicle) -> str | None:
        return ""
