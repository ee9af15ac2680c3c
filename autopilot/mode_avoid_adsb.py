"""AVOID_ADSB (19): ArduCopter's ModeAvoidADSB, GUIDED's controller driven by AP_Avoidance's velocity
requests.  No ADS-B traffic is simulated, so nothing requests a velocity: entered from a ground station
(as ArduCopter allows) it holds where it is, and the ground station's GUIDED targets are refused as in any
mode that is not GUIDED.
"""

from __future__ import annotations

from autopilot.modes import Guided


class AvoidADSB(Guided):
    number, name = 19, "AVOID_ADSB"
