"""State estimate for the controllers.

With perfect sensors the estimate is the readings themselves plus what the
controllers derive from them: trigonometry of the attitude and the NED
acceleration ``a_ned = R_ned_frd @ f_frd + g e_z`` from the IMU's specific force.
A noisy sensor model would put a real filter here; the controllers would not change.

The arithmetic is :func:`autopilot.core.estimate`, into the firmware's flight-core state
(:class:`autopilot.core.FastLoop`), where the compiled flight core also writes it; this object shows it
to the rest of the firmware as attributes.
"""

from __future__ import annotations

from autopilot import core
from autopilot.core import GRAVITY
from autopilot.hal import SensorReadings

__all__ = ["Estimator", "GRAVITY"]

_FIELDS = ("roll", "pitch", "yaw", "p", "q", "r", "x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az",
           "cos_roll", "sin_roll", "cos_pitch", "sin_pitch", "cos_yaw", "sin_yaw")
assert _FIELDS.index("cos_roll") == core.E_CR and len(_FIELDS) == core.E_FX


class Estimator:
    __slots__ = ("time_us", "roll", "pitch", "yaw", "p", "q", "r", "x", "y", "z",
                 "vx", "vy", "vz", "ax", "ay", "az", "cos_roll", "sin_roll", "cos_pitch",
                 "sin_pitch", "cos_yaw", "sin_yaw", "valid", "accel_frd", "fast")

    def __init__(self, fast: core.FastLoop | None = None) -> None:
        self.fast = fast if fast is not None else core.FastLoop()
        self.valid = False
        self.take(0)
        self.valid = False

    def update(self, s: SensorReadings) -> bool:
        """Take new readings; returns False (and keeps the old estimate) if any is not finite."""
        fast = self.fast
        rd = fast.readings([s.roll, s.pitch, s.yaw, *s.rate_frd, *s.accel_frd, *s.pos_ned, *s.vel_ned])
        if not fast.estimate(fast.f, rd):
            return False
        self.take(s.time_us)
        return True

    def take(self, time_us: int) -> None:
        """Show the estimate the flight-core state holds (made there at ``time_us``)."""
        v = self.fast.values(0, core.E_FX + 3)
        (self.roll, self.pitch, self.yaw, self.p, self.q, self.r, self.x, self.y, self.z, self.vx, self.vy,
         self.vz, self.ax, self.ay, self.az, self.cos_roll, self.sin_roll, self.cos_pitch, self.sin_pitch,
         self.cos_yaw, self.sin_yaw) = v[:core.E_FX]
        self.accel_frd = (v[core.E_FX], v[core.E_FX + 1], v[core.E_FX + 2])
        self.time_us = time_us
        self.valid = True
