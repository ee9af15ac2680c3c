"""Every mode this firmware flies, by number (ArduCopter's ``Copter::mode_from_mode_num``)."""


from __future__ import annotations

from autopilot.modes.acro import Acro
from autopilot.modes.althold import AltHold
from autopilot.modes.auto import Auto
from autopilot.modes.auto_rtl import AutoRTL
from autopilot.modes.autotune import AutoTune
from autopilot.modes.avoid_adsb import AvoidADSB
from autopilot.modes.base import Mode
from autopilot.modes.brake import Brake
from autopilot.modes.circle import Circle
from autopilot.modes.drift import Drift
from autopilot.modes.flip import Flip
from autopilot.modes.flowhold import FlowHold
from autopilot.modes.follow import Follow
from autopilot.modes.guided import Guided
from autopilot.modes.guided_nogps import GuidedNoGPS
from autopilot.modes.land import Land
from autopilot.modes.loiter import Loiter
from autopilot.modes.poshold import PosHold
from autopilot.modes.rtl import RTL
from autopilot.modes.smart_rtl import SmartRTL
from autopilot.modes.sport import Sport
from autopilot.modes.stabilize import Stabilize
from autopilot.modes.systemid import SystemId
from autopilot.modes.throw import Throw
from autopilot.modes.turtle import Turtle
from autopilot.modes.zigzag import ZigZag

_MODE_CLASSES: tuple[type[Mode], ...] = (
    Stabilize, Acro, AltHold, Auto, Guided, Loiter, RTL, Circle, Land, Drift, Sport, Flip, PosHold, Brake, Throw,
    AvoidADSB, GuidedNoGPS, SmartRTL, FlowHold, Follow, ZigZag, SystemId, AutoRTL, Turtle, AutoTune)


def make_modes() -> dict[int, Mode]:
    """One instance of every mode this firmware flies, by number (ArduCopter's mode_from_mode_num)."""
    modes: dict[int, Mode] = {cls.number: cls() for cls in _MODE_CLASSES}
    assert len(modes) == len(_MODE_CLASSES), "two modes with one number"
    return modes
