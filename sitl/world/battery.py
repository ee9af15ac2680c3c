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

The state is a flat array (:data:`BATTERY`) and the arithmetic plain functions over it, so the flight core
(:func:`sitl.core.flightcore.run_chunk`) updates the battery in the loop periods it runs, compiled, with the
same numbers :class:`SimBattery` gives the harness for the periods it runs itself.
"""

from __future__ import annotations

import numpy as np

from autopilot.layout import Layout
from sitl.world.dynamics import K_KM, S_ROTOR, U_SUPPLY
from sitl.world.sensorkernel import W_BATTERY

EMPTY_PER_FULL = 3.5 / 4.2
UPDATE_PERIODS = 40            # updated every 40 loop periods (10 Hz at 400 Hz), at fixed period numbers

BATTERY = Layout("the flight battery")
BT_FULL_V, BT_CAPACITY_AH, BT_EFFICIENCY, BT_IDLE_W, BT_RESISTANCE = BATTERY.fields_of(
    "BT_FULL_V", "BT_CAPACITY_AH", "BT_EFFICIENCY", "BT_IDLE_W", "BT_RESISTANCE")   # SIM_BATT_* [V], [Ah], -, [W], [ohm]
BT_USED_AH, BT_VOLTAGE, BT_CURRENT = BATTERY.fields_of("BT_USED_AH", "BT_VOLTAGE", "BT_CURRENT")   # [Ah], [V], [A]
BT_LEN = BATTERY.size


def battery_draw(b, w0: float, w1: float, w2: float, w3: float, km: float, dt: float) -> None:
    """The rotors at speeds ``w0``..``w3`` [rad/s] (drag-moment coefficient ``km``) for ``dt`` s: the current,
    the terminal voltage and the charge used (the module's model)."""
    full, capacity = b[BT_FULL_V], b[BT_CAPACITY_AH]
    power = km * (w0 * w0 * w0 + w1 * w1 * w1 + w2 * w2 * w2 + w3 * w3 * w3) / b[BT_EFFICIENCY] + b[BT_IDLE_W]
    remaining = max(0.0, 1.0 - b[BT_USED_AH] / capacity) if capacity > 0.0 else 1.0
    empty = full * EMPTY_PER_FULL
    open_circuit = full - (full - empty) * (1.0 - remaining)
    current = power / max(open_circuit, 1e-3)
    b[BT_CURRENT] = current
    b[BT_VOLTAGE] = max(0.0, open_circuit - current * b[BT_RESISTANCE])
    b[BT_USED_AH] += current * dt / 3600.0


def battery_supply(b) -> float:
    """The rotors' share of their top speed the voltage allows."""
    full = b[BT_FULL_V]
    return min(1.0, b[BT_VOLTAGE] / full) if full > 0.0 else 0.0


def battery_tick(b, s, k, u, w, dt: float) -> None:
    """The battery's update in a loop period (``dt`` s since the last; 0: none, only its effects): drawn by
    the rotors of the world's state ``s`` (coefficients ``k``), its supply into the physics inputs ``u`` and
    its voltage and current into the sensors' ``w``."""
    if dt > 0.0:
        battery_draw(b, s[S_ROTOR], s[S_ROTOR + 1], s[S_ROTOR + 2], s[S_ROTOR + 3], k[K_KM], dt)
    u[U_SUPPLY] = battery_supply(b)
    w[W_BATTERY], w[W_BATTERY + 1] = b[BT_VOLTAGE], b[BT_CURRENT]


#: the functions the flight core compiles, callees first
COMPILED = (battery_draw, battery_supply, battery_tick)


class SimBattery:
    """The battery's array (:attr:`b`, :data:`BATTERY`) and its configuration from the parameters."""

    def __init__(self) -> None:
        b = self.b = np.zeros(BT_LEN)
        b[BT_FULL_V] = b[BT_VOLTAGE] = 12.6
        b[BT_EFFICIENCY], b[BT_IDLE_W], b[BT_RESISTANCE] = 0.6, 2.0, 0.02

    def configure(self, p) -> None:
        """SIM_BATT_*; a new voltage or capacity starts a charged battery (as ArduPilot's)."""
        b = self.b
        full, capacity = p["SIM_BATT_VOLTAGE"], p["SIM_BATT_CAP_AH"]
        if (full, capacity) != (b[BT_FULL_V], b[BT_CAPACITY_AH]):
            b[BT_FULL_V], b[BT_CAPACITY_AH] = full, capacity
            b[BT_USED_AH] = 0.0
            b[BT_VOLTAGE] = full
        # (an efficiency at or below 0 would give no power or negative power: the smallest one that is physical)
        b[BT_EFFICIENCY] = max(0.01, p["SIM_BATT_EFF"])
        b[BT_IDLE_W], b[BT_RESISTANCE] = p["SIM_BATT_IDLE_W"], p["SIM_BATT_RESIST"]

    def update(self, rotor_speed, moment_coefficient: float, dt: float) -> None:
        w0, w1, w2, w3 = rotor_speed
        battery_draw(self.b, w0, w1, w2, w3, moment_coefficient, dt)

    @property
    def voltage(self) -> float:
        return float(self.b[BT_VOLTAGE])

    @property
    def current(self) -> float:
        return float(self.b[BT_CURRENT])

    @property
    def used_ah(self) -> float:
        return float(self.b[BT_USED_AH])

    @used_ah.setter
    def used_ah(self, value: float) -> None:
        self.b[BT_USED_AH] = value

    @property
    def supply(self) -> float:
        """The rotors' share of their top speed the voltage allows."""
        return float(battery_supply(self.b))
