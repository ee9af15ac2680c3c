"""One generated section of README.md between two markers (the parameter and compatibility tables)."""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def render(readme: str, begin: str, end: str, body: str) -> str:
    if begin not in readme or end not in readme:
        raise SystemExit(f"README.md lacks the {begin} / {end} markers")
    head, rest = readme.split(begin, 1)
    _, tail = rest.split(end, 1)
    return f"{head}{begin}\n{body}\n{end}{tail}"


def write_or_check(begin: str, end: str, body: str, check: bool, what: str, tool: str) -> int:
    """Rewrite the section, or (``check``) return 1 if README.md is out of date."""
    path = ROOT / "README.md"
    current = path.read_text()
    wanted = render(current, begin, end, body)
    if check:
        if wanted != current:
            print(f"README.md {what} is out of date: run python tools/{tool}", file=sys.stderr)
            return 1
        return 0
    path.write_text(wanted)
    return 0
