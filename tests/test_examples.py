"""Every script in examples/ runs, against the emulator at 10x, and does what its docstring says."""

import os
import re
import signal
import socket
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"


def run_example(name, *args, timeout=240):
    """Run one example in a process group of its own, killed whole (with any emulators it started) on timeout."""
    proc = subprocess.Popen([sys.executable, str(EXAMPLES / name), *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, cwd=ROOT, start_new_session=True)
    try:
        out, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        out, err = proc.communicate()
        raise AssertionError(f"{name} timed out:\n{out}\n{err}") from None
    assert proc.returncode == 0, f"{name} failed:\n{out}\n{err}"
    assert "Traceback" not in err
    return out


def corners(out):
    return [(float(n), float(e), float(a)) for n, e, a in
            re.findall(r"at north\s+(-?[\d.]+) m, east\s+(-?[\d.]+) m, altitude\s+(-?[\d.]+) m", out)]


def flat(rows):
    return [v for row in rows for v in row]


def test_every_example_is_tested():
    here = Path(__file__).read_text()
    for script in EXAMPLES.glob("*.py"):
        assert f'"{script.name}"' in here, f"{script.name} has no test"


def test_the_readme_quickstart_script_flies(emu):
    out = run_example("quickstart.py", f"udpin:127.0.0.1:{emu.port}")
    north, east = (float(v) for v in re.search(r"arrived at north (-?[\d.]+) m, east (-?[\d.]+) m", out).groups())
    assert abs(north - 20) < 0.6 and abs(east - 10) < 0.6
    readme = (ROOT / "README.md").read_text()
    script = (EXAMPLES / "quickstart.py").read_text()
    assert script.split('"""', 2)[2].strip() in readme          # the README shows exactly this script


def test_fly_square_with_pymavlink(emu):
    out = run_example("fly_square.py", f"udpin:127.0.0.1:{emu.port}")
    assert flat(corners(out)) == pytest.approx(flat([(20, 0, 10), (20, 20, 10), (0, 20, 10), (0, 0, 10)]), abs=0.3)
    assert out.strip().endswith("landed and disarmed")


def test_fly_square_with_mavsdk(emu):
    out = run_example("fly_square_mavsdk.py", f"udpin://0.0.0.0:{emu.port}")
    assert flat(corners(out)) == pytest.approx(flat([(20, 0, 10), (20, 20, 10), (0, 20, 10), (0, 0, 10)]), abs=0.3)
    assert out.strip().endswith("landed and disarmed")


def test_mission_upload_and_auto(emu):
    out = run_example("mission.py", f"udpin:127.0.0.1:{emu.port}")
    assert "uploaded 7 items" in out
    assert [int(s) for s in re.findall(r"reached item (\d+)", out)] == [1, 2, 3, 5, 6]   # DO items are not "reached"
    assert "vehicle says: Mission: 1 Takeoff" in out and "landed and disarmed" in out


def test_tune_pid_live_changes_the_step_response(emu, tmp_path):
    png = tmp_path / "roll.png"
    out = run_example("tune_pid.py", f"udpin:127.0.0.1:{emu.port}", "--plot", str(png))
    rows = [(float(g), float(r), float(o)) for g, r, o in
            re.findall(r"^\s+([\d.]+) \|\s+([\d.]+) s \|\s+([\d.]+) %$", out, re.M)]
    assert [g for g, _, _ in rows] == [3.0, 6.0, 12.0]
    rises = [r for _, r, _ in rows]
    assert rises[0] > 1.8 * rises[1] > 1.8 * rises[2] > 0      # a higher gain answers faster ...
    # ... and, the angle loop being ArduCopter's square-root controller (the deceleration within
    # ATC_ACCEL_R_MAX / 2), overshoots little at any of them
    assert all(o < 5.0 for _, _, o in rows)
    from autopilot.params import ParameterRegistry
    shipped = float(ParameterRegistry.from_defaults()["ATC_ANG_RLL_P"])
    assert f"ATC_ANG_RLL_P back to {shipped:g}" in out
    assert png.read_bytes()[:4] == b"\x89PNG"


def _ports_free(instance: int) -> bool:
    for port, kind in ((14550 + 10 * instance, socket.SOCK_DGRAM), (14540 + instance, socket.SOCK_DGRAM),
                       (5760 + 10 * instance, socket.SOCK_STREAM)):
        s = socket.socket(socket.AF_INET, kind)
        try:
            s.bind(("127.0.0.1", port))
        except OSError:
            return False
        finally:
            s.close()
    return True


def test_a_swarm_in_one_process():
    first = next(n for n in range(0, 90) if all(_tcp_free(5760 + 10 * (n + k)) for k in range(3)))
    udp = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    udp.bind(("127.0.0.1", 0))
    port = udp.getsockname()[1]
    udp.close()
    out = run_example("swarm.py", "--speedup", "10", "--port", str(port), "--first-instance", str(first))
    assert f"shared port {port}: system ids {[first + 1, first + 2, first + 3]}" in out
    for k in range(first, first + 3):
        assert f"vehicle {k}: system id {k + 1} on tcp port {5760 + 10 * k}" in out
        assert f"vehicle {k}: landed and disarmed" in out
    lons = [float(v) for v in re.findall(r"15 m north of its home, lat -?[\d.]+ lon (-?[\d.]+)", out)]
    assert len(lons) == 3 and [round((lon - lons[0]) * 1e5 * 0.908) for lon in lons] == [0, 8, 16]   # 8 m apart


def _tcp_free(port: int) -> bool:
    s = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    try:
        s.bind(("127.0.0.1", port))
        return True
    except OSError:
        return False
    finally:
        s.close()


def test_several_vehicles_with_instances():
    first = next(n for n in range(0, 8) if all(_ports_free(n + k) for k in range(3)))
    out = run_example("several_vehicles.py", "--speedup", "10", "--first-instance", str(first))
    for k in range(3):
        n = first + k
        assert f"instance {n}: system id {n + 1} on port {14550 + 10 * n}" in out
        assert f"instance {n}: landed and disarmed" in out
    positions = [(float(e), float(a)) for e, a in re.findall(r"in position, north [\d.]+ m, east (-?[\d.]+) m, "
                                                             r"altitude ([\d.]+) m", out)]
    assert flat(positions) == pytest.approx([0, 5, 8, 7, 16, 9], abs=0.3)
