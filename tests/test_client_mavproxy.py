"""MAVProxy, run as a user runs it (interactive commands on its standard input), against the emulator."""

import os
import queue
import re
import shutil
import signal
import subprocess
import sys
import threading
import time

import pytest
from emuproc import Emu, assert_clean_exit, wait_for

MAVPROXY = shutil.which("mavproxy.py") or os.path.join(os.path.dirname(sys.executable), "mavproxy.py")


class MAVProxy:
    def __init__(self, master: str | list[str], cwd):
        masters = [master] if isinstance(master, str) else master      # (several: one per vehicle of a swarm)
        args = [a for m in masters for a in ("--master", m)]
        self.proc = subprocess.Popen([sys.executable, MAVPROXY, *args, "--nowait"], cwd=cwd,
                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                     text=True, bufsize=1, start_new_session=True)
        self.lines: queue.Queue[str] = queue.Queue()
        self.seen: list[str] = []          # read, not yet matched, printed since the last command
        self.history: list[str] = []       # everything it printed
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self):
        for line in self.proc.stdout:
            self.lines.put(line.rstrip("\n"))
            self.history.append(line.rstrip("\n"))

    def send(self, command: str) -> None:
        """A command; what :meth:`expect` looks for from now on is what MAVProxy prints after it (output
        printed before cannot answer it)."""
        self.seen.clear()
        while True:
            try:
                self.lines.get_nowait()
            except queue.Empty:
                break
        self.proc.stdin.write(command + "\n")
        self.proc.stdin.flush()

    def expect(self, pattern: str, timeout: float = 60.0) -> str:
        rx = re.compile(pattern)
        for line in self.seen:
            if rx.search(line):
                self.seen.remove(line)
                return line
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            try:
                line = self.lines.get(timeout=0.2)
            except queue.Empty:
                continue
            if rx.search(line):
                return line
            self.seen.append(line)
        raise AssertionError(f"MAVProxy never printed {pattern!r}; last lines:\n" + "\n".join(self.seen[-30:]))

    def close(self) -> None:
        # a MAVProxy child ignores 'exit' and SIGTERM and keeps its port: kill the whole group
        try:
            os.killpg(self.proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        self.proc.wait(timeout=10)


HOME_LAT_E7, HOME_LON_E7 = -353632610, 1491652300
WAYPOINTS = """QGC WPL 110
0\t1\t0\t16\t0\t0\t0\t0\t-35.363261\t149.165230\t584.000000\t1
1\t0\t3\t22\t0\t0\t0\t0\t0\t0\t10.000000\t1
2\t0\t3\t16\t0\t0\t0\t0\t-35.363171\t149.165230\t10.000000\t1
3\t0\t3\t16\t0\t0\t0\t0\t-35.363171\t149.165340\t12.000000\t1
4\t0\t3\t20\t0\t0\t0\t0\t0\t0\t0\t1
"""


@pytest.fixture
def mavproxy(tmp_path):
    emu = Emu(tmp_path, speedup=5)
    mp = MAVProxy(f"udpin:127.0.0.1:{emu.port}", tmp_path)
    yield emu, mp
    mp.close()
    assert_clean_exit(*emu.stop())


def observe(emu, msg_type: str, cond, timeout: float = 60.0):
    """What the vehicle itself reports, on a link of its own (TCP): the first ``msg_type`` meeting ``cond``."""
    m = emu.tcp_connection()
    try:
        return wait_for(m, msg_type, cond, timeout)
    finally:
        m.close()


def _near_home(p) -> bool:
    return abs(p.lat - HOME_LAT_E7) < 20 and abs(p.lon - HOME_LON_E7) < 20 and p.relative_alt < 300   # 2 m, 0.3 m


def test_mavproxy_detects_flies_tunes_and_runs_a_mission(mavproxy, tmp_path):
    emu, mp = mavproxy
    mp.expect(r"Detected vehicle 1:1")
    mp.expect(r"Received \d+ parameters \(ftp\)", timeout=60)  # over MAVLink FTP, @PARAM/param.pck
    mp.send("mode GUIDED")
    mp.expect(r"Got COMMAND_ACK: DO_SET_MODE: ACCEPTED")
    mp.send("arm throttle")
    mp.expect(r"Got COMMAND_ACK: COMPONENT_ARM_DISARM: ACCEPTED")
    mp.expect(r"^ARMED")
    mp.send("takeoff 10")
    mp.expect(r"Got COMMAND_ACK: NAV_TAKEOFF: ACCEPTED")
    observe(emu, "GLOBAL_POSITION_INT", lambda p: abs(p.relative_alt - 10_000) < 300)       # at 10 m [mm]
    observe(emu, "HEARTBEAT", lambda h: h.custom_mode == 4 and h.base_mode & 128)            # GUIDED, armed
    mp.send("param set ATC_RAT_RLL_P 0.25")
    time.sleep(1.0)                                           # MAVProxy checks the echo before the fetch
    mp.send("param fetch ATC_RAT_RLL_P")
    mp.expect(r"ATC_RAT_RLL_P = 0\.25")
    assert not any("Failed to set" in line for line in mp.history)
    (tmp_path / "square.txt").write_text(WAYPOINTS)
    mp.send(f"wp load {tmp_path / 'square.txt'}")
    mp.expect(r"Sent all 5 waypoints")
    mp.expect(r"Got MISSION_ACK: TYPE_MISSION: ACCEPTED")
    mp.send("wp list")
    mp.expect(r"Saved 5 waypoints")                          # downloaded: all five came back
    mp.send("mode AUTO")
    mp.expect(r"AUTO>|Mode AUTO")
    mp.expect(r"Reached command #2", timeout=90)
    mp.expect(r"Reached command #3", timeout=90)
    mp.expect(r"^DISARMED", timeout=120)                      # the mission ends with RTL: landed, disarmed
    observe(emu, "GLOBAL_POSITION_INT", _near_home)
    observe(emu, "HEARTBEAT", lambda h: h.custom_mode == 3 and not h.base_mode & 128)     # AUTO, disarmed
    mp.send("mode LOITER")
    mp.expect(r"LOITER>|Mode LOITER")
    mp.send("rc 3 1100")
    mp.send("arm throttle")
    mp.expect(r"^ARMED")
    mp.send("rc 3 1800")                                      # the pilot climbs in LOITER
    mp.expect(r"height [1-9]", timeout=60)
    observe(emu, "GLOBAL_POSITION_INT", lambda p: p.relative_alt > 1000 and p.vz < 0)        # climbing
    mp.send("rc 3 1500")
    mp.send("mode RTL")
    mp.expect(r"RTL>|Mode RTL")
    mp.expect(r"^DISARMED", timeout=120)
    observe(emu, "GLOBAL_POSITION_INT", _near_home)


def test_mavproxy_fence_enable_a_breach_and_the_flight_log(mavproxy):
    emu, mp = mavproxy
    mp.expect(r"Detected vehicle 1:1")
    mp.expect(r"Received \d+ parameters", timeout=60)
    mp.send("param set FENCE_ALT_MAX 15")
    mp.send("fence enable")
    mp.expect(r"Got COMMAND_ACK: DO_FENCE_ENABLE: ACCEPTED")
    mp.send("mode GUIDED")
    mp.send("arm throttle")
    mp.expect(r"^ARMED")
    mp.send("takeoff 10")
    observe(emu, "GLOBAL_POSITION_INT", lambda p: abs(p.relative_alt - 10_000) < 300)       # at 10 m [mm]
    mp.send("rc 3 1800")                                       # the pilot climbs through the ceiling in ALT_HOLD
    mp.send("mode ALT_HOLD")
    mp.expect(r"Fence breached: max altitude", timeout=60)
    mp.expect(r"RTL>|Mode RTL")
    observe(emu, "HEARTBEAT", lambda h: h.custom_mode == 6)                                  # RTL
    mp.send("rc 3 1500")
    mp.expect(r"^DISARMED", timeout=120)
    observe(emu, "GLOBAL_POSITION_INT", _near_home)
    # the flight's onboard log, listed and downloaded with MAVProxy's log module
    mp.send("log list")
    size = int(re.search(r"size (\d+)", mp.expect(r"Log 1  numLogs 1 lastLog 1 size \d+")).group(1))
    mp.send("log download 1 flight.bin")
    mp.expect(r"Finished downloading flight.bin \(\d+ bytes", timeout=60)
    got = (emu.workdir / "flight.bin").read_bytes()
    # the open log may have grown since the listing (the learned hover throttle saved after disarm is logged):
    # the download has what the file had when it was asked for, as ArduPilot's get_log_info
    assert len(got) >= size and got == (emu.workdir / "logs" / "00000001.BIN").read_bytes()[:len(got)]
    from pymavlink import DFReader
    log = DFReader.DFReader_binary(str(emu.workdir / "flight.bin"))
    records = list(iter(lambda: log.recv_match(type=["MSG", "MODE"]), None))
    texts = [m.Message for m in records if m.get_type() == "MSG"]
    assert "Fence breached: max altitude" in texts and 6 in [m.Mode for m in records if m.get_type() == "MODE"]


def test_mavproxy_signing_setup_then_unsigned_clients_are_refused(mavproxy):
    emu, mp = mavproxy
    mp.expect(r"Detected vehicle 1:1")
    mp.expect(r"Received \d+ parameters", timeout=60)
    mp.send("signing setup correct-horse")
    mp.expect(r"Sent secret_key")
    time.sleep(1.0)
    mp.send("mode GUIDED")                                   # MAVProxy now signs: obeyed
    mp.expect(r"Got COMMAND_ACK: DO_SET_MODE: ACCEPTED")
    from pymavlink import mavutil
    intruder = mavutil.mavlink_connection(f"tcp:127.0.0.1:{emu.tcp_port}", source_system=255)
    assert intruder.wait_heartbeat(timeout=30) is not None
    intruder.mav.command_long_send(1, 1, 400, 0, 1, 0, 0, 0, 0, 0, 0)     # an unsigned arm
    assert intruder.recv_match(type="COMMAND_ACK", blocking=True, timeout=3) is None
    intruder.close()
    mp.send("arm throttle")
    mp.expect(r"Got COMMAND_ACK: COMPONENT_ARM_DISARM: ACCEPTED")
    assert (emu.workdir / "signing-0.key").exists()
