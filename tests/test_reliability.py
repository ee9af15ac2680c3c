"""Bad input is refused and changes nothing (issue 9): one regression test per case found, socket-free."""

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
    c.command_long(GET_INTERVAL, 105)                   # HIGHRES_IMU: not streamed here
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


def test_reposition_yaw_is_in_degrees():
    c = flying()
    here = c.fw.location()
    c.command_int(REPOSITION, mavlink.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT, -1, 1, 0, 90.0,
                  int(here.lat_deg * 1e7), int(here.lon_deg * 1e7), 10.0)
    c.run(8.0)
    assert c.acks(REPOSITION)[-1].result == mavlink.MAV_RESULT_ACCEPTED
    assert math.degrees(c.fw.est.yaw) % 360 == pytest.approx(90.0, abs=2.0)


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
