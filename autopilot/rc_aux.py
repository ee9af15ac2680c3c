"""RC auxiliary functions: RCn_OPTION switches and MAV_CMD_DO_AUX_FUNCTION (ArduPilot's RC_Channel aux code,
RC_Channel_Copter::do_aux_function).

A channel with an option is read 10 times a second (RC_Channels::read_aux_all) as a three-position switch,
low below 1200 us, high above 1800, middle between; a new position held for 200 ms runs the function.
The position at the first frame is only remembered (init_aux_function acts on none of the emulated
functions).  DO_AUX_FUNCTION runs one at once: param1 the function, param2 the position (0 low, 1 middle,
2 high).  A function not emulated says "Invalid channel option (N)", as ArduCopter does for one it lacks.
"""

from __future__ import annotations

from typing import Protocol

from autopilot.modes.base import ModeVehicle
from autopilot.modes.numbers import ModeNumber
from autopilot.modes.zigzag import ZigZag
from autopilot.params import ParameterRegistry
from autopilot.rc import SwitchDebounce
from autopilot.severity import SEV_INFO

LOW, MIDDLE, HIGH = 0, 1, 2
TRIGGER_LOW, TRIGGER_HIGH = 1200, 1800      # AUX_SWITCH_PWM_TRIGGER_LOW / _HIGH
CHANNELS = 16

DO_NOTHING, RELAY, DISARM, ARMDISARM, MODE_SWITCH_RESET = 0, 28, 81, 153, 96
ZIGZAG_SAVE_WP, ZIGZAG_AUTO = 61, 83
#: aux function -> the mode it selects (do_aux_function_change_mode)
MODE_FUNCTIONS = {2: 14, 4: 6, 16: 3, 17: 15, 18: 9, 33: 17, 37: 18, 38: 19, 42: 21, 52: 1, 55: 4, 56: 5, 57: 23, 60: 24,
                  68: 0, 69: 16, 70: 2, 71: 22, 72: 7, 73: 11, 99: 27, 151: 28}
#: aux function -> relay instance (RELAY, RELAY2..RELAY6)
RELAY_FUNCTIONS = {28: 0, 34: 1, 35: 2, 36: 3, 66: 4, 67: 5}
EMULATED = {DO_NOTHING, DISARM, ARMDISARM, MODE_SWITCH_RESET, ZIGZAG_SAVE_WP, ZIGZAG_AUTO, *MODE_FUNCTIONS,
            *RELAY_FUNCTIONS}


class AuxVehicle(ModeVehicle, Protocol):
    """What the aux switches act on: the modes' view of the vehicle, arming and the mode switch."""

    @property
    def aux_switches(self) -> AuxSwitches: ...

    def arm(self, force: bool = False) -> tuple[bool, str | None]: ...
    def reset_mode_switch(self) -> None: ...


def switch_position(pwm: int) -> int:
    return LOW if pwm < TRIGGER_LOW else HIGH if pwm > TRIGGER_HIGH else MIDDLE


READ_PERIOD_US, READ_PHASE_US = 100_000, 90_000    # the switches are read at 10 Hz, 90 ms into each 100 ms


class AuxSwitches:
    """The RCn_OPTION channels' last acted-on positions and their debounce."""

    def __init__(self) -> None:
        self.switches: dict[int, SwitchDebounce] = {}   # channel -> its switch (from the first frame it was read)
        self._options: list[tuple[int, int]] = []        # (channel, RCn_OPTION) of the channels with one
        self._options_version = -1

    def options(self, params: ParameterRegistry) -> list[tuple[int, int]]:
        """(channel, function) of every channel with an RCn_OPTION (kept while the parameters are unchanged)."""
        if params.version != self._options_version:
            self._options_version = params.version
            self._options = [(ch, int(params[f"RC{ch}_OPTION"])) for ch in range(1, CHANNELS + 1)
                             if int(params[f"RC{ch}_OPTION"])]
        return self._options

    def update(self, fw: AuxVehicle) -> None:
        """From the 100 Hz mode task: every tenth call (at 90 ms past each 100 ms of the firmware's clock, the
        mode task running every 10 ms from boot), read the switches (read_aux_all at 10 Hz)."""
        if fw.time_us % READ_PERIOD_US != READ_PHASE_US or not fw.rc.present():
            return
        now = fw.time_us
        for ch, option in self.options(fw.params):
            pwm = fw.rc.pwm[ch - 1]
            if not pwm:
                continue
            pos = switch_position(pwm)
            switch = self.switches.get(ch)
            if switch is None:
                self.switches[ch] = SwitchDebounce(pos)      # the first frame: noted, not acted on
            elif switch.settled(pos, now):
                run(fw, option, pos)


def idle(fw: AuxVehicle) -> bool:
    """Reading the switches now would change nothing: no RCn_OPTION channel, or each one's switch is where
    it was last acted on (a new position, or the first frame, is work)."""
    aux = fw.aux_switches
    options = aux.options(fw.params)
    if not options or not fw.rc.present():
        return True
    switches = aux.switches
    for ch, _ in options:
        pwm = fw.rc.pwm[ch - 1]
        if not pwm:
            continue
        switch = switches.get(ch)
        if switch is None or switch_position(pwm) != switch.position:
            return False
    return True


def run(fw: AuxVehicle, function: int, pos: int) -> bool:
    """do_aux_function: True if the function ran (the ACK of DO_AUX_FUNCTION)."""
    if function not in EMULATED:
        fw.statustext(SEV_INFO, f"Invalid channel option ({function})")
        return False
    if function in MODE_FUNCTIONS:
        mode = MODE_FUNCTIONS[function]
        if pos == HIGH:
            fw.set_mode(mode)
        elif fw.mode.number == mode:
            fw.reset_mode_switch()          # leaving the switch's mode: back to the flight-mode switch's
    elif function in RELAY_FUNCTIONS:
        fw.set_relay(RELAY_FUNCTIONS[function], pos == HIGH)
    elif function == ARMDISARM:
        if pos == HIGH:
            fw.arm()
        elif pos == LOW:
            fw.disarm("aux switch")             # an arming switch disarms in flight too (a kill switch)
    elif function == DISARM and pos == HIGH:
        fw.disarm("aux switch", force=True)
    elif function == MODE_SWITCH_RESET:
        fw.reset_mode_switch()
    elif function in (ZIGZAG_SAVE_WP, ZIGZAG_AUTO) and fw.mode.number == ModeNumber.ZIGZAG:
        zigzag = fw.mode
        assert isinstance(zigzag, ZigZag)
        if function == ZIGZAG_SAVE_WP:
            if pos == LOW:
                zigzag.save_or_move_to(fw, "A")
            elif pos == MIDDLE:
                zigzag.return_to_manual_control(fw, False)
            else:
                zigzag.save_or_move_to(fw, "B")
        elif pos == HIGH:
            zigzag.run_auto(fw)
        else:
            zigzag.suspend_auto(fw)
    return True
