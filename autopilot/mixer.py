"""Motor layouts and the motors' mixer (ArduCopter's AP_MotorsMatrix) from normalised commands to rotor speeds.

The paper turns its control inputs U1..U4 (thrust [N], roll and pitch inputs
[N], yaw moment [N m], (20)-(23)) into rotor speeds with the inverse
allocation (25) and a model of mass, inertia and rotor coefficients.
ArduCopter, and this firmware, have no such model: the rate loops give
normalised roll, pitch and yaw commands and the altitude loop a throttle,
mixed per motor with fixed factors (:class:`Motors`).  At hover the two agree
to first order: a roll command r moves each X-frame motor's thrust by
+-0.5 r T_max, i.e. ``U2 = sqrt(2) T_max r`` (plus frame: ``U2 = T_max r``),
T_max the thrust of one motor at full throttle.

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

The physics (``sitl/world/dynamics.py``: ROTOR_LAYOUTS) builds the same layout from the airframe
file; ``tests/test_mixer.py`` checks that each command turns the simulated
vehicle about its own axis only, for both geometries.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

from autopilot import core
from autopilot.core import thrust_curve
from autopilot.params import ParamSource

#: (x_frd [in units of arm length], y_frd [arm lengths], spin) per rotor, in motor order.
#: spin = +1 for CW seen from above, -1 for CCW.
_S = 1.0 / math.sqrt(2.0)
LAYOUTS = {
    "plus": ((1.0, 0.0, -1), (0.0, 1.0, +1), (-1.0, 0.0, -1), (0.0, -1.0, +1)),
    "x": ((_S, _S, -1), (-_S, -_S, -1), (_S, -_S, +1), (-_S, _S, +1)),
}
#: ArduPilot FRAME_TYPE numbers of the layouts.
FRAME_TYPES = {0: "plus", 1: "x"}


class MixerOutput(NamedTuple):
    rotor_speed: tuple[float, float, float, float]   # [rad/s], the ESC commands sent through the HAL
    limit_rp: bool       # roll/pitch demand was scaled down
    limit_yaw: bool      # yaw demand was cut
    limit_thrust: int    # +1: throttle capped below demand, -1: throttle at its lower limit, 0: none
    actuator: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)   # 0..1 of the PWM range, per motor


def output_from(f: Any) -> MixerOutput:
    """The mixer output held in a flight-core state array (:mod:`autopilot.core`)."""
    w = f[core.O_ROTOR:core.O_ROTOR + 4]
    a = f[core.O_ACT:core.O_ACT + 4]
    if not isinstance(w, list):
        w, a = w.tolist(), a.tolist()
    return MixerOutput((w[0], w[1], w[2], w[3]), f[core.O_LIMIT_RP] != 0.0, f[core.O_LIMIT_YAW] != 0.0,
                       int(f[core.O_LIMIT_THRUST]), (a[0], a[1], a[2], a[3]))


def write_output(f: Any, out: MixerOutput) -> None:
    """Put ``out`` into a flight-core state array."""
    for i in range(4):
        f[core.O_ROTOR + i] = out.rotor_speed[i]
        f[core.O_ACT + i] = out.actuator[i]
    f[core.O_LIMIT_RP] = 1.0 if out.limit_rp else 0.0
    f[core.O_LIMIT_YAW] = 1.0 if out.limit_yaw else 0.0
    f[core.O_LIMIT_THRUST] = float(out.limit_thrust)


class Motors:
    """ArduCopter's AP_MotorsMatrix for the quad layouts: normalised inputs, rotor-speed commands out.

    Inputs, as ArduCopter's rate and position controllers give them: ``roll``, ``pitch``, ``yaw``
    (normalised, -1..1: the rate PIDs' outputs) and ``throttle`` (0..1, the fraction of full thrust,
    MOT_THST_HOVER at hover).  Each motor's thrust is ``throttle + roll * roll_factor + pitch *
    pitch_factor + yaw * yaw_factor``, with the factors of AP_MotorsMatrix::normalise_rpy_factors
    (each axis scaled to +-0.5), mixed by output_armed_stabilizing: roll and pitch first, yaw in the
    headroom left (at least MOT_YAW_HEADROOM), the throttle moved as little as needed to fit them.
    Thrust -> actuator: the thrust curve (MOT_THST_EXPO) over MOT_SPIN_MIN..MOT_SPIN_MAX
    (thrust_to_actuator).  Actuator -> rotor speed: this emulator's ESC, ``actuator * MOT_OMEGA_MAX``
    (a speed-controlled ESC calibrated to the full PWM range).
    """

    def __init__(self, geometry: str):
        try:
            layout = LAYOUTS[geometry]
        except KeyError:
            raise ValueError(f"unknown geometry {geometry!r}; expected one of {', '.join(LAYOUTS)}") from None
        self.geometry = geometry

        def normalised(values: list[float]) -> tuple[float, ...]:
            top = max(abs(v) for v in values)
            return tuple(0.5 * v / top for v in values)
        self.roll_factor = normalised([-y for x, y, s in layout])     # right side down: left motors up
        self.pitch_factor = normalised([x for x, y, s in layout])     # nose up: front motors up
        self.yaw_factor = normalised([float(-s) for x, y, s in layout])   # nose right: CCW motors up
        self.configure(0.65, 0.15, 0.95, 0.10, 0.2, 1.0)

    def configure(self, expo: float, spin_min: float, spin_max: float, spin_arm: float, yaw_headroom: float,
                  omega_max: float) -> None:
        if not 0.0 <= spin_arm <= spin_min < spin_max <= 1.0:
            raise ValueError("motor outputs need 0 <= MOT_SPIN_ARM <= MOT_SPIN_MIN < MOT_SPIN_MAX <= 1")
        if not omega_max > 0.0:
            raise ValueError("MOT_OMEGA_MAX must be positive")
        self.expo, self.spin_min, self.spin_max, self.spin_arm = expo, spin_min, spin_max, spin_arm
        self.yaw_headroom, self.omega_max = yaw_headroom, omega_max

    def configure_from(self, params: ParamSource, omega_max: float) -> None:
        """:meth:`configure` from the MOT_* parameters, with the ESC's full-scale rotor speed ``omega_max``."""
        self.configure(params["MOT_THST_EXPO"], params["MOT_SPIN_MIN"], params["MOT_SPIN_MAX"],
                       params["MOT_SPIN_ARM"], params["MOT_YAW_HEADROOM"] * 0.001, omega_max)

    def actuator(self, thrust: float) -> float:
        """AP_MotorsMulticopter::thrust_to_actuator."""
        return float(self.spin_min + (self.spin_max - self.spin_min) * thrust_curve(thrust, self.expo))

    def motor_thrust(self, actuator: float) -> float:
        """The thrust fraction a motor gives at ``actuator``, as this emulator's ESC and a k_f Omega^2 rotor
        make it (thrust at actuator 1 = 1): the inverse the thrust curve approximates."""
        return actuator * actuator

    def idle(self) -> MixerOutput:
        """Armed on the ground: the motors spin at MOT_SPIN_ARM."""
        a = self.spin_arm
        w = a * self.omega_max
        return MixerOutput((w, w, w, w), False, False, -1, (a, a, a, a))

    def write_config(self, g: Any) -> None:
        """This mixer's factors and motor settings into a flight-core configuration array
        (:mod:`autopilot.core`)."""
        for i in range(4):
            g[core.G_ROLL_F + i] = self.roll_factor[i]
            g[core.G_PITCH_F + i] = self.pitch_factor[i]
            g[core.G_YAW_F + i] = self.yaw_factor[i]
        g[core.G_EXPO], g[core.G_SPIN_MIN], g[core.G_SPIN_MAX] = self.expo, self.spin_min, self.spin_max
        g[core.G_YAW_HEADROOM], g[core.G_OMEGA_MAX] = self.yaw_headroom, self.omega_max

    def output(self, roll: float, pitch: float, yaw: float, throttle: float, throttle_avg_max: float) -> MixerOutput:
        """AP_MotorsMatrix::output_armed_stabilizing (no voltage compensation, no lost-motor handling): the
        arithmetic of :func:`autopilot.core.mix`, which the rate loop runs."""
        g = [0.0] * core.G_LEN
        self.write_config(g)
        f = [0.0] * core.F_LEN
        core.mix(f, g, roll, pitch, yaw, throttle, throttle_avg_max)
        return output_from(f)

    def hover_throttle(self, hover_fraction: float) -> float:
        """The throttle at which each motor gives ``hover_fraction`` of its full thrust (a vehicle's
        MOT_THST_HOVER, as ArduCopter learns it), by bisection of :meth:`motor_thrust` after :meth:`actuator`."""
        lo, hi = 0.0, 1.0
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            if self.motor_thrust(self.actuator(mid)) < hover_fraction:
                lo = mid
            else:
                hi = mid
        return 0.5 * (lo + hi)
