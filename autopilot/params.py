"""The typed parameter registry (ArduPilot-style names, metadata from YAML).

Defaults and metadata live in ``params/*.yaml`` (installed as the package
``xquad_params``).  A YAML file holds two sections:

``params``
    one entry per parameter: ``{type, default, min, max, unit, description}``.
``pid_groups``
    a PID controller group ``PREFIX`` expands into ``PREFIX_P``, ``_I``, ``_D``,
    ``_FF``, ``_IMAX`` and ``_FLTD`` (ArduPilot's AC_PID names), with units
    derived from the group's ``unit_in`` / ``unit_out``.

Every value is stored exactly as MAVLink will carry it: REAL32 values are
rounded to float32 on the way in, integers are Python ints, so a PARAM_VALUE
echo is bit-identical to what was stored.  :meth:`ParameterRegistry.set`
stores a value as AP_Param::set_float does (:meth:`ParamSpec.coerce`: finite, integers
clamped to their type; the YAML range is documentation) or raises a specific error, leaving the stored value untouched.  Controllers read values between ticks:
:attr:`ParameterRegistry.version` increments on every change.

A subsystem that must be reconfigured when its parameters change (the controllers' gains, the fence, the
weather, a channel's SRn_* rates) subscribes (:meth:`ParameterRegistry.subscribe`): its owner applies the
subscription when it chooses (the firmware at the start of a loop period), and the callback runs only when
one of the names it read the last time it ran has changed -- the names are recorded as it reads them, so
they cannot drift from the code.
"""

from __future__ import annotations

import functools
import math
import struct
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from importlib import resources
from importlib.abc import Traversable
from pathlib import Path
from typing import Any

import yaml

MAX_NAME_LEN = 16

#: MAVLink MAV_PARAM_TYPE numbers of the supported types.
PARAM_TYPES = {"UINT8": 1, "INT8": 2, "UINT16": 3, "INT16": 4, "UINT32": 5, "INT32": 6, "REAL32": 9}
_INT_RANGES = {
    "UINT8": (0, 2**8 - 1), "INT8": (-(2**7), 2**7 - 1),
    "UINT16": (0, 2**16 - 1), "INT16": (-(2**15), 2**15 - 1),
    "UINT32": (0, 2**32 - 1), "INT32": (-(2**31), 2**31 - 1),
}

# PID group members: suffix -> (unit template, description template, default range)
_PID_TERMS = {
    "P": ("{out}/({in_})", "proportional gain", (0.0, 1000.0)),
    "I": ("{out}/({in_} s)", "integral gain", (0.0, 10000.0)),
    "D": ("{out} s/({in_})", "derivative gain (of the error in the ATC_RAT rate loops, as AC_PID; of the measurement in the others)", (0.0, 100.0)),
    "FF": ("{out}/({in_})", "feed-forward gain on the target", (0.0, 1000.0)),
    "IMAX": ("{out}", "integrator limit (magnitude)", (0.0, 10000.0)),
    "FLTD": ("Hz", "derivative low-pass cut-off, 0 = unfiltered", (0.0, 1000.0)),
}


class ParameterError(ValueError):
    """Base class of every rejected parameter operation."""


class UnknownParameterError(ParameterError, KeyError):
    """No parameter has this name (or index)."""

    def __str__(self) -> str:  # KeyError would repr() the message
        return str(self.args[0]) if self.args else ""


class ParameterValueError(ParameterError):
    """The value is not a number or not finite.

    ``reason`` is the short form (``"not finite"``) for a STATUSTEXT.
    """

    def __init__(self, message: str, reason: str = ""):
        super().__init__(message)
        self.reason = reason or message


class ParameterFileError(ParameterError):
    """A parameter definition file is malformed; the message names file and key."""


def to_float32(value: float) -> float:
    """Round ``value`` to the nearest IEEE-754 single (what MAVLink carries)."""
    return float(struct.unpack("<f", struct.pack("<f", value))[0])


@dataclass(frozen=True, slots=True)
class ParamSpec:
    """Metadata of one parameter."""

    name: str
    type: str          # one of PARAM_TYPES
    default: float | int
    min: float
    max: float
    unit: str
    description: str

    @property
    def mav_type(self) -> int:
        return PARAM_TYPES[self.type]

    @property
    def is_integer(self) -> bool:
        return self.type != "REAL32"

    def coerce(self, value: object) -> float | int:
        """``value`` as AP_Param::set_float stores it (what a PARAM_SET, a ``.parm`` line or the API sets), or
        ParameterValueError: a float parameter takes any finite value as its float32; an integer parameter
        the value plus 0.01 away from zero (so 2.9999999 is 3), truncated and clamped to its type's range
        (FLTMODE1 300 is 127).  The documented range (:attr:`min`, :attr:`max`) is the ground station's
        metadata, not a limit: ArduPilot stores a value outside it as sent.  A value that is not finite
        (NaN, infinite, or beyond float32) raises :class:`NonFiniteValueError` (ArduPilot ignores it)."""
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ParameterValueError(f"{self.name}: value {value!r} is not a number", "not a number")
        if not math.isfinite(value):
            raise NonFiniteValueError(f"{self.name}: value {value!r} is not finite", "not finite")
        if self.is_integer:
            lo, hi = _INT_RANGES[self.type]
            if isinstance(value, int):
                whole = value
            else:
                f = _float32_or_raise(self.name, value)
                whole = int(to_float32(f + (_ROUNDING if f >= 0.0 else -_ROUNDING)))     # truncates towards 0
            return lo if whole < lo else hi if whole > hi else whole
        return _float32_or_raise(self.name, float(value))

    def in_documented_range(self, value: float | int) -> bool:
        """Whether ``value`` lies within the YAML's range (what a ground station's metadata would say)."""
        return self.min <= value <= self.max


#: AP_Param::set_float's rounding_addition: an integer parameter is sent as a float and truncated
_ROUNDING = 0.01


class NonFiniteValueError(ParameterValueError):
    """NaN, an infinity or a value beyond float32: ArduPilot's set_float ignores it (GCS_Param sends no reply)."""


def _float32_or_raise(name: str, value: float) -> float:
    try:
        return to_float32(value)
    except OverflowError:                  # beyond float32: what MAVLink would carry as an infinity
        raise NonFiniteValueError(f"{name}: value {value!r} is beyond float32", "not finite") from None


#: The declared schema of the YAML files: for each kind of mapping, key -> (the types its value may have,
#: required).  :func:`check_schema` holds a mapping to it before anything reads it.
_NUMBER = (int, float)
PARAM_ENTRY_SCHEMA: dict[str, tuple[tuple[type, ...], bool]] = {
    "type": ((str,), True), "default": (_NUMBER, True), "min": (_NUMBER, True), "max": (_NUMBER, True),
    "unit": ((str,), False), "description": ((str,), True),
}
PID_TERM_SCHEMA: dict[str, tuple[tuple[type, ...], bool]] = {
    "default": (_NUMBER, False), "min": (_NUMBER, False), "max": (_NUMBER, False),
}
FILE_SCHEMA: dict[str, tuple[tuple[type, ...], bool]] = {
    "params": ((dict, type(None)), False), "pid_groups": ((dict, type(None)), False), "group": ((str,), False),
    "description": ((str,), False),
}



def _pid_group_schema() -> dict[str, tuple[tuple[type, ...], bool]]:
    terms: dict[str, tuple[tuple[type, ...], bool]] = {t: ((dict, int, float), False) for t in _PID_TERMS}
    return {"description": ((str,), True), "unit_in": ((str,), False), "unit_out": ((str,), False), **terms}

def check_schema(value: object, schema: dict[str, tuple[tuple[type, ...], bool]], where: str) -> Mapping[str, Any]:
    """``value`` as a mapping that follows ``schema`` -- no unknown key, every required one, each of its
    declared types (a YAML boolean is no number) -- else ParameterFileError naming ``where`` and the key."""
    if not isinstance(value, Mapping):
        raise ParameterFileError(f"{where}: expected a mapping of {', '.join(schema)}")
    unknown = sorted(str(k) for k in value if k not in schema)
    if unknown:
        raise ParameterFileError(f"{where}: unknown keys {unknown}")
    missing = [k for k, (_, required) in schema.items() if required and k not in value]
    if missing:
        raise ParameterFileError(f"{where}: missing {', '.join(missing)}")
    for key, v in value.items():
        types = schema[key][0]
        if isinstance(v, bool) or not isinstance(v, types):
            kinds = " or ".join("null" if t is type(None) else "number" if t in _NUMBER else t.__name__
                                for t in dict.fromkeys(types))
            raise ParameterFileError(f"{where}: {key}: {v!r} is not a {kinds}")
    return value


def _spec_from_entry(name: str, entry: Mapping[str, Any], origin: str) -> ParamSpec:
    if len(name) > MAX_NAME_LEN or not name.replace("_", "").isalnum() or name.upper() != name:
        raise ParameterFileError(f"{origin}: {name}: names are upper case, [A-Z0-9_], at most {MAX_NAME_LEN} characters")
    entry = check_schema(entry, PARAM_ENTRY_SCHEMA, f"{origin}: {name}")
    ptype = entry["type"]
    if ptype not in PARAM_TYPES:
        raise ParameterFileError(f"{origin}: {name}: type {ptype!r} is not one of {', '.join(PARAM_TYPES)}")
    lo, hi = entry["min"], entry["max"]
    if ptype in _INT_RANGES:
        tlo, thi = _INT_RANGES[ptype]
        if lo < tlo or hi > thi:
            raise ParameterFileError(f"{origin}: {name}: range {lo}..{hi} does not fit {ptype}")
    if not (isinstance(lo, (int, float)) and isinstance(hi, (int, float)) and lo <= hi):
        raise ParameterFileError(f"{origin}: {name}: min {lo!r} must be a number not above max {hi!r}")
    if ptype == "REAL32":     # (a float's range as float32 holds it, as its values: 0.001 is 0.0010000000475)
        lo, hi = to_float32(float(lo)), to_float32(float(hi))
    spec = ParamSpec(name, ptype, 0, float(lo), float(hi), str(entry.get("unit", "")), str(entry["description"]))
    try:
        default = spec.coerce(entry["default"])
    except ParameterValueError as exc:
        raise ParameterFileError(f"{origin}: {name}: default: {exc}") from None
    if (spec.is_integer and default != entry["default"]) or not spec.in_documented_range(default):
        raise ParameterFileError(f"{origin}: {name}: default {entry['default']!r} is not a {ptype} in {lo}..{hi}")
    return ParamSpec(name, ptype, default, spec.min, spec.max, spec.unit, spec.description)


PID_GROUP_SCHEMA = _pid_group_schema()


def _expand_pid_group(prefix: str, group: Mapping[str, Any], origin: str) -> list[ParamSpec]:
    group = check_schema(group, PID_GROUP_SCHEMA, f"{origin}: pid group {prefix}")
    unit_in, unit_out = group.get("unit_in", ""), group.get("unit_out", "")
    specs = []
    for term, (unit_t, desc_t, (lo, hi)) in _PID_TERMS.items():
        term_entry = group.get(term, {})
        if not isinstance(term_entry, Mapping):
            term_entry = {"default": term_entry}         # a term given as its default alone
        term_entry = check_schema(term_entry, PID_TERM_SCHEMA, f"{origin}: pid group {prefix}: {term}")
        entry = {
            "type": "REAL32",
            "default": term_entry.get("default", 0.0),
            "min": term_entry.get("min", lo),
            "max": term_entry.get("max", hi),
            "unit": unit_t.format(in_=unit_in, out=unit_out),
            "description": f"{group['description']}: {desc_t}",
        }
        specs.append(_spec_from_entry(f"{prefix}_{term}", entry, origin))
    return specs


#: PyYAML's libyaml-backed loader where its wheel has it (about 10x faster: the defaults are read at every
#: start), else the pure-Python one -- the same documents either way
_SAFE_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def load_yaml(text: str) -> Any:
    """``yaml.safe_load`` of ``text`` (raises ``yaml.YAMLError``), with libyaml when it is there."""
    return yaml.load(text, Loader=_SAFE_LOADER)  # noqa: S506 - a safe loader


def load_specs(path: Path | str, text: str | None = None) -> list[ParamSpec]:
    """Parse one parameter definition file into specs (in file order)."""
    origin = str(path)
    try:
        doc = load_yaml(text if text is not None else Path(path).read_text())
    except yaml.YAMLError as exc:
        raise ParameterFileError(f"{origin}: not valid YAML: {exc}") from None
    doc = check_schema(doc, FILE_SCHEMA, origin)
    specs: list[ParamSpec] = []
    for prefix, group in (doc.get("pid_groups") or {}).items():
        specs.extend(_expand_pid_group(prefix, group, origin))
    for name, entry in (doc.get("params") or {}).items():
        specs.append(_spec_from_entry(name, entry, origin))
    return specs


def shipped_data() -> Traversable:
    """The shipped ``params/`` folder: the installed package ``xquad_params``, or -- run from a checkout
    that is not installed (``python tools/step_response.py``) -- the repository's ``params/``."""
    try:
        return resources.files("xquad_params")
    except ModuleNotFoundError:
        checkout = Path(__file__).resolve().parent.parent / "params"
        if not checkout.is_dir():
            raise
        return checkout


def default_spec_files() -> list[tuple[str, str]]:
    """(name, text) of every shipped ``params/*.yaml``, sorted by file name."""
    root = shipped_data()
    return sorted(
        (entry.name, entry.read_text()) for entry in root.iterdir() if entry.name.endswith(".yaml") and entry.is_file()
    )


@functools.lru_cache(maxsize=1)
def shipped_specs() -> tuple[ParamSpec, ...]:
    """The specs of every shipped ``params/*.yaml`` (:func:`default_spec_files`), parsed once per process: the
    files do not change while it runs and a spec is frozen, so every registry shares them (a swarm's
    hundred vehicles would parse them a hundred times, 30 ms each)."""
    specs: list[ParamSpec] = []
    for fname, text in default_spec_files():
        specs.extend(load_specs(f"params/{fname}", text))
    return tuple(specs)


#: the centi-units ArduPilot stores some parameters in, and the unit :meth:`ParameterRegistry.scaled` gives
CENTI_UNITS = {"cm": "m", "cm/s": "m/s", "cm/s^2": "m/s^2", "cdeg": "deg", "cdeg/s": "deg/s", "cdeg/s^2": "deg/s^2"}


class ParamReader:
    """The registry as a subscriber's callback sees it: every name it reads is recorded."""

    __slots__ = ("_registry", "read")

    def __init__(self, registry: ParameterRegistry) -> None:
        self._registry = registry
        self.read: set[str] = set()

    def get(self, name: str) -> float | int:
        self.read.add(name)
        return self._registry.get(name)

    __getitem__ = get

    def __contains__(self, name: object) -> bool:
        return name in self._registry

    def spec(self, name: str) -> ParamSpec:
        return self._registry.spec(name)

    def scaled(self, name: str) -> float:
        self.read.add(name)
        return self._registry.scaled(name)


class Subscription:
    """A subsystem's interest in the parameters it reads (:meth:`ParameterRegistry.subscribe`)."""

    def __init__(self, registry: ParameterRegistry, apply: Callable[[ParamReader], None]) -> None:
        self._registry = registry
        self._apply = apply
        self.names: frozenset[str] = frozenset()     # what the callback read when it last ran
        self.dirty = True                            # it has not run yet, or one of its names changed
        self.runs = 0

    def apply(self) -> bool:
        """Run the callback if one of its names changed since it last ran (or it never ran): True if it ran.
        The names it reads this time are the ones watched from now on (even if it raises)."""
        if not self.dirty:
            return False
        self.dirty = False
        reader = ParamReader(self._registry)
        try:
            self._apply(reader)
        finally:
            self.runs += 1
            self._registry._watch(self, frozenset(reader.read))
        return True

    def cancel(self) -> None:
        self._registry._watch(self, frozenset())
        self.dirty = False


class ParameterRegistry:
    """Every firmware parameter: ordered, typed, validated.

    Names and indices are fixed at construction (they never change while
    running, as MAVLink clients cache them).
    """

    def __init__(self, specs: Iterable[ParamSpec]):
        self._specs: dict[str, ParamSpec] = {}
        for spec in specs:
            if spec.name in self._specs:
                raise ParameterFileError(f"parameter {spec.name} is defined twice")
            self._specs[spec.name] = spec
        self._names = list(self._specs)
        self._index = {name: i for i, name in enumerate(self._names)}
        self._values: dict[str, float | int] = {n: s.default for n, s in self._specs.items()}
        self._centi = frozenset(n for n, s in self._specs.items() if s.unit in CENTI_UNITS)   # (units never change)
        self.version = 0
        self._watchers: dict[str, list[Subscription]] = {}    # name -> the subscriptions that read it

    @classmethod
    def from_defaults(cls) -> ParameterRegistry:
        return cls(list(shipped_specs()))

    # --- lookup -----------------------------------------------------------
    def __contains__(self, name: object) -> bool:
        return name in self._specs

    def __len__(self) -> int:
        return len(self._names)

    def names(self) -> list[str]:
        return list(self._names)

    def spec(self, name: str) -> ParamSpec:
        try:
            return self._specs[name]
        except KeyError:
            raise UnknownParameterError(f"unknown parameter {name!r}") from None

    def index(self, name: str) -> int:
        self.spec(name)
        return self._index[name]

    def name_at(self, index: int) -> str:
        if not 0 <= index < len(self._names):
            raise UnknownParameterError(f"no parameter at index {index} (there are {len(self._names)})")
        return self._names[index]

    def get(self, name: str) -> float | int:
        try:
            return self._values[name]       # (every parameter has a value: the lookup the tasks make most)
        except KeyError:
            raise UnknownParameterError(f"unknown parameter {name!r}") from None

    __getitem__ = get

    def scaled(self, name: str) -> float:
        """The value of a parameter ArduPilot stores in centi-units (:data:`CENTI_UNITS`: cm, cm/s, cdeg, ...)
        in the unit without the prefix (m, m/s, deg, ...): the one place the firmware multiplies by 0.01."""
        if name not in self._centi:
            unit = self.spec(name).unit
            raise ValueError(f"{name} is in {unit or 'no unit'}, not a centi-unit")
        return self._values[name] * 0.01

    def values(self) -> dict[str, float | int]:
        return dict(self._values)

    # --- change -----------------------------------------------------------
    def set(self, name: str, value: object) -> float | int:
        """Validate and store ``value``; return what was stored.

        Raises UnknownParameterError or ParameterValueError and changes
        nothing when the value is rejected.
        """
        stored = self.spec(name).coerce(value)
        if stored != self._values[name]:
            self._values[name] = stored
            self._changed(name)
        return stored

    def update(self, values: Mapping[str, object]) -> None:
        """Set several values atomically: all are validated before any is stored."""
        coerced = {name: self.spec(name).coerce(v) for name, v in values.items()}
        for name, stored in coerced.items():
            if stored != self._values[name]:
                self._values[name] = stored
                self._changed(name)

    def override_defaults(self, values: Mapping[str, object]) -> None:
        """Make ``values`` the defaults (ArduPilot SITL's ``--defaults``): validated all first, then
        set; values equal to a default are not saved as changes."""
        coerced = {name: self.spec(name).coerce(v) for name, v in values.items()}
        for name, stored in coerced.items():
            spec = self._specs[name]
            self._specs[name] = ParamSpec(spec.name, spec.type, stored, spec.min, spec.max, spec.unit,
                                          spec.description)
            self._values[name] = stored
            self._changed(name)


    # --- subscriptions -------------------------------------------------------
    def subscribe(self, apply: Callable[[ParamReader], None]) -> Subscription:
        """``apply(reader)`` reconfigures a subsystem from the values it reads through ``reader``; it runs at
        the owner's first :meth:`Subscription.apply` and then only after one of the names it read changed."""
        return Subscription(self, apply)

    def _watch(self, sub: Subscription, names: frozenset[str]) -> None:
        for name in sub.names - names:
            watchers = self._watchers.get(name, [])
            if sub in watchers:
                watchers.remove(sub)
        for name in names - sub.names:
            self._watchers.setdefault(name, []).append(sub)
        sub.names = names

    def _changed(self, name: str) -> None:
        self.version += 1
        for sub in self._watchers.get(name, ()):
            sub.dirty = True


#: what a reader of values takes: the registry, or the recording view a subscription's callback gets
ParamSource = ParameterRegistry | ParamReader
