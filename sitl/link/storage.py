"""Saved parameters and missions on disk, as ArduPilot SITL's eeprom: survives restarts, never half-written.

* Parameters are MAVProxy ``.parm`` text (``NAME VALUE`` per line, read by :mod:`sitl.link.paramfile`'s one
  reader), so a user can read them or load them elsewhere; missions, fences and rally points are JSON.
* Every write goes to a temporary file in the same folder, is flushed and fsynced, then renamed over the
  old file (atomic on POSIX): a crash mid-write leaves the previous file whole.  Temporary files a killed
  run left behind are removed at start (:func:`remove_stale_temp_files`).
* Writes run on one background thread (:class:`BackgroundWriter`), never in the 400 Hz loop.  The
  firmware submits a snapshot with a token and learns from :meth:`finished` when it is durable, or why
  not; only then does it acknowledge.  Writes of the same file coalesce: a flood of PARAM_SETs costs one
  write per round of the writer, each of the latest state.
* A file that cannot be read back (not UTF-8, a malformed line, bad JSON, a value the firmware's
  validators refuse) is renamed aside to ``NAME.bad-N`` -- never overwritten -- with a warning naming the
  file and line, and the vehicle starts with that store empty or at its defaults.
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
import tempfile
import threading
import time
from collections import deque
from pathlib import Path
from typing import BinaryIO

from sitl.link.paramfile import ParamFileError, parse_parm

log = logging.getLogger("xquad.storage")


def atomic_write(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` so that a crash leaves either the old file or the new one, whole."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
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


def remove_stale_temp_files(path: Path) -> list[Path]:
    """Remove the ``NAME.*.tmp`` files an interrupted :func:`atomic_write` of ``path`` left; returns them."""
    removed = []
    for tmp in path.parent.glob(path.name + ".*.tmp"):
        try:
            tmp.unlink()
            removed.append(tmp)
        except OSError:
            pass
    return removed


def set_aside(path: Path) -> Path | None:
    """Rename a bad ``path`` to the first free ``path.bad-N``; returns the new name (None if it failed)."""
    n = 1
    while path.with_name(f"{path.name}.bad-{n}").exists():
        n += 1
    target = path.with_name(f"{path.name}.bad-{n}")
    try:
        os.replace(path, target)
    except OSError:
        return None
    return target


class BackgroundWriter:
    """One daemon thread that writes files atomically; the latest text per file, tokens reported back."""

    def __init__(self):
        self._cond = threading.Condition()
        self._jobs: dict[Path, tuple[str, list]] = {}      # path -> (latest text, tokens it answers)
        self._done: deque = deque()                           # (token, error or None)
        self._busy = False
        self._closed = False
        self._thread = threading.Thread(target=self._run, name="xquad-storage", daemon=True)
        self._thread.start()

    def submit(self, path: Path, text: str, token) -> None:
        with self._cond:
            if self._closed:
                raise RuntimeError("storage writer is closed")
            _, tokens = self._jobs.get(path, ("", []))
            self._jobs[path] = (text, tokens + [token])
            self._cond.notify_all()

    def finished(self) -> list:
        """``(token, error)`` of every write completed since the last call (error None: durable)."""
        out = []
        while self._done:
            out.append(self._done.popleft())
        return out

    def flush(self, timeout: float = 10.0) -> bool:
        """Wait until every submitted write is done; False on timeout."""
        with self._cond:
            return self._cond.wait_for(lambda: not self._jobs and not self._busy, timeout)

    def close(self) -> None:
        self.flush()
        with self._cond:
            self._closed = True
            self._cond.notify_all()
        self._thread.join(timeout=5.0)

    def _run(self) -> None:
        while True:
            with self._cond:
                self._cond.wait_for(lambda: self._jobs or self._closed)
                if not self._jobs:
                    return
                path = next(iter(self._jobs))                 # the file waiting longest first
                text, tokens = self._jobs.pop(path)
                self._busy = True
            try:
                atomic_write(path, text)
                error = None
            except OSError as exc:
                error = f"{path}: {exc.strerror or exc}"
                log.warning("cannot save %s", error)
            except Exception as exc:  # noqa: BLE001 - the writer must outlive anything a write raises
                error = f"{path}: {type(exc).__name__}: {exc}"
                log.warning("cannot save %s", error, exc_info=True)
            for token in tokens:
                self._done.append((token, error))
            with self._cond:
                self._busy = False
                self._cond.notify_all()


class _File:
    """What the two stores share: a path, an optional background writer, wipe, set-aside and warnings."""

    def __init__(self, path: str | Path, writer: BackgroundWriter | None = None):
        self.path = Path(path)
        self.writer = writer
        self.warnings: list[str] = []
        for tmp in remove_stale_temp_files(self.path):
            self.warnings.append(f"{tmp}: removed (left by a run that was killed while saving)")

    def _read(self) -> str | None:
        try:
            return self.path.read_text(encoding="utf-8")
        except FileNotFoundError:
            return None
        except UnicodeDecodeError as exc:
            self.set_aside(f"not UTF-8 text (byte {exc.start})")
        except OSError as exc:
            self.warnings.append(f"{self.path}: cannot read: {exc.strerror}; starting without it")
        return None

    def set_aside(self, why: str) -> None:
        """The file cannot be used: keep it under another name and say so."""
        moved = set_aside(self.path)
        where = f"kept as {moved.name}" if moved else "could not be renamed aside"
        if not why.startswith(str(self.path)):
            why = f"{self.path}: {why}"
        self.warnings.append(f"{why}; {where}")

    def _write(self, text: str, token) -> None:
        if self.writer is None:
            atomic_write(self.path, text)
        else:
            self.writer.submit(self.path, text, token)

    @property
    def asynchronous(self) -> bool:
        return self.writer is not None

    def finished(self) -> list:
        return self.writer.finished() if self.writer is not None else []

    def wipe(self) -> None:
        try:
            self.path.unlink()
        except FileNotFoundError:
            pass


class FileStorage(_File):
    """The saved parameters (``eeprom-N.parm``)."""

    def load(self) -> dict[str, float]:
        text = self._read()
        if text is None:
            return {}
        try:
            return parse_parm(text, self.path)
        except ParamFileError as exc:
            self.set_aside(f"{exc}: saved parameters not loaded, starting at the defaults")
            return {}

    def save(self, values: dict[str, float], token=None) -> None:
        """Write ``values`` (synchronously, raising OSError; or, with a writer, in the background:
        :meth:`finished` reports ``token``)."""
        lines = ["# xquad-sitl saved parameters (values that differ from the defaults)\n"]
        lines += [f"{name} {value!r}\n" for name, value in sorted(values.items())]
        self._write("".join(lines), token)


class MissionFile(_File):
    """Stored missions, fences and rally points (``mission-N.json``: one list of MISSION_ITEM_INT fields
    per mission type)."""

    def load_missions(self) -> dict[str, list[dict]]:
        text = self._read()
        if text is None:
            return {}
        try:
            data = json.loads(text)
        except ValueError as exc:
            line = f":{exc.lineno}" if hasattr(exc, "lineno") else ""
            self.set_aside(f"{self.path}{line}: not valid JSON ({exc}): missions not loaded, starting with none")
            return {}
        if not isinstance(data, dict):
            self.set_aside(f"{self.path}: expected a JSON object of mission types: missions not loaded")
            return {}
        return data

    def save_missions(self, missions: dict[str, list[dict]], token=None) -> None:
        self._write(json.dumps(missions, indent=1) + "\n", token)


class KeyFile(_File):
    """The MAVLink signing key and its timestamp (``signing-N.key``, JSON, created readable by its owner
    only, as every file :func:`atomic_write` makes)."""

    def load_key(self) -> tuple[bytes, int] | None:
        text = self._read()
        if text is None:
            return None
        try:
            data = json.loads(text)
            key = bytes.fromhex(data["secret_key"])
            ts = data["timestamp"]
            if len(key) != 32 or isinstance(ts, bool) or not isinstance(ts, int) or not 0 <= ts < 1 << 48:
                raise ValueError("expected secret_key: 64 hex digits, timestamp: 0 .. 2^48-1")
        except (ValueError, KeyError, TypeError, AttributeError) as exc:
            self.set_aside(f"not a signing key ({exc}): signing is off until a key is set")
            return None
        return key, ts

    def save_key(self, key_and_timestamp: tuple[bytes, int], token=None) -> None:
        key, ts = key_and_timestamp
        self._write(json.dumps({"secret_key": key.hex(), "timestamp": ts}) + "\n", token)


def signing_key_from_text(text: str) -> bytes:
    """A 32-byte signing key from 64 hexadecimal digits, or else SHA-256 of the passphrase (as MAVProxy's
    ``signing setup PASSPHRASE`` and pymavlink users make it)."""
    t = text.strip()
    if len(t) == 64:
        try:
            return bytes.fromhex(t)
        except ValueError:
            pass
    return hashlib.sha256(t.encode("utf-8")).digest()


LOG_NAME = "{:08d}.BIN"           # AP_Logger_File's names: logs/00000001.BIN ..., LASTLOG.TXT the newest number
MAX_LOG_FILES = 500               # AP_Logger_File's MAX_LOG_FILES: past it the oldest log is deleted
MAX_LOG_NUMBER = 99_999_999       # the largest number an 8-digit name holds


class FileLogStore:
    """The onboard DataFlash logs as ArduPilot SITL keeps them: one ``NNNNNNNN.BIN`` per log in a folder,
    ``LASTLOG.TXT`` holding the newest number, so MAVExplorer or UAV Log Viewer open them in place.

    Appends go through a buffered file (the firmware hands over about a second of log at a time); a log's
    time is its file's modification time, as AP_Logger_File reports it.  The folder is read once and the
    listing kept up to date by this store's own writes, so a flood of LOG_REQUEST_LIST / _DATA costs no
    directory scan each (a log deleted behind its back is found at the next start or erase).
    """

    def __init__(self, directory: str | Path, max_logs: int = MAX_LOG_FILES):
        self.directory = Path(directory)
        self.max_logs = max_logs
        self._file: BinaryIO | None = None
        self._reader: tuple[int, BinaryIO] | None = None               # (file number, open file) of the log being downloaded
        self._listing: list[list[int]] | None = None    # [file number, size, mtime] per log, oldest first

    def _scan(self) -> list[list[int]]:
        if self._listing is None:
            listing = []
            for n in self._numbers():
                try:
                    st = self._path(n).stat()
                except OSError:
                    continue
                listing.append([n, st.st_size, int(st.st_mtime)])
            self._listing = listing
        return self._listing

    def _numbers(self) -> list[int]:
        if not self.directory.is_dir():
            return []
        numbers = []
        for path in self.directory.glob("*.BIN"):
            stem = path.stem
            if len(stem) == 8 and stem.isdigit():
                numbers.append(int(stem))
        return sorted(numbers)

    def _path(self, number: int) -> Path:
        return self.directory / LOG_NAME.format(number)

    def logs(self) -> list[tuple[int, int]]:
        return [(size, mtime) for _n, size, mtime in self._scan()]

    def start(self, time_utc: int) -> None:
        self.finish()
        self._close_reader()
        self.directory.mkdir(parents=True, exist_ok=True)
        numbers = self._numbers()
        try:
            last = int((self.directory / "LASTLOG.TXT").read_text().strip() or 0)
        except (OSError, ValueError):
            last = 0
        if not 0 <= last < MAX_LOG_NUMBER:
            last = 0                      # a number no 8-digit name can follow: the files decide
        number = max([last, *numbers]) + 1
        for old in numbers[:max(0, len(numbers) + 1 - self.max_logs)]:
            self._path(old).unlink(missing_ok=True)
        self._file = open(self._path(number), "wb")         # noqa: SIM115 - open until finish()
        (self.directory / "LASTLOG.TXT").write_text(f"{number}\r\n")
        self._listing = None

    def append(self, data: bytes, time_utc: int) -> None:
        if self._file is None:
            raise OSError("no log open")
        self._file.write(data)
        self._file.flush()
        if self._listing:
            newest = self._listing[-1]
            newest[1] += len(data)
            newest[2] = int(time.time())

    def finish(self) -> None:
        if self._file is not None:
            f, self._file = self._file, None
            try:
                f.close()
            except OSError as exc:
                log.warning("closing the log: %s", exc)

    def read(self, number: int, offset: int, count: int) -> bytes:
        if self._reader is not None and self._reader[0] == number:
            f = self._reader[1]                # a download reads one log in 90-byte pieces: keep it open
            f.seek(offset)
            return f.read(count)
        listing = self._scan()
        if not 1 <= number <= len(listing):
            return b""
        file_number = listing[number - 1][0]
        self._close_reader()
        self._reader = (number, open(self._path(file_number), "rb"))     # noqa: SIM115
        f = self._reader[1]
        f.seek(offset)
        return f.read(count)

    def _close_reader(self) -> None:
        if self._reader is not None:
            self._reader[1].close()
            self._reader = None

    def erase(self) -> None:
        self.finish()
        self._close_reader()
        for n in self._numbers():
            self._path(n).unlink(missing_ok=True)
        (self.directory / "LASTLOG.TXT").unlink(missing_ok=True)
        self._listing = None
