"""The ISA troposphere (AP_Baro's SimpleAtmosphere), for both sides as AP_Baro serves ArduPilot's SITL: the
world's barometer makes its pressure from an altitude (:func:`isa_pressure`), the firmware's height comes
back from pressures (:func:`baro_altitude`).  Plain functions, compiled into the flight core."""

from __future__ import annotations

SEA_LEVEL_PA = 101325.0


def isa_pressure(alt_amsl: float) -> float:
    """Static pressure [Pa] at ``alt_amsl`` [m] (0 above the model's 44 km)."""
    x = 1.0 - 2.25577e-5 * alt_amsl
    p: float = SEA_LEVEL_PA * (x if x > 0.0 else 0.0) ** 5.25588
    return p


def isa_temperature(alt_amsl: float) -> float:
    """Static temperature [degC] at ``alt_amsl`` [m]."""
    return 15.0 - 0.0065 * alt_amsl


def baro_altitude(pressure: float, reference: float) -> float:
    """The altitude [m] of ``pressure`` above ``reference`` [Pa] (AP_Baro::get_altitude_difference)."""
    h: float = (1.0 - (pressure / SEA_LEVEL_PA) ** 0.190263) / 2.25577e-5 - \
        (1.0 - (reference / SEA_LEVEL_PA) ** 0.190263) / 2.25577e-5
    return h
