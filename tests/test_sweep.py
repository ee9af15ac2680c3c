"""sitl/analysis/sweep.py and tools/sweep.py: sweeps on Dask's distributed scheduler.  CI runs them on a
local cluster of 2 workers."""

import csv
import io
import math
import subprocess
import sys
from pathlib import Path

import pytest

from sitl.analysis.sweep import FIGURES, Flight, csv_text, fly, grid, run_sweep, sample, summary

ROOT = Path(__file__).resolve().parent.parent


def test_a_grid_is_every_combination_and_a_sample_repeats_from_its_seed():
    flights = grid({"PSC_POSXY_P": [0.5, 1.0], "PSC_VELXY_P": [2.0, 4.0]}, axes=["x", "y"], mass=[0.9, 1.1],
                   repeats=2)
    assert len(flights) == 2 * 2 * 2 * 2 * 2 and [f.index for f in flights] == list(range(32))
    assert {dict(f.params)["PSC_POSXY_P"] for f in flights} == {0.5, 1.0} and len({f.seed for f in flights}) == 32
    a, b = sample(50, {"ATC_ANG_RLL_P": (4.0, 12.0)}, seed=7), sample(50, {"ATC_ANG_RLL_P": (4.0, 12.0)}, seed=7)
    assert a == b and a != sample(50, {"ATC_ANG_RLL_P": (4.0, 12.0)}, seed=8)
    assert all(4.0 <= dict(f.params)["ATC_ANG_RLL_P"] <= 12.0 and 0.8 <= f.mass <= 1.2 for f in a)
    with pytest.raises(ValueError):
        grid(axes=["z"])


def test_a_flight_flies_the_same_in_any_batch():
    flights = sample(6, {"PSC_POSXY_P": (0.5, 2.0)}, seed=1)
    together = fly(flights, seconds=5.0)
    alone = [fly([f], seconds=5.0)[0] for f in flights[:2]]
    assert together[:2] == alone
    assert all(set(FIGURES) <= set(r) for r in together) and not any(r["failed"] for r in together)


def test_bad_flights_are_refused():
    with pytest.raises(ValueError):
        fly([Flight(0, mass=0.0)])
    with pytest.raises(ValueError):
        fly([Flight(0)], seconds=1.0, settle_before_s=2.0)


@pytest.fixture(scope="module")
def sweeps():
    """One Monte Carlo sample flown on 2 workers and on 1, in tasks of different sizes."""
    flights = sample(40, {"PSC_POSXY_P": (0.5, 2.0)}, seed=5)
    two = run_sweep(flights, seconds=6.0, workers=2, flights_per_task=7)
    one = run_sweep(flights, seconds=6.0, workers=1, flights_per_task=40)
    return flights, two, one


def test_the_same_seed_gives_the_same_table_on_2_workers_or_1(sweeps):
    flights, two, one = sweeps
    assert two.workers == 2 and one.workers == 1 and two.tasks == 6 and one.tasks == 1
    assert two.rows == one.rows and [r["flight"] for r in two.rows] == list(range(40))
    assert two.rows[:3] == fly(flights[:3], seconds=6.0)        # the cluster flew what fly() flies


def test_the_table_and_its_summary(sweeps):
    _, two, _ = sweeps
    table = list(csv.DictReader(io.StringIO(csv_text(two.rows))))
    assert len(table) == 40 and {"flight", "axis", "PSC_POSXY_P", "seed", "settle_s", "failed"} <= set(table[0])
    text = summary(two.rows)
    assert "within goal" in text and sum(int(line.split()[1]) for line in text.splitlines()[1:]) == 40


def test_sweep_tool_on_a_local_cluster_writes_the_csv(tmp_path):
    out = tmp_path / "sweep.csv"
    r = subprocess.run([sys.executable, "tools/sweep.py", "--grid", "PSC_POSXY_P=0.5,1.5", "--axes", "x",
                        "--seconds", "5", "--workers", "2", "--csv", str(out)], cwd=ROOT, capture_output=True,
                       text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert "2 flights x 5 s on 2 worker(s)" in r.stdout
    rows = list(csv.DictReader(out.open()))
    assert [float(x["PSC_POSXY_P"]) for x in rows] == [0.5, 1.5]
    assert float(rows[0]["settle_s"]) > float(rows[1]["settle_s"]) or math.isinf(float(rows[0]["settle_s"]))
    bad = subprocess.run([sys.executable, "tools/sweep.py", "--grid", "NO_SUCH=1"], cwd=ROOT, capture_output=True,
                         text=True, timeout=120)
    assert bad.returncode == 2 and "NO_SUCH" in bad.stderr
