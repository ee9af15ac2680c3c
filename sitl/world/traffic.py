"""ADS-B between the vehicles of a swarm: each one's ADS-B out, heard by the others' receivers.

Every :data:`BROADCAST_US` of simulated time the swarm broadcasts each vehicle's position and velocity
(:func:`report_of`, from the world's truth -- the GNSS fix a transponder sends is within a metre of it) as
one ADS-B report; each vehicle's receiver (:class:`AirspaceReceiver`, the firmware's
:class:`autopilot.hal.TrafficReceiver`) hears every report of the last broadcast but its own, once.  The
firmware keeps them only with ADSB_TYPE set (ArduCopter's default 0 hears nothing), and avoids them with
AVD_ENABLE (:mod:`autopilot.adsb`, :mod:`autopilot.avoidance`).  Vehicle i's ICAO address is
``ICAO_BASE + i`` (its instance), its callsign ``XQ`` and the instance.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Any

from autopilot.geo import Location, ned_to_lla
from autopilot.hal import (
    ADSB_SIMULATED,
    ADSB_VALID_ALTITUDE,
    ADSB_VALID_CALLSIGN,
    ADSB_VALID_COORDS,
    ADSB_VALID_HEADING,
    ADSB_VALID_SQUAWK,
    ADSB_VALID_VELOCITY,
    TrafficReport,
)

BROADCAST_US = 1_000_000          # each vehicle's ADS-B out, once a second of simulated time
ICAO_BASE = 0xA00000              # vehicle i's ICAO address: ICAO_BASE + i
FLAGS = (ADSB_VALID_COORDS | ADSB_VALID_ALTITUDE | ADSB_VALID_HEADING | ADSB_VALID_VELOCITY | ADSB_VALID_CALLSIGN
         | ADSB_VALID_SQUAWK | ADSB_SIMULATED)
ALTITUDE_GEOMETRIC, EMITTER_UAV, SQUAWK_VFR = 1, 14, 1200


def icao_of(instance: int) -> int:
    return (ICAO_BASE + instance) & 0xFFFFFF


def report_of(instance: int, origin: Location, pos_ned: tuple[float, float, float],
              vel_ned: tuple[float, float, float]) -> TrafficReport:
    """Vehicle ``instance``'s ADS-B report: at ``pos_ned`` from ``origin`` [m], moving at ``vel_ned`` [m/s]."""
    lat, lon, alt = ned_to_lla(origin.lat_deg, origin.lon_deg, origin.alt_amsl, *pos_ned)
    vn, ve, vd = vel_ned
    heading = int(round(math.degrees(math.atan2(ve, vn)) * 100.0)) % 36000
    return TrafficReport(
        icao_of(instance), int(round(lat * 1e7)), int(round(lon * 1e7)), int(round(alt * 1000.0)), heading,
        max(0, min(65535, int(round(math.hypot(vn, ve) * 100.0)))), max(-32768, min(32767, int(round(-vd * 100.0)))),
        FLAGS, 0, ALTITUDE_GEOMETRIC, f"XQ{instance:04d}"[:8], EMITTER_UAV, SQUAWK_VFR)


class Airspace:
    """The last broadcast of the swarm's reports."""

    def __init__(self) -> None:
        self.reports: list[TrafficReport] = []
        self.broadcasts = 0

    def broadcast(self, reports: list[TrafficReport]) -> None:
        self.reports = reports
        self.broadcasts += 1

    def broadcast_states(self, vehicles: Iterable[tuple[int, Location, Any]]) -> None:
        """Each (instance, origin, state -- x, y, z, vx, vy, vz NED from the origin) as its report."""
        self.broadcast([report_of(i, origin, (s.x, s.y, s.z), (s.vx, s.vy, s.vz)) for i, origin, s in vehicles])

    def receiver(self, instance: int) -> AirspaceReceiver:
        return AirspaceReceiver(self, icao_of(instance))


class AirspaceReceiver:
    """One vehicle's ADS-B receiver: the reports of each broadcast but its own, once."""

    def __init__(self, airspace: Airspace, own_icao: int) -> None:
        self.airspace = airspace
        self.own_icao = own_icao
        self._heard = airspace.broadcasts

    def reports(self) -> list[TrafficReport]:
        space = self.airspace
        if self._heard == space.broadcasts:
            return []
        self._heard = space.broadcasts
        own = self.own_icao
        return [r for r in space.reports if r.icao_address != own]
