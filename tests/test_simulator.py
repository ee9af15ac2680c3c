"""The Python API: Simulator (lockstep, no sockets) and the background emulator for users' tests."""

import math

import pytest
from pymavlink import mavutil

from autopilot.params import ParameterValueError
from sitl import Simulator
from sitl.api.testing import running_emulator


def fly(sim):
    sim.set_mode("GUIDED")
    sim.arm()
    sim.takeoff(10.0)
    sim.run(8.0)
    sim.goto(20.0, 10.0, -12.0)
    sim.run(15.0)
    return sim.state


def test_simulator_takes_off_and_flies_to_a_point_deterministically():
    a, b = fly(Simulator()), fly(Simulator())
    assert a == b
    assert (a.x, a.y) == pytest.approx((20.0, 10.0), abs=0.05)
    # (the height by the barometer, calibrated at boot on one noisy sample: this flight arms at once)
    assert a.z == pytest.approx(-12.0, abs=0.25)
    assert fly(Simulator(seed=1)) != a                    # another seed, other noise


def test_simulator_modes_params_and_errors(tmp_path):
    sim = Simulator("table1_plus", params={"WPNAV_SPEED": 500})
    assert sim.get_param("WPNAV_SPEED") == 500 and sim.airframe.geometry == "plus"
    with pytest.raises(ParameterValueError):
        sim.set_param("WPNAV_SPEED", float("nan"))
    assert sim.get_param("WPNAV_SPEED") == 500
    with pytest.raises(RuntimeError, match="needs GUIDED"):
        sim.takeoff(5.0)
    sim.set_mode("GUIDED")
    with pytest.raises(RuntimeError, match="not armed"):
        sim.takeoff(5.0)
    sim.set_mode("GUIDED")
    sim.arm()
    sim.takeoff(5.0)
    assert sim.run(10.0, until=lambda s: -s.state.z > 4.9)
    sim.set_mode("LAND")
    assert sim.run(30.0, until=lambda s: not s.armed) and sim.on_ground
    with pytest.raises(ValueError):
        sim.set_mode("NOT_A_MODE")
    parm = tmp_path / "fast.parm"
    parm.write_text("WPNAV_SPEED 1500\n")
    assert Simulator(params=parm).get_param("WPNAV_SPEED") == 1500


def test_simulator_velocity_and_attitude_setpoints():
    sim = Simulator()
    sim.set_mode("GUIDED")
    sim.arm()
    sim.takeoff(10.0)
    sim.run(10.0)
    sim.set_velocity(2.0, 0.0, 0.0, yaw_deg=0.0)
    sim.run(2.5)                                          # refreshed within GUID_TIMEOUT (3 s) ...
    sim.set_velocity(2.0, 0.0, 0.0, yaw_deg=0.0)
    sim.run(2.5)
    assert sim.state.vx == pytest.approx(2.0, abs=0.05) and abs(sim.state.vy) < 0.05
    sim.run(6.0)                                          # ... or it stops, as ArduCopter does
    assert abs(sim.state.vx) < 0.1
    sim.set_attitude(10.0, 0.0, 0.0, climb_rate=0.0)
    sim.run(1.0)
    assert math.degrees(sim.state.phi) == pytest.approx(10.0, abs=0.3) and abs(sim.state.vz) < 0.2
    assert sim.state.vy > 0.5                             # rolled right: accelerating east
    with pytest.raises(ValueError, match="finite"):
        sim.set_velocity(float("nan"), 0.0, 0.0)
    with pytest.raises(ValueError, match="finite"):
        sim.set_attitude(0.0, float("inf"), 0.0)
    sim.set_mode("LAND")
    with pytest.raises(RuntimeError, match="needs GUIDED"):
        sim.set_velocity(1.0, 0.0, 0.0)


def test_running_emulator_serves_pymavlink_on_free_ports():
    with running_emulator(speedup=10) as emu:
        m = mavutil.mavlink_connection(emu.udp_url)
        assert m.wait_heartbeat(timeout=30) is not None
        t = mavutil.mavlink_connection(emu.tcp_url)
        assert t.wait_heartbeat(timeout=30) is not None
        m.close()
        t.close()
    assert emu.emulator.stop_requested


def test_the_pytest_fixture(xquad_emulator):
    m = mavutil.mavlink_connection(xquad_emulator.udp_url)
    hb = m.wait_heartbeat(timeout=30)
    assert hb.type == mavutil.mavlink.MAV_TYPE_QUADROTOR
    m.close()


def test_the_readme_python_api_snippets_run(capsys):
    from pathlib import Path
    readme = (Path(__file__).resolve().parent.parent / "README.md").read_text()
    section = readme.split("## Python API", 1)[1].split("\n## ", 1)[0]
    blocks = [b.split("```", 1)[0] for b in section.split("```python\n")[1:]]
    assert len(blocks) == 4
    spaces = []
    for block in blocks:
        spaces.append({})
        exec(compile(block, "README.md", "exec"), spaces[-1])
    out = capsys.readouterr().out
    assert "State(" in out and "GUIDED" in out and "HEARTBEAT" in out
    swarm = spaces[1]["swarm"]                           # the swarm: three vehicles, each up at 10 m
    assert len(swarm) == 3 and all(9.5 < -sim.state.z < 10.5 for sim in swarm)
    b = spaces[2]["b"]                                   # the batch: 1000 gains, every vehicle on its way
    assert b.n == 1000 and not b.failed.any() and (b.positions_ned[:, 0] > 2.0).all()
