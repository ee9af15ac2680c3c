"""The streamed, state-only telemetry, built and packed inside the flight core: a stream of any rate costs no
Python round.

These messages read only the flight core's arrays (the estimate, the sensors as read, the controllers'
targets and outputs) and a small view of the rest of the firmware (:data:`VIEW`: armed, home, the
waypoint, the servo and RC channels, the clock of the real-time clock), which the firmware refreshes after
everything it does in Python (:func:`sync_view`).  Each channel's schedule lives in arrays
(:class:`StreamTables`): per message its interval, when it is next due and when it was last sent -- the one
schedule both sides keep (:class:`autopilot.mavlink.streams.StreamState` reads and writes the same rows).
Per loop period, after the mode's targets are set and before the control loops run (where the firmware's
``gcs_send`` task stands in the task table), :func:`pack_due` builds every message due on a channel
(:func:`build_values`, the messages' one implementation: a message asked for with REQUEST_MESSAGE is built
by the same function) and packs it (:func:`autopilot.mavlink.wire.pack_frame`) into the channel's buffer,
with the channel's sequence numbers, noting where each frame ends and the period it describes; the link
layer sends them after the run (:meth:`StreamTables.collect`), signs them on a signed link, and logs them.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from autopilot import fields
from autopilot.core import layout as c
from autopilot.core.checks import EKF_UNINITIALIZED, ekf_flags, ekf_ready, ekf_variances, remaining_fraction
from autopilot.core.motors import motor_pwm
from autopilot.core.navfilter import baro_healthy
from autopilot.fence import ALT_MAX, ALT_MIN, CIRCLE, POLYGON
from autopilot.fields import saturate
from autopilot.geo import ned_to_lla
from autopilot.hal import R_ACCEL, R_PITCH, R_POS, R_RATE, R_ROLL, R_YAW
from autopilot.layout import Layout
from autopilot.mavlink import wire
from autopilot.mavlink.codec import COMPONENT_ID, Message, mavlink
from autopilot.mavlink.wire import pack_frame
from autopilot.rc import mapped_channel
from autopilot.rotation import euler_to_quat

if TYPE_CHECKING:  # pragma: no cover
    from autopilot.interfaces import VehicleView

# --- the messages ------------------------------------------------------------------------------------------
STREAMED = Layout("the flight core's streamed messages")
(ATTITUDE, ATTITUDE_QUATERNION, LOCAL_POSITION_NED, GLOBAL_POSITION_INT, GPS_RAW_INT, VFR_HUD, SERVO_OUTPUT_RAW,
 HIGHRES_IMU, RAW_IMU, SCALED_IMU, SCALED_PRESSURE, RC_CHANNELS, RC_CHANNELS_RAW, POSITION_TARGET_LOCAL_NED,
 POSITION_TARGET_GLOBAL_INT, NAV_CONTROLLER_OUTPUT, SYSTEM_TIME, AHRS2, SIMSTATE, VIBRATION, POWER_STATUS, MEMINFO,
 HOME_POSITION) = STREAMED.fields_of(
    "ATTITUDE", "ATTITUDE_QUATERNION", "LOCAL_POSITION_NED", "GLOBAL_POSITION_INT", "GPS_RAW_INT", "VFR_HUD",
    "SERVO_OUTPUT_RAW", "HIGHRES_IMU", "RAW_IMU", "SCALED_IMU", "SCALED_PRESSURE", "RC_CHANNELS", "RC_CHANNELS_RAW",
    "POSITION_TARGET_LOCAL_NED", "POSITION_TARGET_GLOBAL_INT", "NAV_CONTROLLER_OUTPUT", "SYSTEM_TIME", "AHRS2",
    "SIMSTATE", "VIBRATION", "POWER_STATUS", "MEMINFO", "HOME_POSITION")
(SYS_STATUS, EXTENDED_SYS_STATE, MISSION_CURRENT, FENCE_STATUS, BATTERY_STATUS, EKF_STATUS_REPORT,
 TERRAIN_REPORT) = STREAMED.fields_of(
    "SYS_STATUS", "EXTENDED_SYS_STATE", "MISSION_CURRENT", "FENCE_STATUS", "BATTERY_STATUS", "EKF_STATUS_REPORT",
    "TERRAIN_REPORT")
HEARTBEAT = STREAMED.field("HEARTBEAT")    # (not a stream: every channel's, once a second -- CH_HB_NEXT)
NAMES = tuple(STREAMED.fields)
N_STREAMED = STREAMED.size
MESSAGES, FIELDS = wire.message_table(NAMES)
MAX_VALUES = int(MESSAGES[:, wire.M_VALUES].max())
#: message id -> its row in the tables, of the messages a stream sends (the heartbeat keeps its own time)
ROW_OF = {int(MESSAGES[m, wire.M_ID]): m for m in range(N_STREAMED) if m != HEARTBEAT}
HEARTBEAT_US = 1_000_000       # every channel's heartbeat, on the 1 s grid since boot (GCS_MAVLINK's 1 Hz)

# --- what they read of the rest of the firmware --------------------------------------------------------------
VIEW = Layout("the firmware's state the streamed messages read")
V_ARMED, V_UNIX_US = VIEW.fields_of("V_ARMED", "V_UNIX_US")   # armed (VFR_HUD's throttle); the RTC at boot [us], 0: none
V_HOME = VIEW.field("V_HOME", 3)             # home: lat, lon [deg], alt AMSL [m]
V_HOME_NED = VIEW.field("V_HOME_NED", 3)     # home from the EKF origin [m]
V_WP_VALID = VIEW.field("V_WP_VALID")        # 1: the mode has a waypoint (POSITION_TARGET_GLOBAL_INT)
V_WP_NED = VIEW.field("V_WP_NED", 3)
V_GOAL_VALID = VIEW.field("V_GOAL_VALID")    # 1: where the mode is going, for NAV_CONTROLLER_OUTPUT's distance
V_GOAL_NED = VIEW.field("V_GOAL_NED", 3)     # (0: the position target)
V_PWM_MIN, V_PWM_MAX = VIEW.fields_of("V_PWM_MIN", "V_PWM_MAX")   # MOT_PWM_MIN, MOT_PWM_MAX [us]
V_SERVO = VIEW.field("V_SERVO", 16)          # outputs 1-16 as DO_SET_SERVO left them [us] (1-4: the motors')
V_RC = VIEW.field("V_RC", 18)                # each RC channel's PWM, its override or the receiver's (0: none)
V_RC_DEFAULT = VIEW.field("V_RC_DEFAULT", 18)   # what a channel without input reads (trim; throttle: its minimum)
V_RC_PRESENT = VIEW.field("V_RC_PRESENT")    # 1: the receiver sends or an override is active
V_EST_VALID = VIEW.field("V_EST_VALID")      # 1: the firmware took an estimate (ekf_ready's first condition)
V_PREARM = VIEW.field("V_PREARM")            # 1: armed, or the pre-arm checks pass (SYS_STATUS's PREARM bit)
V_FENCE_ENABLED, V_FENCE_ACTS = VIEW.fields_of("V_FENCE_ENABLED", "V_FENCE_ACTS")   # FENCE_ENABLE; it has zones and an action
V_FENCE_BREACHES, V_FENCE_COUNT, V_FENCE_TIME_US = VIEW.fields_of(
    "V_FENCE_BREACHES", "V_FENCE_COUNT", "V_FENCE_TIME_US")   # the fences breached (bits), how often, since when
V_LANDED = VIEW.field("V_LANDED")            # MAV_LANDED_STATE, as the mode says
V_MISSION = VIEW.field("V_MISSION", 4)       # MISSION_CURRENT's seq, total, mission_state, mission_mode
V_EKF_DELAY_US = VIEW.field("V_EKF_DELAY_US")   # SIM_EKF_DELAY [us]
V_BATT_CELLS, V_BATT_CAPACITY = VIEW.fields_of("V_BATT_CELLS", "V_BATT_CAPACITY")   # BATT_CELLS; BATT_CAPACITY [mAh]
V_BASE_MODE, V_CUSTOM_MODE = VIEW.fields_of("V_BASE_MODE", "V_CUSTOM_MODE")   # HEARTBEAT's: the flags; the mode's number
V_PARAMS = VIEW.field("V_PARAMS")            # the parameters' version the view's values were read at (-1: none)
VIEW_LEN = VIEW.size

# --- a channel's state, and its schedule ---------------------------------------------------------------------------
CHANNEL = Layout("a channel of the flight core's telemetry")
CH_ACTIVE, CH_SEQ, CH_SYSID, CH_COMPID, CH_SIGNED = CHANNEL.fields_of(
    "CH_ACTIVE", "CH_SEQ", "CH_SYSID", "CH_COMPID", "CH_SIGNED")
CH_BYTES, CH_FRAMES, CH_EARLIEST = CHANNEL.fields_of("CH_BYTES", "CH_FRAMES", "CH_EARLIEST")   # buffer use; next due [us]
CH_SPENT, CH_SPENT_US = CHANNEL.fields_of("CH_SPENT", "CH_SPENT_US")   # the Python-built messages sent in a period, its time
CH_PER_TICK = CHANNEL.field("CH_PER_TICK")   # the channel's messages a loop period at most (0: no cap)
CH_HB_NEXT = CHANNEL.field("CH_HB_NEXT")     # when its next heartbeat is due [us] (NEVER_US: none)
CHANNEL_LEN = CHANNEL.size
SCHEDULE = Layout("a channel's schedule of a message")
SC_INTERVAL, SC_NEXT, SC_LAST = SCHEDULE.fields_of("SC_INTERVAL", "SC_NEXT", "SC_LAST")   # [us]; 0: not streamed; -1: never sent
SCHEDULE_LEN = SCHEDULE.size

NEVER_US = 1 << 62
BUFFER_BYTES = 1 << 16           # a channel's frames of one run
FRAMES_MAX = 2048                # a channel's frames of one run
ROOM = N_STREAMED * wire.MAX_FRAME   # a period's worth at most: below this much room a run ends, the frames are sent

MAV_FRAME_LOCAL_NED = int(mavlink.MAV_FRAME_LOCAL_NED)
MAV_FRAME_GLOBAL = int(mavlink.MAV_FRAME_GLOBAL)
POSITION_ONLY = 0b1101_1111_1000 | 0xF000     # ArduCopter's TYPE_MASK: position only, the top four bits set
ANGLE_MASK = 0b111111                          # a lean-angle target: no position, no velocity
GPS_NO_FIX = int(mavlink.GPS_FIX_TYPE_NO_FIX)
HIGHRES_FIELDS = 0x1FFF
MG = 1000.0 / c.GRAVITY
VTOL_UNDEFINED = int(mavlink.MAV_VTOL_STATE_UNDEFINED)
# MAV_SYS_STATUS_SENSOR bits
S_GYRO, S_ACCEL, S_MAG, S_BARO, S_GPS = 1, 2, 4, 8, 32
S_RATE_CTRL, S_ATT_CTRL, S_YAW_CTRL, S_Z_CTRL, S_XY_CTRL, S_MOTORS = 0x400, 0x800, 0x1000, 0x2000, 0x4000, 0x8000
S_GEOFENCE, S_AHRS, S_BATTERY, S_PREARM = 0x100000, 0x200000, 0x2000000, 0x10000000
SENSORS_PRESENT = (S_GYRO | S_ACCEL | S_MAG | S_BARO | S_GPS | S_RATE_CTRL | S_ATT_CTRL | S_YAW_CTRL | S_Z_CTRL
                   | S_XY_CTRL | S_MOTORS | S_GEOFENCE | S_AHRS | S_BATTERY | S_PREARM)
SENSORS_ENABLED = SENSORS_PRESENT & ~S_GEOFENCE      # the geofence bits follow the fence
GPS_3D = int(mavlink.GPS_FIX_TYPE_3D_FIX)
CHARGE_OK = int(mavlink.MAV_BATTERY_CHARGE_STATE_OK)   # then LOW, CRITICAL: the failsafe level's order
assert (int(mavlink.MAV_BATTERY_CHARGE_STATE_LOW), int(mavlink.MAV_BATTERY_CHARGE_STATE_CRITICAL)) == (
    CHARGE_OK + 1, CHARGE_OK + 2)
BATTERY_FUNCTION_ALL, BATTERY_TYPE_LIPO = int(mavlink.MAV_BATTERY_FUNCTION_ALL), int(mavlink.MAV_BATTERY_TYPE_LIPO)
BREACH_NONE, BREACH_MINALT = int(mavlink.FENCE_BREACH_NONE), int(mavlink.FENCE_BREACH_MINALT)
BREACH_MAXALT, BREACH_BOUNDARY = int(mavlink.FENCE_BREACH_MAXALT), int(mavlink.FENCE_BREACH_BOUNDARY)
MITIGATE_NONE = int(mavlink.FENCE_MITIGATE_NONE)
TERRAIN_SPACING_M = 100          # AP_Terrain's TERRAIN_SPACING default (the ground: the plane of the EKF origin)
QUADROTOR, ARDUPILOTMEGA = int(mavlink.MAV_TYPE_QUADROTOR), int(mavlink.MAV_AUTOPILOT_ARDUPILOTMEGA)
STATE_BOOT, STATE_STANDBY, STATE_ACTIVE = (int(mavlink.MAV_STATE_BOOT), int(mavlink.MAV_STATE_STANDBY),
                                           int(mavlink.MAV_STATE_ACTIVE))


def boot_ms(time_us: int) -> int:
    """``time_boot_ms``: the simulated clock in milliseconds, as a uint32 field."""
    return (time_us // 1000) & 0xFFFFFFFF


def cdeg(rad: float) -> int:
    """A heading [rad] in centidegrees 0..35999."""
    return int(round(math.degrees(rad) * 100.0)) % 36000


def heading_deg(rad: float) -> int:
    """A heading [rad] in whole degrees 0..359."""
    return int(round(math.degrees(rad))) % 360


def next_due(due: int, interval: int, now: int) -> int:
    """When a message due at ``due`` and sent at ``now`` is next due: an interval on, on the interval's grid
    of simulated time since boot (behind by more than one: from now, resynchronised)."""
    t = due + interval
    if t <= now or t % interval:
        t = (now // interval + 1) * interval
    return t


def build_values(m: int, f: Any, g: Any, tv: Any, time_us: int, v: Any) -> int:
    """The values of streamed message ``m`` now, in its fields' declaration order (arrays flattened) into
    ``v``; returns how many (0: nothing to send now -- POSITION_TARGET_GLOBAL_INT without a waypoint)."""
    ms = boot_ms(time_us)
    if m == ATTITUDE:
        v[0], v[1], v[2], v[3] = ms, f[c.E_ROLL], f[c.E_PITCH], f[c.E_YAW]
        v[4], v[5], v[6] = f[c.E_P], f[c.E_Q], f[c.E_R]
        return 7
    if m == ATTITUDE_QUATERNION:
        w, x, y, z = euler_to_quat(f[c.E_ROLL], f[c.E_PITCH], f[c.E_YAW])
        v[0], v[1], v[2], v[3], v[4] = ms, w, x, y, z
        v[5], v[6], v[7] = f[c.E_P], f[c.E_Q], f[c.E_R]
        v[8] = v[9] = v[10] = v[11] = 0.0                       # repr_offset_q
        return 12
    if m == LOCAL_POSITION_NED:
        v[0], v[1], v[2], v[3] = ms, f[c.E_X], f[c.E_Y], f[c.E_Z]
        v[4], v[5], v[6] = f[c.E_VX], f[c.E_VY], f[c.E_VZ]
        return 7
    if m == GLOBAL_POSITION_INT:
        lat, lon, alt = ned_to_lla(g[c.G_ORIGIN], g[c.G_ORIGIN + 1], g[c.G_ORIGIN + 2], f[c.E_X], f[c.E_Y], f[c.E_Z])
        rel = tv[V_HOME_NED + 2] - f[c.E_Z]
        v[0], v[1], v[2] = ms, int(round(lat * 1e7)), int(round(lon * 1e7))
        v[3], v[4] = saturate(alt * 1000.0, 32), saturate(rel * 1000.0, 32)
        v[5], v[6], v[7] = saturate(f[c.E_VX] * 100.0, 16), saturate(f[c.E_VY] * 100.0, 16), saturate(f[c.E_VZ] * 100.0, 16)
        v[8] = cdeg(f[c.E_YAW])
        return 9
    if m == GPS_RAW_INT:
        v[0] = time_us
        if f[c.K_GPS_TIME] == 0.0 and f[c.K_GPS_FIX] == 0.0:     # no fix yet (FilterStatus.gps)
            v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8] = GPS_NO_FIX, 0, 0, 0, 65535, 65535, 0, 65535
            for i in range(9, 16):
                v[i] = 0
            return 16
        vn, ve = f[c.K_GPS_VEL], f[c.K_GPS_VEL + 1]
        speed = math.sqrt(vn * vn + ve * ve)
        alt_mm = saturate(f[c.K_GPS_ALT] * 1000.0, 32)
        v[1], v[2], v[3] = int(f[c.K_GPS_FIX]), int(round(f[c.K_GPS_LAT] * 1e7)), int(round(f[c.K_GPS_LON] * 1e7))
        v[4], v[5], v[6] = alt_mm, saturate(f[c.K_GPS_HDOP] * 100.0, 16, False), 200
        v[7] = saturate(speed * 100.0, 16, False)
        v[8] = cdeg(math.atan2(ve, vn)) if speed > 0.2 else 65535
        v[9], v[10], v[11], v[12], v[13], v[14], v[15] = int(f[c.K_GPS_SATS]), alt_mm, 300, 500, 100, 0, 0
        return 16
    if m == VFR_HUD:
        vx, vy = f[c.E_VX], f[c.E_VY]
        speed = math.sqrt(vx * vx + vy * vy)
        throttle = int(round(100.0 * f[c.O_THROTTLE])) if tv[V_ARMED] != 0.0 else 0
        throttle = 0 if throttle < 0 else 100 if throttle > 100 else throttle
        _, _, alt = ned_to_lla(g[c.G_ORIGIN], g[c.G_ORIGIN + 1], g[c.G_ORIGIN + 2], f[c.E_X], f[c.E_Y], f[c.E_Z])
        v[0], v[1], v[2], v[3], v[4], v[5] = speed, speed, heading_deg(f[c.E_YAW]), throttle, alt, -f[c.E_VZ]
        return 6
    if m == SERVO_OUTPUT_RAW:
        v[0], v[1] = time_us & 0xFFFFFFFF, 0
        lo, hi = tv[V_PWM_MIN], tv[V_PWM_MAX]
        for i in range(4):
            v[2 + i] = int(round(motor_pwm(lo, hi, f[c.O_ACT + i])))
        for i in range(4, 16):
            v[2 + i] = tv[V_SERVO + i]
        return 18
    if m == HIGHRES_IMU or m == RAW_IMU or m == SCALED_IMU or m == SCALED_PRESSURE:
        ax, ay, az = f[c.K_SNS_ACCEL], f[c.K_SNS_ACCEL + 1], f[c.K_SNS_ACCEL + 2]
        gx, gy, gz = f[c.K_SNS_GYRO], f[c.K_SNS_GYRO + 1], f[c.K_SNS_GYRO + 2]
        mx, my, mz = f[c.K_SNS_MAG], f[c.K_SNS_MAG + 1], f[c.K_SNS_MAG + 2]
        pressure, temperature = f[c.K_SNS_PRESSURE], f[c.K_SNS_TEMPERATURE]
        if m == HIGHRES_IMU:
            _, _, alt = ned_to_lla(g[c.G_ORIGIN], g[c.G_ORIGIN + 1], g[c.G_ORIGIN + 2], f[c.E_X], f[c.E_Y],
                                   f[c.E_Z])
            v[0], v[1], v[2], v[3], v[4], v[5], v[6] = time_us, ax, ay, az, gx, gy, gz
            v[7], v[8], v[9], v[10], v[11], v[12] = mx, my, mz, pressure * 0.01, 0.0, alt
            v[13], v[14], v[15] = temperature, HIGHRES_FIELDS, 0
            return 16
        if m == SCALED_PRESSURE:
            v[0], v[1], v[2], v[3], v[4] = ms, pressure * 0.01, 0.0, saturate(temperature * 100.0, 16), 0
            return 5
        v[0] = time_us if m == RAW_IMU else ms
        v[1], v[2], v[3] = saturate(ax * MG, 16), saturate(ay * MG, 16), saturate(az * MG, 16)
        v[4], v[5], v[6] = saturate(gx * 1000.0, 16), saturate(gy * 1000.0, 16), saturate(gz * 1000.0, 16)
        v[7], v[8], v[9] = saturate(mx * 1000.0, 16), saturate(my * 1000.0, 16), saturate(mz * 1000.0, 16)
        if m == RAW_IMU:
            v[10], v[11] = 0, 0                              # id; temperature (SCALED_IMU's carries it)
            return 12
        v[10] = saturate(temperature * 100.0, 16)
        return 11
    if m == RC_CHANNELS or m == RC_CHANNELS_RAW:
        rssi = 254 if tv[V_RC_PRESENT] != 0.0 else 255
        v[0] = ms
        n = 18 if m == RC_CHANNELS else 8
        v[1] = 16 if m == RC_CHANNELS else 0                 # chancount; RC_CHANNELS_RAW's port
        for i in range(n):
            pwm = tv[V_RC + i]
            v[2 + i] = pwm if pwm != 0.0 else tv[V_RC_DEFAULT + i]
        v[2 + n] = rssi
        return 3 + n
    if m == POSITION_TARGET_LOCAL_NED:
        v[0], v[1], v[2] = ms, MAV_FRAME_LOCAL_NED, ANGLE_MASK if g[c.G_XY] == c.XY_ANGLE else 0
        v[3], v[4], v[5] = g[c.G_POS_T], g[c.G_POS_T + 1], g[c.G_POS_T + 2]
        v[6], v[7], v[8] = f[c.H_VEL_T], f[c.H_VEL_T + 1], f[c.V_VEL_T]
        v[9], v[10], v[11] = f[c.H_ACCEL_T], f[c.H_ACCEL_T + 1], f[c.V_ACCEL_T]
        v[12], v[13] = g[c.G_YAW_T], g[c.G_YAW_RATE_FF]
        return 14
    if m == POSITION_TARGET_GLOBAL_INT:
        if tv[V_WP_VALID] == 0.0:
            return 0
        lat, lon, alt = ned_to_lla(g[c.G_ORIGIN], g[c.G_ORIGIN + 1], g[c.G_ORIGIN + 2], tv[V_WP_NED],
                                   tv[V_WP_NED + 1], tv[V_WP_NED + 2])
        v[0], v[1], v[2] = ms, MAV_FRAME_GLOBAL, POSITION_ONLY
        v[3], v[4], v[5] = int(round(lat * 1e7)), int(round(lon * 1e7)), alt
        for i in range(6, 14):
            v[i] = 0.0
        return 14
    if m == NAV_CONTROLLER_OUTPUT:
        x, y = f[c.E_X], f[c.E_Y]
        dn, de = g[c.G_POS_T] - x, g[c.G_POS_T + 1] - y
        if tv[V_GOAL_VALID] != 0.0:
            gn, ge = tv[V_GOAL_NED] - x, tv[V_GOAL_NED + 1] - y
        else:
            gn, ge = dn, de
        dist = math.sqrt(gn * gn + ge * ge)
        bearing = heading_deg(math.atan2(de, dn)) if math.sqrt(dn * dn + de * de) > 0.01 else heading_deg(f[c.E_YAW])
        v[0], v[1] = math.degrees(f[c.H_ROLL_T]), math.degrees(f[c.H_PITCH_T])
        v[2], v[3], v[4] = saturate(math.degrees(g[c.G_YAW_T]), 16), bearing, saturate(dist, 16, False)
        v[5], v[6], v[7] = f[c.E_Z] - g[c.G_POS_T + 2], 0.0, 0.0
        return 8
    if m == SYSTEM_TIME:
        v[0], v[1] = tv[V_UNIX_US] + time_us if tv[V_UNIX_US] != 0.0 else 0.0, ms
        return 2
    if m == AHRS2 or m == SIMSTATE:
        s = c.K_SIM - R_ROLL
        lat, lon, alt = ned_to_lla(g[c.G_ORIGIN], g[c.G_ORIGIN + 1], g[c.G_ORIGIN + 2], f[s + R_POS],
                                   f[s + R_POS + 1], f[s + R_POS + 2])
        v[0], v[1], v[2] = f[s + R_ROLL], f[s + R_PITCH], f[s + R_YAW]
        if m == AHRS2:
            v[3], v[4], v[5] = alt, int(round(lat * 1e7)), int(round(lon * 1e7))
            return 6
        v[3], v[4], v[5] = f[s + R_ACCEL], f[s + R_ACCEL + 1], f[s + R_ACCEL + 2]
        v[6], v[7], v[8] = f[s + R_RATE], f[s + R_RATE + 1], f[s + R_RATE + 2]
        v[9], v[10] = int(lat * 1e7), int(lon * 1e7)     # (truncated, as SIM::simstate_send's int32 arguments)
        return 11
    if m == VIBRATION:
        v[0] = time_us
        for i in range(3):
            sq = f[c.K_VIBE_SQ + i]
            v[1 + i] = math.sqrt(sq if sq > 0.0 else 0.0)
        v[4] = v[5] = v[6] = 0
        return 7
    if m == POWER_STATUS:
        v[0], v[1], v[2] = 5000, 0, 0
        return 3
    if m == MEMINFO:
        v[0], v[1], v[2] = 0, 65535, 0
        return 3
    if m == HEARTBEAT:
        if not ekf_ready(f, g, tv[V_EST_VALID] != 0.0, tv[V_EKF_DELAY_US], float(time_us)):
            status = STATE_BOOT
        else:
            status = STATE_ACTIVE if tv[V_ARMED] != 0.0 else STATE_STANDBY
        v[0], v[1], v[2], v[3], v[4], v[5] = QUADROTOR, ARDUPILOTMEGA, tv[V_BASE_MODE], tv[V_CUSTOM_MODE], status, 3
        return 6
    if m == SYS_STATUS or m == BATTERY_STATUS:
        voltage, current = f[c.CK0 + c.CK_BAT_V], f[c.CK0 + c.CK_BAT_A]
        level = int(f[c.CK0 + c.CK_BAT_LEVEL])
        remaining = saturate(remaining_fraction(f[c.CK0 + c.CK_BAT_MAH], tv[V_BATT_CAPACITY]) * 100.0, 8, True)
        if m == BATTERY_STATUS:
            count = int(tv[V_BATT_CELLS])
            # no cells to share it: the pack's voltage in the first, as ArduPilot's default
            cells = (count if count < 10 else 10) if count >= 1 else 1
            per_cell = saturate(voltage * 1000.0 / count if count >= 1 else voltage * 1000.0, 16, False)
            per_cell = per_cell if per_cell < 65534 else 65534
            v[0], v[1], v[2], v[3] = 0, BATTERY_FUNCTION_ALL, BATTERY_TYPE_LIPO, 32767
            for i in range(10):
                v[4 + i] = per_cell if i < cells else 65535
            v[14], v[15], v[16] = saturate(current * 100.0, 16, True), saturate(f[c.CK0 + c.CK_BAT_MAH], 32, True), -1
            v[17], v[18], v[19] = remaining, 0, CHARGE_OK + level
            v[20] = v[21] = v[22] = v[23] = v[24] = v[25] = 0       # voltages_ext, mode, fault_bitmask
            return 26
        health = SENSORS_PRESENT & ~S_PREARM
        enabled = SENSORS_ENABLED
        if not ekf_ready(f, g, tv[V_EST_VALID] != 0.0, tv[V_EKF_DELAY_US], float(time_us)):
            health &= ~S_AHRS
        if not baro_healthy(f):
            health &= ~S_BARO
        if (f[c.K_GPS_TIME] == 0.0 and f[c.K_GPS_FIX] == 0.0) or int(f[c.K_GPS_FIX]) < GPS_3D:
            health &= ~S_GPS
        if tv[V_PREARM] != 0.0:       # (AP_Arming_Copter::run_pre_arm_checks passes when armed)
            health |= S_PREARM
        # geofence: always present (as MAVProxy expects; it reads a missing bit as a breach), enabled when it is
        # on and acts, unhealthy while breached
        if tv[V_FENCE_ACTS] != 0.0:
            enabled |= S_GEOFENCE
        if tv[V_FENCE_BREACHES] != 0.0:
            health &= ~S_GEOFENCE
        if level != 0:
            health &= ~S_BATTERY
        v[0], v[1], v[2], v[3] = SENSORS_PRESENT, enabled, health, 150
        v[4], v[5], v[6] = saturate(voltage * 1000.0, 16, False), saturate(current * 100.0, 16, True), remaining
        for i in range(7, 16):
            v[i] = 0                    # drop rate, errors; the extended sensor bits
        return 16
    if m == EXTENDED_SYS_STATE:
        v[0], v[1] = VTOL_UNDEFINED, tv[V_LANDED]
        return 2
    if m == MISSION_CURRENT:
        for i in range(4):
            v[i] = tv[V_MISSION + i]
        return 4
    if m == FENCE_STATUS:
        if tv[V_FENCE_ENABLED] == 0.0:
            return 0                    # only while the fence is enabled, as ArduCopter
        breaches = int(tv[V_FENCE_BREACHES])
        kind = BREACH_NONE
        if breaches & ALT_MIN:
            kind = BREACH_MINALT
        if breaches & ALT_MAX:
            kind = BREACH_MAXALT
        if breaches & (CIRCLE | POLYGON):
            kind = BREACH_BOUNDARY
        v[0], v[1], v[2] = 1 if breaches != 0 else 0, tv[V_FENCE_COUNT], kind
        v[3], v[4] = (int(tv[V_FENCE_TIME_US]) // 1000) & 0xFFFFFFFF, MITIGATE_NONE
        return 5
    if m == EKF_STATUS_REPORT:       # the filter's flags and variances (the normalised innovations)
        ready = ekf_ready(f, g, tv[V_EST_VALID] != 0.0, tv[V_EKF_DELAY_US], float(time_us))
        v[0] = ekf_flags(f, g) if ready else EKF_UNINITIALIZED
        v[1], v[2], v[3], v[4] = ekf_variances(f, g)
        v[5], v[6] = 0.0, 0.0
        return 7
    if m == TERRAIN_REPORT:          # the vehicle's height above the flat ground (autopilot.mavlink.terrain)
        lat, lon, alt = ned_to_lla(g[c.G_ORIGIN], g[c.G_ORIGIN + 1], g[c.G_ORIGIN + 2], f[c.E_X], f[c.E_Y], f[c.E_Z])
        ground = g[c.G_ORIGIN + 2]
        v[0], v[1], v[2] = int(round(lat * 1e7)), int(round(lon * 1e7)), TERRAIN_SPACING_M
        v[3], v[4], v[5], v[6] = ground, alt - ground, 0, 1
        return 7
    if m == HOME_POSITION:
        v[0], v[1] = int(round(tv[V_HOME] * 1e7)), int(round(tv[V_HOME + 1] * 1e7))
        v[2] = saturate(tv[V_HOME + 2] * 1000.0, 32)
        v[3], v[4], v[5] = tv[V_HOME_NED], tv[V_HOME_NED + 1], tv[V_HOME_NED + 2]
        v[6], v[7], v[8], v[9] = 1.0, 0.0, 0.0, 0.0              # q
        v[10], v[11], v[12], v[13] = 0.0, 0.0, 0.0, time_us      # approach x, y, z; time_usec
        return 14
    return 0


def append_frame(ch: int, m: int, time_us: int, chan: Any, buf: Any, ends: Any, times: Any, messages: Any,
                 fields: Any, v: Any, s32: Any, b32: Any, s64: Any, b64: Any) -> None:
    """Message ``m`` (its values built in ``v[m]``) packed onto channel ``ch``'s buffer with its next sequence
    number, the frame's end and period noted."""
    n = chan[ch, CH_FRAMES]
    seq = chan[ch, CH_SEQ]
    end = pack_frame(buf[ch], chan[ch, CH_BYTES], messages, fields, m, v[m], seq, chan[ch, CH_SYSID],
                     chan[ch, CH_COMPID], chan[ch, CH_SIGNED] != 0, s32, b32, s64, b64)
    chan[ch, CH_SEQ] = (seq + 1) & 0xFF
    chan[ch, CH_BYTES] = end
    ends[ch, n] = end
    times[ch, n] = time_us
    chan[ch, CH_FRAMES] = n + 1


def pack_due(time_us: int, f: Any, g: Any, tv: Any, chan: Any, sched: Any, buf: Any, ends: Any, times: Any,
             messages: Any, fields: Any, v: Any, built: Any, s32: Any, b32: Any, s64: Any, b64: Any) -> bool:
    """Every streamed message due at ``time_us`` on every active channel, built (once a period, whatever the
    number of channels) and packed into that channel's buffer; False when a channel's buffer has less than a
    period's room left (the run must end and its frames be sent)."""
    room = True
    for m in range(built.shape[0]):
        built[m] = -1
    for ch in range(chan.shape[0]):
        if chan[ch, CH_ACTIVE] == 0 or time_us < chan[ch, CH_EARLIEST]:
            continue
        if chan[ch, CH_HB_NEXT] <= time_us:         # the heartbeat first, outside the per-tick cap
            chan[ch, CH_HB_NEXT] = next_due(chan[ch, CH_HB_NEXT], HEARTBEAT_US, time_us)
            m = HEARTBEAT
            if built[m] < 0:
                built[m] = build_values(m, f, g, tv, time_us, v[m])
            append_frame(ch, m, time_us, chan, buf, ends, times, messages, fields, v, s32, b32, s64, b64)
        sent = chan[ch, CH_SPENT] if chan[ch, CH_SPENT_US] == time_us else 0   # (the Python-built ones count)
        cap = chan[ch, CH_PER_TICK] if chan[ch, CH_PER_TICK] > 0 else NEVER_US
        while sent < cap:
            best, best_t, best_id = -1, NEVER_US, 0
            for m in range(sched.shape[2]):              # the longest waiting first (ties: the lower message id)
                t = sched[ch, SC_NEXT, m]
                if sched[ch, SC_INTERVAL, m] > 0 and t <= time_us and (
                        t < best_t or (t == best_t and messages[m, wire.M_ID] < best_id)):
                    best, best_t, best_id = m, t, messages[m, wire.M_ID]
            if best < 0:
                break
            m = best
            sched[ch, SC_LAST, m] = time_us
            sched[ch, SC_NEXT, m] = next_due(best_t, sched[ch, SC_INTERVAL, m], time_us)
            sent += 1
            if built[m] < 0:
                built[m] = build_values(m, f, g, tv, time_us, v[m])
            if built[m] == 0:
                continue
            append_frame(ch, m, time_us, chan, buf, ends, times, messages, fields, v, s32, b32, s64, b64)
        earliest = chan[ch, CH_HB_NEXT]
        for m in range(sched.shape[2]):
            if sched[ch, SC_INTERVAL, m] > 0 and sched[ch, SC_NEXT, m] < earliest:
                earliest = sched[ch, SC_NEXT, m]
        chan[ch, CH_EARLIEST] = earliest
        if chan[ch, CH_BYTES] + ROOM > buf.shape[1] or chan[ch, CH_FRAMES] + N_STREAMED > ends.shape[1]:
            room = False
    return room


#: the functions of this module compiled into the flight core, callees before callers
COMPILED = (boot_ms, cdeg, heading_deg, next_due, build_values, append_frame, pack_due)


def message_of(m: int, values: Any) -> Message:
    """Streamed message ``m`` as a pymavlink message of these values (declaration order, arrays flattened):
    REQUEST_MESSAGE and the telemetry builders give the message :func:`build_values` makes."""
    cls = wire.message_class(NAMES[m])
    args: list[Any] = []
    k = 0
    first = int(MESSAGES[m, wire.M_FIELD0])
    for i in range(int(MESSAGES[m, wire.M_FIELDS])):
        code, count = int(FIELDS[first + i, fields.FD_TYPE]), int(FIELDS[first + i, fields.FD_COUNT])
        part = [float(x) if code in (fields.T_F32, fields.T_F64) else int(x) for x in values[k:k + count]]
        args.append(part if count > 1 else part[0])
        k += count
    return cls(*args)


class StreamTables:
    """The arrays of one vehicle's streamed telemetry: the view of the firmware (:data:`VIEW`), per channel
    its state (:data:`CHANNEL`), its schedule of every streamed message (:data:`SCHEDULE` planes) and its
    buffer of frames (bytes, where each frame ends, the period it describes), the message tables and the
    scratch the packer converts floats through.  A channel takes a free row; rows grow on demand."""

    def __init__(self, channels: int = 4) -> None:
        self.view = new_view()
        self.values = np.zeros((N_STREAMED, MAX_VALUES))
        self.built = np.zeros(N_STREAMED, dtype=np.int64)
        self.messages, self.fields = MESSAGES, FIELDS
        self.scratch = fields.Scratch()
        self._allocate(channels)

    chan: np.ndarray
    sched: np.ndarray
    buf: np.ndarray
    ends: np.ndarray
    times: np.ndarray

    def _allocate(self, rows: int) -> None:
        old = getattr(self, "chan", None)
        chan = np.zeros((rows, CHANNEL_LEN), dtype=np.int64)
        sched = np.zeros((rows, SCHEDULE_LEN, N_STREAMED), dtype=np.int64)
        buf = np.zeros((rows, BUFFER_BYTES), dtype=np.uint8)
        ends = np.zeros((rows, FRAMES_MAX), dtype=np.int64)
        times = np.zeros((rows, FRAMES_MAX), dtype=np.int64)
        if old is not None:
            n = old.shape[0]
            chan[:n], sched[:n], buf[:n], ends[:n], times[:n] = old, self.sched, self.buf, self.ends, self.times
        self.chan, self.sched, self.buf, self.ends, self.times = chan, sched, buf, ends, times

    def open(self, sysid: int, per_tick: int = 0, heartbeat_us: int | None = None) -> int:
        """A free row for a new channel (its schedule empty, its sequence numbers from 0; ``per_tick``: its
        messages a loop period at most, 0 for no cap; ``heartbeat_us``: its heartbeats from the 1 s grid's
        first point from then on, None: none)."""
        free = [r for r in range(self.chan.shape[0]) if self.chan[r, CH_ACTIVE] == 0]
        if not free:
            free = [self.chan.shape[0]]
            self._allocate(2 * self.chan.shape[0])
        row = free[0]
        self.chan[row] = 0
        self.chan[row, CH_ACTIVE], self.chan[row, CH_SYSID], self.chan[row, CH_COMPID] = 1, sysid, COMPONENT_ID
        self.chan[row, CH_PER_TICK] = per_tick
        self.chan[row, CH_HB_NEXT] = NEVER_US if heartbeat_us is None else -(-heartbeat_us // HEARTBEAT_US) * HEARTBEAT_US
        self.chan[row, CH_EARLIEST] = self.chan[row, CH_HB_NEXT]
        self.sched[row] = 0
        self.sched[row, SC_LAST] = -1
        return row

    def close(self, row: int) -> None:
        self.chan[row, CH_ACTIVE] = 0

    def earliest(self, row: int) -> None:
        """The channel's next due time, after its schedule changed."""
        intervals, due = self.sched[row, SC_INTERVAL], self.sched[row, SC_NEXT]
        active = intervals > 0
        first = int(due[active].min()) if active.any() else NEVER_US
        heartbeat = int(self.chan[row, CH_HB_NEXT])
        self.chan[row, CH_EARLIEST] = heartbeat if heartbeat < first else first

    def heartbeat_sent(self, row: int, now_us: int) -> None:
        """The channel's heartbeat went out now (the firmware's own, at once: a mode change, an arming): one
        due now or before is that one; the next on the grid."""
        if self.chan[row, CH_HB_NEXT] <= now_us:
            self.chan[row, CH_HB_NEXT] = next_due(int(self.chan[row, CH_HB_NEXT]), HEARTBEAT_US, now_us)
            self.earliest(row)

    def frames(self, row: int) -> tuple[bytes, list[int], list[int]]:
        """The channel's frames packed since the last call: (their bytes, where each ends, the period it
        describes [us]); the buffer is emptied."""
        chan = self.chan
        n, size = int(chan[row, CH_FRAMES]), int(chan[row, CH_BYTES])
        if not n:
            return b"", [], []
        data = self.buf[row, :size].tobytes()
        ends = self.ends[row, :n].tolist()
        times = self.times[row, :n].tolist()
        chan[row, CH_FRAMES] = chan[row, CH_BYTES] = 0
        return data, ends, times

    def pending(self) -> bool:
        """Some channel holds frames not yet collected."""
        return bool(self.chan[:, CH_FRAMES].any())


def sync_view(fw: VehicleView, tv: Any) -> None:
    """The firmware's state the streamed messages read, into the view ``tv`` (:data:`VIEW`): after whatever
    the firmware does in Python, before the flight core packs again."""
    p = fw.params
    tv[V_ARMED] = 1.0 if fw.armed else 0.0
    tv[V_UNIX_US] = float(fw.unix_epoch_us)
    home = fw.home
    tv[V_HOME], tv[V_HOME + 1], tv[V_HOME + 2] = home.lat_deg, home.lon_deg, home.alt_amsl
    tv[V_HOME_NED:V_HOME_NED + 3] = fw.home_ned
    wp = fw.waypoint_ned()
    tv[V_WP_VALID] = 0.0 if wp is None else 1.0
    if wp is not None:
        tv[V_WP_NED:V_WP_NED + 3] = wp
    goal = fw.nav_goal_ned()
    tv[V_GOAL_VALID] = 0.0 if goal is None else 1.0
    if goal is not None:
        tv[V_GOAL_NED:V_GOAL_NED + 3] = goal
    tv[V_EST_VALID] = 1.0 if fw.est.valid else 0.0
    tv[V_PREARM] = 1.0 if fw.armed or fw.prearm_failure() is None else 0.0
    fence = fw.fence
    tv[V_FENCE_ENABLED] = 1.0 if fence.enabled else 0.0
    tv[V_FENCE_ACTS] = 1.0 if fence.enabled and fence.present() and fence.action != 0 else 0.0
    tv[V_FENCE_BREACHES], tv[V_FENCE_COUNT], tv[V_FENCE_TIME_US] = (fence.breaches, fence.breach_count,
                                                                    fence.breach_time_us)
    tv[V_LANDED] = fw.landed_state()
    tv[V_BASE_MODE], tv[V_CUSTOM_MODE] = base_mode(fw), fw.mode.number
    tv[V_MISSION:V_MISSION + 4] = mission_current(fw)
    if tv[V_PARAMS] != p.version:              # (what the parameters give, read again when they change)
        tv[V_PARAMS] = p.version
        tv[V_EKF_DELAY_US] = p["SIM_EKF_DELAY"] * 1e6
        tv[V_BATT_CELLS], tv[V_BATT_CAPACITY] = p["BATT_CELLS"], p["BATT_CAPACITY"]
        tv[V_PWM_MIN], tv[V_PWM_MAX] = p["MOT_PWM_MIN"], p["MOT_PWM_MAX"]
        throttle = mapped_channel(p, "throttle")
        tv[V_RC_DEFAULT:V_RC_DEFAULT + 18] = [
            (p[f"RC{ch}_MIN"] if ch == throttle else p[f"RC{ch}_TRIM"]) if ch <= 8 else 1500 for ch in range(1, 19)]
    tv[V_SERVO:V_SERVO + 16] = fw.servo_pwm
    rc = fw.rc
    tv[V_RC:V_RC + 18] = rc.pwm
    tv[V_RC_PRESENT] = 1.0 if rc.present(p) else 0.0


def base_mode(fw: VehicleView) -> int:
    """HEARTBEAT's base_mode: custom modes, stabilised, manual input; guided in an autopilot mode; armed
    while the motors are (or a motor test runs)."""
    m = mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | mavlink.MAV_MODE_FLAG_STABILIZE_ENABLED \
        | mavlink.MAV_MODE_FLAG_MANUAL_INPUT_ENABLED
    if fw.mode.is_autopilot:
        m |= mavlink.MAV_MODE_FLAG_GUIDED_ENABLED
    if fw.motors_armed():
        m |= mavlink.MAV_MODE_FLAG_SAFETY_ARMED
    return int(m)


def mission_current(fw: VehicleView) -> tuple[int, int, int, int]:
    """MISSION_CURRENT's seq, total, mission_state and mission_mode (1: in AUTO)."""
    auto = fw.auto
    total = fw.missions.flight_items()
    if total == 0:
        state = int(mavlink.MISSION_STATE_NO_MISSION)
    else:
        state = auto.mission_state() if fw.mode is auto else int(mavlink.MISSION_STATE_NOT_STARTED)
    return fw.missions.current, total, state, int(fw.mode is auto)


def new_view() -> np.ndarray:
    """A view (:data:`VIEW`) not read yet."""
    view = np.zeros(VIEW_LEN)
    view[V_PARAMS] = -1.0
    return view


_VIEW = new_view()               # (build_message's own view: a message asked for now, not the channels' next run)


def build_message(m: int, fw: VehicleView) -> Message | None:
    """Streamed message ``m`` as it is now, as a pymavlink message (None: nothing to send now): what
    REQUEST_MESSAGE answers, and the telemetry builder of ``m`` (:data:`autopilot.mavlink.telemetry.BUILDERS`)."""
    sync_view(fw, _VIEW)
    fast = fw.fast
    v = np.zeros(MAX_VALUES)
    n = build_values(m, fast.f, fast.g, _VIEW, fw.time_us, v)
    return message_of(m, v[:n]) if n else None
