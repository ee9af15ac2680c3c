"""The flight core's compiler: numba compiles the plain functions of the physics (:mod:`sitl.world.dynamics`) and
of the whole flight core (:mod:`sitl.core.flightcore` adds its job) on a background thread, caches them on disk
beside their sources, and hands the compiled versions over when ready; until then, and without numba, the
plain functions run -- the same numbers either way.

``XQUAD_JIT=0`` in the environment keeps everything plain Python.  numba compiles on a background thread
(:func:`start_compiling`; a few seconds the first time after an install, cached on disk after that) while the
plain functions run: as both give the same numbers, when the switch happens changes nothing.
"""

from __future__ import annotations

import hashlib
import importlib.util
import inspect
import logging
import os
import re
import subprocess
import sys
import threading
import types

import autopilot.hal as hal
from sitl.world import dynamics

log = logging.getLogger("xquad.jit")


SIGNATURE = "void(float64[::1], float64[::1], float64[::1], int64, float64[::1])"
compiled_step = None          # the compiled dynamics.physics_step once ready (the plain one until then: the same numbers)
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
    copy = types.FunctionType(fn.__code__, namespace, fn.__name__, fn.__defaults__)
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


#: what the background thread compiles, in order (sitl.core.flightcore adds the whole flight core)
JOBS = [CompileJob(dynamics.physics_step, dynamics.COMPILED[:-1], SIGNATURE, _set_compiled_step)]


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
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))   # where sitl/ and autopilot/ are
    env = dict(os.environ)
    env["PYTHONPATH"] = root + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    try:
        code = "import sitl.core.flightcore, sitl.core.jit; sitl.core.jit._compile(False)"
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
