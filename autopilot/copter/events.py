"""events.cpp: the radio failsafe (FS_THR_ENABLE, FS_THR_VALUE) and the battery failsafe (BATT_FS_LOW_ACT,
BATT_FS_CRT_ACT), and the mode a failsafe changes to."""

from __future__ import annotations

from autopilot.battery import CRITICAL, LEVEL_NAMES
from autopilot.copter.vehicle import Copter
from autopilot.modes.numbers import ModeNumber, ModeReason
from autopilot.rc import mapped_channel
from autopilot.severity import SEV_CRITICAL, SEV_INFO

RTL, LAND, BRAKE, SMART_RTL = ModeNumber.RTL, ModeNumber.LAND, ModeNumber.BRAKE, ModeNumber.SMART_RTL
# failsafe action -> the modes to try in order (LAND if none can be entered), as ArduCopter's parameter docs
FS_THR_MODES = {1: (RTL,), 3: (LAND,), 4: (SMART_RTL, RTL), 5: (SMART_RTL,), 6: (RTL,), 7: (BRAKE,)}
BATT_FS_MODES = {1: (LAND,), 2: (RTL,), 3: (SMART_RTL, RTL), 4: (SMART_RTL,), 6: (RTL,), 7: (BRAKE,)}


class Failsafes:
    """The radio and battery failsafes (``radio``: Copter's failsafe.radio)."""

    def __init__(self, fw: Copter) -> None:
        self.fw = fw
        self.radio = False

    def check_radio(self) -> None:
        """ArduCopter's radio failsafe: RC seen, then no new input (receiver or override) or the throttle below
        FS_THR_VALUE."""
        fw = self.fw
        lost = self._radio_lost()
        if lost is None:
            self.radio = False
            return
        action = int(fw.params["FS_THR_ENABLE"])
        if lost and not self.radio:
            self.radio = True
            fw.statustext(SEV_CRITICAL, "Radio failsafe")
            if not fw.armed:
                return
            if fw.land_complete:
                fw.disarm("radio failsafe")
            elif action == 2 and fw.mode.number == ModeNumber.AUTO:
                pass                                            # continue the mission
            else:
                set_mode_or_land(fw, *FS_THR_MODES.get(action, (RTL,)), reason=ModeReason.RADIO_FAILSAFE)
        elif not lost and self.radio:
            self.radio = False
            fw.statustext(SEV_INFO, "Radio failsafe cleared")

    def _radio_lost(self) -> bool | None:
        """The radio failsafe's trigger now (None: not checked, FS_THR_ENABLE 0 or no RC ever seen)."""
        fw = self.fw
        p = fw.params
        if not int(p["FS_THR_ENABLE"]) or not fw.rc.ever_seen:
            return None
        throttle = fw.rc.channel_pwm(p, mapped_channel(p, "throttle"))
        return fw.rc.lost() or (fw.rc.throttle_present(p) and throttle < p["FS_THR_VALUE"])

    def radio_idle(self) -> bool:
        """check_radio would change nothing now -- and, no RC override active, until the receiver's timeout (an
        entry of the wake table) or a new input (which plans again)."""
        return not self.fw.rc.overridden() and self.radio == bool(self._radio_lost())

    def check_battery(self, dt: float) -> None:
        """ArduCopter's battery failsafe: the monitor's turn (:func:`autopilot.core.checks.battery_monitor`, its
        configuration in the flight core's ``g`` as the vehicle task left it), then a warning and
        BATT_FS_LOW_ACT / BATT_FS_CRT_ACT once per level."""
        fw = self.fw
        b = fw.battery
        fast = fw.fast
        level = int(fast.battery_monitor(fast.f, fast.g, dt))
        if not level:
            return
        fw.statustext(SEV_CRITICAL, f"Battery 1 is {LEVEL_NAMES[level]} {b.voltage:.2f}V used "
                                    f"{b.consumed_mah:.0f} mAh")
        action = int(fw.params["BATT_FS_CRT_ACT" if level == CRITICAL else "BATT_FS_LOW_ACT"])
        if not fw.armed or not action:
            return
        if fw.land_complete or action == 5:
            fw.disarm("battery failsafe")
        else:
            set_mode_or_land(fw, *BATT_FS_MODES.get(action, (RTL,)), reason=ModeReason.BATTERY_FAILSAFE)


def set_mode_or_land(fw: Copter, *numbers: int, reason: int = ModeReason.UNKNOWN) -> None:
    """A failsafe's mode change: the first of ``numbers`` that can be entered, else LAND (ArduCopter's
    set_mode_SmartRTL_or_RTL and friends)."""
    for number in numbers:
        if number != LAND and fw.set_mode(number, reason)[0]:
            return
    fw.set_mode(LAND, reason)
