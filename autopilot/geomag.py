"""The earth's magnetic field at a place: the World Magnetic Model (WMM-2025, through the maintained
``pygeomag`` port of NOAA's reference code), as ArduPilot's AP_Declination serves both sides of SITL --
the simulated compass (the field the world's magnetometer measures) and the firmware (the declination its
heading is referred to, COMPASS_DEC's automatic value).

The model is evaluated for :data:`MODEL_EPOCH`, fixed as ArduPilot's tables are fixed per release, so a
flight does not depend on the day it is run.
"""

from __future__ import annotations

import functools
import math

from pygeomag import GeoMag

MODEL_EPOCH = 2026.0        # the decimal year the field is evaluated for
NT_PER_GAUSS = 1.0e5


@functools.lru_cache(maxsize=1)
def _model() -> GeoMag:
    return GeoMag()              # (pygeomag's bundled WMM-2025 coefficients, valid 2025.0-2030.0)


@functools.lru_cache(maxsize=64)
def earth_field(lat_deg: float, lon_deg: float, alt_amsl_m: float) -> tuple[float, float, float, float]:
    """The field NED [gauss] and the declination [rad] (east of true north positive) at a place."""
    r = _model().calculate(glat=lat_deg, glon=lon_deg, alt=max(-1.0, min(850.0, alt_amsl_m * 1e-3)),
                           time=MODEL_EPOCH)
    return r.x / NT_PER_GAUSS, r.y / NT_PER_GAUSS, r.z / NT_PER_GAUSS, math.radians(r.d)
