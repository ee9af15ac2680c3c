"""Battery monitor (AP_BattMonitor's analog backend): the voltage and current the HAL measures, the charge
and energy used integrated from them, the remaining charge against BATT_CAPACITY, and ArduCopter's
failsafe levels.  The battery itself is the world's (``sitl/world/battery.py``).

The monitor's state lives in the flight core's arrays (the ``CK0`` block of ``f``) and its arithmetic is
:mod:`autopilot.core.checks`' (:func:`~autopilot.core.checks.battery_read`,
:func:`~autopilot.core.checks.battery_levels`), which the firmware's vehicle task -- or the flight core in a
quiet loop period -- runs; :class:`Battery` shows and resets it.
"""

from __future__ import annotations

from autopilot.core.checks import BATT_CRITICAL, BATT_LOW, BATT_OK, battery_levels, remaining_fraction
from autopilot.core.layout import (
    CK0,
    CK_BAT_A,
    CK_BAT_LEVEL,
    CK_BAT_MAH,
    CK_BAT_V,
    CK_BAT_WH,
    CK_BELOW,
    G_BATT_CAP,
    G_BATT_CRT_MAH,
    G_BATT_CRT_V,
    G_BATT_LOW_MAH,
    G_BATT_LOW_V,
    G_BATT_TIMER,
    Floats,
)
from autopilot.core.loop import FastLoop
from autopilot.params import ParamSource

OK, LOW, CRITICAL = BATT_OK, BATT_LOW, BATT_CRITICAL
LEVEL_NAMES = {LOW: "low", CRITICAL: "critical"}


def configure_levels(g: Floats, params: ParamSource) -> None:
    """The failsafe levels' parameters into the flight core's configuration ``g``."""
    g[G_BATT_CAP], g[G_BATT_LOW_V], g[G_BATT_LOW_MAH] = (params["BATT_CAPACITY"], params["BATT_LOW_VOLT"],
                                                         params["BATT_LOW_MAH"])
    g[G_BATT_CRT_V], g[G_BATT_CRT_MAH], g[G_BATT_TIMER] = (params["BATT_CRT_VOLT"], params["BATT_CRT_MAH"],
                                                           params["BATT_LOW_TIMER"])


class Battery:
    """The monitor's state in ``fast``'s arrays (its own, without one)."""

    def __init__(self, fast: FastLoop | None = None) -> None:
        self.fast = fast if fast is not None else FastLoop()

    def _get(self, field: int) -> float:
        return float(self.fast.f[CK0 + field])

    def _put(self, field: int, value: float) -> None:
        self.fast.f[CK0 + field] = value

    @property
    def voltage(self) -> float:
        """[V]"""
        return self._get(CK_BAT_V)

    @voltage.setter
    def voltage(self, value: float) -> None:
        self._put(CK_BAT_V, value)

    @property
    def current(self) -> float:
        """[A]"""
        return self._get(CK_BAT_A)

    @property
    def consumed_mah(self) -> float:
        return self._get(CK_BAT_MAH)

    @consumed_mah.setter
    def consumed_mah(self, value: float) -> None:
        self._put(CK_BAT_MAH, value)

    @property
    def consumed_wh(self) -> float:
        """Energy drawn [Wh] (BAT.EnrgTot)."""
        return self._get(CK_BAT_WH)

    @property
    def failsafe(self) -> int:
        """The failsafe level reached (as AP_BattMonitor: never goes back down while powered)."""
        return int(self._get(CK_BAT_LEVEL))

    def check_failsafe(self, params: ParamSource, dt: float) -> int:
        """Update the failsafe level (ArduPilot's voltage-with-timer and remaining-mAh rules) from the voltage
        and charge used as they stand; returns a newly reached level (LOW or CRITICAL), else OK."""
        fast = self.fast
        configure_levels(fast.g, params)
        return int(battery_levels(fast.f, fast.g, dt))

    def reset_remaining(self, params: ParamSource, percentage: float) -> None:
        """AP_BattMonitor_Backend::reset_remaining: ``percentage`` [%] left; the failsafe is judged afresh."""
        pct = max(0.0, min(100.0, percentage))
        self._put(CK_BAT_MAH, (100.0 - pct) * 0.01 * params["BATT_CAPACITY"])
        self._put(CK_BAT_WH, self.consumed_mah * 0.001 * self.voltage)
        self._put(CK_BAT_LEVEL, OK)
        self._put(CK_BELOW, 0.0)
        self._put(CK_BELOW + 1, 0.0)

    def remaining_fraction(self, params: ParamSource) -> float:
        return remaining_fraction(self.consumed_mah, params["BATT_CAPACITY"])
