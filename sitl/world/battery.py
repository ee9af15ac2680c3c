"""The flight battery (ArduPilot SITL's SIM_Battery role): the rotors' power drawn from it, its voltage
sagging under load and falling with its charge -- and the rotors' top speed following the voltage, so a
tired battery really climbs slower.

Model (per update of ``dt`` s, the rotors at speeds Omega_i):

* power P = sum(k_M Omega_i^3) / SIM_BATT_EFF + SIM_BATT_IDLE_W (aerodynamic power of each rotor, its drag
  moment times its speed, through the motors' and ESCs' efficiency);
* open-circuit voltage V_oc = V_full - (V_full - V_empty) * (1 - remaining), V_full = SIM_BATT_VOLTAGE, V_empty
  = V_full * 3.5 / 4.2 (lithium cells), remaining = 1 - used / SIM_BATT_CAP_AH (0: unlimited, as ArduPilot's
  default: the voltage then only sags);
* current I = P / V_oc; terminal voltage V = V_oc - I * SIM_BATT_RESIST; used += I dt.

The motors: an ESC drives its motor at a share of what the supply allows, and a DC motor's speed is
proportional to its voltage, so the rotors' speeds scale with V / V_full (:data:`sitl.world.dynamics.U_SUPPLY`).
R_mot and K_mot of Table 1 cannot serve here (see the airframe file): this is their documented equivalent.
The firmware's battery monitor measures V and I (:mod:`autopilot.battery`).
"""

from __future__ import annotations

from collections.abc import Sequence

EMPTY_PER_FULL = 3.5 / 4.2
UPDATE_PERIODS = 40            # updated every 40 loop periods (10 Hz at 400 Hz), at fixed period numbers


class SimBattery:
    def __init__(self) -> None:
        self.full_v = 12.6
        self.capacity_ah = 0.0
        self.efficiency, self.idle_w, self.resistance = 0.6, 2.0, 0.02
        self.used_ah = 0.0
        self.voltage = self.full_v
        self.current = 0.0

    def configure(self, p) -> None:
        """SIM_BATT_*; a new voltage or capacity starts a charged battery (as ArduPilot's)."""
        full, capacity = p["SIM_BATT_VOLTAGE"], p["SIM_BATT_CAP_AH"]
        if (full, capacity) != (self.full_v, self.capacity_ah):
            self.full_v, self.capacity_ah = full, capacity
            self.used_ah = 0.0
            self.voltage = full
        # (an efficiency at or below 0 would give no power or negative power: the smallest one that is physical)
        self.efficiency = max(0.01, p["SIM_BATT_EFF"])
        self.idle_w, self.resistance = p["SIM_BATT_IDLE_W"], p["SIM_BATT_RESIST"]

    def update(self, rotor_speed: Sequence[float], moment_coefficient: float, dt: float) -> None:
        w0, w1, w2, w3 = rotor_speed
        power = moment_coefficient * (w0 * w0 * w0 + w1 * w1 * w1 + w2 * w2 * w2 + w3 * w3 * w3) / self.efficiency \
            + self.idle_w
        remaining = max(0.0, 1.0 - self.used_ah / self.capacity_ah) if self.capacity_ah > 0.0 else 1.0
        empty = self.full_v * EMPTY_PER_FULL
        open_circuit = self.full_v - (self.full_v - empty) * (1.0 - remaining)
        self.current = power / max(open_circuit, 1e-3)
        self.voltage = max(0.0, open_circuit - self.current * self.resistance)
        self.used_ah += self.current * dt / 3600.0

    @property
    def supply(self) -> float:
        """The rotors' share of their top speed the voltage allows."""
        return min(1.0, self.voltage / self.full_v) if self.full_v > 0.0 else 0.0
