"""Saved parameters on disk, as ArduPilot SITL's eeprom: survives restarts, never half-written.

The file is MAVProxy ``.parm`` text (``NAME VALUE`` per line), so a user can
read it or load it elsewhere.  It is written to a temporary file in the same
folder, flushed and fsynced, then renamed over the old one (atomic on POSIX):
a crash mid-write leaves the previous file whole.
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path


def atomic_write(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` so that a crash leaves either the old file or the new one, whole."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
    try:
        dir_fd = os.open(path.parent, os.O_RDONLY)
        try:
            os.fsync(dir_fd)
        finally:
            os.close(dir_fd)
    except OSError:
        pass


class FileStorage:
    def __init__(self, path: str | Path):
        self.path = Path(path)
        self.warnings: list[str] = []

    def load(self) -> dict[str, float]:
        try:
            text = self.path.read_text()
        except FileNotFoundError:
            return {}
        except OSError as exc:
            self.warnings.append(f"{self.path}: cannot read saved parameters: {exc.strerror}")
            return {}
        values: dict[str, float] = {}
        for lineno, line in enumerate(text.splitlines(), 1):
            line = line.split("#", 1)[0].strip()
            if not line:
                continue
            parts = line.split()
            try:
                if len(parts) != 2:
                    raise ValueError
                values[parts[0]] = float(parts[1])
            except ValueError:
                self.warnings.append(f"{self.path}:{lineno}: ignored malformed line {line!r}")
        return values

    def save(self, values: dict[str, float]) -> None:
        lines = ["# xquad-sitl saved parameters (values that differ from the defaults)\n"]
        lines += [f"{name} {value!r}\n" for name, value in sorted(values.items())]
        atomic_write(self.path, "".join(lines))

    def wipe(self) -> None:
        try:
            self.path.unlink()
        except FileNotFoundError:
            pass


class MissionFile:
    """Stored missions, fences and rally points (JSON, one list of MISSION_ITEM_INT fields per type),
    written atomically like the parameters."""

    def __init__(self, path: str | Path):
        self.path = Path(path)

    def load_missions(self) -> dict[str, list[dict]]:
        try:
            text = self.path.read_text()
        except FileNotFoundError:
            return {}
        data = json.loads(text)
        if not isinstance(data, dict):
            raise ValueError(f"{self.path}: expected a JSON object of mission types")
        return data

    def save_missions(self, missions: dict[str, list[dict]]) -> None:
        atomic_write(self.path, json.dumps(missions, indent=1) + "\n")

    def wipe(self) -> None:
        try:
            self.path.unlink()
        except FileNotFoundError:
            pass
