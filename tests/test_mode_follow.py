"""FOLLOW (23) closed-loop, lockstep: a lead vehicle's GLOBAL_POSITION_INT / FOLLOW_TARGET on the link."""

import math

import pytest
from mavclient import Client, mavlink

from autopilot.geo import ned_to_global


class Lead:
    """Another vehicle (system ``sysid``) flying a straight line, heard on the follower's link."""

    def __init__(self, c: Client, sysid: int = 2, start=(20.0, 0.0), vel=(0.0, 3.0), alt=10.0):
        self.c, self.start, self.vel, self.alt = c, start, vel, alt
        self.mav = mavlink.MAVLink(None, srcSystem=sysid, srcComponent=1)
        self.t = 0.0

    def pos(self):
        return self.start[0] + self.vel[0] * self.t, self.start[1] + self.vel[1] * self.t

    def send(self, follow_target: bool = False) -> None:
        n, e = self.pos()
        loc = ned_to_global(self.c.fw.origin, n, e, -self.alt)
        lat, lon = int(round(loc.lat_deg * 1e7)), int(round(loc.lon_deg * 1e7))
        if follow_target:
            msg = mavlink.MAVLink_follow_target_message(0, 1 | 2, lat, lon, loc.alt_amsl, [*self.vel, 0.0],
                                                        [0.0] * 3, [1.0, 0.0, 0.0, 0.0], [0.0] * 3, [0.0] * 3, 0)
        else:
            msg = mavlink.MAVLink_global_position_int_message(0, lat, lon, int(loc.alt_amsl * 1000),
                                                              int(self.alt * 1000), int(self.vel[0] * 100),
                                                              int(self.vel[1] * 100), 0, 9000)
        self.c.link.deliver(msg.pack(self.mav))

    def fly(self, seconds: float, rate_hz: float = 10.0, **kw) -> None:
        every = int(400 / rate_hz)
        for i in range(int(seconds * 400)):
            if i % every == 0:
                self.send(**kw)
            self.c.step(1)
            self.t += 1 / 400


def flying(enable: bool = True) -> Client:
    c = Client()
    c.fw.params.set("FOLL_ENABLE", int(enable))
    c.run(1.0)
    assert c.fw.arm() == (True, None) and c.fw.takeoff(10.0) == (True, None)
    c.run(8.0)
    return c


def texts(c):
    return [t for _, _, t in c.fw.events]


def test_follow_needs_foll_enable():
    c = flying(enable=False)
    assert c.fw.set_mode(23) == (False, "Set FOLL_ENABLE = 1")
    assert c.fw.mode.name == "GUIDED"


def test_follows_a_moving_lead_keeping_the_offset_it_started_with_and_faces_it():
    c = flying()
    lead = Lead(c)
    lead.fly(0.2)
    assert c.fw.set_mode(23) == (True, None)
    (n0, e0), here = lead.pos(), c.fw.est
    ofs = (here.x - n0, here.y - e0, 0.0)                                   # where we are from the lead now
    lead.fly(30.0)
    assert "N-E-D follow offset loaded" in texts(c)
    p = c.fw.params
    assert (p["FOLL_OFS_X"], p["FOLL_OFS_Y"], p["FOLL_OFS_Z"]) == pytest.approx(ofs, abs=0.05)
    e = c.fw.est
    n, east = lead.pos()
    assert e.vy == pytest.approx(3.0, abs=0.1) and abs(e.vx) < 0.1        # matching the lead's speed
    assert e.x == pytest.approx(n + ofs[0], abs=0.3)                        # the offset, north
    # ArduCopter 4.5's slow-down near the offset point (AC_Avoid::limit_velocity at half WPNAV_ACCEL) caps the
    # speed at the lead's while sqrt(2 * 1.25 * (d - 0.625)) <= 3 m/s: the follower trails by ~4.2 m
    assert east + ofs[1] - e.y == pytest.approx(4.2, abs=0.3)
    assert math.degrees(e.yaw) == pytest.approx(math.degrees(math.atan2(east - e.y, n - e.x)), abs=1.0)
    assert -e.z == pytest.approx(10.0, abs=0.1)
    assert c.fw.set_mode(4) == (True, None)                                 # leaving clears a loaded offset
    assert p["FOLL_OFS_X"] == 0.0


def test_a_silent_lead_is_no_target_after_3_s_and_the_vehicle_stops():
    c = flying()
    lead = Lead(c)
    lead.fly(0.2)
    c.fw.set_mode(23)
    lead.fly(10.0)
    assert math.hypot(c.fw.est.vx, c.fw.est.vy) > 2.5
    c.run(8.0)                                                              # no more messages
    assert math.hypot(c.fw.est.vx, c.fw.est.vy) < 0.05 and c.fw.mode.name == "FOLLOW"


def test_only_foll_sysid_is_followed_and_follow_target_is_understood():
    c = flying()
    c.fw.params.set("FOLL_SYSID", 3)
    stranger = Lead(c, sysid=2)
    stranger.fly(0.2)
    assert c.fw.set_mode(23) == (True, None)
    stranger.fly(5.0)
    assert math.hypot(c.fw.est.vx, c.fw.est.vy) < 0.05                      # not the one to follow
    lead = Lead(c, sysid=3, start=(-10.0, 10.0), vel=(2.0, 0.0))
    lead.fly(25.0, follow_target=True)
    assert c.fw.est.vx == pytest.approx(2.0, abs=0.1)
    assert c.fw.params["FOLL_SYSID"] == 3
