"""Telemetry message builders, one per message, from the firmware's state.

Every time stamp follows simulated time (``time_boot_ms`` from the firmware's
clock), so what clients measure does not depend on the speed-up.
"""

from __future__ import annotations

import math

from autopilot.control import XY
from autopilot.estimator import GRAVITY
from autopilot.fence import ALT_MAX, ALT_MIN, CIRCLE, POLYGON
from autopilot.fields import saturate
from autopilot.geo import ned_to_global
from autopilot.hal import R_ACCEL, R_PITCH, R_POS, R_RATE, R_ROLL, R_YAW
from autopilot.interfaces import VehicleView
from autopilot.mavlink.codec import Message, mavlink
from autopilot.mavlink.terrain import terrain_report
from autopilot.rotation import euler_to_quat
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
        SENSORS_PRESENT, enabled, health, 150, int(b.voltage * 1000), int(b.current * 100),
        int(round(b.remaining_fraction(fw.params) * 100)), 0, 0, 0, 0, 0, 0)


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


def msg_SYSTEM_TIME(fw: VehicleView) -> Message:
    unix = fw.unix_epoch_us + fw.time_us if fw.unix_epoch_us else 0
    return mavlink.MAVLink_system_time_message(unix, _boot_ms(fw))


def msg_ATTITUDE(fw: VehicleView) -> Message:
    e = fw.est
    return mavlink.MAVLink_attitude_message(_boot_ms(fw), e.roll, e.pitch, e.yaw, e.p, e.q, e.r)


def msg_ATTITUDE_QUATERNION(fw: VehicleView) -> Message:
    e = fw.est
    w, x, y, z = euler_to_quat(e.roll, e.pitch, e.yaw)
    return mavlink.MAVLink_attitude_quaternion_message(_boot_ms(fw), w, x, y, z, e.p, e.q, e.r, [0.0] * 4)


def msg_LOCAL_POSITION_NED(fw: VehicleView) -> Message:
    e = fw.est
    return mavlink.MAVLink_local_position_ned_message(_boot_ms(fw), e.x, e.y, e.z, e.vx, e.vy, e.vz)


def msg_GLOBAL_POSITION_INT(fw: VehicleView) -> Message:
    e = fw.est
    loc = fw.location()
    rel = fw.home_ned[2] - e.z
    return mavlink.MAVLink_global_position_int_message(
        _boot_ms(fw), int(round(loc.lat_deg * 1e7)), int(round(loc.lon_deg * 1e7)),
        saturate(loc.alt_amsl * 1000, 32), saturate(rel * 1000, 32),
        saturate(e.vx * 100, 16), saturate(e.vy * 100, 16), saturate(e.vz * 100, 16), _cdeg(e.yaw))


def msg_GPS_RAW_INT(fw: VehicleView) -> Message:
    """The GPS's last fix as the firmware has it (AP_GPS), not the estimate."""
    fix = fw.est.status.gps()
    if fix is None:
        return mavlink.MAVLink_gps_raw_int_message(fw.time_us, mavlink.GPS_FIX_TYPE_NO_FIX, 0, 0, 0, 65535, 65535,
                                                   0, 65535, 0, 0, 0, 0, 0, 0, 0)
    vn, ve, _ = fix.vel_ned
    speed = math.hypot(vn, ve)
    cog = _cdeg(math.atan2(ve, vn)) if speed > 0.2 else 65535
    alt_mm = saturate(fix.alt_amsl * 1000, 32)
    return mavlink.MAVLink_gps_raw_int_message(
        fw.time_us, fix.fix_type, int(round(fix.lat_deg * 1e7)), int(round(fix.lon_deg * 1e7)), alt_mm,
        saturate(fix.hdop * 100, 16, False), 200, saturate(speed * 100, 16, False), cog, fix.num_sats, alt_mm,
        300, 500, 100, 0, 0)


def msg_VFR_HUD(fw: VehicleView) -> Message:
    e = fw.est
    speed = math.hypot(e.vx, e.vy)
    throttle = int(round(100.0 * fw.cascade.throttle)) if fw.armed else 0     # motors->get_throttle()
    heading = int(round(math.degrees(e.yaw))) % 360
    return mavlink.MAVLink_vfr_hud_message(speed, speed, heading, max(0, min(100, throttle)),
                                           fw.location().alt_amsl, -e.vz)


def msg_HOME_POSITION(fw: VehicleView) -> Message:
    h = fw.home
    x, y, z = fw.home_ned
    return mavlink.MAVLink_home_position_message(
        int(round(h.lat_deg * 1e7)), int(round(h.lon_deg * 1e7)), saturate(h.alt_amsl * 1000, 32),
        x, y, z, [1.0, 0.0, 0.0, 0.0], 0.0, 0.0, 0.0, fw.time_us)


def msg_EXTENDED_SYS_STATE(fw: VehicleView) -> Message:
    return mavlink.MAVLink_extended_sys_state_message(mavlink.MAV_VTOL_STATE_UNDEFINED, fw.landed_state())


def msg_SERVO_OUTPUT_RAW(fw: VehicleView) -> Message:
    return mavlink.MAVLink_servo_output_raw_message(fw.time_us & 0xFFFFFFFF, 0, *fw.output_pwm())


CHARGE_STATES = (mavlink.MAV_BATTERY_CHARGE_STATE_OK, mavlink.MAV_BATTERY_CHARGE_STATE_LOW,
                 mavlink.MAV_BATTERY_CHARGE_STATE_CRITICAL)


def msg_BATTERY_STATUS(fw: VehicleView) -> Message:
    b = fw.battery
    cells = int(fw.params["BATT_CELLS"])
    per_cell = int(b.voltage * 1000 / cells)
    voltages = [per_cell] * min(cells, 10) + [65535] * (10 - min(cells, 10))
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


def msg_VIBRATION(fw: VehicleView) -> Message:
    x, y, z = fw.est.status.vibration()
    return mavlink.MAVLink_vibration_message(fw.time_us, x, y, z, 0, 0, 0)


def msg_AHRS2(fw: VehicleView) -> Message:
    """The simulator's attitude and position (ArduPilot SITL sends its SIM backend's here)."""
    sim = fw.est.status.sim_state()
    loc = ned_to_global(fw.origin, sim[R_POS], sim[R_POS + 1], sim[R_POS + 2])
    return mavlink.MAVLink_ahrs2_message(sim[R_ROLL], sim[R_PITCH], sim[R_YAW], loc.alt_amsl, int(round(loc.lat_deg * 1e7)),
                                         int(round(loc.lon_deg * 1e7)))


def msg_SIMSTATE(fw: VehicleView) -> Message:
    """The simulator's true state (ArduPilot SITL's SIMSTATE): attitude, IMU truth, position."""
    sim = fw.est.status.sim_state()
    loc = ned_to_global(fw.origin, sim[R_POS], sim[R_POS + 1], sim[R_POS + 2])
    return mavlink.MAVLink_simstate_message(sim[R_ROLL], sim[R_PITCH], sim[R_YAW], sim[R_ACCEL], sim[R_ACCEL + 1],
                                            sim[R_ACCEL + 2], sim[R_RATE], sim[R_RATE + 1], sim[R_RATE + 2],
                                            int(round(loc.lat_deg * 1e7)), int(round(loc.lon_deg * 1e7)))


def msg_POSITION_TARGET_LOCAL_NED(fw: VehicleView) -> Message:
    t = fw.targets
    c = fw.cascade
    mask = 0
    if t.xy is XY.ANGLE:
        mask |= 0b111111
    return mavlink.MAVLink_position_target_local_ned_message(
        _boot_ms(fw), mavlink.MAV_FRAME_LOCAL_NED, mask, *t.pos_ned,
        c.horizontal.vel_target[0], c.horizontal.vel_target[1], c.vertical.vel_target,
        c.horizontal.accel_target[0], c.horizontal.accel_target[1], c.vertical.accel_target,
        t.yaw, t.yaw_rate)


# ArduCopter's TYPE_MASK: velocities, accelerations, yaw and yaw rate ignored, and the top four bits set
_POSITION_ONLY = 0b1101_1111_1000 | 0xF000


def msg_POSITION_TARGET_GLOBAL_INT(fw: VehicleView) -> Message:
    """The waypoint of the current mode, AMSL in MAV_FRAME_GLOBAL, position only, as ArduCopter's
    send_position_target_global_int; nothing in a mode without one (STABILIZE, LOITER, ...)."""
    wp = fw.waypoint_ned()
    if wp is None:
        return None
    loc = ned_to_global(fw.origin, *wp)
    return mavlink.MAVLink_position_target_global_int_message(
        _boot_ms(fw), mavlink.MAV_FRAME_GLOBAL, _POSITION_ONLY, int(round(loc.lat_deg * 1e7)),
        int(round(loc.lon_deg * 1e7)), loc.alt_amsl, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


def msg_NAV_CONTROLLER_OUTPUT(fw: VehicleView) -> Message:
    e = fw.est
    t = fw.targets
    c = fw.cascade
    dn, de = t.pos_ned[0] - e.x, t.pos_ned[1] - e.y
    dist = fw.nav_distance()
    bearing = int(round(math.degrees(math.atan2(de, dn)))) % 360 if math.hypot(dn, de) > 0.01 else \
        int(round(math.degrees(e.yaw))) % 360
    return mavlink.MAVLink_nav_controller_output_message(
        math.degrees(c.horizontal.roll_target), math.degrees(c.horizontal.pitch_target),
        saturate(math.degrees(t.yaw), 16), bearing, saturate(dist, 16, False),
        (e.z - t.pos_ned[2]), 0.0, 0.0)


def msg_HIGHRES_IMU(fw: VehicleView) -> Message:
    """Not streamed by default; on SET_MESSAGE_INTERVAL / REQUEST_MESSAGE (ArduPilot sends it on SITL)."""
    gyro, accel, mag, pressure, temp_c = fw.est.status.sensors()
    hpa = pressure * 0.01
    return mavlink.MAVLink_highres_imu_message(
        fw.time_us, *accel, *gyro, *mag, hpa, 0.0, fw.location().alt_amsl, temp_c, 0x1FFF, 0)


def msg_RAW_IMU(fw: VehicleView) -> Message:
    """The IMU and compass as read (mG, mrad/s, mGauss)."""
    gyro, accel, mag, _, _ = fw.est.status.sensors()
    mg = 1000.0 / GRAVITY
    return mavlink.MAVLink_raw_imu_message(
        fw.time_us, saturate(accel[0] * mg, 16), saturate(accel[1] * mg, 16), saturate(accel[2] * mg, 16),
        saturate(gyro[0] * 1000, 16), saturate(gyro[1] * 1000, 16), saturate(gyro[2] * 1000, 16),
        saturate(mag[0] * 1000, 16), saturate(mag[1] * 1000, 16), saturate(mag[2] * 1000, 16), 0, 0)


def msg_SCALED_PRESSURE(fw: VehicleView) -> Message:
    _, _, _, pressure, temp_c = fw.est.status.sensors()
    return mavlink.MAVLink_scaled_pressure_message(_boot_ms(fw), pressure * 0.01, 0.0, saturate(temp_c * 100, 16), 0)


def msg_POWER_STATUS(fw: VehicleView) -> Message:
    return mavlink.MAVLink_power_status_message(5000, 0, 0)


def msg_MEMINFO(fw: VehicleView) -> Message:
    return mavlink.MAVLink_meminfo_message(0, 65535, 0)


def msg_MISSION_CURRENT(fw: VehicleView) -> Message:
    auto = fw.auto
    total = fw.missions.flight_items()
    if total == 0:
        state = mavlink.MISSION_STATE_NO_MISSION
    else:
        state = auto.mission_state() if fw.mode is auto else mavlink.MISSION_STATE_NOT_STARTED
    return mavlink.MAVLink_mission_current_message(fw.missions.current, total, state, int(fw.mode is auto))


def msg_RC_CHANNELS(fw: VehicleView) -> Message:
    values = [fw.rc.channel_pwm(fw.params, ch) for ch in range(1, 19)]
    rssi = 255 if not fw.rc.present(fw.params) else 254
    return mavlink.MAVLink_rc_channels_message(_boot_ms(fw), 16, *values, rssi)


def msg_RC_CHANNELS_RAW(fw: VehicleView) -> Message:
    values = [fw.rc.channel_pwm(fw.params, ch) for ch in range(1, 9)]
    return mavlink.MAVLink_rc_channels_raw_message(_boot_ms(fw), 0, *values, 255 if not fw.rc.present(fw.params) else 254)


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


#: message id -> builder, for streams and MAV_CMD_REQUEST_MESSAGE
BUILDERS = {getattr(mavlink, "MAVLINK_MSG_ID_" + name[4:]): fn
            for name, fn in list(globals().items()) if name.startswith("msg_") and name != "msg_STATUSTEXT"}
