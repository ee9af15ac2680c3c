"""Flight logs of one run: a MAVLink telemetry log (.tlog) and a ground-truth log.

``<stamp>.tlog`` holds every MAVLink message in and out, each preceded by its
time stamp (8 bytes, big-endian microseconds since the Unix epoch), the
format pymavlink's ``mavlogdump.py`` and MAVExplorer read.  The stamps are
the run's start time plus simulated time, like the messages' own
``time_boot_ms``.

``<stamp>-truth.f64`` holds the simulated vehicle's true state, the
controller's targets and the rotor speeds at every firmware loop (400 Hz):
one header line (``xquad-truth 1`` and JSON: the columns with their units, the
mode names), then one row of :data:`TRUTH_COLUMNS` per loop period as
little-endian float64 (the mode as its number, armed as 0/1) -- written 400 rows
at a time straight from the flight core, no text formatting on the loop.
:func:`read_truth` reads it (and the CSV of earlier versions) into columns;
``pandas.DataFrame(read_truth(path))`` makes a frame of them.

Both logs together stop growing at ``max_bytes`` (``--log-max-mb``); a write that fails (a full disk, a
folder that went away) stops logging too.  Either way the files written so far stay readable, the flight
goes on, and :attr:`FlightLog.stopped` says why (the emulator reports it once, as a STATUSTEXT).
"""

from __future__ import annotations

import json
import logging
import struct
import time
from pathlib import Path

import numpy as np

from sitl.core import flightcore

log = logging.getLogger("xquad.logs")
_STAMP = struct.Struct(">Q")        # a .tlog record's time stamp [us since the Unix epoch], big-endian

DEFAULT_MAX_BYTES = 1_000_000_000    # 1 GB of .tlog and truth log per run (--log-max-mb)
TRUTH_MAGIC = b"xquad-truth"
TRUTH_SUFFIX = "-truth.f64"


#: (column, unit) of the ground-truth log, in order.
TRUTH_COLUMNS = (
    ("time_s", "s"), ("x_m", "m"), ("y_m", "m"), ("z_m", "m"), ("vx_mps", "m/s"), ("vy_mps", "m/s"),
    ("vz_mps", "m/s"), ("roll_rad", "rad"), ("pitch_rad", "rad"), ("yaw_rad", "rad"), ("p_radps", "rad/s"),
    ("q_radps", "rad/s"), ("r_radps", "rad/s"), ("target_x_m", "m"), ("target_y_m", "m"), ("target_z_m", "m"),
    ("target_yaw_rad", "rad"), ("target_roll_rad", "rad"), ("target_pitch_rad", "rad"),
    ("rotor1_radps", "rad/s"), ("rotor2_radps", "rad/s"), ("rotor3_radps", "rad/s"), ("rotor4_radps", "rad/s"),
    ("cmd1_radps", "rad/s"), ("cmd2_radps", "rad/s"), ("cmd3_radps", "rad/s"), ("cmd4_radps", "rad/s"),
    ("mode", ""), ("armed", ""),
)
TRUTH_BATCH = 400                      # rows written together (one simulated second)
TRUTH_ROOM = flightcore.MAX_CHUNK      # rows one call may add at most
assert len(TRUTH_COLUMNS) == flightcore.TRUTH_LEN


def read_truth(path: str | Path) -> dict:
    """A ground-truth log as columns: numpy float arrays, ``mode`` as strings, ``armed`` as bools (the
    binary log, or the CSV earlier versions wrote).

    Raises ``ValueError`` naming the file when it is not a ground-truth log.
    """
    path = Path(path)
    names = [name for name, _ in TRUTH_COLUMNS]
    with open(path, "rb") as f:
        first = f.readline()
    if first.startswith(TRUTH_MAGIC):
        try:
            header = json.loads(first.split(b" ", 2)[2])
            columns = [name for name, _ in header["columns"]]
            modes = {int(k): v for k, v in header.get("modes", {}).items()}
        except (ValueError, KeyError, IndexError, TypeError) as exc:
            raise ValueError(f"{path}: ground-truth log with a damaged header ({exc})") from None
        if columns != names:
            raise ValueError(f"{path}: ground-truth log of other columns ({', '.join(columns)})")
        data = np.fromfile(path, dtype="<f8", offset=len(first))
        rows = data[:len(data) // len(names) * len(names)].reshape(-1, len(names))   # a killed run: whole rows
        if not len(rows):
            raise ValueError(f"{path}: ground-truth log has no rows")
        out = {name: rows[:, i].copy() for i, name in enumerate(names[:-2])}
        numbers = rows[:, -2].astype(int)
        names_of = {n: modes.get(n, str(n)) for n in np.unique(numbers).tolist()}
        out["mode"] = np.array([names_of[n] for n in numbers.tolist()], dtype=str)
        out["armed"] = rows[:, -1] != 0.0
        return out
    return _read_truth_csv(path, names)


def _read_truth_csv(path: Path, names: list[str]) -> dict:
    with open(path, encoding="utf-8", errors="replace") as f:
        header = f.readline().strip().split(",")
        if header != names:
            missing = [n for n in names if n not in header]
            raise ValueError(f"{path}: not a ground-truth log (columns missing: {', '.join(missing) or 'none'}, "
                             f"or in another order)")
        rows = [line.rstrip("\n").split(",") for line in f if line.strip()]
    rows = [r for r in rows if len(r) == len(names)]          # a run killed mid-line leaves a short last row
    if not rows:
        raise ValueError(f"{path}: ground-truth log has no rows")
    cols = list(zip(*rows))
    out = {name: np.array(col, dtype=float) for name, col in zip(names[:-2], cols[:-2])}
    out["mode"] = np.array(cols[-2], dtype=str)
    out["armed"] = np.array(cols[-1], dtype=int).astype(bool)
    return out


class FlightLog:
    def __init__(self, directory: str | Path, start_unix: float | None = None, tlog: bool = True,
                 max_bytes: int = DEFAULT_MAX_BYTES, mode_names: dict[int, str] | None = None, truth: bool = True):
        """``tlog=False``: the ground-truth log only (a socket-free :class:`sitl.Simulator` has no MAVLink);
        ``truth=False``: the .tlog only (:attr:`truth_path` None; :meth:`truth_room` None);
        ``mode_names``: mode number -> name, for the truth log's readers."""
        self.max_bytes = max_bytes
        self.bytes_written = 0
        self.stopped: str | None = None
        self.start_unix = time.time() if start_unix is None else start_unix
        stamp = time.strftime("%Y-%m-%d_%H-%M-%S", time.localtime(self.start_unix))
        self.directory = Path(directory)
        self.directory.mkdir(parents=True, exist_ok=True)
        tlog_path = self._unique(stamp, ".tlog")
        self.truth_path: Path | None = tlog_path.with_name(tlog_path.stem + TRUTH_SUFFIX) if truth else None
        self._tlog = open(tlog_path, "wb") if tlog else None
        self.tlog_path: Path | None = tlog_path if tlog else None
        self._truth = open(tlog_path.with_name(tlog_path.stem + TRUTH_SUFFIX), "wb", buffering=1 << 16) \
            if truth else None
        self._rows = np.zeros((TRUTH_BATCH + TRUTH_ROOM) * flightcore.TRUTH_LEN if truth else 0, dtype="<f8")
        self._n = 0                           # truth rows in the buffer, not yet written
        self.sim_us = 0
        self._stamp_us, self._stamp_bytes = -1, b""
        if self._truth is not None:
            header = {"format": "after this line, rows of the columns as little-endian float64",
                      "columns": [list(c) for c in TRUTH_COLUMNS],
                      "modes": {str(k): v for k, v in sorted((mode_names or {}).items())}}
            self._truth.write(TRUTH_MAGIC + b" 1 " + json.dumps(header).encode() + b"\n")   # (outside the budget)

    def _unique(self, stamp: str, suffix: str) -> Path:
        path = self.directory / f"{stamp}{suffix}"
        n = 1
        while path.exists() or path.with_name(path.stem + TRUTH_SUFFIX).exists():
            path = self.directory / f"{stamp}-{n}{suffix}"
            n += 1
        return path

    def _stamp(self) -> bytes:
        """The .tlog's time stamp of now (the packets of a loop period share it: made once for them)."""
        if self._stamp_us != self.sim_us:
            self._stamp_us = self.sim_us
            self._stamp_bytes = _STAMP.pack(int(self.start_unix * 1e6) + self.sim_us)
        return self._stamp_bytes

    def _write(self, f, data) -> None:
        if self.stopped is not None or f is None:
            return
        try:
            f.write(data)
        except OSError as exc:
            self._stop(f"cannot write ({exc.strerror or exc})")
            return
        self.bytes_written += len(data)
        if self.bytes_written >= self.max_bytes:
            self._stop(f"size limit of {self.max_bytes / 1e6:.0f} MB reached")

    def _stop(self, why: str) -> None:
        self.stopped = why
        log.warning("flight logging stopped: %s", why)
        for f in (self._tlog, self._truth):
            if f is not None:
                try:
                    f.close()
                except OSError:
                    pass

    def outgoing(self, packet: bytes) -> None:
        """One packet the vehicle sent."""
        self._write(self._tlog, self._stamp() + packet)

    def outgoing_frames(self, data: bytes, ends: list[int], times: list[int]) -> None:
        """A block of frames the vehicle sent (the flight core's streamed telemetry): each stamped with the
        loop period it describes (``times`` [us of simulated time]), written at once."""
        if self._tlog is None or self.stopped is not None or not ends:
            return
        start_us = int(self.start_unix * 1e6)
        pack = _STAMP.pack
        parts = []
        begin = 0
        for end, t in zip(ends, times):            # (faster than numpy for a run's few dozen frames)
            parts.append(pack(start_us + t))
            parts.append(data[begin:end])
            begin = end
        self._write(self._tlog, b"".join(parts))

    def incoming(self, packet: bytes) -> None:
        """One packet the vehicle accepted (whole, CRC checked, of a known message; never SETUP_SIGNING)."""
        self._write(self._tlog, self._stamp() + packet)

    def truth_room(self, rows: int) -> tuple[np.ndarray, int] | None:
        """Where the next ``rows`` (at most :data:`TRUTH_ROOM`) truth rows go: the flat buffer and the
        first row, for :meth:`sitl.app.harness.Harness.advance`; then :meth:`truth_written` (None: no truth
        log, or it stopped)."""
        if self._truth is None or self.stopped is not None:
            return None
        if self._n + rows > TRUTH_BATCH + TRUTH_ROOM:
            self._flush_truth()
        return self._rows, self._n

    def truth_written(self, rows: int) -> None:
        """``rows`` rows were written where :meth:`truth_room` said."""
        self._n += rows
        if self._n >= TRUTH_BATCH:
            self._flush_truth()

    def truth(self, harness) -> None:
        """The truth-log row of the harness as it is now (after a loop period)."""
        room = self.truth_room(1)
        if room is None:
            return
        rows, row = room
        flightcore.truth_row_of(rows, row * flightcore.TRUTH_LEN, harness)
        self.truth_written(1)

    def _flush_truth(self) -> None:
        """The buffered rows, written at once."""
        n, self._n = self._n, 0
        if not n or self.stopped is not None or self._truth is None:
            return
        data = self._rows[:n * flightcore.TRUTH_LEN].view(np.uint8).data      # (its bytes, not a copy)
        room = self.max_bytes - self.bytes_written
        if len(data) > room:                  # the limit falls inside the batch: whole rows up to it, then stop
            row_bytes = 8 * flightcore.TRUTH_LEN
            self._write(self._truth, data[:room // row_bytes * row_bytes])
            if self.stopped is None:
                self._stop(f"size limit of {self.max_bytes / 1e6:.0f} MB reached")
            return
        self._write(self._truth, data)

    def close(self) -> None:
        if self.stopped is None:
            self._flush_truth()
            self.stopped = "closed"
            for f in (self._tlog, self._truth):
                if f is not None:
                    try:
                        f.close()
                    except OSError as exc:
                        log.warning("flight log not closed cleanly: %s", exc.strerror or exc)
