"""The documentation against the code: the claims that drifted before are held to what the code does, so a
page that says otherwise again fails here.  (The parameter, compatibility and benchmark tables are generated
and checked in tests/test_tools.py; the README's snippets are flown in test_simulator.py and
test_examples.py.)"""

from __future__ import annotations

import ast
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"


def page(name: str) -> str:
    return (DOCS / name).read_text(encoding="utf-8")


def test_the_readme_is_a_front_door():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert len(readme.splitlines()) <= 250
    for target in re.findall(r"\]\(([^)#]+)", readme):            # every link it gives leads somewhere
        if not target.startswith("http"):
            assert (ROOT / target).exists(), target


def test_every_page_of_the_site_is_in_its_navigation():
    nav = (ROOT / "mkdocs.yml").read_text(encoding="utf-8")
    for md in DOCS.glob("*.md"):
        assert f": {md.name}" in nav, md.name


def test_history_is_in_the_changelog_not_in_the_code_or_the_pages():
    """Docstrings say what the code does, not which issue wrote it (another project's issue tracker, named
    as such, is a reference)."""
    said = re.compile(r"\b[Ii]ssue[ -]?#?\d+")
    files = [ROOT / "README.md", *DOCS.glob("*.md")]
    for folder in ("autopilot", "sitl", "tools", "tests", "examples"):
        files += (ROOT / folder).rglob("*.py")
    found = [f"{f.relative_to(ROOT)}: {m.group(0)}" for f in files
             for m in said.finditer(f.read_text(encoding="utf-8")) if "GitHub issue" not in m.string[
                 max(0, m.start() - 7):m.end()]]
    assert found == []
    changelog = (ROOT / "CHANGELOG.md").read_text(encoding="utf-8")
    assert changelog.startswith("# Changelog") and "## [Unreleased]" in changelog


def test_the_ftp_claims_are_what_ftp_serves():
    from autopilot.mavlink import ftp
    protocol = page("protocol.md")
    assert "immediate NAK" not in protocol
    row = next(line for line in protocol.splitlines() if line.startswith("| FTP"))
    for path in (ftp.PARAM_FILE, *ftp.MISSION_FILES):
        assert path.rsplit("/", 1)[1] in row and path.split("/")[0] in row, path


def _pid_calls(module: str) -> set[bool]:
    """The ``on_error`` argument of every pid_update call in a flight-core module."""
    tree = ast.parse((ROOT / "autopilot" / "core" / module).read_text(encoding="utf-8"))
    return {call.args[8].value for call in ast.walk(tree) if isinstance(call, ast.Call)
            and getattr(call.func, "id", None) == "pid_update" and isinstance(call.args[8], ast.Constant)}


def test_the_pid_page_says_which_loops_differentiate_the_error():
    assert _pid_calls("attitude.py") == {True}          # the rate loops: D of the error, as AC_PID
    assert _pid_calls("poscontrol.py") == {False}       # velocity and acceleration: D of the measurement
    firmware = page("firmware.md")
    assert "the rate loops' D of the error" in firmware
    assert "the velocity and acceleration loops' D of the\nmeasurement" in firmware
    assert "P, I, D on\nmeasurement" not in firmware


def test_the_layout_names_every_tool_and_example():
    layout = page("development.md")
    for path in [*(ROOT / "tools").glob("*.py"), *(ROOT / "examples").glob("*.py")]:
        assert path.name in layout, path.name


def test_the_benchmark_page_says_what_bench_all_measures():
    """--all measures the benchmark table's figures; the sweep and the tuner time themselves."""
    tree = ast.parse((ROOT / "tools" / "bench.py").read_text(encoding="utf-8"))
    goals = next(n for n in ast.walk(tree) if isinstance(n, ast.FunctionDef) and n.name == "goals")
    called = {getattr(c.func, "id", None) for c in ast.walk(goals) if isinstance(c, ast.Call)}
    assert not called & {"sweep", "tune", "swarm"}
    text = page("benchmark.md")
    assert "`--all` measures this table only" in text and "prints every figure" not in text


def test_the_signing_claim_has_its_count():
    assert "takes no extra Python round" in page("security.md")
    wake = (ROOT / "tests" / "test_wake.py").read_text(encoding="utf-8")
    assert "def test_a_signed_link_costs_no_round" in wake
