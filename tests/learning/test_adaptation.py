"""Adaptation with new knowledge: recurring conflicts counted once each, the step that realises
them added under the step that lacks it, the adapted library's tree, and one case end to end where
the addition removes the recurring conflict."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from embodied_pet import config, runner
from embodied_pet.core.display import render_tree
from embodied_pet.errors import ConfigError
from embodied_pet.learning import Memory
from embodied_pet.learning import adaptation as A
from embodied_pet.learning.discovery import linked_steps, load_pool
from embodied_pet.libraries import load_library
from embodied_pet.skills import pet

from helpers import cli

UNLINKED = str(Path(__file__).parent / "libs" / "unlinked_s1.py")
POOL = "embodied_pet.skills.pool:POOL"


def _memory(tmp_path: Path, events: list[dict]) -> Memory:
    folder = tmp_path / "r"
    folder.mkdir(parents=True)
    (folder / "config.json").write_text(json.dumps({"config": {
        "body": "grid", "library": f"{UNLINKED}:LIBRARY"}, "seed": 0}))
    (folder / "trace.jsonl").write_text("".join(json.dumps(e) + "\n" for e in events))
    return Memory.from_folders([folder])


def _check(tick: int, observed: int) -> dict:
    return {"tick": tick, "kind": "anticipation", "process": "hunger", "path": "hunger/S0/S1",
            "step": "S1", "source": "p2", "condition": "p2 is 1", "expected": 1,
            "observed": observed, "matched": observed == 1}


def test_a_conflict_recurs_by_its_outcome_and_counts_once_whatever_the_runs_above(
        tmp_path: Path) -> None:
    s0 = {"process": "hunger", "path": "hunger/S0", "step": "S0"}
    s1 = {"process": "hunger", "path": "hunger/S0/S1", "step": "S1"}
    events = [{"tick": 0, "kind": "step_entered", **s0, "goal": "hunger is 0"},
              {"tick": 0, "kind": "step_entered", **s1, "goal": "p1 is 0.5"}]
    events += [_check(t, 0) for t in range(1, 13)] + [_check(13, -1), _check(14, 1)]
    events += [{"tick": 15, "kind": "step_failed", **s1, "goal": "p1 is 0.5"},
               {"tick": 15, "kind": "step_failed", **s0, "goal": "hunger is 0"}]
    recurring = A.recurring_conflicts(_memory(tmp_path, events))
    assert [(r.step, r.condition, r.observed, r.count, r.checks) for r in recurring] == [
        ("S1", "p2 is 1", "0", 12, 14)]  # -1 once is no recurrence; S0's run does not count
    assert A.recurring_conflicts(_memory(tmp_path / "b", events), min_count=13) == []


def test_the_step_that_realises_the_broken_condition_is_added_under_the_step_lacking_it(
        tmp_path: Path) -> None:
    recurring = [A.Recurring("grid", "S1", "p2 is 1", "0", 50, 60, 2),
                 A.Recurring("grid", "S0", "p1 is 0.5", "S1 failed", 20, 20, 2)]
    additions = A.repairs(load_library(UNLINKED), recurring, linked_steps(load_pool(POOL)))
    assert [(a.parent, a.child, a.source) for a in additions] == [("S1", "S2", "pool")]
    assert A.repairs(pet.LIBRARY, recurring, linked_steps(load_pool(POOL))) == []  # S1 has S2


def test_the_adapted_library_is_the_papers_when_s2_returns_under_s1() -> None:
    adapted = A.adapted_library(UNLINKED, [("S1", "S2")], pool_name=POOL)
    for mine, paper in zip(adapted.make_processes(), pet.LIBRARY.make_processes(), strict=True):
        assert render_tree(mine, adapted.primitives) == render_tree(paper, pet.PRIMITIVES)
    with pytest.raises(ConfigError, match="no step 'S9'"):
        A.adapted_library(UNLINKED, [("S1", "S9")], pool_name=POOL)


@pytest.mark.slow
def test_adapting_removes_the_recurring_conflict(tmp_path: Path) -> None:
    def runs(library: str, where: Path) -> Path:
        for seed in (0, 1):
            cfg = config.validate({**config.defaults(), "body": "grid", "seed": seed,
                                   "ticks": 600, "library": library,
                                   "record": {"video": False, "rerun": False, "figures": False}})
            runner.run(cfg, where / f"grid-{seed}")
        return where

    before = runs(UNLINKED, tmp_path / "before")
    res = cli("adapt", str(before), "--out", str(tmp_path / "adapted"))
    assert res.returncode == 0, res.stderr
    assert "S2 added under S1 (from the pool)" in res.stdout
    after = runs(str(tmp_path / "adapted" / "adapted.py"), tmp_path / "after")

    def broke(memory: Memory) -> tuple[int, int]:
        checks = [c for r in memory.runs for c in r.checks
                  if c.by == r.step == "S1" and c.condition == "p2 is 1"]
        return sum(not c.held for c in checks), len(checks)

    assert broke(Memory.from_folders([before]))[0] > 500
    failed, checked = broke(Memory.from_folders([after]))
    assert checked > 0 and failed <= 0.05 * checked
    assert A.recurring_conflicts(Memory.from_folders([after])) == []
