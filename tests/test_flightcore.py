"""sitl/core/flightcore.py + autopilot/core.py: the flight core flies the same flight, bit for bit, as the objects
stepped one loop period at a time -- plain Python or compiled."""

import math

import numpy as np
import pytest
from pymavlink.dialects.v20 import ardupilotmega as mavlink

from autopilot.hal import Link
from sitl.app.harness import Harness
from sitl.core import flightcore, jit


def _script(h, go):
    """Take off in GUIDED, fly a square with a heading change, fly ACRO a moment, LAND."""
    fw = h.firmware
    while not fw.ekf_ready:
        h.step()
    assert fw.set_mode(4)[0] and fw.arm()[0] and fw.takeoff(5.0)[0]
    go(6.0)
    fw.goto((4.0, 0.0, -6.0), math.radians(90.0))
    go(5.0)
    fw.goto((4.0, 3.0, -6.0), None)
    go(4.0)
    assert fw.set_mode(9)[0]          # LAND
    go(18.0)


def _go(h, advance: bool, sizes: list, chunk: int = 64):
    """``go(seconds)``: lockstep for that long, in advance() runs of up to ``chunk`` loop periods (their
    sizes appended to ``sizes``) or one step() at a time."""
    def go(seconds):
        end = h.time_us + int(round(seconds * 1e6))
        while h.time_us < end:
            if advance:
                sizes.append(h.advance(min(chunk, (end - h.time_us) // h.period_us)))
            else:
                h.step()
    return go


def _fly(advance: bool, compiled: bool, monkeypatch, wind=False):
    jit.start_compiling(wait=True)      # (not while flightcore.compiled is patched)
    if not compiled:
        monkeypatch.setattr(flightcore, "compiled", {})
    h = Harness()
    if wind:
        h.params.update({"SIM_WIND_SPD": 3.0, "SIM_WIND_DIR": 200.0, "SIM_WIND_TURB": 1.0})
    chunks = []

    go = _go(h, advance, chunks, 4)

    _script(h, go)
    monkeypatch.undo()
    return h, chunks


def _same(a: Harness, b: Harness) -> None:
    assert a.time_us == b.time_us
    assert tuple(a.vehicle.state) == tuple(b.vehicle.state)
    assert a.vehicle.rotor_speed == b.vehicle.rotor_speed
    assert a.firmware.cascade.out == b.firmware.cascade.out
    assert a.firmware.est.x == b.firmware.est.x and a.firmware.est.yaw == b.firmware.est.yaw
    assert a.firmware.mode.name == b.firmware.mode.name and a.firmware.land_complete == b.firmware.land_complete


def test_the_plain_flight_core_flies_the_objects_flight_bit_for_bit(monkeypatch):
    objects, _ = _fly(False, False, monkeypatch)
    core, chunks = _fly(True, False, monkeypatch)
    _same(objects, core)
    assert objects.firmware.land_complete and max(chunks) == 4 and sum(chunks) / len(chunks) > 3.0


def test_the_compiled_flight_core_flies_the_same_flight(monkeypatch):
    jit.start_compiling(wait=True)
    assert flightcore.compiled, "numba is a dependency: the flight core must compile"
    plain, _ = _fly(True, False, monkeypatch)
    fast, chunks = _fly(True, True, monkeypatch)
    assert fast.firmware.fast.compiled and max(chunks) == 4
    _same(plain, fast)
    assert abs(fast.vehicle.state.x - plain.vehicle.state.x) <= 1e-9


def test_gusts_are_drawn_in_the_same_order(monkeypatch):
    objects, _ = _fly(False, False, monkeypatch, wind=True)
    core, _ = _fly(True, True, monkeypatch, wind=True)
    _same(objects, core)
    assert objects.vehicle.wind_ned == core.vehicle.wind_ned != (0.0, 0.0, 0.0)


def heartbeat_bytes() -> bytes:
    enc = mavlink.MAVLink(None, srcSystem=255, srcComponent=190)
    return enc.heartbeat_encode(mavlink.MAV_TYPE_GCS, mavlink.MAV_AUTOPILOT_INVALID, 0, 0, 0).pack(enc)


def _hovering():
    h = Harness()
    h.start_hover((0.0, 0.0, -5.0))
    h.firmware.set_mode(4)
    h.run_for(1.0)
    return h


def test_a_message_waiting_for_the_firmware_ends_the_quiet_periods():
    h = _hovering()
    assert h.advance(4) > 1                         # nothing to do but fly: the core runs on
    link = Link("test")
    h.firmware.gcs.add_link(link)
    for _ in range(10):
        h.advance(4)
    link.deliver(heartbeat_bytes())
    assert h.advance(4) == 1 or link.pending() == 0     # the message is read in the first period
    assert link.pending() == 0


def test_an_rc_frame_is_never_skipped():
    h = _hovering()
    frames = []
    receiver = h.sensors.receiver
    read = receiver.read

    def spy(time_us):
        got = read(time_us)
        if got:
            frames.append(time_us)
        return got
    receiver.read = spy
    for _ in range(200):
        h.advance(4)
    assert len(frames) >= 10 and all(b - a == 20_000 for a, b in zip(frames, frames[1:]))


def test_a_non_finite_state_goes_back_to_the_objects(monkeypatch):
    h = _hovering()
    h.vehicle.state = h.vehicle.state._replace(vx=math.nan)
    assert h.advance(4) == 1                       # the firmware's own handling of bad readings
    assert h.firmware.est.valid and math.isfinite(h.firmware.est.vx)


def test_truth_rows_of_a_chunk_are_the_periods_rows(tmp_path):
    from sitl.link.logs import FlightLog, read_truth

    rows = {}
    for name, advance in (("steps", False), ("core", True)):
        h = _hovering()
        log = FlightLog(tmp_path / name, tlog=False, mode_names={4: "GUIDED"})
        end = h.time_us + 400 * h.period_us
        h.firmware.goto((3.0, 1.0, -6.0), 0.5)
        while h.time_us < end:
            if advance:
                log.truth_written(h.advance(4, log.truth_room(4)))
            else:
                h.step()
                log.truth(h)
        log.close()
        rows[name] = read_truth(log.truth_path)
    a, b = rows["steps"], rows["core"]
    assert len(a["x_m"]) == len(b["x_m"]) == 400
    for name in a:
        assert (a[name] == b[name]).all(), name
    assert set(a["mode"]) == {"GUIDED"} and a["armed"].all() and a["x_m"][-1] > 0.5
    assert (np.diff(a["time_s"]) > 0).all() and a["time_s"][-1] == pytest.approx(h.time_us * 1e-6)


def test_the_firmware_arrays_hand_over_without_changing_a_value():
    jit.start_compiling(wait=True)
    h = _hovering()
    before = (list(h.firmware.fast.f), list(h.firmware.fast.g))
    h.firmware.fast.use_compiled(flightcore.compiled, np.array)
    assert (h.firmware.fast.f.tolist(), h.firmware.fast.g.tolist()) == before
    h.run_for(0.5)
    assert abs(h.vehicle.state.z + 5.0) < 0.05


def test_the_emulator_answers_a_command_in_the_step_that_reads_it(tmp_path):
    """Chunks of quiet periods never delay the ground station: a message is handled (and answered) in the
    first period of the step that finds it, and the quiet periods come after."""
    import socket
    import time

    from pymavlink import mavutil

    from sitl.app.emulator import LOCKSTEP_CHUNK, Emulator, EmulatorConfig
    jit.start_compiling(wait=True)
    gcs = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    gcs.bind(("127.0.0.1", 0))
    emu = Emulator(EmulatorConfig(outs=[("127.0.0.1", gcs.getsockname()[1])], serves=[], speedup=None,
                                  workdir=str(tmp_path)), log=lambda text: None)
    try:
        emu.run(2.0)
        gcs.settimeout(2.0)
        _, vehicle = gcs.recvfrom(4096)
        gcs.setblocking(False)
        periods = [emu.step() for _ in range(100)]
        assert max(periods) == LOCKSTEP_CHUNK and sum(periods) > 1000    # idle on the ground: a step's most
        parser = mavutil.mavlink.MAVLink(None)
        while True:
            try:
                gcs.recv(65536)
            except BlockingIOError:
                break
        enc = mavutil.mavlink.MAVLink(None, srcSystem=255, srcComponent=190)
        ask = enc.command_long_encode(1, 1, mavutil.mavlink.MAV_CMD_REQUEST_MESSAGE, 0,
                                      mavutil.mavlink.MAVLINK_MSG_ID_AUTOPILOT_VERSION, 0, 0, 0, 0, 0, 0)
        gcs.sendto(ask.pack(enc), vehicle)
        time.sleep(0.05)                                        # (loopback delivery)
        emu.step()
        got = []
        while True:
            try:
                got += parser.parse_buffer(gcs.recv(65536)) or []
            except BlockingIOError:
                break
        names = [m.get_type() for m in got]
        assert "COMMAND_ACK" in names and "AUTOPILOT_VERSION" in names       # after that one step
    finally:
        emu.close()
        gcs.close()


def _long_flight(advance: bool):
    """On the ground in STABILIZE and GUIDED, takeoff, hold, a raw target, a goto that arrives, LAND and
    disarm, then the ground again: the periods in which the Python tasks are idle go by in long runs."""
    h = Harness()
    fw = h.firmware
    sizes = []

    go = _go(h, advance, sizes)
    go(2.0)
    assert fw.set_mode(4)[0]
    go(2.0)
    assert fw.arm()[0] and fw.takeoff(5.0)[0]
    go(12.0)
    fw.set_position_target((2.0, 1.0, -6.0), 0.4)
    go(4.0)
    fw.goto((0.0, 0.0, -5.0), 0.0)
    go(10.0)
    assert fw.set_mode(9)[0]
    go(16.0)
    go(2.0)
    return h, sizes


def test_idle_python_tasks_leave_long_runs_to_the_flight_core_bit_for_bit():
    jit.start_compiling(wait=True)
    objects, _ = _long_flight(False)
    core, sizes = _long_flight(True)
    _same(objects, core)
    assert objects.firmware.events[-6:] == core.firmware.events[-6:]
    assert not core.firmware.armed and core.firmware.events[-1][2] == "Disarming motors"
    assert max(sizes) == 64 and sum(s for s in sizes if s >= 20) > 0.3 * sum(sizes)     # (the most _go asks)


def test_the_land_detector_is_never_skipped_into_touchdown():
    """Hovering with the land-detector watch on, a descent to the ground: the quiet run stops where the
    detector starts counting, so touchdown is declared when stepping would declare it."""
    jit.start_compiling(wait=True)
    times = []
    for advance in (False, True):
        h = Harness()
        h.start_hover((0.0, 0.0, -3.0))
        h.step()                                                    # (the first period holds where it is)
        h.firmware.set_position_target((0.0, 0.0, 1.0), 0.0)        # below the ground: it descends onto it
        end = h.time_us + 8_000_000
        while h.time_us < end:
            h.advance(min(64, (end - h.time_us) // h.period_us)) if advance else h.step()
        times.append((h.firmware.land_complete, h.firmware.land_detector.touchdown_us, tuple(h.vehicle.state)))
    assert times[0] == times[1] and times[0][0] and times[0][1] > 0


def _path_flight(advance: bool, compiled: bool, monkeypatch):
    """GUIDED: a takeoff, gotos with and without a heading, then an AUTO mission (takeoff, waypoints, a
    held one, RTL home): the flight core flies the legs' paths at the mode's turns."""
    from autopilot.geo import ned_to_global
    from autopilot.mission import MISSION, MissionItem

    jit.start_compiling(wait=True)
    if not compiled:
        monkeypatch.setattr(flightcore, "compiled", {})
    h = Harness()
    fw = h.firmware
    sizes = []

    go = _go(h, advance, sizes)

    def wp(seq, command, n=0.0, e=0.0, alt=0.0, p1=0.0):
        loc = ned_to_global(fw.origin, n, e, 0.0)
        x, y = (int(round(loc.lat_deg * 1e7)), int(round(loc.lon_deg * 1e7))) if (n or e) else (0, 0)
        return MissionItem(seq, mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT, command, 0, 1, p1, 0.0, 0.0, 0.0,
                           x, y, alt)
    go(2.0)
    assert fw.set_mode(4)[0] and fw.arm()[0] and fw.takeoff(8.0)[0]
    go(10.0)
    fw.goto((25.0, 0.0, -8.0), math.radians(30.0))
    go(12.0)
    fw.goto((25.0, 20.0, -12.0), None)
    go(12.0)
    fw.missions.replace(MISSION, [wp(0, 16), wp(1, 22, alt=10.0), wp(2, 16, 30.0, 0.0, 10.0),
                                  wp(3, 16, 30.0, 25.0, 14.0, p1=2.0), wp(4, 20)])
    assert fw.set_mode(3)[0]
    go(70.0)
    monkeypatch.undo()
    return h, sizes


@pytest.mark.parametrize("compiled", [False, True])
def test_paths_flown_in_the_flight_core_give_the_modes_flight_bit_for_bit(monkeypatch, compiled):
    objects, _ = _path_flight(False, False, monkeypatch)
    core, sizes = _path_flight(True, compiled, monkeypatch)
    _same(objects, core)
    assert objects.firmware.events == core.firmware.events
    assert objects.firmware.targets.pos_ned == core.firmware.targets.pos_ned
    assert objects.firmware.breadcrumbs.points == core.firmware.breadcrumbs.points     # (recorded as it flew)
    assert len(core.firmware.breadcrumbs.points) > 20
    texts = [text for _, _, text in core.firmware.events]
    assert "Reached command #3" in texts and not core.firmware.armed and core.firmware.land_complete
    # the legs went by in runs to the 10 Hz tasks, not one mode turn (4 periods) at a time
    assert sum(s for s in sizes if s > 4) > 0.9 * sum(sizes)
