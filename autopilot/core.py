"""The firmware's 400 Hz path over flat arrays -- estimate, position and altitude loops (hover learning
included), attitude loop, rate PIDs, angle boost, mixer -- as plain functions that run as Python and,
compiled with the world's sensors and physics into one flight core (``sitl/core/flightcore.py``), under numba
(issue 11).

This is the only copy of that arithmetic: :class:`autopilot.pid.PID`, :class:`autopilot.mixer.Motors`,
:class:`autopilot.estimator.Estimator` and the controllers of ``attitude.py``, ``position.py`` and
``control.py`` call these functions (or configure, reset and show the arrays they work on), so a flight
gives the same bits stepped through the objects, advanced through the flight core, or compiled
(``tests/test_flightcore.py``).  Python's ``min``/``max`` are written out as they compare
(``min(a, b)`` is ``b if b < a else a``) so that numba gives the same numbers.

The firmware owns the arrays (:class:`FastLoop`), float64:

* readings ``rd`` (:data:`autopilot.hal.READINGS_LEN`): the HAL's flat readings.
* state ``f`` (:data:`F_LEN`): the estimate (``E_*``), the attitude loop's rate targets and the rate PIDs'
  outputs, the three rate PIDs (integrator, derivative, output, last measurement, has-last flag,
  saturated: ``P_*``), the mixer's output and the throttle (``O_*``), the position and altitude loops'
  PIDs, targets and throttle (``H_*``, ``V_*``), the hover throttle, and the mode's straight-line path
  while the flight core flies it (``PATH0``, laid out as ``Q_*``).
* configuration ``g`` (:data:`G_LEN`): gains and limits from the parameters, the task periods, and what the
  mode asked for (the kinds of target and the targets: constant over a run of quiet periods, but for the
  position, velocity and acceleration a path flown in the flight core gives at the mode's turns).
"""

from __future__ import annotations

import math
from collections.abc import Callable, MutableSequence, Sequence
from typing import Any

from autopilot.atmosphere import baro_altitude, isa_pressure
from autopilot.hal import (
    R_ACCEL,
    R_BARO_NEW,
    R_BATTERY_A,
    R_BATTERY_V,
    R_GPS_FIX,
    R_GPS_LAT,
    R_GPS_LON,
    R_GPS_NEW,
    R_GPS_VEL,
    R_GYRO,
    R_IMU_ACCEL,
    R_MAG,
    R_MAG_NEW,
    R_PITCH,
    R_POS,
    R_PRESSURE,
    R_RATE,
    R_ROLL,
    R_VEL,
    R_YAW,
    READINGS_LEN,
)
from autopilot.hal import wrap_pi as wrap_pi  # (the one angle wrap, for the core's users too)

GRAVITY = 9.80665  # [m/s^2] what the firmware assumes (ArduPilot's GRAVITY_MSS)

# --- f: the state ---------------------------------------------------------------------------------------
#: a flight-core array (a numpy float64 array compiled, a list plain): floats by index
Floats = MutableSequence[float]

E_ROLL, E_PITCH, E_YAW, E_P, E_Q, E_R, E_X, E_Y, E_Z, E_VX, E_VY, E_VZ, E_AX, E_AY, E_AZ = range(15)
E_CR, E_SR, E_CP, E_SP, E_CY, E_SY = range(15, 21)
E_FX = 21                        # the specific force FRD the estimate was made from (3)
A_RATE_T = 24                    # the attitude loop's body-rate targets [rad/s] (3)
A_ACCEL_T = 27                   # the rate loop's outputs, normalised (3)
PID0 = 30                        # three rate PIDs, PID_SIZE values each
P_I, P_D, P_OUT, P_LAST, P_HAS_LAST, P_SAT = range(6)
PID_SIZE = 6
O_ROTOR = 48                     # the mixer: rotor-speed commands [rad/s] (4)
O_ACT = 52                       # actuator 0..1 (4)
O_LIMIT_RP, O_LIMIT_YAW, O_LIMIT_THRUST, O_THROTTLE = 56, 57, 58, 59
H_PID_N, H_PID_E = 60, 66        # the horizontal velocity PIDs (cm/s -> cm/s^2), PID_SIZE values each
H_VEL_T, H_ACCEL_T = 72, 74      # the horizontal velocity [m/s] and acceleration [m/s^2] targets NE (2 each)
H_ROLL_T, H_PITCH_T, H_LIMITED = 76, 77, 78     # the lean-angle targets [rad]; the lean limit was hit
V_PID_VEL, V_PID_ACC = 79, 85    # the vertical velocity and acceleration PIDs
V_ACCEL_MEAS, V_VEL_T, V_ACCEL_T, V_THROTTLE = 91, 92, 93, 94   # filtered a_z, targets (NED), throttle
HOVER = 95                       # the hover throttle, learned in flight (MOT_HOVER_LEARN)
PATH0 = 96                       # the mode's straight-line path while the flight core flies it (PATH_LEN: Q_*)
# the navigation filter (AHRS_EKF_TYPE 3, :func:`nav_update`)
K_Q = 123                        # attitude quaternion, body FRD to NED (4)
K_BIAS = 127                     # gyro bias estimate [rad/s] (3)
K_COV = 130                      # per axis N, E, D: the position/velocity covariance pp, pv, vv (9)
K_BARO0, K_HGT_OFS = 139, 140    # the barometer's reference pressure [Pa]; the height (down) it stands for [m]
K_TR = 141                       # innovation test ratios (EKF3's): velocity, horizontal position, height, compass
K_TIME = 145                     # the filter's clock [s]
K_POS_PASS, K_VEL_PASS, K_HGT_PASS, K_GPS_LAST = 146, 147, 148, 149   # when each last passed; the last fix [s]
K_STATE, K_AID = 150, 151        # 0 not aligned, 1 aligned; 0 no aiding (AID_NONE), 1 GPS (AID_ABSOLUTE)
K_POS_TIMEOUT, K_VEL_TIMEOUT, K_HGT_TIMEOUT = 152, 153, 154
K_CONST_POS, K_CONST_T = 155, 157   # AID_NONE's held position NE [m] (2); when it was last fused [s]
K_VIBE_FLOOR, K_VIBE_SQ = 158, 161  # AP_InertialSensor's vibration: the accel's 5 Hz floor and 2 Hz mean square (3 each)
K_SNS = 164                      # the sensors as the firmware last read them: gyro, accel, compass, pressure, temperature,
                                 # battery voltage and current (13)
K_GPS = 177                      # the last GPS fix: fix type, satellites, HDOP, lat, lon, alt, velocity NED (3), time [s]
K_SIM = 187                      # the simulator's state from the readings (R_ROLL..R_VEL: SIMSTATE, AHRS2) (15)
K_EVENTS = 202                   # counts of the filter's events, for its messages: aligned, using GPS, stopped aiding,
                                 # position reset (4)
K_RING_HEAD = 206
K_PREV_GPS_V, K_PREV_INS_V = 207, 210   # the last fix's velocity, and the estimate's at its time (3 each)
K_ACC_BIAS = 213                 # the accelerometer's vertical bias estimate (earth frame) [m/s^2]
K_BARO_N = 214                   # barometer samples in the ground calibration so far
K_BARO_T, K_MAG_T = 215, 216     # when the barometer and the compass last gave a sample [s] (the barometer's
                                 # health: a sample within BARO_TIMEOUT_S)
K_RING = 217                     # the estimate's history: position, velocity NED per period (RING_N rows)
RING_N = 101                     # (0.25 s at 400 Hz: GPS1_DELAY_MS up to 250)
F_LEN = K_RING + 6 * RING_N

# --- g: the configuration -------------------------------------------------------------------------------
G_PID0 = 0                       # three rate PIDs' kp, ki, kd, ff, imax, fltd, out_min, out_max
G_PID_SIZE = 8
G_ANGLE_P, G_RATE_MAX, G_SLEW_YAW, G_ACCEL_MAX = 24, 27, 30, 31
G_ROLL_F, G_PITCH_F, G_YAW_F = 34, 38, 42
G_EXPO, G_SPIN_MIN, G_SPIN_MAX, G_YAW_HEADROOM, G_OMEGA_MAX = 46, 47, 48, 49, 50
G_COS_TILT_MIN = 51
G_XY = 52                        # the horizontal target: XY_POS, XY_VEL, XY_ANGLE or XY_RATE
G_ROLL_T, G_PITCH_T, G_YAW_T, G_YAW_RATE_FF = 53, 54, 55, 56   # XY_ANGLE's lean angles; the heading [rad]
G_RATE_FRD = 57                  # XY_RATE's body-rate targets (3)
G_Z = 60                         # the vertical target: Z_POS, Z_VEL or Z_THRUST
G_BOOST, G_THRUST = 61, 62       # the angle boost applies (1/0); Z_THRUST's throttle
G_SYSID_RATE, G_SYSID_MIX = 63, 66   # SYSTEMID's injections (3 each)
G_ACTIVE = 69                    # 1: the cascade flies the vehicle (armed, not landed, motors not stopped)
G_DT = 70                        # the loop period: the rate task's dt [s]
G_DT_ATT, G_ATT_DIV = 71, 72     # the attitude task's dt [s] and its divider of the loop rate
G_DT_XY, G_XY_DIV, G_DT_Z, G_Z_DIV = 73, 74, 75, 76   # the same of the position_xy and altitude tasks
G_POS_T, G_VEL_FF, G_ACCEL_FF = 77, 80, 83   # the position target NED [m], velocity [m/s] (3 each), accel NE (2)
G_HPID = 85                      # the horizontal velocity PIDs' gains (both axes), G_PID_SIZE values
G_HPOS_P, G_SPEED_MAX, G_LEAN_MAX = 93, 94, 95   # PSC_POSXY_P, WPNAV_SPEED [m/s], ANGLE_MAX [rad]
G_VPID_VEL, G_VPID_ACC = 96, 104     # the vertical PIDs' gains
G_VPOS_P, G_SPEED_UP, G_SPEED_DN, G_ACC_FILTER = 112, 113, 114, 115   # PSC_POSZ_P, [m/s], [m/s], PSC_ACCZ_FLTE
G_HOVER_LEARN = 116              # MOT_HOVER_LEARN
G_LAND_WATCH, G_LAND_DIV = 117, 118   # 1: stop quiet periods at the land detector's trigger; its divider
G_PATH, G_MODE_DIV, G_DT_MODE = 119, 120, 121   # what the core flies for the mode at its turns: PATH_*
G_DESCENT = 122                  # PATH_DESCENT's home down [m], LAND_ALT_LOW [m], speeds above, below [m/s]
G_SRTL_WATCH, G_SRTL_DIV, G_SRTL_ACCURACY = 126, 127, 128   # 1: stop where SmartRTL would record; its divider
G_SRTL_LAST = 129                # the last breadcrumb NED [m] (3)
G_EKF_TYPE = 132                 # AHRS_EKF_TYPE: 3 the navigation filter on the sensors, 10 the simulator's state
G_GPS_LAG = 133                  # the GPS's lag the filter compensates [loop periods] (GPS1_DELAY_MS)
G_ORIGIN, G_LAT_M, G_LON_M = 134, 137, 138   # the EKF origin (lat, lon [deg], alt [m]); metres per degree
G_DECL = 139                     # the declination [rad] (COMPASS_DEC, or the WMM's)
G_TILT_P, G_YAW_P, G_BIAS_I, G_GPS_TILT = 140, 141, 142, 143   # the attitude filter's gains
G_ACC_NSE, G_VEL_NSE, G_VELD_NSE, G_POS_NSE, G_ALT_NSE = 144, 145, 146, 147, 148   # EK3_*_NSE
G_VEL_GATE, G_POS_GATE, G_HGT_GATE, G_MAG_GATE = 149, 150, 151, 152   # EK3_*_I_GATE / 100 [sigma]
G_MAG_NSE, G_GLITCH_RAD, G_NOAID_NSE = 153, 154, 155    # EK3_MAG_M_NSE [gauss], EK3_GLITCH_RAD [m], EK3_NOAID_M_NSE
G_RETRY_S, G_TILT_DRIFT_S = 156, 157     # EKF3's position retry time and tilt drift limit without aiding [s]
G_TILT_P_FREE, G_BIAS_GPS = 158, 159     # the accelerometer's pull without GPS velocities; the GPS tilt's share in the bias
G_ACC_BIAS_I = 160               # the vertical accelerometer bias's integral gain on the height innovation
G_TWITCH, G_TWITCH_AXIS, G_TWITCH_RATE = 161, 162, 163   # AUTOTUNE's twitch: TWITCH_*; the body axis (0-2) and
                                 # the rate [rad/s] of TWITCH_RATE
G_LEN = 164

VEL_NOISE_S = 0.1                # [s] the velocity's process noise per second is EK3_ACC_P_NSE^2 x this: more than the
                                 # accelerometer's alone, for the attitude and bias errors EKF3 has states for
BARO_SAMPLES = 8.0               # loop-rate barometer samples per sample EKF3 fuses (its 50 Hz): each is fused with
                                 # EK3_ALT_M_NSE^2 x this, the same information per second
SAMPLE_GAP_MAX = 10.0            # a compass or barometer sample's correction counts for at most this many periods
BARO_CAL_HZ = 0.2                # the barometer's ground calibration, refreshed at rest on the ground
BARO_TIMEOUT_S = 0.5             # AP_Baro's BARO_TIMEOUT_MS: no sample for this long, unhealthy
EKF_TYPE_SIM = 10.0              # AHRS_EKF_TYPE 10: fly on the simulator's state (ArduPilot SITL's SIM backend)

PATH_NONE, PATH_LINE, PATH_DESCENT = 0.0, 1.0, 2.0   # G_PATH: nothing; a straight line (f[PATH0]); a landing

# --- a straight-line path (autopilot.navigation.StraightLinePath): PATH_LEN values from an offset ----------
Q_START, Q_END, Q_UNIT = 0, 3, 6             # NED [m], NED [m], the unit vector along it (3 each)
Q_LENGTH, Q_SPEED_MAX, Q_ACCEL_MAX, Q_P, Q_END_SPEED, Q_PAUSED = 9, 10, 11, 12, 13, 14
Q_S, Q_V, Q_A = 15, 16, 17                   # the reference: distance along [m], speed [m/s], accel [m/s^2]
Q_POS, Q_VEL, Q_ACCEL = 18, 21, 24           # the reference NED: position, velocity, acceleration (3 each)
PATH_LEN = 27
ARRIVED_M = 0.005          # the reference snaps to the end this close, once slow
ARRIVED_MPS = 0.01

XY_POS, XY_VEL, XY_ANGLE, XY_RATE = 0.0, 1.0, 2.0, 3.0    # autopilot.control.Targets.xy
# G_TWITCH: no twitch; an angle step (the angle loop's rate targets unslewed: AC_AttitudeControl without its
# input shaping, use_sqrt_controller(false)); a body-rate step on one axis, the others' rates held at zero
# (input_rate_step_bf_roll_pitch_yaw)
TWITCH_NONE, TWITCH_ANGLE, TWITCH_RATE = 0.0, 1.0, 2.0
Z_POS, Z_VEL, Z_THRUST = 0.0, 1.0, 2.0                     # autopilot.control.Targets.z
CM = 100.0                       # ArduCopter's position controller works in cm
HOVER_TC_S = 10.0                # AP_MOTORS_THST_HOVER_TC: time constant of the hover-throttle learning
HOVER_MIN, HOVER_MAX = 0.125, 0.6875     # AP_MOTORS_THST_HOVER_MIN / _MAX
HOVER_LEVEL_RAD = math.radians(5.0)      # update_throttle_hover learns only within 5 deg of level
# AC_ATTITUDE_ACCEL_RP_CONTROLLER_MIN/MAX_RADSS, _Y_: the square-root controller's acceleration bounds [rad/s^2]
ACCEL_RP_MIN, ACCEL_RP_MAX = math.radians(40.0), math.radians(720.0)
ACCEL_Y_MIN, ACCEL_Y_MAX = math.radians(10.0), math.radians(120.0)
THR_MIX_MAX = 0.5                # ArduCopter's ATC_THR_MIX_MAX (autopilot.control's)


def estimate(f: Floats, g: Floats, rd: Floats) -> bool:
    """Estimator.update from the flat readings: the navigation filter on the sensors (AHRS_EKF_TYPE 3,
    :func:`nav_update`) or the simulator's state (10, :func:`estimate_sim`); False (the estimate untouched)
    if the readings it flies on are not finite."""
    if g[G_EKF_TYPE] == EKF_TYPE_SIM:
        if not estimate_sim(f, rd):
            return False
        f[K_TIME] += g[G_DT]
        record_sensors(f, g, rd)
        return True
    return nav_update(f, g, rd)


def estimate_sim(f: Floats, rd: Floats) -> bool:
    """The estimate is the simulator's state (AHRS_EKF_TYPE 10)."""
    roll, pitch, yaw = rd[R_ROLL], rd[R_PITCH], rd[R_YAW]
    return estimate_trig(f, rd, math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch), math.cos(yaw),
                         math.sin(yaw))


def estimate_trig(f: Floats, rd: Floats, cr: float, sr: float, cp: float, sp: float, cy: float, sy: float) -> bool:
    """:func:`estimate` with the cosines and sines of the readings' roll, pitch and yaw known."""
    roll, pitch, yaw = rd[R_ROLL], rd[R_PITCH], rd[R_YAW]
    p, q, r = rd[R_RATE], rd[R_RATE + 1], rd[R_RATE + 2]
    fx, fy, fz = rd[R_ACCEL], rd[R_ACCEL + 1], rd[R_ACCEL + 2]
    if not math.isfinite(roll + pitch + yaw + (0 + p + q + r) + (0 + fx + fy + fz)
                         + (0 + rd[R_POS] + rd[R_POS + 1] + rd[R_POS + 2])
                         + (0 + rd[R_VEL] + rd[R_VEL + 1] + rd[R_VEL + 2])):
        return False
    f[E_ROLL], f[E_PITCH], f[E_YAW] = roll, pitch, yaw
    f[E_P], f[E_Q], f[E_R] = p, q, r
    f[E_X], f[E_Y], f[E_Z] = rd[R_POS], rd[R_POS + 1], rd[R_POS + 2]
    f[E_VX], f[E_VY], f[E_VZ] = rd[R_VEL], rd[R_VEL + 1], rd[R_VEL + 2]
    f[E_CR], f[E_SR], f[E_CP], f[E_SP], f[E_CY], f[E_SY] = cr, sr, cp, sp, cy, sy
    f[E_FX], f[E_FX + 1], f[E_FX + 2] = fx, fy, fz
    f[E_AX] = cp * cy * fx + (sr * sp * cy - cr * sy) * fy + (cr * sp * cy + sr * sy) * fz
    f[E_AY] = cp * sy * fx + (sr * sp * sy + cr * cy) * fy + (cr * sp * sy - sr * cy) * fz
    f[E_AZ] = -sp * fx + sr * cp * fy + cr * cp * fz + GRAVITY
    return True


def record_sensors(f: Floats, g: Floats, rd: Floats) -> None:
    """The sensors as the firmware read them this period (for its telemetry: RAW_IMU, SCALED_PRESSURE,
    GPS_RAW_INT; SIMSTATE and AHRS2 the simulator's state), the GPS fix when one arrived, and the IMU's
    vibration levels (AP_InertialSensor::calc_vibration_and_clipping: the mean square, low-passed at 2 Hz, of
    the accelerometer less its 5 Hz low-pass floor)."""
    for i in range(11):
        f[K_SNS + i] = rd[R_GYRO + i]
    f[K_SNS + 11], f[K_SNS + 12] = rd[R_BATTERY_V], rd[R_BATTERY_A]
    for i in range(15):
        f[K_SIM + i] = rd[i]
    if rd[R_GPS_NEW] != 0.0:
        for i in range(9):
            f[K_GPS + i] = rd[R_GPS_FIX + i]
        f[K_GPS + 9] = f[K_TIME]
    if rd[R_BARO_NEW] != 0.0:
        f[K_BARO_T] = f[K_TIME]
    dt = g[G_DT]
    floor_alpha = lowpass_alpha(5.0, dt)
    vibe_alpha = lowpass_alpha(2.0, dt)
    for i in range(3):
        a = rd[R_IMU_ACCEL + i]
        if math.isfinite(a):
            f[K_VIBE_FLOOR + i] += floor_alpha * (a - f[K_VIBE_FLOOR + i])
            d = a - f[K_VIBE_FLOOR + i]
            f[K_VIBE_SQ + i] += vibe_alpha * (d * d - f[K_VIBE_SQ + i])


def _fuse_position(f: Floats, axis: int, innovation: float, noise_var: float) -> float:
    """A Kalman update of one axis's position and velocity (state ``E_X + axis``, ``E_VX + axis``; covariance
    at ``K_COV + 3 axis``) with a position innovation of measurement variance ``noise_var``; returns the
    velocity correction [m/s]."""
    c = K_COV + 3 * axis
    pp, pv, vv = f[c], f[c + 1], f[c + 2]
    s = pp + noise_var
    kp, kv = pp / s, pv / s
    f[E_X + axis] += kp * innovation
    f[E_VX + axis] += kv * innovation
    f[c], f[c + 1], f[c + 2] = pp - kp * pp, pv - kp * pv, vv - kv * pv
    return kv * innovation


def _fuse_velocity(f: Floats, axis: int, innovation: float, noise_var: float) -> float:
    """:func:`_fuse_position` with a velocity innovation; returns the velocity correction [m/s]."""
    c = K_COV + 3 * axis
    pp, pv, vv = f[c], f[c + 1], f[c + 2]
    s = vv + noise_var
    kp, kv = pv / s, vv / s
    f[E_X + axis] += kp * innovation
    f[E_VX + axis] += kv * innovation
    f[c], f[c + 1], f[c + 2] = pp - kp * pv, pv - kv * pv, vv - kv * vv
    return kv * innovation


def _set_euler(f: Floats) -> None:
    """The estimate's Euler angles and their trigonometry from its quaternion (K_Q)."""
    q0, q1, q2, q3 = f[K_Q], f[K_Q + 1], f[K_Q + 2], f[K_Q + 3]
    r21, r22 = 2.0 * (q0 * q1 + q2 * q3), 1.0 - 2.0 * (q1 * q1 + q2 * q2)      # R_ned_frd's third row ...
    r10, r00 = 2.0 * (q0 * q3 + q1 * q2), 1.0 - 2.0 * (q2 * q2 + q3 * q3)      # ... and first column
    roll, yaw = math.atan2(r21, r22), math.atan2(r10, r00)
    sp = 2.0 * (q0 * q2 - q3 * q1)
    sp = 1.0 if sp > 1.0 else -1.0 if sp < -1.0 else sp
    pitch = math.asin(sp)
    f[E_ROLL], f[E_PITCH], f[E_YAW] = roll, pitch, yaw
    cp = math.sqrt(r21 * r21 + r22 * r22)           # the angles' cosines and sines from the matrix (no trigonometry)
    if cp > 1e-6:
        f[E_CR], f[E_SR] = r22 / cp, r21 / cp
        f[E_CP], f[E_SP] = cp, sp
        f[E_CY], f[E_SY] = r00 / cp, r10 / cp
    else:
        f[E_CR], f[E_SR] = math.cos(roll), math.sin(roll)
        f[E_CP], f[E_SP] = math.cos(pitch), math.sin(pitch)
        f[E_CY], f[E_SY] = math.cos(yaw), math.sin(yaw)


def _set_quaternion(f: Floats, roll: float, pitch: float, yaw: float) -> None:
    cr, sr = math.cos(0.5 * roll), math.sin(0.5 * roll)
    cp, sp = math.cos(0.5 * pitch), math.sin(0.5 * pitch)
    cy, sy = math.cos(0.5 * yaw), math.sin(0.5 * yaw)
    f[K_Q] = cr * cp * cy + sr * sp * sy
    f[K_Q + 1] = sr * cp * cy - cr * sp * sy
    f[K_Q + 2] = cr * sp * cy + sr * cp * sy
    f[K_Q + 3] = cr * cp * sy - sr * sp * cy


def _rotate_earth(f: Floats, ax: float, ay: float, az: float) -> None:
    """Turn the attitude by the small rotation vector (ax, ay, az) [rad] about the earth frame's axes."""
    q0, q1, q2, q3 = f[K_Q], f[K_Q + 1], f[K_Q + 2], f[K_Q + 3]
    hx, hy, hz = 0.5 * ax, 0.5 * ay, 0.5 * az       # dq = (1, h): q <- dq (x) q
    n0 = q0 - hx * q1 - hy * q2 - hz * q3
    n1 = q1 + hx * q0 + hy * q3 - hz * q2
    n2 = q2 - hx * q3 + hy * q0 + hz * q1
    n3 = q3 + hx * q2 - hy * q1 + hz * q0
    norm = math.sqrt(n0 * n0 + n1 * n1 + n2 * n2 + n3 * n3)
    f[K_Q], f[K_Q + 1], f[K_Q + 2], f[K_Q + 3] = n0 / norm, n1 / norm, n2 / norm, n3 / norm


def _mag_yaw_error(f: Floats, g: Floats, mx: float, my: float, mz: float) -> float:
    """The heading error (true less estimated) [rad] the compass shows: the field rotated into the earth frame
    by the estimate points ``decl`` east of north when the heading is right."""
    cr, sr, cp, sp, cy, sy = f[E_CR], f[E_SR], f[E_CP], f[E_SP], f[E_CY], f[E_SY]
    north = cp * cy * mx + (sr * sp * cy - cr * sy) * my + (cr * sp * cy + sr * sy) * mz
    east = cp * sy * mx + (sr * sp * sy + cr * cy) * my + (cr * sp * sy - sr * cy) * mz
    return wrap_pi(g[G_DECL] - math.atan2(east, north))


def _nav_align(f: Floats, g: Floats, rd: Floats) -> None:
    """The first sample: tilt from the accelerometer, heading from the compass (EKF3's tilt and yaw
    alignment), the barometer's reference where the vehicle is, the horizontal position unknown until GPS."""
    ax, ay, az = rd[R_IMU_ACCEL], rd[R_IMU_ACCEL + 1], rd[R_IMU_ACCEL + 2]
    roll = math.atan2(-ay, -az)
    pitch = math.atan2(ax, math.sqrt(ay * ay + az * az))
    _set_quaternion(f, roll, pitch, 0.0)
    _set_euler(f)
    mx, my, mz = rd[R_MAG], rd[R_MAG + 1], rd[R_MAG + 2]
    yaw = 0.0
    if math.isfinite(mx + my + mz) and mx * mx + my * my + mz * mz > 1e-6:
        yaw = _mag_yaw_error(f, g, mx, my, mz)
    _set_quaternion(f, roll, pitch, yaw)
    _set_euler(f)
    for i in range(3):
        f[K_BIAS + i] = 0.0
        c = K_COV + 3 * i
        f[c], f[c + 1], f[c + 2] = (100.0 if i < 2 else 1.0), 0.0, 1.0
    pressure = rd[R_PRESSURE]
    f[K_BARO0] = pressure if math.isfinite(pressure) and pressure > 0.0 else 101325.0
    f[K_BARO_N] = 1.0
    f[K_MAG_T] = f[K_TIME]
    f[K_HGT_OFS] = f[E_Z]
    now = f[K_TIME]
    f[K_POS_PASS] = f[K_VEL_PASS] = f[K_HGT_PASS] = f[K_CONST_T] = now
    f[K_CONST_POS], f[K_CONST_POS + 1] = f[E_X], f[E_Y]
    f[K_STATE] = 1.0
    f[K_EVENTS] += 1.0


def nav_converged(f: Floats, g: Floats, rd: Floats) -> None:
    """The filter as a long, steady flight would have left it where the readings' simulator state is (a test's
    start in flight): the estimate that state, aligned, using the GPS, the barometer calibrated on the ground
    at the origin, the vertical accelerometer bias learnt."""
    estimate_sim(f, rd)
    _set_quaternion(f, f[E_ROLL], f[E_PITCH], f[E_YAW])
    _set_euler(f)
    record_sensors(f, g, rd)
    for i in range(3):
        f[K_BIAS + i] = 0.0
        c = K_COV + 3 * i
        f[c], f[c + 1], f[c + 2] = g[G_POS_NSE] * g[G_POS_NSE], 0.0, g[G_VEL_NSE] * g[G_VEL_NSE]
    # the vertical accelerometer bias learnt: in steady flight all the acceleration the IMU shows is bias
    cr, sr, cp, sp = f[E_CR], f[E_SR], f[E_CP], f[E_SP]
    bias = -sp * rd[R_IMU_ACCEL] + sr * cp * rd[R_IMU_ACCEL + 1] + cr * cp * rd[R_IMU_ACCEL + 2] + GRAVITY
    f[K_ACC_BIAS] = bias if abs(bias) < 0.5 else 0.0
    f[K_BARO0] = isa_pressure(g[G_ORIGIN + 2])      # (calibrated on the ground at the origin, long ago)
    f[K_BARO_N] = 1.0e9
    f[K_MAG_T] = f[K_TIME]
    f[K_HGT_OFS] = 0.0
    now = f[K_TIME]
    f[K_POS_PASS] = f[K_VEL_PASS] = f[K_HGT_PASS] = f[K_GPS_LAST] = now
    f[K_STATE] = f[K_AID] = 1.0
    f[K_EVENTS] += 1.0
    f[K_EVENTS + 1] += 1.0
    for j in range(RING_N):
        b = K_RING + 6 * j
        for i in range(3):
            f[b + i] = f[E_X + i]
            f[b + 3 + i] = f[E_VX + i]
    for i in range(3):
        f[K_PREV_GPS_V + i] = f[K_PREV_INS_V + i] = f[E_VX + i]


def nav_update(f: Floats, g: Floats, rd: Floats) -> bool:
    """One period of the navigation filter (AHRS_EKF_TYPE 3): a complementary attitude filter on the gyro
    (its bias estimated), corrected towards gravity by the accelerometer and in heading by the compass, and
    in tilt by the GPS velocity's innovations; position and velocity integrated from the accelerometer and
    corrected by per-axis Kalman updates from the barometer (height) and the GPS (velocity, horizontal
    position; its lag compensated against the estimate's history), each behind EKF3's innovation gate and
    timeouts.  False (nothing changed) if the IMU's readings are not finite."""
    gx, gy, gz = rd[R_GYRO], rd[R_GYRO + 1], rd[R_GYRO + 2]
    ax, ay, az = rd[R_IMU_ACCEL], rd[R_IMU_ACCEL + 1], rd[R_IMU_ACCEL + 2]
    if not math.isfinite(gx + gy + gz + (0 + ax + ay + az)):
        return False
    dt = g[G_DT]
    f[K_TIME] += dt
    now = f[K_TIME]
    baro_gap = now - f[K_BARO_T]        # since the barometer's last sample [s] (record_sensors notes a new one)
    record_sensors(f, g, rd)
    if f[K_STATE] == 0.0:
        _nav_align(f, g, rd)
        f[E_P], f[E_Q], f[E_R] = gx, gy, gz
        f[E_VX] = f[E_VY] = f[E_VZ] = 0.0
        f[E_FX], f[E_FX + 1], f[E_FX + 2] = ax, ay, az
        f[E_AX] = f[E_AY] = f[E_AZ] = 0.0
        head = int(f[K_RING_HEAD])
        for j in range(RING_N):
            b = K_RING + 6 * j
            for i in range(3):
                f[b + i] = f[E_X + i]
                f[b + 3 + i] = 0.0
        if rd[R_GPS_NEW] != 0.0 and rd[R_GPS_FIX] >= 3.0 and math.isfinite(
                rd[R_GPS_LAT] + rd[R_GPS_LON] + rd[R_GPS_VEL] + rd[R_GPS_VEL + 1] + rd[R_GPS_VEL + 2]):
            _fuse_gps(f, g, rd, head, now)          # a fix at hand: the position at once
        return True
    # --- attitude: the gyro, less its bias, plus the corrections -------------------------------------------
    bx, by, bz = f[K_BIAS], f[K_BIAS + 1], f[K_BIAS + 2]
    cr, sr, cp, sp, cy, sy = f[E_CR], f[E_SR], f[E_CP], f[E_SP], f[E_CY], f[E_SY]
    r20, r21, r22 = -sp, sr * cp, cr * cp           # the earth's down axis in the body frame (R^T e_z)
    ex = ey = ez = 0.0
    norm = math.sqrt(ax * ax + ay * ay + az * az)
    if 0.9 * GRAVITY < norm < 1.1 * GRAVITY:        # near 1 g: the accelerometer points to gravity (e = f x -g_b)
        ux, uy, uz = ax / norm, ay / norm, az / norm
        ex, ey, ez = uy * (-r22) - uz * (-r21), uz * (-r20) - ux * (-r22), ux * (-r21) - uy * (-r20)
    mx, my, mz = rd[R_MAG], rd[R_MAG + 1], rd[R_MAG + 2]
    yaw_error = 0.0
    if rd[R_MAG_NEW] != 0.0 and math.isfinite(mx + my + mz):
        b2 = mx * mx + my * my + mz * mz
        if b2 > 1e-6:
            yaw_error = _mag_yaw_error(f, g, mx, my, mz)
            horizontal = math.sqrt(b2 - (r20 * mx + r21 * my + r22 * mz) ** 2)
            sigma = g[G_MAG_NSE] / (horizontal if horizontal > 0.01 else 0.01)
            ratio = yaw_error * yaw_error / (g[G_MAG_GATE] * g[G_MAG_GATE] * sigma * sigma)
            f[K_TR + 3] = ratio
            if ratio >= 1.0:
                yaw_error = 0.0             # gated out
            # one sample's correction for the periods since the last (at a period's rate, the same pull)
            periods = (now - f[K_MAG_T]) / dt
            f[K_MAG_T] = now
            yaw_error *= periods if periods < SAMPLE_GAP_MAX else SAMPLE_GAP_MAX
    kp, ky, ki = g[G_TILT_P], g[G_YAW_P], g[G_BIAS_I]
    if f[K_AID] == 0.0 or now - f[K_VEL_PASS] > 1.0:
        kp = g[G_TILT_P_FREE]           # no GPS velocity to see the tilt by: the accelerometer alone
    f[K_BIAS] = bx - ki * (ex + ky * yaw_error * r20) * dt
    f[K_BIAS + 1] = by - ki * (ey + ky * yaw_error * r21) * dt
    f[K_BIAS + 2] = bz - ki * (ez + ky * yaw_error * r22) * dt
    wx = gx - bx + kp * ex + ky * yaw_error * r20
    wy = gy - by + kp * ey + ky * yaw_error * r21
    wz = gz - bz + kp * ez + ky * yaw_error * r22
    q0, q1, q2, q3 = f[K_Q], f[K_Q + 1], f[K_Q + 2], f[K_Q + 3]
    h = 0.5 * dt
    n0 = q0 - h * (q1 * wx + q2 * wy + q3 * wz)
    n1 = q1 + h * (q0 * wx + q2 * wz - q3 * wy)
    n2 = q2 + h * (q0 * wy - q1 * wz + q3 * wx)
    n3 = q3 + h * (q0 * wz + q1 * wy - q2 * wx)
    qn = math.sqrt(n0 * n0 + n1 * n1 + n2 * n2 + n3 * n3)
    f[K_Q], f[K_Q + 1], f[K_Q + 2], f[K_Q + 3] = n0 / qn, n1 / qn, n2 / qn, n3 / qn
    _set_euler(f)
    f[E_P], f[E_Q], f[E_R] = gx - f[K_BIAS], gy - f[K_BIAS + 1], gz - f[K_BIAS + 2]
    # --- inertial navigation ----------------------------------------------------------------------------------
    cr, sr, cp, sp, cy, sy = f[E_CR], f[E_SR], f[E_CP], f[E_SP], f[E_CY], f[E_SY]
    f[E_FX], f[E_FX + 1], f[E_FX + 2] = ax, ay, az
    an = cp * cy * ax + (sr * sp * cy - cr * sy) * ay + (cr * sp * cy + sr * sy) * az
    ae = cp * sy * ax + (sr * sp * sy + cr * cy) * ay + (cr * sp * sy - sr * cy) * az
    ad = -sp * ax + sr * cp * ay + cr * cp * az + GRAVITY - f[K_ACC_BIAS]
    f[E_AX], f[E_AY], f[E_AZ] = an, ae, ad
    qv = g[G_ACC_NSE] * g[G_ACC_NSE] * VEL_NOISE_S * dt      # the velocity's process noise
    for i in range(3):
        a = an if i == 0 else ae if i == 1 else ad
        v = f[E_VX + i]
        f[E_X + i] += (v + 0.5 * a * dt) * dt
        f[E_VX + i] = v + a * dt
        c = K_COV + 3 * i
        pp, pv, vv = f[c], f[c + 1], f[c + 2]
        f[c] = pp + dt * (2.0 * pv + dt * vv)
        f[c + 1] = pv + dt * vv
        f[c + 2] = vv + qv
    head = int(f[K_RING_HEAD]) + 1
    if head >= RING_N:
        head = 0
    f[K_RING_HEAD] = head
    b = K_RING + 6 * head
    for i in range(3):
        f[b + i] = f[E_X + i]
        f[b + 3 + i] = f[E_VX + i]
    # --- height from the barometer ------------------------------------------------------------------------
    pressure = rd[R_PRESSURE]
    if rd[R_BARO_NEW] != 0.0 and math.isfinite(pressure) and pressure > 0.0:
        gap = baro_gap
        if gap > SAMPLE_GAP_MAX * dt:
            gap = SAMPLE_GAP_MAX * dt
        if g[G_ACTIVE] == 0.0 and abs(f[E_VZ]) < 0.2 and abs(f[E_Z] - f[K_HGT_OFS]) < 0.5:
            # at rest where the reference was taken, not flying: the ground calibration averages on (AP_Baro's
            # calibrate: the mean of the first second's samples, then a slow low-pass)
            n = f[K_BARO_N] + 1.0
            f[K_BARO_N] = n
            weight = 1.0 / n if n * gap < 1.0 else lowpass_alpha(BARO_CAL_HZ, gap)
            f[K_BARO0] += weight * (pressure - f[K_BARO0])
        down = f[K_HGT_OFS] - baro_altitude(pressure, f[K_BARO0])
        y = down - f[E_Z]
        var = g[G_ALT_NSE] * g[G_ALT_NSE] * BARO_SAMPLES
        gate = g[G_HGT_GATE]
        ratio = y * y / (gate * gate * (f[K_COV + 6] + var))
        f[K_TR + 2] = ratio
        if ratio < 1.0 or now - f[K_HGT_PASS] > g[G_RETRY_S]:
            _fuse_position(f, 2, y, var)
            f[K_ACC_BIAS] -= g[G_ACC_BIAS_I] * y * gap
            f[K_HGT_PASS] = now
    # --- GPS ----------------------------------------------------------------------------------------------------
    if rd[R_GPS_NEW] != 0.0 and rd[R_GPS_FIX] >= 3.0 and math.isfinite(
            rd[R_GPS_LAT] + rd[R_GPS_LON] + rd[R_GPS_VEL] + rd[R_GPS_VEL + 1] + rd[R_GPS_VEL + 2]):
        _fuse_gps(f, g, rd, head, now)
    elif f[K_AID] == 0.0 and now - f[K_CONST_T] >= 0.2:
        # AID_NONE: the last known position, loosely (EKF3's constant position mode, EK3_NOAID_M_NSE)
        f[K_CONST_T] = now
        var = g[G_NOAID_NSE] * g[G_NOAID_NSE]
        for i in range(2):
            _fuse_position(f, i, f[K_CONST_POS + i] - f[E_X + i], var)
    # --- timeouts (EKF3's setAidingMode) ----------------------------------------------------------------------
    if f[K_AID] != 0.0:
        retry = g[G_RETRY_S]
        f[K_POS_TIMEOUT] = 1.0 if now - f[K_POS_PASS] > retry else 0.0
        f[K_VEL_TIMEOUT] = 1.0 if now - f[K_VEL_PASS] > retry else 0.0
        last = f[K_POS_PASS] if f[K_POS_PASS] > f[K_VEL_PASS] else f[K_VEL_PASS]
        if now - last > g[G_TILT_DRIFT_S]:
            f[K_AID] = 0.0                   # "has stopped aiding": hold the position reached
            f[K_CONST_POS], f[K_CONST_POS + 1] = f[E_X], f[E_Y]
            f[K_CONST_T] = now
            f[K_EVENTS + 2] += 1.0
    f[K_HGT_TIMEOUT] = 1.0 if now - f[K_HGT_PASS] > g[G_RETRY_S] else 0.0
    return True


def _fuse_gps(f: Floats, g: Floats, rd: Floats, head: int, now: float) -> None:
    """A GPS fix: its position on the EKF origin's flat-earth scaling, compared with the estimate's history
    at the fix's time (G_GPS_LAG periods back); velocity and position each fused when their test ratio passes
    (EKF3's FuseVelPosNED), the position reset to the GPS when it has failed for the retry time or its
    uncertainty has grown past EK3_GLITCH_RAD; the first fix aligns the filter to the GPS."""
    north = (rd[R_GPS_LAT] - g[G_ORIGIN]) * g[G_LAT_M]
    east = (rd[R_GPS_LON] - g[G_ORIGIN + 1]) * g[G_LON_M]
    lag = int(g[G_GPS_LAG])
    if lag > RING_N - 1:
        lag = RING_N - 1
    old = head - lag
    if old < 0:
        old += RING_N
    b = K_RING + 6 * old
    yn, ye = north - f[b], east - f[b + 1]
    yv0, yv1, yv2 = rd[R_GPS_VEL] - f[b + 3], rd[R_GPS_VEL + 1] - f[b + 4], rd[R_GPS_VEL + 2] - f[b + 5]
    pos_var = g[G_POS_NSE] * g[G_POS_NSE]
    vel_var, veld_var = g[G_VEL_NSE] * g[G_VEL_NSE], g[G_VELD_NSE] * g[G_VELD_NSE]
    dx0 = dx1 = dx2 = dv0 = dv1 = dv2 = 0.0
    if f[K_AID] == 0.0:
        # the first fix (or the first after aiding stopped): the horizontal position and the velocity from it
        dx0, dx1 = yn, ye
        dv0, dv1, dv2 = yv0, yv1, yv2
        for i in range(3):
            c = K_COV + 3 * i
            if i < 2:
                f[c] = pos_var
            f[c + 1], f[c + 2] = 0.0, (vel_var if i < 2 else veld_var)
        f[K_AID] = 1.0
        f[K_POS_PASS] = f[K_VEL_PASS] = now
        f[K_TR] = f[K_TR + 1] = 0.0
        f[K_EVENTS + 1] += 1.0
    else:
        gate_v, gate_p = g[G_VEL_GATE], g[G_POS_GATE]
        sv = f[K_COV + 2] + f[K_COV + 5] + f[K_COV + 8] + 2.0 * vel_var + veld_var
        vel_ratio = (yv0 * yv0 + yv1 * yv1 + yv2 * yv2) / (gate_v * gate_v * sv)
        sp = f[K_COV] + f[K_COV + 3] + 2.0 * pos_var
        pos_ratio = (yn * yn + ye * ye) / (gate_p * gate_p * sp)
        f[K_TR], f[K_TR + 1] = vel_ratio, pos_ratio
        x0, x1, x2, v0, v1, v2 = f[E_X], f[E_Y], f[E_Z], f[E_VX], f[E_VY], f[E_VZ]
        if vel_ratio < 1.0 or f[K_VEL_TIMEOUT] != 0.0:
            _fuse_velocity(f, 0, yv0, vel_var)
            _fuse_velocity(f, 1, yv1, vel_var)
            _fuse_velocity(f, 2, yv2, veld_var)
            f[K_VEL_PASS] = now
            # the velocity the GPS gained since its last fix against what the inertial estimate gained over the
            # same interval (both at the fixes' times): their difference is the tilt error (g x tilt x time)
            interval = now - f[K_GPS_LAST]
            if interval < 1.0:
                dn = (rd[R_GPS_VEL] - f[K_PREV_GPS_V]) - (f[b + 3] - f[K_PREV_INS_V])
                de = (rd[R_GPS_VEL + 1] - f[K_PREV_GPS_V + 1]) - (f[b + 4] - f[K_PREV_INS_V + 1])
                k = g[G_GPS_TILT] / (GRAVITY * (interval if interval > g[G_DT] else g[G_DT]))
                rn, re = k * de, -k * dn
                _rotate_earth(f, rn, re, 0.0)
                _set_euler(f)
                # the gyro bias that turning would have taken, in the body frame (R^T r / interval)
                kb = g[G_BIAS_GPS] / (interval if interval > g[G_DT] else g[G_DT])
                cr, sr, cp, sp, cy, sy = f[E_CR], f[E_SR], f[E_CP], f[E_SP], f[E_CY], f[E_SY]
                f[K_BIAS] -= kb * (cp * cy * rn + cp * sy * re)
                f[K_BIAS + 1] -= kb * ((sr * sp * cy - cr * sy) * rn + (sr * sp * sy + cr * cy) * re)
                f[K_BIAS + 2] -= kb * ((cr * sp * cy + sr * sy) * rn + (cr * sp * sy - sr * cy) * re)
        if pos_ratio < 1.0 or f[K_POS_TIMEOUT] != 0.0:
            f[K_POS_PASS] = now
            if f[K_POS_TIMEOUT] != 0.0 or f[K_COV] + f[K_COV + 3] > g[G_GLITCH_RAD] * g[G_GLITCH_RAD]:
                # reset to the GPS (ResetPosition, ResetVelocity)
                f[E_X] += yn - (f[E_X] - x0)
                f[E_Y] += ye - (f[E_Y] - x1)
                f[E_VX] += yv0 - (f[E_VX] - v0)
                f[E_VY] += yv1 - (f[E_VY] - v1)
                f[K_COV], f[K_COV + 1], f[K_COV + 3], f[K_COV + 4] = pos_var, 0.0, pos_var, 0.0
                f[K_TR] = f[K_TR + 1] = 0.0
                f[K_POS_TIMEOUT] = f[K_VEL_TIMEOUT] = 0.0
                f[K_EVENTS + 3] += 1.0
            else:
                _fuse_position(f, 0, yn, pos_var)
                _fuse_position(f, 1, ye, pos_var)
        dx0, dx1, dx2 = f[E_X] - x0, f[E_Y] - x1, f[E_Z] - x2
        dv0, dv1, dv2 = f[E_VX] - v0, f[E_VY] - v1, f[E_VZ] - v2
        f[E_X], f[E_Y], f[E_Z], f[E_VX], f[E_VY], f[E_VZ] = x0, x1, x2, v0, v1, v2
    f[K_GPS_LAST] = now
    # the correction moves the estimate and its history since the fix's time alike
    f[E_X] += dx0
    f[E_Y] += dx1
    f[E_Z] += dx2
    f[E_VX] += dv0
    f[E_VY] += dv1
    f[E_VZ] += dv2
    for i in range(3):
        f[K_PREV_GPS_V + i] = rd[R_GPS_VEL + i]
    f[K_PREV_INS_V] = f[b + 3] + dv0       # (the history's row at the fix's time, corrected as below)
    f[K_PREV_INS_V + 1] = f[b + 4] + dv1
    f[K_PREV_INS_V + 2] = f[b + 5] + dv2
    i = old
    for _ in range(lag + 1):
        b = K_RING + 6 * i
        f[b] += dx0
        f[b + 1] += dx1
        f[b + 2] += dx2
        f[b + 3] += dv0
        f[b + 4] += dv1
        f[b + 5] += dv2
        i += 1
        if i >= RING_N:
            i = 0


def _limit(value: float, limit: float) -> float:
    """autopilot.attitude._limit: max(-limit, min(limit, value))."""
    if limit <= 0.0:
        return value
    v = value if value < limit else limit
    return v if v > -limit else -limit


def _slew(wanted: float, previous: float, step: float) -> float:
    """autopilot.attitude._slew."""
    if step <= 0.0:
        return wanted
    lo, hi = previous - step, previous + step
    return lo if wanted < lo else hi if wanted > hi else wanted


def _euler_rate_target(f: Floats, g: Floats, roll_rate: float, pitch_rate: float, yaw_rate: float, dt: float) -> None:
    """AttitudeController.set_euler_rate_target."""
    cr, sr, cp, sp = f[E_CR], f[E_SR], f[E_CP], f[E_SP]
    p_want = roll_rate - sp * yaw_rate
    q_want = cr * pitch_rate + sr * cp * yaw_rate
    r_want = -sr * pitch_rate + cr * cp * yaw_rate
    f[A_RATE_T] = _slew(p_want, f[A_RATE_T], g[G_ACCEL_MAX] * dt)
    f[A_RATE_T + 1] = _slew(q_want, f[A_RATE_T + 1], g[G_ACCEL_MAX + 1] * dt)
    f[A_RATE_T + 2] = _slew(r_want, f[A_RATE_T + 2], g[G_ACCEL_MAX + 2] * dt)


def _angle_rate(error: float, p: float, accel_max: float, accel_min_limit: float, accel_max_limit: float,
                twitch: float, dt: float) -> float:
    """AC_AttitudeControl::update_ang_vel_target_from_att_error, one axis: the angle error [rad] to a rate
    [rad/s] through the square-root controller at half the axis's acceleration limit (within ArduCopter's
    bounds), no faster than closing the error in one period; P alone in a twitch (use_sqrt_controller(false))
    or with no acceleration limit."""
    if twitch != TWITCH_NONE or accel_max <= 0.0:
        return p * error
    accel = accel_max * 0.5
    accel = accel_min_limit if accel < accel_min_limit else accel_max_limit if accel > accel_max_limit else accel
    rate = sqrt_controller(error, p, accel)
    step = abs(error) / dt if dt > 0.0 else math.inf
    return step if rate > step else -step if rate < -step else rate


def attitude(f: Floats, g: Floats, dt: float) -> None:
    """Cascade.attitude_task: AttitudeController.update_angle, or set_body_rate_target in ACRO; AUTOTUNE's
    twitches (G_TWITCH)."""
    if g[G_XY] == XY_RATE:
        for i in range(3):
            f[A_RATE_T + i] = _slew(_limit(g[G_RATE_FRD + i], g[G_RATE_MAX + i]), f[A_RATE_T + i],
                                    g[G_ACCEL_MAX + i] * dt)
        return
    twitch = g[G_TWITCH]
    roll_rate = _limit(_angle_rate(f[H_ROLL_T] - f[E_ROLL], g[G_ANGLE_P], g[G_ACCEL_MAX], ACCEL_RP_MIN, ACCEL_RP_MAX,
                                   twitch, dt), g[G_RATE_MAX])
    pitch_rate = _limit(_angle_rate(f[H_PITCH_T] - f[E_PITCH], g[G_ANGLE_P + 1], g[G_ACCEL_MAX + 1], ACCEL_RP_MIN,
                                    ACCEL_RP_MAX, twitch, dt), g[G_RATE_MAX + 1])
    yaw_rate = _limit(_limit(_angle_rate(wrap_pi(g[G_YAW_T] - f[E_YAW]), g[G_ANGLE_P + 2], g[G_ACCEL_MAX + 2],
                                         ACCEL_Y_MIN, ACCEL_Y_MAX, twitch, dt), g[G_SLEW_YAW]) + g[G_YAW_RATE_FF],
                      g[G_RATE_MAX + 2])
    if twitch == TWITCH_NONE:
        _euler_rate_target(f, g, roll_rate, pitch_rate, yaw_rate, dt)
        return
    if twitch == TWITCH_RATE:        # input_rate_step_bf_roll_pitch_yaw: the axis stepped, the others held at rest
        f[A_RATE_T], f[A_RATE_T + 1], f[A_RATE_T + 2] = 0.0, 0.0, 0.0
        f[A_RATE_T + int(g[G_TWITCH_AXIS])] = g[G_TWITCH_RATE]
        return
    _euler_rate_target(f, g, roll_rate, pitch_rate, yaw_rate, 0.0)    # (no slew: the angle step's P alone)


def lowpass_alpha(cutoff_hz: float, dt: float) -> float:
    """Smoothing factor of a first-order low-pass at ``cutoff_hz`` sampled every ``dt`` s (1 = no filter)."""
    if cutoff_hz <= 0.0:
        return 1.0
    rc = 1.0 / (2.0 * math.pi * cutoff_hz)
    return dt / (dt + rc)


def pid_update(f: Floats, b: int, g: Floats, gb: int, target: float, measurement: float, dt: float, limit: float,
               on_error: bool) -> float:
    """PID.update of the PID whose state starts at ``f[b]`` and gains at ``g[gb]``; ``on_error``: the
    derivative of the error (AC_PID's, the rate loops'), else of the measurement alone."""
    if not (dt > 0.0 and math.isfinite(dt) and math.isfinite(target) and math.isfinite(measurement)):
        return f[b + P_OUT]
    error = target - measurement
    kd = g[gb + 2]
    signal = error if on_error else -measurement
    if f[b + P_HAS_LAST] != 0.0 and kd != 0.0:
        raw = (signal - f[b + P_LAST]) / dt
        f[b + P_D] += lowpass_alpha(g[gb + 5], dt) * (raw - f[b + P_D])
    f[b + P_LAST] = signal
    f[b + P_HAS_LAST] = 1.0
    base = g[gb + 3] * target + g[gb] * error + kd * f[b + P_D]
    step = g[gb + 1] * error * dt
    integrator = f[b + P_I]
    unclamped = base + integrator + step
    out_min, out_max = g[gb + 6], g[gb + 7]
    if unclamped > out_max:
        blocked = step > 0.0
    elif unclamped < out_min:
        blocked = step < 0.0
    else:
        blocked = False
    if limit and step * integrator >= 0.0:
        blocked = True
    if not blocked:
        i = integrator + step
        imax = g[gb + 4]
        integrator = imax if i > imax else -imax if i < -imax else i
        f[b + P_I] = integrator
    out = base + integrator
    if out > out_max:
        out = out_max
        f[b + P_SAT] = 1.0
    elif out < out_min:
        out = out_min
        f[b + P_SAT] = 1.0
    else:
        f[b + P_SAT] = 0.0
    f[b + P_OUT] = out
    return out


def thrust_curve(thrust: float, expo: float) -> float:
    """AP_MotorsMulticopter::apply_thrust_curve_and_volt_scaling (no voltage scaling): the throttle
    ratio that gives the thrust fraction ``thrust`` (0..1) of a motor whose thrust is
    ``(1 - expo) * r + expo * r^2`` of its range."""
    thrust = 0.0 if thrust < 0.0 else 1.0 if thrust > 1.0 else thrust
    if expo == 0.0:
        return thrust
    return ((expo - 1.0) + math.sqrt((1.0 - expo) * (1.0 - expo) + 4.0 * expo * thrust)) / (2.0 * expo)


def _actuator(g: Floats, thrust: float) -> float:
    """Motors.actuator: AP_MotorsMulticopter::thrust_to_actuator."""
    return g[G_SPIN_MIN] + (g[G_SPIN_MAX] - g[G_SPIN_MIN]) * thrust_curve(thrust, g[G_EXPO])


def mix(f: Floats, g: Floats, roll: float, pitch: float, yaw: float, throttle: float, throttle_avg_max: float) -> None:
    """Motors.output into ``f``'s output fields."""
    limit_thrust = 0.0
    if throttle <= 0.0:
        throttle, limit_thrust = 0.0, -1.0
    elif throttle >= 1.0:
        throttle, limit_thrust = 1.0, 1.0
    if throttle_avg_max < throttle:
        throttle_avg_max = throttle
    elif throttle_avg_max > 1.0:
        throttle_avg_max = 1.0
    best = 0.5 if throttle_avg_max > 0.5 else throttle_avg_max
    rp0 = roll * g[G_ROLL_F] + pitch * g[G_PITCH_F]
    rp1 = roll * g[G_ROLL_F + 1] + pitch * g[G_PITCH_F + 1]
    rp2 = roll * g[G_ROLL_F + 2] + pitch * g[G_PITCH_F + 2]
    rp3 = roll * g[G_ROLL_F + 3] + pitch * g[G_PITCH_F + 3]
    y0, y1, y2, y3 = g[G_YAW_F], g[G_YAW_F + 1], g[G_YAW_F + 2], g[G_YAW_F + 3]
    yaw_allowed = 1.0
    for i in range(4):
        rp = rp0 if i == 0 else rp1 if i == 1 else rp2 if i == 2 else rp3
        yf = g[G_YAW_F + i]
        if yf != 0.0:
            room = 1.0 - (best + rp) if yaw * yf > 0.0 else best + rp
            room = abs((room if room > 0.0 else 0.0) / yf)
            if room < yaw_allowed:
                yaw_allowed = room
    if yaw_allowed < g[G_YAW_HEADROOM]:
        yaw_allowed = g[G_YAW_HEADROOM]
    limit_yaw = 0.0
    if yaw > yaw_allowed:
        yaw, limit_yaw = yaw_allowed, 1.0
    elif yaw < -yaw_allowed:
        yaw, limit_yaw = -yaw_allowed, 1.0
    m0, m1, m2, m3 = rp0 + yaw * y0, rp1 + yaw * y1, rp2 + yaw * y2, rp3 + yaw * y3
    low = m0
    if m1 < low:
        low = m1
    if m2 < low:
        low = m2
    if m3 < low:
        low = m3
    high = m0
    if m1 > high:
        high = m1
    if m2 > high:
        high = m2
    if m3 > high:
        high = m3
    scale = 1.0
    if high - low > 1.0:
        scale = 1.0 / (high - low)
    if throttle_avg_max + low < 0.0:
        v = -throttle_avg_max / low
        if v < scale:
            scale = v
    high, low = high * scale, low * scale
    best = -low
    adjust = throttle - best
    limit_rp = 0.0
    if scale < 1.0:
        limit_rp = limit_yaw = 1.0
        if adjust > 0.0:
            limit_thrust = 1.0
        adjust = 0.0
    elif adjust < 0.0:
        adjust = 0.0
    elif adjust > 1.0 - (best + high):
        adjust = 1.0 - (best + high)
        limit_thrust = 1.0
    base = best + adjust
    a0, a1, a2, a3 = (_actuator(g, base + scale * m0), _actuator(g, base + scale * m1),
                      _actuator(g, base + scale * m2), _actuator(g, base + scale * m3))
    w = g[G_OMEGA_MAX]
    f[O_ROTOR], f[O_ROTOR + 1], f[O_ROTOR + 2], f[O_ROTOR + 3] = a0 * w, a1 * w, a2 * w, a3 * w
    f[O_ACT], f[O_ACT + 1], f[O_ACT + 2], f[O_ACT + 3] = a0, a1, a2, a3
    f[O_LIMIT_RP], f[O_LIMIT_YAW], f[O_LIMIT_THRUST] = limit_rp, limit_yaw, limit_thrust


def rate(f: Floats, g: Floats, dt: float) -> None:
    """Cascade.rate: the rate PIDs (AttitudeController.update_rate), SYSTEMID's injections, the angle boost,
    the mixer."""
    limit_rp = f[O_LIMIT_RP] != 0.0
    limit_yaw = f[O_LIMIT_YAW] != 0.0 or limit_rp
    pt, qt, rt = f[A_RATE_T], f[A_RATE_T + 1], f[A_RATE_T + 2]
    sp, sq, sr = g[G_SYSID_RATE], g[G_SYSID_RATE + 1], g[G_SYSID_RATE + 2]
    if sp != 0.0 or sq != 0.0 or sr != 0.0:
        pt, qt, rt = pt + sp, qt + sq, rt + sr
    roll = pid_update(f, PID0, g, G_PID0, pt, f[E_P], dt, limit_rp, True)
    pitch = pid_update(f, PID0 + PID_SIZE, g, G_PID0 + G_PID_SIZE, qt, f[E_Q], dt, limit_rp, True)
    yaw = pid_update(f, PID0 + 2 * PID_SIZE, g, G_PID0 + 2 * G_PID_SIZE, rt, f[E_R], dt, limit_yaw, True)
    f[A_ACCEL_T], f[A_ACCEL_T + 1], f[A_ACCEL_T + 2] = roll, pitch, yaw
    mr, mp, my = g[G_SYSID_MIX], g[G_SYSID_MIX + 1], g[G_SYSID_MIX + 2]
    if mr != 0.0 or mp != 0.0 or my != 0.0:
        roll, pitch, yaw = roll + mr, pitch + mp, yaw + my
    tilt = 1.0
    if g[G_BOOST] != 0.0:
        tilt = g[G_COS_TILT_MIN]
        c = f[E_CR] * f[E_CP]
        if c > tilt:
            tilt = c
    throttle_in = g[G_THRUST] if g[G_Z] == Z_THRUST else f[V_THROTTLE]
    throttle = (throttle_in if throttle_in > 0.0 else 0.0) / tilt
    f[O_THROTTLE] = throttle
    avg = throttle * (1.0 - THR_MIX_MAX) + f[HOVER] * THR_MIX_MAX
    mix(f, g, roll, pitch, yaw, throttle, avg if avg > throttle else throttle)


def pid_reset(f: Floats, b: int) -> None:
    """PID.reset() of the PID whose state starts at ``f[b]`` (the integrator preloaded with 0)."""
    for i in range(PID_SIZE):
        f[b + i] = 0.0


def position_xy(f: Floats, g: Floats, dt: float) -> None:
    """Cascade.position_xy: HorizontalController.update -- position error -> velocity target (P, capped at
    WPNAV_SPEED) -> velocity PIDs -> NE acceleration within the lean limit -> lean angles in the heading
    frame (ArduPilot's accel_to_lean_angles); in XY_ANGLE the mode's lean angles, in XY_RATE none."""
    mode = g[G_XY]
    if mode == XY_RATE or mode == XY_ANGLE:
        if mode == XY_ANGLE:
            f[H_ROLL_T], f[H_PITCH_T] = g[G_ROLL_T], g[G_PITCH_T]
        f[H_VEL_T], f[H_VEL_T + 1] = f[E_VX], f[E_VY]
        return
    ffn, ffe = g[G_VEL_FF], g[G_VEL_FF + 1]
    if mode == XY_VEL:
        vn, ve = ffn, ffe
    else:
        p = g[G_HPOS_P]
        vn = p * (g[G_POS_T] - f[E_X]) + ffn
        ve = p * (g[G_POS_T + 1] - f[E_Y]) + ffe
        # position control: capped at WPNAV_SPEED, or above a faster path (DO_CHANGE_SPEED)
        cap = 1.5 * math.sqrt(ffn * ffn + ffe * ffe)     # (not hypot: numba's differs from CPython's in the last bit)
        if not cap > g[G_SPEED_MAX]:
            cap = g[G_SPEED_MAX]
        speed = math.sqrt(vn * vn + ve * ve)
        if speed > cap > 0.0:
            vn, ve = vn * cap / speed, ve * cap / speed
    f[H_VEL_T], f[H_VEL_T + 1] = vn, ve
    limited = f[H_LIMITED] != 0.0
    an = pid_update(f, H_PID_N, g, G_HPID, vn * CM, f[E_VX] * CM, dt, limited, False) / CM + g[G_ACCEL_FF]
    ae = pid_update(f, H_PID_E, g, G_HPID, ve * CM, f[E_VY] * CM, dt, limited, False) / CM + g[G_ACCEL_FF + 1]
    accel_max = GRAVITY * math.tan(g[G_LEAN_MAX])
    accel = math.sqrt(an * an + ae * ae)
    if accel > accel_max:
        f[H_LIMITED] = 1.0
        an, ae = an * accel_max / accel, ae * accel_max / accel
    else:
        f[H_LIMITED] = 0.0
    f[H_ACCEL_T], f[H_ACCEL_T + 1] = an, ae
    cy, sy = f[E_CY], f[E_SY]
    a_fwd = cy * an + sy * ae
    a_right = -sy * an + cy * ae
    pitch = math.atan(-a_fwd / GRAVITY)
    f[H_PITCH_T] = pitch
    f[H_ROLL_T] = math.atan(a_right * math.cos(pitch) / GRAVITY)


def vertical_reset(f: Floats, accel_meas: float) -> None:
    """VerticalController.reset: the PIDs forgotten, the measured acceleration taken, no throttle."""
    pid_reset(f, V_PID_VEL)
    pid_reset(f, V_PID_ACC)
    f[V_ACCEL_MEAS] = accel_meas
    f[V_THROTTLE] = 0.0


def altitude(f: Floats, g: Floats, dt: float) -> None:
    """Cascade.altitude and Firmware._learn_hover: VerticalController.update -- altitude error -> climb
    rate (P, within WPNAV_SPEED_UP/DN) -> velocity PID -> acceleration target -> acceleration PID on the
    filtered measured acceleration -> throttle = hover + 0.001 PID (AC_PosControl::update_z_controller, in
    cm), then AP_MotorsMulticopter::update_throttle_hover in a steady level hover."""
    mode = g[G_Z]
    if mode == Z_THRUST:
        vertical_reset(f, f[E_AZ])
        return
    vz_ff = g[G_VEL_FF + 2]
    vz = vz_ff if mode == Z_VEL else g[G_VPOS_P] * (g[G_POS_T + 2] - f[E_Z]) + vz_ff
    v = vz if vz < g[G_SPEED_DN] else g[G_SPEED_DN]
    vz = v if v > -g[G_SPEED_UP] else -g[G_SPEED_UP]
    f[V_VEL_T] = vz
    limited = f[O_LIMIT_THRUST] != 0.0
    az_t = -pid_update(f, V_PID_VEL, g, G_VPID_VEL, -vz * CM, -f[E_VZ] * CM, dt, limited, False) / CM
    f[V_ACCEL_T] = az_t
    f[V_ACCEL_MEAS] += lowpass_alpha(g[G_ACC_FILTER], dt) * (f[E_AZ] - f[V_ACCEL_MEAS])
    f[V_THROTTLE] = f[HOVER] + 0.001 * pid_update(f, V_PID_ACC, g, G_VPID_ACC, -az_t * CM, -f[V_ACCEL_MEAS] * CM,
                                                  dt, limited, False)
    if (g[G_HOVER_LEARN] == 0.0 or vz_ff != 0.0 or abs(f[E_VZ]) >= 0.6 or abs(f[E_ROLL]) >= HOVER_LEVEL_RAD
            or abs(f[E_PITCH]) >= HOVER_LEVEL_RAD or f[O_THROTTLE] <= 0.0):
        return
    hover = f[HOVER]
    h = hover + dt / (dt + HOVER_TC_S) * (f[O_THROTTLE] - hover)
    h = h if h > HOVER_MIN else HOVER_MIN
    f[HOVER] = h if h < HOVER_MAX else HOVER_MAX


def sqrt_controller(error: float, p: float, accel_max: float) -> float:
    """ArduPilot's sqrt_controller: a P controller whose output is limited so that the implied deceleration
    never exceeds ``accel_max`` (linear for small errors)."""
    if accel_max <= 0.0 or p <= 0.0:
        return p * error
    linear = accel_max / (p * p)
    e = abs(error)
    if e <= linear:
        out = p * e
    else:
        out = math.sqrt(2.0 * accel_max * (e - linear / 2.0))
    return math.copysign(out, error)


def path_advance(q: Floats, b: int, dt: float) -> None:
    """StraightLinePath.advance of the path whose values start at ``q[b]`` (Q_*): the reference moves by
    ``dt`` -- its speed along the line ArduPilot's square-root controller on the remaining distance (or
    towards the end speed), within the speed limit, accelerating at most at the limit (braking twice it);
    paused it slows to a stop -- and the position, velocity and acceleration it gives are written."""
    length, end_speed = q[b + Q_LENGTH], q[b + Q_END_SPEED]
    remaining = length - q[b + Q_S]
    v_old = q[b + Q_V]
    if remaining <= ARRIVED_M and (v_old <= ARRIVED_MPS or end_speed > 0.0):      # arrived: at the end
        q[b + Q_S], q[b + Q_V], q[b + Q_A] = length, end_speed, 0.0
        for i in range(3):
            q[b + Q_POS + i] = q[b + Q_END + i]
            q[b + Q_VEL + i] = q[b + Q_UNIT + i] * end_speed
            q[b + Q_ACCEL + i] = 0.0
        return
    a_max, speed_max = q[b + Q_ACCEL_MAX], q[b + Q_SPEED_MAX]
    paused = q[b + Q_PAUSED] != 0.0
    if paused:
        v_wanted = 0.0
    else:
        if end_speed > 0.0:
            w = math.sqrt(end_speed * end_speed + 2.0 * a_max * remaining)
        else:
            w = sqrt_controller(remaining, q[b + Q_P], a_max)
        v_wanted = w if w < speed_max else speed_max
    if v_old < v_wanted:
        x = v_old + a_max * dt
        v = x if x < v_wanted else v_wanted
    else:
        x = v_old - (a_max if paused else 2.0 * a_max) * dt
        v = x if x > v_wanted else v_wanted
    a = (v - v_old) / dt
    s = q[b + Q_S] + v * dt
    s = s if s < length else length
    q[b + Q_V], q[b + Q_A], q[b + Q_S] = v, a, s
    for i in range(3):
        u = q[b + Q_UNIT + i]
        q[b + Q_ACCEL + i] = u * a
        q[b + Q_POS + i] = q[b + Q_START + i] + u * s
        q[b + Q_VEL + i] = u * v


def descent_speed(alt: float, high: float, low_alt: float, slow: float) -> float:
    """The landing descent's speed [m/s, down] at ``alt`` [m] above home: ``high`` above ``low_alt``, else
    ``slow`` (ArduCopter's land_run_vertical_control with LAND_SPEED_HIGH / LAND_ALT_LOW / LAND_SPEED)."""
    return high if alt > low_alt else slow


def mode_path(f: Floats, g: Floats, tick: int) -> None:
    """The mode task's turn in loop period ``tick`` while the flight core flies for the mode (``G_PATH``):
    what the mode's run would do -- along a straight line :func:`path_advance`, the reference its position,
    velocity and (NE) acceleration targets; in a landing descent the altitude target where the vehicle is
    and the descent speed -- for autopilot.control.Cascade.prepare's targets."""
    kind = g[G_PATH]
    if kind == PATH_NONE or tick % int(g[G_MODE_DIV]) != 0:
        return
    if kind == PATH_DESCENT:
        g[G_POS_T + 2] = f[E_Z]
        g[G_VEL_FF + 2] = descent_speed(g[G_DESCENT] - f[E_Z], g[G_DESCENT + 2], g[G_DESCENT + 1],
                                        g[G_DESCENT + 3])
        return
    path_advance(f, PATH0, g[G_DT_MODE])
    for i in range(3):
        g[G_POS_T + i] = f[PATH0 + Q_POS + i]
        g[G_VEL_FF + i] = f[PATH0 + Q_VEL + i]
    g[G_ACCEL_FF], g[G_ACCEL_FF + 1] = f[PATH0 + Q_ACCEL], f[PATH0 + Q_ACCEL + 1]


def path_ended(f: Floats, g: Floats) -> bool:
    """The straight line the flight core flies (``G_PATH``) is at its end (or so close that the next
    advance snaps there): what follows is the mode's to decide, so a run of quiet periods stops.  (A descent
    ends at touchdown: the land detector's watch stops the run.)"""
    return g[G_PATH] == PATH_LINE and f[PATH0 + Q_LENGTH] - f[PATH0 + Q_S] <= ARRIVED_M


def land_trigger(f: Floats, g: Floats, tick: int) -> bool:
    """Firmware._task_land_detector would count towards touchdown in loop period ``tick`` (its turn, the
    vehicle flying, thrust low and the vehicle still by the estimate): a quiet run of periods must end
    before it (``G_LAND_WATCH``)."""
    if g[G_LAND_WATCH] == 0.0 or tick % int(g[G_LAND_DIV]) != 0:
        return False
    low_thrust = f[O_LIMIT_THRUST] == -1.0 or f[O_THROTTLE] < 0.25 * f[HOVER]
    return low_thrust and abs(f[E_VZ]) < 0.5 and abs(f[E_VX]) < 1.0 and abs(f[E_VY]) < 1.0


def breadcrumb_trigger(f: Floats, g: Floats, tick: int) -> bool:
    """Firmware._task_smart_rtl would record a breadcrumb in loop period ``tick`` (its turn, the estimated
    position farther than SRTL_ACCURACY from the last one -- judged a hair early, so that rounding can only
    stop a run sooner): a quiet run of periods must end before it (``G_SRTL_WATCH``)."""
    if g[G_SRTL_WATCH] == 0.0 or tick % int(g[G_SRTL_DIV]) != 0:
        return False
    dx = f[E_X] - g[G_SRTL_LAST]
    dy = f[E_Y] - g[G_SRTL_LAST + 1]
    dz = f[E_Z] - g[G_SRTL_LAST + 2]
    accuracy = g[G_SRTL_ACCURACY]
    return dx * dx + dy * dy + dz * dz > accuracy * accuracy * (1.0 - 1e-9)


def core_tasks(f: Floats, g: Floats, tick: int) -> None:
    """The position_xy, altitude and attitude tasks (when loop period number ``tick`` is their turn) and the
    rate task, when the cascade flies the vehicle (``G_ACTIVE``; else the mixer output stays what the
    firmware set)."""
    if g[G_ACTIVE] != 0.0:
        if tick % int(g[G_XY_DIV]) == 0:
            position_xy(f, g, g[G_DT_XY])
        if tick % int(g[G_Z_DIV]) == 0:
            altitude(f, g, g[G_DT_Z])
        if tick % int(g[G_ATT_DIV]) == 0:
            attitude(f, g, g[G_DT_ATT])
        rate(f, g, g[G_DT])


def fast_tick(f: Floats, g: Floats, rd: Floats, tick: int) -> bool:
    """Loop period number ``tick`` of the firmware, a quiet one: the estimate, then :func:`tick_controls`.
    False, nothing changed, if the readings are not finite."""
    if not estimate(f, g, rd):
        return False
    tick_controls(f, g, tick)
    return True


def tick_controls(f: Floats, g: Floats, tick: int) -> None:
    """A quiet loop period's work after the estimate: the mode's path (:func:`mode_path`), then
    :func:`core_tasks`."""
    mode_path(f, g, tick)
    core_tasks(f, g, tick)


#: the functions of this module the flight core compiles, callees before callers
COMPILED = (wrap_pi, estimate_trig, estimate_sim, lowpass_alpha, record_sensors, _fuse_position,
            _fuse_velocity, _set_euler, _set_quaternion, _rotate_earth, _mag_yaw_error, _nav_align, _fuse_gps,
            nav_update, estimate, _limit, _slew, _euler_rate_target, sqrt_controller, _angle_rate, attitude,
            pid_update, thrust_curve, _actuator, mix, rate, pid_reset, position_xy, vertical_reset, altitude,
            path_advance, descent_speed, mode_path, path_ended, land_trigger, breadcrumb_trigger, core_tasks,
            tick_controls, fast_tick)




#: what the firmware's tasks call of this module (FastLoop attributes: plain, or compiled)
FAST_FUNCTIONS = ("estimate", "position_xy", "altitude", "attitude", "rate")


class FastLoop:
    """The arrays of the 400 Hz path -- the firmware owns its estimate, attitude, rate and mixer state here
    (:data:`F_LEN` values ``f``) with their configuration (:data:`G_LEN` values ``g``) -- and the functions
    that advance them: this module's, plain Python over lists, until :meth:`use_compiled` hands over their
    compiled versions and numpy arrays with the same values (the same numbers either way)."""

    def __init__(self) -> None:
        f = [0.0] * F_LEN
        f[E_CR] = f[E_CP] = f[E_CY] = 1.0
        f[E_FX + 2] = -GRAVITY
        self.f = f
        self.g = [0.0] * G_LEN
        self.estimate, self.position_xy, self.altitude = estimate, position_xy, altitude
        self.attitude, self.rate = attitude, rate
        self.compiled = False
        self._readings = None

    def use_compiled(self, functions: dict[str, Any], array: Callable[[list[float]], Any]) -> None:
        """Run on ``functions`` (name -> compiled function of this module) over ``array(values)`` arrays."""
        self.f = array(self.values(0, F_LEN))
        self.g = array(list(self.g) if not isinstance(self.g, list) else self.g)
        self._readings = array([0.0] * READINGS_LEN)
        for name in FAST_FUNCTIONS:
            setattr(self, name, functions[name])
        self.compiled = True

    def values(self, lo: int, hi: int) -> list[float]:
        """``f[lo:hi]`` as a list of Python floats."""
        part = self.f[lo:hi]
        if isinstance(part, list):
            return part
        floats: list[float] = part.tolist()      # (numpy's own conversion: one list, no copy of it)
        return floats

    def settings(self, lo: int, hi: int) -> tuple[float, ...]:
        """``g[lo:hi]`` as a tuple of Python floats."""
        part = self.g[lo:hi]
        return tuple(part if isinstance(part, list) else part.tolist())

    def readings(self, values: list[float]) -> Floats:
        """Flat readings (:data:`autopilot.hal.READINGS_LEN` values) in the form the functions take."""
        rd = self._readings
        if rd is None:
            return values
        rd[:] = values
        return rd

    def set(self, offset: int, values: Sequence[float]) -> None:
        """Write consecutive values of ``f`` from ``offset``."""
        self.f[offset:offset + len(values)] = values

    def configure(self, offset: int, values: Sequence[float]) -> None:
        """Write consecutive values of ``g`` from ``offset``."""
        self.g[offset:offset + len(values)] = values
