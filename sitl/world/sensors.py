"""Sensors: the simulated vehicle's state into the firmware's readings -- the IMU, barometer, compass and
GPS of :mod:`sitl.world.sensorkernel` (ArduPilot SITL's models and SIM_* parameters) and the RC receiver.
"""

from __future__ import annotations

import numpy as np

from autopilot.geo import Location, global_to_ned
from autopilot.geomag import earth_field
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
    READINGS_LEN,
    GpsFix,
    SensorReadings,
)
from sitl.world import sensorkernel as sk
from sitl.world.dynamics import T_LEN
from sitl.world.vehicle import Vehicle

#: ArduPilot SITL's receiver at rest (SITL_State::init): roll, pitch, yaw centred, throttle low,
#: channels 5 and 8 (the flight-mode switch: its position 6) at 1800, 6 and 7 low
RC_REST_PWM = (1500, 1500, 1000, 1500, 1800, 1000, 1000, 1800)
RC_NEUTRAL = (1500,) * len(RC_REST_PWM)   # SIM_RC_FAIL 2: every channel at 1500, throttle included
RC_FRAME_US = 20_000                  # ArduPilot SITL sends a receiver frame at 50 Hz
RC_FAIL_NONE, RC_FAIL_NO_PULSES, RC_FAIL_NEUTRAL = 0, 1, 2     # SIM_RC_FAIL


class RCReceiver:
    """The simulated RC receiver (ArduPilot SITL's): a frame every 20 ms with the sticks at rest.

    ``fail`` is SIM_RC_FAIL: 1 stops the frames (the transmitter is lost: the
    firmware's radio failsafe), 2 sends every channel at 1500 (neutral, throttle
    included).  The ground station's RC overrides act in the firmware, on top.
    """

    def __init__(self) -> None:
        self.fail = RC_FAIL_NONE
        self._next_us = 0

    @property
    def next_frame_us(self) -> int:
        """When the next frame is due [us of simulated time]."""
        return self._next_us

    def fold(self, last_us: int):
        """The frames due up to loop period time ``last_us`` taken at once, as reads every period would take
        them: the last one's content and time, or None if none fell due (or the receiver sends nothing)."""
        if last_us < self._next_us:
            return None
        last = self._next_us + (last_us - self._next_us) // RC_FRAME_US * RC_FRAME_US
        self._next_us = last + RC_FRAME_US
        if self.fail == RC_FAIL_NO_PULSES:
            return None
        return (RC_NEUTRAL if self.fail == RC_FAIL_NEUTRAL else RC_REST_PWM), last

    def read(self, time_us: int) -> tuple[int, ...]:
        if time_us < self._next_us:
            return ()
        self._next_us = time_us + RC_FRAME_US
        if self.fail == RC_FAIL_NO_PULSES:
            return ()
        if self.fail == RC_FAIL_NEUTRAL:
            return RC_NEUTRAL
        return RC_REST_PWM


#: rows of random numbers drawn at a time (two blocks are kept: a run of loop periods reads up to 64 at once)
NOISE_BLOCK = 1024


class Sensors:
    """The vehicle's simulated sensors (:mod:`sitl.world.sensorkernel`): IMU, barometer, compass and GPS with
    ArduPilot SITL's SIM_* models, and the RC receiver.

    ``rng``: the seeded ``numpy.random.Generator`` all the sensors' noise comes from (its uniform numbers in
    blocks of :data:`NOISE_BLOCK` periods, so the same seed gives the same readings however the loop periods
    are run); ``origin``: where local NED (0, 0, 0) is (home at boot); ``gravity``: the world's [m/s^2].  :meth:`configure` takes the SIM_*
    parameters."""

    def __init__(self, rng: np.random.Generator, origin: Location, period_s: float,
                 gravity: float = sk.STANDARD_GRAVITY) -> None:
        self.rng = rng
        self.receiver = RCReceiver()
        self.w = np.zeros(sk.W_LEN)
        self.origin = o = origin
        north, east, _ = global_to_ned(o, o.lat_deg + 1.0, o.lon_deg + 1.0, o.alt_amsl)
        field = earth_field(o.lat_deg, o.lon_deg, o.alt_amsl)
        w = self.w
        w[sk.W_ORIGIN:sk.W_ORIGIN + 3] = (o.lat_deg, o.lon_deg, o.alt_amsl)
        w[sk.W_LAT_M], w[sk.W_LON_M] = north, east
        w[sk.W_FIELD:sk.W_FIELD + 3] = field[:3]
        w[sk.W_DT] = period_s
        w[sk.W_GPS_HDOP] = sk.SITL_HDOP
        w[sk.W_HEAD] = sk.RING_N - 1
        w[sk.W_ACC_SCALE] = sk.STANDARD_GRAVITY / gravity
        self.noise = np.zeros((2 * NOISE_BLOCK, sk.NOISE_LEN))
        self._draw()
        self.cursor = NOISE_BLOCK        # the next period's row
        self.configure(None)

    def _draw(self) -> None:
        """The next block of uniform numbers in [0, 1) into the buffer's second half (in place)."""
        self.rng.random(out=self.noise[NOISE_BLOCK:])

    def set_wind(self, wind_ned: tuple[float, float, float]) -> None:
        """The steady wind [m/s NED] the barometer's airflow error is reckoned against."""
        self.w[sk.W_WIND:sk.W_WIND + 3] = wind_ned

    def rows(self, n: int) -> int:
        """Make ``n`` (at most :data:`NOISE_BLOCK`) rows of random numbers ready from the cursor; returns it."""
        if self.cursor + n > 2 * NOISE_BLOCK:
            self.noise[:NOISE_BLOCK] = self.noise[NOISE_BLOCK:]
            self._draw()
            self.cursor -= NOISE_BLOCK
        return self.cursor

    def configure(self, p, omega_max: float | None = None) -> None:
        """The SIM_* parameters (``p``: a parameter source; None: ArduPilot SITL's defaults); ``omega_max``:
        the rotors' top speed [rad/s] (the IMU's motor noise scales with throttle)."""
        w = self.w
        if omega_max is not None:
            w[sk.W_OMEGA_MAX] = omega_max
        if p is None:
            w[sk.W_DRIFT_SPEED], w[sk.W_DRIFT_TIME], w[sk.W_THR_MIN] = 0.05, 5.0, 0.1
            w[sk.W_VIB_MOT_MULT], w[sk.W_BARO_RND] = 1.0, 0.2
            w[sk.W_GPS_ENABLE], w[sk.W_GPS_SATS] = 1.0, 10.0
            self._gps_timing(100, 5)
            return
        w[sk.W_GYR_RND], w[sk.W_ACC_RND] = p["SIM_GYR1_RND"], p["SIM_ACC1_RND"]
        w[sk.W_DRIFT_SPEED], w[sk.W_DRIFT_TIME], w[sk.W_THR_MIN] = (p["SIM_DRIFT_SPEED"], p["SIM_DRIFT_TIME"],
                                                                      p["SIM_INS_THR_MIN"])
        for i, axis in enumerate("XYZ"):
            w[sk.W_ACC_BIAS + i] = p[f"SIM_ACC1_BIAS_{axis}"]
            w[sk.W_GYR_BIAS + i] = p[f"SIM_GYR1_BIAS_{axis}"]
            w[sk.W_VIB_FREQ + i] = p[f"SIM_VIB_FREQ_{axis}"]
            w[sk.W_MAG_OFS + i] = p[f"SIM_MAG1_OFS_{axis}"] * 1e-3
            w[sk.W_GPS_VERR + i] = p[f"SIM_GPS1_VERR_{axis}"]
        w[sk.W_GPS_GLITCH:sk.W_GPS_GLITCH + 3] = (p["SIM_GPS1_GLTCH_X"], p["SIM_GPS1_GLTCH_Y"], p["SIM_GPS1_GLTCH_Z"])
        w[sk.W_VIB_MOT_MAX], w[sk.W_VIB_MOT_MULT] = p["SIM_VIB_MOT_MAX"], p["SIM_VIB_MOT_MULT"]
        w[sk.W_BARO_RND], w[sk.W_BARO_DRIFT] = p["SIM_BARO_RND"], p["SIM_BARO_DRIFT"]
        w[sk.W_BARO_FAULT:sk.W_BARO_FAULT + 3] = (float(p["SIM_BARO_DISABLE"]), p["SIM_BARO_GLITCH"],
                                                  float(p["SIM_BARO_FREEZE"]))
        w[sk.W_BARO_WCF:sk.W_BARO_WCF + 6] = [p[f"SIM_BARO_WCF_{d}"] for d in ("FWD", "BAK", "RGT", "LFT", "UP", "DN")]
        w[sk.W_MAG_RND] = p["SIM_MAG_RND"] * 1e-3
        w[sk.W_GPS_ENABLE], w[sk.W_GPS_SATS] = float(p["SIM_GPS1_ENABLE"]), float(p["SIM_GPS1_NUMSATS"])
        w[sk.W_GPS_NOISE], w[sk.W_GPS_LOCK_S] = p["SIM_GPS1_NOISE"], p["SIM_GPS1_LCKTIME"]
        self._gps_timing(p["SIM_GPS1_LAG_MS"], p["SIM_GPS1_HZ"])

    def _gps_timing(self, lag_ms: float, hz: float) -> None:
        w = self.w
        dt = w[sk.W_DT]
        w[sk.W_GPS_LAG] = min(sk.RING_N - 1, max(0, round(lag_ms * 1e-3 / dt)))      # SIM_GPS1_LAG_MS: 0 or more
        w[sk.W_GPS_DIV] = max(1, round(1.0 / (max(1.0, hz) * dt)))        # SIM_GPS1_HZ: at least 1 Hz

    def sense_flat(self, vehicle: Vehicle, rd, t) -> None:
        """This loop period's flat readings of ``vehicle`` (the simulator's state, then the sensors: one row of
        random numbers taken) into ``rd``, the state's trigonometry into ``t``."""
        s = vehicle.values()
        sk.sense(s, vehicle.airframe.gravity, rd, t)
        row = self.rows(1)
        sk.sense_sensors(s, self.w, self.noise[row], rd, t)
        self.cursor = row + 1

    def read(self, vehicle: Vehicle, time_us: int) -> SensorReadings:
        """The readings at ``time_us`` (:meth:`sense_flat`), with the receiver's frame if one is due."""
        rd = [0.0] * READINGS_LEN
        self.sense_flat(vehicle, rd, [0.0] * T_LEN)
        return readings_from_flat(rd, time_us, self.receiver.read(time_us))


def readings_from_flat(rd, time_us: int, rc_pwm: tuple[int, ...]) -> SensorReadings:
    """:class:`SensorReadings` of flat readings (:func:`autopilot.hal.flat_readings`' inverse)."""
    v = [float(x) for x in rd]
    gps = None
    if v[R_GPS_NEW] != 0.0:
        gps = GpsFix(int(v[R_GPS_FIX]), int(v[R_GPS_SATS]), v[R_GPS_HDOP], v[R_GPS_LAT], v[R_GPS_LON], v[R_GPS_ALT],
                     (v[R_GPS_VEL], v[R_GPS_VEL + 1], v[R_GPS_VEL + 2]))
    return SensorReadings(
        time_us=time_us,
        roll=v[R_ROLL], pitch=v[R_PITCH], yaw=v[R_YAW],
        rate_frd=(v[R_RATE], v[R_RATE + 1], v[R_RATE + 2]), accel_frd=(v[R_ACCEL], v[R_ACCEL + 1], v[R_ACCEL + 2]),
        pos_ned=(v[R_POS], v[R_POS + 1], v[R_POS + 2]), vel_ned=(v[R_VEL], v[R_VEL + 1], v[R_VEL + 2]),
        rc_pwm=rc_pwm,
        gyro_frd=(v[R_GYRO], v[R_GYRO + 1], v[R_GYRO + 2]),
        imu_accel_frd=(v[R_IMU_ACCEL], v[R_IMU_ACCEL + 1], v[R_IMU_ACCEL + 2]),
        mag_frd=(v[R_MAG], v[R_MAG + 1], v[R_MAG + 2]), pressure_pa=v[R_PRESSURE], temperature_c=v[R_TEMPERATURE],
        gps=gps, battery_v=v[R_BATTERY_V], battery_a=v[R_BATTERY_A], baro_new=v[R_BARO_NEW] != 0.0,
        mag_new=v[R_MAG_NEW] != 0.0,
    )
