"""N vehicles in lockstep on the flight core: the firmware's whole cascade (position, altitude, attitude
and rate loops, hover learning, the mixer) and the world's physics per vehicle, for sweeps, Monte Carlo
and learning.

Each vehicle is what :class:`sitl.app.harness.Harness` flies in GUIDED with a raw position target
(``Firmware.set_position_target``), without the rest of the firmware (modes, failsafes, MAVLink): the
same functions (:func:`sitl.core.flightcore.run_batch` calls, per vehicle, the single vehicle's
:func:`autopilot.core.fast_tick` and :func:`sitl.world.dynamics.physics_step`), so a batch of one flies that
harness's flight bit for bit (``tests/test_batch.py``), and each vehicle of a batch the flight it would
fly alone.  Compiled by numba when available (as the flight core); plain Python otherwise (slow: for
checking).

>>> from sitl.core.batch import Batch
>>> b = Batch(1000, positions=[(0.0, 0.0, -10.0)] * 1000)
>>> b.set_targets([(5.0, 0.0, -10.0)] * 1000)
>>> b.run(3.0)            # simulated seconds, every vehicle
>>> b.positions_ned       # (1000, 3) array

Vehicles differ by airframe (mass, inertia, geometry: ``airframes``), parameters (gains: ``params``), start
position and heading, and a steady wind each; a vehicle whose state stops being finite is frozen and
flagged in :attr:`failed`.  By default they fly on the simulator's state (AHRS_EKF_TYPE 10: no sensor
noise, the fastest); with ``sensors=True`` each has the harness's sensors (the IMU, barometer, compass and
GPS of its SIM_* parameters, ArduPilot SITL's noise by default) and flies on the firmware's navigation filter,
as the harness and the emulator do; ``turbulence`` adds each vehicle's gusts (SIM_WIND_TURB's model,
:class:`sitl.world.environment.Wind`).  The random numbers of vehicle ``i`` come from ``seeds[i]`` alone, so a
vehicle flies the same flight in any batch.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from autopilot import core
from autopilot.hal import READINGS_LEN
from autopilot.navigation import StraightLinePath
from sitl.app.harness import Harness
from sitl.core import flightcore, jit
from sitl.world import dynamics
from sitl.world import sensorkernel as sk
from sitl.world.airframe import Airframe, load_airframe
from sitl.world.dynamics import S_PHI, S_PSI, S_THETA, S_VX, S_VY, S_VZ, S_X, S_Y, S_Z, State
from sitl.world.environment import GUST_SCALE, gust_coefficients
from sitl.world.vehicle import Vehicle


class Batch:
    """``n`` vehicles hovering at ``positions`` (NED [m], default 10 m up over home) with headings ``yaws``
    [rad], each holding its position until :meth:`set_targets`.

    ``airframes``: one :class:`~sitl.world.airframe.Airframe` for all or one per vehicle (default: the default
    airframe); the firmware is configured for ``firmware_airframe`` when given (a nominal airframe flying
    perturbed vehicles), else for each vehicle's own.  ``params``: parameter values (a dict) for all, or one
    dict per vehicle.  ``winds_ned``: the steady air velocity NED [m/s] per vehicle.
    """

    def __init__(self, n: int, *, airframes: Airframe | Sequence[Airframe] | None = None,
                 params: dict | Sequence[dict] | None = None, positions=None, yaws=None, winds_ned=None,
                 firmware_airframe: Airframe | Sequence[Airframe] | None = None, physics_multiple: int = 1,
                 compiled: bool = True,
                 sensors: bool = False, turbulence=None, seeds=None):
        if not isinstance(n, int) or n < 1:
            raise ValueError(f"a batch needs a whole number >= 1 of vehicles, got {n!r}")
        airframe_list = _per_vehicle(airframes if airframes is not None else load_airframe(), n, "airframes")
        params_list = _per_vehicle(params if params is not None else {}, n, "params")
        positions = np.broadcast_to(np.asarray((0.0, 0.0, -10.0) if positions is None else positions, float),
                                    (n, 3))
        yaws = np.broadcast_to(np.asarray(0.0 if yaws is None else yaws, float), (n,))
        winds = np.broadcast_to(np.asarray((0.0, 0.0, 0.0) if winds_ned is None else winds_ned, float), (n, 3))
        turbulence = np.broadcast_to(np.asarray(0.0 if turbulence is None else turbulence, float), (n,))
        if not (np.isfinite(positions).all() and np.isfinite(yaws).all() and np.isfinite(winds).all()):
            raise ValueError("positions, yaws and winds must be finite")
        if not (np.isfinite(turbulence).all() and (turbulence >= 0.0).all()):
            raise ValueError("turbulence must be finite and >= 0")
        seeds = list(range(n)) if seeds is None else list(seeds)
        if len(seeds) != n:
            raise ValueError(f"seeds: {len(seeds)} given for {n} vehicles")
        if (positions[:, 2] >= 0.0).any():
            raise ValueError("a batch starts in the air: every position needs z < 0 (NED, up is negative)")
        self.n = n
        self.physics_multiple = physics_multiple
        firmware_list = [None] * n if firmware_airframe is None else _per_vehicle(firmware_airframe, n,
                                                                                  "firmware_airframe")
        templates = _Templates(physics_multiple, sensors)
        rows = [templates.rows(airframe_list[i], params_list[i], firmware_list[i]) for i in range(n)]
        self.sensors = sensors
        self.period_us = templates.period_us
        self.physics_dt = templates.physics_dt
        self.S = np.array([r["s"] for r in rows])
        self.K = np.array([r["k"] for r in rows])
        self.F = np.array([r["f"] for r in rows])
        self.G = np.array([r["g"] for r in rows])
        self.U = np.array([r["u"] for r in rows])
        self.nav = [r["nav"] for r in rows]        # each vehicle's GUIDED path limits (NavSpeeds, PSC_JERK_XY)
        self.W = np.array(winds, order="C")
        self.turbulence = np.array(turbulence)
        self.gust = np.zeros((n, 3))
        self._noise = _NO_NOISE
        self._air = _NO_AIR
        self._cursor = CHUNK               # (the next period's column of the random numbers: none drawn yet)
        self._rngs = [np.random.default_rng(seed) for seed in seeds]
        if sensors:
            for rng in self._rngs:
                rng.random((1, sk.NOISE_LEN))         # (the row the start's reading took: Harness.start_hover)
        self.WS = np.array([r["w"] for r in rows]) if sensors else np.zeros((n, 0))
        if sensors:
            self.WS[:, sk.W_WIND:sk.W_WIND + 3] = self.W       # (the barometer's airflow error, Sensors.set_wind)
        self.RD = np.zeros((n, READINGS_LEN))
        self.T = np.zeros((n, dynamics.T_LEN))
        self.failed = np.zeros(n, dtype=bool)
        self.saturated = np.zeros(n)      # loop periods flown with a mixer limit (roll/pitch, yaw or thrust)
        self.tick = 0                     # loop periods flown (the scheduler's count: the tasks' turns)
        # each vehicle where it starts: the state, the estimate, the hold target
        for i in range(n):
            self._place(i, positions[i], float(yaws[i]))
        self._compiled = compiled

    def _place(self, i: int, pos, yaw: float) -> None:
        s, f, g = self.S[i], self.F[i], self.G[i]
        s[S_X], s[S_Y], s[S_Z] = pos
        s[S_PSI] = yaw
        readings = np.zeros(READINGS_LEN)
        sk.sense(s, self.K[i][dynamics.K_G], readings, np.zeros(dynamics.T_LEN))
        if g[core.G_EKF_TYPE] == core.EKF_TYPE_SIM:
            core.estimate(f, g, readings)  # type: ignore[arg-type]   # (a numpy array, as the compiled core takes)
        else:       # the filter converged where the vehicle starts, as Firmware.start_in_flight leaves it (these
            core.nav_converged(f, g, readings)  # type: ignore[arg-type]   # readings have no IMU: no step on them)
        g[core.G_POS_T:core.G_POS_T + 3] = pos
        g[core.G_YAW_T] = core.wrap_pi(f[core.E_YAW])      # Targets.hold of the estimate's heading

    # --- targets ---------------------------------------------------------------------------------------
    def set_targets(self, pos_ned, yaw=None, vel_ff_ned=None) -> None:
        """Raw position targets NED [m] (one per vehicle, or one for all), headings [rad] and velocity
        feed-forward [m/s], as ``Firmware.set_position_target``: the position loop tracks them directly."""
        pos = np.broadcast_to(np.asarray(pos_ned, float), (self.n, 3))
        if not np.isfinite(pos).all():
            raise ValueError("position targets must be finite")
        g = self.G
        g[:, core.G_POS_T:core.G_POS_T + 3] = pos
        if yaw is not None:
            yaws = np.broadcast_to(np.asarray(yaw, float), (self.n,))
            if not np.isfinite(yaws).all():
                raise ValueError("headings must be finite")
            g[:, core.G_YAW_T] = [core.wrap_pi(y) for y in yaws.tolist()]     # as Targets.hold
        if vel_ff_ned is not None:
            vel = np.broadcast_to(np.asarray(vel_ff_ned, float), (self.n, 3))
            if not np.isfinite(vel).all():
                raise ValueError("velocity feed-forward must be finite")
            g[:, core.G_VEL_FF:core.G_VEL_FF + 3] = vel

    def estimated_positions_ned(self) -> np.ndarray:
        """(n, 3): where each vehicle's navigation filter says it is, NED [m] (what LOCAL_POSITION_NED says)."""
        return self.F[:, [core.E_X, core.E_Y, core.E_Z]].copy()

    def estimated_yaws(self) -> np.ndarray:
        """(n,): each vehicle's heading as its filter says it [rad] (what ATTITUDE says)."""
        return self.F[:, core.E_YAW].copy()

    def fly_on_simulator_state(self, rows) -> None:
        """The vehicles ``rows`` (indices or a mask) fly on the simulator's state from now on (AHRS_EKF_TYPE 10),
        the others on their sensors and filter."""
        self.G[rows, core.G_EKF_TYPE] = core.EKF_TYPE_SIM

    def fly_to(self, rows, pos_ned) -> None:
        """GUIDED position targets NED [m] for the vehicles ``rows`` (indices), flown as Guided.set_position
        flies them: a shaped straight line from where each one's estimate is, at its WPNAV_* limits and
        PSC_JERK_XY, advanced by the flight core at the mode's rate (what a SET_POSITION_TARGET_LOCAL_NED
        does; :meth:`set_targets` hands the controller the target itself)."""
        rows = np.asarray(rows, dtype=int)
        pos = np.broadcast_to(np.asarray(pos_ned, float), (len(rows), 3))
        if not np.isfinite(pos).all():
            raise ValueError("position targets must be finite")
        for i, target in zip(rows.tolist(), pos.tolist()):
            f = self.F[i]
            start = (float(f[core.E_X]), float(f[core.E_Y]), float(f[core.E_Z]))
            xy, up, dn, accel_xy, accel_z, jerk = self.nav[i]
            path = StraightLinePath(start, (target[0], target[1], target[2]), xy, up, dn, accel_xy, accel_z,
                                    jerk_xy=jerk)
            f[core.PATH0:core.PATH0 + core.PATH_LEN] = path.q
            self.G[i, core.G_PATH] = core.PATH_LINE

    # --- time --------------------------------------------------------------------------------------------
    @property
    def time_s(self) -> float:
        return self.tick * self.period_us * 1e-6

    def step(self, periods: int = 1) -> None:
        """Advance every vehicle ``periods`` loop periods (2.5 ms each)."""
        if periods <= 0:
            return
        fn = flightcore.compiled.get("run_batch") if self._compiled else None
        if self._compiled and fn is None:
            jit.start_compiling(wait=True)
            fn = flightcore.compiled.get("run_batch")
        run = fn if fn is not None else flightcore.run_batch
        ok = np.ones(self.n, dtype=np.float64)
        ok[self.failed] = 0.0
        gusty = bool(self.turbulence.any())
        while periods > 0:
            if self._cursor >= CHUNK:
                self._refill(gusty)
            c = self._cursor
            m = min(periods, CHUNK - c)
            noise = np.ascontiguousarray(self._noise[:, c:c + m]) if self.sensors else _NO_NOISE
            air = np.ascontiguousarray(self._air[:, 3 * c:3 * (c + m)]) if gusty else _NO_AIR
            run(self.S, self.K, self.F, self.G, self.RD, self.U, self.T, self.W, self.WS, noise, air, ok,
                self.saturated, m, self.tick, self.physics_multiple)
            self.tick += m
            self._cursor += m
            periods -= m
        self.failed |= ok == 0.0

    def _refill(self, gusty: bool) -> None:
        """The random numbers of the next :data:`CHUNK` periods, each vehicle's from its own generator (the
        sensors' first, then the gusts'), drawn the same however the periods are stepped."""
        if self.sensors:
            self._noise = np.stack([rng.random((CHUNK, sk.NOISE_LEN)) for rng in self._rngs])
        if gusty:
            self._air = self._gusts(CHUNK)
        self._cursor = 0

    def _gusts(self, m: int) -> np.ndarray:
        """The next ``m`` periods' air velocities NED (vehicles, 3 m): the steady wind and each vehicle's
        first-order Gauss-Markov gusts (:meth:`sitl.world.environment.Wind.step`'s, from its own random numbers)."""
        decay, kick_1 = gust_coefficients(self.period_us * 1e-6, 1.0)
        kick = (self.turbulence * kick_1)[:, None] * _GUST_SCALE
        noise = np.stack([rng.standard_normal((m, 3)) for rng in self._rngs])
        air = np.empty((self.n, m, 3))
        gust = self.gust
        for j in range(m):
            gust = decay * gust + kick * noise[:, j]
            air[:, j] = self.W + gust
        self.gust = gust
        return air.reshape(self.n, 3 * m)

    def run(self, seconds: float) -> None:
        """Advance ``seconds`` of simulated time."""
        self.step(int(round(seconds * 1e6 / self.period_us)))

    # --- state -------------------------------------------------------------------------------------------
    @property
    def states(self) -> np.ndarray:
        """(n, 12) true states in :class:`sitl.world.dynamics.State` order (a copy)."""
        return self.S[:, :12].copy()

    def state(self, i: int) -> State:
        return State._make(self.S[i, :12].tolist())

    @property
    def positions_ned(self) -> np.ndarray:
        return self.S[:, [S_X, S_Y, S_Z]].copy()

    @property
    def velocities_ned(self) -> np.ndarray:
        return self.S[:, [S_VX, S_VY, S_VZ]].copy()

    @property
    def attitudes(self) -> np.ndarray:
        """(n, 3) roll, pitch, yaw [rad]."""
        return self.S[:, [S_PHI, S_THETA, S_PSI]].copy()

    @property
    def rotor_speeds(self) -> np.ndarray:
        return self.S[:, dynamics.S_ROTOR:dynamics.S_ROTOR + 4].copy()


def _per_vehicle(value, n: int, what: str) -> list:
    if isinstance(value, (Airframe, dict)):
        return [value] * n
    values = list(value)
    if len(values) != n:
        raise ValueError(f"{what}: {len(values)} given for {n} vehicles")
    return values


CHUNK = 256                      # the random numbers are drawn for this many periods at a time (and a flight-core call
                                 # runs at most these)
_NO_NOISE = np.zeros((1, 1, sk.NOISE_LEN))
_NO_AIR = np.zeros((1, 0))
_GUST_SCALE = np.array(GUST_SCALE)


class _Templates:
    """Each vehicle's rows as the harness starts it hovering, armed, holding its position: one harness per
    airframe, configured in turn with each vehicle's parameters (restored after), the rows copied; with
    ``sensors``, the sensors' row too and the firmware flying on its navigation filter."""

    def __init__(self, physics_multiple: int, sensors: bool) -> None:
        self.physics_multiple = physics_multiple
        self.sensors = sensors
        self._harnesses: dict = {}
        self._rows: dict = {}
        self.period_us = 0
        self.physics_dt = 0.0

    def rows(self, airframe: Airframe, params: dict, firmware_airframe: Airframe | None) -> dict:
        which = (id(airframe), id(firmware_airframe))
        key = (which, tuple(sorted(params.items())))
        found = self._rows.get(key)
        if found is not None:
            return found
        if firmware_airframe is not None and airframe != firmware_airframe:
            # the firmware's rows are those of its own airframe's hover; the world's, this airframe's (one
            # harness per firmware airframe, however many perturbed airframes fly under it)
            found = dict(self.rows(firmware_airframe, params, firmware_airframe))
            v = Vehicle(airframe, State(z=-10.0), rotor_speed=(airframe.hover_rotor_speed,) * 4)
            u = list(found["u"])
            u[dynamics.U_ALPHA] = v.lag_alpha(self.physics_dt)
            w = found["w"].copy()
            w[sk.W_OMEGA_MAX] = airframe.rotor_speed_max
            state, coefficients = v.arrays(False)
            found.update(s=list(state), k=list(coefficients), u=u, w=w)
            self._rows[key] = found
            return found
        h = self._harnesses.get(which)
        if h is None:
            h = self._harnesses[which] = Harness(airframe, physics_multiple=self.physics_multiple,
                                                 firmware_airframe=firmware_airframe)
            h.start_hover((0.0, 0.0, -10.0))
            self.period_us, self.physics_dt = h.period_us, h.physics_dt
        fw = h.firmware
        before = {name: fw.params[name] for name in params}       # (unknown names: ParameterError here)
        fw.params.update(params)
        try:
            fw.apply_param_changes()
            fw.targets.hold((0.0, 0.0, -10.0), 0.0)
            fw.cascade.prepare(True)
            v = h.vehicle
            u = [0.0] * dynamics.U_LEN
            u[dynamics.U_ALPHA] = v.lag_alpha(h.physics_dt)
            u[dynamics.U_DT] = h.physics_dt
            u[dynamics.U_MOTOR:dynamics.U_MOTOR + 4] = [1.0] * 4     # every motor whole
            u[dynamics.U_SUPPLY] = 1.0                            # (no battery model in a batch)
            g = list(fw.fast.g)
            g[core.G_PATH] = core.PATH_NONE          # raw targets only: no mode's path, nothing watched
            g[core.G_LAND_WATCH] = g[core.G_SRTL_WATCH] = 0.0
            if not self.sensors:
                g[core.G_EKF_TYPE] = core.EKF_TYPE_SIM   # (the simulator's state, no sensors: the fastest)
            h.sensors.configure(fw.params, h.airframe.rotor_speed_max)
            state, coefficients = v.arrays(False)
            found = {"s": list(state), "k": list(coefficients),
                     "f": fw.fast.values(0, core.F_LEN), "g": g, "u": u, "w": h.sensors.w.copy(),
                     "nav": (*fw.nav_speeds(), abs(fw.params["PSC_JERK_XY"]))}
        finally:
            fw.params.update(before)
            fw.apply_param_changes()
        self._rows[key] = found
        return found


__all__ = ["Batch"]
