"""The flight core's arrays, each field declared once by name (:class:`autopilot.layout.Layout`).

The firmware owns them (:class:`autopilot.core.loop.FastLoop`), float64:

* the state ``f`` (:data:`F`): the estimate (``E_*``), the attitude loop's rate targets and the rate PIDs'
  outputs, the three rate PIDs (each a :data:`PID` block: integrator, derivative, output, last signal,
  has-last flag, saturated), the mixer's output and the throttle (``O_*``), the position and altitude
  loops' PIDs, targets and throttle (``H_*``, ``V_*``), the hover throttle, the mode's straight-line path
  while the flight core flies it (a :data:`PATH` block), and the navigation filter's state (``K_*``,
  its history a ring of :data:`RING` rows).
* the configuration ``g`` (:data:`G`): gains and limits from the parameters (each PID's a :data:`GAINS`
  block), the task periods, and what the mode asked for (the kinds of target and the targets: constant
  over a run of quiet periods, but for the position, velocity and acceleration a path flown in the
  flight core gives at the mode's turns).
* the readings ``rd``: :data:`autopilot.hal.READINGS`.
"""

from __future__ import annotations

import math
from collections.abc import MutableSequence

from autopilot.hal import R_ROLL, R_VEL
from autopilot.layout import Layout

GRAVITY = 9.80665  # [m/s^2] what the firmware assumes (ArduPilot's GRAVITY_MSS)

#: a flight-core array (a numpy float64 array compiled, a list plain): floats by index
Floats = MutableSequence[float]

# --- a PID's state and its gains (blocks inside f and g) ---------------------------------------------------
PID = Layout("a PID's state")
P_I, P_D, P_OUT, P_LAST, P_HAS_LAST, P_SAT = PID.fields_of("P_I", "P_D", "P_OUT", "P_LAST", "P_HAS_LAST", "P_SAT")
PID_SIZE = PID.size

GAINS = Layout("a PID's gains")
GP_KP, GP_KI, GP_KD, GP_FF, GP_IMAX, GP_FLTD, GP_MIN, GP_MAX = GAINS.fields_of(
    "GP_KP", "GP_KI", "GP_KD", "GP_FF", "GP_IMAX", "GP_FLTD", "GP_MIN", "GP_MAX")   # (GP_FLTD: the D cut-off [Hz])
G_PID_SIZE = GAINS.size

# --- a straight-line path (autopilot.navigation.StraightLinePath), a block inside f ------------------------------
PATH = Layout("a straight-line path")
Q_START = PATH.field("Q_START", 3)           # NED [m]
Q_END = PATH.field("Q_END", 3)               # NED [m]
Q_UNIT = PATH.field("Q_UNIT", 3)             # the unit vector along it
Q_LENGTH, Q_SPEED_MAX, Q_ACCEL_MAX, Q_P, Q_END_SPEED, Q_PAUSED = PATH.fields_of(
    "Q_LENGTH", "Q_SPEED_MAX", "Q_ACCEL_MAX", "Q_P", "Q_END_SPEED", "Q_PAUSED")
Q_JERK = PATH.field("Q_JERK")                # the reference's jerk limit [m/s^3]; 0: none (see path_advance)
Q_S, Q_V, Q_A = PATH.fields_of("Q_S", "Q_V", "Q_A")   # the reference: distance along [m], speed [m/s], accel [m/s^2]
Q_POS = PATH.field("Q_POS", 3)               # the reference NED: position, velocity, acceleration
Q_VEL = PATH.field("Q_VEL", 3)
Q_ACCEL = PATH.field("Q_ACCEL", 3)
PATH_LEN = PATH.size

# --- GUIDED's attitude target (autopilot.navigation.AttitudeTarget), a block inside f in a path's place ---------------
ATTITUDE_TARGET = Layout("an attitude target")
AT_ANGLES = ATTITUDE_TARGET.field("AT_ANGLES", 3)   # roll, pitch, yaw [rad] as given, moved by the body rates
AT_RATES = ATTITUDE_TARGET.field("AT_RATES", 3)     # body rates [rad/s] (with AT_ROTATING)
AT_ROTATING, AT_CLIMB, AT_LEAN = ATTITUDE_TARGET.fields_of(
    "AT_ROTATING", "AT_CLIMB", "AT_LEAN")           # 1: body rates given; climb rate [m/s, up]; ANGLE_MAX [rad]
AT_LEAN_T = ATTITUDE_TARGET.field("AT_LEAN_T", 2)   # the roll and pitch targets, within ANGLE_MAX [rad]
ATTITUDE_TARGET_LEN = ATTITUDE_TARGET.size
assert ATTITUDE_TARGET_LEN <= PATH_LEN, "an attitude target takes a path's place"

# --- one axis's position/velocity covariance (a block inside f, per axis N, E, D) -----------------------------------
COV = Layout("an axis's covariance")
COV_PP, COV_PV, COV_VV = COV.fields_of("COV_PP", "COV_PV", "COV_VV")
COV_AXIS = COV.size
# ... and a horizontal axis's (N, E) beyond it: its estimate's acceleration error a [m/s^2] (the tilt, g x its angle) and
# that error's rate d [m/s^3] (the gyro bias, g x its rate), the states EKF3 has for them
HCOV = Layout("a horizontal axis's covariance beyond COV's")
HC_PA, HC_PD, HC_VA, HC_VD, HC_AA, HC_AD, HC_DD = HCOV.fields_of(
    "HC_PA", "HC_PD", "HC_VA", "HC_VD", "HC_AA", "HC_AD", "HC_DD")
HCOV_AXIS = HCOV.size

# --- a row of the navigation filter's history ------------------------------------------------------------------
RING = Layout("a row of the estimate's history")
KR_POS = RING.field("KR_POS", 3)             # position NED [m]
KR_VEL = RING.field("KR_VEL", 3)             # velocity NED [m/s]
RING_ROW = RING.size
RING_N = 101                                 # rows (0.25 s at 400 Hz: GPS1_DELAY_MS up to 250)

# --- the 10 Hz vehicle checks' state (autopilot.core.checks), a block inside f ----------------------------------
CHECKS = Layout("the 10 Hz checks' state")
CK_ACCEL = CHECKS.field("CK_ACCEL", 3)       # crash_check's 1 Hz filtered acceleration NED [m/s^2]
CK_CRASH_S, CK_AIRBORNE = CHECKS.fields_of("CK_CRASH_S", "CK_AIRBORNE")   # how long it has looked crashed [s]; 1: airborne
CK_CRASH_ERR, CK_CRASH_ACC = CHECKS.fields_of("CK_CRASH_ERR", "CK_CRASH_ACC")   # at the crash: error [deg], accel [m/s^2]
CK_BAT_V, CK_BAT_A, CK_BAT_MAH, CK_BAT_WH = CHECKS.fields_of(
    "CK_BAT_V", "CK_BAT_A", "CK_BAT_MAH", "CK_BAT_WH")   # the battery monitor: [V], [A], charge and energy used [mAh], [Wh]
CK_BELOW = CHECKS.field("CK_BELOW", 2)       # how long the voltage has been under the low, the critical level [s]
CK_BAT_LEVEL = CHECKS.field("CK_BAT_LEVEL")  # the battery failsafe's level (autopilot.battery OK, LOW, CRITICAL)
CK_DISARM_S = CHECKS.field("CK_DISARM_S")    # how long armed on the ground (the auto-disarm's timer) [s]
CHECKS_LEN = CHECKS.size

#: the readings the simulator's own state fills (R_ROLL .. R_VEL: SIMSTATE, AHRS2, the SIM backend)
SIM_READINGS = R_VEL + 3 - R_ROLL

# --- a row of the 10 Hz log records' values (autopilot.core.logrows), recorded by the flight core -----------------
LOGROW = Layout("a row of the 10 Hz log records")
LR_TIME = LOGROW.field("LR_TIME")            # the loop period's start [us]
LR_EST = LOGROW.field("LR_EST", 15)          # the estimate: roll, pitch, yaw, p, q, r, x, y, z, vx, vy, vz, ax, ay, az
LR_ACCEL_FRD = LOGROW.field("LR_ACCEL_FRD", 3)   # the specific force FRD (E_FX)
LR_LEAN_T = LOGROW.field("LR_LEAN_T", 2)     # the lean targets (H_ROLL_T, H_PITCH_T) [rad]
LR_ACT = LOGROW.field("LR_ACT", 4)           # the mixer's actuator outputs 0..1 (O_ACT)
LR_THROTTLE_OUT, LR_THROTTLE, LR_HOVER, LR_VEL_T_D = LOGROW.fields_of(
    "LR_THROTTLE_OUT", "LR_THROTTLE", "LR_HOVER", "LR_VEL_T_D")   # O_THROTTLE, V_THROTTLE, HOVER, V_VEL_T
LR_BAT = LOGROW.field("LR_BAT", 4)           # the battery monitor: voltage, current, mAh, Wh (CK_BAT_V ..)
LR_POS_T_D, LR_YAW_T = LOGROW.fields_of("LR_POS_T_D", "LR_YAW_T")   # the position target down [m], heading [rad]
LOGROW_LEN = LOGROW.size
LOG_ROWS = 64                                # rows one run of the flight core records at most (formatted after it)
#: what the 10 Hz records read beside their rows (the logger fills it before it packs them: autopilot.core.logrows)
LOGPACK = Layout("what the 10 Hz log records read beside their rows")
LK_MASK, LK_TICK, LK_THRUST_IN = LOGPACK.fields_of("LK_MASK", "LK_TICK", "LK_THRUST_IN")   # LOG_BITMASK; the first row's turn; NaN: none
LK_CAPACITY, LK_HOME_D, LK_UNIX_US = LOGPACK.fields_of("LK_CAPACITY", "LK_HOME_D", "LK_UNIX_US")   # [mAh]; home down [m]; RTC at boot
LK_ORIGIN = LOGPACK.field("LK_ORIGIN", 3)    # the EKF origin: lat, lon [deg], alt AMSL [m]
LK_PWM_MIN, LK_PWM_MAX = LOGPACK.fields_of("LK_PWM_MIN", "LK_PWM_MAX")   # MOT_PWM_MIN, MOT_PWM_MAX [us]
LK_RCIN = LOGPACK.field("LK_RCIN", 14)       # what RC channels 1-14 read [us]
LK_SERVO = LOGPACK.field("LK_SERVO", 10)     # outputs 5-14 as DO_SET_SERVO left them [us]
LK_WRITTEN, LK_DROPPED = LOGPACK.fields_of("LK_WRITTEN", "LK_DROPPED")   # out: records packed, dropped (a misfit)
LOGPACK_LEN = LOGPACK.size
#: a row of the 10 Hz records' table (one per record, in the order a turn writes them)
LOGREC = Layout("a row of the 10 Hz log records' table")
LRC_TYPE, LRC_FIELD0, LRC_FIELDS, LRC_MASK, LRC_SIZE = LOGREC.fields_of(
    "LRC_TYPE", "LRC_FIELD0", "LRC_FIELDS", "LRC_MASK", "LRC_SIZE")   # type id; its fields' rows; LOG_BITMASK bit; bytes
LOGREC_LEN = LOGREC.size

# --- f: the state ---------------------------------------------------------------------------------------
F = Layout("the flight core's state f")
E_ROLL, E_PITCH, E_YAW, E_P, E_Q, E_R, E_X, E_Y, E_Z, E_VX, E_VY, E_VZ, E_AX, E_AY, E_AZ = F.fields_of(
    "E_ROLL", "E_PITCH", "E_YAW", "E_P", "E_Q", "E_R", "E_X", "E_Y", "E_Z", "E_VX", "E_VY", "E_VZ", "E_AX", "E_AY",
    "E_AZ")
E_CR, E_SR, E_CP, E_SP, E_CY, E_SY = F.fields_of("E_CR", "E_SR", "E_CP", "E_SP", "E_CY", "E_SY")
E_FX = F.field("E_FX", 3)                    # the specific force FRD the estimate was made from
A_RATE_T = F.field("A_RATE_T", 3)            # the attitude loop's body-rate targets [rad/s]
A_ACCEL_T = F.field("A_ACCEL_T", 3)          # the rate loop's outputs, normalised
A_PID_ROLL = F.field("A_PID_ROLL", PID_SIZE)     # the rate PIDs
A_PID_PITCH = F.field("A_PID_PITCH", PID_SIZE)
A_PID_YAW = F.field("A_PID_YAW", PID_SIZE)
O_ROTOR = F.field("O_ROTOR", 4)              # the mixer: rotor-speed commands [rad/s]
O_ACT = F.field("O_ACT", 4)                  # actuator 0..1
O_LIMIT_RP, O_LIMIT_YAW, O_LIMIT_THRUST, O_THROTTLE = F.fields_of("O_LIMIT_RP", "O_LIMIT_YAW", "O_LIMIT_THRUST",
                                                                 "O_THROTTLE")
H_PID_N = F.field("H_PID_N", PID_SIZE)       # the horizontal velocity PIDs (cm/s -> cm/s^2)
H_PID_E = F.field("H_PID_E", PID_SIZE)
H_VEL_T = F.field("H_VEL_T", 2)              # the horizontal velocity [m/s] and acceleration [m/s^2] targets NE
H_ACCEL_T = F.field("H_ACCEL_T", 2)
H_ROLL_T, H_PITCH_T, H_LIMITED = F.fields_of("H_ROLL_T", "H_PITCH_T", "H_LIMITED")   # lean targets [rad]; lean limit hit
V_PID_VEL = F.field("V_PID_VEL", PID_SIZE)   # the vertical velocity and acceleration PIDs
V_PID_ACC = F.field("V_PID_ACC", PID_SIZE)
V_ACCEL_MEAS, V_VEL_T, V_ACCEL_T, V_THROTTLE = F.fields_of("V_ACCEL_MEAS", "V_VEL_T", "V_ACCEL_T",
                                                           "V_THROTTLE")   # filtered a_z, targets (NED), throttle
HOVER = F.field("HOVER")                     # the hover throttle, learned in flight (MOT_HOVER_LEARN)
PATH0 = F.field("PATH0", PATH_LEN)           # what the flight core flies for the mode (G_PATH): a path, a track
                                             # (PATH's layout) or an attitude target (ATTITUDE_TARGET's)
# the navigation filter (AHRS_EKF_TYPE 3, autopilot.core.navfilter)
K_Q = F.field("K_Q", 4)                      # attitude quaternion, body FRD to NED
K_BIAS = F.field("K_BIAS", 3)                # gyro bias estimate [rad/s]
K_COV = F.field("K_COV", 3 * COV_AXIS)       # per axis N, E, D: the position/velocity covariance (a COV block)
K_HCOV = F.field("K_HCOV", 2 * HCOV_AXIS)    # per axis N, E: the rest of its covariance (an HCOV block)
K_CORE = F.field("K_CORE", 6)                # the filter's own position and velocity NED, which the output (E_X..E_VZ,
                                             # what the controllers fly on) follows (EKF3's output observer)
K_BARO0, K_HGT_OFS = F.fields_of("K_BARO0", "K_HGT_OFS")   # the barometer's reference [Pa]; the height (down) it stands for [m]
K_TR_VEL, K_TR_POS, K_TR_HGT, K_TR_MAG = F.fields_of("K_TR_VEL", "K_TR_POS", "K_TR_HGT",
                                                     "K_TR_MAG")   # innovation test ratios (EKF3's)
K_TIME = F.field("K_TIME")                   # the filter's clock [s]
K_POS_PASS, K_VEL_PASS, K_HGT_PASS = F.fields_of("K_POS_PASS", "K_VEL_PASS", "K_HGT_PASS")   # when each last passed [s]
K_STATE, K_AID = F.fields_of("K_STATE", "K_AID")   # 0 not aligned, 1 aligned; 0 no aiding (AID_NONE), 1 GPS
K_POS_TIMEOUT, K_VEL_TIMEOUT, K_HGT_TIMEOUT = F.fields_of("K_POS_TIMEOUT", "K_VEL_TIMEOUT", "K_HGT_TIMEOUT")
K_CONST_POS = F.field("K_CONST_POS", 2)      # AID_NONE's held position NE [m]
K_CONST_T = F.field("K_CONST_T")             # when it was last fused [s]
K_VIBE_FLOOR = F.field("K_VIBE_FLOOR", 3)    # AP_InertialSensor's vibration: the accel's 5 Hz floor ...
K_VIBE_SQ = F.field("K_VIBE_SQ", 3)          # ... and its 2 Hz mean square
# the sensors as the firmware last read them
K_SNS_GYRO = F.field("K_SNS_GYRO", 3)        # [rad/s] FRD
K_SNS_ACCEL = F.field("K_SNS_ACCEL", 3)      # [m/s^2] FRD
K_SNS_MAG = F.field("K_SNS_MAG", 3)          # [gauss] FRD
K_SNS_PRESSURE, K_SNS_TEMPERATURE = F.fields_of("K_SNS_PRESSURE", "K_SNS_TEMPERATURE")   # [Pa], [degC]
K_SNS_BATTERY_V, K_SNS_BATTERY_A = F.fields_of("K_SNS_BATTERY_V", "K_SNS_BATTERY_A")      # [V], [A]
# the last GPS fix
K_GPS_FIX, K_GPS_SATS, K_GPS_HDOP, K_GPS_LAT, K_GPS_LON, K_GPS_ALT = F.fields_of(
    "K_GPS_FIX", "K_GPS_SATS", "K_GPS_HDOP", "K_GPS_LAT", "K_GPS_LON", "K_GPS_ALT")   # ([deg], [deg], [m] AMSL)
K_GPS_VEL = F.field("K_GPS_VEL", 3)          # [m/s] NED
K_GPS_TIME = F.field("K_GPS_TIME")           # the filter's clock when it arrived [s]
K_SIM = F.field("K_SIM", SIM_READINGS)       # the simulator's state from the readings (R_ROLL..R_VEL: SIMSTATE, AHRS2)
# counts of the filter's events, for its messages
K_EV_ALIGNED, K_EV_GPS, K_EV_NO_AID, K_EV_RESET = F.fields_of("K_EV_ALIGNED", "K_EV_GPS", "K_EV_NO_AID",
                                                              "K_EV_RESET")
K_RING_HEAD = F.field("K_RING_HEAD")
K_ACC_BIAS = F.field("K_ACC_BIAS")           # the accelerometer's vertical bias estimate (earth frame) [m/s^2]
K_BARO_N = F.field("K_BARO_N")               # barometer samples in the ground calibration so far
K_BARO_T, K_MAG_T = F.fields_of("K_BARO_T", "K_MAG_T")   # when the barometer and the compass last gave a sample [s]
K_RING = F.field("K_RING", RING_ROW * RING_N)   # the estimate's history, RING rows
CK0 = F.field("CK0", CHECKS_LEN)             # the 10 Hz vehicle checks' state (a CHECKS block)
CK_KEEP = F.field("CK_KEEP", CHECKS_LEN)     # ... as it was before the flight core tried a turn of them
LOG_N = F.field("LOG_N")                     # rows of the 10 Hz log records the flight core has recorded
F_LEN = F.size

# --- g: the configuration -------------------------------------------------------------------------------
G = Layout("the flight core's configuration g")
G_PID_ROLL = G.field("G_PID_ROLL", G_PID_SIZE)   # the rate PIDs' gains
G_PID_PITCH = G.field("G_PID_PITCH", G_PID_SIZE)
G_PID_YAW = G.field("G_PID_YAW", G_PID_SIZE)
G_ANGLE_P = G.field("G_ANGLE_P", 3)          # ATC_ANG_*_P, roll pitch yaw
G_RATE_MAX = G.field("G_RATE_MAX", 3)        # ATC_RATE_*_MAX [rad/s]
G_SLEW_YAW = G.field("G_SLEW_YAW")           # ATC_SLEW_YAW [rad/s]
G_ACCEL_MAX = G.field("G_ACCEL_MAX", 3)      # ATC_ACCEL_*_MAX [rad/s^2]
G_ROLL_F = G.field("G_ROLL_F", 4)            # the mixer's factors per motor
G_PITCH_F = G.field("G_PITCH_F", 4)
G_YAW_F = G.field("G_YAW_F", 4)
G_EXPO, G_SPIN_MIN, G_SPIN_MAX, G_YAW_HEADROOM, G_OMEGA_MAX = G.fields_of(
    "G_EXPO", "G_SPIN_MIN", "G_SPIN_MAX", "G_YAW_HEADROOM", "G_OMEGA_MAX")
G_COS_TILT_MIN = G.field("G_COS_TILT_MIN")
G_XY = G.field("G_XY")                       # the horizontal target: XY_POS, XY_VEL, XY_ANGLE or XY_RATE
G_ROLL_T, G_PITCH_T, G_YAW_T, G_YAW_RATE_FF = G.fields_of("G_ROLL_T", "G_PITCH_T", "G_YAW_T",
                                                          "G_YAW_RATE_FF")   # XY_ANGLE's lean angles; the heading [rad]
G_RATE_FRD = G.field("G_RATE_FRD", 3)        # XY_RATE's body-rate targets
G_Z = G.field("G_Z")                         # the vertical target: Z_POS, Z_VEL or Z_THRUST
G_BOOST, G_THRUST = G.fields_of("G_BOOST", "G_THRUST")   # the angle boost applies (1/0); Z_THRUST's throttle
G_SYSID_RATE = G.field("G_SYSID_RATE", 3)    # SYSTEMID's injections
G_SYSID_MIX = G.field("G_SYSID_MIX", 3)
G_ACTIVE = G.field("G_ACTIVE")               # 1: the cascade flies the vehicle (armed, not landed, motors not stopped)
G_DT = G.field("G_DT")                       # the loop period: the rate task's dt [s]
G_DT_ATT, G_ATT_DIV = G.fields_of("G_DT_ATT", "G_ATT_DIV")   # the attitude task's dt [s] and its divider of the loop rate
G_DT_XY, G_XY_DIV, G_DT_Z, G_Z_DIV = G.fields_of("G_DT_XY", "G_XY_DIV", "G_DT_Z", "G_Z_DIV")   # position_xy's, altitude's
G_POS_T = G.field("G_POS_T", 3)              # the position target NED [m]
G_VEL_FF = G.field("G_VEL_FF", 3)            # velocity [m/s]
G_ACCEL_FF = G.field("G_ACCEL_FF", 2)        # acceleration NE [m/s^2]
G_HPID = G.field("G_HPID", G_PID_SIZE)       # the horizontal velocity PIDs' gains (both axes)
G_HPOS_P, G_SPEED_MAX, G_LEAN_MAX = G.fields_of("G_HPOS_P", "G_SPEED_MAX", "G_LEAN_MAX")   # PSC_POSXY_P, WPNAV_SPEED [m/s], ANGLE_MAX [rad]
G_VPID_VEL = G.field("G_VPID_VEL", G_PID_SIZE)   # the vertical PIDs' gains
G_VPID_ACC = G.field("G_VPID_ACC", G_PID_SIZE)
G_VPOS_P, G_SPEED_UP, G_SPEED_DN, G_ACC_FILTER = G.fields_of("G_VPOS_P", "G_SPEED_UP", "G_SPEED_DN",
                                                             "G_ACC_FILTER")   # PSC_POSZ_P, [m/s], [m/s], PSC_ACCZ_FLTE
G_HOVER_LEARN = G.field("G_HOVER_LEARN")     # MOT_HOVER_LEARN
G_LAND_WATCH, G_LAND_DIV = G.fields_of("G_LAND_WATCH", "G_LAND_DIV")   # 1: stop at the land detector's trigger; its divider
G_PATH, G_MODE_DIV, G_DT_MODE = G.fields_of("G_PATH", "G_MODE_DIV", "G_DT_MODE")   # what the core flies for the mode: PATH_*
G_DESCENT_HOME_D, G_DESCENT_LOW_ALT, G_DESCENT_HIGH, G_DESCENT_SLOW = G.fields_of(
    "G_DESCENT_HOME_D", "G_DESCENT_LOW_ALT", "G_DESCENT_HIGH", "G_DESCENT_SLOW")   # home down, LAND_ALT_LOW [m], speeds [m/s]
G_SRTL_WATCH, G_SRTL_DIV, G_SRTL_ACCURACY = G.fields_of("G_SRTL_WATCH", "G_SRTL_DIV", "G_SRTL_ACCURACY")
G_SRTL_LAST = G.field("G_SRTL_LAST", 3)      # the last breadcrumb NED [m]
G_EKF_TYPE = G.field("G_EKF_TYPE")           # AHRS_EKF_TYPE: 3 the navigation filter on the sensors, 10 the simulator's state
G_GPS_LAG = G.field("G_GPS_LAG")             # the GPS's lag the filter compensates [loop periods] (GPS1_DELAY_MS)
G_ORIGIN = G.field("G_ORIGIN", 3)            # the EKF origin: lat, lon [deg], alt [m]
G_LAT_M, G_LON_M = G.fields_of("G_LAT_M", "G_LON_M")   # metres per degree
G_DECL = G.field("G_DECL")                   # the declination [rad] (COMPASS_DEC, or the WMM's)
G_YAW_P, G_BIAS_I = G.fields_of("G_YAW_P", "G_BIAS_I")
G_GYRO_NSE, G_GBIAS_NSE = G.fields_of("G_GYRO_NSE", "G_GBIAS_NSE")   # EK3_GYRO_P_NSE [rad/s], EK3_GBIAS_P_NSE [rad/s^2]
G_TAU_OUT = G.field("G_TAU_OUT")             # EK3_TAU_OUTPUT [s]: the output's time constant
G_ACC_NSE, G_VEL_NSE, G_VELD_NSE, G_POS_NSE, G_ALT_NSE = G.fields_of(
    "G_ACC_NSE", "G_VEL_NSE", "G_VELD_NSE", "G_POS_NSE", "G_ALT_NSE")   # EK3_*_NSE
G_VEL_GATE, G_POS_GATE, G_HGT_GATE, G_MAG_GATE = G.fields_of(
    "G_VEL_GATE", "G_POS_GATE", "G_HGT_GATE", "G_MAG_GATE")   # EK3_*_I_GATE / 100 [sigma]
G_MAG_NSE, G_GLITCH_RAD, G_NOAID_NSE = G.fields_of("G_MAG_NSE", "G_GLITCH_RAD",
                                                   "G_NOAID_NSE")   # EK3_MAG_M_NSE [gauss], EK3_GLITCH_RAD [m], EK3_NOAID_M_NSE
G_RETRY_S, G_TILT_DRIFT_S = G.fields_of("G_RETRY_S", "G_TILT_DRIFT_S")   # EKF3's retry and tilt drift limits [s]
G_TILT_P_FREE = G.field("G_TILT_P_FREE")     # the accelerometer's pull on the tilt without GPS
G_ACC_BIAS_I = G.field("G_ACC_BIAS_I")       # the vertical accelerometer bias's integral gain on the height innovation
G_TWITCH, G_TWITCH_AXIS, G_TWITCH_RATE = G.fields_of("G_TWITCH", "G_TWITCH_AXIS",
                                                     "G_TWITCH_RATE")   # AUTOTUNE's twitch: TWITCH_*; body axis (0-2); [rad/s]
G_YAW_PROGRAM, G_YAW_GOAL, G_YAW_SLEW = G.fields_of("G_YAW_PROGRAM", "G_YAW_GOAL",
                                                    "G_YAW_SLEW")   # the mode's heading at its turns: YAW_*; [rad]; [rad/s]
G_ROI = G.field("G_ROI", 2)                  # YAW_ROI's region of interest NE [m]
# the 10 Hz vehicle checks (autopilot.core.checks) as the firmware last configured them
G_CK_WATCH, G_CK_DIV, G_DT_CK = G.fields_of("G_CK_WATCH", "G_CK_DIV", "G_DT_CK")   # 1: the core runs them; divider; dt [s]
G_ARMED, G_LANDED, G_HOME_D = G.fields_of("G_ARMED", "G_LANDED", "G_HOME_D")   # 1/0, 1/0 (land_complete), home down [m]
G_CRASH_ON = G.field("G_CRASH_ON")           # 1: FS_CRASH_CHECK set and the mode checks
G_BATT_CAP, G_BATT_LOW_V, G_BATT_LOW_MAH, G_BATT_CRT_V, G_BATT_CRT_MAH, G_BATT_TIMER = G.fields_of(
    "G_BATT_CAP", "G_BATT_LOW_V", "G_BATT_LOW_MAH", "G_BATT_CRT_V", "G_BATT_CRT_MAH", "G_BATT_TIMER")   # BATT_*
G_DISARM_ON, G_DISARM_DELAY = G.fields_of("G_DISARM_ON", "G_DISARM_DELAY")   # 1: the mode auto-disarms; DISARM_DELAY [s]
G_EKF_WATCH, G_EKF_THRESH = G.fields_of("G_EKF_WATCH", "G_EKF_THRESH")   # 1: a failing ekf_check is news; FS_EKF_THRESH
G_EV_SEEN = G.field("G_EV_SEEN", 4)          # the filter's event counts its messages were told for (K_EV_*)
G_LOG_WATCH, G_LOG_DIV = G.fields_of("G_LOG_WATCH", "G_LOG_DIV")   # 1: the core records the logger's turns; its divider
G_LEN = G.size

# --- what the values of some fields mean ------------------------------------------------------------------------
EKF_TYPE_SIM = 10.0              # AHRS_EKF_TYPE 10: fly on the simulator's state (ArduPilot SITL's SIM backend)
# G_PATH: nothing; a straight line (f[PATH0]); a landing descent; a position moving at a velocity (GUIDED's
# position-and-velocity targets: f[PATH0]'s Q_POS, Q_VEL); a velocity changing at an acceleration (its velocity
# targets: Q_VEL, Q_ACCEL); an attitude target (ATTITUDE_TARGET's layout)
PATH_NONE, PATH_LINE, PATH_DESCENT, PATH_POSVEL, PATH_VEL, PATH_ATTITUDE = 0.0, 1.0, 2.0, 3.0, 4.0, 5.0
# G_YAW_PROGRAM (ArduCopter's AutoYaw modes): the heading as it is; a fixed heading (at a rate if G_YAW_SLEW > 0);
# turning at a rate; facing the direction of travel; facing a region of interest
YAW_KEEP, YAW_FIXED, YAW_RATE, YAW_FACE, YAW_ROI = 0.0, 1.0, 2.0, 3.0, 4.0
XY_POS, XY_VEL, XY_ANGLE, XY_RATE = 0.0, 1.0, 2.0, 3.0    # G_XY (autopilot.control.Targets.xy)
Z_POS, Z_VEL, Z_THRUST = 0.0, 1.0, 2.0                     # G_Z (autopilot.control.Targets.z)
# G_TWITCH: no twitch; an angle step (the angle loop's rate targets unslewed: AC_AttitudeControl without its
# input shaping, use_sqrt_controller(false)); a body-rate step on one axis, the others' rates held at zero
# (input_rate_step_bf_roll_pitch_yaw)
TWITCH_NONE, TWITCH_ANGLE, TWITCH_RATE = 0.0, 1.0, 2.0


def gain_set(kp: float, ki: float, kd: float, ff: float, imax: float, fltd: float, out_min: float = -math.inf,
             out_max: float = math.inf) -> list[float]:
    """A PID's gains as a :data:`GAINS` block."""
    block = [0.0] * G_PID_SIZE
    block[GP_KP], block[GP_KI], block[GP_KD], block[GP_FF] = kp, ki, kd, ff
    block[GP_IMAX], block[GP_FLTD], block[GP_MIN], block[GP_MAX] = imax, fltd, out_min, out_max
    return block
