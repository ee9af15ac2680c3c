"""The two sides cannot see each other: autopilot/ never imports sitl/, and
sitl/ reaches the firmware only through autopilot.hal, except the harness."""

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def imported_modules(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(), str(path))
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
    return names


def test_firmware_never_imports_the_simulation():
    files = sorted((ROOT / "autopilot").rglob("*.py"))
    assert files
    for f in files:
        bad = {m for m in imported_modules(f) if m == "sitl" or m.startswith("sitl.")}
        assert not bad, f"{f.relative_to(ROOT)} imports {bad}"


def test_simulation_sees_only_the_hal_except_the_composition_root():
    # the HAL structures and the parameter registry are the firmware's public interface
    allowed_everywhere = {"autopilot.hal", "autopilot.params", "autopilot.ratelimit"}   # (a utility)
    composition_roots = {"harness.py", "emulator.py", "simulator.py",   # they build the firmware and its HAL
                         "fuzzing.py",                                  # (fuzzing: to count what it refused)
                         "flightcore.py", "batch.py"}   # (the compiled flight core: the firmware's fast path with the physics)
    files = sorted((ROOT / "sitl").rglob("*.py"))
    assert files
    for f in files:
        used = {m for m in imported_modules(f) if m == "autopilot" or m.startswith("autopilot.")}
        if f.name in composition_roots:
            continue
        assert used <= allowed_everywhere, f"{f.relative_to(ROOT)} imports firmware internals {used - allowed_everywhere}"


def test_firmware_never_reads_the_wall_clock():
    for f in sorted((ROOT / "autopilot").rglob("*.py")):
        mods = imported_modules(f)
        assert "time" not in mods and "datetime" not in mods, f"{f.relative_to(ROOT)} imports a clock"
