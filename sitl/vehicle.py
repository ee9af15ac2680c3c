"""The simulated vehicle: rigid body + rotors + ground, advanced in fixed steps."""

from __future__ import annotations

import math

from sitl.airframe import Airframe
from sitl.dynamics import State, integrand, rk4_step
from sitl.rotors import RotorSet


class Vehicle:
    """State of one simulated quadcopter and its fixed-step integrator.

    Ground contact: the ground is the plane z = 0 (NED).  A vehicle on the
    ground rests there level and still, and starts to integrate its dynamics
    only when the rotors' thrust exceeds its weight (net acceleration upwards).
    A vehicle reaching z >= 0 while descending is stopped there (touchdown).
    """

    def __init__(self, airframe: Airframe, state: State | None = None, rotor_speed=None):
        self.airframe = airframe
        self.rotors = RotorSet(airframe)
        self._f, self._k = integrand(airframe)
        self.state = State() if state is None else State(*state)
        if rotor_speed is not None:
            self.rotors.speed = tuple(float(w) for w in rotor_speed)
        self.on_ground = self.state.z >= 0.0
        if self.on_ground:
            self.state = self._rest(self.state)
        self.accel_ned = (0.0, 0.0, 0.0)    # mean acceleration over the last step [m/s^2]
        self.wind_ned = (0.0, 0.0, 0.0)     # the air's velocity [m/s] (sitl.environment.Wind sets it)

    @staticmethod
    def _rest(s: State) -> State:
        return State(0.0, 0.0, 0.0, 0.0, s.psi, 0.0, s.x, 0.0, s.y, 0.0, 0.0, 0.0)

    def step(self, rotor_commands, dt: float) -> None:
        """Advance by ``dt`` seconds with the rotor speed commands held."""
        af = self.airframe
        self.rotors.advance(rotor_commands, dt)
        wrench = self.rotors.wrench()
        s = self.state
        if self.on_ground:
            # resting level: lift off only if thrust exceeds weight
            if wrench[0] <= af.mass * af.gravity:
                self.accel_ned = (0.0, 0.0, 0.0)
                return
            self.on_ground = False
        new = rk4_step(self._f, s, wrench + self.wind_ned, self._k, dt)
        if new[10] >= 0.0 and new[11] >= 0.0:
            # touchdown (or still pressed on the ground): stop on the ground plane
            new = self._rest(State._make(new))
            self.on_ground = True
        inv = 1.0 / dt
        self.accel_ned = ((new[7] - s[7]) * inv, (new[9] - s[9]) * inv, (new[11] - s[11]) * inv)
        self.state = State._make(new)

    def rotation_ned_frd(self):
        """R_ned_frd as three row tuples (v_ned = R_ned_frd @ v_frd), ZYX Euler angles."""
        s = self.state
        cr, sr = math.cos(s.phi), math.sin(s.phi)
        cp, sp = math.cos(s.theta), math.sin(s.theta)
        cy, sy = math.cos(s.psi), math.sin(s.psi)
        return (
            (cp * cy, sr * sp * cy - cr * sy, cr * sp * cy + sr * sy),
            (cp * sy, sr * sp * sy + cr * cy, cr * sp * sy - sr * cy),
            (-sp, sr * cp, cr * cp),
        )

    def body_rates(self) -> tuple[float, float, float]:
        """(p, q, r) [rad/s]; in the paper fidelity the Euler rates, as the paper assumes (R_r = I)."""
        s = self.state
        return (s.p, s.q, s.r)
