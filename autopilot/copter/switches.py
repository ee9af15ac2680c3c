"""RC_Channel_Copter's flight-mode switch: FLTMODE_CH's position held 200 ms selects FLTMODEn."""

from __future__ import annotations

from autopilot.copter.vehicle import Copter
from autopilot.modes.numbers import ModeReason
from autopilot.rc import SwitchDebounce

MODE_SWITCH_TOPS = (1230, 1360, 1490, 1620, 1749)       # upper PWM of switch positions 1-5 (6 above)


class ModeSwitch:
    def __init__(self, fw: Copter) -> None:
        self.fw = fw
        self._debounce = SwitchDebounce()    # (not read yet)

    def reset(self) -> None:
        """RC_Channel::reset_mode_switch: the flight-mode switch's position is acted on again (once debounced)."""
        self._debounce.reset()

    def position(self) -> int | None:
        """Where the flight-mode switch on FLTMODE_CH is (0-5), or None: no such channel, no RC input, or a
        PWM out of 900..2200."""
        fw = self.fw
        channel = int(fw.params["FLTMODE_CH"])
        if not 0 < channel < 16 or not fw.rc.present():      # RC_Channels::flight_mode_channel: 1..15
            return None
        pwm = fw.rc.pwm[channel - 1]
        if pwm <= 900 or pwm >= 2200:
            return None
        for i, top in enumerate(MODE_SWITCH_TOPS):
            if pwm <= top:
                return i
        return 5

    def moved(self) -> bool:
        """The switch is in a position not yet acted on (reading it has work)."""
        position = self.position()
        return position is not None and self._debounce.position != position

    def read(self) -> None:
        """RC_Channel::read_mode_switch: a position held 200 ms that differs from the last one acted on
        selects FLTMODEn; the position at boot is acted on at once."""
        position = self.position()
        if position is None:
            return
        fw = self.fw
        switch = self._debounce
        if switch.position is None:
            # ArduPilot reads the switch during boot (reset_mode_switch), before a ground station can talk;
            # here the first frame can come after a mode was set (a test harness): that mode then stays
            switch.position = position
            if fw.mode is fw.boot_mode:
                fw.set_mode(int(fw.params[f"FLTMODE{position + 1}"]), ModeReason.RC_COMMAND)
            return
        if switch.settled(position, fw.time_us):
            fw.set_mode(int(fw.params[f"FLTMODE{position + 1}"]), ModeReason.RC_COMMAND)
