"""Telemetry message builders, one per message, from the firmware's state.

Every time stamp follows simulated time (``time_boot_ms`` from the firmware's
clock), so what clients measure does not depend on the speed-up.
"""

from __future__ import annotations

import math

from autopilot.interfaces import VehicleView
from autopilot.mavlink import streamed
from autopilot.mavlink.codec import Message, mavlink
from autopilot.version import FLIGHT_SW_VERSION

#: AUTOPILOT_VERSION capability bits that are true of this firmware
CAPABILITIES = (mavlink.MAV_PROTOCOL_CAPABILITY_MISSION_FLOAT | mavlink.MAV_PROTOCOL_CAPABILITY_MISSION_INT
                | mavlink.MAV_PROTOCOL_CAPABILITY_MISSION_FENCE | mavlink.MAV_PROTOCOL_CAPABILITY_MISSION_RALLY
                | mavlink.MAV_PROTOCOL_CAPABILITY_PARAM_FLOAT | mavlink.MAV_PROTOCOL_CAPABILITY_COMMAND_INT
                | mavlink.MAV_PROTOCOL_CAPABILITY_SET_ATTITUDE_TARGET
                | mavlink.MAV_PROTOCOL_CAPABILITY_SET_POSITION_TARGET_LOCAL_NED
                | mavlink.MAV_PROTOCOL_CAPABILITY_SET_POSITION_TARGET_GLOBAL_INT
                | mavlink.MAV_PROTOCOL_CAPABILITY_MAVLINK2 | mavlink.MAV_PROTOCOL_CAPABILITY_FTP
                | mavlink.MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_C_CAST)


def _boot_ms(fw: VehicleView) -> int:
    return (fw.time_us // 1000) & 0xFFFFFFFF


def _cdeg(rad: float) -> int:
    return int(round(math.degrees(rad) * 100.0)) % 36000


def msg_HEARTBEAT(fw: VehicleView) -> Message:
    return streamed.build_message(streamed.HEARTBEAT, fw)


def msg_SYS_STATUS(fw: VehicleView) -> Message:
    return streamed.build_message(streamed.SYS_STATUS, fw)


def msg_FENCE_STATUS(fw: VehicleView) -> Message:
    """Only while the fence is enabled (None: nothing to send), as ArduCopter."""
    return streamed.build_message(streamed.FENCE_STATUS, fw)


def msg_EXTENDED_SYS_STATE(fw: VehicleView) -> Message:
    return streamed.build_message(streamed.EXTENDED_SYS_STATE, fw)


def msg_BATTERY_STATUS(fw: VehicleView) -> Message:
    return streamed.build_message(streamed.BATTERY_STATUS, fw)


def msg_EKF_STATUS_REPORT(fw: VehicleView) -> Message:
    return streamed.build_message(streamed.EKF_STATUS_REPORT, fw)


def msg_MISSION_CURRENT(fw: VehicleView) -> Message:
    return streamed.build_message(streamed.MISSION_CURRENT, fw)


def msg_TERRAIN_REPORT(fw: VehicleView) -> Message:
    return streamed.build_message(streamed.TERRAIN_REPORT, fw)


def msg_AUTOPILOT_VERSION(fw: VehicleView) -> Message:
    return mavlink.MAVLink_autopilot_version_message(
        CAPABILITIES, FLIGHT_SW_VERSION, 0, 0, 0, [0] * 8, [0] * 8, [0] * 8, 0, 0, fw.sysid, [0] * 18)


def msg_STATUSTEXT(severity: int, text: str, text_id: int = 0) -> list[Message]:
    """STATUSTEXT; a text longer than 50 characters goes out in MAVLink 2 chunks (``id``, ``chunk_seq``),
    as ArduPilot sends them, ``text_id`` (non-zero) tying the chunks together."""
    data = text.encode("ascii", "replace")
    if len(data) <= 50:
        return [mavlink.MAVLink_statustext_message(severity, data, 0, 0)]
    chunks = [data[i:i + 50] for i in range(0, len(data), 50)]
    return [mavlink.MAVLink_statustext_message(severity, chunk, text_id, seq) for seq, chunk in enumerate(chunks)]


# --- the streamed messages: built by autopilot.mavlink.streamed (the flight core packs them as they fall due) ---
def msg_SYSTEM_TIME(fw: VehicleView) -> Message:
    return streamed.build_message(streamed.SYSTEM_TIME, fw)


def msg_ATTITUDE(fw: VehicleView) -> Message:
    return streamed.build_message(streamed.ATTITUDE, fw)


def msg_ATTITUDE_QUATERNION(fw: VehicleView) -> Message:
    return streamed.build_message(streamed.ATTITUDE_QUATERNION, fw)


def msg_LOCAL_POSITION_NED(fw: VehicleView) -> Message:
    return streamed.build_message(streamed.LOCAL_POSITION_NED, fw)


def msg_GLOBAL_POSITION_INT(fw: VehicleView) -> Message:
    return streamed.build_message(streamed.GLOBAL_POSITION_INT, fw)


def msg_GPS_RAW_INT(fw: VehicleView) -> Message:
    return streamed.build_message(streamed.GPS_RAW_INT, fw)


def msg_VFR_HUD(fw: VehicleView) -> Message:
    return streamed.build_message(streamed.VFR_HUD, fw)


def msg_HOME_POSITION(fw: VehicleView) -> Message:
    return streamed.build_message(streamed.HOME_POSITION, fw)


def msg_SERVO_OUTPUT_RAW(fw: VehicleView) -> Message:
    return streamed.build_message(streamed.SERVO_OUTPUT_RAW, fw)


def msg_AHRS2(fw: VehicleView) -> Message:
    return streamed.build_message(streamed.AHRS2, fw)


def msg_SIMSTATE(fw: VehicleView) -> Message:
    return streamed.build_message(streamed.SIMSTATE, fw)


def msg_POSITION_TARGET_LOCAL_NED(fw: VehicleView) -> Message:
    return streamed.build_message(streamed.POSITION_TARGET_LOCAL_NED, fw)


def msg_POSITION_TARGET_GLOBAL_INT(fw: VehicleView) -> Message:
    return streamed.build_message(streamed.POSITION_TARGET_GLOBAL_INT, fw)


def msg_NAV_CONTROLLER_OUTPUT(fw: VehicleView) -> Message:
    return streamed.build_message(streamed.NAV_CONTROLLER_OUTPUT, fw)


def msg_HIGHRES_IMU(fw: VehicleView) -> Message:
    return streamed.build_message(streamed.HIGHRES_IMU, fw)


def msg_RAW_IMU(fw: VehicleView) -> Message:
    return streamed.build_message(streamed.RAW_IMU, fw)


def msg_SCALED_PRESSURE(fw: VehicleView) -> Message:
    return streamed.build_message(streamed.SCALED_PRESSURE, fw)


def msg_POWER_STATUS(fw: VehicleView) -> Message:
    return streamed.build_message(streamed.POWER_STATUS, fw)


def msg_MEMINFO(fw: VehicleView) -> Message:
    return streamed.build_message(streamed.MEMINFO, fw)


def msg_RC_CHANNELS(fw: VehicleView) -> Message:
    return streamed.build_message(streamed.RC_CHANNELS, fw)


def msg_RC_CHANNELS_RAW(fw: VehicleView) -> Message:
    return streamed.build_message(streamed.RC_CHANNELS_RAW, fw)


def msg_VIBRATION(fw: VehicleView) -> Message:
    return streamed.build_message(streamed.VIBRATION, fw)


def msg_SCALED_IMU(fw: VehicleView) -> Message:
    return streamed.build_message(streamed.SCALED_IMU, fw)


#: message id -> builder, for streams and MAV_CMD_REQUEST_MESSAGE
BUILDERS = {getattr(mavlink, "MAVLINK_MSG_ID_" + name[4:]): fn
            for name, fn in list(globals().items()) if name.startswith("msg_") and name != "msg_STATUSTEXT"}
