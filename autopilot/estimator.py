"""State estimate for the controllers.

The navigation filter (:func:`autopilot.core.nav_update`, AHRS_EKF_TYPE 3) makes it from the sensors: the
attitude, its trigonometry, the body rates, the position, the velocity and the NED acceleration
``a_ned = R_ned_frd @ f_frd + g e_z`` from the IMU's specific force; with AHRS_EKF_TYPE 10 it is the
simulator's state (:func:`autopilot.core.estimate_sim`).

The arithmetic is :func:`autopilot.core.estimate`, into the firmware's flight-core state
(:class:`autopilot.core.FastLoop`), where the compiled flight core also writes it; this object shows it
to the rest of the firmware as attributes.
"""

from __future__ import annotations

import math

from autopilot import core
from autopilot.core import GRAVITY
from autopilot.core.checks import (  # noqa: F401 - the flags' names, as the filter's (tests read them here)
    EKF_ATTITUDE,
    EKF_CONST_POS_MODE,
    EKF_POS_HORIZ_ABS,
    EKF_POS_HORIZ_REL,
    EKF_POS_VERT_ABS,
    EKF_PRED_POS_HORIZ_ABS,
    EKF_PRED_POS_HORIZ_REL,
    EKF_UNINITIALIZED,
    EKF_VELOCITY_HORIZ,
    EKF_VELOCITY_VERT,
    SIM_FLAGS,
    ekf_flags,
    ekf_variances,
    filter_has_position,
)
from autopilot.core.navfilter import baro_healthy
from autopilot.geo import Location, global_to_ned
from autopilot.geomag import earth_field
from autopilot.hal import GpsFix, SensorReadings, flat_readings
from autopilot.params import ParamSource

__all__ = ["Estimator", "GRAVITY"]



# (the estimate's fields, as module constants: Estimator.take runs between every run of the flight core)
_E_ROLL, _E_PITCH, _E_YAW, _E_P, _E_Q, _E_R = core.E_ROLL, core.E_PITCH, core.E_YAW, core.E_P, core.E_Q, core.E_R
_E_X, _E_Y, _E_Z, _E_VX, _E_VY, _E_VZ = core.E_X, core.E_Y, core.E_Z, core.E_VX, core.E_VY, core.E_VZ
_E_AX, _E_AY, _E_AZ, _E_CR, _E_SR = core.E_AX, core.E_AY, core.E_AZ, core.E_CR, core.E_SR
_E_CP, _E_SP, _E_CY, _E_SY, _E_FX = core.E_CP, core.E_SP, core.E_CY, core.E_SY, core.E_FX
_E_END = core.E_FX + 3


class Estimator:
    __slots__ = ("time_us", "roll", "pitch", "yaw", "p", "q", "r", "x", "y", "z",
                 "vx", "vy", "vz", "ax", "ay", "az", "cos_roll", "sin_roll", "cos_pitch",
                 "sin_pitch", "cos_yaw", "sin_yaw", "valid", "accel_frd", "fast", "status")

    def __init__(self, fast: core.FastLoop | None = None) -> None:
        self.fast = fast if fast is not None else core.FastLoop()
        self.status = FilterStatus(self.fast)
        self.valid = False
        self.take(0)
        self.valid = False

    def update(self, s: SensorReadings) -> bool:
        """Take new readings; returns False (and keeps the old estimate) if any is not finite."""
        fast = self.fast
        rd = fast.readings(flat_readings(s))
        if not fast.estimate(fast.f, fast.g, rd):
            return False
        self.take(s.time_us)
        return True

    def take(self, time_us: int) -> None:
        """Show the estimate the flight-core state holds (made there at ``time_us``)."""
        v = self.fast.values(0, _E_END)       # (one read: the estimate's fields all lie before E_FX's end)
        self.roll, self.pitch, self.yaw = v[_E_ROLL], v[_E_PITCH], v[_E_YAW]
        self.p, self.q, self.r = v[_E_P], v[_E_Q], v[_E_R]
        self.x, self.y, self.z = v[_E_X], v[_E_Y], v[_E_Z]
        self.vx, self.vy, self.vz = v[_E_VX], v[_E_VY], v[_E_VZ]
        self.ax, self.ay, self.az = v[_E_AX], v[_E_AY], v[_E_AZ]
        self.cos_roll, self.sin_roll = v[_E_CR], v[_E_SR]
        self.cos_pitch, self.sin_pitch = v[_E_CP], v[_E_SP]
        self.cos_yaw, self.sin_yaw = v[_E_CY], v[_E_SY]
        self.accel_frd = (v[_E_FX], v[_E_FX + 1], v[_E_FX + 2])
        self.time_us = time_us
        self.valid = True


# the attitude filter's gains (no ArduPilot parameter: EKF3 has no such constants, its covariances do this)
YAW_P = 0.5           # [rad/s per rad] the compass's pull on the heading
BIAS_I = 0.01         # the gyro bias's integral gain
TILT_P_FREE = 0.2     # [rad/s per unit] the accelerometer's pull while no GPS velocity shows the tilt
ACC_BIAS_I = 0.05     # [1/s^3] the vertical accelerometer bias's pull by the height innovation
RETRY_S = 7.0         # EKF3's gpsRetryTimeNoTAS / posRetryTimeNoVel
TILT_DRIFT_S = 15.0   # EKF3's tiltDriftTimeMax: no aiding for this long stops it
RECEIVER_LAG_MS = 100  # GPS1_DELAY_MS 0: the simulated receiver's lag (ArduPilot asks the driver)


GPS_LAG_MAX_MS = 250  # the most of a receiver's lag EKF3 allows for (its buffers' span)


def _within(value: float, lo: float, hi: float) -> float:
    return lo if value < lo else hi if value > hi else value


def _gate(percent: float) -> float:
    """An EK3_*_I_GATE [% of a standard deviation] as EKF3 takes it: MAX(0.01 * gate, 1)."""
    return max(0.01 * percent, 1.0)


def configure_filter(fast: core.FastLoop, p: ParamSource, origin: Location) -> None:
    """The navigation filter's configuration (``g``'s G_EKF_TYPE on) from the parameters and the EKF origin;
    the loop period (G_DT) must be set already."""
    dt = fast.g[core.G_DT]
    # AP_GPS::get_lag: GPS1_DELAY_MS above 0, else the receiver's own; EKF3 takes at most 250 ms of it
    lag_ms = min(p["GPS1_DELAY_MS"] if p["GPS1_DELAY_MS"] > 0 else RECEIVER_LAG_MS, GPS_LAG_MAX_MS)
    decl = earth_field(origin.lat_deg, origin.lon_deg, origin.alt_amsl)[3] if p["COMPASS_AUTODEC"] \
        else p["COMPASS_DEC"]
    north, east, _ = global_to_ned(origin, origin.lat_deg + 1.0, origin.lon_deg + 1.0, origin.alt_amsl)
    values = {
        core.G_EKF_TYPE: core.EKF_TYPE_SIM if p["AHRS_EKF_TYPE"] == 10 else 3.0,
        core.G_GPS_LAG: float(round(lag_ms * 1e-3 / dt)) if dt > 0 else 0.0,
        core.G_ORIGIN: origin.lat_deg, core.G_ORIGIN + 1: origin.lon_deg, core.G_ORIGIN + 2: origin.alt_amsl,
        core.G_LAT_M: north, core.G_LON_M: east, core.G_DECL: decl,
        core.G_YAW_P: YAW_P, core.G_BIAS_I: BIAS_I,
        # (EKF3's constrain_ftype(_gyrNoise, 0, 1) and (_gyroBiasProcessNoise, 0, 1): the documented ranges are metadata)
        core.G_GYRO_NSE: _within(p["EK3_GYRO_P_NSE"], 0.0, 1.0), core.G_GBIAS_NSE: _within(p["EK3_GBIAS_P_NSE"], 0.0, 1.0),
        core.G_TAU_OUT: _within(0.01 * p["EK3_TAU_OUTPUT"], 0.1, 0.5),     # (EKF3's constrain)
        # EKF3 constrains its noises and takes its gates as at least one standard deviation (NavEKF3_core's
        # constrain_ftype(_gpsHorizVelNoise, 0.05, 5), MAX(0.01 * _gpsVelInnovGate, 1), ...): so may we
        core.G_ACC_NSE: _within(p["EK3_ACC_P_NSE"], 0.01, 1.0),
        core.G_VEL_NSE: _within(p["EK3_VELNE_M_NSE"], 0.05, 5.0), core.G_VELD_NSE: _within(p["EK3_VELD_M_NSE"], 0.05, 5.0),
        core.G_POS_NSE: _within(p["EK3_POSNE_M_NSE"], 0.1, 10.0), core.G_ALT_NSE: _within(p["EK3_ALT_M_NSE"], 0.1, 100.0),
        core.G_VEL_GATE: _gate(p["EK3_VEL_I_GATE"]), core.G_POS_GATE: _gate(p["EK3_POS_I_GATE"]),
        core.G_HGT_GATE: _gate(p["EK3_HGT_I_GATE"]), core.G_MAG_GATE: _gate(p["EK3_MAG_I_GATE"]),
        core.G_MAG_NSE: _within(p["EK3_MAG_M_NSE"], 0.01, 0.5), core.G_GLITCH_RAD: float(max(0, p["EK3_GLITCH_RAD"])),
        core.G_NOAID_NSE: _within(p["EK3_NOAID_M_NSE"], 0.5, 50.0), core.G_RETRY_S: RETRY_S,
        core.G_TILT_DRIFT_S: TILT_DRIFT_S,
        core.G_TILT_P_FREE: TILT_P_FREE, core.G_ACC_BIAS_I: ACC_BIAS_I,
    }
    g = fast.g
    for at, value in values.items():
        g[at] = value


class FilterStatus:
    """What the navigation filter says of itself (read from the flight-core state when asked): EKF3's
    filter status flags, its variances (the square roots of the innovation test ratios, as EKF3's
    getVariances) and its sensors as last read."""

    def __init__(self, fast: core.FastLoop) -> None:
        self.fast = fast

    @property
    def simulated(self) -> bool:
        return self.fast.g[core.G_EKF_TYPE] == core.EKF_TYPE_SIM

    def initialised(self) -> bool:
        """The filter has aligned (not EKF_UNINITIALIZED): one read, for the checks asked all the time."""
        return self.simulated or self.fast.f[core.K_STATE] != 0.0

    def flags(self) -> int:
        """EKF_STATUS_FLAGS (EKF3's getFilterStatus)."""
        return int(ekf_flags(self.fast.f, self.fast.g))

    def has_position(self) -> bool:
        """An absolute horizontal position (ArduCopter's ekf_has_absolute_position)."""
        return self.simulated or bool(filter_has_position(self.fast.f))

    def check(self) -> tuple[bool, float, float, float, float]:
        """has_position() and variances() from one read of the filter's state (Copter's ekf_check asks both)."""
        if self.simulated:
            return True, 0.0, 0.0, 0.0, 0.0
        vel, pos, hgt, mag = ekf_variances(self.fast.f, self.fast.g)
        return bool(filter_has_position(self.fast.f)), float(vel), float(pos), float(hgt), float(mag)

    def variances(self) -> tuple[float, float, float, float]:
        """Velocity, horizontal position, height and compass variances (normalised innovations)."""
        _, vel, pos, hgt, mag = self.check()
        return vel, pos, hgt, mag

    def _vector(self, at: int) -> tuple[float, float, float]:
        v = self.fast.values(at, at + 3)
        return v[0], v[1], v[2]

    def sensors(self) -> tuple[tuple[float, float, float], tuple[float, float, float], tuple[float, float, float],
                               float, float]:
        """The gyro [rad/s], accelerometer [m/s^2], compass [gauss] FRD, pressure [Pa], temperature [degC]
        as the firmware last read them."""
        f = self.fast.f
        return (self._vector(core.K_SNS_GYRO), self._vector(core.K_SNS_ACCEL), self._vector(core.K_SNS_MAG),
                float(f[core.K_SNS_PRESSURE]), float(f[core.K_SNS_TEMPERATURE]))

    def battery(self) -> tuple[float, float]:
        """The battery's voltage [V] and current [A] as the firmware last read them."""
        f = self.fast.f
        return float(f[core.K_SNS_BATTERY_V]), float(f[core.K_SNS_BATTERY_A])

    def gps(self) -> GpsFix | None:
        """The last GPS fix (None before the first)."""
        f = self.fast.f
        if f[core.K_GPS_TIME] == 0.0 and f[core.K_GPS_FIX] == 0.0:
            return None
        return GpsFix(int(f[core.K_GPS_FIX]), int(f[core.K_GPS_SATS]), float(f[core.K_GPS_HDOP]),
                      float(f[core.K_GPS_LAT]), float(f[core.K_GPS_LON]), float(f[core.K_GPS_ALT]),
                      self._vector(core.K_GPS_VEL))

    def baro_healthy(self) -> bool:
        """AP_Baro's health: a sample within BARO_TIMEOUT_MS (500 ms)."""
        return bool(baro_healthy(self.fast.f))

    def gps_age_s(self) -> float:
        f = self.fast.f
        return float(f[core.K_TIME] - f[core.K_GPS_TIME])

    def sim_state(self) -> tuple[float, ...]:
        """The simulator's state the readings carried, laid out as the readings' R_ROLL..R_VEL (roll, pitch, yaw,
        rates, specific force, position, velocity): index it with ``R_* - R_ROLL``."""
        return tuple(self.fast.values(core.K_SIM, core.K_SIM + core.SIM_READINGS))

    def vibration(self) -> tuple[float, float, float]:
        """The IMU's vibration levels [m/s^2] per axis."""
        v = self._vector(core.K_VIBE_SQ)
        return math.sqrt(max(0.0, v[0])), math.sqrt(max(0.0, v[1])), math.sqrt(max(0.0, v[2]))

    def vehicle_checks(self) -> tuple[tuple[float, ...], tuple[bool, float, float, float, float]]:
        """What the firmware's 10 Hz vehicle task asks: :meth:`events` (as floats) and :meth:`check`."""
        f = self.fast.f
        events = (float(f[core.K_EV_ALIGNED]), float(f[core.K_EV_GPS]), float(f[core.K_EV_NO_AID]),
                  float(f[core.K_EV_RESET]))
        return events, self.check()

    def events(self) -> tuple[int, int, int, int]:
        """How often the filter has aligned, started using the GPS, stopped aiding, reset its position."""
        f = self.fast.f
        return int(f[core.K_EV_ALIGNED]), int(f[core.K_EV_GPS]), int(f[core.K_EV_NO_AID]), int(f[core.K_EV_RESET])
