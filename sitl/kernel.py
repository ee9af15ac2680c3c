"""The physics step over flat arrays -- rotor lag, rotor wrench, ground contact, a push, rigid-body RK4 --
as one function that runs as plain Python and, when numba is installed, compiled (issue 11's flight core,
its world half).

It is the arithmetic of :class:`sitl.rotors.RotorSet`, :func:`sitl.dynamics.rigid_body_derivatives`,
:func:`sitl.dynamics.rk4_step` and :meth:`sitl.vehicle.Vehicle.step`, operation for operation in the same
order, so both paths give the same numbers (a test flies them side by side).  Only the ``rigid_body``
fidelity is here; the ``paper`` one keeps the object path.

``XQUAD_JIT=0`` in the environment keeps it plain Python.  numba compiles it on a background thread
(:func:`start_compiling`; a few seconds the first time after an install, cached on disk after that) while
the plain step runs: as both give the same numbers, when the switch happens changes nothing.

Layouts (float64 arrays):

* state ``s``: the 12-vector of (18) (``sitl.dynamics.State`` order), then the four rotor speeds [rad/s],
  the on-ground flag (1.0 / 0.0), the last step's mean acceleration NED [m/s^2] and the crashed flag: a
  touchdown faster than :data:`CRASH_SPEED` or tilted past 60 degrees leaves the vehicle broken where it
  lies, as it hit, on the ground for good: :data:`STATE_LEN`.
* coefficients ``k``: :func:`coefficients` of an airframe, :data:`K_LEN` values.
* inputs ``u``: rotor commands [rad/s] (4), wind NED [m/s] (3), push FRD [m/s^2] (3), motor-lag alpha,
  dt [s], each motor's thrust factor (4: SIM_ENGINE_FAIL / SIM_ENGINE_MUL) and the supply's share of
  the rotors' top speed (the battery's voltage over its full voltage): :data:`U_LEN`.
* trigonometry ``t``: the cosines and sines of the state's three angles, written by :func:`sense`, valid
  (``t[T_VALID]`` = 1) until the state moves: the estimate and the first RK4 stage of the physics step
  take them instead of computing the same six numbers again (:data:`T_LEN`).
"""

from __future__ import annotations

import hashlib
import importlib.util
import inspect
import logging
import math
import os
import re
import subprocess
import sys
import threading
import types

import numpy as np

import autopilot.hal as hal
from autopilot.hal import wrap_pi
from sitl.airframe import Airframe
from sitl.dynamics import rigid_body_coefficients
from sitl.rotors import ROTOR_LAYOUTS

log = logging.getLogger("xquad.kernel")

K_GRAVITY = 21             # the airframe's gravity in the coefficients
STATE_LEN = 21             # 12 rigid-body states, 4 rotor speeds, on-ground, 3 accelerations, crashed
S_ROTOR, S_GROUND, S_ACCEL, S_CRASHED = 12, 16, 17, 20
K_LEN = 34
U_LEN = 17
U_WIND, U_SHOVE, U_ALPHA, U_DT, U_MOTOR, U_SUPPLY = 4, 7, 10, 11, 12, 16
CRASH_SPEED = 5.0          # [m/s] a touchdown faster than this (or tilted past CRASH_TILT) is a crash
CRASH_COS_TILT = 0.5       # cos 60 deg
T_LEN = 8                  # trig: cos, sin of the state's roll, pitch, yaw as sense found them; 1.0: still so;
T_VALID, T_AHEAD = 6, 7    # and the flight core's note that the next loop period is sensed already (sitl.flightcore)


def coefficients(af: Airframe) -> np.ndarray:
    """What the step needs of an airframe, in :data:`K_LEN` floats: the rigid-body coefficients of
    :func:`sitl.dynamics.rigid_body_coefficients` in their order (0-14), the rotors' constants, the weight and
    the layout."""
    layout = [v for x, y, spin in ROTOR_LAYOUTS[af.geometry] for v in (x, y, float(spin))]
    return np.array([*rigid_body_coefficients(af), af.thrust_coefficient, af.moment_coefficient, af.arm_length,
                     af.rotor_speed_min, af.rotor_speed_max, af.mass * af.gravity, af.gravity, *layout],
                    dtype=np.float64)


def sense(s, gravity, rd, t) -> None:
    """The noise-free sensors' readings of the state ``s`` (``gravity`` [m/s^2] the airframe's, ``k[21]``)
    into the HAL's flat readings ``rd`` (:data:`autopilot.hal.READINGS_LEN`), the angles' cosines and sines
    into ``t`` (:data:`T_LEN`); :meth:`sitl.sensors.Sensors.read` reads through it too."""
    phi, theta, psi = s[0], s[2], s[4]
    cr, sr = math.cos(phi), math.sin(phi)
    cp, sp = math.cos(theta), math.sin(theta)
    cy, sy = math.cos(psi), math.sin(psi)
    t[0], t[1], t[2], t[3], t[4], t[5], t[T_VALID] = cr, sr, cp, sp, cy, sy, 1.0
    r00, r01, r02 = cp * cy, sr * sp * cy - cr * sy, cr * sp * cy + sr * sy
    r10, r11, r12 = cp * sy, sr * sp * sy + cr * cy, cr * sp * sy - sr * cy
    r20, r21, r22 = -sp, sr * cp, cr * cp
    ax, ay = s[S_ACCEL], s[S_ACCEL + 1]
    fz_ned = s[S_ACCEL + 2] - gravity
    rd[0] = wrap_pi(phi)          # an AHRS reports angles in (-pi, pi]
    rd[1] = theta
    rd[2] = wrap_pi(psi)
    rd[3], rd[4], rd[5] = s[1], s[3], s[5]      # (in the paper's fidelity its Euler rates, as the paper assumes)
    rd[6] = r00 * ax + r10 * ay + r20 * fz_ned
    rd[7] = r01 * ax + r11 * ay + r21 * fz_ned
    rd[8] = r02 * ax + r12 * ay + r22 * fz_ned
    rd[9], rd[10], rd[11] = s[6], s[8], s[10]
    rd[12], rd[13], rd[14] = s[7], s[9], s[11]


def _derivatives(phi, p, theta, q, psi, r, vx, vy, vz, thrust, mx, my, mz, omega_r, wn, we, wd, k):
    """:func:`sitl.dynamics.rigid_body_derivatives`, term for term (the positions do not enter)."""
    return _derivatives_trig(math.sin(phi), math.cos(phi), math.sin(theta), math.cos(theta), math.sin(psi),
                             math.cos(psi), p, q, r, vx, vy, vz, thrust, mx, my, mz, omega_r, wn, we, wd, k)


def _derivatives_trig(sphi, cphi, sth, cth, spsi, cpsi, p, q, r, vx, vy, vz, thrust, mx, my, mz, omega_r,
                      wn, we, wd, k):
    """:func:`_derivatives` with the angles' sines and cosines known."""
    qr = sphi * q + cphi * r
    h = k[13] * omega_r
    tm = thrust * k[12]
    return (p + qr * sth / cth,
            (mx - k[3] * q * r - q * h - k[6] * p) * k[0],
            cphi * q - sphi * r,
            (my - k[4] * r * p + p * h - k[7] * q) * k[1],
            qr / cth,
            (mz - k[5] * p * q - k[8] * r) * k[2],
            vx, -tm * (cphi * sth * cpsi + sphi * spsi) - k[9] * (vx - wn),
            vy, -tm * (cphi * sth * spsi - sphi * cpsi) - k[10] * (vy - we),
            vz, k[14] - tm * cphi * cth - k[11] * (vz - wd))


def is_crash(vz, roll, pitch) -> bool:
    """A touchdown at ``vz`` [m/s, down] and this attitude [rad] breaks the vehicle: faster than
    :data:`CRASH_SPEED` or tilted past 60 degrees."""
    return vz > CRASH_SPEED or math.cos(roll) * math.cos(pitch) < CRASH_COS_TILT


def physics_step(s, u, k, n, t):
    """Advance state ``s`` in place by ``n`` steps of ``u[U_DT]`` seconds with the inputs ``u`` held (``t``:
    the state's trigonometry, taken where still valid, invalid afterwards)."""
    dt = u[U_DT]
    alpha = u[U_ALPHA]
    lo, hi = k[18], k[19]
    kf, km, arm = k[15], k[16], k[17]
    wn, we, wd = u[U_WIND], u[U_WIND + 1], u[U_WIND + 2]
    fx, fy, fz = u[U_SHOVE], u[U_SHOVE + 1], u[U_SHOVE + 2]
    shove = fx != 0.0 or fy != 0.0 or fz != 0.0
    supply = u[U_SUPPLY]
    for _ in range(n):
        # RotorSet.advance: first-order lag towards the clamped commands (a sagging supply lowers them all)
        for i in range(4):
            c = u[i]
            w = s[S_ROTOR + i]
            if not c > 0.0:
                c = 0.0
            elif c > hi:
                c = hi
            elif c < lo:
                c = lo
            if supply != 1.0:
                c *= supply
            s[S_ROTOR + i] = w + alpha * (c - w)
        # RotorSet.wrench
        thrust = mx = my = mz = omega_r = 0.0
        for i in range(4):
            x, y, spin = k[22 + 3 * i], k[23 + 3 * i], k[24 + 3 * i]
            w = s[S_ROTOR + i]
            w2 = w * w * u[U_MOTOR + i]
            f = kf * w2
            thrust += f
            mx -= y * f
            my += x * f
            mz -= spin * km * w2
            omega_r += spin * w
        mx, my = mx * arm, my * arm
        # Vehicle.step: resting level on the ground until thrust (or a push up) lifts it
        if s[S_GROUND] != 0.0:
            if s[S_CRASHED] != 0.0 or (thrust <= k[20] and not (shove and fz < 0.0)):
                s[S_ACCEL] = s[S_ACCEL + 1] = s[S_ACCEL + 2] = 0.0
                continue
            s[S_GROUND] = 0.0
        x0, x1, x2, x3, x4, x5, x6, x7, x8, x9, x10, x11 = (s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7], s[8],
                                                              s[9], s[10], s[11])
        hh = 0.5 * dt
        if t[T_VALID] != 0.0:              # sense's: the same numbers
            t[T_VALID] = 0.0
            a0, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11 = _derivatives_trig(
                t[1], t[0], t[3], t[2], t[5], t[4], x1, x3, x5, x7, x9, x11, thrust, mx, my, mz, omega_r, wn, we,
                wd, k)
        else:
            a0, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11 = _derivatives(
                x0, x1, x2, x3, x4, x5, x7, x9, x11, thrust, mx, my, mz, omega_r, wn, we, wd, k)
        b0, b1, b2, b3, b4, b5, b6, b7, b8, b9, b10, b11 = _derivatives(
            x0 + hh * a0, x1 + hh * a1, x2 + hh * a2, x3 + hh * a3, x4 + hh * a4, x5 + hh * a5,
            x7 + hh * a7, x9 + hh * a9, x11 + hh * a11, thrust, mx, my, mz, omega_r, wn, we, wd, k)
        c0, c1, c2, c3, c4, c5, c6, c7, c8, c9, c10, c11 = _derivatives(
            x0 + hh * b0, x1 + hh * b1, x2 + hh * b2, x3 + hh * b3, x4 + hh * b4, x5 + hh * b5,
            x7 + hh * b7, x9 + hh * b9, x11 + hh * b11, thrust, mx, my, mz, omega_r, wn, we, wd, k)
        d0, d1, d2, d3, d4, d5, d6, d7, d8, d9, d10, d11 = _derivatives(
            x0 + dt * c0, x1 + dt * c1, x2 + dt * c2, x3 + dt * c3, x4 + dt * c4, x5 + dt * c5,
            x7 + dt * c7, x9 + dt * c9, x11 + dt * c11, thrust, mx, my, mz, omega_r, wn, we, wd, k)
        kk = dt / 6.0
        n0 = x0 + kk * (a0 + 2.0 * (b0 + c0) + d0)
        n1 = x1 + kk * (a1 + 2.0 * (b1 + c1) + d1)
        n2 = x2 + kk * (a2 + 2.0 * (b2 + c2) + d2)
        n3 = x3 + kk * (a3 + 2.0 * (b3 + c3) + d3)
        n4 = x4 + kk * (a4 + 2.0 * (b4 + c4) + d4)
        n5 = x5 + kk * (a5 + 2.0 * (b5 + c5) + d5)
        n6 = x6 + kk * (a6 + 2.0 * (b6 + c6) + d6)
        n7 = x7 + kk * (a7 + 2.0 * (b7 + c7) + d7)
        n8 = x8 + kk * (a8 + 2.0 * (b8 + c8) + d8)
        n9 = x9 + kk * (a9 + 2.0 * (b9 + c9) + d9)
        n10 = x10 + kk * (a10 + 2.0 * (b10 + c10) + d10)
        n11 = x11 + kk * (a11 + 2.0 * (b11 + c11) + d11)
        if shove:
            # the push's velocity change over the step, through R_ned_frd of the state at its start
            cr, sr = math.cos(x0), math.sin(x0)
            cp, sp = math.cos(x2), math.sin(x2)
            cy, sy = math.cos(x4), math.sin(x4)
            n7 += ((cp * cy) * fx + (sr * sp * cy - cr * sy) * fy + (cr * sp * cy + sr * sy) * fz) * dt
            n9 += ((cp * sy) * fx + (sr * sp * sy + cr * cy) * fy + (cr * sp * sy - sr * cy) * fz) * dt
            n11 += ((-sp) * fx + (sr * cp) * fy + (cr * cp) * fz) * dt
        if n10 >= 0.0 and n11 >= 0.0:
            # touchdown: stop on the ground plane, level, keeping the heading and the position -- or, hitting
            # it hard or tilted, broken where it lies (a crash: its attitude kept, for good)
            if is_crash(n11, n0, n2):
                s[S_CRASHED] = 1.0
            else:
                n0 = n2 = 0.0
            n1 = n3 = n5 = n7 = n9 = n10 = n11 = 0.0
            s[S_GROUND] = 1.0
        inv = 1.0 / dt
        s[S_ACCEL] = (n7 - x7) * inv
        s[S_ACCEL + 1] = (n9 - x9) * inv
        s[S_ACCEL + 2] = (n11 - x11) * inv
        s[0], s[1], s[2], s[3], s[4], s[5] = n0, n1, n2, n3, n4, n5
        s[6], s[7], s[8], s[9], s[10], s[11] = n6, n7, n8, n9, n10, n11


SIGNATURE = "void(float64[::1], float64[::1], float64[::1], int64, float64[::1])"
compiled_step = None          # the compiled step once ready (the plain one until then: the same numbers)
_compiling: threading.Thread | bool | None = None


def sources_digest(functions) -> str:
    """A digest of the source files of ``functions`` and of the HAL (the readings' layout).  numba's disk
    cache checks only the file of the function it compiles, not of those compiled into it: the digest in
    each compiled copy's name makes a change to any of them compile afresh, never load stale machine code."""
    digest = hashlib.sha1()
    for path in sorted({_source(fn) for fn in functions} | {_source(hal)}):
        with open(path, "rb") as f:
            digest.update(f.read())
    return digest.hexdigest()[:12]


#: numba's cache file names: module.function[_digest]-line.pyXY[.N].nbi|nbc
_CACHE_FILE = re.compile(r"^(\w+)\.(\w+?)(?:_([0-9a-f]{12}))?-\d+\.(py\d+)(?:\.\d+)?\.(nb[ci])$")


def _source(obj) -> str:
    """The source file of a function or module (ours all have one)."""
    path = inspect.getsourcefile(obj)
    if path is None:
        raise ValueError(f"{obj!r} has no source file")
    return path


def _cache_folder(fn) -> str:
    """Where numba caches ``fn``: the ``__pycache__`` beside its source."""
    return os.path.join(os.path.dirname(_source(fn)), "__pycache__")


def _cache_files(functions):
    """numba's cache files beside the sources of ``functions``: (folder, file name, (module, function,
    digest or None, Python tag, extension))."""
    for folder in sorted({_cache_folder(fn) for fn in functions}):
        try:
            names = os.listdir(folder)
        except OSError:
            continue
        for name in names:
            m = _CACHE_FILE.match(name)
            if m:
                yield folder, name, m.groups()


def prune_stale_caches(functions, digest: str) -> None:
    """Delete numba's cache files of these functions compiled from other sources (names with another
    digest: an upgraded or edited install), which would otherwise pile up beside the sources."""
    names_of = {fn.__name__ for fn in functions}
    for folder, name, (_, function, file_digest, _, _) in list(_cache_files(functions)):
        if function in names_of and file_digest != digest:     # (no digest: from before there was one)
            try:
                os.unlink(os.path.join(folder, name))
            except OSError:
                pass


def plain_copy(fn, compiled: dict, digest: str = ""):
    """``fn`` from its own source with the compiled versions of the functions it calls (``compiled``: by
    name) in its globals, for numba to compile: one source serves both paths.  ``digest``:
    :func:`sources_digest`, in the copy's name."""
    namespace = dict(fn.__globals__)
    namespace.update(compiled)
    copy = types.FunctionType(fn.__code__, namespace, fn.__name__)
    if digest:
        copy.__qualname__ = f"{fn.__qualname__}_{digest}"
    return copy


class CompileJob:
    """A function to compile, with the plain functions it calls (callees before callers)."""

    def __init__(self, entry, helpers, signature: str, done) -> None:
        self.entry, self.helpers, self.signature, self.done = entry, tuple(helpers), signature, done

    def functions(self) -> tuple:
        return (*self.helpers, self.entry)

    def cached(self) -> tuple:
        """The functions compiled for a signature, which numba's disk cache keeps."""
        return (self.entry,)

    def compile(self, numba, cache: bool, digest: str) -> None:
        compiled: dict = {}
        for fn in self.helpers:
            compiled[fn.__name__] = numba.njit(cache=cache, error_model="numpy")(plain_copy(fn, compiled, digest))
        self.done(numba.njit(self.signature, cache=cache, error_model="numpy")(
            plain_copy(self.entry, compiled, digest)))


def _set_compiled_step(fn) -> None:
    global compiled_step
    compiled_step = fn


#: what the background thread compiles, in order (sitl.flightcore adds the whole flight core)
JOBS = [CompileJob(physics_step, (_derivatives_trig, _derivatives, is_crash), SIGNATURE, _set_compiled_step)]


def caches_present(functions, digest: str) -> bool:
    """numba's disk cache holds every one of ``functions`` compiled from these sources (an index file
    ``module.name_digest-line.pyXY.nbi`` beside its source): a start only has to load them."""
    tag = f"py{sys.version_info[0]}{sys.version_info[1]}"
    found = {(module, function) for _, _, (module, function, file_digest, python, kind) in _cache_files(functions)
             if file_digest == digest and python == tag and kind == "nbi"}
    return all((os.path.splitext(os.path.basename(_source(fn)))[0], fn.__name__) in found
               for fn in functions)


def _compile_in_child(functions) -> bool:
    """Compile into the disk cache in a child process (nothing cached yet: the first run after an install
    or an edit), so that the compiler -- seconds of work -- never holds this process's interpreter lock
    while the vehicle flies on the plain functions; True if it did.  Skipped where the cache could not be
    written beside the sources (numba would then compile in each process anyway)."""
    folders = {_cache_folder(fn) for fn in functions}
    if not sys.executable or not all(os.access(f if os.path.isdir(f) else os.path.dirname(f), os.W_OK)
                                     for f in folders):
        return False
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))     # where sitl/ and autopilot/ are
    env = dict(os.environ)
    env["PYTHONPATH"] = root + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    try:
        code = "import sitl.flightcore, sitl.kernel; sitl.kernel._compile(False)"
        done = subprocess.run([sys.executable, "-c", code], env=env, stdin=subprocess.DEVNULL,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=900, check=False)
    except (OSError, subprocess.SubprocessError) as exc:
        log.info("compiling in a child process failed: %s: %s", type(exc).__name__, exc)
        return False
    return done.returncode == 0


def _compile(child_first: bool = True) -> None:
    """Compile every job with numba (cached on disk by numba); with ``child_first``, what is not cached
    yet is compiled in a child process first (:func:`_compile_in_child`) and then loaded here."""
    try:
        import numba
    except Exception as exc:  # noqa: BLE001 - no accelerator is no error: the plain step runs on
        log.info("the flight core stays plain Python: %s: %s", type(exc).__name__, exc)
        return
    jobs = list(JOBS)
    functions = [fn for job in jobs for fn in job.functions()]
    digest = sources_digest(functions)        # one for all: a function two jobs compile shares its cache
    if child_first and not caches_present([fn for job in jobs for fn in job.cached()], digest):
        _compile_in_child(functions)
    cached = True
    for job in jobs:
        for cache in (True, False):       # an install whose folder cannot be written compiles every run
            try:
                job.compile(numba, cache, digest)
                cached = cached and cache
                break
            except Exception as exc:  # noqa: BLE001
                log.info("compiling %s (cache=%s) failed: %s: %s", job.entry.__name__, cache,
                         type(exc).__name__, exc)
    if cached:
        prune_stale_caches(functions, digest)


def _compile_in_background() -> None:
    """:func:`_compile` on the background thread.  The loop thread holds Python's lock between its switch
    intervals (5 ms by default) while numba's loading gives it up at every file read and LLVM call: at the
    default interval a busy loop stretched a 0.5 s load to 15 s, so the interval is short meanwhile."""
    interval = sys.getswitchinterval()
    sys.setswitchinterval(min(interval, 0.0002))
    try:
        _compile()
    finally:
        sys.setswitchinterval(interval)


def start_compiling(wait: bool = False) -> None:
    """Compile the flight core on a background thread, once per process, unless XQUAD_JIT=0 or numba is
    missing: the first loop periods run the plain functions, so the vehicle is up at once even when numba
    compiles (the first run after an install).  ``wait``: block until done (tests and benchmarks)."""
    global _compiling
    if _compiling is None:
        if os.environ.get("XQUAD_JIT", "1") == "0" or importlib.util.find_spec("numba") is None:
            _compiling = False
        else:
            thread = threading.Thread(target=_compile_in_background, name="xquad-jit", daemon=True)
            thread.start()
            _compiling = thread
    if wait and isinstance(_compiling, threading.Thread):
        _compiling.join()
