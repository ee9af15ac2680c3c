"""Saved parameters on disk, as ArduPilot SITL's eeprom: survives restarts, never half-written.

The file is MAVProxy ``.parm`` text (``NAME VALUE`` per line), so a user can
read it or load it elsewhere.  It is written to a temporary file in the same
folder, flushed and fsynced, then renamed over the old one (atomic on POSIX):
a crash mid-write leaves the previous file whole.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path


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
        self.path.parent.mkdir(parents=True, exist_ok=True)
        lines = ["# xquad-sitl saved parameters (values that differ from the defaults)\n"]
        lines += [f"{name} {value!r}\n" for name, value in sorted(values.items())]
        fd, tmp = tempfile.mkstemp(prefix=self.path.name + ".", suffix=".tmp", dir=self.path.parent)
        try:
            with os.fdopen(fd, "w") as f:
                f.writelines(lines)
                f.flush()
                os.fsync(f.fileno())
            os.replace(tmp, self.path)
        except BaseException:
            try:
                os.unlink(tmp)
            except OSError:
                pass
            raise
        try:
            dir_fd = os.open(self.path.parent, os.O_RDONLY)
            try:
                os.fsync(dir_fd)
            finally:
                os.close(dir_fd)
        except OSError:
            pass

    def wipe(self) -> None:
        try:
            self.path.unlink()
        except FileNotFoundError:
            pass
