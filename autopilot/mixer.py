"""Motor layouts and the mixer from control inputs U to rotor speeds Omega.

Control inputs, as in the paper (20)-(23) and (30):

* ``U1`` total thrust [N] (upwards, along -z_frd);
* ``U2`` roll input [N]: the roll moment is ``M_x = l * U2``;
* ``U3`` pitch input [N]: the pitch moment is ``M_y = l * U3``;
* ``U4`` yaw moment [N m].

A rotor at body position (x, y) [m] pushing up with F = k_f Omega^2 adds
``M_x = -y F`` and ``M_y = +x F`` (FRD: positive roll = right side down,
positive pitch = nose up).  A rotor spinning counter-clockwise seen from above
(CCW) drags the body clockwise, ``M_z = +k_M Omega^2``; a CW rotor gives
``-k_M Omega^2``.  The rotors' net spin, ``Omega_r`` of (4), counts CW rotors
(angular velocity along +z_frd, i.e. down) positive.

Plus geometry, the paper's equations (10)-(13) and (24)-(29) exactly::

                 x (forward)
                 ^
            1 (CCW)                    M_x = l k_f (-O2^2 + O4^2)          (10)
                 |                     M_y = l k_f ( O1^2 - O3^2)          (11)
      4 (CW) ----+---- 2 (CW)  --> y   M_z = k_M (O1^2 - O2^2 + O3^2 - O4^2) (12)
                 |                     Omega_r = -O1 + O2 - O3 + O4         (4)
            3 (CCW)

X geometry, ArduCopter's quad-X motor order and spin directions; each arm is
at 45 degrees and contributes l/sqrt(2) to roll and pitch::

      3 (CW)        1 (CCW)            M_x = l/sqrt2 k_f (-O1^2 + O2^2 + O3^2 - O4^2)
           \\  ^x  /                    M_y = l/sqrt2 k_f ( O1^2 - O2^2 + O3^2 - O4^2)
            \\ |  /                     M_z = k_M (O1^2 + O2^2 - O3^2 - O4^2)
             \\| /                      Omega_r = -O1 - O2 + O3 + O4
              +-----> y
             /  \\
            /    \\
      2 (CCW)      4 (CW)

The physics (``sitl/rotors.py``) builds the same allocation from the airframe
file; ``tests/test_mixer.py`` checks that physics (24) after this mixer (25)
is the identity for both geometries.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

#: (x_frd [in units of arm length], y_frd [arm lengths], spin) per rotor, in motor order.
#: spin = +1 for CW seen from above, -1 for CCW.
_S = 1.0 / math.sqrt(2.0)
LAYOUTS = {
    "plus": ((1.0, 0.0, -1), (0.0, 1.0, +1), (-1.0, 0.0, -1), (0.0, -1.0, +1)),
    "x": ((_S, _S, -1), (-_S, -_S, -1), (_S, -_S, +1), (-_S, _S, +1)),
}
#: ArduPilot FRAME_TYPE numbers of the layouts.
FRAME_TYPES = {0: "plus", 1: "x"}


def allocation_matrix(geometry: str, k_f: float, k_m: float) -> list[list[float]]:
    """The 4x4 matrix A of (24): ``U = A @ Omega^2`` with U = (U1, U2, U3, U4).

    Rows 2 and 3 are moments divided by the arm length l (so l cancels).
    """
    try:
        layout = LAYOUTS[geometry]
    except KeyError:
        raise ValueError(f"unknown geometry {geometry!r}; expected one of {', '.join(LAYOUTS)}") from None
    return [
        [k_f] * 4,
        [-y * k_f for x, y, s in layout],
        [x * k_f for x, y, s in layout],
        [-s * k_m for x, y, s in layout],
    ]


class MixerOutput(NamedTuple):
    rotor_speed: tuple[float, float, float, float]   # [rad/s]
    limit_rp: bool       # roll/pitch demand was scaled down
    limit_yaw: bool      # yaw demand was scaled down
    limit_thrust: int    # +1: thrust capped below demand, -1: thrust raised above demand, 0: none


class Mixer:
    """Turns (U1..U4) into rotor speeds with priorities roll/pitch > thrust > yaw.

    1. Roll and pitch are kept whole if their spread fits between the rotor
       limits, else scaled down (``limit_rp``).
    2. The collective (thrust) is then moved as little as needed to fit them
       (``limit_thrust``).
    3. Yaw gets the largest fraction of its demand that the remaining headroom
       allows (``limit_yaw``).
    Squared speeds are clamped to [Omega_min^2, Omega_max^2] before the square
    root, so a negative square is never rooted.
    """

    def __init__(self, geometry: str, k_f: float, k_m: float, omega_min: float, omega_max: float):
        if not 0.0 <= omega_min < omega_max:
            raise ValueError(f"rotor speed limits need 0 <= min < max, got {omega_min!r}, {omega_max!r}")
        if not (k_f > 0.0 and k_m > 0.0):
            raise ValueError("k_f and k_M must be positive")
        inverse = np.linalg.inv(np.array(allocation_matrix(geometry, k_f, k_m)))
        # column 0 is the collective (equal for all rotors), columns 1-3 roll/pitch/yaw
        self._inv = tuple(tuple(float(v) for v in row) for row in inverse)
        self.geometry = geometry
        self.lo = omega_min * omega_min
        self.hi = omega_max * omega_max

    def inverse_matrix(self) -> tuple[tuple[float, ...], ...]:
        """The matrix of (25): ``Omega^2 = inverse @ U``."""
        return self._inv

    def mix(self, u1: float, u2: float, u3: float, u4: float) -> MixerOutput:
        lo, hi = self.lo, self.hi
        (c, r0, p0, y0), (_, r1, p1, y1), (_, r2, p2, y2), (_, r3, p3, y3) = self._inv
        # roll/pitch part of each rotor's squared speed
        rp0, rp1, rp2, rp3 = r0 * u2 + p0 * u3, r1 * u2 + p1 * u3, r2 * u2 + p2 * u3, r3 * u2 + p3 * u3
        collective = c * u1
        rp_max = max(rp0, rp1, rp2, rp3)
        rp_min = min(rp0, rp1, rp2, rp3)
        span = rp_max - rp_min
        limit_rp = span > hi - lo
        if limit_rp:
            scale = (hi - lo) / span
            rp0, rp1, rp2, rp3 = rp0 * scale, rp1 * scale, rp2 * scale, rp3 * scale
            rp_max, rp_min = rp_max * scale, rp_min * scale
        limit_thrust = 0
        if collective + rp_max > hi:
            collective, limit_thrust = hi - rp_max, 1
        if collective + rp_min < lo:
            collective, limit_thrust = lo - rp_min, -1
        base = (collective + rp0, collective + rp1, collective + rp2, collective + rp3)
        yaw = (y0 * u4, y1 * u4, y2 * u4, y3 * u4)
        k = 1.0
        for b, y in zip(base, yaw):
            if y > 0.0:
                if b + y > hi:
                    k = min(k, (hi - b) / y)
            elif y < 0.0 and b + y < lo:
                k = min(k, (lo - b) / y)
        if k < 0.0:
            k = 0.0
        sqrt = math.sqrt
        w0, w1, w2, w3 = (base[0] + k * yaw[0], base[1] + k * yaw[1], base[2] + k * yaw[2], base[3] + k * yaw[3])
        speeds = (sqrt(hi if w0 > hi else lo if w0 < lo else w0), sqrt(hi if w1 > hi else lo if w1 < lo else w1),
                  sqrt(hi if w2 > hi else lo if w2 < lo else w2), sqrt(hi if w3 > hi else lo if w3 < lo else w3))
        return MixerOutput(speeds, limit_rp, k < 1.0, limit_thrust)
