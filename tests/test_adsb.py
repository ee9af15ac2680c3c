"""ADS-B in (AP_ADSB) and its avoidance (AP_Avoidance, ArduCopter's actions): the list's rules, the threat
arithmetic, ADSB_VEHICLE and COLLISION on a link, and the closed loop against a head-on aircraft as
ArduCopter SITL flew it (asked 2026-12-24: the same traffic sent to the binary)."""

import math

import pytest
from mavclient import Client, mavlink

from autopilot.adsb import Adsb
from autopilot.avoidance import THREAT_HIGH, THREAT_LOW, closest_distance_radial_point
from autopilot.geo import Location, ned_to_global
from autopilot.hal import TrafficReport
from autopilot.params import ParameterRegistry
from sitl.world.traffic import Airspace, icao_of, report_of

HOME = Location(-35.363261, 149.165230, 584.0)
POSITION = 1 | 2                      # ADSB_FLAGS_VALID_COORDS | VALID_ALTITUDE
ALL = 1 | 2 | 4 | 8 | 16 | 32


def report(icao=0xABC, north=100.0, east=0.0, up=0.0, flags=ALL, tslc=0, heading=0, speed_cms=0, vv_cms=0):
    loc = ned_to_global(HOME, north, east, -up)
    return TrafficReport(icao, int(round(loc.lat_deg * 1e7)), int(round(loc.lon_deg * 1e7)),
                         int(round(loc.alt_amsl * 1000)), heading, speed_cms, vv_cms, flags, tslc)


def enabled(**values):
    p = ParameterRegistry.from_defaults()
    p.set("ADSB_TYPE", 1)
    for k, v in values.items():
        p.set(k, v)
    a = Adsb()
    a.update(p, HOME, 0, None)           # (the list is made at the first update with a type set)
    return a, p


def icaos(a):
    return sorted(v.report.icao_address for v in a.vehicles)


def test_with_adsb_type_0_nothing_is_kept():
    p = ParameterRegistry.from_defaults()
    assert p["ADSB_TYPE"] == 0 and p["AVD_ENABLE"] == 0          # ArduCopter's defaults
    a = Adsb()
    a.update(p, HOME, 0, None)
    a.handle_report(report(), 0, p)
    assert not a.enabled and a.vehicles is None and a.take_samples() == []


def test_the_list_refuses_what_ap_adsb_refuses_and_forgets_a_tracked_aircraft_that_turns_bad():
    a, p = enabled(ADSB_LIST_RADIUS=2000, ADSB_LIST_ALT=100, ADSB_ICAO_ID=0x111)
    a.handle_report(report(1, north=500.0), 0, p)
    for bad in (report(2, north=2500.0),                   # beyond ADSB_LIST_RADIUS
                report(3, up=150.0),                       # beyond ADSB_LIST_ALT
                report(0x111),                             # ourselves
                report(0x1000000),                         # not 24 bits
                report(4, flags=16),                       # neither coordinates nor altitude valid
                report(5, tslc=6),                         # last heard 6 s ago
                TrafficReport(6, 0, 0, 0, 0, 0, 0, ALL)):  # at 0, 0
        a.handle_report(bad, 0, p)
    assert icaos(a) == [1] and a.reports_ignored == 7
    a.handle_report(report(7, flags=1), 0, p)                # one of the two is enough (AP_ADSB tests any bit)
    assert icaos(a) == [1, 7]
    a.handle_report(report(1, north=2500.0), 0, p)          # the tracked one goes out of range: dropped
    assert icaos(a) == [7]


def test_a_full_list_takes_a_nearer_aircraft_in_place_of_the_farthest_and_drops_the_unheard():
    a, p = enabled(ADSB_LIST_MAX=3)
    for i, north in enumerate((100.0, 900.0, 300.0)):
        a.handle_report(report(10 + i, north=north), 0, p)
    a.handle_report(report(20, north=1500.0), 0, p)         # farther than all: not kept
    assert icaos(a) == [10, 11, 12]
    a.handle_report(report(21, north=200.0), 0, p)          # nearer than the farthest (11, 900 m): replaces it
    assert icaos(a) == [10, 12, 21]
    a.handle_report(report(10, north=110.0), 3_000_000, p)  # heard again later
    a.update(p, HOME, 5_500_000, None)                      # 12 and 21 unheard for 5.5 s, 10 for 2.5 s
    assert icaos(a) == [10]


def test_changing_adsb_list_max_remakes_the_list():
    a, p = enabled()
    a.handle_report(report(1), 0, p)
    p.set("ADSB_LIST_MAX", 5)
    a.update(p, HOME, 100_000, None)
    assert a.vehicles is None                               # freed, made again at the next update
    a.update(p, HOME, 200_000, None)
    assert a.vehicles == [] and a.list_size == 5


@pytest.mark.parametrize("w, p, expected", [
    ((10.0, 0.0), (5.0, 3.0), 3.0),          # beside the segment
    ((10.0, 0.0), (-4.0, 3.0), 5.0),         # behind its start: the distance to the origin
    ((10.0, 0.0), (13.0, 4.0), 5.0),         # past its end
    ((0.0, 0.0), (3.0, 4.0), 5.0),           # no relative motion
])
def test_closest_distance_between_the_radial_and_a_point(w, p, expected):
    assert closest_distance_radial_point(w, p) == pytest.approx(expected)


# --- on a link, in the loop ------------------------------------------------------------------------------
class Intruder:
    """An aircraft ``north0`` m north of home at ``up`` m, flying south at ``speed`` m/s, sent once a second of
    simulated time as ADSB_VEHICLE from a traffic receiver (system 200) on the vehicle's link."""

    def __init__(self, c: Client, north0=150.0, up=20.0, speed=10.0):
        self.c, self.north0, self.up, self.speed = c, north0, up, speed
        self.mav = mavlink.MAVLink(None, srcSystem=200, srcComponent=156)
        self.t = 0.0

    def send(self) -> None:
        loc = ned_to_global(self.c.fw.origin, self.north0 - self.speed * self.t, 0.0, -self.up)
        msg = mavlink.MAVLink_adsb_vehicle_message(
            0xABCDEF, int(round(loc.lat_deg * 1e7)), int(round(loc.lon_deg * 1e7)), 1, int(loc.alt_amsl * 1000),
            18000, int(self.speed * 100), 0, b"FAKE1", 1, 0, ALL, 1200)
        self.c.link.deliver(msg.pack(self.mav))

    def fly(self, seconds: float) -> None:
        for i in range(int(seconds * 400)):
            if i % 400 == 0:
                self.send()
            self.c.step(1)
            self.t += 1 / 400


def at_20m(**params) -> Client:
    c = Client()
    for k, v in params.items():
        c.fw.params.set(k, v)
    c.run(1.0)
    assert c.fw.arm() == (True, None) and c.fw.takeoff(20.0) == (True, None)
    c.run(12.0)
    assert -c.h.vehicle.state.z == pytest.approx(20.0, abs=0.5)
    return c


def collisions(c):
    return c.of_type("COLLISION")


def test_with_the_defaults_adsb_vehicle_is_ignored_and_nothing_reported():
    c = at_20m()
    Intruder(c).fly(5.0)
    assert c.fw.adsb.vehicles is None and collisions(c) == [] and c.fw.mode.name == "GUIDED"


def test_a_head_on_aircraft_is_reported_once_a_second_as_arducopter_reports_it():
    """AVD_F_ACTION 1 (report): COLLISION once a second (ArduCopter SITL: every 1.0-1.3 s), threat HIGH, no
    action; the time to the closest approach counts down from 150 m / 10 m/s = 15 s, the separation is the
    vertical one now, the horizontal approach is ~0 (the aircraft flies over home)."""
    c = at_20m(ADSB_TYPE=1, AVD_ENABLE=1, AVD_F_ACTION=1)
    Intruder(c).fly(6.0)
    got = collisions(c)
    assert 5 <= len(got) <= 6
    first = got[0]
    assert (first.id, first.src, first.action, first.threat_level) == (0xABCDEF, 0, 0, THREAT_HIGH)
    assert first.time_to_minimum_delta == pytest.approx(15.0, abs=0.3)
    assert first.horizontal_minimum_delta < 1.0 and first.altitude_minimum_delta < 1.0
    assert [round(m.time_to_minimum_delta) for m in got[:5]] == [15, 14, 13, 12, 11]
    assert c.fw.mode.name == "GUIDED"


def test_climb_or_descend_flies_avoid_adsb_up_until_the_threat_falls_then_rtl_as_arducopter_did():
    """The binary, the same aircraft (AVD_F_ACTION 2): AVOID_ADSB at the first report, climbing (it was above
    the aircraft) at WPNAV_SPEED_UP; the threat HIGH until the aircraft is 100 m past (AVD_F_DIST_XY), LOW
    then, and 2 s later AVD_F_RCVRY's RTL; it had climbed ~60 m above the aircraft by then."""
    c = at_20m(ADSB_TYPE=1, AVD_ENABLE=1, AVD_F_ACTION=2)
    intruder = Intruder(c, up=19.5)
    intruder.fly(1.0)
    assert c.fw.mode.name == "AVOID_ADSB" and c.fw.mode_reason == 14
    intruder.fly(10.0)
    assert c.h.vehicle.state.vz == pytest.approx(-2.5, abs=0.2)          # climbing at WPNAV_SPEED_UP
    modes = []
    while c.fw.mode.name == "AVOID_ADSB" and intruder.t < 40.0:
        intruder.fly(0.5)
        modes.append(c.fw.mode.name)
    assert c.fw.mode.name == "RTL"
    highs = [m for m in collisions(c) if m.threat_level == THREAT_HIGH]
    lows = [m for m in collisions(c) if m.threat_level == THREAT_LOW]
    assert highs[-1].horizontal_minimum_delta < 100.0 <= lows[0].horizontal_minimum_delta
    assert 23.0 < intruder.t < 28.0                         # (ArduCopter SITL: 25 s after the first report)
    assert 50.0 < -c.h.vehicle.state.z - 19.5 < 70.0


def test_moving_horizontally_flies_away_from_the_aircrafts_path():
    c = at_20m(ADSB_TYPE=1, AVD_ENABLE=1, AVD_F_ACTION=3)
    intruder = Intruder(c, north0=150.0)
    intruder.fly(6.0)
    assert c.fw.mode.name == "AVOID_ADSB"
    s = c.h.vehicle.state
    assert abs(s.z + 20.0) < 1.0                             # level
    assert math.hypot(s.vx, s.vy) > 3.0                      # moving away at the waypoint speed


# --- between the vehicles of a swarm ---------------------------------------------------------------------
def test_each_vehicle_hears_the_others_reports_once_and_not_its_own():
    space = Airspace()
    receivers = [space.receiver(i) for i in range(3)]
    assert all(r.reports() == [] for r in receivers)         # nothing broadcast yet
    space.broadcast([report_of(i, HOME, (10.0 * i, 0.0, -5.0), (0.0, 2.0, -1.0)) for i in range(3)])
    heard = [sorted(r.icao_address for r in rx.reports()) for rx in receivers]
    assert heard == [[icao_of(1), icao_of(2)], [icao_of(0), icao_of(2)], [icao_of(0), icao_of(1)]]
    assert all(r.reports() == [] for r in receivers)         # once
    r = report_of(1, HOME, (10.0, 0.0, -5.0), (0.0, 2.0, -1.0))
    assert (r.heading_cdeg, r.hor_velocity_cms, r.ver_velocity_cms) == (9000, 200, 100)
    assert r.altitude_mm == 589_000 and r.callsign == "XQ0001"


def test_two_vehicles_of_a_swarm_flying_at_each_other_both_avoid_with_avd_enable():
    from sitl import Swarm
    params = {"ADSB_TYPE": 1, "AVD_ENABLE": 1, "AVD_F_ACTION": 2}
    with Swarm(2, spacing_m=200.0, params=params) as swarm:
        for sim in swarm:
            sim.run(2.0, until=lambda s: s.firmware.ekf_ready)
            sim.set_mode("GUIDED")
            sim.arm()
            sim.takeoff(20.0)
        swarm.run(15.0)
        assert [sim.firmware.avoidance.current_threat_level() for sim in swarm] == [THREAT_LOW, THREAT_LOW]
        swarm[0].goto(0.0, 250.0, -20.0)                     # east, towards the other
        swarm[1].goto(0.0, -50.0, -20.0)                     # west, towards the first
        swarm.run(3.0)
        assert [sim.firmware.mode.name for sim in swarm] == ["AVOID_ADSB", "AVOID_ADSB"]
        assert [sim.firmware.adsb.vehicles[0].report.icao_address for sim in swarm] == [icao_of(1), icao_of(0)]


def test_a_swarm_with_the_defaults_hears_nothing():
    from sitl import Swarm
    with Swarm(2, spacing_m=50.0) as swarm:
        swarm.run(3.0)
        assert all(sim.firmware.adsb.vehicles is None and sim.firmware.avoidance.idle() for sim in swarm)
        assert swarm.airspace.broadcasts == 3 and len(swarm.airspace.reports) == 2


def test_adsb_vehicle_at_the_edges_of_its_fields_changes_nothing_it_should_not():
    """Every field at its type's limits, a flood of addresses: the list keeps at most ADSB_LIST_MAX, nothing
    raises, and an aircraft beyond the world is not one to avoid (the vehicle keeps its mode)."""
    c = at_20m(ADSB_TYPE=1, AVD_ENABLE=1, AVD_F_ACTION=2, ADSB_LIST_RADIUS=0)
    mav = mavlink.MAVLink(None, srcSystem=200, srcComponent=156)
    edges = [(0x7FFFFFFF, 0x7FFFFFFF, 0x7FFFFFFF), (-0x80000000, -0x80000000, -0x80000000), (900_000_000, 0, 0)]
    for i in range(300):
        lat, lon, alt = edges[i % 3]
        msg = mavlink.MAVLink_adsb_vehicle_message(i, lat, lon, 255, alt, 65535, 65535, -32768 if i % 2 else 32767,
                                                   b"\xff" * 9, 255, 0, 0xFFFF, 65535)
        c.link.deliver(msg.pack(mav))
        c.step(1)
    c.run(2.0)
    assert len(c.fw.adsb.vehicles) == c.fw.params["ADSB_LIST_MAX"] == 25
    assert c.fw.mode.name == "GUIDED" and c.fw.armed
    assert -c.h.vehicle.state.z == pytest.approx(20.0, abs=0.5)
