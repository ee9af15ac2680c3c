"""`xquad-sitl` as a person at a terminal sees it: status line, status report, --quiet, --verbose."""

import fcntl
import os
import pty
import select
import signal
import struct
import subprocess
import sys
import termios
import time

from emuproc import Emu, connect, wait_for
from pymavlink import mavutil


def read_until(fd, needle: bytes, buf: bytearray, timeout=30.0) -> bytes:
    end = time.monotonic() + timeout
    while needle not in buf and time.monotonic() < end:
        ready, _, _ = select.select([fd], [], [], 0.2)
        if ready:
            try:
                buf += os.read(fd, 65536)
            except OSError:                    # the child closed the terminal
                break
    assert needle in buf, f"{needle!r} not in terminal output {bytes(buf[-2000:])!r}"
    return bytes(buf)


def read_for(fd, buf: bytearray, seconds: float) -> bytes:
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        ready, _, _ = select.select([fd], [], [], 0.05)
        if ready:
            buf += os.read(fd, 65536)
    return bytes(buf)


def terminal(columns=120, rows=40):
    master, slave = pty.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", rows, columns, 0, 0))
    return master, slave


def test_on_a_terminal_a_status_line_refreshes_and_sigusr1_prints_the_report(tmp_path):
    master, slave = terminal()
    proc = subprocess.Popen([sys.executable, "-m", "sitl", "--speedup", "5", "--workdir", str(tmp_path), "--no-log",
                             "--out", "udp:127.0.0.1:9", "--serve", "none"],
                            stdin=slave, stdout=slave, stderr=slave, start_new_session=True,
                            env={k: v for k, v in os.environ.items() if k not in ("COLUMNS", "LINES")})
    os.close(slave)
    buf = bytearray()
    try:
        read_until(master, b"ready to arm", buf)
        read_until(master, b"x | STABILIZE", buf)
        out = read_for(master, buf, 0.8)
        lines = [part for part in out.split(b"\r") if b"| STABILIZE" in part]
        assert len(lines) >= 2 and all(b"\n" not in line for line in lines)     # redrawn in place
        assert b"disarmed | alt    0.0 m | N     0.0 E     0.0 m | hdg 353" in lines[-1]
        proc.send_signal(signal.SIGUSR1)
        out = read_until(master, b"links:", buf)
        assert b"\r\x1b[Kxquad-sitl: status of vehicle 1" in out                # the status line cleared first
        assert b"lockstep paced at 5x real time; achieved" in out and b"loop 400 Hz" in out
        proc.send_signal(signal.SIGINT)                                          # Ctrl-C
        out = read_until(master, b"stopped after", buf)
        assert proc.wait(timeout=20) == 0
        assert b"Traceback" not in out
    finally:
        if proc.poll() is None:
            proc.kill()
        os.close(master)


def test_not_a_terminal_no_status_line_and_quiet_prints_only_warnings(tmp_path):
    (tmp_path / "eeprom-0.parm").write_text("PSC_POSZ_P 1.5\nthis line is broken\n")
    e = Emu(tmp_path)
    connect(e.port)
    rc, out, err = e.stop()
    assert rc == 0 and "ready to arm" in out and "| GUIDED" not in out and "\r" not in out
    assert "eeprom-0.parm:2: expected 'NAME VALUE'" in err and "starting at the defaults" in err
    assert (tmp_path / "eeprom-0.parm.bad-1").read_text().endswith("this line is broken\n")   # kept aside
    (tmp_path / "eeprom-0.parm").write_text("PSC_POSZ_P 1.5\nthis line is broken too\n")
    e = Emu(tmp_path, "--quiet")
    connect(e.port)
    rc, out, err = e.stop()
    assert rc == 0 and out == ""
    assert "warning:" in err and "kept as eeprom-0.parm.bad-2" in err      # the first one is not overwritten


def test_verbose_prints_what_the_vehicle_says_and_a_periodic_status_line(tmp_path):
    e = Emu(tmp_path, "--verbose")
    m = connect(e.port)
    m.mav.command_long_send(m.target_system, m.target_component, mavutil.mavlink.MAV_CMD_DO_SET_MODE, 0,
                            mavutil.mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, 99, 0, 0, 0, 0, 0)
    wait_for(m, "STATUSTEXT", lambda t: "No such mode 99" in t.text)
    rc, out, err = e.stop()
    assert rc == 0
    texts = [line for line in out.splitlines() if "No such mode 99" in line]
    assert texts and "WARNING   No such mode 99" in texts[0], out
    assert "x | STABILIZE disarmed | alt" in out


def test_help_documents_the_feedback_options():
    r = subprocess.run([sys.executable, "-m", "sitl", "--help"], capture_output=True, text=True, timeout=60)
    for opt in ("--quiet", "--verbose", "--log", "--no-log", "--serve", "USR1", "(default: 1.0)"):
        assert opt in r.stdout, opt
    r = subprocess.run([sys.executable, "-m", "sitl", "--quiet", "--verbose"], capture_output=True, text=True,
                       timeout=60)
    assert r.returncode == 2 and "not allowed with" in r.stderr


def test_speedup_max_runs_unpaced(tmp_path):
    e = Emu(tmp_path, "--no-log", speedup="max")
    m = connect(e.port)
    wait_for(m, "SYSTEM_TIME", lambda t: t.time_boot_ms > 20_000)     # clients see it: the vehicle is running
    rc, out, err = e.stop()
    assert rc == 0 and "speed-up max" in out and "as fast as possible (lockstep)" in out
    r = subprocess.run([sys.executable, "-m", "sitl", "--speedup", "fast"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "'fast' is not a number" in r.stderr


def test_a_second_emulator_on_the_same_tcp_port_says_what_to_do(tmp_path):
    e = Emu(tmp_path / "one")
    connect(e.port)
    r = subprocess.run([sys.executable, "-m", "sitl", "--workdir", str(tmp_path / "two"), "--no-log",
                        "--out", "udp:127.0.0.1:9", "--serve", f"tcp:127.0.0.1:{e.tcp_port}"],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "Address already in use" in r.stderr and "--instance N" in r.stderr
    assert "Traceback" not in r.stderr
    assert e.stop()[0] == 0                              # the first one is not disturbed


def test_home_with_a_southern_latitude_as_a_separate_argument():
    from sitl.app.cli import _join_negative_values, build_parser
    argv = _join_negative_values(["--home", "-35.36,149.16,584,353", "--speedup", "2"])
    args = build_parser().parse_args(argv)
    assert args.home == (-35.36, 149.16, 584.0, 353.0) and args.speedup == 2.0
