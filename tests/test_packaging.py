"""What `pip install .` ships: every module and data file, so the installed program runs outside the checkout."""

import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_the_wheel_holds_every_module_and_parameter_file(tmp_path):
    # built from a clean copy: setuptools packs whatever an earlier build left in build/lib
    src = tmp_path / "src"
    shutil.copytree(ROOT, src, ignore=shutil.ignore_patterns("build", "dist", ".venv", "*.egg-info", "__pycache__",
                                                             ".git", ".pytest_cache", "*.parm", "*.tlog", "*.csv"))
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(tmp_path), str(src)],
                   check=True, capture_output=True, text=True, timeout=300)
    (wheel,) = tmp_path.glob("xquad_sitl-*.whl")
    shipped = set(zipfile.ZipFile(wheel).namelist())
    wanted = {str(p.relative_to(ROOT)) for pkg in ("sitl", "autopilot") for p in (ROOT / pkg).rglob("*.py")}
    wanted |= {"xquad_params/" + str(p.relative_to(ROOT / "params"))
               for pattern in ("*.py", "*.yaml") for p in (ROOT / "params").rglob(pattern)}
    assert wanted and not wanted - shipped, f"missing from the wheel: {sorted(wanted - shipped)}"
    entry_points = next(n for n in shipped if n.endswith("entry_points.txt"))
    text = zipfile.ZipFile(wheel).read(entry_points).decode()
    assert "xquad-sitl = sitl.app.cli:main" in text and "xquad_sitl = sitl.api.pytest_plugin" in text


def test_the_installed_program_runs_outside_the_checkout(tmp_path):
    script = Path(sys.executable).with_name("xquad-sitl")
    r = subprocess.run([str(script), "--help"], cwd=tmp_path, capture_output=True, text=True, timeout=60)
    assert r.returncode == 0 and "--speedup" in r.stdout, r.stderr
    r = subprocess.run([sys.executable, "-c", "import autopilot.mavlink.gcs, sitl.api.simulator, xquad_params; "
                        "from sitl import Simulator; Simulator().run(0.1); print('ok')"],
                       cwd=tmp_path, capture_output=True, text=True, timeout=60)
    assert r.stdout.strip() == "ok", r.stderr
