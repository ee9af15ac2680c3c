"""The wake table: the firmware's Python runs only in the loop periods its subsystems name, whatever the
ground station asks -- streams of any rate, setpoint streams, RC overrides, a signed link (counted, not
timed) -- and a flight woken every period gives the same state, messages and telemetry bytes as one woken
by the table (the differential test)."""

import math
import random

import pytest
from pymavlink.dialects.v20 import ardupilotmega as mavlink

from autopilot import core
from autopilot.core.layout import CHECKS_LEN, CK_KEEP, LOG_N
from autopilot.geo import ned_to_global
from autopilot.hal import Link, MemoryLogStore
from autopilot.mavlink.signing import timestamp_of
from autopilot.mission import MISSION, MissionItem
from sitl.app.harness import MAX_CHUNK, Harness
from sitl.core import jit

ROUNDS_PER_S = 15          # the goal: full rounds of the firmware's tasks per simulated second, any workload
UNIX_US = 1_766_000_000_000_000       # the real-time clock at boot of a signed flight


class Ground:
    """A socket-free ground station on its own link: it packs messages as pymavlink does."""

    def __init__(self, h: Harness, sysid: int = 255, key: bytes | None = None):
        self.link = Link("ground")
        self.channel = h.firmware.gcs.add_link(self.link)
        self.out: list[bytes] = []
        self.mav = mavlink.MAVLink(self, srcSystem=sysid, srcComponent=190)
        if key is not None:
            self.mav.signing.secret_key = key
            self.mav.signing.sign_outgoing = True
            self.mav.signing.link_id = 3
            self.mav.signing.timestamp = timestamp_of(UNIX_US)     # (the vehicle's clock: a fresh stream's is near it)

    def write(self, data: bytes) -> None:
        self.out.append(bytes(data))

    def send(self, msg) -> None:
        self.mav.send(msg)
        for data in self.out:
            self.link.deliver(data)
        self.out.clear()

    def interval(self, name: str, us: int) -> None:
        self.send(mavlink.MAVLink_command_long_message(1, 1, mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, 0,
                                                       getattr(mavlink, f"MAVLINK_MSG_ID_{name}"), us, 0, 0, 0, 0, 0))


def _flying(key: bytes | None = None, seed: int = 0, streams=()) -> tuple[Harness, Ground]:
    """A vehicle hovering at 10 m in GUIDED, a ground station on its own link with ``streams`` asked for."""
    jit.start_compiling(wait=True)
    h = Harness(seed=seed, signing_key=key, unix_epoch_us=UNIX_US if key else 0)
    ground = Ground(h, key=key)
    fw = h.firmware
    h.run_for(2.0)
    assert fw.set_mode(4)[0] and fw.arm()[0] and fw.takeoff(10.0)[0]
    h.run_for(8.0)
    for name, us in streams:
        ground.interval(name, us)
    h.run_for(0.5)
    return h, ground


def _fly(h: Harness, ground: Ground, seconds: float, every_ms: int = 0, message=None) -> float:
    """``seconds`` of simulated time, advanced as the emulator does (runs up to the next wake, input taken
    between them), ``message(t_ms)`` sent every ``every_ms`` of simulated time; the full rounds of the
    firmware's tasks per simulated second."""
    fw = h.firmware
    start_rounds, start_us = fw.rounds, h.time_us
    end = h.time_us + int(seconds * 1e6)
    next_ms = h.time_us // 1000
    resume = False
    while h.time_us < end:
        now_ms = h.time_us // 1000
        if message is not None and now_ms >= next_ms:
            ground.send(message(now_ms))
            next_ms += every_ms
        limit = MAX_CHUNK if message is None else max(1, (next_ms * 1000 - h.time_us) // h.period_us)
        h.advance(min(limit, MAX_CHUNK, (end - h.time_us + h.period_us - 1) // h.period_us), resume=resume)
        resume = True
        ground.link.drain()
    return (fw.rounds - start_rounds) / ((h.time_us - start_us) * 1e-6)


HIGH_RATE = (("ATTITUDE", 2500), ("HIGHRES_IMU", 5000), ("ATTITUDE_QUATERNION", 2500), ("LOCAL_POSITION_NED", 2500),
             ("GLOBAL_POSITION_INT", 2500), ("RAW_IMU", 2500), ("SCALED_IMU", 5000), ("VFR_HUD", 5000),
             ("SERVO_OUTPUT_RAW", 2500), ("RC_CHANNELS", 5000), ("NAV_CONTROLLER_OUTPUT", 10000),
             ("POSITION_TARGET_LOCAL_NED", 5000), ("SYSTEM_TIME", 20000))


def test_state_only_streams_up_to_400_hz_cost_no_round():
    h, ground = _flying(streams=HIGH_RATE)
    got: list = []
    parser = mavlink.MAVLink(None)
    fw = h.firmware
    fw.goto((30.0, 10.0, -12.0))
    start = fw.rounds
    rounds = _fly(h, ground, 5.0)
    assert rounds <= ROUNDS_PER_S, f"{rounds:.1f} rounds/s ({fw.rounds - start})"
    # and the streams came at their rates (read a second of them)
    h.run_for(1.0)
    for data in ground.link.drain():
        got += parser.parse_buffer(data) or []
    counts = {}
    for m in got:
        counts[m.get_type()] = counts.get(m.get_type(), 0) + 1
    assert counts.get("ATTITUDE", 0) >= 390 and counts.get("HIGHRES_IMU", 0) >= 195, counts


def test_a_50_hz_position_target_stream_costs_no_round():
    h, ground = _flying(streams=(("ATTITUDE", 20000), ("LOCAL_POSITION_NED", 20000)))

    def target(t_ms: int):
        import math
        angle = t_ms * 1e-3 * 5.0 / 30.0
        return mavlink.MAVLink_set_position_target_local_ned_message(
            0, 1, 1, mavlink.MAV_FRAME_LOCAL_NED, 0b110111111000, 30 * math.cos(angle) - 30, 30 * math.sin(angle),
            -10.0, 0, 0, 0, 0, 0, 0, 0, 0)
    rounds = _fly(h, ground, 6.0, 20, target)
    assert rounds <= ROUNDS_PER_S, f"{rounds:.1f} rounds/s"
    s = h.vehicle.state
    assert abs(s.z + 10.0) < 1.0 and (s.x, s.y) != (0.0, 0.0)       # (it flew after the targets)


@pytest.mark.parametrize("kind", ["position_velocity", "velocity", "attitude"])
def test_a_50_hz_stream_of_moving_velocity_or_attitude_targets_costs_no_round(kind):
    """An offboard controller's other setpoints: a position moving on a circle with its velocity, a velocity,
    an attitude with a climb rate (SET_ATTITUDE_TARGET) -- GUIDED moves them, or holds them, in the core."""
    import math
    h, ground = _flying(streams=(("ATTITUDE", 20000), ("LOCAL_POSITION_NED", 20000)))
    w = 5.0 / 30.0

    def target(t_ms: int):
        a = (t_ms * 1e-3 - 10.5) * w
        if kind == "attitude":
            return mavlink.MAVLink_set_attitude_target_message(
                0, 1, 1, 0b00000111, [math.cos(0.05), math.sin(0.05), 0.0, 0.0], 0, 0, 0, 0.5)
        if kind == "velocity":
            return mavlink.MAVLink_set_position_target_local_ned_message(
                0, 1, 1, mavlink.MAV_FRAME_LOCAL_NED, 0b110111000111, 0, 0, 0, -5 * math.sin(a), 5 * math.cos(a), 0,
                0, 0, 0, 0, 0)
        return mavlink.MAVLink_set_position_target_local_ned_message(
            0, 1, 1, mavlink.MAV_FRAME_LOCAL_NED, 0b110111000000, 30 * math.cos(a) - 30, 30 * math.sin(a), -10.0,
            -5 * math.sin(a), 5 * math.cos(a), 0, 0, 0, 0, 0, 0)
    rounds = _fly(h, ground, 6.0, 20, target)
    assert rounds <= ROUNDS_PER_S, f"{rounds:.1f} rounds/s"
    fw = h.firmware
    assert fw.mode.number == 4 and fw.guided.sub.name == {"attitude": "ANGLE", "velocity": "VEL"}.get(kind, "POSVEL")
    s = h.vehicle.state
    if kind == "attitude":
        assert abs(math.degrees(s.phi) - 5.73) < 1.0          # (the commanded 5.7 degrees of roll)
    else:
        assert math.hypot(s.vx, s.vy) > 4.0                   # (flying the circle at 5 m/s)


def test_rc_overrides_at_50_hz_cost_no_round():
    h, ground = _flying()
    rounds = _fly(h, ground, 5.0, 20, lambda t: mavlink.MAVLink_rc_channels_override_message(
        1, 1, 1500, 1500, 1500, 1500, 0, 0, 0, 0))
    assert rounds <= ROUNDS_PER_S, f"{rounds:.1f} rounds/s"
    assert h.firmware.rc.override_pwm[0] == 1500


def test_a_signed_link_costs_no_round():
    key = bytes(range(32))
    h, ground = _flying(key=key, streams=(("ATTITUDE", 2500), ("LOCAL_POSITION_NED", 20000)))
    assert h.firmware.gcs.signing.active
    rounds = _fly(h, ground, 5.0, 20, lambda t: mavlink.MAVLink_heartbeat_message(6, 8, 0, 0, 0, 3))
    assert rounds <= ROUNDS_PER_S, f"{rounds:.1f} rounds/s"
    parser = mavlink.MAVLink(None)
    parser.signing.secret_key = key
    h.run_for(0.5)
    frames = ground.link.drain()
    msgs = [m for data in frames for m in parser.parse_buffer(data) or []]
    assert sum(m.get_type() == "ATTITUDE" for m in msgs) >= 195        # every one signed and checked
    assert all(m._signed for m in msgs)


# --- the differential test: woken every period, or by the table ---------------------------------------------

def _workload(seed: int):
    """A random sequence of (time [ms], message) a ground station sends: stream requests, setpoints, RC
    overrides, parameter sets, headings (CONDITION_YAW), mode changes (the mission's AUTO and RTL among them)."""
    rnd = random.Random(seed)
    # the channels that show every input at once, and overrides that lapse (RC_OVERRIDE_TIME 3 s) mid-run
    out = [(9_000, mavlink.MAVLink_command_long_message(1, 1, mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, 0,
                                                        mavlink.MAVLINK_MSG_ID_RC_CHANNELS, 2500, 0, 0, 0, 0, 0)),
           (9_001, mavlink.MAVLink_command_long_message(1, 1, mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, 0,
                                                        mavlink.MAVLINK_MSG_ID_SERVO_OUTPUT_RAW, 2500, 0, 0, 0, 0, 0)),
           (9_500, mavlink.MAVLink_rc_channels_override_message(1, 1, 1500, 1500, 1500, 1500, 1700, 0, 0, 0))]
    t = 10_000
    names = [n for n, _ in HIGH_RATE if n not in ("RC_CHANNELS", "SERVO_OUTPUT_RAW")] + [
        "SYS_STATUS", "GPS_RAW_INT", "AHRS2", "EKF_STATUS_REPORT", "AUTOPILOT_VERSION"]   # (RC_CHANNELS shows every input: kept)
    while t < 24_000:
        t += rnd.choice((1, 3, 7, 20, 55, 130, 400))
        kind = rnd.random()
        if kind < 0.2:
            name = rnd.choice(names)
            python_built = name == "AUTOPILOT_VERSION"      # (its rounds would hide the others')
            msg = mavlink.MAVLink_command_long_message(1, 1, mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, 0,
                                                       getattr(mavlink, f"MAVLINK_MSG_ID_{name}"),
                                                       rnd.choice((100000, 333333, -1) if python_built else
                                                                  (2500, 5000, 20000, 100000, 333333, -1)),
                                                       0, 0, 0, 0, 0)
        elif kind < 0.55:
            msg = mavlink.MAVLink_set_position_target_local_ned_message(
                0, 1, 1, mavlink.MAV_FRAME_LOCAL_NED, 0b110111111000, rnd.uniform(-20, 20), rnd.uniform(-20, 20),
                rnd.uniform(-15, -5), 0, 0, 0, 0, 0, 0, 0, 0)
        elif kind < 0.62:
            msg = mavlink.MAVLink_set_position_target_local_ned_message(
                0, 1, 1, mavlink.MAV_FRAME_LOCAL_NED, 0b110111000111, 0, 0, 0, rnd.uniform(-2, 2),
                rnd.uniform(-2, 2), rnd.uniform(-0.5, 0.5), 0, 0, 0, 0, 0)
        elif kind < 0.67:                         # a position moving at a velocity
            msg = mavlink.MAVLink_set_position_target_local_ned_message(
                0, 1, 1, mavlink.MAV_FRAME_LOCAL_NED, 0b110111000000, rnd.uniform(-20, 20), rnd.uniform(-20, 20),
                rnd.uniform(-15, -5), rnd.uniform(-2, 2), rnd.uniform(-2, 2), 0, 0, 0, 0, 0, 0)
        elif kind < 0.7:                          # an attitude (now and then with body rates)
            roll = rnd.uniform(-0.1, 0.1)
            msg = mavlink.MAVLink_set_attitude_target_message(
                0, 1, 1, rnd.choice((0b00000111, 0b00000000)), [math.cos(roll / 2), math.sin(roll / 2), 0.0, 0.0],
                0.0, 0.0, rnd.uniform(-0.2, 0.2), 0.5)
        elif kind < 0.85 and t < 18_000:          # (the last one lapses 3 s later, mid-run)
            msg = mavlink.MAVLink_rc_channels_override_message(1, 1, *[rnd.choice((1500, 1600, 65535))
                                                                     for _ in range(8)])
        elif kind < 0.93 and kind >= 0.85:
            msg = mavlink.MAVLink_param_set_message(1, 1, rnd.choice((b"WPNAV_SPEED", b"PSC_POSXY_P")),
                                                    rnd.choice((400.0, 800.0, 1.0, 1.5)), mavlink.MAV_PARAM_TYPE_REAL32)
        elif kind < 0.96:
            msg = mavlink.MAVLink_command_long_message(1, 1, mavlink.MAV_CMD_CONDITION_YAW, 0,
                                                       rnd.uniform(0, 360), rnd.choice((0, 20, 90)),
                                                       rnd.choice((-1, 1)), rnd.choice((0, 1)), 0, 0, 0)
        else:                                     # GUIDED, LOITER, POSHOLD; the mission (AUTO); RTL
            msg = mavlink.MAVLink_command_long_message(1, 1, mavlink.MAV_CMD_DO_SET_MODE, 0, 1,
                                                       rnd.choice((4, 5, 16, 4, 3, 3, 6)), 0, 0, 0, 0, 0)
        out.append((t, msg))
    return out


def _mission(fw, rnd: random.Random) -> list:
    """A mission for AUTO: waypoints (one held, one with a heading), a loiter turn, a region of interest, a
    return to launch."""
    def item(seq, command, n=0.0, e=0.0, alt=0.0, p1=0.0, p4=0.0):
        loc = ned_to_global(fw.origin, n, e, 0.0)
        x, y = (int(round(loc.lat_deg * 1e7)), int(round(loc.lon_deg * 1e7))) if (n or e) else (0, 0)
        return MissionItem(seq, mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT, command, 0, 1, p1, 0.0, 0.0, p4, x, y, alt)
    c = mavlink
    return [item(0, c.MAV_CMD_NAV_WAYPOINT),
            item(1, c.MAV_CMD_NAV_WAYPOINT, rnd.uniform(-30, 30), rnd.uniform(-30, 30), 12.0, p1=1.5),
            item(2, c.MAV_CMD_DO_SET_ROI_LOCATION, 5.0, 5.0, 0.0),
            item(3, c.MAV_CMD_NAV_WAYPOINT, rnd.uniform(-30, 30), rnd.uniform(-30, 30), 15.0, p4=rnd.uniform(-90, 90)),
            item(4, c.MAV_CMD_NAV_LOITER_TURNS, rnd.uniform(-20, 20), rnd.uniform(-20, 20), 10.0, p1=1.0),
            item(5, c.MAV_CMD_NAV_RETURN_TO_LAUNCH)]


#: the configuration the wake table's plan writes (what the core watches, flies for the mode), and the core's copy
#: of the mode's path (``f[PATH0]``, written when the core is to fly it): planned at every period or at the
#: wakes, they may differ after the flight; the flight may not
PLAN_FIELDS = {core.G_LAND_WATCH, core.G_SRTL_WATCH, core.G_SRTL_ACCURACY, *range(core.G_SRTL_LAST, core.G_SRTL_LAST + 3),
               core.G_PATH, core.G_DESCENT_HOME_D, core.G_DESCENT_LOW_ALT, core.G_DESCENT_HIGH, core.G_DESCENT_SLOW,
               core.G_YAW_PROGRAM, core.G_YAW_GOAL, core.G_YAW_SLEW, core.G_ROI, core.G_ROI + 1}


#: parameters a flight sets: the 10 Hz log records disarmed too, and a battery failsafe part-way (the checks and
#: the log's turns run in the flight core between the firmware's rounds: their news hands a turn back)
FAILSAFES = {"LOG_DISARMED": 1, "BATT_CAPACITY": 3300, "BATT_LOW_MAH": 3300 - 12, "BATT_FS_LOW_ACT": 2,
             "BATT_CRT_VOLT": 12.3, "BATT_LOW_TIMER": 2}


def _differential_flight(every_period: bool, seed: int, key: bytes | None, plan: list | None = None,
                         params: dict | None = None) -> tuple:
    jit.start_compiling(wait=True)
    store = MemoryLogStore()
    h = Harness(seed=seed, signing_key=key, unix_epoch_us=UNIX_US, log_store=store)
    fw = h.firmware
    fw.params.update(params or {})
    ground = Ground(h, key=key)
    sent = b""
    plan = _workload(seed) if plan is None else plan
    i = 0
    h.run_for(2.0)
    assert fw.set_mode(4)[0] and fw.arm()[0] and fw.takeoff(10.0)[0]
    fw.missions.replace(MISSION, _mission(fw, random.Random(seed)))
    resume = False
    end_us = 25_000_000
    while h.time_us < end_us:
        while i < len(plan) and plan[i][0] * 1000 <= h.time_us:
            ground.send(plan[i][1])
            i += 1
        upto = plan[i][0] * 1000 if i < len(plan) else end_us
        periods = max(1, min(MAX_CHUNK, (upto - h.time_us + h.period_us - 1) // h.period_us))
        if every_period:
            h.advance(1)                           # (a round every period: the firmware wakes in each)
        else:
            h.advance(periods, resume=resume)
            resume = True
        sent += b"".join(ground.link.drain())
    s = h.vehicle
    g = [float(v) for i, v in enumerate(fw.fast.g) if i not in PLAN_FIELDS]
    f = [float(v) for i, v in enumerate(fw.fast.f) if not core.PATH0 <= i < core.PATH0 + core.PATH_LEN
         and not CK_KEEP <= i < CK_KEEP + CHECKS_LEN and i != LOG_N]   # (scratch; rows not yet formatted)
    fw.shutdown()                              # (the log's last records to the store)
    logs = [(store.read(n, 0, size), t) for n, (size, t) in enumerate(store.logs(), start=1)]
    return (tuple(s.values()), tuple(f), tuple(g),
            [(t, sev, text) for t, sev, text in fw.events], sent, fw.mode.number, logs)


def _stale_targets() -> list:
    """Moving, velocity and attitude targets that stop coming: GUIDED brakes after GUID_TIMEOUT (3 s), then
    holds -- the wake at the timeout is the mode's."""
    c = mavlink
    out = [(9_000, c.MAVLink_command_long_message(1, 1, c.MAV_CMD_SET_MESSAGE_INTERVAL, 0,
                                                  c.MAVLINK_MSG_ID_LOCAL_POSITION_NED, 20_000, 0, 0, 0, 0, 0))]
    for k in range(100):                                 # a moving position for 2 s, then nothing
        t = 10_000 + 20 * k
        out.append((t, c.MAVLink_set_position_target_local_ned_message(
            0, 1, 1, c.MAV_FRAME_LOCAL_NED, 0b110111000000, 0.002 * (t - 10_000), 1.0, -10.0, 2.0, 0, 0, 0, 0, 0, 0, 0)))
    for k in range(50):                                  # a velocity for 1 s (one with an acceleration)
        out.append((15_500 + 20 * k, c.MAVLink_set_position_target_local_ned_message(
            0, 1, 1, c.MAV_FRAME_LOCAL_NED, 0b110000000111 if k == 49 else 0b110111000111, 0, 0, 0, -1.0, 0.5, 0,
            0.5 if k == 49 else 0, 0, 0, 0, 0)))
    for k in range(50):                                  # an attitude turning at a body rate for 1 s
        out.append((19_600 + 20 * k, c.MAVLink_set_attitude_target_message(
            0, 1, 1, 0b00000011, [1.0, 0.0, 0.0, 0.0], 0, 0, 0.3, 0.5)))
    return out


def _late_overrides() -> list:
    """RC overrides after a quiet stretch, between the flight core's runs: the log's turns the core recorded
    before them read the channels as they were (RCIN)."""
    c = mavlink
    return [(9_370, c.MAVLink_rc_channels_override_message(1, 1, 1500, 1500, 1500, 1500, 1700, 0, 0, 0)),
            (12_000, c.MAVLink_rc_channels_override_message(1, 1, 1500, 1500, 1400, 1500, 1700, 0, 0, 0))]


@pytest.mark.parametrize("seed,key,plan", [(1, None, None), (2, None, "failsafes"), (3, bytes(range(32)), None),
                                           (4, None, "stale"), (5, None, "overrides")])
def test_woken_every_period_or_by_the_table_the_same_flight_to_the_bit(seed, key, plan):
    targets = {"stale": _stale_targets, "overrides": _late_overrides}.get(plan, lambda: None)()
    params = FAILSAFES if plan == "failsafes" else None
    every = _differential_flight(True, seed, key, targets, params)
    table = _differential_flight(False, seed, key, targets, params)
    names = ("state", "flight-core state", "configuration", "STATUSTEXTs", "telemetry bytes", "mode", "onboard logs")
    for name, a, b in zip(names, every, table):
        if a != b and name == "telemetry bytes":
            at = next(i for i in range(min(len(a), len(b))) if a[i] != b[i]) if a[:len(b)] != b[:len(a)] else \
                min(len(a), len(b))
            pytest.fail(f"telemetry bytes differ from byte {at} of {len(a)}/{len(b)}")
        assert a == b, name
    assert len(every[4]) > (50_000 if plan != "overrides" else 5_000) and len(every[3]) >= 4   # (said and sent plenty)
    assert every[6] and len(every[6][-1][0]) > 50_000         # (and logged)
    if plan == "failsafes":
        assert any(text.startswith("Battery 1 is low") for _, _, text in every[3])


def _disarmed_sys_status(every_period: bool) -> list[tuple[int, int]]:
    """A vehicle on the ground in GUIDED, disarmed, SYS_STATUS at 20 Hz, its barometer switched off a second
    into the capture (unhealthy half a second later, inside a run of the flight core: AP_Baro's timeout), on
    again later: each SYS_STATUS's (time, PREARM bit)."""
    jit.start_compiling(wait=True)
    h = Harness(seed=11)
    fw = h.firmware
    ground = Ground(h)
    h.run_for(2.0)
    assert fw.set_mode(4)[0]
    ground.interval("SYS_STATUS", 50_000)
    while fw.prearm_failure() is not None:
        h.run_for(0.5)
    decoder = mavlink.MAVLink(None)
    out = []
    start, resume = h.time_us, False
    ground.link.drain()
    switches = {1_000_000: 0, 3_000_000: 1}
    while h.time_us < start + 5_000_000:
        for at, on in list(switches.items()):
            if h.time_us - start >= at:
                fw.params.update({"SIM_BARO_DISABLE": 1 - on})
                del switches[at]
        if every_period:
            h.advance(1)
        else:
            upto = min([start + at for at in switches] + [start + 5_000_000])
            h.advance(max(1, min(MAX_CHUNK, (upto - h.time_us) // h.period_us)), resume=resume)
            resume = True
        for data in ground.link.drain():
            for msg in decoder.parse_buffer(data) or []:
                if msg.get_type() == "SYS_STATUS":
                    out.append((fw.time_us, msg.onboard_control_sensors_health & mavlink.MAV_SYS_STATUS_PREARM_CHECK))
    return out


def test_disarmed_each_sys_status_carries_the_prearm_checks_answer_at_its_period():
    """Disarmed, SYS_STATUS's PREARM bit is the pre-arm checks' answer at the message's period, though the
    flight core packs it and the checks read what the core moves (here the barometer's health, lost half a
    second after its readings stop): woken every period or by the table, the same bits at the same messages (the firmware wakes at
    each SYS_STATUS to refresh what the core packs it from: GCS._prearm_due_us)."""
    every = _disarmed_sys_status(True)
    table = _disarmed_sys_status(False)
    bits = [bit for _, bit in every]
    assert len(every) > 90 and bits[0] and bits[-1] and not all(bits)    # (passed, failed, passed again)
    assert [bit for _, bit in table] == bits
