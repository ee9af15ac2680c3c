"""ZIGZAG (24) and the RC aux switches it is driven by (RCn_OPTION, DO_AUX_FUNCTION), closed-loop, lockstep."""

import math

import pytest
from mavclient import Client, mavlink
from test_stick_modes import IGNORE

CENTRE = dict(roll=1500, pitch=1500, throttle=1500, yaw=1500)


class Pilot:
    """A transmitter held by a test: sticks and channels 7 and 8, resent at 10 Hz as MAVProxy does."""

    def __init__(self, c: Client):
        self.c = c
        self.sticks = dict(CENTRE)
        self.ch7 = self.ch8 = IGNORE

    def fly(self, seconds: float, **change) -> None:
        for name, value in change.items():
            if name in ("ch7", "ch8"):
                setattr(self, name, value)
            else:
                self.sticks[name] = value
        s = self.sticks
        for _ in range(int(round(seconds * 10))):
            self.c.send(mavlink.MAVLink_rc_channels_override_message(
                1, 1, s["roll"], s["pitch"], s["throttle"], s["yaw"], IGNORE, IGNORE, self.ch7, self.ch8))
            self.c.run(0.1)


def texts(c):
    return [t for _, _, t in c.fw.events]


def airborne_in_zigzag(**params) -> tuple[Client, Pilot]:
    c = Client()
    for name, value in dict(RC7_OPTION=61, RC8_OPTION=83, **params).items():
        c.fw.params.set(name, value)
    c.run(1.0)
    assert c.fw.arm() == (True, None) and c.fw.takeoff(10.0) == (True, None)
    c.run(8.0)
    pilot = Pilot(c)
    pilot.fly(0.5, ch7=1500, ch8=1500)
    assert c.fw.set_mode(24) == (True, None)
    return c, pilot


def store_a_and_b(c: Client, pilot: Pilot) -> tuple[tuple, tuple]:
    pilot.fly(0.5, ch7=1000)                                   # low: point A, where it hovers
    a = (c.fw.est.x, c.fw.est.y)
    pilot.fly(6.0, pitch=1200)                                 # LOITER forward (north) ...
    pilot.fly(6.0, pitch=1500)                                 # ... and stop
    pilot.fly(0.5, ch7=2000)                                   # high: point B
    b = (c.fw.est.x, c.fw.est.y)
    assert texts(c).count("ZIGZAG: point A stored") == 1 and "ZIGZAG: point B stored" in texts(c)
    assert b[0] - a[0] > 10.0
    return a, b


def test_points_stored_with_the_switch_then_flown_to_and_back_to_the_pilot():
    c, pilot = airborne_in_zigzag()
    a, b = store_a_and_b(c, pilot)
    pilot.fly(0.5, ch7=1500)                                   # middle
    pilot.fly(0.5, ch7=1000)                                   # low again: fly to A
    assert "ZIGZAG: moving to A" in texts(c)
    pilot.fly(25.0)
    e = c.fw.est
    assert math.hypot(e.x - a[0], e.y - a[1]) < 0.5 and -e.z == pytest.approx(10.0, abs=0.3)
    assert texts(c)[-1] == "ZIGZAG: manual control" and c.fw.mode.stage.value == "manual_regain"
    pilot.fly(3.0, roll=1800)                                  # the pilot has it: LOITER sideways
    assert c.fw.est.vy > 1.0


def test_zigzag_auto_flies_the_lines_sideways_and_across_then_stops():
    c, pilot = airborne_in_zigzag(ZIGZ_AUTO_ENABLE=1, ZIGZ_LINE_NUM=2, ZIGZ_SIDE_DIST=5.0, ZIGZ_DIRECTION=1)
    a, b = store_a_and_b(c, pilot)                             # heading north: right is east
    track = []
    pilot.fly(0.5, ch8=2000)                                   # ZigZag Auto high
    for _ in range(80):
        pilot.fly(1.0)
        track.append((c.fw.est.x, c.fw.est.y))
        if texts(c)[-1] == "ZIGZAG: manual control":
            break
    said = [t for t in texts(c) if t.startswith("ZIGZAG: moving")]
    # as ArduCopter: the first line goes to the point not last flown to -- B, since none was flown to yet (its
    # ab_dest_stored starts at A) -- although the vehicle stored B where it is: that line is flown on the spot
    assert said == ["ZIGZAG: moving to right", "ZIGZAG: moving to B (line 1/2)", "ZIGZAG: moving to right",
                    "ZIGZAG: moving to A (line 2/2)"]
    e = c.fw.est
    assert e.x == pytest.approx(a[0], abs=0.5) and e.y == pytest.approx(b[1] + 10.0, abs=0.5)   # two steps east
    assert max(y for _, y in track) == pytest.approx(b[1] + 10.0, abs=0.5)


def test_do_aux_function_runs_a_function_once_and_refuses_what_is_not_emulated():
    c = Client()
    c.run(1.0)
    assert c.fw.arm() == (True, None) and c.fw.takeoff(5.0) == (True, None)
    c.run(5.0)
    c.command_long(mavlink.MAV_CMD_DO_AUX_FUNCTION, 4, 2)        # RTL, high
    c.step(2)
    assert c.acks(mavlink.MAV_CMD_DO_AUX_FUNCTION)[-1].result == mavlink.MAV_RESULT_ACCEPTED
    assert c.fw.mode.name == "RTL"
    c.command_long(mavlink.MAV_CMD_DO_AUX_FUNCTION, 9, 2)        # camera trigger: no camera
    c.command_long(mavlink.MAV_CMD_DO_AUX_FUNCTION, 4, 3)        # no such switch position
    c.step(2)
    assert [a.result for a in c.acks(mavlink.MAV_CMD_DO_AUX_FUNCTION)][-2:] == [mavlink.MAV_RESULT_FAILED,
                                                                                 mavlink.MAV_RESULT_DENIED]
    assert "Invalid channel option (9)" in c.texts()
    c.command_long(mavlink.MAV_CMD_DO_AUX_FUNCTION, 28, 2)       # relay 0 on
    c.step(2)
    assert c.fw.relays[0] is True


def test_a_mode_switch_on_an_aux_channel_and_back_to_the_flight_mode_switch():
    c = Client(mode=None)
    c.fw.params.set("RC7_OPTION", 4)                            # RTL on channel 7
    c.fw.params.set("FLTMODE6", 2)                              # the mode switch (ch5 at 1800): ALT_HOLD
    c.run(1.0)
    assert c.fw.mode.name == "ALT_HOLD"
    pilot = Pilot(c)
    pilot.fly(1.0, ch7=2000)
    assert c.fw.mode.name == "RTL"
    pilot.fly(1.0, ch7=1000)                                    # low: back to what the mode switch says
    assert c.fw.mode.name == "ALT_HOLD"
