"""One generated section of a documentation page between two markers (the parameter, compatibility and
benchmark tables)."""

from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def render(text: str, begin: str, end: str, body: str) -> str:
    if begin not in text or end not in text:
        raise SystemExit(f"the page lacks the {begin} / {end} markers")
    head, rest = text.split(begin, 1)
    _, tail = rest.split(end, 1)
    return f"{head}{begin}\n{body}\n{end}{tail}"


def write_or_check(path: Path, begin: str, end: str, body: str, check: bool, what: str, tool: str) -> int:
    """Rewrite the section of ``path``, or (``check``) return 1 if it is out of date."""
    current = path.read_text(encoding="utf-8")
    wanted = render(current, begin, end, body)
    if check:
        if wanted != current:
            print(f"{path.relative_to(ROOT)}: the {what} is out of date: run python tools/{tool}", file=sys.stderr)
            return 1
        return 0
    path.write_text(wanted, encoding="utf-8")
    return 0
