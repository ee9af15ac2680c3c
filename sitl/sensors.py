"""Sensors: turn the simulated vehicle's ground truth into firmware readings.

Perfect for now (no noise, no delay).  An optional noise model takes a seeded
``numpy.random.Generator`` so that runs stay reproducible.
"""

from __future__ import annotations

from autopilot.hal import R_ACCEL, R_PITCH, R_POS, R_RATE, R_ROLL, R_VEL, R_YAW, READINGS_LEN, SensorReadings
from sitl import kernel
from sitl.vehicle import Vehicle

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


class Sensors:
    def __init__(self, rng=None, gyro_noise: float = 0.0, accel_noise: float = 0.0):
        """``gyro_noise`` [rad/s] and ``accel_noise`` [m/s^2] are white-noise standard deviations."""
        if (gyro_noise or accel_noise) and rng is None:
            raise ValueError("sensor noise needs a seeded numpy.random.Generator (rng=...)")
        self.rng = rng
        self.gyro_noise = gyro_noise
        self.accel_noise = accel_noise
        self.receiver = RCReceiver()

    def read(self, vehicle: Vehicle, time_us: int) -> SensorReadings:
        """The readings at ``time_us``: the noise-free ones of :func:`sitl.kernel.sense` (the flight core's),
        then the noise."""
        rd = [0.0] * READINGS_LEN
        kernel.sense(vehicle.flat_state(False), vehicle.airframe.gravity, rd, [0.0] * kernel.T_LEN)
        rates = (rd[R_RATE], rd[R_RATE + 1], rd[R_RATE + 2])
        accel = (rd[R_ACCEL], rd[R_ACCEL + 1], rd[R_ACCEL + 2])
        if self.rng is not None:
            if self.gyro_noise:
                rates = tuple(v + n for v, n in zip(rates, self.rng.normal(0.0, self.gyro_noise, 3)))
            if self.accel_noise:
                accel = tuple(v + n for v, n in zip(accel, self.rng.normal(0.0, self.accel_noise, 3)))
        return SensorReadings(
            time_us=time_us,
            roll=rd[R_ROLL], pitch=rd[R_PITCH], yaw=rd[R_YAW],     # an AHRS reports angles in (-pi, pi]
            rate_frd=rates, accel_frd=accel,
            pos_ned=(rd[R_POS], rd[R_POS + 1], rd[R_POS + 2]), vel_ned=(rd[R_VEL], rd[R_VEL + 1], rd[R_VEL + 2]),
            rc_pwm=self.receiver.read(time_us),
        )
