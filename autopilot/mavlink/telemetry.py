"""Telemetry message builders, one per message, from the firmware's state.

Every time stamp follows simulated time (``time_boot_ms`` from the firmware's
clock), so what clients measure does not depend on the speed-up.
"""

from __future__ import annotations

import math

from autopilot.fence import ALT_MAX, ALT_MIN, CIRCLE, POLYGON
from autopilot.fields import saturate
from autopilot.interfaces import VehicleView
from autopilot.mavlink import streamed
from autopilot.mavlink.codec import Message, mavlink
from autopilot.mavlink.terrain import terrain_report
from autopilot.version import FLIGHT_SW_VERSION

# MAV_SYS_STATUS_SENSOR bits
S_GYRO, S_ACCEL, S_MAG, S_BARO, S_GPS = 1, 2, 4, 8, 32
S_RATE_CTRL, S_ATT_CTRL, S_YAW_CTRL, S_Z_CTRL, S_XY_CTRL, S_MOTORS = 0x400, 0x800, 0x1000, 0x2000, 0x4000, 0x8000
S_GEOFENCE, S_AHRS, S_BATTERY, S_PREARM = 0x100000, 0x200000, 0x2000000, 0x10000000
SENSORS_PRESENT = (S_GYRO | S_ACCEL | S_MAG | S_BARO | S_GPS | S_RATE_CTRL | S_ATT_CTRL | S_YAW_CTRL | S_Z_CTRL
                   | S_XY_CTRL | S_MOTORS | S_GEOFENCE | S_AHRS | S_BATTERY | S_PREARM)
SENSORS_ENABLED = SENSORS_PRESENT & ~S_GEOFENCE      # the geofence bits follow the fence (msg_SYS_STATUS)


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


def base_mode(fw: VehicleView) -> int:
    m = mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | mavlink.MAV_MODE_FLAG_STABILIZE_ENABLED \
        | mavlink.MAV_MODE_FLAG_MANUAL_INPUT_ENABLED
    if fw.mode.is_autopilot:
        m |= mavlink.MAV_MODE_FLAG_GUIDED_ENABLED
    if fw.motors_armed():
        m |= mavlink.MAV_MODE_FLAG_SAFETY_ARMED
    return int(m)


def system_status(fw: VehicleView) -> int:
    if not fw.ekf_ready:
        return int(mavlink.MAV_STATE_BOOT)
    return int(mavlink.MAV_STATE_ACTIVE if fw.armed else mavlink.MAV_STATE_STANDBY)


def msg_HEARTBEAT(fw: VehicleView) -> Message:
    return mavlink.MAVLink_heartbeat_message(mavlink.MAV_TYPE_QUADROTOR, mavlink.MAV_AUTOPILOT_ARDUPILOTMEGA,
                                             base_mode(fw), fw.mode.number, system_status(fw), 3)


def msg_SYS_STATUS(fw: VehicleView) -> Message:
    health = SENSORS_PRESENT & ~S_PREARM
    enabled = SENSORS_ENABLED
    if not fw.ekf_ready:
        health &= ~S_AHRS
    status = fw.est.status
    if not status.baro_healthy():
        health &= ~S_BARO
    fix = status.gps()
    if fix is None or fix.fix_type < 3:
        health &= ~S_GPS
    if fw.armed or fw.prearm_failure() is None:      # (AP_Arming_Copter::run_pre_arm_checks passes when armed)
        health |= S_PREARM
    # geofence: always present (as MAVProxy expects; it reads a missing bit as a breach), enabled when it is
    # on and acts, unhealthy while breached
    fence = fw.fence
    if fence.enabled and fence.present() and fence.action != 0:
        enabled |= S_GEOFENCE
    if fence.breaches:
        health &= ~S_GEOFENCE
    b = fw.battery
    if b.failsafe:
        health &= ~S_BATTERY
    return mavlink.MAVLink_sys_status_message(
        SENSORS_PRESENT, enabled, health, 150, saturate(b.voltage * 1000, 16, signed=False),
        saturate(b.current * 100, 16), saturate(b.remaining_fraction(fw.params) * 100, 8), 0, 0, 0, 0, 0, 0)


def msg_FENCE_STATUS(fw: VehicleView) -> Message:
    """Only while the fence is enabled (None: nothing to send), as ArduCopter."""
    fence = fw.fence
    if not fence.enabled:
        return None
    kind = mavlink.FENCE_BREACH_NONE
    if fence.breaches & ALT_MIN:
        kind = mavlink.FENCE_BREACH_MINALT
    if fence.breaches & ALT_MAX:
        kind = mavlink.FENCE_BREACH_MAXALT
    if fence.breaches & (CIRCLE | POLYGON):
        kind = mavlink.FENCE_BREACH_BOUNDARY
    return mavlink.MAVLink_fence_status_message(int(fence.breaches != 0), fence.breach_count, kind,
                                                fence.breach_time_us // 1000 & 0xFFFFFFFF,
                                                mavlink.FENCE_MITIGATE_NONE)


def msg_EXTENDED_SYS_STATE(fw: VehicleView) -> Message:
    return mavlink.MAVLink_extended_sys_state_message(mavlink.MAV_VTOL_STATE_UNDEFINED, fw.landed_state())


CHARGE_STATES = (mavlink.MAV_BATTERY_CHARGE_STATE_OK, mavlink.MAV_BATTERY_CHARGE_STATE_LOW,
                 mavlink.MAV_BATTERY_CHARGE_STATE_CRITICAL)


def msg_BATTERY_STATUS(fw: VehicleView) -> Message:
    b = fw.battery
    count = int(fw.params["BATT_CELLS"])
    # no cells to share it: the pack's voltage in the first, as ArduPilot's default
    cells, millivolts = (min(count, 10), b.voltage * 1000 / count) if count >= 1 else (1, b.voltage * 1000)
    per_cell = min(65534, saturate(millivolts, 16, signed=False))
    voltages = [per_cell] * cells + [65535] * (10 - cells)
    return mavlink.MAVLink_battery_status_message(
        0, mavlink.MAV_BATTERY_FUNCTION_ALL, mavlink.MAV_BATTERY_TYPE_LIPO, 32767, voltages,
        saturate(b.current * 100, 16), saturate(b.consumed_mah, 32), -1,
        saturate(b.remaining_fraction(fw.params) * 100, 8),
        0, CHARGE_STATES[b.failsafe], [0, 0, 0, 0], 0, 0)


def msg_EKF_STATUS_REPORT(fw: VehicleView) -> Message:
    """The navigation filter's flags and variances (the normalised innovations, as EKF3's getVariances)."""
    status = fw.est.status
    flags = status.flags() if fw.ekf_ready else mavlink.EKF_UNINITIALIZED
    vel, pos, hgt, mag = status.variances()
    return mavlink.MAVLink_ekf_status_report_message(flags, vel, pos, hgt, mag, 0.0, 0.0)


def msg_MISSION_CURRENT(fw: VehicleView) -> Message:
    auto = fw.auto
    total = fw.missions.flight_items()
    if total == 0:
        state = mavlink.MISSION_STATE_NO_MISSION
    else:
        state = auto.mission_state() if fw.mode is auto else mavlink.MISSION_STATE_NOT_STARTED
    return mavlink.MAVLink_mission_current_message(fw.missions.current, total, state, int(fw.mode is auto))


def msg_TERRAIN_REPORT(fw: VehicleView) -> Message:
    loc = fw.location()
    return terrain_report(fw, int(round(loc.lat_deg * 1e7)), int(round(loc.lon_deg * 1e7)))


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
