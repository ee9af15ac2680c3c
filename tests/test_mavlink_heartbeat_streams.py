"""Heartbeat, telemetry streams and intervals, TIMESYNC, AUTOPILOT_VERSION -- without sockets."""

import pytest
from mavclient import Client
from pymavlink.dialects.v20 import ardupilotmega as mavlink

REQUIRED_DEFAULT_STREAMS = ("SYS_STATUS", "SYSTEM_TIME", "ATTITUDE", "ATTITUDE_QUATERNION", "LOCAL_POSITION_NED",
                            "GLOBAL_POSITION_INT", "GPS_RAW_INT", "VFR_HUD", "HOME_POSITION", "EXTENDED_SYS_STATE",
                            "SERVO_OUTPUT_RAW", "BATTERY_STATUS", "EKF_STATUS_REPORT", "POSITION_TARGET_LOCAL_NED",
                            "NAV_CONTROLLER_OUTPUT")


def test_heartbeat_identity_and_rate():
    c = Client(mode=None)
    c.run(10.0)
    hbs = c.of_type("HEARTBEAT")
    assert 10 <= len(hbs) <= 11
    hb = hbs[-1]
    assert (hb.type, hb.autopilot, hb.mavlink_version) == (2, 3, 3)
    assert hb.get_srcSystem() == 1 and hb.get_srcComponent() == 1
    assert hb.base_mode & mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED
    assert not hb.base_mode & mavlink.MAV_MODE_FLAG_SAFETY_ARMED
    assert hb.custom_mode == 0 and hb.system_status == mavlink.MAV_STATE_STANDBY


def test_mavlink2_from_the_very_first_packet():
    c = Client()
    c.step()
    assert c.raw and all(b[0] == 0xFD for b in c.raw)


def test_extra_heartbeat_right_after_arming_and_mode_change():
    c = Client()
    c.run(1.2)
    c.received.clear()
    c.command_long(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    new = c.step(2)
    hbs = [m for m in new if m.get_type() == "HEARTBEAT"]
    assert hbs and hbs[0].base_mode & mavlink.MAV_MODE_FLAG_SAFETY_ARMED
    assert hbs[0].system_status == mavlink.MAV_STATE_ACTIVE
    c.command_long(mavlink.MAV_CMD_DO_SET_MODE, 1, 9)
    hbs = [m for m in c.step(2) if m.get_type() == "HEARTBEAT"]
    assert hbs and hbs[0].custom_mode == 9


def test_default_streams_arrive_without_any_request():
    c = Client()
    c.run(3.0)
    seen = {m.get_type() for m in c.received}
    missing = [t for t in REQUIRED_DEFAULT_STREAMS if t not in seen]
    assert not missing


def test_sys_status_and_ekf_report_readiness():
    c = Client()
    c.fw.params.set("SIM_EKF_DELAY", 2.0)
    c.run(1.0)
    s = c.of_type("SYS_STATUS")[-1]
    assert s.onboard_control_sensors_present & 0x10000000
    assert not s.onboard_control_sensors_health & 0x10000000          # not armable yet
    for bit in (1, 2, 4, 8, 32):
        assert s.onboard_control_sensors_present & bit and s.onboard_control_sensors_health & bit
    assert not c.of_type("EKF_STATUS_REPORT")[-1].flags & 512
    assert c.of_type("HEARTBEAT")[-1].system_status == mavlink.MAV_STATE_BOOT
    c.run(2.0)
    assert c.of_type("SYS_STATUS")[-1].onboard_control_sensors_health & 0x10000000
    assert c.of_type("EKF_STATUS_REPORT")[-1].flags & 512
    assert c.of_type("SYS_STATUS")[-1].voltage_battery > 10000


def test_sys_status_prearm_bit_is_set_while_armed_even_where_arming_would_be_refused():
    """AP_Arming_Copter::run_pre_arm_checks passes while armed: in RTL, a mode one cannot arm in, the bit stays."""
    c = Client()
    c.run(3.0)
    fw = c.fw
    assert fw.set_mode(4)[0] and fw.arm()[0] and fw.takeoff(5.0)[0]
    c.run(5.0)
    assert fw.set_mode(6)[0]                             # RTL
    assert fw.prearm_failure() is not None               # (disarmed, it could not arm here)
    c.run(1.0)
    assert fw.armed and c.of_type("SYS_STATUS")[-1].onboard_control_sensors_health & 0x10000000


@pytest.mark.parametrize("rate_hz", [50, 30, 7])
def test_set_message_interval_is_delivered_within_2_percent(rate_hz):
    c = Client()
    c.command_long(mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, mavlink.MAVLINK_MSG_ID_ATTITUDE, 1e6 / rate_hz)
    c.step(1)
    assert c.acks(mavlink.MAV_CMD_SET_MESSAGE_INTERVAL)[-1].result == mavlink.MAV_RESULT_ACCEPTED
    c.received.clear()
    c.run(20.0)
    n = len(c.of_type("ATTITUDE"))
    assert abs(n - 20.0 * rate_hz) <= 0.02 * 20.0 * rate_hz + 1


def test_get_message_interval_and_stop():
    c = Client()
    c.command_long(mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, mavlink.MAVLINK_MSG_ID_VFR_HUD, 100000)
    c.command_long(mavlink.MAV_CMD_GET_MESSAGE_INTERVAL, mavlink.MAVLINK_MSG_ID_VFR_HUD)
    c.step(1)
    mi = c.of_type("MESSAGE_INTERVAL")[-1]
    assert (mi.message_id, mi.interval_us) == (mavlink.MAVLINK_MSG_ID_VFR_HUD, 100000)
    c.command_long(mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, mavlink.MAVLINK_MSG_ID_VFR_HUD, -1)
    c.step(1)
    c.received.clear()
    c.run(2.0)
    assert not c.of_type("VFR_HUD")
    c.command_long(mavlink.MAV_CMD_GET_MESSAGE_INTERVAL, mavlink.MAVLINK_MSG_ID_VFR_HUD)
    c.step(1)
    assert c.of_type("MESSAGE_INTERVAL")[-1].interval_us == -1


def test_unknown_message_interval_is_refused():
    c = Client()
    c.command_long(mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, 9999, 1000)
    c.step(1)
    assert c.acks()[-1].result == mavlink.MAV_RESULT_FAILED


def test_request_data_stream_groups_and_all_zero_stops_everything():
    c = Client()
    c.command_long(mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, mavlink.MAVLINK_MSG_ID_ATTITUDE, 20000)
    c.send(mavlink.MAVLink_request_data_stream_message(1, 1, mavlink.MAV_DATA_STREAM_POSITION, 10, 1))
    c.step(1)
    c.received.clear()
    c.run(10.0)
    assert abs(len(c.of_type("GLOBAL_POSITION_INT")) - 100) <= 3
    c.send(mavlink.MAVLink_request_data_stream_message(1, 1, mavlink.MAV_DATA_STREAM_ALL, 0, 0))
    c.step(1)
    c.received.clear()
    c.run(3.0)
    types = {m.get_type() for m in c.received}
    assert types <= {"HEARTBEAT", "STATUSTEXT"} and "HEARTBEAT" in types
    c.send(mavlink.MAVLink_request_data_stream_message(1, 1, mavlink.MAV_DATA_STREAM_ALL, 4, 1))
    c.step(1)
    c.received.clear()
    c.run(5.0)
    assert abs(len(c.of_type("ATTITUDE")) - 20) <= 2 and abs(len(c.of_type("SYS_STATUS")) - 20) <= 2


def test_each_channel_has_its_own_rates():
    a = Client()
    b = Client(a.h)
    a.command_long(mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, mavlink.MAVLINK_MSG_ID_ATTITUDE, 10000)
    a.step(1)
    a.received.clear()
    b.received.clear()
    for _ in range(2000):                # 5 s; both clients drain their own links
        a.step(1)
        for data in b.link.drain():
            b.received.extend(b.parser.parse_buffer(data) or [])
    assert abs(len(a.of_type("ATTITUDE")) - 500) <= 10
    assert abs(len(b.of_type("ATTITUDE")) - 20) <= 2


def test_request_message_autopilot_version_capabilities_are_truthful():
    c = Client()
    c.command_long(mavlink.MAV_CMD_REQUEST_MESSAGE, mavlink.MAVLINK_MSG_ID_AUTOPILOT_VERSION)
    c.step(1)
    assert c.acks()[-1].result == mavlink.MAV_RESULT_ACCEPTED
    av = c.of_type("AUTOPILOT_VERSION")[-1]
    cap = av.capabilities
    for bit in (mavlink.MAV_PROTOCOL_CAPABILITY_PARAM_FLOAT, mavlink.MAV_PROTOCOL_CAPABILITY_COMMAND_INT,
                mavlink.MAV_PROTOCOL_CAPABILITY_SET_POSITION_TARGET_LOCAL_NED,
                mavlink.MAV_PROTOCOL_CAPABILITY_SET_POSITION_TARGET_GLOBAL_INT,
                mavlink.MAV_PROTOCOL_CAPABILITY_MAVLINK2, mavlink.MAV_PROTOCOL_CAPABILITY_FTP):   # @PARAM served
        assert cap & bit
    assert not cap & mavlink.MAV_PROTOCOL_CAPABILITY_TERRAIN        # no terrain data over MAVLink
    c.command_long(mavlink.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES, 1)
    c.command_long(mavlink.MAV_CMD_REQUEST_MESSAGE, mavlink.MAVLINK_MSG_ID_HOME_POSITION)
    c.step(1)
    assert len(c.of_type("AUTOPILOT_VERSION")) == 2 and c.of_type("HOME_POSITION")
    c.command_long(mavlink.MAV_CMD_REQUEST_MESSAGE, 12345)
    c.step(1)
    assert c.acks()[-1].result == mavlink.MAV_RESULT_FAILED


def test_timesync_is_answered_in_simulated_time():
    c = Client(mode=None)
    c.run(1.0)
    c.send(mavlink.MAVLink_timesync_message(0, 123456789))
    reply = c.wait("TIMESYNC", 0.1)
    assert reply.ts1 == 123456789
    assert reply.tc1 == 1_000_000_000          # handled in the tick at simulated t = 1.000 s, in ns


def test_positions_local_and_global_agree():
    c = Client()
    c.h.start_hover((100.0, -50.0, -20.0))
    c.run(1.0)
    lp = c.of_type("LOCAL_POSITION_NED")[-1]
    gp = c.of_type("GLOBAL_POSITION_INT")[-1]
    gps = c.of_type("GPS_RAW_INT")[-1]
    assert (lp.x, lp.y, lp.z) == pytest.approx((100.0, -50.0, -20.0), abs=0.05)
    assert gp.relative_alt == pytest.approx(20000, abs=50)
    assert gp.alt == pytest.approx(584000 + 20000, abs=50)
    # 100 m north is 100 / 111319.5 deg of latitude; 50 m west scales with cos(lat)
    assert (gp.lat * 1e-7 - -35.363261) * 111319.49 == pytest.approx(100.0, abs=0.1)
    import math
    assert (gp.lon * 1e-7 - 149.165230) * 111319.49 * math.cos(math.radians(-35.363261)) == pytest.approx(-50.0, abs=0.1)
    # (the fix is the receiver's whole 1e-7 deg, the estimate the filter's: within a step or two of each other)
    assert gps.fix_type >= 3 and gps.satellites_visible > 5 and abs(gps.lat - gp.lat) <= 2


def test_mavlink1_input_is_understood():
    c = Client(mavlink1=True)
    c.command_long(mavlink.MAV_CMD_REQUEST_MESSAGE, mavlink.MAVLINK_MSG_ID_AUTOPILOT_VERSION)
    c.step(1)
    assert c.acks() and c.acks()[-1].result == mavlink.MAV_RESULT_ACCEPTED


def test_messages_for_other_systems_are_ignored_and_garbage_is_harmless():
    c = Client()
    c.command_long(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1, target=(7, 1))
    c.command_long(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1, target=(1, 42))
    c.link.deliver(b"\xfd\x09garbage\x00\x01\x02" * 10)
    c.link.deliver(bytes(range(256)))
    c.step(2)
    assert not c.acks() and not c.fw.armed
    c.command_long(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1, target=(0, 0))
    c.step(1)
    assert c.acks()[-1].result == mavlink.MAV_RESULT_ACCEPTED and c.fw.armed


def test_terrain_check_is_answered_over_flat_terrain_and_terrain_report_streams():
    c = Client()
    c.command_long(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.command_long(mavlink.MAV_CMD_NAV_TAKEOFF, p7=10)
    c.run(8.0)
    c.send(mavlink.MAVLink_terrain_check_message(-353600000, 1491700000))
    r = c.wait("TERRAIN_REPORT", 0.1, lambda m: m.lat == -353600000)
    assert r is not None and (r.lon, r.spacing, r.pending) == (1491700000, 100, 0)
    assert r.terrain_height == pytest.approx(c.fw.origin.alt_amsl)
    assert r.current_height == pytest.approx(10.0, abs=0.2)
    c.send(mavlink.MAVLink_terrain_check_message(950000000, 0))             # not a place: no answer
    assert c.wait("TERRAIN_REPORT", 0.05, lambda m: m.lat == 950000000) is None
    assert c.wait("TERRAIN_REPORT", 2.0) is not None                        # EXTRA3 stream


def test_servo_output_raw_reports_the_motor_pwm_disarmed_idle_and_flying():
    c = Client()
    out = c.wait("SERVO_OUTPUT_RAW", 2.0)
    assert (out.servo1_raw, out.servo4_raw) == (1000, 1000)                  # disarmed: MOT_PWM_MIN
    c.command_long(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.run(1.0)
    out = c.wait("SERVO_OUTPUT_RAW", 2.0)
    assert out.servo1_raw == out.servo4_raw == 1100                          # armed on the ground: MOT_SPIN_ARM
    c.command_long(mavlink.MAV_CMD_NAV_TAKEOFF, p7=10)
    c.run(8.0)
    out = c.wait("SERVO_OUTPUT_RAW", 2.0)
    assert 1150 < out.servo1_raw < 1950                                      # between MOT_SPIN_MIN and _MAX


def test_streams_fall_due_on_their_intervals_grid_whenever_they_start():
    """The first message goes when it is due, the next ones on multiples of the interval since boot: the
    streams of channels opened at different times fall due together (and with the 10 Hz tasks)."""
    from autopilot.mavlink.streams import StreamState
    sys_status = mavlink.MAVLINK_MSG_ID_AUTOPILOT_VERSION   # (built in Python: StreamState.due gives it)
    early = StreamState({sys_status: 250_000}, now_us=0)
    late = StreamState({sys_status: 250_000}, now_us=1_235_000)
    sent = {"early": [], "late": []}
    for now in range(1_235_000, 3_000_000, 2_500):
        for name, streams in (("early", early), ("late", late)):
            if streams.due(now):
                sent[name].append(now)
    assert sent["late"][0] == 1_235_000                       # at once
    assert sent["late"][1:] == sent["early"][1:] == list(range(1_250_000, 3_000_000, 250_000))
    # a request repeated cannot make it come sooner than one interval after the last
    late.set_interval(sys_status, 500_000, 2_997_500)
    assert late.next_due_us == 2_750_000 + 500_000
    assert late.due(3_250_000) == [sys_status] and late.next_due_us == 3_500_000       # and back on the grid


def test_streamed_messages_fall_due_on_the_same_grid_in_the_flight_cores_packer():
    """ATTITUDE is packed by the flight core (autopilot.mavlink.streamed.pack_due), on the same grid."""
    import numpy as np

    from autopilot import core
    from autopilot.mavlink import streamed
    from autopilot.mavlink.streams import StreamState
    early = StreamState({mavlink.MAVLINK_MSG_ID_ATTITUDE: 250_000}, now_us=0)
    late = StreamState({mavlink.MAVLINK_MSG_ID_ATTITUDE: 250_000}, now_us=1_235_000)
    f, g = np.zeros(core.F_LEN), np.zeros(core.G_LEN)
    sent = {"early": [], "late": []}
    for now in range(1_235_000, 3_000_000, 2_500):
        for name, streams in (("early", early), ("late", late)):
            t = streams.tables
            sc = t.scratch
            streamed.pack_due(now, f, g, t.view, t.chan, t.sched, t.buf, t.ends, t.times, t.messages, t.fields,
                              t.values, t.built, sc.f32, sc.b32, sc.f64, sc.b64)
            _, ends, times = t.frames(streams.row)
            sent[name] += times
    assert sent["late"][0] == 1_235_000
    assert sent["late"][1:] == sent["early"][1:] == list(range(1_250_000, 3_000_000, 250_000))


def test_srn_parameters_change_the_streams_of_their_channel_at_once():
    a = Client()
    b = Client(a.h)                                # channel 1: SR1_*
    # a rate asked for on another group stays as asked
    a.command_long(mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, mavlink.MAVLINK_MSG_ID_ATTITUDE, 100000)
    a.send(mavlink.MAVLink_param_set_message(1, 1, b"SR0_POSITION", 20.0, mavlink.MAV_PARAM_TYPE_INT16))
    a.step(2)
    assert [v.param_value for v in a.of_type("PARAM_VALUE") if v.param_id == "SR0_POSITION"] == [20.0]
    a.received.clear()
    b.received.clear()
    for _ in range(2000):                          # 5 s
        a.step(1)
        for data in b.link.drain():
            b.received.extend(b.parser.parse_buffer(data) or [])
    assert abs(len(a.of_type("GLOBAL_POSITION_INT")) - 100) <= 2        # SR0_POSITION 20 Hz
    assert abs(len(a.of_type("LOCAL_POSITION_NED")) - 100) <= 2
    assert abs(len(a.of_type("ATTITUDE")) - 50) <= 2                    # 10 Hz as set, not SR0_EXTRA1
    assert abs(len(b.of_type("GLOBAL_POSITION_INT")) - 20) <= 2         # channel 1 keeps SR1_POSITION
    # 0 stops the group; SET_MESSAGE_INTERVAL 0 (the default) now means the new rate
    a.send(mavlink.MAVLink_param_set_message(1, 1, b"SR0_POSITION", 0.0, mavlink.MAV_PARAM_TYPE_INT16))
    a.step(2)
    a.received.clear()
    a.run(2.0)
    assert not a.of_type("GLOBAL_POSITION_INT") and a.of_type("ATTITUDE")
    a.command_long(mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, mavlink.MAVLINK_MSG_ID_GLOBAL_POSITION_INT, 0)
    a.run(2.0)
    assert not a.of_type("GLOBAL_POSITION_INT")


def test_a_channel_opened_after_an_srn_change_starts_at_the_new_rate():
    a = Client()
    a.fw.params.set("SR1_EXTRA1", 10)
    a.step(1)
    b = Client(a.h, mode=None)
    b.received.clear()
    for _ in range(1200):                          # 3 s
        a.step(1)
        for data in b.link.drain():
            b.received.extend(b.parser.parse_buffer(data) or [])
    assert abs(len(b.of_type("ATTITUDE")) - 30) <= 2


def test_heartbeats_fall_on_the_one_second_grid_on_every_channel_whenever_it_opened():
    """Every channel's heartbeat once a second on the 1 s grid since boot (the flight core packs it with the
    streamed telemetry), a channel opened later from the grid's next point; the extra one at an arming goes
    at once on every channel and leaves the grid where it was."""
    from test_wake import Ground

    from sitl.app.harness import Harness
    h = Harness()
    links = {"first": Ground(h)}
    decoders = {"first": mavlink.MAVLink(None), "second": mavlink.MAVLink(None)}
    seen: dict[str, list[int]] = {"first": [], "second": []}
    fw = h.firmware
    while h.time_us < 5_500_000:
        if "second" not in links and h.time_us >= 2_300_000:
            links["second"] = Ground(h)
        if h.time_us == 3_700_000:
            assert fw.set_mode(4)[0] and fw.arm()[0]
        period_us = h.time_us
        h.advance(1)
        for name, ground in links.items():
            for data in ground.link.drain():
                for msg in decoders[name].parse_buffer(data) or []:
                    if msg.get_type() == "HEARTBEAT":
                        seen[name].append(period_us)             # (the period it was sent in)
    assert seen["first"] == [0, 1_000_000, 2_000_000, 3_000_000, 3_700_000, 4_000_000, 5_000_000]
    assert seen["second"] == [3_000_000, 3_700_000, 4_000_000, 5_000_000]
