"""A swarm in one process (``xquad-sitl --count N``, :class:`sitl.Swarm`): each vehicle what ``--instance i``
runs -- its system id, ports, folder and home -- stepped in one loop, in step with the others, flying as it
would alone, and a vehicle's bad input or file touching only that vehicle."""

import math
import os
import subprocess
import sys
import time

import pytest
from pymavlink import mavutil

from autopilot.geo import Location, global_to_ned
from sitl import Swarm
from sitl.api.testing import running_swarm
from sitl.app.emulator import EmulatorConfig
from sitl.app.swarm import EmulatorSwarm, SwarmError, line_offsets, read_swarm_file, swarm_configs


def test_each_vehicle_is_its_instance_with_its_id_ports_folder_and_home(tmp_path):
    base = EmulatorConfig(instance=2, workdir=str(tmp_path), log_dir=str(tmp_path / "logs"), speedup=None)
    configs = swarm_configs(base, 3, line_offsets(range(2, 5), 90.0, 10.0))
    assert [c.instance for c in configs] == [2, 3, 4]
    assert [c.system_id() for c in configs] == [3, 4, 5]
    assert [c.serve_endpoints() for c in configs] == [[("127.0.0.1", 5780)], [("127.0.0.1", 5790)],
                                                      [("127.0.0.1", 5800)]]
    assert all(c.out_endpoints() == [("127.0.0.1", 14550)] for c in configs)     # one port, every system id
    assert [c.workdir for c in configs] == [str(tmp_path / n) for n in ("2", "3", "4")]
    assert [c.log_dir for c in configs] == [str(tmp_path / "logs" / n) for n in ("2", "3", "4")]
    lat, lon, alt, hdg = base.home
    origin = Location(lat, lon, alt)
    for k, c in enumerate(configs):
        n, e, d = global_to_ned(origin, c.home[0], c.home[1], c.home[2])
        assert n == pytest.approx(0.0, abs=1e-3) and e == pytest.approx(10.0 * k, abs=1e-3) and c.home[3] == hdg
    per_instance = swarm_configs(EmulatorConfig(workdir=str(tmp_path)), 2, outputs="instance")
    assert [c.out_endpoints() for c in per_instance] == [[("127.0.0.1", 14550), ("127.0.0.1", 14540)],
                                                         [("127.0.0.1", 14560), ("127.0.0.1", 14541)]]
    alone = swarm_configs(EmulatorConfig(workdir=str(tmp_path), sysid=7), 1)[0]
    assert alone.workdir == str(tmp_path) and alone.system_id() == 7            # --count 1: --instance itself


@pytest.mark.parametrize("kwargs, count, why", [
    (dict(sysid=5), 2, "--sysid with --count"),
    (dict(ins=[("127.0.0.1", 14600)]), 2, "--in with --count"),
    (dict(instance=5), 6, "per-instance outputs"),
    (dict(), 0, "1..1020"),
    (dict(), 1021, "1..1020"),
])
def test_a_swarm_that_cannot_be_set_up_is_refused_with_why(tmp_path, kwargs, count, why):
    outputs = "instance" if why == "per-instance outputs" else "shared"
    with pytest.raises(SwarmError, match=why):
        swarm_configs(EmulatorConfig(workdir=str(tmp_path), **kwargs), count, outputs=outputs)


def test_past_255_vehicles_the_system_ids_repeat_each_block_on_its_own_shared_port(tmp_path):
    """MAVLink's system id is one byte: vehicle instance i has id i % 255 + 1, and each block of 255 sends to
    its own shared port (14550 + block), so no ground station hears two vehicles with one id; every vehicle
    keeps its own TCP port and folder."""
    configs = swarm_configs(EmulatorConfig(workdir=str(tmp_path)), 600)
    assert [c.system_id() for c in configs[:2]] == [1, 2] and configs[254].system_id() == 255
    assert [c.system_id() for c in configs[255:257]] == [1, 2] and configs[599].system_id() == 90
    assert {c.outs[0][1] for c in configs[:255]} == {14550} and {c.outs[0][1] for c in configs[255:510]} == {14551}
    assert {c.outs[0][1] for c in configs[510:]} == {14552}
    for block in (configs[:255], configs[255:510], configs[510:]):
        assert len({c.system_id() for c in block}) == len(block)                # (unique on each port)
    assert len({c.serve_endpoints()[0][1] for c in configs}) == 600 and len({c.workdir for c in configs}) == 600


def test_the_swarm_file_is_sim_vehicles_swarminit(tmp_path):
    f = tmp_path / "swarminit.txt"
    f.write_text("# instance=east,north,up,heading\n0=0,0,0,0\n1=5,10,2   # a comment\n1=99,99,99\n2=-3,4,0,90\n")
    assert read_swarm_file(f) == {0: (0.0, 0.0, 0.0, 0.0), 1: (5.0, 10.0, 2.0, None), 2: (-3.0, 4.0, 0.0, 90.0)}
    for bad in ("1=5,10", "x=1,2,3", "1=1,2,3,4,5", "1=nan,2,3", "-1=1,2,3", "1 5 10 0"):
        f.write_text(f"0=0,0,0\n{bad}\n")
        with pytest.raises(SwarmError, match=r"swarminit.txt:2"):
            read_swarm_file(f)
    with pytest.raises(SwarmError, match="cannot read"):
        read_swarm_file(tmp_path / "missing.txt")


def _configs(tmp_path, count):
    base = EmulatorConfig(outs=[("127.0.0.1", 9)], serves=[], speedup=None, workdir=str(tmp_path), log_dir=None)
    return swarm_configs(base, count)


def test_vehicles_stepped_together_fly_as_each_would_alone(tmp_path):
    """The same commands to vehicle 1 of a swarm of 3 and to the same instance run alone: bit for bit the same
    flight (each vehicle's Python runs at its own wake times, its sockets and files its own), and the others
    stay in step in simulated time."""
    swarm = EmulatorSwarm(_configs(tmp_path / "swarm", 3))
    alone = EmulatorSwarm(_configs(tmp_path / "alone", 3)[1:2])
    try:
        for sw, emu in ((swarm, swarm[1]), (alone, alone[0])):
            sw.step(40)
            fw = emu.firmware
            assert fw.set_mode(4)[0] and fw.arm(False)[0] and fw.takeoff(5.0)[0]
            for _ in range(100):                  # 10 s of simulated time in rounds of 0.1 s
                sw.step(40)
        a, b = swarm[1].harness.vehicle.state, alone[0].harness.vehicle.state
        assert (a.x, a.y, a.z, a.psi) == (b.x, b.y, b.z, b.psi) and -a.z > 4.0
        assert {e.harness.time_us for e in swarm.emulators} == {swarm.time_us}
        assert swarm[0].harness.vehicle.on_ground and swarm[2].harness.vehicle.on_ground
        assert [e.firmware.sysid for e in swarm.emulators] == [1, 2, 3]
    finally:
        swarm.close()
        alone.close()


def test_a_lazy_swarm_in_two_threads_flies_each_vehicle_as_it_would_alone(tmp_path):
    """Stepped as ``xquad-sitl --count N`` steps it -- the vehicles nothing waits for left behind and run in one
    go, two threads each stepping its share (one's flight core running while the other's Python does) -- every
    vehicle flies bit for bit as it does alone, stepped every round in one thread."""
    swarm = EmulatorSwarm(_configs(tmp_path / "swarm", 4))
    alone = [EmulatorSwarm(_configs(tmp_path / f"alone{i}", 4)[i:i + 1]) for i in range(4)]
    try:
        assert swarm.workers == min(2, os.cpu_count() or 1)
        behind = 0
        for sw, emus in ((swarm, swarm.emulators), *((a, a.emulators) for a in alone)):
            sw.step(40)
            for emu in emus:
                fw = emu.firmware
                if emu.config.instance in (1, 2):
                    assert fw.set_mode(4)[0] and fw.arm(False)[0] and fw.takeoff(4.0 + emu.config.instance)[0]
            for _ in range(120):                  # 12 s of simulated time in rounds of 0.1 s
                sw.step(40, lazy=sw is swarm)
                behind = max(behind, max(sw.owed)) if sw is swarm else behind
            sw.sync()
        assert behind > 0                          # (vehicles were left behind)
        for i in range(4):
            a, b = swarm[i], alone[i][0]
            assert a.harness.vehicle.values() == b.harness.vehicle.values(), i
            assert list(a.firmware.fast.f) == list(b.firmware.fast.f), i
            assert a.harness.time_us == b.harness.time_us == swarm.time_us
        assert -swarm[2].harness.vehicle.state.z > 5.5 and swarm[0].harness.vehicle.on_ground
    finally:
        swarm.close()
        for a in alone:
            a.close()


def test_a_corrupt_file_in_one_vehicles_folder_touches_only_that_vehicle(tmp_path):
    configs = _configs(tmp_path, 2)
    first = EmulatorSwarm(configs)
    answers: list = []
    try:
        for emu in first.emulators:
            emu.firmware.set_params_durably({"WPNAV_SPEED": 700.0}, answers.append)
        for _ in range(40):
            first.step(4)
            for emu in first.emulators:
                emu.writer.flush()
    finally:
        first.close()
    assert answers == [None, None]                                   # both saves acknowledged durable
    saved = [tmp_path / "0" / "eeprom-0.parm", tmp_path / "1" / "eeprom-1.parm"]
    assert all(p.exists() for p in saved)                            # each in its vehicle's own folder
    saved[1].write_bytes(b"\x00\xff garbage \x01 WPNAV_SPEED nan\n")
    warnings: list[str] = []
    again = EmulatorSwarm(configs, warn=warnings.append)
    try:
        again.step(40)
        assert again[0].firmware.params["WPNAV_SPEED"] == 700.0                    # vehicle 1 untouched
        assert any(w.startswith("[2] ") for w in warnings) and not any(w.startswith("[1] ") for w in warnings)
    finally:
        again.close()


def test_one_ground_station_sees_every_vehicle_on_the_shared_port_and_each_on_its_own_tcp_port():
    with running_swarm(3, speedup=20.0) as sw:
        m = mavutil.mavlink_connection(sw.udp_url, source_system=255)
        seen: dict[int, tuple] = {}
        end = time.monotonic() + 30
        while len(seen) < 3 and time.monotonic() < end:
            r = m.recv_match(type="GLOBAL_POSITION_INT", blocking=True, timeout=1)
            if r is not None:
                seen[r.get_srcSystem()] = (r.lat, r.lon)
        assert sorted(seen) == [1, 2, 3]
        lon_m = 111319.5 * math.cos(math.radians(seen[1][0] * 1e-7)) * 1e-7
        assert [round((seen[i][1] - seen[1][1]) * lon_m) for i in (1, 2, 3)] == [0, 10, 20]   # 10 m apart east
        # vehicle 2, commanded on its own TCP link, takes off; its neighbours stay on the ground
        t = mavutil.mavlink_connection(sw.tcp_urls[1], source_system=255)
        hb = t.wait_heartbeat(timeout=20)
        assert hb is not None and hb.get_srcSystem() == 2
        t.mav.command_long_send(2, 1, mavutil.mavlink.MAV_CMD_DO_SET_MODE, 0, 1, 4, 0, 0, 0, 0, 0)
        armed = False
        end = time.monotonic() + 30
        while not armed and time.monotonic() < end:
            t.mav.command_long_send(2, 1, mavutil.mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 0, 1, 0, 0, 0, 0, 0, 0)
            ack = t.recv_match(type="COMMAND_ACK", blocking=True, timeout=2)
            armed = ack is not None and ack.command == 400 and ack.result == 0
        assert armed
        t.mav.command_long_send(2, 1, mavutil.mavlink.MAV_CMD_NAV_TAKEOFF, 0, 0, 0, 0, 0, 0, 0, 8.0)
        end = time.monotonic() + 30
        while time.monotonic() < end and -sw.swarm[1].harness.vehicle.state.z < 7.0:
            time.sleep(0.1)
        assert -sw.swarm[1].harness.vehicle.state.z > 7.0
        assert sw.swarm[0].harness.vehicle.on_ground and sw.swarm[2].harness.vehicle.on_ground
        t.close()
        m.close()


def test_the_python_swarm_flies_n_vehicles_in_step_each_as_its_own_simulator():
    with Swarm(3, spacing_m=10.0) as swarm, Swarm(1, offsets=[(10.0, 0.0, 0.0)]) as single:   # (its home)
        for sim in (swarm[1], single[0]):
            sim.set_mode("GUIDED")
            sim.arm()
            sim.takeoff(6.0)
        swarm.run(8.0)
        single.run(8.0)
        a, b = swarm[1].state, single[0].state
        assert (a.x, a.y, a.z) == (b.x, b.y, b.z) and -a.z > 5.0        # vehicle 1 flies as it would alone
        assert swarm[0].on_ground and swarm[2].on_ground and swarm.time_s == pytest.approx(single.time_s)
        assert [s.firmware.sysid for s in swarm] == [1, 2, 3]
        assert swarm.run(30.0, until=lambda sw: sw[1].state.z > -1.0) is False     # (never lands by itself)
    with pytest.raises(ValueError):
        Swarm(0)
    with pytest.raises(ValueError):
        Swarm(2, offsets=[(0.0, 0.0, 0.0)])


def test_the_command_line_refuses_a_swarm_it_cannot_run(tmp_path):
    for args, why in ((["--count", "2", "--sysid", "3"], "--sysid with --count"),
                      (["--count", "2", "--auto-offset-line", "90"], "--auto-offset-line"),
                      (["--count", "2", "--swarm", str(tmp_path / "none.txt")], "cannot read")):
        r = subprocess.run([sys.executable, "-m", "sitl", "--workdir", str(tmp_path), *args],
                           capture_output=True, text=True, timeout=60)
        assert r.returncode == 2 and why in r.stderr, (args, r.stderr)


def test_mavsdk_flies_two_vehicles_of_a_swarm_one_system_each():
    """MAVSDK's multiple-drones example shape: one System (its own mavsdk_server) per vehicle, each on the
    vehicle's own UDP port; both take off and each reports its own system's altitude."""
    import asyncio

    from emuproc import free_tcp_port
    from mavsdk_grpc import System

    async def until(gen, pred, timeout=60.0):
        async def inner():
            async for value in gen:
                if pred(value):
                    return value
        return await asyncio.wait_for(inner(), timeout)

    async def fly(url: str, altitude: float) -> float:
        drone = System(port=free_tcp_port())
        await drone.connect(system_address=url)
        await until(drone.core.connection_state(), lambda s: s.is_connected)
        await until(drone.telemetry.health(), lambda h: h.is_armable and h.is_home_position_ok)
        await drone.action.set_takeoff_altitude(altitude)
        await drone.action.arm()
        await drone.action.takeoff()
        p = await until(drone.telemetry.position(), lambda p: p.relative_altitude_m > altitude - 0.3)
        drone._stop_mavsdk_server()
        return p.relative_altitude_m

    with running_swarm(2, speedup=5.0) as sw:
        async def both():
            return await asyncio.gather(fly(sw.own_mavsdk_urls[0], 6.0), fly(sw.own_mavsdk_urls[1], 9.0))
        alt0, alt1 = asyncio.run(both())
        assert 5.5 < alt0 < 7.5 and 8.5 < alt1 < 10.5
        assert 5.0 < -sw.swarm[0].harness.vehicle.state.z and 8.0 < -sw.swarm[1].harness.vehicle.state.z


def test_mavproxy_with_a_master_per_vehicle_commands_the_vehicle_it_selects(tmp_path):
    """sim_vehicle's multi-vehicle MAVProxy: a --master per vehicle, `vehicle N` to pick one; the picked one
    takes off, the other stays on the ground."""
    from test_client_mavproxy import MAVProxy

    with running_swarm(2, speedup=5.0) as sw:
        mp = MAVProxy(sw.tcp_urls, tmp_path)
        try:
            mp.expect(r"Detected vehicle 2:1|online system 2", timeout=60)
            mp.send("vehicle 2")
            end = time.monotonic() + 60
            while time.monotonic() < end and not sw.firmware(1).armed:
                mp.send("mode GUIDED")
                time.sleep(0.5)
                mp.send("arm throttle")
                time.sleep(1.0)
            assert sw.firmware(1).armed and not sw.firmware(0).armed
            mp.send("takeoff 7")
            end = time.monotonic() + 60
            while time.monotonic() < end and -sw.swarm[1].harness.vehicle.state.z < 6.5:
                time.sleep(0.2)
            assert -sw.swarm[1].harness.vehicle.state.z > 6.5 and sw.swarm[0].harness.vehicle.on_ground
        finally:
            mp.close()


def test_a_hovering_vehicle_of_a_swarm_takes_no_python_round(tmp_path, monkeypatch):
    """What sets a swarm's speed, counted: hovering in GUIDED with its TCP server, logs and the shared output,
    a vehicle's control, streamed telemetry, 10 Hz checks and log records run in the flight core, and the
    receiver's repeated frames are taken without a round, and every message of the default streams and the
    heartbeat are the flight core's, so its Python never wakes -- not even for a light round of the timed
    sends (Firmware.send_telemetry) -- however many vehicles share the loop.  Stepped as
    ``xquad-sitl --count N`` steps it (lazily: a vehicle nothing waits for is left behind and run in one go
    when the positions are broadcast, once a second), a quiet vehicle's flight core runs a few times a
    simulated second, not once a round."""
    base = EmulatorConfig(outs=[("127.0.0.1", 9)], serves=[("127.0.0.1", 0)], speedup=None,
                          workdir=str(tmp_path), log_dir=str(tmp_path))
    swarm = EmulatorSwarm(swarm_configs(base, 2, line_offsets(range(2), 90.0, 10.0)))
    try:
        swarm.step(40)
        for emu in swarm.emulators:
            fw = emu.firmware
            assert fw.set_mode(4)[0] and fw.arm(False)[0] and fw.takeoff(10.0)[0]
        while any(-e.harness.vehicle.state.z < 9.8 for e in swarm.emulators):
            swarm.step()
        swarm.run(5.0)                                   # (settled at the target)
        reasons: dict[str, int] = {}
        fw = swarm[1].firmware
        tick, send = fw.scheduler.tick, fw.send_telemetry
        light: list = []

        def counted(*args, **kwargs):
            reasons[fw.wake.reason] = reasons.get(fw.wake.reason, 0) + 1
            return tick(*args, **kwargs)

        def sent(*args, **kwargs):
            light.append(fw.wake.reason)
            return send(*args, **kwargs)

        harness = swarm[1].harness
        advance, runs = harness.advance, []

        def run(*args, **kwargs):
            runs.append(1)
            return advance(*args, **kwargs)

        monkeypatch.setattr(fw.scheduler, "tick", counted)
        monkeypatch.setattr(fw, "send_telemetry", sent)
        monkeypatch.setattr(harness, "advance", run)
        rounds = fw.rounds
        start = swarm.time_us
        while swarm.time_us - start < 20_000_000:
            swarm.step()                                 # (rounds of the loop, nothing changed from outside)
        assert reasons == {} and light == [], (reasons, light)
        assert fw.rounds - rounds == 0
        assert 200 <= len(runs) <= 240, len(runs)        # (stepped every round: a run each, two at the receiver's
        #                                                   timeout, its frames delivered between them)
        runs.clear()
        start = swarm.time_us
        while swarm.time_us - start < 20_000_000:
            swarm.step(lazy=True)                        # (as EmulatorSwarm.run steps it)
        swarm.sync()
        assert reasons == {} and light == [] and fw.rounds - rounds == 0
        assert len(runs) <= 120, len(runs)               # (left behind, run in one go between its own wakes)
    finally:
        swarm.close()


def test_a_flood_of_garbage_on_one_vehicles_link_leaves_its_neighbours_flight_unchanged(tmp_path):
    """Datagrams of garbage and of valid commands for the wrong vehicle poured at vehicle 1's UDP link while
    vehicle 2 takes off: vehicle 2 flies bit for bit as in a quiet swarm, and vehicle 1 stays where it was."""
    import socket

    def fly(flood: bool, folder) -> tuple:
        base = EmulatorConfig(outs=[], ins=[], serves=[], speedup=None, workdir=str(folder), log_dir=None)
        configs = swarm_configs(base, 2)
        receiver = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        receiver.bind(("127.0.0.1", 0))
        configs[0].ins = [receiver.getsockname()]
        receiver.close()
        swarm = EmulatorSwarm(configs)
        sender = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        mav = mavutil.mavlink.MAVLink(None, srcSystem=255)
        arm_other = mav.command_long_encode(2, 1, 400, 0, 1, 0, 0, 0, 0, 0, 0).pack(mav)
        accepted: list[bytes] = []
        swarm[0].endpoints[0].link.on_accept = accepted.append      # (what vehicle 1 took of the flood)
        try:
            swarm.step(40)
            fw = swarm[1].firmware
            assert fw.set_mode(4)[0] and fw.arm(False)[0] and fw.takeoff(6.0)[0]
            for k in range(200):
                if flood:
                    for j in range(50):
                        sender.sendto(bytes((k * 7 + j * 13 + i) % 256 for i in range(200)) if j % 2
                                      else arm_other, configs[0].ins[0])
                swarm.step(20)
            s = swarm[1].harness.vehicle.state
            assert bool(accepted) == flood                        # the flood did reach vehicle 1
            return (s.x, s.y, s.z, s.psi), swarm[0].firmware.armed, swarm[0].harness.vehicle.on_ground
        finally:
            sender.close()
            swarm.close()

    quiet = fly(False, tmp_path / "quiet")
    flooded = fly(True, tmp_path / "flooded")
    assert flooded == quiet and -quiet[0][2] > 5.0 and quiet[1:] == (False, True)


def test_a_reboot_of_one_vehicle_leaves_its_neighbours_flight_unchanged(tmp_path):
    """Vehicle 1 rebooted (as MAV_CMD_PREFLIGHT_REBOOT_SHUTDOWN asks) while vehicle 2 climbs: vehicle 1 boots
    again on the ground, vehicle 2 flies bit for bit as in a swarm where nothing rebooted."""
    def fly(reboot: bool, folder) -> tuple:
        swarm = EmulatorSwarm(_configs(folder, 2))
        try:
            swarm.step(40)
            fw = swarm[1].firmware
            assert fw.set_mode(4)[0] and fw.arm(False)[0] and fw.takeoff(6.0)[0]
            for k in range(150):
                if reboot and k == 50:
                    swarm[0].firmware.reboot_requested = True
                swarm.step(20)
            s = swarm[1].harness.vehicle.state
            return (s.x, s.y, s.z, s.psi), swarm[0].boots
        finally:
            swarm.close()

    quiet, rebooted = fly(False, tmp_path / "quiet"), fly(True, tmp_path / "rebooted")
    assert rebooted[0] == quiet[0] and -quiet[0][2] > 5.0
    assert (quiet[1], rebooted[1]) == (1, 2)


def test_the_vehicles_of_xquad_sitl_count_hear_each_other_as_adsb_traffic_even_after_a_reboot(tmp_path):
    """With ADSB_TYPE set (saved, so it survives the reboot) every vehicle's AP_ADSB keeps the others, by the
    ICAO address of their instance, from the swarm's once-a-second broadcast; the rebooted one hears them
    again; with ADSB_TYPE 0 (the third vehicle) nothing is kept."""
    from sitl.world.traffic import icao_of
    swarm = EmulatorSwarm(_configs(tmp_path, 3))
    try:
        for emu in swarm.emulators[:2]:
            emu.firmware.set_param_durably("ADSB_TYPE", 1, lambda error: None)     # (as a PARAM_SET)
        swarm.run(3.0)
        heard = [sorted(v.report.icao_address for v in e.firmware.adsb.vehicles or []) for e in swarm.emulators]
        assert heard == [[icao_of(1), icao_of(2)], [icao_of(0), icao_of(2)], []]
        swarm[0].firmware.reboot_requested = True
        swarm.run(3.5)
        assert swarm[0].boots == 2 and swarm[0].firmware.params["ADSB_TYPE"] == 1
        assert sorted(v.report.icao_address for v in swarm[0].firmware.adsb.vehicles) == [icao_of(1), icao_of(2)]
    finally:
        swarm.close()


def test_a_swarm_writes_each_vehicles_tlog_and_its_truth_log_only_when_asked(tmp_path):
    """``xquad-sitl --count 2``: a .tlog per vehicle in its folder, no ground-truth log (93 kB a simulated second
    each) unless ``--truth-log``; one vehicle keeps writing both."""
    import signal

    def run(folder, *extra: str) -> None:
        proc = subprocess.Popen([sys.executable, "-m", "sitl", "--workdir", str(folder), "--speedup", "max",
                                 "--serve", "none", "--out", "udp:127.0.0.1:9", *extra],
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        try:
            time.sleep(4.0)
        finally:
            proc.send_signal(signal.SIGINT)
            out, _ = proc.communicate(timeout=60)
        assert proc.returncode == 0, out

    run(tmp_path / "swarm", "--count", "2")
    run(tmp_path / "truth", "--count", "2", "--truth-log")
    run(tmp_path / "one")
    for i in (0, 1):
        assert list((tmp_path / "swarm" / str(i)).glob("*.tlog")) and not list((tmp_path / "swarm" / str(i)).glob("*-truth.f64"))
        assert list((tmp_path / "truth" / str(i)).glob("*.tlog")) and list((tmp_path / "truth" / str(i)).glob("*-truth.f64"))
    assert list((tmp_path / "one").glob("*.tlog")) and list((tmp_path / "one").glob("*-truth.f64"))
