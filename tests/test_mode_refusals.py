"""The modes ArduCopter SITL has but cannot fly in its default set-up, and mode numbers it does not have:
the same refusals and texts (Copter::set_mode)."""

import pytest
from mavclient import Client, mavlink


def texts(c):
    return [t for _, _, t in c.fw.events]


@pytest.mark.parametrize("number, name", [(22, "FLOWHOLD"), (28, "TURTLE")])
def test_modes_whose_init_fails_on_arducopter_sitl_say_init_failed(number, name):
    c = Client()
    c.run(1.0)
    c.command_long(mavlink.MAV_CMD_DO_SET_MODE, 1, number)
    c.step(2)
    assert c.acks(mavlink.MAV_CMD_DO_SET_MODE)[-1].result == mavlink.MAV_RESULT_FAILED
    assert f"Mode change to {name} failed: init failed" in texts(c) and c.fw.mode.name == "GUIDED"


@pytest.mark.parametrize("number", [8, 12, 26, 30, 200])
def test_a_mode_number_arducopter_sitl_lacks_is_no_such_mode(number):
    c = Client()
    c.run(1.0)
    assert c.fw.set_mode(number) == (False, f"No such mode {number}")


def test_avoid_adsb_can_be_entered_from_a_ground_station_and_holds_refusing_guided_targets():
    c = Client()
    c.run(1.0)
    assert c.fw.arm() == (True, None) and c.fw.takeoff(10.0) == (True, None)
    c.run(8.0)
    assert c.fw.set_mode(19) == (True, None)
    here = (c.fw.est.x, c.fw.est.y, c.fw.est.z)
    c.send(mavlink.MAVLink_set_position_target_local_ned_message(0, 1, 1, mavlink.MAV_FRAME_LOCAL_NED, 0b110111111000,
                                                                 30.0, 0.0, -10.0, 0, 0, 0, 0, 0, 0, 0, 0))
    c.run(5.0)
    e = c.fw.est
    assert (e.x, e.y, e.z) == pytest.approx(here, abs=0.2)          # no ADS-B traffic to avoid: it holds
    assert c.of_type("HEARTBEAT")[-1].custom_mode == 19
