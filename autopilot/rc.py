"""RC input from the ground station: RC_CHANNELS_OVERRIDE and MANUAL_CONTROL, as ArduPilot takes them.

There is no simulated radio: the ground station's overrides are the pilot.
Each overridden channel expires RC_OVERRIDE_TIME seconds after its last
refresh.  Channels are mapped to roll, pitch, throttle and yaw by RCMAP_*,
scaled by RCn_MIN / RCn_TRIM / RCn_MAX with a dead zone RCn_DZ.  With no
input at all, the sticks read centred and the throttle reads zero (no pilot
thrust, no climb), which is what ArduCopter does before it has ever seen a
receiver.
"""

from __future__ import annotations

CHANNELS = 18
UINT16_MAX = 65535


class RCInput:
    def __init__(self) -> None:
        self.pwm = [0] * CHANNELS              # current override values (0 = none)
        self.expires_us = [0] * CHANNELS
        self.ever_seen = False
        self.time_us = 0

    # --- inputs ---------------------------------------------------------------------
    def override(self, values, now_us: int, timeout_us: int) -> None:
        """RC_CHANNELS_OVERRIDE semantics: for channels 1-8, 0 releases and UINT16_MAX ignores;
        for 9-18, 0 and UINT16_MAX ignore and UINT16_MAX - 1 releases."""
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
                self.pwm[i] = 0
                self.expires_us[i] = 0
            elif 800 <= v <= 2200:
                self.pwm[i] = int(v)
                self.expires_us[i] = now_us + timeout_us
                self.ever_seen = True

    def manual_control(self, params, x: int, y: int, z: int, r: int, now_us: int, timeout_us: int) -> None:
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
        self.time_us = now_us
        for i in range(CHANNELS):
            if self.pwm[i] and now_us >= self.expires_us[i]:
                self.pwm[i] = 0

    # --- reading ----------------------------------------------------------------------
    @staticmethod
    def map(params) -> dict[str, int]:
        return {"roll": int(params["RCMAP_ROLL"]), "pitch": int(params["RCMAP_PITCH"]),
                "throttle": int(params["RCMAP_THROTTLE"]), "yaw": int(params["RCMAP_YAW"])}

    def present(self, params=None) -> bool:
        """True while any channel is being received."""
        return any(self.pwm)

    def throttle_present(self, params) -> bool:
        """True while the throttle channel is being received."""
        return self.pwm[int(params["RCMAP_THROTTLE"]) - 1] != 0

    def channel_pwm(self, params, channel: int) -> int:
        """What channel ``channel`` (1-based) reads: the override, or its trim (throttle: its minimum)."""
        v = self.pwm[channel - 1]
        if v:
            return v
        if channel <= 8:
            if channel == int(params["RCMAP_THROTTLE"]):
                return int(params[f"RC{channel}_MIN"])
            return int(params[f"RC{channel}_TRIM"])
        return 1500

    def stick(self, params, axis: str) -> float:
        """Roll, pitch, yaw in -1..1 (dead zone applied), throttle in 0..1; 0 with no input."""
        ch = self.map(params)[axis]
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

    def throttle_raised(self, params) -> bool:
        """The pilot has raised the throttle off its minimum (ArduCopter's 'not throttle_zero')."""
        return self.throttle_present(params) and self.stick(params, "throttle") > 0.05
