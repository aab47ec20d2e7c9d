"""The README's stated figures, made by one script so that they cannot drift.

Each block of the README between ``<!-- figure:NAME -->`` and ``<!-- /figure -->`` is written
here: from the code itself (``bodies``: the registry; ``paper_pet_criteria``: the criteria
file), or from a measurement recorded in ``docs/figures.json`` (``policies``: the policy table;
``paper_pet``: the paper's pet over rooms and seeds), which ``--measure`` runs again.

Usage: python scripts/readme_figures.py [--measure NAME ...] [--check]

``--check`` changes nothing and exits 1 when a README block is not what this script writes
(``tests/test_readme.py`` runs it).
"""

from __future__ import annotations

import argparse
import json
import os
import re
import sys
import tomllib
from collections.abc import Callable
from pathlib import Path
from typing import Any

os.environ.setdefault("MUJOCO_GL", "egl")  # before mujoco is imported: headless

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
MEASURED = ROOT / "docs" / "figures.json"
CRITERIA = ROOT / "criteria" / "paper_pet.toml"
BLOCK = re.compile(r"(<!-- figure:(\w+) -->\n).*?(<!-- /figure -->)", re.DOTALL)

POLICY_SWEEP: dict[str, Any] = {"seeds": [0, 1, 2], "ticks": 2000}
PAPER_SWEEP: dict[str, Any] = {"rooms": ["default", "small", "three_docks", "blocked"],
                               "seeds": list(range(16)), "ticks": 2000}


# -- from the code ---------------------------------------------------------------------------
def bodies() -> str:
    """The registered bodies: name, what it is, rooms, cameras, faults."""
    from embodied_pet.bodies import registry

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


def paper_pet_criteria() -> str:
    """What criteria/paper_pet.toml requires, scope by scope (over the default criteria)."""
    data = tomllib.loads(CRITERIA.read_text())
    lines = ["| scope | requires |", "|---|---|"]

    def scope(name: str, rules: dict[str, Any]) -> None:
        said = [f"`{m} {r}`" for m, r in rules.items() if isinstance(r, str)]
        if said:
            lines.append(f"| {name} | {', '.join(said)} |")
        for room, sub in rules.get("rooms", {}).items():
            scope(f"{name}, room {room}", sub)

    for table, rules in data.items():
        if isinstance(rules, dict):
            scope("every episode" if table == "all" else table, rules)
    return "\n".join(lines)


# -- measured --------------------------------------------------------------------------------
def measure_policies() -> dict[str, Any]:
    """The structural and a random policy on both bodies (scripts/compare_policies.py)."""
    from embodied_pet.envs.policy_table import on_thresholds, play_policies, table
    from embodied_pet.envs.task import task_config

    out = {}
    for body in ("mujoco", "grid"):
        cfg = task_config(body=body, ticks=POLICY_SWEEP["ticks"])
        episodes = play_policies(["structural", "random"], body, POLICY_SWEEP["seeds"],
                                 POLICY_SWEEP["ticks"])
        rows = table(episodes, on_thresholds(cfg)).splitlines()
        out[body] = [rows[0]] + [r for r in rows[1:] if " mean " in r]
    return {"sweep": POLICY_SWEEP, "tables": out}


def measure_paper_pet() -> dict[str, Any]:
    """The paper's pet under criteria/paper_pet.toml: per body and room, over the seeds."""
    from embodied_pet.validate import validate

    report = validate(bodies=("grid", "mujoco"), rooms=PAPER_SWEEP["rooms"],
                      seeds=PAPER_SWEEP["seeds"], ticks=PAPER_SWEEP["ticks"],
                      criteria=CRITERIA)
    groups: dict[str, list[dict[str, Any]]] = {}
    for row in report.episodes:
        groups.setdefault(f"{row['body']} {row['room']}", []).append(row)

    def stats(rows: list[dict[str, Any]], metric: str) -> list[float]:
        values = sorted(r[metric] for r in rows if isinstance(r.get(metric), (int, float)))
        return [round(values[0], 3), round(values[len(values) // 2], 3), round(values[-1], 3)]

    metrics = ("play.efficiency", "hunger.efficiency", "hunger.max", "longest_idle",
               "hunger.activations", "play.activations")
    return {"sweep": PAPER_SWEEP, "passed": report.passed, "failures": len(report.failures),
            "groups": {g: {m: stats(rows, m) for m in metrics} for g, rows in groups.items()}}


def policies() -> str:
    """The policy table as measured (mean over the seeds)."""
    m = _measured("policies")
    sweep = m["sweep"]
    lines = []
    for body, rows in m["tables"].items():
        lines.append(f"{body} pet, seeds {sweep['seeds'][0]}-{sweep['seeds'][-1]}, up to "
                     f"{sweep['ticks']} ticks (the mean over the seeds)")
        lines += rows
    return "```\n" + "\n".join(lines) + "\n```"


def paper_pet() -> str:
    """The paper's pet over rooms and seeds: min / median / max per metric."""
    m = _measured("paper_pet")
    sweep = m["sweep"]
    metrics = list(next(iter(m["groups"].values())))
    verdict = ("every criterion holds on every episode" if m["passed"]
               else f"{m['failures']} criteria broken")
    intro = (f"Measured on seeds {sweep['seeds'][0]}-{sweep['seeds'][-1]}, {sweep['ticks']} "
             f"ticks (min / median / max over the seeds; {verdict}):")
    lines = [intro, "", "| body, room | " + " | ".join(metrics) + " |",
             "|---|" + "---|" * len(metrics)]
    for group, values in m["groups"].items():
        lines.append(f"| {group} | " + " | ".join(
            " / ".join(f"{v:g}" for v in values[k]) for k in metrics) + " |")
    return "\n".join(lines)


def _measured(name: str) -> dict[str, Any]:
    data = json.loads(MEASURED.read_text()) if MEASURED.exists() else {}
    if name not in data:
        raise SystemExit(f"readme_figures: {MEASURED} has no {name!r}: run "
                         f"python scripts/readme_figures.py --measure {name}")
    return data[name]  # type: ignore[no-any-return]


FIGURES: dict[str, Callable[[], str]] = {"bodies": bodies, "paper_pet_criteria": paper_pet_criteria,
                                         "policies": policies, "paper_pet": paper_pet}
MEASURES: dict[str, Callable[[], dict[str, Any]]] = {"policies": measure_policies,
                                                     "paper_pet": measure_paper_pet}


def rewritten(text: str) -> str:
    """``text`` with every figure block made anew."""
    def block(m: re.Match[str]) -> str:
        name = m.group(2)
        if name not in FIGURES:
            raise SystemExit(f"readme_figures: README.md names an unknown figure {name!r}; "
                             f"figures: {sorted(FIGURES)}")
        return f"{m.group(1)}{FIGURES[name]()}\n{m.group(3)}"

    return BLOCK.sub(block, text)


def _write(path: Path, text: str) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    tmp.replace(path)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--measure", nargs="+", default=[], choices=sorted(MEASURES),
                    help="measure these figures again (minutes) into docs/figures.json")
    ap.add_argument("--check", action="store_true", help="exit 1 if the README is stale")
    args = ap.parse_args()
    if args.measure and args.check:
        ap.error("--check changes nothing; --measure records new figures: give one of them")
    if args.measure:
        data = json.loads(MEASURED.read_text()) if MEASURED.exists() else {}
        for name in args.measure:
            data[name] = MEASURES[name]()
        _write(MEASURED, json.dumps(data, indent=2, sort_keys=True) + "\n")
    text = README.read_text()
    new = rewritten(text)
    if args.check:
        if new != text:
            print("README.md's figures are not what scripts/readme_figures.py writes: run it",
                  file=sys.stderr)
            return 1
        return 0
    if new != text:
        _write(README, new)
    return 0


if __name__ == "__main__":
    sys.exit(main())
