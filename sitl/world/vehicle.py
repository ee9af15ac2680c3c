"""The simulated vehicle: a readable view of its flat state (:data:`sitl.world.dynamics.STATE`), which
:func:`sitl.world.dynamics.physics_step` advances -- here one step at a time, in the flight core many."""

from __future__ import annotations

import numpy as np

from sitl.core import jit
from sitl.world import dynamics
from sitl.world.airframe import Airframe
from sitl.world.dynamics import (
    RIGID,
    S_ACCEL,
    S_CRASHED,
    S_GROUND,
    S_ROTOR,
    STATE_LEN,
    T_LEN,
    U_ALPHA,
    U_COMMAND,
    U_DT,
    U_LEN,
    U_MOTOR,
    U_SHOVE,
    U_SUPPLY,
    U_WIND,
    State,
)

_NO_TRIG = np.zeros(T_LEN)           # the physics step's trigonometry, never valid here: it computes its own
_NONE3 = (0.0, 0.0, 0.0)


class Vehicle:
    """One simulated quadcopter: its state array ``s``, the airframe's coefficients ``k`` and the inputs it
    is stepped with (wind, push, motor factors, supply), all as :mod:`sitl.world.dynamics` lays them out.

    Ground contact: the ground is the plane z = 0 (NED).  A vehicle on the ground rests there level and
    still, and starts to integrate its dynamics only when the rotors' thrust exceeds its weight (net
    acceleration upwards).  A vehicle reaching z >= 0 while descending is stopped there (touchdown).
    """

    def __init__(self, airframe: Airframe, state: State | None = None, rotor_speed=None):
        self.airframe = airframe
        self.k = dynamics.coefficients(airframe)          # (a numpy array: compiled code takes it as it is)
        self._k_plain = self.k.tolist()
        self.s: list[float] | np.ndarray = [0.0] * STATE_LEN
        self.u = np.zeros(U_LEN)
        self.u[U_MOTOR:U_MOTOR + 4] = 1.0
        self.u[U_SUPPLY] = 1.0
        self._alpha: tuple[float | None, float] = (None, 0.0)   # (dt, its motor-lag factor), kept for the last dt
        self.state = State() if state is None else State(*state)
        if rotor_speed is not None:
            self.rotor_speed = tuple(float(w) for w in rotor_speed)
        if self.state.z >= 0.0:
            self.on_ground = True
            self.state = self._rest(self.state)
        jit.start_compiling()

    # --- the state, read and set by name ---------------------------------------------------------------
    @property
    def state(self) -> State:
        s = self.s
        return State._make(s[:RIGID] if isinstance(s, list) else s[:RIGID].tolist())

    @state.setter
    def state(self, value) -> None:
        self.s[:RIGID] = [float(v) for v in value]

    @property
    def rotor_speed(self) -> tuple[float, float, float, float]:
        """The rotors' speeds [rad/s], in the airframe's motor order."""
        s = self.s
        w = s[S_ROTOR:S_ROTOR + 4] if isinstance(s, list) else s[S_ROTOR:S_ROTOR + 4].tolist()
        return w[0], w[1], w[2], w[3]

    @rotor_speed.setter
    def rotor_speed(self, value) -> None:
        self.s[S_ROTOR:S_ROTOR + 4] = [float(v) for v in value]

    @property
    def on_ground(self) -> bool:
        return bool(self.s[S_GROUND] != 0.0)

    @on_ground.setter
    def on_ground(self, value: bool) -> None:
        self.s[S_GROUND] = 1.0 if value else 0.0

    @property
    def accel_ned(self) -> tuple[float, float, float]:
        """The mean acceleration over the last step [m/s^2]."""
        s = self.s
        return float(s[S_ACCEL]), float(s[S_ACCEL + 1]), float(s[S_ACCEL + 2])

    @accel_ned.setter
    def accel_ned(self, value) -> None:
        self.s[S_ACCEL:S_ACCEL + 3] = [float(v) for v in value]

    @property
    def crashed(self) -> bool:
        """Hit the ground hard: on its side for good."""
        return bool(self.s[S_CRASHED] != 0.0)

    # --- the inputs it is stepped with ---------------------------------------------------------------------
    def _vector(self, at: int, width: int) -> tuple[float, ...]:
        return tuple(self.u[at:at + width].tolist())

    @property
    def wind_ned(self) -> tuple[float, float, float]:
        """The air's velocity [m/s] (sitl.world.environment.Wind sets it)."""
        w = self.u[U_WIND:U_WIND + 3].tolist()
        return w[0], w[1], w[2]

    @wind_ned.setter
    def wind_ned(self, value) -> None:
        self.u[U_WIND:U_WIND + 3] = value

    @property
    def shove_frd(self) -> tuple[float, float, float]:
        """A push [m/s^2], body frame (SIM_SHOVE_*: a hand throwing it)."""
        w = self.u[U_SHOVE:U_SHOVE + 3].tolist()
        return w[0], w[1], w[2]

    @shove_frd.setter
    def shove_frd(self, value) -> None:
        self.u[U_SHOVE:U_SHOVE + 3] = value

    @property
    def motor_factor(self) -> tuple[float, ...]:
        """Each motor's thrust factor (SIM_ENGINE_FAIL / SIM_ENGINE_MUL)."""
        return self._vector(U_MOTOR, 4)

    @motor_factor.setter
    def motor_factor(self, value) -> None:
        self.u[U_MOTOR:U_MOTOR + 4] = value

    @property
    def supply(self) -> float:
        """The battery's voltage over its full voltage (the rotors' top speed follows it)."""
        return float(self.u[U_SUPPLY])

    @supply.setter
    def supply(self, value: float) -> None:
        self.u[U_SUPPLY] = value

    def lag_alpha(self, dt: float) -> float:
        """The motor lag's factor over a step of ``dt`` (:func:`sitl.world.dynamics.lag_alpha`, kept for the last dt)."""
        last_dt, alpha = self._alpha
        if dt != last_dt:
            alpha = dynamics.lag_alpha(self.airframe.motor_time_constant, dt)
            self._alpha = (dt, alpha)
        return alpha

    # --- the arrays, for the flight core ----------------------------------------------------------------------
    def values(self) -> list[float]:
        """The state array's values, a list (a copy)."""
        s = self.s
        return list(s) if isinstance(s, list) else s.tolist()

    def arrays(self, compiled: bool) -> tuple:
        """(state, coefficients): numpy arrays for compiled code (the state array becomes the one kept), lists
        for the plain functions."""
        s = self.s
        if compiled:
            if isinstance(s, list):
                self.s = np.array(s)
            return self.s, self.k
        if not isinstance(s, list):
            self.s = s.tolist()
        return self.s, self._k_plain

    @staticmethod
    def _rest(s: State) -> State:
        return State(0.0, 0.0, 0.0, 0.0, s.psi, 0.0, s.x, 0.0, s.y, 0.0, 0.0, 0.0)

    def step(self, rotor_commands, dt: float) -> None:
        """Advance by ``dt`` seconds with the rotor speed commands held."""
        if self.on_ground and self.rotor_speed == (0.0, 0.0, 0.0, 0.0) and self.shove_frd == _NONE3 \
                and not any(c > 0.0 for c in rotor_commands):
            self.accel_ned = _NONE3           # at rest, motors off: the step would change nothing
            return
        u = self.u
        u[U_COMMAND:U_COMMAND + 4] = rotor_commands
        u[U_ALPHA] = self.lag_alpha(dt)
        u[U_DT] = dt
        fast = jit.compiled_step
        if fast is not None:
            s, k = self.arrays(True)
            fast(s, u, k, 1, _NO_TRIG)
        else:
            s, k = self.arrays(False)
            dynamics.physics_step(s, u.tolist(), k, 1, _NO_TRIG.tolist())
