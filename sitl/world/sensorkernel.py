"""The simulated sensors over flat arrays -- IMU, barometer, compass, GPS -- as ArduPilot's SITL makes
them (AP_InertialSensor_SITL, SITL_Baro / AP_Baro_SITL, AP_Compass_SITL, SIM_GPS), one function that runs
as plain Python and compiled into the flight core (:mod:`sitl.core.flightcore`).

:func:`sense_sensors` writes the sensor half of the HAL's flat readings (:mod:`autopilot.hal`, ``R_GYRO``
on) from the vehicle's state, after :func:`sense` wrote the simulator's own state and the attitude's
trigonometry.  The SIM_* parameters are configured into the world's sensor array ``w``
(:data:`W_LEN` floats: the configuration, then the sensors' state: the period count, the motors' vibration
phases and the history the GPS's lag reads); the random numbers come in ``nz``, one row of
:data:`NOISE_LEN` uniform values u in [0, 1) per loop period, each used as ArduPilot's ``rand_float()`` = 2 u - 1
(numpy's ``uniform(-1, 1)``, to the bit), drawn from the seeded generator by :class:`sitl.world.sensors.Sensors`
into its buffer, so the same seed gives the same flight however the periods are run.

The models, per loop period of ``dt`` s at time ``t`` (ArduPilot's, with its names):

* gyro = omega + drift(t) + 0.04 deg/s * u + SIM_GYR1_RND [deg/s] * throttle * u (with the motors on,
  throttle > SIM_INS_THR_MIN; without vibration configured) + vibration + SIM_GYR1_BIAS; drift(t) is
  SIM_DRIFT_SPEED [deg/s per minute] ramping up and down over SIM_DRIFT_TIME minutes.
* accel = f g_0 / g + SIM_ACC1_BIAS + 0.01 m/s^2 * u + vibration (calibrated, as an accelerometer calibration
  leaves it: at rest it reads the standard gravity g_0 = 9.80665 m/s^2 the firmware assumes, in a world
  whose gravity g is the airframe's -- Table 1's 9.81); vibration: SIM_VIB_FREQ [Hz] (a sine per axis) and
  SIM_VIB_MOT_MAX (a sine at each motor's rotation frequency), of amplitude SIM_ACC1_RND [m/s^2] (gyro:
  its noise amplitude) scaled by SIM_VIB_MOT_MULT.
* baro: every loop period, the ISA pressure at altitude h + SIM_BARO_RND [m] * u + SIM_BARO_DRIFT [m/s] * t
  + SIM_BARO_GLITCH [m] (SIM_BARO_FREEZE: the last altitude; SIM_BARO_DISABLE: no sample), plus
  0.5 rho sum(SIM_BARO_WCF_* v_i^2) [Pa] of the airspeed v FRD (against the steady wind; AP_Baro_SITL's).
* compass: at 100 Hz (held between), R_ned_frd^T B_ned (the WMM field at home, :mod:`autopilot.geomag`)
  + SIM_MAG1_OFS + SIM_MAG_RND * u [mGauss].
* battery: the voltage and current :class:`sitl.world.battery.SimBattery` gives (set into ``w``).
* GPS: every 1/SIM_GPS1_HZ s, the state SIM_GPS1_LAG_MS before, in latitude/longitude on the firmware's
  flat-earth scaling (:mod:`autopilot.geo`), plus SIM_GPS1_GLTCH (degrees, degrees, metres), an altitude
  error SIM_GPS1_NOISE * sin(t_ms * 0.0005), the velocity error SIM_GPS1_VERR * u, each then truncated to
  the integer the receiver's NAV-PVT message carries it in (1e-7 deg, mm, mm/s); a 3D fix with
  SIM_GPS1_NUMSATS satellites and HDOP 1.21 once SIM_GPS1_LCKTIME has passed and if SIM_GPS1_ENABLE, else
  no fix.
"""

from __future__ import annotations

import math

from autopilot.atmosphere import isa_pressure, isa_temperature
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
    wrap_pi,
)
from autopilot.layout import Layout
from sitl.world.dynamics import (
    S_ACCEL,
    S_P,
    S_PHI,
    S_PSI,
    S_Q,
    S_R,
    S_ROTOR,
    S_THETA,
    S_VX,
    S_VY,
    S_VZ,
    S_X,
    S_Y,
    S_Z,
    T_CP,
    T_CR,
    T_CY,
    T_SP,
    T_SR,
    T_SY,
    T_VALID,
)

# --- w: configuration (SIM_* parameters), then the sensors' state -----------------------------------------
SENSORS = Layout("the world's sensors")
W_GYR_RND, W_ACC_RND, W_DRIFT_SPEED, W_DRIFT_TIME, W_THR_MIN = SENSORS.fields_of(
    "W_GYR_RND", "W_ACC_RND", "W_DRIFT_SPEED", "W_DRIFT_TIME", "W_THR_MIN")
W_ACC_BIAS = SENSORS.field("W_ACC_BIAS", 3)
W_GYR_BIAS = SENSORS.field("W_GYR_BIAS", 3)
W_VIB_FREQ = SENSORS.field("W_VIB_FREQ", 3)
W_VIB_MOT_MAX, W_VIB_MOT_MULT, W_BARO_RND, W_BARO_DRIFT, W_MAG_RND = SENSORS.fields_of(
    "W_VIB_MOT_MAX", "W_VIB_MOT_MULT", "W_BARO_RND", "W_BARO_DRIFT", "W_MAG_RND")   # (W_MAG_RND [gauss])
W_MAG_OFS = SENSORS.field("W_MAG_OFS", 3)     # the compass's offsets [gauss]
W_FIELD = SENSORS.field("W_FIELD", 3)         # the earth's field NED [gauss]
W_GPS_ENABLE, W_GPS_LAG, W_GPS_DIV, W_GPS_SATS = SENSORS.fields_of(
    "W_GPS_ENABLE", "W_GPS_LAG", "W_GPS_DIV", "W_GPS_SATS")   # lag and update interval in loop periods
W_GPS_GLITCH = SENSORS.field("W_GPS_GLITCH", 3)
W_GPS_NOISE, W_GPS_LOCK_S, W_GPS_HDOP = SENSORS.fields_of("W_GPS_NOISE", "W_GPS_LOCK_S", "W_GPS_HDOP")
W_GPS_VERR = SENSORS.field("W_GPS_VERR", 3)
W_ORIGIN = SENSORS.field("W_ORIGIN", 3)       # latitude, longitude [deg], altitude AMSL [m]
W_LAT_M, W_LON_M = SENSORS.fields_of("W_LAT_M", "W_LON_M")   # metres per degree (autopilot.geo's scaling)
W_DT, W_OMEGA_MAX = SENSORS.fields_of("W_DT", "W_OMEGA_MAX")  # the loop period [s]; the rotors' top speed [rad/s]
W_TICK, W_HEAD = SENSORS.fields_of("W_TICK", "W_HEAD")        # periods sensed; the history's newest row
W_PHASE = SENSORS.field("W_PHASE", 4)         # the motors' vibration phases
W_BATTERY = SENSORS.field("W_BATTERY", 2)     # the battery's voltage [V] and current [A]
W_BARO = SENSORS.field("W_BARO", 2)           # the barometer's last sample: pressure, temperature
W_ACC_SCALE = SENSORS.field("W_ACC_SCALE")    # the accelerometer's calibration (see sense_sensors)
W_MAG = SENSORS.field("W_MAG", 3)             # the compass's last sample FRD [gauss]
W_BARO_FAULT = SENSORS.field("W_BARO_FAULT", 3)   # SIM_BARO_DISABLE, SIM_BARO_GLITCH [m], SIM_BARO_FREEZE
W_BARO_WCF = SENSORS.field("W_BARO_WCF", 6)   # SIM_BARO_WCF_FWD, _BAK, _RGT, _LFT, _UP, _DN
W_WIND = SENSORS.field("W_WIND", 3)           # the steady wind NED [m/s], for the airflow
W_BARO_ALT = SENSORS.field("W_BARO_ALT")      # the barometer's last altitude (SIM_BARO_FREEZE holds it)
#: the history the GPS's lag reads: per period a row of the position and velocity NED
HISTORY = Layout("a row of the sensors' history")
H_POS = HISTORY.field("H_POS", 3)
H_VEL = HISTORY.field("H_VEL", 3)
HISTORY_ROW = HISTORY.size
RING_N = 401                                  # rows (1 s at 400 Hz: SIM_GPS1_LAG_MS up to 1000)
W_RING = SENSORS.field("W_RING", HISTORY_ROW * RING_N)
W_LEN = SENSORS.size

# --- nz: one period's random numbers ------------------------------------------------------------------------
NOISE = Layout("a loop period's random numbers")
N_GYRO = NOISE.field("N_GYRO", 3)
N_GYRO_MOTOR = NOISE.field("N_GYRO_MOTOR", 3)
N_ACCEL = NOISE.field("N_ACCEL", 3)
N_BARO = NOISE.field("N_BARO")
N_MAG = NOISE.field("N_MAG", 3)
N_GPS_VEL = NOISE.field("N_GPS_VEL", 3)
NOISE_LEN = NOISE.size

GYRO_FLOOR = math.radians(0.04)    # AP_InertialSensor_SITL: "minimum gyro noise is less than 1 bit"
ACCEL_FLOOR = 0.01                 # "minimum noise levels are 2 bits ... around 0.01 m/s/s"
SAMPLE_S = 0.01                    # the compass samples at 100 Hz (AP_Compass_SITL)
SITL_HDOP = 1.21                   # SIM_GPS's UBLOX backend reports an HDOP of 121 cm
STANDARD_GRAVITY = 9.80665         # [m/s^2] what an accelerometer is calibrated to read at rest
SEA_LEVEL_DENSITY = 1.225          # [kg/m^3] ISA (ArduPilot's SSL_AIR_DENSITY)


def ubx_integer(value: float, per_unit: float) -> float:
    """``value`` as a u-blox message's integer field of ``per_unit`` counts per unit carries it (C's conversion:
    truncated towards zero), in the unit again; a value no integer field holds is passed on as it is."""
    counts = value * per_unit
    if not -1e15 < counts < 1e15:   # (not finite or beyond an integer: the firmware's checks refuse it)
        return value
    return float(int(counts)) / per_unit


def to_body(t, n: float, e: float, d: float) -> tuple[float, float, float]:
    """R_ned_frd^T (n, e, d): an NED vector in the body frame, from the attitude's trigonometry ``t``
    (:func:`sense`'s: cos, sin of roll, pitch, yaw)."""
    cr, sr, cp, sp, cy, sy = t[T_CR], t[T_SR], t[T_CP], t[T_SP], t[T_CY], t[T_SY]
    return (cp * cy * n + cp * sy * e - sp * d,
            (sr * sp * cy - cr * sy) * n + (sr * sp * sy + cr * cy) * e + sr * cp * d,
            (cr * sp * cy + sr * sy) * n + (cr * sp * sy - sr * cy) * e + cr * cp * d)


def sense(s, gravity, rd, t) -> None:
    """The noise-free readings of the state ``s`` (``gravity`` [m/s^2] the airframe's) -- the simulator's own
    state, which ArduPilot's SITL hands its firmware too -- into the HAL's flat readings ``rd``
    (:data:`autopilot.hal.READINGS_LEN`), and the angles' cosines and sines into ``t`` (:data:`sitl.world.dynamics.TRIG`)."""
    phi, theta, psi = s[S_PHI], s[S_THETA], s[S_PSI]
    cr, sr = math.cos(phi), math.sin(phi)
    cp, sp = math.cos(theta), math.sin(theta)
    cy, sy = math.cos(psi), math.sin(psi)
    t[T_CR], t[T_SR], t[T_CP], t[T_SP], t[T_CY], t[T_SY], t[T_VALID] = cr, sr, cp, sp, cy, sy, 1.0
    r00, r01, r02 = cp * cy, sr * sp * cy - cr * sy, cr * sp * cy + sr * sy
    r10, r11, r12 = cp * sy, sr * sp * sy + cr * cy, cr * sp * sy - sr * cy
    r20, r21, r22 = -sp, sr * cp, cr * cp
    ax, ay = s[S_ACCEL], s[S_ACCEL + 1]
    fz_ned = s[S_ACCEL + 2] - gravity
    rd[R_ROLL] = wrap_pi(phi)          # an AHRS reports angles in (-pi, pi]
    rd[R_PITCH] = theta
    rd[R_YAW] = wrap_pi(psi)
    rd[R_RATE], rd[R_RATE + 1], rd[R_RATE + 2] = s[S_P], s[S_Q], s[S_R]   # (the paper's fidelity: its Euler rates)
    rd[R_ACCEL] = r00 * ax + r10 * ay + r20 * fz_ned
    rd[R_ACCEL + 1] = r01 * ax + r11 * ay + r21 * fz_ned
    rd[R_ACCEL + 2] = r02 * ax + r12 * ay + r22 * fz_ned
    rd[R_POS], rd[R_POS + 1], rd[R_POS + 2] = s[S_X], s[S_Y], s[S_Z]
    rd[R_VEL], rd[R_VEL + 1], rd[R_VEL + 2] = s[S_VX], s[S_VY], s[S_VZ]


def sense_sensors(s, w, nz, rd, t) -> None:
    """The sensors' readings of the vehicle's state ``s`` (:data:`sitl.world.dynamics.STATE`) into the flat
    readings ``rd`` (whose first fields :func:`sense` wrote, and ``t`` its trigonometry), from
    the configuration and state in ``w`` and this period's random numbers ``nz``."""
    dt = w[W_DT]
    tick = w[W_TICK]
    time_s = tick * dt
    w[W_TICK] = tick + 1.0
    omega_max = w[W_OMEGA_MAX]
    throttle = (s[S_ROTOR] + s[S_ROTOR + 1] + s[S_ROTOR + 2] + s[S_ROTOR + 3]) / (4.0 * omega_max) if omega_max > 0.0 else 0.0
    motors_on = throttle > w[W_THR_MIN]
    # gyro drift: SIM_DRIFT_SPEED [deg/s/min] up, then down, over a SIM_DRIFT_TIME [min] cycle
    drift = 0.0
    speed, cycle = w[W_DRIFT_SPEED], w[W_DRIFT_TIME]
    if speed != 0.0 and cycle != 0.0:
        period = cycle * 2.0
        minutes = time_s / 60.0
        minutes -= period * math.floor(minutes / period)
        drift = (minutes if minutes < period * 0.5 else period - minutes) * math.radians(speed)
    gyro_noise = math.radians(w[W_GYR_RND]) * throttle if motors_on else GYRO_FLOOR
    accel_noise = w[W_ACC_RND] if motors_on else ACCEL_FLOOR
    p = rd[R_RATE] + drift + GYRO_FLOOR * (2.0 * nz[N_GYRO] - 1.0)
    q = rd[R_RATE + 1] + drift + GYRO_FLOOR * (2.0 * nz[N_GYRO + 1] - 1.0)
    r = rd[R_RATE + 2] + drift + GYRO_FLOOR * (2.0 * nz[N_GYRO + 2] - 1.0)
    scale = w[W_ACC_SCALE]         # calibrated (INS_ACC*): at rest it reads the standard gravity the firmware uses
    ax = rd[R_ACCEL] * scale + w[W_ACC_BIAS] + ACCEL_FLOOR * (2.0 * nz[N_ACCEL] - 1.0)
    ay = rd[R_ACCEL + 1] * scale + w[W_ACC_BIAS + 1] + ACCEL_FLOOR * (2.0 * nz[N_ACCEL + 1] - 1.0)
    az = rd[R_ACCEL + 2] * scale + w[W_ACC_BIAS + 2] + ACCEL_FLOOR * (2.0 * nz[N_ACCEL + 2] - 1.0)
    fx, fy, fz = w[W_VIB_FREQ], w[W_VIB_FREQ + 1], w[W_VIB_FREQ + 2]
    vib_motor = w[W_VIB_MOT_MAX]
    if fx == 0.0 and fy == 0.0 and fz == 0.0 and vib_motor == 0.0:
        p += gyro_noise * (2.0 * nz[N_GYRO_MOTOR] - 1.0)        # no vibration modelled: the motors' noise as background
        q += gyro_noise * (2.0 * nz[N_GYRO_MOTOR + 1] - 1.0)
        r += gyro_noise * (2.0 * nz[N_GYRO_MOTOR + 2] - 1.0)
    elif motors_on:
        if fx != 0.0 or fy != 0.0 or fz != 0.0:
            sx = math.sin(time_s * 2.0 * math.pi * fx)
            sy = math.sin(time_s * 2.0 * math.pi * fy)
            sz = math.sin(time_s * 2.0 * math.pi * fz)
            p, q, r = p + sx * gyro_noise, q + sy * gyro_noise, r + sz * gyro_noise
            ax, ay, az = ax + sx * accel_noise, ay + sy * accel_noise, az + sz * accel_noise
        if vib_motor != 0.0:
            mult = w[W_VIB_MOT_MULT]
            for i in range(4):
                v = math.sin(w[W_PHASE + i])
                p, q, r = p + v * gyro_noise * mult, q + v * gyro_noise * mult, r + v * gyro_noise * mult
                ax, ay, az = ax + v * accel_noise * mult, ay + v * accel_noise * mult, az + v * accel_noise * mult
                w[W_PHASE + i] = wrap_pi(w[W_PHASE + i] + s[S_ROTOR + i] * dt)    # (rpm / 60 Hz = omega / 2 pi)
    rd[R_GYRO] = p + w[W_GYR_BIAS]
    rd[R_GYRO + 1] = q + w[W_GYR_BIAS + 1]
    rd[R_GYRO + 2] = r + w[W_GYR_BIAS + 2]
    rd[R_IMU_ACCEL], rd[R_IMU_ACCEL + 1], rd[R_IMU_ACCEL + 2] = ax, ay, az
    rd[R_BATTERY_V], rd[R_BATTERY_A] = w[W_BATTERY], w[W_BATTERY + 1]
    # barometer: a sample every loop period (AP_Baro_SITL's are 100 Hz: see the README's departures); the compass
    # every SAMPLE_S (in loop periods), held between
    div = int(SAMPLE_S / dt + 0.5) if dt > 0.0 else 1
    sample = int(tick) % (div if div > 1 else 1) == 0
    if w[W_BARO_FAULT] == 0.0:          # (SIM_BARO_DISABLE: no sample, the last pressure held)
        alt = (w[W_ORIGIN + 2] - s[S_Z] + w[W_BARO_RND] * (2.0 * nz[N_BARO] - 1.0) + w[W_BARO_DRIFT] * time_s
               + w[W_BARO_FAULT + 1])
        if w[W_BARO_FAULT + 2] != 0.0:
            alt = w[W_BARO_ALT]         # frozen at the last altitude
        else:
            w[W_BARO_ALT] = alt
        pressure = isa_pressure(alt)
        temperature = isa_temperature(alt)
        if w[W_BARO_WCF] != 0.0 or w[W_BARO_WCF + 1] != 0.0 or w[W_BARO_WCF + 2] != 0.0 or \
                w[W_BARO_WCF + 3] != 0.0 or w[W_BARO_WCF + 4] != 0.0 or w[W_BARO_WCF + 5] != 0.0:
            # AP_Baro_SITL::wind_pressure_correction: the static port's error, per axis of the airspeed FRD
            bx, by, bz = to_body(t, s[S_VX] - w[W_WIND], s[S_VY] - w[W_WIND + 1], s[S_VZ] - w[W_WIND + 2])
            error = ((w[W_BARO_WCF] if bx > 0.0 else w[W_BARO_WCF + 1]) * bx * bx
                     + (w[W_BARO_WCF + 2] if by > 0.0 else w[W_BARO_WCF + 3]) * by * by
                     + (w[W_BARO_WCF + 4] if bz > 0.0 else w[W_BARO_WCF + 5]) * bz * bz)
            density = SEA_LEVEL_DENSITY * (pressure / 101325.0) / ((temperature + 273.15) / 288.15)
            pressure += 0.5 * density * error
        w[W_BARO] = pressure
        w[W_BARO + 1] = temperature
        rd[R_BARO_NEW] = 1.0
    else:
        rd[R_BARO_NEW] = 0.0
    rd[R_PRESSURE], rd[R_TEMPERATURE] = w[W_BARO], w[W_BARO + 1]
    # compass: the field in the body frame, R_ned_frd^T B_ned
    if sample:
        bx, by, bz = to_body(t, w[W_FIELD], w[W_FIELD + 1], w[W_FIELD + 2])
        mag_noise = w[W_MAG_RND]
        w[W_MAG] = bx + w[W_MAG_OFS] + mag_noise * (2.0 * nz[N_MAG] - 1.0)
        w[W_MAG + 1] = by + w[W_MAG_OFS + 1] + mag_noise * (2.0 * nz[N_MAG + 1] - 1.0)
        w[W_MAG + 2] = bz + w[W_MAG_OFS + 2] + mag_noise * (2.0 * nz[N_MAG + 2] - 1.0)
    rd[R_MAG], rd[R_MAG + 1], rd[R_MAG + 2] = w[W_MAG], w[W_MAG + 1], w[W_MAG + 2]
    rd[R_MAG_NEW] = 1.0 if sample else 0.0
    # GPS: the state's history, then a fix every W_GPS_DIV periods, W_GPS_LAG periods old
    head = int(w[W_HEAD]) + 1
    if head >= RING_N:
        head = 0
    w[W_HEAD] = head
    b = W_RING + HISTORY_ROW * head
    w[b + H_POS], w[b + H_POS + 1], w[b + H_POS + 2] = s[S_X], s[S_Y], s[S_Z]
    w[b + H_VEL], w[b + H_VEL + 1], w[b + H_VEL + 2] = s[S_VX], s[S_VY], s[S_VZ]
    div = int(w[W_GPS_DIV])
    if div < 1 or int(tick) % div != 0:
        rd[R_GPS_NEW] = 0.0
        return
    lag = int(w[W_GPS_LAG])
    if lag > int(tick):
        lag = int(tick)
    if lag > RING_N - 1:
        lag = RING_N - 1
    old = head - lag
    if old < 0:
        old += RING_N
    b = W_RING + HISTORY_ROW * old
    rd[R_GPS_NEW] = 1.0
    locked = w[W_GPS_ENABLE] != 0.0 and time_s >= w[W_GPS_LOCK_S]
    rd[R_GPS_FIX] = 3.0 if locked else 1.0
    rd[R_GPS_SATS] = w[W_GPS_SATS]
    rd[R_GPS_HDOP] = w[W_GPS_HDOP]
    # as the receiver's u-blox messages carry them (SIM_GPS_UBLOX's NAV-PVT, which AP_GPS_UBLOX reads): integers
    # of 1e-7 deg, mm and mm/s, truncated -- 11 mm north here, 9 mm east; a hovering vehicle's fixes step by it
    rd[R_GPS_LAT] = ubx_integer(w[W_ORIGIN] + w[b + H_POS] / w[W_LAT_M] + w[W_GPS_GLITCH], 1e7)
    rd[R_GPS_LON] = ubx_integer(w[W_ORIGIN + 1] + w[b + H_POS + 1] / w[W_LON_M] + w[W_GPS_GLITCH + 1], 1e7)
    rd[R_GPS_ALT] = ubx_integer(w[W_ORIGIN + 2] - w[b + H_POS + 2] + w[W_GPS_NOISE] * math.sin(time_s * 1000.0 * 0.0005)
                                + w[W_GPS_GLITCH + 2], 1e3)
    for i in range(3):
        rd[R_GPS_VEL + i] = ubx_integer(w[b + H_VEL + i] + w[W_GPS_VERR + i] * (2.0 * nz[N_GPS_VEL + i] - 1.0), 1e3)
