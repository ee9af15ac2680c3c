#!/usr/bin/env python3
"""Generate the parameter reference page (docs/parameters.md) from params/*.yaml (the registry's own metadata).

    python tools/params_doc.py           # rewrite the table in docs/parameters.md
    python tools/params_doc.py --check   # exit 1 if the page is out of date (the test suite runs this)
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from readme_section import write_or_check  # noqa: E402

from autopilot.params import ParameterRegistry  # noqa: E402

PAGE = ROOT / "docs" / "parameters.md"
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


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="only check that the page is up to date")
    args = ap.parse_args(argv)
    return write_or_check(PAGE, BEGIN, END, table(), args.check, "parameter table", "params_doc.py")


if __name__ == "__main__":
    sys.exit(main())
