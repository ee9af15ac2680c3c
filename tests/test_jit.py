"""sitl/core/jit.py: the compiled physics and flight core give the plain functions' numbers (and its caches)."""

import math
import sys

import numpy as np
import pytest

from sitl.app.harness import Harness
from sitl.core import flightcore, jit
from sitl.world import dynamics
from sitl.world.airframe import load_airframe
from sitl.world.vehicle import Vehicle


def drive(v: Vehicle, steps: int = 6000) -> list:
    """Commands that climb, roll and yaw, wind, and a push up from the ground: every branch of the step."""
    w = v.airframe.hover_rotor_speed
    out = []
    for i in range(steps):
        v.wind_ned = (1.0, -0.5, 0.2 * math.sin(i * 0.003))
        v.shove_frd = (0.0, 5.0, -25.0) if 50 <= i < 90 else (0.0, 0.0, 0.0)
        cmds = [w * (1.04 + 0.06 * math.sin(i * 0.01 + j)) if i < 4000 else 0.0 for j in range(4)]
        v.step(cmds, 0.0025)
        out.append((*v.state, *v.rotor_speed, v.on_ground, *v.accel_ned))
    return out


@pytest.mark.parametrize("fidelity", ["rigid_body", "paper"])
def test_the_compiled_step_gives_the_plain_numbers(monkeypatch, fidelity):
    jit.start_compiling(wait=True)
    if jit.compiled_step is None:
        pytest.fail("numba is a dependency: the compiled step must be there")
    af = load_airframe().replace(fidelity=fidelity)
    fast = drive(Vehicle(af))
    monkeypatch.setattr(jit, "compiled_step", None)
    plain = drive(Vehicle(af))
    diff = max(abs(a - b) for r, f in zip(plain, fast) for a, b in zip(r, f))
    assert diff <= 1e-9
    assert any(r[16] for r in plain) and not all(r[16] for r in plain)   # it left the ground and came back down


def test_a_closed_loop_flight_is_the_same_with_and_without_the_compiled_flight_core(monkeypatch):
    jit.start_compiling(wait=True)
    assert flightcore.compiled, "numba is a dependency: the compiled flight core must be there"

    def flight():
        h = Harness()
        fw = h.firmware
        h.run_for(1.0)
        fw.set_mode(4)
        fw.arm()
        fw.takeoff(5.0)
        h.run_for(6.0)
        fw.goto((10.0, -5.0, -8.0))
        h.run_for(8.0)
        return h, h.vehicle.state

    h, compiled = flight()
    assert h.firmware.fast.compiled                     # (this one flew the compiled core)
    monkeypatch.setattr(jit, "compiled_step", None)
    monkeypatch.setattr(flightcore, "compiled", {})
    h, plain = flight()
    assert not h.firmware.fast.compiled                 # (and this one the plain functions)
    assert max(abs(a - b) for a, b in zip(compiled, plain)) <= 1e-9
    assert compiled.x == pytest.approx(10.0, abs=0.3)


def test_coefficients_hold_the_airframe():
    af = load_airframe()
    k = dynamics.coefficients(af)
    assert k.shape == (dynamics.K_LEN,) and k.dtype == np.float64
    assert k[dynamics.K_WEIGHT] == pytest.approx(af.mass * af.gravity) and k[dynamics.K_WMAX] == af.rotor_speed_max
    assert k[dynamics.K_PAPER] == 0.0 and dynamics.coefficients(af.replace(fidelity="paper"))[dynamics.K_PAPER] == 1.0


def _function_in(path, source: str):
    path.write_text(source)
    namespace: dict = {}
    exec(compile(source, str(path), "exec"), namespace)
    return namespace["f"]


def test_the_cache_digest_follows_every_source_compiled_in(tmp_path):
    f = _function_in(tmp_path / "mod.py", "def f(x):\n    return x\n")
    before = jit.sources_digest([f])
    assert jit.sources_digest([f]) == before and len(before) == 12
    (tmp_path / "mod.py").write_text("def f(x):\n    return x + 1\n")       # an edited helper
    assert jit.sources_digest([f]) != before


def test_cache_files_of_other_sources_are_pruned(tmp_path):
    f = _function_in(tmp_path / "mod.py", "def f(x):\n    return x\n")
    cache = tmp_path / "__pycache__"
    cache.mkdir()
    keep = cache / "mod.f_aaaaaaaaaaaa-1.py311.nbi"
    stale = cache / "mod.f_bbbbbbbbbbbb-1.py311.1.nbc"
    undigested = cache / "mod.f-1.py311.nbi"
    not_ours = cache / "mod.g_bbbbbbbbbbbb-1.py311.nbi"
    for p in (keep, stale, undigested, not_ours):
        p.write_bytes(b"")
    jit.prune_stale_caches([f], "aaaaaaaaaaaa")
    assert keep.exists() and not_ours.exists() and not stale.exists() and not undigested.exists()


def test_caches_are_found_only_for_these_sources(tmp_path):
    f = _function_in(tmp_path / "mod.py", "def f(x):\n    return x\n")
    cache = tmp_path / "__pycache__"
    cache.mkdir()
    tag = f"py{sys.version_info[0]}{sys.version_info[1]}"
    assert not jit.caches_present([f], "aaaaaaaaaaaa")
    (cache / f"mod.f_bbbbbbbbbbbb-1.{tag}.nbi").write_bytes(b"")          # another version's
    assert not jit.caches_present([f], "aaaaaaaaaaaa")
    (cache / f"mod.f_aaaaaaaaaaaa-1.{tag}.nbi").write_bytes(b"")
    assert jit.caches_present([f], "aaaaaaaaaaaa")


def test_every_function_compiled_for_a_signature_is_looked_for_in_the_cache():
    from sitl.core import flightcore
    cached = {fn.__name__ for job in jit.JOBS for fn in job.cached()}
    assert cached == {"physics_step", "sense_estimate", "run_chunk", "run_batch", "pack_due", "event_due",
                      *flightcore.core.FAST_FUNCTIONS}


def test_the_child_process_that_compiles_into_the_cache_runs():
    """(With the cache warm it only loads: what matters is that the child starts and finds the package.)"""
    jit.start_compiling(wait=True)
    functions = [fn for job in jit.JOBS for fn in job.functions()]
    assert jit.caches_present([fn for job in jit.JOBS for fn in job.cached()], jit.sources_digest(functions))
    assert jit._compile_in_child(functions)
