"""TURTLE (28): ArduCopter's ModeTurtle reverses DShot motors to flip a crashed vehicle back over.  Its init
fails when no DShot ESC is configured (SERVO_DSHOT_ESC 0, ArduPilot SITL's default), which is what happens
here: "Mode change to TURTLE failed: init failed".  The simulated vehicle cannot lie upside down, so the
flip itself is not emulated.
"""

from __future__ import annotations

from autopilot.modes.base import Mode, ModeVehicle
from autopilot.modes.numbers import ModeNumber


class Turtle(Mode):
    number = ModeNumber.TURTLE
    requires_position = False

    def enter(self, fw: ModeVehicle) -> str | None:
        return ""
