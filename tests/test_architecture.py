"""The two sides cannot see each other: autopilot/ never imports sitl/, and
sitl/ reaches the firmware only through autopilot.hal, except the harness.  Inside the
firmware, layers import one way: the flight modes and the firmware's core never import the
link layer (autopilot/mavlink/), the link layer never imports the firmware (it sees the
vehicle through autopilot.interfaces), and no module imports itself round a cycle -- counting
imports inside functions and under TYPE_CHECKING."""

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
    allowed_everywhere = {"autopilot.hal", "autopilot.params", "autopilot.ratelimit", "autopilot.rotation",
                          "autopilot.geo", "autopilot.geomag", "autopilot.atmosphere",    # (utilities both sides share, as AP_Declination)
                          "autopilot.layout"}       # (the named layouts of both sides' flat arrays)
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


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def import_graph() -> dict[str, set[str]]:
    """Module -> the project modules it imports anywhere in it (``from pkg import mod`` counts as pkg.mod)."""
    modules = {_module_name(p): p for d in ("autopilot", "sitl") for p in (ROOT / d).rglob("*.py")}
    graph = {}
    for name, path in modules.items():
        deps = set()
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                deps.update(a.name for a in node.names if a.name in modules)
            elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
                for a in node.names:
                    sub = f"{node.module}.{a.name}"
                    if sub in modules:
                        deps.add(sub)
                    elif node.module in modules:
                        deps.add(node.module)
        deps.discard(name)
        graph[name] = deps
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan's algorithm, iterative)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found = []
    for root in graph:
        if root in index:
            continue
        work = [(root, iter(sorted(graph[root])))]
        index[root] = low[root] = len(index)
        stack.append(root)
        on_stack.add(root)
        while work:
            v, children = work[-1]
            for w in children:
                if w not in index:
                    index[w] = low[w] = len(index)
                    stack.append(w)
                    on_stack.add(w)
                    work.append((w, iter(sorted(graph[w]))))
                    break
                if w in on_stack:
                    low[v] = min(low[v], index[w])
            else:
                work.pop()
                if work:
                    low[work[-1][0]] = min(low[work[-1][0]], low[v])
                if low[v] == index[v]:
                    component = []
                    while True:
                        w = stack.pop()
                        on_stack.discard(w)
                        component.append(w)
                        if w == v:
                            break
                    if len(component) > 1:
                        found.append(sorted(component))
    return found


def test_the_cycle_finder_finds_a_cycle():
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert cycles({"a": {"b"}, "b": set()}) == []


def test_no_import_cycles():
    assert cycles(import_graph()) == []


def test_layers_import_one_way():
    graph = import_graph()
    link = {m for m in graph if m.startswith("autopilot.mavlink")}
    # the vehicle layer: the firmware and the Copter class's files (autopilot/copter/), which compose the rest
    vehicle = {m for m in graph if m == "autopilot.firmware" or m.startswith("autopilot.copter")}
    assert len(vehicle) > 5
    for module, deps in graph.items():
        if module.startswith("autopilot.") and module not in link and module not in vehicle:
            # the modes and the firmware's core: never the link layer, never the vehicle layer that composes them
            bad = {d for d in deps if d in link or d in vehicle}
            assert not bad, f"{module} imports {bad}"
        if module in link:
            bad = deps & vehicle
            assert not bad, f"{module} imports the vehicle layer {bad} (use autopilot.interfaces)"
        if module in vehicle and module != "autopilot.firmware":
            assert "autopilot.firmware" not in deps, f"{module} imports the firmware (use autopilot.copter.vehicle)"


def test_the_firmware_is_the_vehicle_the_link_layer_is_typed_against():
    # structural: every member the protocols declare exists on a real firmware (mypy checks the types)
    from autopilot.firmware import Firmware
    from autopilot.interfaces import Vehicle
    from autopilot.logger import LoggedVehicle

    fw = Firmware()
    for protocol in (Vehicle, LoggedVehicle):
        members = {n for klass in protocol.__mro__ if klass.__module__.startswith("autopilot")
                   for n in vars(klass) if not n.startswith("_")}
        assert members, protocol
        missing = [n for n in sorted(members) if not hasattr(fw, n)]
        assert not missing, f"{protocol.__name__}: the firmware has no {missing}"


def test_every_layout_constant_names_its_field():
    """Each flat array is declared once, by name (autopilot.layout.Layout): the module constant of every field
    holds that field's offset, so no offset is typed by hand or drifts from its declaration."""
    import importlib

    from autopilot.layout import Layout

    modules = ["autopilot.hal", "autopilot.core.layout", "sitl.world.dynamics", "sitl.world.sensorkernel",
               "sitl.core.flightcore"]
    seen = 0
    for name in modules:
        module = importlib.import_module(name)
        layouts = [v for v in vars(module).values() if isinstance(v, Layout)]
        assert layouts, f"{name} declares no layout"
        for layout in layouts:
            for field, (offset, _width) in layout.fields.items():
                assert getattr(module, field, None) == offset, f"{name}.{field} is not the offset of {layout.what}'s {field}"
                seen += 1
            assert sum(w for _, w in layout.fields.values()) == layout.size
    assert seen > 300
