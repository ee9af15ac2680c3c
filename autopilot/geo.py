"""Local NED <-> global (WGS-84 latitude/longitude) on a local tangent plane.

Local NED (0, 0, 0) is the EKF origin: where the vehicle booted, on the ground (home starts there;
DO_SET_HOME and arming move home, never the origin).  Offsets use ArduPilot's flat-earth scaling
(``Location::offset``, LOCATION_SCALING_FACTOR): metres per degree of latitude from the WGS-84
equatorial radius, longitude scaled by cos(lat) of the origin.  Good to a few centimetres within tens of
kilometres.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

EARTH_RADIUS = 6378137.0                              # [m] WGS-84 equatorial radius
LAT_M_PER_DEG = EARTH_RADIUS * math.pi / 180.0        # [m/deg] (ArduPilot's LOCATION_SCALING_FACTOR ~ 111318.84)


def latlng_valid(lat_deg: float, lon_deg: float) -> bool:
    """AP_Common's check_latlng: a latitude within -90..90 and a longitude within -180..180 degrees (NaN:
    neither)."""
    return -90.0 <= lat_deg <= 90.0 and -180.0 <= lon_deg <= 180.0


@dataclass(frozen=True, slots=True)
class Location:
    lat_deg: float
    lon_deg: float
    alt_amsl: float        # [m] above mean sea level

    def __post_init__(self) -> None:
        if not (math.isfinite(self.lat_deg) and -90.0 <= self.lat_deg <= 90.0):
            raise ValueError(f"latitude must be within -90..90 degrees, got {self.lat_deg!r}")
        if not (math.isfinite(self.lon_deg) and -180.0 <= self.lon_deg <= 180.0):
            raise ValueError(f"longitude must be within -180..180 degrees, got {self.lon_deg!r}")
        if not (math.isfinite(self.alt_amsl) and -1000.0 <= self.alt_amsl <= 100000.0):
            raise ValueError(f"altitude must be within -1000..100000 m AMSL, got {self.alt_amsl!r}")


def lon_scale(lat_deg: float) -> float:
    """Longitude's metres per degree over latitude's, at ``lat_deg`` (never below 0.01, near a pole)."""
    scale = math.cos(math.radians(lat_deg))
    return 0.01 if 0.01 > scale else scale


def ned_to_lla(lat0: float, lon0: float, alt0: float, north: float, east: float,
               down: float) -> tuple[float, float, float]:
    """(latitude, longitude [deg], altitude AMSL [m]) ``(north, east, down)`` metres from the origin at
    ``lat0, lon0, alt0``, within the range a :class:`Location` holds (a point beyond it -- a vehicle flung out of
    the world by SIM_SHOVE_* -- is given at its edge; a NaN altitude as 0): the arithmetic of
    :func:`ned_to_global`, plain numbers in and out, which the flight core's telemetry compiles too."""
    lat = lat0 + north / LAT_M_PER_DEG
    lon = lon0 + east / (LAT_M_PER_DEG * lon_scale(lat0))
    lon = (lon + 180.0) % 360.0 - 180.0
    alt = alt0 - down
    lat = lat if lat < 90.0 else 90.0
    lat = lat if lat > -90.0 else -90.0
    if alt == alt:
        alt = alt if alt < 100000.0 else 100000.0
        alt = alt if alt > -1000.0 else -1000.0
    else:
        alt = 0.0
    return lat, lon, alt


def ned_to_global(origin: Location, north: float, east: float, down: float) -> Location:
    """The location ``(north, east, down)`` metres from ``origin`` (:func:`ned_to_lla`)."""
    return Location(*ned_to_lla(origin.lat_deg, origin.lon_deg, origin.alt_amsl, north, east, down))


def global_to_ned(origin: Location, lat_deg: float, lon_deg: float, alt_amsl: float) -> tuple[float, float, float]:
    """NED offset [m] of a location from ``origin``."""
    dlon = (lon_deg - origin.lon_deg + 180.0) % 360.0 - 180.0
    north = (lat_deg - origin.lat_deg) * LAT_M_PER_DEG
    east = dlon * LAT_M_PER_DEG * lon_scale(origin.lat_deg)
    return north, east, origin.alt_amsl - alt_amsl


def distance_ne(lat1: float, lon1: float, lat2: float, lon2: float) -> tuple[float, float]:
    """(north, east) [m] from the first point to the second: Location::get_distance_NE's flat earth (the
    longitude scaled at the mean of the two latitudes)."""
    dlon = (lon2 - lon1 + 180.0) % 360.0 - 180.0
    return (lat2 - lat1) * LAT_M_PER_DEG, dlon * LAT_M_PER_DEG * lon_scale((lat1 + lat2) * 0.5)


def distance_m(lat1: float, lon1: float, lat2: float, lon2: float) -> float:
    """Horizontal distance [m] between two points (Location::get_distance)."""
    north, east = distance_ne(lat1, lon1, lat2, lon2)
    return math.hypot(north, east)
