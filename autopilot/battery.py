"""Battery monitor (AP_BattMonitor's analog backend): the voltage and current the HAL measures, the charge
and energy used integrated from them, the remaining charge against BATT_CAPACITY, and ArduCopter's
failsafe levels.  The battery itself is the world's (``sitl/world/battery.py``).
"""

from __future__ import annotations

from autopilot.params import ParamSource

OK, LOW, CRITICAL = 0, 1, 2
LEVEL_NAMES = {LOW: "low", CRITICAL: "critical"}


class Battery:
    def __init__(self) -> None:
        self.consumed_mah = 0.0
        self.consumed_wh = 0.0      # energy drawn [Wh] (BAT.EnrgTot)
        self.current = 0.0          # [A]
        self.voltage = 0.0          # [V]
        self.failsafe = OK          # as AP_BattMonitor: never goes back down while powered
        self._below_s = {LOW: 0.0, CRITICAL: 0.0}    # how long the voltage has been under each threshold

    def check_failsafe(self, params: ParamSource, dt: float) -> int:
        """Update the failsafe level (ArduPilot's voltage-with-timer and remaining-mAh rules); returns a newly
        reached level (LOW or CRITICAL), else OK."""
        remaining_mah = params["BATT_CAPACITY"] - self.consumed_mah
        level = OK
        for lvl, volt, mah in ((LOW, params["BATT_LOW_VOLT"], params["BATT_LOW_MAH"]),
                               (CRITICAL, params["BATT_CRT_VOLT"], params["BATT_CRT_MAH"])):
            if volt > 0.0 and self.voltage < volt:
                self._below_s[lvl] += dt
            else:
                self._below_s[lvl] = 0.0
            voltage_failed = volt > 0.0 and self._below_s[lvl] >= max(params["BATT_LOW_TIMER"], dt)
            mah_failed = mah > 0.0 and params["BATT_CAPACITY"] > 0 and remaining_mah < mah
            if voltage_failed or mah_failed:
                level = lvl
        if level > self.failsafe:
            self.failsafe = level
            return level
        return OK

    def update(self, voltage: float, current: float, dt: float) -> None:
        """A measurement: the voltage [V] and current [A] now, ``dt`` s after the last."""
        self.voltage, self.current = voltage, current
        self.consumed_mah += current * dt / 3.6
        self.consumed_wh += voltage * current * dt / 3600.0

    def reset_remaining(self, params: ParamSource, percentage: float) -> None:
        """AP_BattMonitor_Backend::reset_remaining: ``percentage`` [%] left; the failsafe is judged afresh."""
        pct = max(0.0, min(100.0, percentage))
        self.consumed_mah = (100.0 - pct) * 0.01 * params["BATT_CAPACITY"]
        self.consumed_wh = self.consumed_mah * 0.001 * self.voltage
        self.failsafe = OK
        self._below_s = {LOW: 0.0, CRITICAL: 0.0}

    def remaining_fraction(self, params: ParamSource) -> float:
        capacity = params["BATT_CAPACITY"]
        return max(0.0, 1.0 - self.consumed_mah / capacity) if capacity > 0 else 1.0
