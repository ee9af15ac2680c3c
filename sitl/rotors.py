"""Rotors: where they sit, which way they spin, and what they push.

Physical layout of each geometry (rotor order as the airframe's motor
outputs; the ASCII diagrams are in ``autopilot/mixer.py``, which the firmware
must match; ``tests/test_mixer.py`` checks that it does):

* ``plus``: rotors 1, 3 on the body x axis (front, back), 2, 4 on the y axis
  (right, left); 1 and 3 spin CCW, 2 and 4 CW -- equations (10)-(13).
* ``x``: ArduCopter quad-X: 1 front-right CCW, 2 back-left CCW, 3 front-left
  CW, 4 back-right CW, each arm at 45 degrees.
"""

from __future__ import annotations

import math

from sitl.airframe import Airframe

_S = 1.0 / math.sqrt(2.0)
#: (x_frd, y_frd) in arm lengths and spin (+1 CW seen from above, -1 CCW), per rotor.
ROTOR_LAYOUTS = {
    "plus": ((1.0, 0.0, -1), (0.0, 1.0, 1), (-1.0, 0.0, -1), (0.0, -1.0, 1)),
    "x": ((_S, _S, -1), (-_S, -_S, -1), (_S, -_S, 1), (-_S, _S, 1)),
}

Wrench = tuple[float, float, float, float, float]   # thrust [N], M_x, M_y, M_z [N m], Omega_r [rad/s]


class RotorSet:
    """Four rotors: speed limits, first-order motor lag and the forces they make."""

    __slots__ = ("k_f", "k_m", "arm", "layout", "omega_min", "omega_max", "tau", "speed", "_alpha")

    def __init__(self, airframe: Airframe):
        self.k_f = airframe.thrust_coefficient
        self.k_m = airframe.moment_coefficient
        self.arm = airframe.arm_length
        self.layout = ROTOR_LAYOUTS[airframe.geometry]
        self.omega_min = airframe.rotor_speed_min
        self.omega_max = airframe.rotor_speed_max
        self.tau = airframe.motor_time_constant
        self.speed: tuple[float, ...] = (0.0, 0.0, 0.0, 0.0)      # actual rotor speeds [rad/s]
        self._alpha: tuple[float | None, float] = (None, 0.0)              # (dt, 1 - exp(-dt / tau)) of the last step


    def lag_alpha(self, dt: float) -> float:
        """The motor lag's step factor over ``dt``: 1 - exp(-dt / tau) (kept for the last dt)."""
        last_dt, alpha = self._alpha
        if dt != last_dt:
            alpha = 1.0 - math.exp(-dt / self.tau)
            self._alpha = (dt, alpha)
        return alpha

    def advance(self, commands, dt: float) -> tuple[float, ...]:
        """First-order lag towards the (clamped) commands over ``dt``, exact for a command held over dt."""
        alpha = self.lag_alpha(dt)
        lo, hi = self.omega_min, self.omega_max
        out = []
        for w, c in zip(self.speed, commands):
            c = 0.0 if not c > 0.0 else hi if c > hi else lo if c < lo else c
            out.append(w + alpha * (c - w))
        self.speed = tuple(out)
        return self.speed

    def wrench(self, speeds=None) -> Wrench:
        """Thrust and body moments of the rotors, equations (8), (9), (13) and Omega_r of (4).

        Thrust acts along -z_frd.  A rotor at (x, y) adds M_x = -y F, M_y = x F;
        a CCW rotor adds M_z = +k_M Omega^2, a CW one -k_M Omega^2.
        """
        kf, km, arm = self.k_f, self.k_m, self.arm
        thrust = mx = my = mz = omega_r = 0.0
        for (x, y, spin), w in zip(self.layout, speeds if speeds is not None else self.speed):
            w2 = w * w
            f = kf * w2
            thrust += f
            mx -= y * f
            my += x * f
            mz -= spin * km * w2
            omega_r += spin * w
        return thrust, mx * arm, my * arm, mz, omega_r
