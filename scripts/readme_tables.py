"""Rewrite the README's table of bodies from the registry (between its ``bodies`` markers).

Usage: python scripts/readme_tables.py [--check]

``--check`` changes nothing and exits 1 when the README's table is not the registry's
(``tests/test_readme.py`` runs it), so the table cannot drift from the bodies that exist.
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

from embodied_pet.bodies import registry

README = Path(__file__).resolve().parents[1] / "README.md"
BEGIN, END = "<!-- bodies: made by scripts/readme_tables.py -->", "<!-- /bodies -->"


def bodies_table() -> str:
    """The Markdown table of the registered bodies: name, what it is, rooms, cameras, faults."""
    def code(items: tuple[str, ...]) -> str:
        return ", ".join(f"`{i}`" for i in items) if items else "none"

    header = ("| `--body` | what it is | rooms (`--room`; the first is `default`) | cameras "
              "(`--camera`) | faults (`--fault`) |")
    rows = [header, "|---|---|---|---|---|"]
    for kind in registry.kinds():
        rooms = (kind.default_room, *(r for r in kind.rooms if r != kind.default_room))
        rows.append(f"| `{kind.name}` | {kind.summary} | {code(rooms)} | {code(kind.cameras)} | "
                    f"{code(kind.faults)} |")
    return "\n".join(rows)


def rewritten(text: str) -> str:
    """``text`` with the table between the markers made anew."""
    pattern = re.compile(re.escape(BEGIN) + r".*?" + re.escape(END), re.DOTALL)
    if not pattern.search(text):
        raise SystemExit(f"readme_tables: {README} has no {BEGIN} ... {END} block")
    return pattern.sub(lambda _: f"{BEGIN}\n{bodies_table()}\n{END}", text)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="exit 1 if the README is stale")
    args = ap.parse_args()
    text = README.read_text()
    new = rewritten(text)
    if args.check:
        if new != text:
            print("README.md's table of bodies is not the registry's: run "
                  "python scripts/readme_tables.py", file=sys.stderr)
            return 1
        return 0
    if new != text:
        tmp = README.with_suffix(".md.tmp")
        tmp.write_text(new)
        tmp.replace(README)
    return 0


if __name__ == "__main__":
    sys.exit(main())
