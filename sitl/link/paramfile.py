"""Parameter files a user passes with ``--params``: YAML mappings or MAVProxy ``.parm``.

``.parm`` / ``.param`` files hold one ``NAME VALUE`` (or ``NAME,VALUE``) per
line with ``#`` comments, as MAVProxy's ``param save`` writes them.  Anything
else is read as YAML: a mapping ``NAME: value``.
"""

from __future__ import annotations

from pathlib import Path

import yaml

from autopilot.params import ParameterError, ParameterRegistry, load_yaml


class ParamFileError(ParameterError):
    """A parameter file cannot be used; the message names the file, line or key."""


def parse_parm(text: str, path: str | Path) -> dict[str, float]:
    """The one ``.parm`` reader: ``NAME VALUE`` or ``NAME,VALUE`` per line, ``#`` comments; a malformed
    line raises ParamFileError naming ``path`` and the line."""
    values: dict[str, float] = {}
    for lineno, line in enumerate(text.splitlines(), 1):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        parts = line.replace(",", " ").split()
        if len(parts) != 2:
            raise ParamFileError(f"{path}:{lineno}: expected 'NAME VALUE', got {line!r}")
        try:
            values[parts[0]] = float(parts[1])
        except ValueError:
            raise ParamFileError(f"{path}:{lineno}: {parts[0]}: {parts[1]!r} is not a number") from None
    return values


def load_param_file(path: str | Path) -> dict[str, float]:
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise ParamFileError(f"{p}: not UTF-8 text (byte {exc.start})") from None
    except OSError as exc:
        raise ParamFileError(f"{p}: cannot read: {exc.strerror}") from None
    values: dict[str, float] = {}
    if p.suffix.lower() in (".parm", ".param", ".params"):
        return parse_parm(text, p)
    try:
        doc = load_yaml(text)
    except yaml.YAMLError as exc:
        raise ParamFileError(f"{p}: not valid YAML: {exc}") from None
    if doc is None:
        return {}
    if not isinstance(doc, dict):
        raise ParamFileError(f"{p}: expected a mapping of NAME: value")
    for name, value in doc.items():
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ParamFileError(f"{p}: {name}: {value!r} is not a number")
        values[str(name)] = value
    return values


def apply_param_file(registry: ParameterRegistry, path: str | Path, as_defaults: bool = False) -> dict[str, float]:
    """Validate every value of the file against ``registry``, then set them all (or none).

    ``as_defaults``: the values become the defaults (not saved as changes), as ArduPilot's ``--defaults``.
    """
    values = load_param_file(path)
    try:
        if as_defaults:
            registry.override_defaults(values)
        else:
            registry.update(values)
    except ParameterError as exc:
        raise ParamFileError(f"{path}: {exc}") from None
    return values
