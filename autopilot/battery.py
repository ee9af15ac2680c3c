"""Battery monitor: voltage, current and consumption estimated from the rotors.

The simulator has no electrical model, so the firmware estimates the draw as a
real ESC-telemetry monitor would from rotor speeds: the aerodynamic power of
each rotor is its drag moment times its speed, P = k_M Omega^3, divided by
BATT_EFFICIENCY.  Voltage falls linearly from full to empty with the charge
used, minus a sag over BATT_RESISTANCE.
"""

from __future__ import annotations


class Battery:
    def __init__(self) -> None:
        self.consumed_mah = 0.0
        self.current = 0.0          # [A]
        self.voltage = 0.0          # [V]

    def update(self, params, rotor_speed, dt: float) -> None:
        k_m = params["MDL_KM"]
        power = sum(k_m * w * w * w for w in rotor_speed) / params["BATT_EFFICIENCY"] + params["BATT_IDLE_W"]
        cells = params["BATT_CELLS"]
        full, empty = 4.2 * cells, 3.5 * cells
        remaining = self.remaining_fraction(params)
        open_circuit = empty + (full - empty) * remaining
        self.current = power / max(open_circuit, 1e-3)
        self.voltage = max(0.0, open_circuit - self.current * params["BATT_RESISTANCE"])
        self.consumed_mah += self.current * dt / 3.6

    def remaining_fraction(self, params) -> float:
        capacity = params["BATT_CAPACITY"]
        return max(0.0, 1.0 - self.consumed_mah / capacity) if capacity > 0 else 1.0
