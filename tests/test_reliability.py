"""Bad input is refused and changes nothing: one regression test per case found, socket-free."""

import math

import pytest
from mavclient import Client
from pymavlink.dialects.v20 import ardupilotmega as mavlink

from autopilot.mavlink import telemetry

GET_INTERVAL = mavlink.MAV_CMD_GET_MESSAGE_INTERVAL
SET_INTERVAL = mavlink.MAV_CMD_SET_MESSAGE_INTERVAL
REPOSITION = mavlink.MAV_CMD_DO_REPOSITION


def flying(alt=10.0) -> Client:
    c = Client()
    c.command_long(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.command_long(mavlink.MAV_CMD_NAV_TAKEOFF, p7=alt)
    c.run(alt / 2.5 + 4.0)
    assert c.fw.est.z == pytest.approx(-alt, abs=0.1)
    return c


@pytest.mark.parametrize("msgid", [-1, 70000, 1e30, float("nan"), 2.5])
def test_get_message_interval_of_an_id_that_does_not_fit_is_refused_not_a_crash(msgid):
    c = flying()
    c.command_long(GET_INTERVAL, msgid)
    c.step(2)
    assert [a.result for a in c.acks(GET_INTERVAL)] == [mavlink.MAV_RESULT_FAILED]
    assert c.fw.gcs.internal_errors == 0
    c.run(1.0)                                          # still flying, still holding
    assert c.fw.armed and c.fw.est.z == pytest.approx(-10.0, abs=0.1)


def test_a_huge_interval_is_clipped_so_that_reading_it_back_fits_int32():
    c = Client()
    c.command_long(SET_INTERVAL, 30, 3e9)
    c.command_long(GET_INTERVAL, 30)
    c.step(2)
    assert [a.result for a in c.acks()] == [mavlink.MAV_RESULT_ACCEPTED, mavlink.MAV_RESULT_ACCEPTED]
    assert c.of_type("MESSAGE_INTERVAL")[-1].interval_us == 65_535_000
    c.command_long(SET_INTERVAL, 30, -5)              # below -1: DENIED, as ArduPilot
    c.step(1)
    assert c.acks(SET_INTERVAL)[-1].result == mavlink.MAV_RESULT_DENIED


def test_get_message_interval_of_an_unknown_message_answers_zero_and_failed():
    c = Client()
    c.command_long(GET_INTERVAL, 230)                   # ESTIMATOR_STATUS: not streamed here
    c.step(1)
    assert c.acks(GET_INTERVAL)[-1].result == mavlink.MAV_RESULT_FAILED
    assert c.of_type("MESSAGE_INTERVAL")[-1].interval_us == 0


def test_a_reply_that_cannot_be_packed_is_refused_inside_the_boundary(monkeypatch):
    """Whatever a handler gets wrong, the loop goes on: the command is answered FAILED and counted."""
    c = Client()
    monkeypatch.setitem(telemetry.BUILDERS, mavlink.MAVLINK_MSG_ID_HOME_POSITION,
                        lambda fw: mavlink.MAVLink_message_interval_message(1 << 20, 0))   # uint16 overflow
    c.command_long(mavlink.MAV_CMD_REQUEST_MESSAGE, mavlink.MAVLINK_MSG_ID_HOME_POSITION)
    c.step(2)
    assert [a.result for a in c.acks()] == [mavlink.MAV_RESULT_FAILED]
    assert c.fw.gcs.internal_errors == 1
    assert any("internal error" in t for t in c.texts())
    c.command_long(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1)       # and the next command still works
    c.step(2)
    assert c.acks()[-1].result == mavlink.MAV_RESULT_ACCEPTED


def test_reposition_to_an_absurd_altitude_is_refused():
    c = flying()
    here = c.fw.location()
    c.command_int(REPOSITION, mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT, -1, 1, 0, float("nan"),
                  int(here.lat_deg * 1e7), int(here.lon_deg * 1e7), 1e30)
    c.step(2)
    assert c.acks(REPOSITION)[-1].result == mavlink.MAV_RESULT_DENIED
    c.run(3.0)
    assert c.fw.est.z == pytest.approx(-10.0, abs=0.2)


def test_reposition_ignores_yaw_and_speed_as_arducopter():
    c = flying()
    here = c.fw.location()
    c.command_int(REPOSITION, mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT, 30.0, 1, 0, 90.0,
                  int(here.lat_deg * 1e7) + 1000, int(here.lon_deg * 1e7), 10.0)     # 11 m north
    c.run(10.0)
    assert c.acks(REPOSITION)[-1].result == mavlink.MAV_RESULT_ACCEPTED
    assert math.degrees(c.fw.est.yaw) % 360 == pytest.approx(0.0, abs=2.0) or \
        math.degrees(c.fw.est.yaw) % 360 == pytest.approx(360.0, abs=2.0)        # faced the target, not 90
    assert c.fw.nav_speeds()[0] == c.fw.params["WPNAV_SPEED"] * 0.01                 # param1 not taken


def test_nav_controller_output_is_built_in_circle():
    c = flying()
    c.command_long(mavlink.MAV_CMD_DO_SET_MODE, 1, 7)
    c.run(2.0)
    assert c.fw.mode.name == "CIRCLE"
    c.command_long(mavlink.MAV_CMD_REQUEST_MESSAGE, mavlink.MAVLINK_MSG_ID_NAV_CONTROLLER_OUTPUT)
    c.step(2)
    assert c.acks(mavlink.MAV_CMD_REQUEST_MESSAGE)[-1].result == mavlink.MAV_RESULT_ACCEPTED
    assert c.of_type("NAV_CONTROLLER_OUTPUT")
    assert c.fw.gcs.build_errors == 0


def _acks_on(link, parser):
    return [m for data in link.drain() for m in (parser.parse_buffer(data) or []) if m.get_type() == "COMMAND_ACK"]


def test_a_tcp_stream_after_a_stray_byte_loses_no_command_and_a_burst_waits_for_its_budget():
    from autopilot.hal import Link
    from autopilot.mavlink.channel import MESSAGES_PER_TICK
    from sitl.app.harness import Harness

    h = Harness()
    link = Link("tcp:test", datagram=False)
    h.firmware.gcs.add_link(link)
    enc = mavlink.MAVLink(None, srcSystem=255, srcComponent=190)
    n = 3 * MESSAGES_PER_TICK
    burst = b"".join(mavlink.MAVLink_command_long_message(1, 1, mavlink.MAV_CMD_REQUEST_MESSAGE, 0, 0, 0, 0, 0,
                                                          0, 0, 0).pack(enc) for _ in range(n))
    link.deliver(b"\xfd" + burst)
    parser = mavlink.MAVLink(None)
    per_tick = []
    for _ in range(5):
        h.step()
        per_tick.append(len(_acks_on(link, parser)))
    assert per_tick == [MESSAGES_PER_TICK, MESSAGES_PER_TICK, MESSAGES_PER_TICK, 0, 0]


def test_the_retry_table_stays_bounded_under_many_senders():
    from autopilot.mavlink.commands import MAX_REMEMBERED
    c = Client()
    enc = mavlink.MAVLink(None)
    for sysid in range(2, 202):             # not 1: that is the vehicle itself
        for compid in (1, 2, 3):
            enc.srcSystem, enc.srcComponent = sysid, compid
            c.link.deliver(mavlink.MAVLink_command_long_message(
                1, 1, mavlink.MAV_CMD_REQUEST_MESSAGE, 0, 0, 0, 0, 0, 0, 0, 0).pack(enc))
    c.run(0.2)
    from autopilot.mavlink.commands import ExecutedCommands
    assert len(c.fw.gcs.service(ExecutedCommands)) == MAX_REMEMBERED
    assert len(c.acks()) == 600


def test_texts_differing_only_in_a_number_share_one_rate_limit():
    c = flying()
    before = len(c.texts())
    for i in range(300):
        # a local target further than 50 km, a different distance each time
        c.send(mavlink.MAVLink_set_position_target_local_ned_message(
            0, 1, 1, mavlink.MAV_FRAME_LOCAL_NED, 0b110111111000, 60_000.0 + 1000 * i, 0, -10, 0, 0, 0, 0, 0, 0, 0,
            0))
        c.step(1)
    ignored = [t for t in c.texts()[before:] if t.startswith("Setpoint ignored")]
    assert len(ignored) == 1                        # 0.75 s of them: one text
    from autopilot.mavlink.setpoints import SetpointTexts
    assert len(c.fw.gcs.service(SetpointTexts)) == 1


def test_a_flood_of_refused_commands_cannot_flood_the_links_with_texts():
    from autopilot.mavlink.gcs import TEXT_BURST, TEXTS_PER_S
    c = Client()
    for i in range(2000):
        c.command_long(mavlink.MAV_CMD_DO_SET_SERVO, 2, 1500 + i)      # motor output: refused with a text
    c.run(10.0)
    sent = [t for t in c.texts() if t.startswith("Set servo")]
    assert 0 < len(sent) <= TEXT_BURST + TEXTS_PER_S * 10 + 1
    assert c.fw.gcs.texts_dropped == 2000 - len(sent)
    assert len(c.acks(mavlink.MAV_CMD_DO_SET_SERVO)) == 2000            # every command still answered


def test_repeated_stream_requests_do_not_send_faster_than_the_rate_asked_for():
    c = Client()
    c.run(1.0)
    start = len(c.of_type("ATTITUDE"))
    for i in range(400):                             # one request a tick for a second, toggling on and off
        c.send(mavlink.MAVLink_request_data_stream_message(1, 1, mavlink.MAV_DATA_STREAM_ALL, 4, 1 if i % 3 else 0))
        c.step(1)
    assert len(c.of_type("ATTITUDE")) - start <= 5


def test_every_message_at_the_fastest_interval_is_capped_per_tick(monkeypatch):
    from autopilot.mavlink import channel
    monkeypatch.setattr(channel, "STREAM_MESSAGES_PER_TICK", 8)     # (fewer than the messages there are)
    c = Client()
    for msgid in telemetry.BUILDERS:
        c.command_long(SET_INTERVAL, msgid, 1)
    c.run(0.5)
    ticks, names = [], set()
    for _ in range(100):
        got = [m.get_type() for m in c.step(1) if m.get_type() not in ("COMMAND_ACK", "HEARTBEAT", "STATUSTEXT")]
        ticks.append(len(got))
        names.update(got)
    assert max(ticks) == 8
    assert len(names) >= 20                         # the longest waiting go first: none is starved


def test_the_default_streams_fit_in_one_tick():
    from autopilot.mavlink.channel import STREAM_MESSAGES_PER_TICK
    from autopilot.mavlink.streams import default_intervals
    params = Client().fw.params
    assert all(len(default_intervals(params, n)) <= STREAM_MESSAGES_PER_TICK for n in range(4))


def _item(seq, x=-353632610, y=1491652300, z=10.0):
    return mavlink.MAVLink_mission_item_int_message(1, 1, seq, mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT,
                                                    mavlink.MAV_CMD_NAV_WAYPOINT, 0, 1, 0, 0, 0, 0, x, y, z, 0)


def test_an_upload_belongs_to_whoever_sent_its_count():
    c = Client(sysid=255)
    other = mavlink.MAVLink(None, srcSystem=200, srcComponent=190)
    third = mavlink.MAVLink(None, srcSystem=254, srcComponent=190)
    c.send(mavlink.MAVLink_mission_count_message(1, 1, 3, 0))
    c.step(1)
    c.send(_item(0))
    c.step(1)
    c.link.deliver(_item(1, z=99.0).pack(other))                    # the next item, from a stranger
    c.link.deliver(mavlink.MAVLink_mission_count_message(1, 1, 1, 0).pack(third))   # a takeover attempt
    c.step(1)
    denied = [m for m in c.of_type("MISSION_ACK") if m.type == mavlink.MAV_MISSION_DENIED]
    assert sorted(m.target_system for m in denied) == [200, 254]
    c.send(mavlink.MAVLink_mission_request_list_message(1, 1, 0))    # no download during an upload
    c.step(1)
    assert c.of_type("MISSION_ACK")[-1].type == mavlink.MAV_MISSION_DENIED
    c.send(_item(1))
    c.send(_item(2))
    c.step(3)
    acks = [m for m in c.of_type("MISSION_ACK") if m.target_system == 255]
    assert acks[-1].type == mavlink.MAV_MISSION_ACCEPTED
    items = c.fw.missions.items[0]
    assert len(items) == 3 and all(i.z == 10.0 for i in items)


def test_parameters_valid_alone_but_not_together_keep_the_controller_and_block_arming():
    """Found by the fuzzer: limits set the wrong way round made the mixer raise inside the loop."""
    c = flying()
    for name, value in (("MOT_SPIN_MAX", 0.5), ("MOT_SPIN_MIN", 0.5)):
        c.send(mavlink.MAVLink_param_set_message(1, 1, name.encode(), value, mavlink.MAV_PARAM_TYPE_REAL32))
    c.run(2.0)
    assert any(t.startswith("Parameters not applied") for t in c.texts())
    assert c.fw.armed and c.fw.est.z == pytest.approx(-10.0, abs=0.2)       # still hovering as before
    c.fw.disarm()
    assert "MOT_SPIN" in (c.fw.prearm_failure() or "")


def test_sysid_enforce_takes_only_the_ground_station_and_radios():
    c = Client(sysid=200)
    c.fw.params.set("SYSID_ENFORCE", 1)
    c.command_long(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.send(mavlink.MAVLink_radio_status_message(200, 190, 0, 0, 100, 0, 0))
    c.step(2)
    assert not c.acks() and not c.fw.armed and c.channel.rejected_in == 1     # RADIO_STATUS not refused
    gcs = Client(c.h, sysid=255)
    gcs.command_long(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    gcs.step(2)
    assert gcs.acks()[-1].result == mavlink.MAV_RESULT_ACCEPTED


def test_rc_override_is_taken_from_sysid_mygcs_only():
    c = Client(sysid=200)
    c.send(mavlink.MAVLink_rc_channels_override_message(1, 1, 1500, 1500, 1900, 1500, 0, 0, 0, 0))
    c.step(2)
    assert not c.fw.rc.overridden() and c.fw.rc.pwm[2] == 1000          # the receiver's low throttle
    gcs = Client(c.h, sysid=255)
    gcs.send(mavlink.MAVLink_rc_channels_override_message(1, 1, 1500, 1500, 1900, 1500, 0, 0, 0, 0))
    gcs.step(2)
    assert c.fw.rc.overridden() and c.fw.rc.pwm[2] == 1900


def test_only_whole_known_frames_reach_the_log():
    c = Client()
    logged = []
    c.link.on_accept = logged.append
    enc = mavlink.MAVLink(None, srcSystem=255, srcComponent=190)
    good = mavlink.MAVLink_heartbeat_message(6, 8, 0, 0, 0, 3).pack(enc)
    unknown = bytearray(good)
    unknown[7] = 0x7F                                   # an id nobody knows: its CRC cannot be checked
    c.link.deliver(bytes(unknown))
    c.link.deliver(b"\xfd\x05garbage")
    c.link.deliver(good)
    c.step(1)
    assert logged == [bytes(good)]


# --- from the persona issue: small protocol gaps found on the way --------------------------------------------

def test_a_read_by_index_is_answered_with_that_index_and_by_name_with_65535():
    c = Client()
    c.send(mavlink.MAVLink_param_request_read_message(1, 1, b"", 7))
    c.send(mavlink.MAVLink_param_request_read_message(1, 1, b"ATC_ANG_RLL_P", -1))
    c.step(1)
    by_index, by_name = c.of_type("PARAM_VALUE")[-2:]
    assert by_index.param_index == 7 and by_index.param_id == c.fw.params.name_at(7)
    assert by_name.param_index == 65535


def test_mission_item_int_with_current_2_is_a_guided_goto():
    c = flying()
    here = c.fw.location()
    c.send(mavlink.MAVLink_mission_item_int_message(
        1, 1, 0, mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT, mavlink.MAV_CMD_NAV_WAYPOINT, 2, 0, 0, 0, 0, 0,
        int(here.lat_deg * 1e7) + 900, int(here.lon_deg * 1e7), 12.0, 0))
    c.run(12.0)
    assert c.of_type("MISSION_ACK")[-1].type == mavlink.MAV_MISSION_ACCEPTED
    assert c.fw.est.x == pytest.approx(10.0, abs=0.3) and c.fw.est.z == pytest.approx(-12.0, abs=0.2)


def test_position_target_global_int_is_streamed_where_the_mode_has_a_waypoint():
    c = flying()
    here = c.fw.location()
    c.command_int(REPOSITION, mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT, -1, 1, 0, 0,
                  int(here.lat_deg * 1e7) + 900, int(here.lon_deg * 1e7), 15.0)
    c.run(1.0)
    t = c.of_type("POSITION_TARGET_GLOBAL_INT")[-1]
    assert t.lat_int == int(here.lat_deg * 1e7) + 900 and t.alt == pytest.approx(c.fw.home.alt_amsl + 15, abs=0.01)
    assert t.coordinate_frame == mavlink.MAV_FRAME_GLOBAL and t.type_mask == 0xFDF8
    c.command_long(mavlink.MAV_CMD_DO_SET_MODE, 1, 2)      # ALT_HOLD: no waypoint, nothing streamed
    c.run(0.1)
    n = len(c.of_type("POSITION_TARGET_GLOBAL_INT"))
    c.run(2.0)
    assert len(c.of_type("POSITION_TARGET_GLOBAL_INT")) == n


def test_condition_yaw_is_accepted_on_the_ground_and_bad_parameters_failed_as_arducopter():
    c = Client()
    c.command_long(mavlink.MAV_CMD_CONDITION_YAW, 90, 30, 1, 0)       # on the ground, GUIDED
    c.command_long(mavlink.MAV_CMD_CONDITION_YAW, 400, 30, 1, 0)      # angle out of 0..360
    c.command_long(mavlink.MAV_CMD_CONDITION_YAW, 90, 30, 1, 0.5)     # param4 neither 0 nor 1
    c.step(2)
    assert [a.result for a in c.acks(mavlink.MAV_CMD_CONDITION_YAW)] == [
        mavlink.MAV_RESULT_ACCEPTED, mavlink.MAV_RESULT_FAILED, mavlink.MAV_RESULT_FAILED]


def test_highres_imu_on_request():
    c = Client()
    c.command_long(SET_INTERVAL, mavlink.MAVLINK_MSG_ID_HIGHRES_IMU, 20_000)    # 50 Hz
    c.run(1.0)
    assert c.acks(SET_INTERVAL)[-1].result == mavlink.MAV_RESULT_ACCEPTED
    imu = c.of_type("HIGHRES_IMU")
    assert 49 <= len(imu) <= 51
    assert imu[-1].zacc == pytest.approx(-9.81, abs=0.05) and imu[-1].abs_pressure == pytest.approx(944.0, abs=2.0)


def test_do_send_banner_names_the_firmware_and_frame():
    c = Client()
    c.command_long(mavlink.MAV_CMD_DO_SEND_BANNER)
    c.step(2)
    assert c.acks()[-1].result == mavlink.MAV_RESULT_ACCEPTED
    assert c.texts()[-2:] == ["ArduCopter V4.5.0 (xquad-sitl)", "Frame: QUAD/X"]


def test_auto_armed_on_the_ground_needs_a_takeoff_first_as_arducopter():
    c = Client()
    for seq in range(3):                                  # home, then two waypoints: no takeoff
        if seq == 0:
            c.send(mavlink.MAVLink_mission_count_message(1, 1, 3, 0))
        c.send(_item(seq))
    c.step(5)
    assert c.of_type("MISSION_ACK")[-1].type == mavlink.MAV_MISSION_ACCEPTED
    c.command_long(mavlink.MAV_CMD_DO_SET_MODE, 1, 3)      # disarmed: AUTO is taken
    c.step(1)
    assert c.fw.mode.name == "AUTO"
    c.command_long(mavlink.MAV_CMD_DO_SET_MODE, 1, 4)
    c.command_long(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    c.command_long(mavlink.MAV_CMD_DO_SET_MODE, 1, 3)      # armed on the ground: refused
    c.step(2)
    assert c.acks(mavlink.MAV_CMD_DO_SET_MODE)[-1].result == mavlink.MAV_RESULT_FAILED
    assert c.fw.mode.name == "GUIDED" and "Auto: Missing Takeoff Cmd" in c.texts()
