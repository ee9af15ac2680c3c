"""The command-line tools, run as a user runs them."""

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def run_tool(*args, check=True):
    return subprocess.run([sys.executable, *args], cwd=ROOT, capture_output=True, text=True, timeout=300, check=check)


def test_step_response_json_rows():
    out = run_tool("tools/step_response.py", "--json", "--duration", "8").stdout
    rows = json.loads(out)
    assert [r["axis"] for r in rows] == ["altitude", "x", "y", "heading"] * 2
    for r in rows[:4]:
        assert set(r) == {"axis", "rise_s", "settle_s", "overshoot_pct", "sse_pct"}
        assert 0 < r["rise_s"] < r["settle_s"] < 8
    for r in rows[4:]:                      # the same steps flown as users command them (GUIDED, shaped)
        assert r.pop("flown") is True and set(r) == {"axis", "rise_s", "settle_s", "overshoot_pct", "sse_pct"}
        assert 0 < r["rise_s"] < r["settle_s"] < 8 and r["overshoot_pct"] <= 5.0


def test_step_response_table_has_table2_layout_and_the_paper_figures(tmp_path):
    png = tmp_path / "steps.png"
    out = run_tool("tools/step_response.py", "--geometry", "plus", "--fidelity", "paper",
                   "--duration", "6", "--plot", str(png)).stdout
    assert "Settling Time [sec]" in out and "Over-shooting" in out and "Rising Time [sec]" in out
    assert "flown as users command them" in out
    assert "geometry plus, fidelity paper" in out
    # our columns are what the experiment measured (the same run as JSON), beside the paper's Table 2
    measured = json.loads(run_tool("tools/step_response.py", "--geometry", "plus", "--fidelity", "paper",
                                   "--duration", "6", "--json").stdout)
    rows = re.findall(r"^(\w[\w-]*)\s+\S+ \S+ \|\s+([\d.]+)\s+([\d.]+) \|\s+([\d.]+)%\s+([\d.]+)% \|"
                      r"\s+([\d.]+)\s+([\d.]+) \|\s+([\d.]+)%$", out, re.M)
    assert [r[0] for r in rows] == ["Altitude", "X-Position", "Y-Position", "Heading"]
    for r, m in zip(rows, measured):
        assert float(r[1]) == pytest.approx(m["settle_s"], abs=0.006)
        assert float(r[3]) == pytest.approx(m["overshoot_pct"], abs=0.06)
        assert float(r[5]) == pytest.approx(m["rise_s"], abs=0.006)
        assert float(r[7]) == pytest.approx(m["sse_pct"], abs=0.006)
        assert float(r[1]) < float(r[2])                     # settles faster than the paper's controller
    assert [(float(r[2]), float(r[6])) for r in rows] == [(19.0, 1.98), (90.0, 24.48), (97.0, 27.72), (9.22, 1.55)]
    assert png.stat().st_size > 10_000 and png.read_bytes()[:4] == b"\x89PNG"


def test_step_response_with_a_parameter_file(tmp_path):
    parm = tmp_path / "soft.parm"
    parm.write_text("# slower altitude\nPSC_POSZ_P 1.0\n")
    rows = json.loads(run_tool("tools/step_response.py", "--json", "--duration", "8", "--params", str(parm)).stdout)
    default = json.loads(run_tool("tools/step_response.py", "--json", "--duration", "8").stdout)
    assert rows[0]["rise_s"] > default[0]["rise_s"] * 1.3     # altitude row slowed down
    assert rows[1]["settle_s"] == pytest.approx(default[1]["settle_s"], rel=1e-3)   # x row barely coupled


@pytest.mark.parametrize("content,suffix,message", [
    ("PSC_POSZ_P nan\n", ".parm", "not finite"),
    ("NOT_A_PARAM 1\n", ".parm", "unknown parameter"),
    ("PSC_POSZ_P\n", ".parm", "NAME VALUE"),
    ("PSC_POSZ_P: fast\n", ".yaml", "not a number"),
])
def test_bad_parameter_files_fail_cleanly(tmp_path, content, suffix, message):
    f = tmp_path / f"bad{suffix}"
    f.write_text(content)
    r = run_tool("tools/step_response.py", "--json", "--params", str(f), check=False)
    assert r.returncode == 2
    assert message in r.stderr and str(f) in r.stderr and "Traceback" not in r.stderr


def test_bad_airframe_fails_cleanly(tmp_path):
    r = run_tool("tools/step_response.py", "--airframe", str(tmp_path / "missing.yaml"), check=False)
    assert r.returncode == 2 and "missing.yaml" in r.stderr and "Traceback" not in r.stderr


def test_bench_json():
    out = json.loads(run_tool("tools/bench.py", "--json", "--duration", "8", "--batch-sizes", "1,3").stdout)
    assert {"rtf", "steps_per_s", "peak_rss_mb", "batch", "final_position_ned"} <= set(out)
    assert out["sim_s"] == pytest.approx(8.0) and out["steps_per_s"] == pytest.approx(out["rtf"] * 400, rel=0.01)
    assert out["final_position_ned"][2] == pytest.approx(-5.0, abs=0.3)      # the script flew: took off to 5 m
    assert set(out["batch"]) == {"1", "3"} and all(v > 0 for v in out["batch"].values())
    assert out["peak_rss_mb"] > 1


def test_readme_benchmark_table_is_the_results_file():
    r = run_tool("tools/bench.py", "--readme", "--check", check=False)
    assert r.returncode == 0, r.stderr


def test_bench_readme_table_follows_the_results_file(tmp_path):
    """--readme writes the results file's table between the markers, and --check then agrees; a README
    with another table fails the check."""
    sys.path.insert(0, str(ROOT / "tools"))
    try:
        import bench
    finally:
        sys.path.pop(0)
    results = json.loads((ROOT / "tools" / "bench_results.json").read_text())
    res, readme = tmp_path / "r.json", tmp_path / "README.md"
    res.write_text(json.dumps(results))
    readme.write_text(f"# x\n\n{bench.TABLE_BEGIN}\nold\n{bench.TABLE_END}\n\nafter\n")
    assert bench.update_readme(res, readme, check=True) == 1
    assert bench.update_readme(res, readme) == 0
    text = readme.read_text()
    assert bench.render_table(results) in text and "old" not in text and text.endswith("after\n")
    assert bench.update_readme(res, readme, check=True) == 0
    readme.write_text("no markers\n")
    assert bench.update_readme(res, readme) == 2

def test_the_parameter_page_matches_the_yaml_files():
    r = run_tool("tools/params_doc.py", "--check", check=False)
    assert r.returncode == 0, r.stderr
    from autopilot.params import ParameterRegistry
    page = (ROOT / "docs" / "parameters.md").read_text()
    for name in ParameterRegistry.from_defaults().names():
        assert f"| `{name}` |" in page


@pytest.fixture(scope="module")
def square_log(tmp_path_factory):
    """A short logged flight: take off, a 10 m leg north, land (socket-free, lockstep)."""
    from sitl import Simulator
    folder = tmp_path_factory.mktemp("flight")
    with Simulator(log_dir=folder) as sim:
        sim.run(0.5)
        sim.set_mode("GUIDED")
        sim.arm()
        sim.takeoff(5.0)
        sim.run(5.0)
        sim.goto(10.0, 0.0, -5.0)
        sim.run(6.0)
        sim.set_mode("LAND")
        sim.run(4.0)
    (log,) = folder.glob("*-truth.f64")
    return log


def test_truth_log_reads_back_as_the_flight(square_log):
    from sitl.link.logs import TRUTH_COLUMNS, read_truth
    d = read_truth(square_log)
    assert set(d) == {name for name, _ in TRUTH_COLUMNS}
    assert len(d["time_s"]) == pytest.approx(15.5 * 400, abs=2)          # one row per 400 Hz loop
    assert d["x_m"].max() == pytest.approx(10.0, abs=0.3) and -d["z_m"].max() < 0.05
    assert list(dict.fromkeys(d["mode"])) == ["STABILIZE", "GUIDED", "LAND"] and d["armed"][-1] and not d["armed"][0]
    assert not list(square_log.parent.glob("*.tlog"))                    # a Simulator has no MAVLink to log


def test_plot_flight_draws_a_png_from_the_log_or_its_folder(square_log, tmp_path):
    out = tmp_path / "flight.png"
    r = run_tool("tools/plot_flight.py", str(square_log), "-o", str(out), "--start", "1", "--end", "12")
    assert f"wrote {out}" in r.stdout
    assert out.read_bytes()[:4] == b"\x89PNG" and out.stat().st_size > 30_000
    r = run_tool("tools/plot_flight.py", str(square_log.parent))          # the folder: its latest run
    default = square_log.with_name(square_log.name.replace("-truth.f64", ".png"))
    assert f"wrote {default}" in r.stdout and default.exists()


@pytest.mark.parametrize("name,content,message", [
    ("missing-truth.f64", None, "no such file"),
    ("", None, "no flight logs"),
    ("run.tlog", "", "run-truth.f64 is not beside it"),
    ("x.csv", "a,b\n1,2\n", "not a ground-truth log"),
])
def test_plot_flight_bad_logs_fail_cleanly(tmp_path, name, content, message):
    if content is not None:
        (tmp_path / name).write_text(content)
    r = run_tool("tools/plot_flight.py", str(tmp_path / name), check=False)
    assert r.returncode == 2 and message in r.stderr and "Traceback" not in r.stderr


def test_the_compatibility_page_is_generated_and_true_of_the_code(monkeypatch):
    r = run_tool("tools/compat_doc.py", "--check", check=False)
    assert r.returncode == 0, r.stderr
    sys.path.insert(0, str(ROOT / "tools"))
    try:
        import compat_doc
    finally:
        sys.path.remove(str(ROOT / "tools"))
    assert compat_doc.problems() == []
    c = compat_doc
    monkeypatch.setitem(c.MODES, "AUTOROTATE", (c.YES, ""))           # claims the code does not back ...
    monkeypatch.setitem(c.MODES, "FLIP", (c.PARTIAL, "refused ('init failed')"))
    monkeypatch.setitem(c.MODES, "TURTLE", (c.PARTIAL, "refused ('No such mode')"))
    monkeypatch.setitem(c.COMMAND_ROWS, "DO_SET_MODE", (c.NO, "UNSUPPORTED"))
    monkeypatch.setitem(c.COMMAND_ROWS, "DO_GRIPPER", (c.YES, ""))
    monkeypatch.delitem(c.MISSION_ROWS, "DO_JUMP")
    monkeypatch.delitem(c.MISSION_ROWS, "DO_WINCH")                   # ... a row ArduCopter's start_command needs
    monkeypatch.setitem(c.MISSION_ROWS, "NAV_DELAY", (c.YES, ""))
    monkeypatch.setitem(c.MISSION_ROWS, "DO_MOUNT_CONTROL", (c.NO, "MAV_MISSION_UNSUPPORTED"))
    monkeypatch.setitem(c.VEHICLE, "Crash check", (c.YES, "FS_CRASH_CHEK; no SIM_ENGINE_FAIL"))
    assert set(c.problems()) == {
        "mode AUTOROTATE: row says ✓, the firmware lacks it",
        "mode AUTOROTATE: row says ✓, DO_SET_MODE refused it ('No such mode 26')",
        "mode FLIP: row says refused, DO_SET_MODE entered it",
        "mode TURTLE: row says 'No such mode', the vehicle said 'Mode change to TURTLE failed: init failed'",
        "command DO_SET_MODE: row says ✗, the handlers have it",
        "command DO_SET_MODE: row says 'UNSUPPORTED', the vehicle answered 0",
        "command DO_GRIPPER: row says ✓, the handlers lack it",
        "command DO_GRIPPER: row says ✓, the vehicle answered UNSUPPORTED",
        "mission item DO_JUMP: accepted, no row",
        "mission item DO_WINCH: ModeAuto::start_command runs it, no row",
        "mission item DO_WINCH: accepted, no row",
        "mission item NAV_DELAY: row says ✓, an upload gets MAV_MISSION_UNSUPPORTED",
        "mission item DO_MOUNT_CONTROL: row says 'MAV_MISSION_UNSUPPORTED', an upload gets MAV_MISSION_ACCEPTED",
        "vehicle Crash check: the note names FS_CRASH_CHEK, which is not a parameter",
        "vehicle Crash check: the note says no SIM_ENGINE_FAIL, the registry has it"}


def test_every_mode_row_names_its_aux_switch():
    sys.path.insert(0, str(ROOT / "tools"))
    try:
        import compat_doc
    finally:
        sys.path.remove(str(ROOT / "tools"))
    from autopilot.rc_aux import MODE_FUNCTIONS
    table = compat_doc.table()
    flip = next(line for line in table.splitlines() if line.startswith("| mode | FLIP (14)"))
    assert "RCn_OPTION 2" in flip and "no aux switch" not in table
    assert MODE_FUNCTIONS[2] == 14
