"""What the emulator tells the person at its terminal: messages, a refreshing status line, reports.

Verbosity: 0 (``--quiet``) warnings and errors only; 1 (default) also the
start-up banner, readiness, reboots and the closing report; 2 (``--verbose``)
also every STATUSTEXT the vehicle sends and a status line every few seconds
when the output is not a terminal.

The status line (mode, armed, altitude, position, achieved speed-up) is
drawn only when the output is a terminal and this process is in the
terminal's foreground (``xquad-sitl &`` in a shell you keep typing in stays
quiet); a message first clears it, so lines never interleave.
"""

from __future__ import annotations

import os
import shutil
import sys
import time

QUIET, NORMAL, VERBOSE = 0, 1, 2
SEVERITY_NAMES = ("EMERGENCY", "ALERT", "CRITICAL", "ERROR", "WARNING", "NOTICE", "INFO", "DEBUG")


class Console:
    REFRESH_S = 0.25            # status line redraw period (wall time)
    LOG_STATUS_S = 5.0          # --verbose without a terminal: one status line this often (wall time)

    def __init__(self, stream=None, err=None, verbosity: int = NORMAL, tty: bool | None = None,
                 clock=time.monotonic, prog: str = "xquad-sitl"):
        self.stream = stream if stream is not None else sys.stdout
        self.err = err if err is not None else sys.stderr
        self.verbosity = verbosity
        self.tty = self._isatty(self.stream) if tty is None else tty
        self.clock = clock
        self.prog = prog
        self._shown = False              # a status line is on screen (no newline after it)
        self._next_status = 0.0

    @staticmethod
    def _isatty(stream) -> bool:
        try:
            return stream.isatty()
        except (AttributeError, ValueError):
            return False

    def _foreground(self) -> bool:
        try:
            fd = self.stream.fileno()
            return os.tcgetpgrp(fd) == os.getpgrp()
        except (AttributeError, OSError, ValueError):
            return True                  # not a real terminal (a test's fake one): assume foreground

    # --- messages -----------------------------------------------------------------
    def _write(self, stream, text: str) -> None:
        if self._shown:
            self.stream.write("\r\x1b[K")
            self.stream.flush()
            self._shown = False
            self._next_status = 0.0      # redraw at the next chance
        stream.write(text + "\n")
        stream.flush()

    def info(self, text: str) -> None:
        if self.verbosity >= NORMAL:
            self._write(self.stream, f"{self.prog}: {text}")

    def debug(self, text: str) -> None:
        if self.verbosity >= VERBOSE:
            self._write(self.stream, f"{self.prog}: {text}")

    def warning(self, text: str) -> None:
        self._write(self.err, f"{self.prog}: warning: {text}")

    def error(self, text: str) -> None:
        self._write(self.err, f"{self.prog}: error: {text}")

    def vehicle_text(self, time_us: int, severity: int, text: str) -> None:
        """A STATUSTEXT the vehicle sent (``--verbose``)."""
        if self.verbosity >= VERBOSE:
            name = SEVERITY_NAMES[severity] if 0 <= severity < len(SEVERITY_NAMES) else str(severity)
            self._write(self.stream, f"{self.prog}: [{time_us / 1e6:9.2f} s] {name:9s} {text}")

    # --- the status line ------------------------------------------------------------
    def status_due(self) -> bool:
        """Whether :meth:`status` would draw now (so the caller builds the line only then)."""
        if self.verbosity < NORMAL or (not self.tty and self.verbosity < VERBOSE):
            return False
        return self.clock() >= self._next_status

    def status(self, line: str) -> None:
        now = self.clock()
        if self.tty:
            self._next_status = now + self.REFRESH_S
            if not self._foreground():
                return
            width = shutil.get_terminal_size((100, 24)).columns
            self.stream.write("\r" + line[:max(width - 1, 10)] + "\x1b[K")
            self.stream.flush()
            self._shown = True
        else:
            self._next_status = now + self.LOG_STATUS_S
            self._write(self.stream, f"{self.prog}: {line}")

    def close(self) -> None:
        """End the status line (the shell prompt starts on a clean line)."""
        if self._shown:
            self.stream.write("\r\x1b[K")
            self.stream.flush()
            self._shown = False
