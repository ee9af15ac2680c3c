"""End to end over loopback UDP: the `xquad-sitl` program, faster than real time, with
pymavlink's mavutil as the client -- as a user's script would fly it."""

import math
import struct
import subprocess
import sys
import time

import pytest
from emuproc import SPEEDUP, WALL_TIMEOUT, Emu, connect, free_udp_port, wait_for  # noqa: E402,F401
from pymavlink import mavutil

from sitl.app.emulator import EmulatorConfig


def command(m, cmd, *params, expect=mavutil.mavlink.MAV_RESULT_ACCEPTED):
    p = list(params) + [0] * (7 - len(params))
    m.mav.command_long_send(m.target_system, m.target_component, cmd, 0, *p)
    ack = wait_for(m, "COMMAND_ACK", lambda a: a.command == cmd, timeout=10)
    if expect is not None:
        assert ack.result == expect, f"command {cmd}: result {ack.result}, expected {expect}"
    return ack


def goto_local(m, n, e, d):
    m.mav.set_position_target_local_ned_send(0, m.target_system, m.target_component,
                                             mavutil.mavlink.MAV_FRAME_LOCAL_NED, 3576, n, e, d,
                                             0, 0, 0, 0, 0, 0, 0, 0)


def test_arm_takeoff_fly_a_square_land_and_disarm(emu):
    m = connect(emu.port)
    assert m.mode_mapping()["GUIDED"] == 4
    m.set_mode("GUIDED")
    wait_for(m, "HEARTBEAT", lambda h: h.custom_mode == 4)
    m.arducopter_arm()
    m.motors_armed_wait()
    command(m, mavutil.mavlink.MAV_CMD_NAV_TAKEOFF, 0, 0, 0, 0, 0, 0, 5)
    wait_for(m, "LOCAL_POSITION_NED", lambda p: p.z < -4.9)
    for n, e in ((10, 0), (10, 10), (0, 10), (0, 0)):
        goto_local(m, n, e, -5)
        p = wait_for(m, "LOCAL_POSITION_NED",
                     lambda p: math.hypot(p.x - n, p.y - e) < 0.2 and math.hypot(p.vx, p.vy) < 0.2)
        assert p.z == pytest.approx(-5.0, abs=0.2)
    m.set_mode("LAND")
    wait_for(m, "HEARTBEAT", lambda h: not h.base_mode & mavutil.mavlink.MAV_MODE_FLAG_SAFETY_ARMED)
    p = wait_for(m, "LOCAL_POSITION_NED")
    assert p.z == pytest.approx(0.0, abs=0.05) and math.hypot(p.x, p.y) < 0.3
    assert wait_for(m, "EXTENDED_SYS_STATE").landed_state == mavutil.mavlink.MAV_LANDED_STATE_ON_GROUND
    assert m.flightmode == "LAND"


def test_fetch_all_parameters_and_tune_a_gain_in_flight(emu):
    m = connect(emu.port)
    m.param_fetch_all()
    seen = {}
    count = None
    end = time.monotonic() + WALL_TIMEOUT
    while (count is None or len(seen) < count) and time.monotonic() < end:
        pv = m.recv_match(type="PARAM_VALUE", blocking=True, timeout=2.0)
        if pv is None:
            break
        count = pv.param_count
        seen[pv.param_index] = pv.param_id
    assert count and len(seen) == count and sorted(seen) == list(range(count))
    assert "ATC_RAT_RLL_P" in seen.values() and "SYSID_THISMAV" in seen.values()

    m.set_mode("GUIDED")
    m.arducopter_arm()
    m.motors_armed_wait()
    command(m, mavutil.mavlink.MAV_CMD_NAV_TAKEOFF, 0, 0, 0, 0, 0, 0, 5)
    wait_for(m, "LOCAL_POSITION_NED", lambda p: p.z < -4.9)
    m.param_set_send("ATC_RAT_RLL_P", 0.1)
    pv = wait_for(m, "PARAM_VALUE", lambda p: p.param_id == "ATC_RAT_RLL_P")
    assert pv.param_value == struct.unpack("<f", struct.pack("<f", 0.1))[0]
    goto_local(m, 0, 5, -5)                      # still flies with the soft gain
    wait_for(m, "LOCAL_POSITION_NED", lambda p: abs(p.y - 5) < 0.3)


def test_rejections_over_the_wire(emu):
    m = connect(emu.port)
    command(m, 42424, expect=mavutil.mavlink.MAV_RESULT_UNSUPPORTED)
    command(m, mavutil.mavlink.MAV_CMD_NAV_TAKEOFF, 0, 0, 0, 0, 0, 0, 5, expect=mavutil.mavlink.MAV_RESULT_FAILED)
    m.param_set_send("ANGLE_MAX", 99999)                  # as ArduCopter: clamped to INT16, not refused
    pv = wait_for(m, "PARAM_VALUE", lambda p: p.param_id == "ANGLE_MAX")
    assert pv.param_value == 32767
    m.param_set_send("ANGLE_MAX", float("nan"))           # ignored: no reply, the value stays
    m.param_set_send("ANGLE_MAX", 3000)
    pv = wait_for(m, "PARAM_VALUE", lambda p: p.param_id == "ANGLE_MAX")
    assert pv.param_value == 3000
    m.set_mode("GUIDED")
    m.arducopter_arm()
    m.motors_armed_wait()
    command(m, mavutil.mavlink.MAV_CMD_NAV_TAKEOFF, 0, 0, 0, 0, 0, 0, 5)
    wait_for(m, "LOCAL_POSITION_NED", lambda p: p.z < -4.9)
    goto_local(m, float("nan"), 0, -5)
    wait_for(m, "STATUSTEXT", lambda s: s.text.startswith("Setpoint ignored"))
    goto_local(m, 3e6, 0, -5)
    wait_for(m, "STATUSTEXT", lambda s: "km away" in s.text)
    m.mav.command_long_send(m.target_system, m.target_component, mavutil.mavlink.MAV_CMD_COMPONENT_ARM_DISARM,
                            0, 0, 0, 0, 0, 0, 0, 0)
    ack = wait_for(m, "COMMAND_ACK", lambda a: a.command == mavutil.mavlink.MAV_CMD_COMPONENT_ARM_DISARM)
    assert ack.result == mavutil.mavlink.MAV_RESULT_DENIED       # flying: disarm needs force
    p = wait_for(m, "LOCAL_POSITION_NED")
    assert math.hypot(p.x, p.y) < 0.2 and p.z == pytest.approx(-5.0, abs=0.2)
    m.mav.sendbuf = None
    m.write(b"\xfe\x05garbage-that-is-not-mavlink" * 5)          # malformed datagrams do no harm
    wait_for(m, "HEARTBEAT")


def test_reboot_restarts_on_the_ground_with_saved_parameters(emu):
    m = connect(emu.port)
    m.param_set_send("PSC_POSZ_P", 1.25)
    wait_for(m, "PARAM_VALUE", lambda p: p.param_id == "PSC_POSZ_P" and p.param_value == 1.25)
    assert "PSC_POSZ_P 1.25" in (emu.workdir / "eeprom-0.parm").read_text()
    before = wait_for(m, "SYSTEM_TIME").time_boot_ms
    assert before > 0
    command(m, mavutil.mavlink.MAV_CMD_PREFLIGHT_REBOOT_SHUTDOWN, 1)
    after = wait_for(m, "SYSTEM_TIME", lambda s: s.time_boot_ms < before)
    assert after.time_boot_ms < before
    m.param_fetch_one("PSC_POSZ_P")
    pv = wait_for(m, "PARAM_VALUE", lambda p: p.param_id == "PSC_POSZ_P")
    assert pv.param_value == 1.25


def test_saved_parameters_survive_a_restart_and_wipe_forgets_them(tmp_path):
    e = Emu(tmp_path)
    m = connect(e.port)
    m.param_set_send("DISARM_DELAY", 4)
    wait_for(m, "PARAM_VALUE", lambda p: p.param_id == "DISARM_DELAY" and p.param_value == 4)
    m.close()
    assert e.stop()[0] == 0
    for extra, expected in (((), 4), (("--wipe",), 10)):
        e = Emu(tmp_path, *extra, out_port=e.port)
        m = connect(e.port)
        m.param_fetch_one("DISARM_DELAY")
        assert wait_for(m, "PARAM_VALUE", lambda p: p.param_id == "DISARM_DELAY").param_value == expected
        m.close()
        assert e.stop()[0] == 0


def test_clients_may_come_late_go_away_and_come_back(emu):
    time.sleep(1.0)                            # nobody listening: ICMP port unreachable for a while
    assert emu.proc.poll() is None
    for _ in range(2):
        m = connect(emu.port)
        command(m, mavutil.mavlink.MAV_CMD_REQUEST_MESSAGE, mavutil.mavlink.MAVLINK_MSG_ID_AUTOPILOT_VERSION)
        m.close()
        time.sleep(0.5)
        assert emu.proc.poll() is None


def test_udpout_clients_are_answered_on_the_in_endpoint(emu):
    connect(emu.port).close()                  # the emulator is up (its --in port is bound)
    m = mavutil.mavlink_connection(f"udpout:127.0.0.1:{emu.in_port}", source_system=255)
    m.mav.heartbeat_send(mavutil.mavlink.MAV_TYPE_GCS, mavutil.mavlink.MAV_AUTOPILOT_INVALID, 0, 0, 0)
    hb = m.wait_heartbeat(timeout=WALL_TIMEOUT)
    assert hb is not None and hb.get_srcSystem() == 1
    command(m, mavutil.mavlink.MAV_CMD_REQUEST_MESSAGE, mavutil.mavlink.MAVLINK_MSG_ID_HOME_POSITION)
    home = wait_for(m, "HOME_POSITION")
    assert home.latitude == -353632610 and home.longitude == 1491652300


def test_sigterm_stops_cleanly_and_announces_readiness(tmp_path):
    e = Emu(tmp_path / "a" / "new" / "workdir")          # created if missing
    connect(e.port)
    rc, out, err = e.stop()
    assert (tmp_path / "a" / "new" / "workdir").is_dir()
    assert rc == 0 and "Traceback" not in err
    assert "ready to arm" in out and f"udp:127.0.0.1:{e.port}" in out and "stopped after" in out


def test_instance_shifts_ports_and_system_id(tmp_path):
    cfg = EmulatorConfig(instance=2)
    assert cfg.out_endpoints() == [("127.0.0.1", 14570), ("127.0.0.1", 14542)]
    assert cfg.serve_endpoints() == [("127.0.0.1", 5780)] and cfg.system_id() == 3
    ports = [p for n in range(10) for _, p in EmulatorConfig(instance=n).out_endpoints()]
    assert len(set(ports)) == len(ports)                # no two instances send to the same port
    with pytest.raises(ValueError, match="--out"):
        EmulatorConfig(instance=10).out_endpoints()
    assert EmulatorConfig(instance=10, outs=[("127.0.0.1", 20000)]).out_endpoints() == [("127.0.0.1", 20000)]
    e = Emu(tmp_path, "--instance", "4")               # --serve given: 5800 is not needed
    m = connect(e.port)
    assert m.target_system == 5
    assert e.stop()[0] == 0


@pytest.mark.parametrize("args,message", [
    (["--home", "1,2,3"], "LAT,LON,ALT,HDG"),
    (["--out", "udp:localhost"], "udp:HOST:PORT"),
    (["--airframe", "no_such_frame"], "no_such_frame"),
    (["--speedup", "-3"], "positive"),
    (["--params", "/nonexistent/file.parm"], "/nonexistent/file.parm"),
    (["--instance", "12"], "give --out"),
    (["--workdir", "/proc/no/such/place"], "--workdir /proc/no/such/place: cannot create it"),
])
def test_bad_arguments_exit_with_a_clear_error(args, message, tmp_path):
    r = subprocess.run([sys.executable, "-m", "sitl", "--workdir", str(tmp_path), *args], capture_output=True,
                       text=True, timeout=60)
    assert r.returncode == 2 and message in r.stderr and "Traceback" not in r.stderr


def test_help_documents_every_option():
    r = subprocess.run([sys.executable, "-m", "sitl", "--help"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0
    for opt in ("--speedup", "--home", "--airframe", "--params", "--sysid", "--instance", "--out", "--in",
                "--workdir", "--wipe"):
        assert opt in r.stdout


def test_tcp_server_serves_several_clients_and_udp_at_once(emu):
    udp = connect(emu.port)
    tcp = [mavutil.mavlink_connection(f"tcp:127.0.0.1:{emu.tcp_port}", source_system=250 + i) for i in range(2)]
    for m in tcp:
        assert m.wait_heartbeat(timeout=WALL_TIMEOUT) is not None
    command(tcp[0], mavutil.mavlink.MAV_CMD_DO_SET_MODE, 1, 4)
    tcp[1].arducopter_arm()
    wait_for(tcp[1], "COMMAND_ACK", lambda a: a.command == mavutil.mavlink.MAV_CMD_COMPONENT_ARM_DISARM)
    wait_for(udp, "HEARTBEAT", lambda h: h.base_mode & mavutil.mavlink.MAV_MODE_FLAG_SAFETY_ARMED)
    for m in tcp:
        wait_for(m, "ATTITUDE")
    tcp[0].close()                                 # one client leaves; the others carry on
    wait_for(tcp[1], "SYS_STATUS")
    wait_for(udp, "SYS_STATUS")
    assert emu.proc.poll() is None


def test_flight_logs_tlog_for_mavlogdump_and_truth_log(tmp_path):
    import numpy as np
    e = Emu(tmp_path, speedup="max")          # (unpaced: the flight core's runs pack many periods' telemetry)
    m = connect(e.port)
    m.set_mode("GUIDED")
    m.arducopter_arm()
    m.motors_armed_wait()
    command(m, mavutil.mavlink.MAV_CMD_NAV_TAKEOFF, 0, 0, 0, 0, 0, 0, 5)
    wait_for(m, "LOCAL_POSITION_NED", lambda p: p.z < -4.9)
    m.close()
    rc, out, err = e.stop()
    assert rc == 0
    tlogs = list(tmp_path.glob("*.tlog"))
    truths = list(tmp_path.glob("*-truth.f64"))
    assert len(tlogs) == 1 and len(truths) == 1 and "logging to" in out
    dump = subprocess.run([sys.executable, "-m", "pymavlink.tools.mavlogdump", "--types",
                           "HEARTBEAT,COMMAND_LONG,COMMAND_ACK", str(tlogs[0])],
                          capture_output=True, text=True, timeout=120)
    assert dump.returncode == 0, dump.stderr
    assert "COMMAND_ACK" in dump.stdout and "COMMAND_LONG" in dump.stdout and "HEARTBEAT" in dump.stdout
    # one link's output, not one copy per endpoint: the vehicle's sequence numbers run without a gap
    log = mavutil.mavlink_connection(str(tlogs[0]))
    seqs, beats, offsets = [], [], []
    while (msg := log.recv_match()) is not None:
        if msg.get_srcSystem() == 1 and msg.get_type() != "BAD_DATA":
            seqs.append(msg.get_seq())
            if msg.get_type() == "HEARTBEAT":
                beats.append(msg._timestamp)
            if msg.get_type() == "ATTITUDE":          # (packed in the flight core's runs, many periods at a time)
                offsets.append(msg._timestamp * 1e3 - msg.time_boot_ms)
    assert len(seqs) > 100 and all((b - a) % 256 == 1 for a, b in zip(seqs, seqs[1:]))
    assert len(set(beats)) == len(beats) > 2                              # no heartbeat logged twice
    # each record stamped with the loop period it describes: its time less its time_boot_ms is the boot's
    assert len(offsets) > 10 and max(offsets) - min(offsets) < 1.5
    from sitl.link.logs import read_truth
    data = read_truth(truths[0])
    assert data["z_m"].min() < -4.7 and data["time_s"][-1] > 2.0      # (the truth: the estimate reached -4.9 m)
    assert np.all(np.diff(data["time_s"]) > 0) and data["armed"].any() and "GUIDED" in set(data["mode"])
    # the format: a header line, then float64 rows, as the README tells a reader without this package
    raw = truths[0].read_bytes()
    header = raw[:raw.index(b"\n") + 1]
    assert header.startswith(b"xquad-truth 1 ")
    rows = np.frombuffer(raw[len(header):len(header) + (len(raw) - len(header)) // 232 * 232], "<f8")
    assert (rows.reshape(-1, 29)[:, 3] == data["z_m"]).all()
