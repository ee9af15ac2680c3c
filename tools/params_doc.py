#!/usr/bin/env python3
"""Generate the README's parameter table from params/*.yaml (the registry's own metadata).

    python tools/params_doc.py           # rewrite the table in README.md
    python tools/params_doc.py --check   # exit 1 if README.md is out of date (the test suite runs this)
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from autopilot.params import ParameterRegistry  # noqa: E402

BEGIN, END = "<!-- params:begin -->", "<!-- params:end -->"


def _fmt(v) -> str:
    return f"{v:g}" if isinstance(v, float) else str(v)


def table() -> str:
    reg = ParameterRegistry.from_defaults()
    lines = ["| Name | Type | Default | Range | Unit | Description |", "|---|---|---|---|---|---|"]
    for name in reg.names():
        s = reg.spec(name)
        desc = s.description.replace("|", "/")
        lines.append(f"| `{name}` | {s.type} | {_fmt(s.default)} | {_fmt(s.min)} .. {_fmt(s.max)} | {s.unit} | {desc} |")
    return "\n".join(lines)


def render(readme: str) -> str:
    if BEGIN not in readme or END not in readme:
        raise SystemExit(f"README.md lacks the {BEGIN} / {END} markers")
    head, rest = readme.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    return f"{head}{BEGIN}\n{table()}\n{END}{tail}"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="only check that README.md is up to date")
    args = ap.parse_args(argv)
    path = ROOT / "README.md"
    current = path.read_text()
    wanted = render(current)
    if args.check:
        if wanted != current:
            print("README.md parameter table is out of date: run python tools/params_doc.py", file=sys.stderr)
            return 1
        return 0
    path.write_text(wanted)
    return 0


if __name__ == "__main__":
    sys.exit(main())
