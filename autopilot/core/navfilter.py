"""The navigation filter (AP_NavEKF3 / AP_AHRS, AHRS_EKF_TYPE 3) over the flight core's arrays: the attitude
integrated from the gyro less its bias, corrected in heading by the compass; position and velocity integrated
from the accelerometer; per horizontal axis a Kalman filter of position, velocity, tilt and gyro bias (EKF3's
states for them, with its process noises) updated by the GPS, vertically one of position and velocity updated
by the barometer, each behind EKF3's innovation gates and timeouts, and the output the controllers fly on
following it as EKF3's output observer -- or, with AHRS_EKF_TYPE 10, the simulator's state (ArduPilot SITL's
SIM backend).  The estimate lands in ``f``'s ``E_*`` fields, where the control loops read it."""

from __future__ import annotations

import math

from autopilot.atmosphere import baro_altitude, isa_pressure
from autopilot.core.control_math import wrap_pi
from autopilot.core.layout import (
    COV_AXIS,
    COV_PP,
    COV_PV,
    COV_VV,
    E_AX,
    E_AY,
    E_AZ,
    E_CP,
    E_CR,
    E_CY,
    E_FX,
    E_P,
    E_PITCH,
    E_Q,
    E_R,
    E_ROLL,
    E_SP,
    E_SR,
    E_SY,
    E_VX,
    E_VY,
    E_VZ,
    E_X,
    E_Y,
    E_YAW,
    E_Z,
    EKF_TYPE_SIM,
    G_ACC_BIAS_I,
    G_ACC_NSE,
    G_ACTIVE,
    G_ALT_NSE,
    G_BIAS_I,
    G_DECL,
    G_DT,
    G_EKF_TYPE,
    G_GBIAS_NSE,
    G_GLITCH_RAD,
    G_GPS_LAG,
    G_GYRO_NSE,
    G_HGT_GATE,
    G_LAT_M,
    G_LON_M,
    G_MAG_GATE,
    G_MAG_NSE,
    G_NOAID_NSE,
    G_ORIGIN,
    G_POS_GATE,
    G_POS_NSE,
    G_RETRY_S,
    G_TAU_OUT,
    G_TILT_DRIFT_S,
    G_TILT_P_FREE,
    G_VEL_GATE,
    G_VEL_NSE,
    G_VELD_NSE,
    G_YAW_P,
    GRAVITY,
    HC_AA,
    HC_AD,
    HC_DD,
    HC_PA,
    HC_PD,
    HC_VA,
    HC_VD,
    HCOV_AXIS,
    K_ACC_BIAS,
    K_AID,
    K_BARO0,
    K_BARO_N,
    K_BARO_T,
    K_BIAS,
    K_CONST_POS,
    K_CONST_T,
    K_CORE,
    K_COV,
    K_EV_ALIGNED,
    K_EV_GPS,
    K_EV_NO_AID,
    K_EV_RESET,
    K_GPS_ALT,
    K_GPS_FIX,
    K_GPS_HDOP,
    K_GPS_LAT,
    K_GPS_LON,
    K_GPS_SATS,
    K_GPS_TIME,
    K_GPS_VEL,
    K_HCOV,
    K_HGT_OFS,
    K_HGT_PASS,
    K_HGT_TIMEOUT,
    K_MAG_T,
    K_POS_PASS,
    K_POS_TIMEOUT,
    K_Q,
    K_RING,
    K_RING_HEAD,
    K_SIM,
    K_SNS_ACCEL,
    K_SNS_BATTERY_A,
    K_SNS_BATTERY_V,
    K_SNS_GYRO,
    K_SNS_MAG,
    K_SNS_PRESSURE,
    K_SNS_TEMPERATURE,
    K_STATE,
    K_TIME,
    K_TR_HGT,
    K_TR_MAG,
    K_TR_POS,
    K_TR_VEL,
    K_VEL_PASS,
    K_VEL_TIMEOUT,
    K_VIBE_FLOOR,
    K_VIBE_SQ,
    KR_POS,
    KR_VEL,
    RING_N,
    RING_ROW,
    SIM_READINGS,
    Floats,
)
from autopilot.core.pid import lowpass_alpha
from autopilot.hal import (
    R_ACCEL,
    R_BARO_NEW,
    R_BATTERY_A,
    R_BATTERY_V,
    R_GPS_ALT,
    R_GPS_FIX,
    R_GPS_HDOP,
    R_GPS_LAT,
    R_GPS_LON,
    R_GPS_NEW,
    R_GPS_SATS,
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
    R_TEMPERATURE,
    R_VEL,
    R_YAW,
)

EKF_DT = 0.0125                  # [s] EKF3's prediction interval at a 400 Hz loop (EKF_TARGET_DT, 12 ms, in whole IMU
                                 # periods): its process noises are (dt x noise)^2 per prediction, noise^2 x EKF_DT
                                 # per second -- the horizontal axes' here
VEL_NOISE_S = 0.1                # [s] the vertical velocity's process noise per second is EK3_ACC_P_NSE^2 x this: more
                                 # than the accelerometer's alone, for the attitude and bias errors EKF3 has states for
TILT_INIT = 0.02                 # [rad] the tilt's uncertainty when the GPS starts aiding (the accelerometer's alignment)
GBIAS_INIT = math.radians(2.5)   # [rad/s] the gyro bias's then (EKF3's InitialGyroBiasUncertainty)
CONVERGED_TILT = 0.002           # [rad] the tilt's uncertainty after a long flight (nav_converged)
CONVERGED_GBIAS = 1e-4           # [rad/s] the gyro bias's
BARO_SAMPLES = 8.0               # loop-rate barometer samples per sample EKF3 fuses (its 50 Hz): each is fused with
                                 # EK3_ALT_M_NSE^2 x this, the same information per second
SAMPLE_GAP_MAX = 10.0            # a compass or barometer sample's correction counts for at most this many periods
BARO_CAL_HZ = 0.2                # the barometer's ground calibration, refreshed at rest on the ground
BARO_TIMEOUT_S = 0.5             # AP_Baro's BARO_TIMEOUT_MS: no sample for this long, unhealthy
ACCEL_STILL = 0.5                # [m/s^2] above this horizontal acceleration the accelerometer is no gravity reference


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
    for i in range(3):
        f[K_SNS_GYRO + i] = rd[R_GYRO + i]
        f[K_SNS_ACCEL + i] = rd[R_IMU_ACCEL + i]
        f[K_SNS_MAG + i] = rd[R_MAG + i]
    f[K_SNS_PRESSURE], f[K_SNS_TEMPERATURE] = rd[R_PRESSURE], rd[R_TEMPERATURE]
    f[K_SNS_BATTERY_V], f[K_SNS_BATTERY_A] = rd[R_BATTERY_V], rd[R_BATTERY_A]
    for i in range(SIM_READINGS):
        f[K_SIM + i] = rd[R_ROLL + i]
    if rd[R_GPS_NEW] != 0.0:
        f[K_GPS_FIX], f[K_GPS_SATS], f[K_GPS_HDOP] = rd[R_GPS_FIX], rd[R_GPS_SATS], rd[R_GPS_HDOP]
        f[K_GPS_LAT], f[K_GPS_LON], f[K_GPS_ALT] = rd[R_GPS_LAT], rd[R_GPS_LON], rd[R_GPS_ALT]
        for i in range(3):
            f[K_GPS_VEL + i] = rd[R_GPS_VEL + i]
        f[K_GPS_TIME] = f[K_TIME]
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
    at ``K_COV + COV_AXIS axis``) with a position innovation of measurement variance ``noise_var``; returns the
    velocity correction [m/s]."""
    c = K_COV + COV_AXIS * axis
    pp, pv, vv = f[c + COV_PP], f[c + COV_PV], f[c + COV_VV]
    s = pp + noise_var
    kp, kv = pp / s, pv / s
    f[E_X + axis] += kp * innovation
    f[E_VX + axis] += kv * innovation
    f[c + COV_PP], f[c + COV_PV], f[c + COV_VV] = pp - kp * pp, pv - kp * pv, vv - kv * pv
    return kv * innovation


def _fuse_velocity(f: Floats, axis: int, innovation: float, noise_var: float) -> float:
    """:func:`_fuse_position` with a velocity innovation; returns the velocity correction [m/s]."""
    c = K_COV + COV_AXIS * axis
    pp, pv, vv = f[c + COV_PP], f[c + COV_PV], f[c + COV_VV]
    s = vv + noise_var
    kp, kv = pv / s, vv / s
    f[E_X + axis] += kp * innovation
    f[E_VX + axis] += kv * innovation
    f[c + COV_PP], f[c + COV_PV], f[c + COV_VV] = pp - kp * pv, pv - kv * pv, vv - kv * vv
    return kv * innovation


def _predict_horizontal(f: Floats, axis: int, dt: float, qv: float, qa: float, qd: float) -> None:
    """A horizontal axis's covariance one period on (F P F^T + Q, F the integration of position, velocity,
    acceleration error a and its rate d; qv, qa, qd the process noises of v, a, d this period)."""
    c, h = K_COV + COV_AXIS * axis, K_HCOV + HCOV_AXIS * axis
    pp, pv, vv = f[c + COV_PP], f[c + COV_PV], f[c + COV_VV]
    pa, pd, va, vd = f[h + HC_PA], f[h + HC_PD], f[h + HC_VA], f[h + HC_VD]
    aa, ad, dd = f[h + HC_AA], f[h + HC_AD], f[h + HC_DD]
    f[c + COV_PP] = pp + dt * (2.0 * pv + dt * vv)
    f[c + COV_PV] = pv + dt * (vv + pa + dt * va)
    f[h + HC_PA] = pa + dt * (va + pd + dt * vd)
    f[h + HC_PD] = pd + dt * vd
    f[c + COV_VV] = vv + dt * (2.0 * va + dt * aa) + qv
    f[h + HC_VA] = va + dt * (aa + vd + dt * ad)
    f[h + HC_VD] = vd + dt * ad
    f[h + HC_AA] = aa + dt * (2.0 * ad + dt * dd) + qa
    f[h + HC_AD] = ad + dt * dd
    f[h + HC_DD] = dd + qd


def _fuse_horizontal(f: Floats, axis: int, measured: int, innovation: float, noise_var: float) -> tuple[float, float]:
    """A Kalman update of a horizontal axis (0 N, 1 E) from its position (``measured`` 0) or velocity (1)
    innovation of variance ``noise_var``: the position and velocity corrected here, the corrections of the
    acceleration error and its rate returned, for the caller to take into the attitude and the gyro bias."""
    c, h = K_COV + COV_AXIS * axis, K_HCOV + HCOV_AXIS * axis
    pp, pv, vv = f[c + COV_PP], f[c + COV_PV], f[c + COV_VV]
    pa, pd, va, vd = f[h + HC_PA], f[h + HC_PD], f[h + HC_VA], f[h + HC_VD]
    aa, ad, dd = f[h + HC_AA], f[h + HC_AD], f[h + HC_DD]
    if measured == 0:
        c0, c1, c2, c3 = pp, pv, pa, pd        # P H^T: the measured state's column
    else:
        c0, c1, c2, c3 = pv, vv, va, vd
    s = (c0 if measured == 0 else c1) + noise_var
    f[E_X + axis] += c0 / s * innovation
    f[E_VX + axis] += c1 / s * innovation
    f[c + COV_PP], f[c + COV_PV], f[c + COV_VV] = pp - c0 * c0 / s, pv - c0 * c1 / s, vv - c1 * c1 / s
    f[h + HC_PA], f[h + HC_PD] = pa - c0 * c2 / s, pd - c0 * c3 / s
    f[h + HC_VA], f[h + HC_VD] = va - c1 * c2 / s, vd - c1 * c3 / s
    f[h + HC_AA], f[h + HC_AD], f[h + HC_DD] = aa - c2 * c2 / s, ad - c2 * c3 / s, dd - c3 * c3 / s
    return c2 / s * innovation, c3 / s * innovation


def _reset_horizontal(f: Floats, axis: int, pos_var: float, vel_var: float, tilt_var: float, bias_var: float) -> None:
    """A horizontal axis's covariance set: its states' variances, uncorrelated."""
    c, h = K_COV + COV_AXIS * axis, K_HCOV + HCOV_AXIS * axis
    f[c + COV_PP], f[c + COV_PV], f[c + COV_VV] = pos_var, 0.0, vel_var
    f[h + HC_PA] = f[h + HC_PD] = f[h + HC_VA] = f[h + HC_VD] = f[h + HC_AD] = 0.0
    f[h + HC_AA], f[h + HC_DD] = tilt_var, bias_var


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
    for i in range(2):
        _reset_horizontal(f, i, 100.0, 1.0, (GRAVITY * TILT_INIT) ** 2, (GRAVITY * GBIAS_INIT) ** 2)
    c = K_COV + 2 * COV_AXIS
    f[c + COV_PP], f[c + COV_PV], f[c + COV_VV] = 1.0, 0.0, 1.0
    pressure = rd[R_PRESSURE]
    f[K_BARO0] = pressure if math.isfinite(pressure) and pressure > 0.0 else 101325.0
    f[K_BARO_N] = 1.0
    f[K_MAG_T] = f[K_TIME]
    f[K_HGT_OFS] = f[E_Z]
    now = f[K_TIME]
    f[K_POS_PASS] = f[K_VEL_PASS] = f[K_HGT_PASS] = f[K_CONST_T] = now
    f[K_CONST_POS], f[K_CONST_POS + 1] = f[E_X], f[E_Y]
    f[K_STATE] = 1.0
    f[K_EV_ALIGNED] += 1.0


def nav_converged(f: Floats, g: Floats, rd: Floats) -> None:
    """The filter as a long, steady flight would have left it where the readings' simulator state is (a test's
    start in flight): the estimate that state, aligned, using the GPS, the barometer calibrated on the ground
    at the origin, the vertical accelerometer bias learnt."""
    estimate_sim(f, rd)
    _set_quaternion(f, f[E_ROLL], f[E_PITCH], f[E_YAW])
    _set_euler(f)
    record_sensors(f, g, rd)
    pos_var, vel_var = g[G_POS_NSE] * g[G_POS_NSE], g[G_VEL_NSE] * g[G_VEL_NSE]
    for i in range(3):
        f[K_BIAS + i] = 0.0
    for i in range(2):       # (a long flight's tilt and gyro bias: learnt, to a little)
        _reset_horizontal(f, i, pos_var, vel_var, (GRAVITY * CONVERGED_TILT) ** 2, (GRAVITY * CONVERGED_GBIAS) ** 2)
    c = K_COV + 2 * COV_AXIS
    f[c + COV_PP], f[c + COV_PV], f[c + COV_VV] = pos_var, 0.0, vel_var
    # the vertical accelerometer bias learnt: in steady flight all the acceleration the IMU shows is bias
    cr, sr, cp, sp = f[E_CR], f[E_SR], f[E_CP], f[E_SP]
    bias = -sp * rd[R_IMU_ACCEL] + sr * cp * rd[R_IMU_ACCEL + 1] + cr * cp * rd[R_IMU_ACCEL + 2] + GRAVITY
    f[K_ACC_BIAS] = bias if abs(bias) < 0.5 else 0.0
    f[K_BARO0] = isa_pressure(g[G_ORIGIN + 2])      # (calibrated on the ground at the origin, long ago)
    f[K_BARO_N] = 1.0e9
    f[K_MAG_T] = f[K_TIME]
    f[K_HGT_OFS] = 0.0
    now = f[K_TIME]
    f[K_POS_PASS] = f[K_VEL_PASS] = f[K_HGT_PASS] = now
    f[K_STATE] = f[K_AID] = 1.0
    f[K_EV_ALIGNED] += 1.0
    f[K_EV_GPS] += 1.0
    for j in range(RING_N):
        b = K_RING + RING_ROW * j
        for i in range(3):
            f[b + KR_POS + i] = f[E_X + i]
            f[b + KR_VEL + i] = f[E_VX + i]
    for i in range(6):
        f[K_CORE + i] = f[E_X + i]


def nav_update(f: Floats, g: Floats, rd: Floats) -> bool:
    """One period of the navigation filter (:func:`_nav_filter`) and of its output, the position and velocity
    the controllers fly on (E_X..E_VZ): EKF3's output observer, predicted from the same acceleration and pulled
    towards the filter's own state (K_CORE) with the time constant EK3_TAU_OUTPUT, so that a GPS fix's
    correction reaches the controllers smoothly (EKF3's is a PI loop; its integral, 0.1 x the gain squared,
    only matters for an offset that the shared prediction here cannot build, and is left out).  A reset of
    the filter's position (the first fix, a reset to the GPS) resets the output with it, as EKF3's do."""
    if f[K_STATE] == 0.0:
        ok = _nav_filter(f, g, rd)
        for i in range(6):
            f[K_CORE + i] = f[E_X + i]
        return ok
    out_p0, out_p1, out_p2 = f[E_X], f[E_Y], f[E_Z]
    out_v0, out_v1, out_v2 = f[E_VX], f[E_VY], f[E_VZ]
    resets = f[K_EV_RESET] + f[K_EV_GPS]
    for i in range(6):
        f[E_X + i] = f[K_CORE + i]
    if not _nav_filter(f, g, rd):
        f[E_X], f[E_Y], f[E_Z], f[E_VX], f[E_VY], f[E_VZ] = out_p0, out_p1, out_p2, out_v0, out_v1, out_v2
        return False
    for i in range(6):
        f[K_CORE + i] = f[E_X + i]
    if f[K_EV_RESET] + f[K_EV_GPS] != resets:
        return True                       # (the output reset with the filter)
    dt = g[G_DT]
    k = dt / g[G_TAU_OUT] if g[G_TAU_OUT] > dt else 1.0
    for i in range(3):
        a = f[E_AX + i]
        op = out_p0 if i == 0 else out_p1 if i == 1 else out_p2
        ov = out_v0 if i == 0 else out_v1 if i == 1 else out_v2
        op += (ov + 0.5 * a * dt) * dt
        ov += a * dt
        f[E_X + i] = op + k * (f[K_CORE + i] - op)
        f[E_VX + i] = ov + k * (f[K_CORE + 3 + i] - ov)
    return True


def _nav_filter(f: Floats, g: Floats, rd: Floats) -> bool:
    """One period of the navigation filter (AHRS_EKF_TYPE 3), on its own state in E_X..E_VZ: the attitude from
    the gyro less its bias, corrected in heading by the compass (and towards gravity by the accelerometer only
    while no GPS aids it); position and velocity integrated from the accelerometer; the Kalman updates from the
    barometer (height) and the GPS (velocity, horizontal position, and through them the tilt and the gyro
    bias; its lag compensated against the filter's history), each behind EKF3's innovation gate and timeouts.
    False (nothing changed) if the IMU's readings are not finite."""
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
            b = K_RING + RING_ROW * j
            for i in range(3):
                f[b + KR_POS + i] = f[E_X + i]
                f[b + KR_VEL + i] = 0.0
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
    # near 1 g and not manoeuvring, the accelerometer points to gravity (e = f x -g_b); accelerating, its error is
    # the manoeuvre's, which the 1 g gate passes one way and not the other (braking is harder than speeding
    # up): taken as tilt and gyro bias it adds up, leg after leg, until the attitude is lost
    accelerating = f[E_AX] * f[E_AX] + f[E_AY] * f[E_AY] > ACCEL_STILL * ACCEL_STILL
    if 0.9 * GRAVITY < norm < 1.1 * GRAVITY and not accelerating:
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
            f[K_TR_MAG] = ratio
            if ratio >= 1.0:
                yaw_error = 0.0             # gated out
            # one sample's correction for the periods since the last (at a period's rate, the same pull)
            periods = (now - f[K_MAG_T]) / dt
            f[K_MAG_T] = now
            yaw_error *= periods if periods < SAMPLE_GAP_MAX else SAMPLE_GAP_MAX
    ky, ki = g[G_YAW_P], g[G_BIAS_I]
    if f[K_AID] == 0.0 or now - f[K_VEL_PASS] > 1.0:
        kp = g[G_TILT_P_FREE]           # no GPS velocity to see the tilt by: the accelerometer alone
    else:
        # the GPS's Kalman update sees the tilt and its rate (_fuse_gps): as EKF3, no gravity reference -- a
        # multicopter's accelerometer reads its thrust's direction, which leans whenever it accelerates
        kp = 0.0
        ex = ey = ez = 0.0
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
    for i in range(3):
        a = an if i == 0 else ae if i == 1 else ad
        v = f[E_VX + i]
        f[E_X + i] += (v + 0.5 * a * dt) * dt
        f[E_VX + i] = v + a * dt
    # the covariances: horizontally EKF3's process noises (the accelerometer's, EK3_ACC_P_NSE, on the velocity; the
    # gyro's, EK3_GYRO_P_NSE, on the tilt, as the acceleration error g x tilt; EK3_GBIAS_P_NSE on the bias, as that
    # error's rate); vertically the accelerometer's, more of it (VEL_NOISE_S) for the errors not modelled there
    per_s = EKF_DT * dt
    acc_nse, gyro_nse, gbias_nse = g[G_ACC_NSE], GRAVITY * g[G_GYRO_NSE], GRAVITY * g[G_GBIAS_NSE]
    _predict_horizontal(f, 0, dt, acc_nse * acc_nse * per_s, gyro_nse * gyro_nse * per_s, gbias_nse * gbias_nse * per_s)
    _predict_horizontal(f, 1, dt, acc_nse * acc_nse * per_s, gyro_nse * gyro_nse * per_s, gbias_nse * gbias_nse * per_s)
    c = K_COV + 2 * COV_AXIS
    pp, pv, vv = f[c + COV_PP], f[c + COV_PV], f[c + COV_VV]
    f[c + COV_PP] = pp + dt * (2.0 * pv + dt * vv)
    f[c + COV_PV] = pv + dt * vv
    f[c + COV_VV] = vv + acc_nse * acc_nse * VEL_NOISE_S * dt
    head = int(f[K_RING_HEAD]) + 1
    if head >= RING_N:
        head = 0
    f[K_RING_HEAD] = head
    b = K_RING + RING_ROW * head
    for i in range(3):
        f[b + KR_POS + i] = f[E_X + i]
        f[b + KR_VEL + i] = f[E_VX + i]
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
        ratio = y * y / (gate * gate * (f[K_COV + 2 * COV_AXIS + COV_PP] + var))
        f[K_TR_HGT] = ratio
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
            _fuse_horizontal(f, i, 0, f[K_CONST_POS + i] - f[E_X + i], var)   # (no tilt to learn from it)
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
            f[K_EV_NO_AID] += 1.0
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
    b = K_RING + RING_ROW * old
    yn, ye = north - f[b + KR_POS], east - f[b + KR_POS + 1]
    yv0 = rd[R_GPS_VEL] - f[b + KR_VEL]
    yv1 = rd[R_GPS_VEL + 1] - f[b + KR_VEL + 1]
    yv2 = rd[R_GPS_VEL + 2] - f[b + KR_VEL + 2]
    pos_var = g[G_POS_NSE] * g[G_POS_NSE]
    vel_var, veld_var = g[G_VEL_NSE] * g[G_VEL_NSE], g[G_VELD_NSE] * g[G_VELD_NSE]
    dx0 = dx1 = dx2 = dv0 = dv1 = dv2 = 0.0
    if f[K_AID] == 0.0:
        # the first fix (or the first after aiding stopped): the horizontal position and the velocity from it
        dx0, dx1 = yn, ye
        dv0, dv1, dv2 = yv0, yv1, yv2
        for i in range(2):
            _reset_horizontal(f, i, pos_var, vel_var, (GRAVITY * TILT_INIT) ** 2, (GRAVITY * GBIAS_INIT) ** 2)
        f[K_COV + 2 * COV_AXIS + COV_PV], f[K_COV + 2 * COV_AXIS + COV_VV] = 0.0, veld_var
        f[K_AID] = 1.0
        f[K_POS_PASS] = f[K_VEL_PASS] = now
        f[K_TR_VEL] = f[K_TR_POS] = 0.0
        f[K_EV_GPS] += 1.0
    else:
        gate_v, gate_p = g[G_VEL_GATE], g[G_POS_GATE]
        sv = (f[K_COV + COV_VV] + f[K_COV + COV_AXIS + COV_VV] + f[K_COV + 2 * COV_AXIS + COV_VV] + 2.0 * vel_var
              + veld_var)
        vel_ratio = (yv0 * yv0 + yv1 * yv1 + yv2 * yv2) / (gate_v * gate_v * sv)
        sp = f[K_COV + COV_PP] + f[K_COV + COV_AXIS + COV_PP] + 2.0 * pos_var
        pos_ratio = (yn * yn + ye * ye) / (gate_p * gate_p * sp)
        f[K_TR_VEL], f[K_TR_POS] = vel_ratio, pos_ratio
        x0, x1, x2, v0, v1, v2 = f[E_X], f[E_Y], f[E_Z], f[E_VX], f[E_VY], f[E_VZ]
        # the acceleration errors' corrections (the tilt, and the gyro bias as the tilt's rate), N and E
        an = ae = dn = de = 0.0
        if vel_ratio < 1.0 or f[K_VEL_TIMEOUT] != 0.0:
            an, dn = _fuse_horizontal(f, 0, 1, yv0, vel_var)
            ae, de = _fuse_horizontal(f, 1, 1, yv1, vel_var)
            _fuse_velocity(f, 2, yv2, veld_var)
            f[K_VEL_PASS] = now
        if pos_ratio < 1.0 or f[K_POS_TIMEOUT] != 0.0:
            f[K_POS_PASS] = now
            if (f[K_POS_TIMEOUT] != 0.0
                    or f[K_COV + COV_PP] + f[K_COV + COV_AXIS + COV_PP] > g[G_GLITCH_RAD] * g[G_GLITCH_RAD]):
                # reset to the GPS (ResetPosition, ResetVelocity)
                f[E_X] += yn - (f[E_X] - x0)
                f[E_Y] += ye - (f[E_Y] - x1)
                f[E_VX] += yv0 - (f[E_VX] - v0)
                f[E_VY] += yv1 - (f[E_VY] - v1)
                for i in range(2):
                    h = K_HCOV + HCOV_AXIS * i
                    _reset_horizontal(f, i, pos_var, vel_var, f[h + HC_AA], f[h + HC_DD])
                an = ae = dn = de = 0.0
                f[K_TR_VEL] = f[K_TR_POS] = 0.0
                f[K_POS_TIMEOUT] = f[K_VEL_TIMEOUT] = 0.0
                f[K_EV_RESET] += 1.0
            else:
                # (the innovations less what the velocity's fusion already moved the position by)
                a, d = _fuse_horizontal(f, 0, 0, yn - (f[E_X] - x0), pos_var)
                an, dn = an + a, dn + d
                a, d = _fuse_horizontal(f, 1, 0, ye - (f[E_Y] - x1), pos_var)
                ae, de = ae + a, de + d
        # the tilt: the acceleration error a is g x the tilt's angle (N: about the east axis, E: about north, the other
        # way); its rate d the gyro bias's, in the body frame (learnt in every flight, manoeuvres too, as EKF3's)
        if an != 0.0 or ae != 0.0:
            _rotate_earth(f, ae / GRAVITY, -an / GRAVITY, 0.0)
            _set_euler(f)
        if dn != 0.0 or de != 0.0:
            rn, re = de / GRAVITY, -dn / GRAVITY
            cr, sr, cp, sp, cy, sy = f[E_CR], f[E_SR], f[E_CP], f[E_SP], f[E_CY], f[E_SY]
            f[K_BIAS] -= cp * cy * rn + cp * sy * re
            f[K_BIAS + 1] -= (sr * sp * cy - cr * sy) * rn + (sr * sp * sy + cr * cy) * re
            f[K_BIAS + 2] -= (cr * sp * cy + sr * sy) * rn + (cr * sp * sy - sr * cy) * re
        dx0, dx1, dx2 = f[E_X] - x0, f[E_Y] - x1, f[E_Z] - x2
        dv0, dv1, dv2 = f[E_VX] - v0, f[E_VY] - v1, f[E_VZ] - v2
        f[E_X], f[E_Y], f[E_Z], f[E_VX], f[E_VY], f[E_VZ] = x0, x1, x2, v0, v1, v2
    # the correction moves the estimate and its history since the fix's time alike
    f[E_X] += dx0
    f[E_Y] += dx1
    f[E_Z] += dx2
    f[E_VX] += dv0
    f[E_VY] += dv1
    f[E_VZ] += dv2
    i = old
    for _ in range(lag + 1):
        b = K_RING + RING_ROW * i
        f[b + KR_POS] += dx0
        f[b + KR_POS + 1] += dx1
        f[b + KR_POS + 2] += dx2
        f[b + KR_VEL] += dv0
        f[b + KR_VEL + 1] += dv1
        f[b + KR_VEL + 2] += dv2
        i += 1
        if i >= RING_N:
            i = 0


def baro_healthy(f: Floats) -> bool:
    """AP_Baro's health: a sample within BARO_TIMEOUT_MS (500 ms)."""
    return f[K_TIME] - f[K_BARO_T] <= BARO_TIMEOUT_S


#: the functions of this module compiled into the flight core, callees before callers
COMPILED = (baro_healthy, estimate_trig, estimate_sim, record_sensors, _fuse_position, _fuse_velocity, _predict_horizontal,
            _fuse_horizontal, _reset_horizontal, _set_euler, _set_quaternion,
            _rotate_earth, _mag_yaw_error, _nav_align, _fuse_gps, _nav_filter, nav_update, estimate)
