"""sitl/analysis/tuning.py and tools/tune.py: the robust offline tuner on the batch core."""

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from autopilot.params import ParameterRegistry
from sitl.analysis.step_response import step_metrics
from sitl.analysis.tuning import (
    GAINS,
    TUNED_NAMES,
    evaluate,
    gains_of,
    parm_text,
    ratios,
    response_figures,
    robust_set,
    tune,
)
from sitl.link.paramfile import apply_param_file

ROOT = Path(__file__).resolve().parent.parent


def test_the_batch_figures_are_table_2s():
    t = np.linspace(0.01, 8.0, 800)
    ys = np.stack([1.0 - np.exp(-t / 0.5) * np.cos(3.0 * t), 2.0 - 2.0 * np.exp(-t), 0.5 + 0.0 * t])
    y0, step = np.array([0.0, 0.0, 0.0]), np.array([1.0, 2.0, 1.0])
    settle, overshoot, rise, sse = response_figures(t, ys, y0, step)
    for i in range(2):
        m = step_metrics(list(t), list(ys[i]), 0.0, step[i])
        assert settle[i] == pytest.approx(m.settle_s, abs=0.011) and overshoot[i] == pytest.approx(m.overshoot_pct)
        assert rise[i] == pytest.approx(m.rise_s, abs=0.011) and sse[i] == pytest.approx(m.sse_pct, abs=0.01)
    assert settle[2] == math.inf and rise[2] == math.inf and sse[2] == pytest.approx(50.0)   # never got there


def test_the_robust_set_perturbs_mass_inertia_geometry_and_wind():
    members = robust_set()
    names = [m.name for m in members]
    assert names[0] == "nominal" and "plus geometry" in names and len(members) == 7
    nominal = members[0].airframe
    masses = sorted(m.airframe.mass / nominal.mass for m in members)
    assert masses[0] == pytest.approx(0.8) and masses[-1] == pytest.approx(1.2)
    assert all(m.firmware_airframe is nominal for m in members if m.name.startswith(("mass", "inertia")))
    windy = [m for m in members if m.turbulence > 0.0]
    assert len(windy) == 1 and math.hypot(*windy[0].wind_ned) == pytest.approx(3.0)
    with pytest.raises(ValueError):
        robust_set("everything")


def test_from_slow_position_and_heading_gains_it_finds_gains_within_the_goals():
    """Position and velocity P at 0.55x of the shipped gains: x and y settle too slowly on the quick set
    (nominal, and the heavier vehicle in gusty wind); a short search (within its 2x span) brings every step
    within the goals (the rate loops held, as the shipped tune holds them), and the same seed finds the same
    gains."""
    p = ParameterRegistry.from_defaults()
    start = {**gains_of(p), "PSC_POSXY_P": p["PSC_POSXY_P"] * 0.55, "PSC_VELXY_P": p["PSC_VELXY_P"] * 0.55}
    members = robust_set("quick")
    kwargs = dict(generations=12, population=6, sigma=0.3, seed=4, duration_s=8.0, settle_before_s=5.0,
                  fixed=["ATC_RAT_RLL_P", "ATC_RAT_RLL_D", "ATC_RAT_YAW_P"])
    result = tune(start, members, **kwargs)
    assert all(result.best[n] == start[n] for n in ("ATC_RAT_RLL_P", "ATC_RAT_PIT_I", "ATC_RAT_YAW_P"))
    assert ratios(result.start_figures).max() > 1.0                   # the start misses the goals...
    worst = ratios(result.best_figures)[0].max(axis=(0, 2))           # ...the tune is within them (per axis)
    assert (worst <= 1.0).all() and result.best_cost < result.start_cost, worst
    assert result.best["PSC_POSXY_P"] > start["PSC_POSXY_P"]
    again = evaluate([result.best], members, 8.0, 5.0, 4)
    assert (again.settle_s == result.best_figures.settle_s).all()       # deterministic


def test_the_parm_file_is_what_the_emulator_and_mavproxy_read(tmp_path):
    values = {"ATC_RAT_RLL_P": 0.123456789, "PSC_POSXY_P": 1.5}
    path = tmp_path / "t.parm"
    path.write_text(parm_text(values, ["a header"]))
    p = ParameterRegistry.from_defaults()
    apply_param_file(p, str(path))
    assert p["ATC_RAT_RLL_P"] == pytest.approx(0.123457, rel=1e-6) and p["PSC_POSXY_P"] == 1.5
    assert path.read_text().splitlines()[0] == "# a header"


def test_every_searched_gain_is_a_parameter_and_the_shipped_gains_come_from_the_tuner(tmp_path):
    p = ParameterRegistry.from_defaults()
    assert all(name in p for name in TUNED_NAMES) and len(GAINS) >= 10
    shipped = ROOT / "docs" / "tuned.parm"
    registry = ParameterRegistry.from_defaults()
    before = gains_of(registry)
    apply_param_file(registry, str(shipped))
    assert gains_of(registry) == before            # the defaults are the file's gains
    # ... and the file is what the tuner run its header records writes: replayed, the same gains to the digit
    # (a hand-edited gain is not the tuner's: the replay moves it, and this fails)
    header = shipped.read_text().splitlines()[0]
    command = header.removeprefix("# tools/tune.py ").split(":")[0].split()
    assert "--budget" in command and "inf" in command and "--generations" in command, header
    out = tmp_path / "replayed.parm"
    r = subprocess.run([sys.executable, "tools/tune.py", *command, "--out", str(out), "--quiet"], cwd=ROOT,
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    assert out.read_text() == shipped.read_text()


def test_tune_tool_writes_a_parm_file_and_prints_table_2_for_each_member(tmp_path):
    out = tmp_path / "quick.parm"
    r = subprocess.run([sys.executable, "tools/tune.py", "--set", "quick", "--generations", "1", "--population", "2",
                        "--duration", "6", "--settle-before", "4", "--out", str(out), "--quiet"],
                       cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert r.returncode in (0, 1), r.stderr
    assert "Settling Time" in r.stdout and "wind" in r.stdout
    assert r.stdout.count("X-Position") == 2 and "worst ratio to a goal" in r.stdout
    p = ParameterRegistry.from_defaults()
    apply_param_file(p, str(out))
    assert set(TUNED_NAMES) <= {line.split()[0] for line in out.read_text().splitlines() if not line.startswith("#")}
    # the header is the command that repeats the run exactly, whatever the budget stopped it at
    assert out.read_text().splitlines()[0].startswith(
        "# tools/tune.py --set quick --seed 1 --population 2 --duration 6.0 --settle-before 4.0 --budget inf "
        "--generations 1: worst ratio to a goal ")
    bad = subprocess.run([sys.executable, "tools/tune.py", "--params", str(tmp_path / "missing.parm")], cwd=ROOT,
                         capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2 and "missing.parm" in bad.stderr
