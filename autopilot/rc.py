"""RC input: the receiver (through the HAL) and the ground station's RC_CHANNELS_OVERRIDE and
MANUAL_CONTROL, as ArduPilot's RC_Channels takes them.

A channel reads its override while one is active, else the receiver.  Each
overridden channel expires RC_OVERRIDE_TIME seconds after its last refresh and
falls back to the receiver (ArduPilot SITL's simulated receiver holds the
sticks centred and the throttle low, so a lapsed override is no failsafe).
RC input is lost when the receiver has sent nothing for 500 ms
and no override is active; the radio failsafe looks at *new* input, as
ArduCopter's read_radio: none for 500 ms (1 s while overrides are active).  Channels are mapped to roll,
pitch, throttle and yaw by RCMAP_*, scaled by RCn_MIN / RCn_TRIM / RCn_MAX with
a dead zone RCn_DZ.  With no input at all, the sticks read centred and the
throttle reads zero (no pilot thrust, no climb), which is what ArduCopter does
before it has ever seen a receiver.
"""

from __future__ import annotations

from collections.abc import Sequence

from autopilot.params import ParamSource

CHANNELS = 18
UINT16_MAX = 65535
SWITCH_DEBOUNCE_US = 200_000          # RC_Channel's SWITCH_DEBOUNCE_TIME_MS
ANY_POSITION = -1                     # after a reset: whatever position the switch is in is a new one
#: RCMAP_*'s defaults (RCMapper): a mapping to a channel without RCn_* parameters (here 1..8) falls back to
#: them (ArduPilot would fail its RC checks at boot: RCMAP_* take effect after a reboot there)
RCMAP_DEFAULTS = {"roll": 1, "pitch": 2, "throttle": 3, "yaw": 4}
_RCMAP_NAMES = {axis: f"RCMAP_{axis.upper()}" for axis in RCMAP_DEFAULTS}
MAPPED_CHANNELS = 8


def mapped_channel(params: ParamSource, axis: str) -> int:
    """The channel (1-based) RCMAP_<AXIS> gives ``axis`` ("roll", "pitch", "throttle", "yaw")."""
    ch = int(params[_RCMAP_NAMES[axis]])
    return ch if 1 <= ch <= MAPPED_CHANNELS else RCMAP_DEFAULTS[axis]


class SwitchDebounce:
    """RC_Channel::debounce_completed, for the flight-mode switch and the aux switches: a new position counts
    once it has held SWITCH_DEBOUNCE_US; a bounce back to the position acted on restarts the wait."""

    __slots__ = ("position", "_candidate", "_since")

    def __init__(self, position: int | None = None):
        self.position = position      # the position last acted on (None: the switch has not been read yet)
        self._candidate: int | None = None
        self._since = 0

    def settled(self, position: int, now_us: int) -> bool:
        """True when ``position`` is new and has now held long enough: it becomes the one acted on."""
        if position == self.position or position != self._candidate:
            self._candidate, self._since = position, now_us
            return False
        if now_us - self._since < SWITCH_DEBOUNCE_US:
            return False
        self.position = position
        return True

    def reset(self) -> None:
        """RC_Channel::reset_mode_switch: the position the switch is in is acted on again, once debounced."""
        self.position, self._candidate = ANY_POSITION, None
RADIO_TIMEOUT_US = 500_000            # ArduCopter's FS_RADIO_TIMEOUT_MS: no new input for this long
OVERRIDE_RADIO_TIMEOUT_US = 1_000_000  # FS_RADIO_RC_OVERRIDE_TIMEOUT_MS, while overrides are active


class RCInput:
    def __init__(self) -> None:
        self.override_pwm = [0] * CHANNELS     # current override values (0 = none)
        self.expires_us = [0] * CHANNELS
        self.receiver_pwm = [0] * CHANNELS     # the receiver's last frame (0 = channel not sent)
        self.receiver_us: int | None = None    # when the receiver last sent a frame
        self.pwm = [0] * CHANNELS              # what each channel reads: its override, else the receiver
        self.last_input_us: int | None = None  # the last receiver frame or override message
        self._last_frame: tuple[int, ...] | None = None   # the last receiver frame taken (an immutable tuple)
        self.ever_seen = False
        self.time_us = 0
        self.overrides = 0                     # RC_CHANNELS_OVERRIDE / MANUAL_CONTROL messages taken

    def receive(self, frame: Sequence[int], now_us: int) -> None:
        """A receiver frame from the HAL: PWM per channel [us]; empty when the receiver sends nothing."""
        if not frame:
            return
        if frame is self._last_frame and self.receiver_us is not None:
            self.receiver_us = self.last_input_us = now_us     # the same frame again: the same PWM
            return
        n = min(len(frame), CHANNELS)
        self.receiver_pwm[:n] = [int(v) if 800 <= v <= 2200 else 0 for v in frame[:n]]
        self.receiver_us = self.last_input_us = now_us
        self.ever_seen = True
        self._last_frame = frame if isinstance(frame, tuple) else None
        self._merge()

    # --- inputs ---------------------------------------------------------------------
    def override(self, values: Sequence[int], now_us: int, timeout_us: int) -> None:
        """RC_CHANNELS_OVERRIDE semantics: for channels 1-8, 0 releases and UINT16_MAX ignores;
        for 9-18, 0 and UINT16_MAX ignore and UINT16_MAX - 1 releases."""
        self.overrides += 1
        for i, v in enumerate(values[:CHANNELS]):
            if i < 8:
                if v == UINT16_MAX:
                    continue
                release = v == 0
            else:
                if v in (0, UINT16_MAX):
                    continue
                release = v == UINT16_MAX - 1
            if release:
                self.override_pwm[i] = 0
                self.expires_us[i] = 0
            elif 800 <= v <= 2200:
                self.override_pwm[i] = int(v)
                self.expires_us[i] = now_us + timeout_us
                self.ever_seen = True
                self.last_input_us = now_us
        self._merge()

    def manual_control(self, params: ParamSource, x: int, y: int, z: int, r: int, now_us: int, timeout_us: int) -> None:
        """MANUAL_CONTROL (x pitch, y roll, r yaw in -1000..1000; z throttle 0..1000) as RC overrides."""
        def pwm(channel: int, value: float, lo: float, hi: float, reverse: bool = False) -> int:
            frac = (value - lo) / (hi - lo)
            if reverse:
                frac = 1.0 - frac
            mn, mx = params[f"RC{channel}_MIN"], params[f"RC{channel}_MAX"]
            return int(round(mn + max(0.0, min(1.0, frac)) * (mx - mn)))
        values = [UINT16_MAX] * 8
        m = self.map(params)
        if -1000 <= x <= 1000:
            values[m["pitch"] - 1] = pwm(m["pitch"], x, -1000, 1000, reverse=True)
        if -1000 <= y <= 1000:
            values[m["roll"] - 1] = pwm(m["roll"], y, -1000, 1000)
        if 0 <= z <= 1000:
            values[m["throttle"] - 1] = pwm(m["throttle"], z, 0, 1000)
        if -1000 <= r <= 1000:
            values[m["yaw"] - 1] = pwm(m["yaw"], r, -1000, 1000)
        self.override(values, now_us, timeout_us)

    def update(self, now_us: int) -> None:
        """Expire overrides past their timeout and a receiver gone silent (the merged PWM follows)."""
        self.time_us = now_us
        changed = False
        if any(self.override_pwm):
            for i in range(CHANNELS):
                if self.override_pwm[i] and now_us >= self.expires_us[i]:
                    self.override_pwm[i] = 0
                    changed = True
        if self.receiver_us is not None and now_us - self.receiver_us >= RADIO_TIMEOUT_US:
            self.receiver_pwm = [0] * CHANNELS
            self.receiver_us = None
            changed = True
        if changed:
            self._merge()

    def _merge(self) -> None:
        self.pwm = [o or r for o, r in zip(self.override_pwm, self.receiver_pwm)]

    def overridden(self) -> bool:
        return any(self.override_pwm)

    def lost(self) -> bool:
        """No new input for FS_RADIO_TIMEOUT_MS (ArduCopter's read_radio, the radio failsafe's trigger)."""
        if self.last_input_us is None:
            return True
        timeout = OVERRIDE_RADIO_TIMEOUT_US if self.overridden() else RADIO_TIMEOUT_US
        return self.time_us - self.last_input_us >= timeout

    # --- reading ----------------------------------------------------------------------
    @staticmethod
    def map(params: ParamSource) -> dict[str, int]:
        return {axis: mapped_channel(params, axis) for axis in RCMAP_DEFAULTS}

    def present(self, params: ParamSource | None = None) -> bool:
        """True while the receiver sends or any override is active (ArduPilot's has_valid_input)."""
        return self.receiver_us is not None or any(self.override_pwm)

    def throttle_present(self, params: ParamSource) -> bool:
        """True while the throttle channel is being received."""
        return self.pwm[mapped_channel(params, "throttle") - 1] != 0

    def channel_pwm(self, params: ParamSource, channel: int) -> int:
        """What channel ``channel`` (1-based) reads: the override, or its trim (throttle: its minimum)."""
        v = self.pwm[channel - 1]
        if v:
            return v
        if channel <= MAPPED_CHANNELS:
            if channel == mapped_channel(params, "throttle"):
                return int(params[f"RC{channel}_MIN"])
            return int(params[f"RC{channel}_TRIM"])
        return 1500

    def stick(self, params: ParamSource, axis: str) -> float:
        """Roll, pitch, yaw in -1..1 (dead zone applied), throttle in 0..1; 0 with no input."""
        ch = mapped_channel(params, axis)
        v = self.pwm[ch - 1]
        if not v:
            return 0.0
        mn, mx, trim, dz = (params[f"RC{ch}_MIN"], params[f"RC{ch}_MAX"], params[f"RC{ch}_TRIM"],
                            params[f"RC{ch}_DZ"])
        if axis == "throttle":
            return max(0.0, min(1.0, (v - mn) / max(1, mx - mn)))
        if abs(v - trim) <= dz:
            return 0.0
        if v > trim:
            return min(1.0, (v - trim - dz) / max(1, mx - trim - dz))
        return max(-1.0, (v - trim + dz) / max(1, trim - mn - dz))

    def throttle_raised(self, params: ParamSource) -> bool:
        """The pilot has raised the throttle off its minimum (ArduCopter's 'not throttle_zero')."""
        return self.throttle_present(params) and self.stick(params, "throttle") > 0.05
