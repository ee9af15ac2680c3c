"""AVOID_ADSB (19): ArduCopter's ModeAvoidADSB, GUIDED's controller driven by AP_Avoidance's velocity
requests.  No ADS-B traffic is simulated, so nothing requests a velocity: entered from a ground station
(as ArduCopter allows) it holds where it is, and the ground station's GUIDED targets are refused as in any
mode that is not GUIDED.
"""

from __future__ import annotations

from autopilot.modes.guided import Guided
from autopilot.modes.numbers import ModeNumber


class AvoidADSB(Guided):
    number = ModeNumber.AVOID_ADSB
    accepts_position_targets = False   # its own targets, not the ground station's
