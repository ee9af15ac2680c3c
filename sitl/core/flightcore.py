"""The flight core: the firmware's quiet loop periods and the world's physics as one function over flat
arrays, plain Python or compiled by numba.

:func:`run_chunk` runs a loop period's control tasks (the firmware ran its other tasks in Python) and
physics, then the *quiet* periods after it, before the first entry of the firmware's wake table
(:meth:`autopilot.copter.wake.WakeTable.table`: only the estimate, the control loops, the streamed
telemetry and the mode's path and heading have work), up to the harness's limit: per period the noise-free sensors
(:func:`sitl.world.sensorkernel.sense`), the firmware's fast path (:func:`autopilot.core.fast_tick`'s) and the physics
(:func:`sitl.world.dynamics.physics_step`), with the gusts of :class:`sitl.world.environment.Wind` drawn beforehand,
and the truth log's rows.  :func:`run_batch` steps many vehicles the same way, without the Python tasks.
Every function is the arithmetic of the objects it stands for, so a flight gives the same bits run this
way, period by period through the objects, or compiled (``tests/test_flightcore.py``).

This module couples the two sides (it imports the firmware's core and the world's physics and sensors): a composition
root, as the harness is.
"""

from __future__ import annotations

import math

from autopilot import atmosphere, core, fields, geo, rotation
from autopilot.core import (
    EKF_TYPE_SIM,
    G_DT,
    G_EKF_TYPE,
    G_POS_T,
    G_YAW_T,
    H_PITCH_T,
    H_ROLL_T,
    K_TIME,
    O_LIMIT_RP,
    O_LIMIT_THRUST,
    O_LIMIT_YAW,
    O_ROTOR,
    breadcrumb_trigger,
    checks_due,
    core_tasks,
    estimate,
    estimate_trig,
    land_trigger,
    log_full,
    log_turn,
    mode_path,
    path_ended,
    record_sensors,
    tick_controls,
)
from autopilot.hal import R_ROLL, R_YAW
from autopilot.layout import Layout
from autopilot.mavlink import streamed, wire
from autopilot.mavlink.streamed import pack_due
from sitl.core import jit
from sitl.world import battery, dynamics, sensorkernel
from sitl.world.battery import UPDATE_PERIODS, battery_tick
from sitl.world.dynamics import (
    K_G,
    S_P,
    S_PHI,
    S_PSI,
    S_Q,
    S_R,
    S_ROTOR,
    S_THETA,
    S_VX,
    S_VY,
    S_VZ,
    S_X,
    S_Y,
    S_Z,
    T_AHEAD,
    T_CP,
    T_CR,
    T_CY,
    T_SP,
    T_SR,
    T_STOP,
    T_SY,
    U_COMMAND,
    U_WIND,
    physics_step,
)
from sitl.world.sensorkernel import sense, sense_sensors

AHEAD_ESTIMATED, AHEAD_BAD = 1.0, 2.0     # t[T_AHEAD]: the next period sensed, its estimate made / refused
#: t[T_STOP]: the run ran all its periods; stopped where the firmware must see the next one (an event it
#: watches, the mode's path at its end, readings gone bad); stopped for its telemetry to be sent (buffers full)
STOP_NONE, STOP_EVENT, STOP_ROOM = 0.0, 1.0, 2.0

MAX_CHUNK = 400          # the most loop periods one run_chunk call runs (1 s at 400 Hz)
#: a truth-log row (sitl.link.logs.TRUTH_COLUMNS names its columns): time, state, targets, rotor speeds and commands,
#: mode number, armed
TRUTH = Layout("a truth-log row")
TR_TIME = TRUTH.field("TR_TIME")
TR_POS = TRUTH.field("TR_POS", 3)                # NED [m]
TR_VEL = TRUTH.field("TR_VEL", 3)                # NED [m/s]
TR_ATT = TRUTH.field("TR_ATT", 3)                # roll, pitch, yaw [rad]
TR_RATE = TRUTH.field("TR_RATE", 3)              # p, q, r [rad/s]
TR_TARGET_POS = TRUTH.field("TR_TARGET_POS", 3)
TR_TARGET_YAW, TR_TARGET_ROLL, TR_TARGET_PITCH = TRUTH.fields_of("TR_TARGET_YAW", "TR_TARGET_ROLL",
                                                                 "TR_TARGET_PITCH")
TR_ROTOR = TRUTH.field("TR_ROTOR", 4)            # rotor speeds [rad/s]
TR_COMMAND = TRUTH.field("TR_COMMAND", 4)        # rotor-speed commands [rad/s]
TR_MODE, TR_ARMED = TRUTH.fields_of("TR_MODE", "TR_ARMED")
TRUTH_LEN = TRUTH.size
SIGNATURE = ("int64(float64[::1], float64[::1], float64[::1], float64[::1], float64[::1], float64[::1], "
             "float64[::1], float64[::1], float64[:, ::1], int64, float64[::1], int64, int64, int64, float64[::1], "
             "int64, int64, int64, int64, float64, float64, "
             # the streamed telemetry (autopilot.mavlink.gcs.GCS.core_arguments)
             "float64[::1], int64[:, ::1], int64[:, :, ::1], uint8[:, ::1], int64[:, ::1], int64[:, ::1], "
             "int64[:, ::1], int64[:, ::1], float64[:, ::1], int64[::1], float32[::1], uint8[::1], float64[::1], "
             "uint8[::1], boolean, "
             # the battery (sitl.world.battery.BATTERY) and the time between its updates
             "float64[::1], float64, "
             # the rows of the 10 Hz log records (autopilot.core.layout.LOGROW)
             "float64[:, ::1])")
SENSE_SIGNATURE = ("boolean(float64[::1], float64[::1], float64[::1], float64[::1], float64[::1], float64[::1], "
                   "float64[::1], float64[::1])")


def estimate_sensed(f, g, rd, s, t) -> bool:
    """The firmware's estimate (:func:`autopilot.core.estimate`) from the readings the sensors made of the
    state ``s``.  Flying on the simulator's state (AHRS_EKF_TYPE 10) it takes the trigonometry
    :func:`sitl.world.sensorkernel.sense` found (``t``): the readings' angles are the state's -- the same cosines and
    sines -- but where an angle was wrapped into (-pi, pi]."""
    if g[G_EKF_TYPE] != EKF_TYPE_SIM:
        return estimate(f, g, rd)
    cr, sr, cy, sy = t[T_CR], t[T_SR], t[T_CY], t[T_SY]
    roll, yaw = rd[R_ROLL], rd[R_YAW]
    if roll != s[S_PHI]:
        cr, sr = math.cos(roll), math.sin(roll)
    if yaw != s[S_PSI]:
        cy, sy = math.cos(yaw), math.sin(yaw)
    if not estimate_trig(f, rd, cr, sr, t[T_CP], t[T_SP], cy, sy):
        return False
    f[K_TIME] += g[G_DT]
    record_sensors(f, g, rd)
    return True


def sense_estimate(s, k, w, nz, f, g, rd, t) -> bool:
    """The sensors' readings of the world's state ``s`` (``w``: their configuration and state, ``nz``: this
    period's random numbers) turned into the firmware's estimate in ``f`` (False, ``f`` untouched, if the
    estimate refuses them); ``t``: room for the state's trigonometry."""
    sense(s, k[K_G], rd, t)
    sense_sensors(s, w, nz, rd, t)
    return estimate_sensed(f, g, rd, s, t)


def truth_row(rows, b, time_us, s, f, g, commands, mode_number, armed) -> None:
    """One truth-log row (:data:`TRUTH_LEN` values from ``rows[b]``): after the loop period ending at
    ``time_us``, the world's state ``s``, the firmware's targets (``g``) and lean targets (``f``), the
    rotor speeds and the ``commands`` (4 values)."""
    rows[b + TR_TIME] = time_us * 1e-6
    rows[b + TR_POS], rows[b + TR_POS + 1], rows[b + TR_POS + 2] = s[S_X], s[S_Y], s[S_Z]
    rows[b + TR_VEL], rows[b + TR_VEL + 1], rows[b + TR_VEL + 2] = s[S_VX], s[S_VY], s[S_VZ]
    rows[b + TR_ATT], rows[b + TR_ATT + 1], rows[b + TR_ATT + 2] = s[S_PHI], s[S_THETA], s[S_PSI]
    rows[b + TR_RATE], rows[b + TR_RATE + 1], rows[b + TR_RATE + 2] = s[S_P], s[S_Q], s[S_R]
    for i in range(3):
        rows[b + TR_TARGET_POS + i] = g[G_POS_T + i]
    rows[b + TR_TARGET_YAW], rows[b + TR_TARGET_ROLL], rows[b + TR_TARGET_PITCH] = g[G_YAW_T], f[H_ROLL_T], f[H_PITCH_T]
    for i in range(4):
        rows[b + TR_ROTOR + i] = s[S_ROTOR + i]
        rows[b + TR_COMMAND + i] = commands[U_COMMAND + i]
    rows[b + TR_MODE] = mode_number
    rows[b + TR_ARMED] = armed


def run_chunk(s, k, f, g, rd, u, t, winds, nz, nz0, w, n, tick0, multiple, rows, record, row0, time_us, period_us,
              mode_number, armed, tv, chan, sched, buf, ends, times, messages, fields, values, built, s32, b32, s64,
              b64, resume, bat, battery_dt, logrows):
    """``n`` loop periods from number ``tick0`` (its readings sensed and its estimate made already): the first
    from its control tasks on when the firmware ran its other tasks (a round), or -- ``resume`` -- from the
    mode's path on (its events checked by :func:`event_due` beforehand), and every period after it: the
    watched events checked (an estimate the readings refuse, the land
    detector about to count, SmartRTL about to record a breadcrumb, the end of the mode's path it flies:
    :func:`autopilot.core.land_trigger`, :func:`autopilot.core.breadcrumb_trigger`,
    :func:`autopilot.core.path_ended`), the mode's path at its turns, the streamed telemetry due
    (:func:`autopilot.mavlink.streamed.pack_due`, the arrays from ``tv`` on:
    :meth:`autopilot.mavlink.gcs.GCS.core_arguments`) where the firmware's ``gcs_send`` stands, the control
    tasks, the physics.  Returns how many periods ran: fewer when an event stopped it -- that period is left
    to the firmware, nothing of it changed (``t[T_STOP]`` = :data:`STOP_EVENT`) -- or when a period left a
    channel's buffer short of room (:data:`STOP_ROOM`: its frames must be sent, the next period is the
    core's again).

    ``s``: the world's state (:data:`sitl.world.dynamics.STATE`), ``k`` its coefficients; ``f``, ``g``: the
    firmware's state and configuration (:mod:`autopilot.core`); ``rd``: room for the readings; ``u``: the
    physics inputs (:data:`sitl.world.dynamics.INPUTS`) with the motor lag and the physics step set, no push;
    ``t``: the state's trigonometry (:data:`sitl.world.dynamics.TRIG`, as :func:`sense_estimate` left it);
    ``winds``: the air's velocity NED per period (3 values each); ``nz``: the sensors' random numbers, row
    ``nz0`` on for the periods after the first; ``w``: the sensors' configuration and state; ``multiple``:
    physics steps per period.  A run that stops at an event leaves that period sensed and its estimate made
    (``t[T_AHEAD]`` = :data:`AHEAD_ESTIMATED`; :data:`AHEAD_BAD` if the estimate refused the readings; 0 at
    the mode's path's end, checked before the period is sensed): the firmware's tasks are what it has left.
    With ``record``, a truth-log row per period (:func:`truth_row`) into ``rows`` from row ``row0``:
    ``time_us`` is when the first period starts, ``mode_number`` and ``armed`` the firmware's.  ``bat``: the
    world's battery (:data:`sitl.world.battery.BATTERY`), updated at its period numbers (every
    :data:`sitl.world.battery.UPDATE_PERIODS`, ``battery_dt`` s apart) before the period is sensed.
    ``logrows``: the firmware's rows of its 10 Hz log records (:func:`autopilot.core.logrows.log_turn`)."""
    t[T_AHEAD] = 0.0
    t[T_STOP] = STOP_NONE
    for j in range(n):
        now = time_us + j * period_us
        tick = tick0 + j
        if j == 0 and not resume:
            room = True                           # (the firmware's round packed this period's telemetry)
            core_tasks(f, g, tick)
        else:
            if j > 0:
                if path_ended(f, g):
                    t[T_STOP] = STOP_EVENT
                    return j
                if tick % UPDATE_PERIODS == 0:
                    battery_tick(bat, s, k, u, w, battery_dt)
                sense(s, k[K_G], rd, t)
                sense_sensors(s, w, nz[nz0 + j - 1], rd, t)
                if not estimate_sensed(f, g, rd, s, t):
                    t[T_AHEAD] = AHEAD_BAD
                    t[T_STOP] = STOP_EVENT
                    return j
                if land_trigger(f, g, tick) or breadcrumb_trigger(f, g, tick) or log_full(f, g, tick) \
                        or checks_due(f, g, tick):
                    t[T_AHEAD] = AHEAD_ESTIMATED
                    t[T_STOP] = STOP_EVENT
                    return j
            mode_path(f, g, tick)
            log_turn(f, g, logrows, tick, now)
            room = pack_due(now, f, g, tv, chan, sched, buf, ends, times, messages, fields, values, built, s32, b32,
                            s64, b64)
            core_tasks(f, g, tick)
        for i in range(4):
            u[U_COMMAND + i] = f[O_ROTOR + i]
        for i in range(3):
            u[U_WIND + i] = winds[3 * j + i]
        physics_step(s, u, k, multiple, t)
        if record:
            truth_row(rows, (row0 + j) * TRUTH_LEN, now + period_us, s, f, g, u, mode_number, armed)
        if not room:
            t[T_STOP] = STOP_ROOM
            return j + 1
    return n


def event_due(f, g, tick) -> bool:
    """Loop period number ``tick`` (sensed, its estimate made) holds an event the firmware must see before the
    flight core runs it: the end of the mode's path it flies, the land detector about to count, SmartRTL about
    to record a breadcrumb, a turn of the vehicle task with news (:func:`autopilot.core.checks.checks_due`:
    else the core has run that turn, so this is asked once per period, before the period is the core's)."""
    return path_ended(f, g) or land_trigger(f, g, tick) or breadcrumb_trigger(f, g, tick) or log_full(f, g, tick) \
        or checks_due(f, g, tick)


def truth_row_of(rows, b: int, harness) -> None:
    """:func:`truth_row` of the harness after a loop period the objects ran."""
    fw = harness.firmware
    v = harness.vehicle
    commands = [0.0] * dynamics.U_LEN
    commands[U_COMMAND:U_COMMAND + 4] = harness.commands.rotor_speed
    truth_row(rows, b, harness.time_us, v.arrays(False)[0], fw.fast.f, fw.fast.g, commands, float(fw.mode.number),
              1.0 if fw.armed else 0.0)


BATCH_SIGNATURE = ("void(float64[:, ::1], float64[:, ::1], float64[:, ::1], float64[:, ::1], float64[:, ::1], "
                   "float64[:, ::1], float64[:, ::1], float64[:, ::1], float64[:, ::1], float64[:, :, ::1], "
                   "float64[:, ::1], float64[::1], float64[::1], int64, int64, int64)")


def run_batch(S, K, F, G, RD, U, T, W, WS, NZ, AIR, ok, sat, n, tick0, multiple):
    """``n`` loop periods from period number ``tick0`` of every vehicle ``i`` with ``ok[i]`` != 0: per
    period the readings of the simulator's state, the firmware's estimate and control loops
    (:func:`autopilot.core.fast_tick`'s) and the physics, each vehicle in its rows of the (vehicles, ...)
    arrays -- ``S`` the world's state, ``K`` its coefficients, ``F``/``G`` the firmware's state and
    configuration, ``RD`` room for the readings, ``U`` the physics inputs (lag and step set), ``T`` room for
    the trigonometry, ``W`` the steady wind NED.  ``WS``: each vehicle's sensors (:mod:`sitl.world.sensorkernel`'s
    configuration and state) and ``NZ`` their random numbers per period, or no columns: the state read as
    it is (AHRS_EKF_TYPE 10 flies on it).  ``AIR``: the air's velocity NED per period (3 values each, the
    gusts), or no columns: ``W``.  ``sat[i]`` counts the periods the mixer reported a limit in (roll/pitch,
    yaw or thrust).  A vehicle whose readings stop being finite stops there, ``ok[i]`` = 0."""
    sensed = WS.shape[1] > 0
    gusty = AIR.shape[1] > 0
    for i in range(S.shape[0]):
        if ok[i] == 0.0:
            continue
        s, k, f, g, rd, u, t = S[i], K[i], F[i], G[i], RD[i], U[i], T[i]
        for q in range(3):
            u[U_WIND + q] = W[i, q]
        for j in range(n):
            sense(s, k[K_G], rd, t)
            if sensed:
                sense_sensors(s, WS[i], NZ[i, j], rd, t)
            if gusty:
                for q in range(3):
                    u[U_WIND + q] = AIR[i, 3 * j + q]
            if not estimate_sensed(f, g, rd, s, t):
                ok[i] = 0.0
                break
            tick_controls(f, g, tick0 + j)
            if f[O_LIMIT_RP] != 0.0 or f[O_LIMIT_YAW] != 0.0 or f[O_LIMIT_THRUST] != 0.0:
                sat[i] += 1.0
            for q in range(4):
                u[U_COMMAND + q] = f[O_ROTOR + q]
            physics_step(s, u, k, multiple, t)


compiled: dict = {}          # name -> compiled function, once ready: run_chunk, sense_estimate and the firmware's
                             # core functions (for autopilot.core.FastLoop.use_compiled)
_HELPERS = (core.wrap_pi, *dynamics.COMPILED, *battery.COMPILED, sensorkernel.sense, *fields.COMPILED, geo.lon_scale, geo.ned_to_lla,
            rotation.euler_to_quat, rotation.thrust_error_angle, *wire.COMPILED,
            atmosphere.isa_pressure, atmosphere.isa_temperature, atmosphere.baro_altitude, sensorkernel.to_body, sensorkernel.ubx_integer,
            sensorkernel.sense_sensors,
            *core.COMPILED, *streamed.COMPILED, truth_row, estimate_sensed)   # (the telemetry reads the core's checks)
EVENT_SIGNATURE = "boolean(float64[::1], float64[::1], int64)"
_ENTRIES = ((sense_estimate, SENSE_SIGNATURE), (run_chunk, SIGNATURE), (run_batch, BATCH_SIGNATURE),
            (event_due, EVENT_SIGNATURE))
#: autopilot.core.FAST_FUNCTIONS (the firmware's tasks call them one by one) and their signatures
FAST_SIGNATURES = {"estimate": "boolean(float64[::1], float64[::1], float64[::1])",
                   **{name: "void(float64[::1], float64[::1], float64)"
                      for name in ("position_xy", "altitude", "attitude", "rate")},
                   **{name: "boolean(float64[::1], float64[::1], float64)" for name in ("crash_check", "auto_disarm")},
                   "battery_monitor": "int64(float64[::1], float64[::1], float64)",
                   "log_pack": "int64(float64[:, ::1], int64, float64[::1], int64[:, ::1], int64[:, ::1], float64[::1], "
                               "uint8[::1], int64[::1], float32[::1], uint8[::1], float64[::1], uint8[::1])"}
assert set(FAST_SIGNATURES) == set(core.FAST_FUNCTIONS)
#: the streamed telemetry's packer, which the firmware calls itself for a period it runs through its objects
PACK_SIGNATURE = ("boolean(int64, float64[::1], float64[::1], float64[::1], int64[:, ::1], int64[:, :, ::1], "
                  "uint8[:, ::1], int64[:, ::1], int64[:, ::1], int64[:, ::1], int64[:, ::1], float64[:, ::1], "
                  "int64[::1], float32[::1], uint8[::1], float64[::1], uint8[::1])")


class _Job(jit.CompileJob):
    """The helpers once, then both entries over them; published together when all are compiled."""

    def __init__(self) -> None:
        super().__init__(run_chunk, _HELPERS, SIGNATURE, None)

    def functions(self) -> tuple:
        return (*self.helpers, *(fn for fn, _ in _ENTRIES))

    def cached(self) -> tuple:
        return (*(fn for fn, _ in _ENTRIES), *(getattr(core, name) for name in FAST_SIGNATURES), pack_due)

    def compile(self, numba, cache: bool, digest: str) -> None:
        done: dict = {}
        for fn in self.helpers:
            done[fn.__name__] = numba.njit(cache=cache, error_model="numpy")(jit.plain_copy(fn, done, digest))
        for name, signature in FAST_SIGNATURES.items():     # the firmware's tasks call these: ready (and cached)
            done[name].compile(signature)                     # now, not at their first call on the loop thread
        done["pack_due"].compile(PACK_SIGNATURE)
        for fn, signature in _ENTRIES:       # (without the GIL: a swarm runs two vehicles' cores at once)
            done[fn.__name__] = numba.njit(signature, cache=cache, error_model="numpy", nogil=True)(
                jit.plain_copy(fn, done, digest))
        global compiled
        compiled = done


jit.JOBS.append(_Job())
