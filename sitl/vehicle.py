"""The simulated vehicle: rigid body + rotors + ground, advanced in fixed steps."""

from __future__ import annotations

import numpy as np

from autopilot.rotation import dcm_ned_frd
from sitl import kernel
from sitl.airframe import Airframe
from sitl.dynamics import State, integrand, rk4_step
from sitl.rotors import RotorSet

_STOPPED = (0.0, 0.0, 0.0, 0.0)
_NO_TRIG = np.zeros(kernel.T_LEN)    # the physics step's trigonometry, never valid here: it computes its own
_NONE3 = (0.0, 0.0, 0.0)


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
        self.shove_frd = (0.0, 0.0, 0.0)    # a push [m/s^2], body frame (SIM_SHOVE_*: a hand throwing it)
        self.motor_factor = (1.0, 1.0, 1.0, 1.0)   # each motor's thrust factor (SIM_ENGINE_FAIL / _MUL)
        self.supply = 1.0                   # the battery's voltage over its full voltage (the rotors' top speed)
        self.crashed = False                # hit the ground hard: on its side for good (rigid-body fidelity)
        # the rigid-body model steps through sitl.kernel (compiled when numba is there); the paper's keeps
        # the object path below
        self._flat_k = kernel.coefficients(airframe).tolist() if airframe.fidelity == "rigid_body" else None
        self._flat_k_np: np.ndarray | None = None
        self._arr: np.ndarray | None = None    # the compiled step's state array, while nothing else has changed it
        self._u: np.ndarray = np.zeros(kernel.U_LEN)
        self._speed_seen: tuple[float, ...] | None = None
        if self._flat_k is not None:
            kernel.start_compiling()

    # the state, the ground flag and the acceleration: setting one from outside the step (a test set-up,
    # start_hover) makes the compiled step take it afresh
    @property
    def state(self) -> State:
        return self._state

    @state.setter
    def state(self, value) -> None:
        self._state = value
        self._arr = None

    @property
    def on_ground(self) -> bool:
        return self._on_ground

    @on_ground.setter
    def on_ground(self, value: bool) -> None:
        self._on_ground = value
        self._arr = None

    @property
    def accel_ned(self) -> tuple[float, float, float]:
        return self._accel_ned

    @accel_ned.setter
    def accel_ned(self, value) -> None:
        self._accel_ned = tuple(value)
        self._arr = None

    def _flat_step(self, rotor_commands, dt: float) -> None:
        """One step of :func:`sitl.kernel.physics_step`, the same arithmetic as the object path."""
        if self.on_ground and self.rotors.speed == _STOPPED and self.shove_frd == _NONE3 \
                and not any(c > 0.0 for c in rotor_commands):
            self._accel_ned = _NONE3          # at rest, motors off: the step would change nothing (nor the array)
            return
        alpha = self.rotors.lag_alpha(dt)
        fast = kernel.compiled_step
        if fast is not None:
            arr = self.flat_state(True)
            u = self._u
            u[0:4] = rotor_commands
            u[4:7] = self.wind_ned
            u[7:10] = self.shove_frd
            u[10] = alpha
            u[11] = dt
            u[12:16] = self.motor_factor
            u[16] = self.supply
            fast(arr, u, self.flat_coefficients(True), 1, _NO_TRIG)
        else:
            arr = self.flat_state(False)
            kernel.physics_step(arr, [*rotor_commands, *self.wind_ned, *self.shove_frd, alpha, dt,
                                      *self.motor_factor, self.supply], self._flat_k, 1, _NO_TRIG)
        self.adopt_flat_state(arr)     # written past the setters: the array, when there is one, holds them

    def flat_state(self, compiled: bool):
        """The kernel's state array of the vehicle (:data:`sitl.kernel.STATE_LEN`): a numpy array for
        compiled code (the one the compiled step keeps, while nothing else changed the state), else a list.
        Write it back with :meth:`adopt_flat_state`."""
        if not compiled:
            return [*self._state, *self.rotors.speed, 1.0 if self._on_ground else 0.0, *self._accel_ned,
                    1.0 if self.crashed else 0.0]
        arr = self._arr
        if arr is None or self.rotors.speed is not self._speed_seen:
            arr = self._arr = np.array([*self._state, *self.rotors.speed, 1.0 if self._on_ground else 0.0,
                                        *self._accel_ned, 1.0 if self.crashed else 0.0])
            self._u = np.zeros(kernel.U_LEN)
        return arr

    def flat_coefficients(self, compiled: bool):
        """The kernel's coefficients of the airframe (None: the paper's fidelity, not in the kernel)."""
        if self._flat_k is None or not compiled:
            return self._flat_k
        if self._flat_k_np is None:
            self._flat_k_np = np.array(self._flat_k)
        return self._flat_k_np

    def adopt_flat_state(self, s) -> None:
        """Take the state the kernel advanced (from :meth:`flat_state`)."""
        values = s.tolist() if isinstance(s, np.ndarray) else s
        self._state = State._make(values[:12])
        self.rotors.speed = self._speed_seen = tuple(values[12:16])
        self._on_ground = values[16] != 0.0
        self._accel_ned = (values[17], values[18], values[19])
        self.crashed = values[20] != 0.0
        if not isinstance(s, np.ndarray):
            self._arr = None

    @staticmethod
    def _rest(s: State) -> State:
        return State(0.0, 0.0, 0.0, 0.0, s.psi, 0.0, s.x, 0.0, s.y, 0.0, 0.0, 0.0)

    def step(self, rotor_commands, dt: float) -> None:
        """Advance by ``dt`` seconds with the rotor speed commands held."""
        if self._flat_k is not None:
            self._flat_step(rotor_commands, dt)
            return
        af = self.airframe
        self.rotors.advance(rotor_commands, dt)
        wrench = self.rotors.wrench()
        s = self.state
        shove = self.shove_frd != (0.0, 0.0, 0.0)
        if self.on_ground:
            # resting level (or crashed, on its side): lift off only if thrust exceeds weight (or a push lifts it)
            if self.crashed or (wrench[0] <= af.mass * af.gravity and not (shove and self.shove_frd[2] < 0.0)):
                self.accel_ned = (0.0, 0.0, 0.0)
                return
            self.on_ground = False
        new = rk4_step(self._f, s, wrench + self.wind_ned, self._k, dt)
        if shove:
            # ArduPilot SITL's add_shove_forces: a body-frame acceleration besides the rotors', integrated here as
            # the velocity change it makes over the step (the IMU feels it through the step's acceleration)
            (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = self.rotation_ned_frd()
            fx, fy, fz = self.shove_frd
            pushed = list(new)
            pushed[7] += (r00 * fx + r01 * fy + r02 * fz) * dt
            pushed[9] += (r10 * fx + r11 * fy + r12 * fz) * dt
            pushed[11] += (r20 * fx + r21 * fy + r22 * fz) * dt
            new = tuple(pushed)
        if new[10] >= 0.0 and new[11] >= 0.0:
            # touchdown (or still pressed on the ground): stop on the ground plane -- on its side if it hit hard or
            # tilted (sitl.kernel's crash)
            crash = kernel.is_crash(new[11], new[0], new[2])
            rest = self._rest(State._make(new))
            if crash:
                self.crashed = True
                rest = rest._replace(phi=new[0], theta=new[2])
            new = rest
            self.on_ground = True
        inv = 1.0 / dt
        self.accel_ned = ((new[7] - s[7]) * inv, (new[9] - s[9]) * inv, (new[11] - s[11]) * inv)
        self.state = State._make(new)

    def rotation_ned_frd(self):
        """R_ned_frd as three row tuples (v_ned = R_ned_frd @ v_frd), ZYX Euler angles."""
        s = self.state
        return dcm_ned_frd(s.phi, s.theta, s.psi)
