"""Airframe description, loaded from ``params/airframes/*.yaml``.

Every quantity is SI.  Each YAML entry is ``{value: ..., unit: ...}`` (or a bare
number); the unit is documentation for people, checked only for presence.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path

import yaml

from autopilot.params import load_yaml, shipped_data

GEOMETRIES = ("x", "plus")
FIDELITIES = ("rigid_body", "paper")


class AirframeError(ValueError):
    """An airframe file or override is invalid; the message names the file and key."""


@dataclass(frozen=True, slots=True)
class Airframe:
    name: str
    geometry: str                 # "x" | "plus"
    fidelity: str                 # "rigid_body" | "paper"
    mass: float                   # m [kg]
    inertia_xx: float             # I_xx [kg m^2]
    inertia_yy: float             # I_yy [kg m^2]
    inertia_zz: float             # I_zz [kg m^2]
    arm_length: float             # l [m]
    rotor_inertia: float          # J_r [kg m^2]
    thrust_coefficient: float     # k_f [N s^2]
    moment_coefficient: float     # k_M [N m s^2]
    drag_translational: tuple[float, float, float]          # K_t [N s/m]
    drag_rotational: tuple[float, float, float]             # K_r corrected [N m s]
    drag_rotational_as_printed: tuple[float, float, float]  # K_r of Table 1 [N m s]
    gravity: float                # g [m/s^2]
    rotor_speed_min: float        # [rad/s]
    rotor_speed_max: float        # [rad/s]
    motor_time_constant: float    # [s]
    motor_resistance: float = 0.0     # R_mot (unused, see the airframe file)
    motor_torque_constant: float = 0.0  # K_mot (unused)

    @property
    def hover_rotor_speed(self) -> float:
        """Omega_hover = sqrt(m g / (4 k_f)) [rad/s]."""
        return math.sqrt(self.mass * self.gravity / (4.0 * self.thrust_coefficient))

    @property
    def thrust_to_weight(self) -> float:
        return 4.0 * self.thrust_coefficient * self.rotor_speed_max ** 2 / (self.mass * self.gravity)

    def replace(self, **changes) -> Airframe:
        """A copy with some fields changed, validated like a loaded file."""
        return _validated(dataclasses.replace(self, **changes), "<override>")

    def scaled(self, mass: float = 1.0, inertia: float = 1.0) -> Airframe:
        """A perturbed copy: the mass and the inertia (all three axes) times these factors."""
        return self.replace(mass=self.mass * mass, inertia_xx=self.inertia_xx * inertia,
                            inertia_yy=self.inertia_yy * inertia, inertia_zz=self.inertia_zz * inertia)


_VECTORS = {"drag_translational", "drag_rotational", "drag_rotational_as_printed"}
_STRINGS = {"name", "geometry", "fidelity"}


def _validated(af: Airframe, origin: str) -> Airframe:
    if af.geometry not in GEOMETRIES:
        raise AirframeError(f"{origin}: geometry: {af.geometry!r} is not one of {', '.join(GEOMETRIES)}")
    if af.fidelity not in FIDELITIES:
        raise AirframeError(f"{origin}: fidelity: {af.fidelity!r} is not one of {', '.join(FIDELITIES)}")
    positive = ("mass", "inertia_xx", "inertia_yy", "inertia_zz", "arm_length", "thrust_coefficient",
                "moment_coefficient", "gravity", "rotor_speed_max", "motor_time_constant")
    for key in positive:
        value = getattr(af, key)
        if not (math.isfinite(value) and value > 0.0):
            raise AirframeError(f"{origin}: {key}: must be a positive finite number, got {value!r}")
    for key in ("rotor_inertia", "rotor_speed_min"):
        value = getattr(af, key)
        if not (math.isfinite(value) and value >= 0.0):
            raise AirframeError(f"{origin}: {key}: must be a finite number >= 0, got {value!r}")
    if af.rotor_speed_min >= af.rotor_speed_max:
        raise AirframeError(f"{origin}: rotor_speed_min must be below rotor_speed_max")
    for key in _VECTORS:
        vec = getattr(af, key)
        if len(vec) != 3 or not all(math.isfinite(v) and v >= 0.0 for v in vec):
            raise AirframeError(f"{origin}: {key}: needs three finite numbers >= 0, got {vec!r}")
    return af


def load_airframe(path: str | Path | None = None) -> Airframe:
    """Load an airframe file; ``None`` is the default (Table 1, X geometry).

    A bare name such as ``table1_plus`` selects a shipped airframe.
    """
    if path is None:
        path = "table1_x"
    p = Path(path)
    if p.suffix not in (".yaml", ".yml") and not p.exists():
        shipped = shipped_data() / "airframes" / f"{path}.yaml"
        if not shipped.is_file():
            raise AirframeError(f"{path}: no such airframe file or shipped airframe")
        text, origin = shipped.read_text(), f"params/airframes/{path}.yaml"
    else:
        try:
            text, origin = p.read_text(), str(p)
        except OSError as exc:
            raise AirframeError(f"{p}: cannot read: {exc.strerror}") from None
    try:
        doc = load_yaml(text)
    except yaml.YAMLError as exc:
        raise AirframeError(f"{origin}: not valid YAML: {exc}") from None
    if not isinstance(doc, dict):
        raise AirframeError(f"{origin}: expected a mapping of airframe keys")
    fields = {f.name: f for f in dataclasses.fields(Airframe)}
    unknown = set(doc) - set(fields)
    if unknown:
        raise AirframeError(f"{origin}: unknown keys {sorted(unknown)}")
    values: dict[str, object] = {}
    for name, field in fields.items():
        if name not in doc:
            if field.default is not dataclasses.MISSING:
                continue
            raise AirframeError(f"{origin}: {name}: missing")
        raw = doc[name]
        if isinstance(raw, dict):
            if "value" not in raw:
                raise AirframeError(f"{origin}: {name}: needs a 'value' (and a 'unit')")
            raw = raw["value"]
        try:
            if name in _STRINGS:
                values[name] = str(raw)
            elif name in _VECTORS:
                values[name] = tuple(float(v) for v in raw)
            else:
                values[name] = float(raw)
        except (TypeError, ValueError):
            raise AirframeError(f"{origin}: {name}: {raw!r} is not a valid value") from None
    return _validated(Airframe(**values), origin)  # type: ignore[arg-type]   # each value checked above
