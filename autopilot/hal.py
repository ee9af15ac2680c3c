"""Hardware-abstraction boundary between the firmware and whatever drives it.

The firmware (:mod:`autopilot.firmware`) receives a :class:`SensorReadings` every
loop tick and answers with :class:`ActuatorCommands`.  Nothing else crosses.

Conventions (the single reference; `autopilot/mixer.py` holds the motor diagram):

* Local frame NED: x north, y east, z down, origin at home on the ground [m].
* Body frame FRD: x forward, y right, z down.
* Attitude: ZYX Euler angles (yaw psi, then pitch theta, then roll phi) of the
  rotation ``R_ned_frd`` that maps body vectors to NED: ``v_ned = R_ned_frd @ v_frd``.
  Positive roll = right side down, positive pitch = nose up, positive yaw =
  nose turning east (clockwise seen from above).
* Body rates ``(p, q, r)`` are the FRD components of the angular velocity [rad/s].
* SI units everywhere; a non-SI quantity carries its unit as a suffix
  (``yaw_deg``, ``time_us``, ``lat_e7``).
* Time is an integer count of microseconds of simulated time.
"""

from __future__ import annotations

from dataclasses import dataclass

Vec3 = tuple[float, float, float]


@dataclass(frozen=True, slots=True)
class SensorReadings:
    """What the flight controller's sensors report at ``time_us``.

    For now the readings are perfect (ground truth); a noise model can sit in
    ``sitl/sensors.py`` without the firmware noticing.
    """

    time_us: int
    roll: float          # [rad]
    pitch: float         # [rad]
    yaw: float           # [rad], in (-pi, pi]
    rate_frd: Vec3       # body rates p, q, r [rad/s]
    accel_frd: Vec3      # specific force measured by the IMU [m/s^2] (level at rest: (0, 0, -g))
    pos_ned: Vec3        # position relative to home [m]
    vel_ned: Vec3        # velocity [m/s]


@dataclass(frozen=True, slots=True)
class ActuatorCommands:
    """Rotor speed commands [rad/s] in the motor order of :mod:`autopilot.mixer`.

    A speed of 0 means the motor is stopped (disarmed).
    """

    time_us: int
    rotor_speed: tuple[float, float, float, float]
    armed: bool
