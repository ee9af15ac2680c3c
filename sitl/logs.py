"""Flight logs of one run: a MAVLink telemetry log (.tlog) and a ground-truth log (CSV).

``<stamp>.tlog`` holds every MAVLink message in and out, each preceded by its
time stamp (8 bytes, big-endian microseconds since the Unix epoch), the
format pymavlink's ``mavlogdump.py`` and MAVExplorer read.  The stamps are
the run's start time plus simulated time, like the messages' own
``time_boot_ms``.

``<stamp>-truth.csv`` holds the simulated vehicle's true state, the
controller's targets and the rotor speeds at every firmware loop (400 Hz).
Columns and units are in :data:`TRUTH_COLUMNS` and in the README.

Both logs together stop growing at ``max_bytes`` (``--log-max-mb``); a write that fails (a full disk, a
folder that went away) stops logging too.  Either way the files written so far stay readable, the flight
goes on, and :attr:`FlightLog.stopped` says why (the emulator reports it once, as a STATUSTEXT).
"""

from __future__ import annotations

import logging
import struct
import time
from pathlib import Path

log = logging.getLogger("xquad.logs")

DEFAULT_MAX_BYTES = 1_000_000_000    # 1 GB of .tlog and truth CSV per run (--log-max-mb)


#: (column, unit) of the ground-truth CSV, in order.
TRUTH_COLUMNS = (
    ("time_s", "s"), ("x_m", "m"), ("y_m", "m"), ("z_m", "m"), ("vx_mps", "m/s"), ("vy_mps", "m/s"),
    ("vz_mps", "m/s"), ("roll_rad", "rad"), ("pitch_rad", "rad"), ("yaw_rad", "rad"), ("p_radps", "rad/s"),
    ("q_radps", "rad/s"), ("r_radps", "rad/s"), ("target_x_m", "m"), ("target_y_m", "m"), ("target_z_m", "m"),
    ("target_yaw_rad", "rad"), ("target_roll_rad", "rad"), ("target_pitch_rad", "rad"),
    ("rotor1_radps", "rad/s"), ("rotor2_radps", "rad/s"), ("rotor3_radps", "rad/s"), ("rotor4_radps", "rad/s"),
    ("cmd1_radps", "rad/s"), ("cmd2_radps", "rad/s"), ("cmd3_radps", "rad/s"), ("cmd4_radps", "rad/s"),
    ("mode", ""), ("armed", ""),
)
TRUTH_BATCH = 400                      # rows formatted and written together (one simulated second)
_TRUTH_ROW = ",".join(["%.6g"] * (len(TRUTH_COLUMNS) - 2)) + ",%s,%d\n"


def read_truth(path: str | Path) -> dict:
    """A ground-truth CSV as columns: numpy float arrays, ``mode`` as strings, ``armed`` as bools.

    Raises ``ValueError`` naming the file when it is not a ground-truth log.
    """
    import numpy as np

    path = Path(path)
    with open(path, encoding="utf-8") as f:
        header = f.readline().strip().split(",")
        names = [name for name, _ in TRUTH_COLUMNS]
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
                 max_bytes: int = DEFAULT_MAX_BYTES):
        """``tlog=False``: the ground-truth log only (a socket-free :class:`sitl.Simulator` has no MAVLink)."""
        self.max_bytes = max_bytes
        self.bytes_written = 0
        self.stopped: str | None = None
        self.start_unix = time.time() if start_unix is None else start_unix
        stamp = time.strftime("%Y-%m-%d_%H-%M-%S", time.localtime(self.start_unix))
        self.directory = Path(directory)
        self.directory.mkdir(parents=True, exist_ok=True)
        self.tlog_path = self._unique(stamp, ".tlog")
        self.truth_path = self.tlog_path.with_name(self.tlog_path.stem + "-truth.csv")
        self._tlog = open(self.tlog_path, "wb") if tlog else None
        if not tlog:
            self.tlog_path = None
        self._truth = open(self.truth_path, "w", buffering=1 << 16)
        self._truth.write(",".join(name for name, _ in TRUTH_COLUMNS) + "\n")
        self._rows: list[tuple] = []          # truth rows not yet written (TRUTH_BATCH at a time)
        self.sim_us = 0

    def _unique(self, stamp: str, suffix: str) -> Path:
        path = self.directory / f"{stamp}{suffix}"
        n = 1
        while path.exists() or path.with_name(path.stem + "-truth.csv").exists():
            path = self.directory / f"{stamp}-{n}{suffix}"
            n += 1
        return path

    def _stamp(self) -> bytes:
        return struct.pack(">Q", int(self.start_unix * 1e6) + self.sim_us)

    def _write(self, f, data) -> None:
        if self.stopped is not None:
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

    def incoming(self, packet: bytes) -> None:
        """One packet the vehicle accepted (whole, CRC checked, of a known message; never SETUP_SIGNING)."""
        self._write(self._tlog, self._stamp() + packet)

    def truth(self, harness) -> None:
        if self.stopped is not None:
            return
        s = harness.vehicle.state
        fw = harness.firmware
        t = fw.targets
        h = fw.cascade.horizontal
        self._rows.append((harness.time_us * 1e-6, s.x, s.y, s.z, s.vx, s.vy, s.vz, s.phi, s.theta, s.psi, s.p,
                           s.q, s.r, *t.pos_ned, t.yaw, h.roll_target, h.pitch_target, *harness.vehicle.rotors.speed,
                           *harness.commands.rotor_speed, fw.mode.name, int(fw.armed)))
        if len(self._rows) >= TRUTH_BATCH:
            self._flush_truth()

    def truth_rows(self, harness, recorded) -> None:
        """The rows of the loop periods the flight core just ran (:attr:`sitl.harness.Harness.recorded`:
        per period the 12 states, rotor speeds and commands after it), as :meth:`truth` would have written
        them period by period (the targets, mode and arming do not change within them)."""
        if self.stopped is not None:
            return
        fw = harness.firmware
        t = fw.targets
        h = fw.cascade.horizontal
        tail = (*t.pos_ned, t.yaw, h.roll_target, h.pitch_target)
        end = (fw.mode.name, int(fw.armed))
        first_us = harness.time_us - (len(recorded) - 1) * harness.period_us
        for i, r in enumerate(recorded):
            self._rows.append(((first_us + i * harness.period_us) * 1e-6, r[6], r[8], r[10], r[7], r[9], r[11],
                               r[0], r[2], r[4], r[1], r[3], r[5], *tail, *r[12:20], *end))
        if len(self._rows) >= TRUTH_BATCH:
            self._flush_truth()

    def _flush_truth(self) -> None:
        """The batched rows, formatted with one %-format each (C speed) and written at once."""
        rows, self._rows = self._rows, []
        if not rows or self.stopped is not None:
            return
        fmt = _TRUTH_ROW
        text = "".join([fmt % row for row in rows])
        room = self.max_bytes - self.bytes_written
        if len(text) > room:                  # the limit falls inside the batch: whole rows up to it, then stop
            self._write(self._truth, text[:text.rfind("\n", 0, room) + 1])
            if self.stopped is None:
                self._stop(f"size limit of {self.max_bytes / 1e6:.0f} MB reached")
            return
        self._write(self._truth, text)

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
