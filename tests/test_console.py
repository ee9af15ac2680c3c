"""The terminal side: messages, the refreshing status line, verbosity levels."""

import io

from sitl.app.console import NORMAL, QUIET, VERBOSE, Console


class FakeClock:
    def __init__(self):
        self.t = 0.0

    def __call__(self):
        return self.t


def make(verbosity=NORMAL, tty=True):
    out, err, clock = io.StringIO(), io.StringIO(), FakeClock()
    return Console(stream=out, err=err, verbosity=verbosity, tty=tty, clock=clock), out, err, clock


def test_status_line_redraws_in_place_at_its_rate_and_a_message_clears_it_first():
    c, out, err, clock = make()
    assert c.status_due()
    c.status("t 1.0 s GUIDED")
    assert out.getvalue() == "\rt 1.0 s GUIDED\x1b[K"
    clock.t = 0.1
    assert not c.status_due()                         # 0.25 s refresh
    clock.t = 0.3
    assert c.status_due()
    c.status("t 2.0 s LAND")
    c.info("vehicle 1 ready to arm")
    assert out.getvalue().endswith("\rt 2.0 s LAND\x1b[K\r\x1b[Kxquad-sitl: vehicle 1 ready to arm\n")
    assert c.status_due()                             # redrawn at once after a message
    c.close()
    assert out.getvalue().endswith("\n")              # nothing left after the message: no status shown
    c.status("t 3.0 s LAND")
    c.close()
    assert out.getvalue().endswith("\r\x1b[K")        # the shell prompt starts on a clean line


def test_long_status_lines_are_cut_to_the_terminal_width():
    c, out, _, _ = make()
    c.status("x" * 500)
    assert "\n" not in out.getvalue() and len(out.getvalue()) < 400


def test_not_a_terminal_no_status_line_unless_verbose_then_one_every_few_seconds():
    c, out, _, clock = make(tty=False)
    assert not c.status_due()
    c, out, _, clock = make(verbosity=VERBOSE, tty=False)
    assert c.status_due()
    c.status("t 1.0 s GUIDED")
    assert out.getvalue() == "xquad-sitl: t 1.0 s GUIDED\n"
    clock.t = 1.0
    assert not c.status_due()
    clock.t = Console.LOG_STATUS_S
    assert c.status_due()


def test_quiet_keeps_warnings_and_errors_only():
    c, out, err, _ = make(verbosity=QUIET)
    c.info("banner")
    c.debug("detail")
    c.vehicle_text(1_000_000, 4, "PreArm: not ready")
    assert not c.status_due()
    c.warning("saved parameter ignored")
    c.error("bad file")
    assert out.getvalue() == ""
    assert err.getvalue() == "xquad-sitl: warning: saved parameter ignored\nxquad-sitl: error: bad file\n"


def test_verbose_prints_vehicle_texts_with_time_and_severity():
    c, out, _, _ = make(verbosity=VERBOSE, tty=False)
    c.vehicle_text(12_345_000, 4, "PreArm: not ready")
    c.vehicle_text(0, 42, "odd severity")
    lines = out.getvalue().splitlines()
    assert lines[0] == "xquad-sitl: [    12.35 s] WARNING   PreArm: not ready"
    assert "42" in lines[1] and "odd severity" in lines[1]
    c, out, _, _ = make(verbosity=NORMAL, tty=False)
    c.vehicle_text(0, 4, "hidden")
    assert out.getvalue() == ""


def test_a_background_job_draws_no_status_line(monkeypatch):
    class Terminal(io.StringIO):
        def fileno(self):
            return 99

    out = Terminal()
    c = Console(stream=out, err=io.StringIO(), tty=True, clock=FakeClock())
    monkeypatch.setattr("os.tcgetpgrp", lambda fd: 12345)       # another process group has the terminal
    monkeypatch.setattr("os.getpgrp", lambda: 999)
    c.status("t 1.0 s GUIDED")
    assert out.getvalue() == ""
    c.info("still told")                                        # messages are not suppressed
    assert out.getvalue() == "xquad-sitl: still told\n"
    monkeypatch.setattr("os.getpgrp", lambda: 12345)            # `fg`: in front again
    c._next_status = 0.0
    c.status("t 2.0 s GUIDED")
    assert out.getvalue().endswith("\rt 2.0 s GUIDED\x1b[K")
