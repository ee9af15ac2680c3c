"""What firmware the vehicle says it is: ArduCopter 4.5.0, the behaviour emulated (AP_FWVersion)."""

from __future__ import annotations

from autopilot.params import ParamSource

#: AUTOPILOT_VERSION's flight_sw_version: 4.5.0, FIRMWARE_VERSION_TYPE_OFFICIAL (255)
FLIGHT_SW_VERSION = (4 << 24) | (5 << 16) | (0 << 8) | 255
FW_STRING = "ArduCopter V4.5.0 (xquad-sitl)"      # the banner's first line, as AP_FWVersion's fw_string


def banner(params: ParamSource) -> list[str]:
    """The texts of ArduCopter's send_banner (and a log's first MSG records): the firmware and the frame."""
    return [FW_STRING, f"Frame: QUAD/{'X' if params['FRAME_TYPE'] == 1 else 'PLUS'}"]
