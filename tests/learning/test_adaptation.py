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
    events += [_check(t, 1) for t in range(20, 60)]  # now 12 of 54: under a quarter
    events.insert(-40, {"tick": 19, "kind": "step_entered", **s1, "goal": "p1 is 0.5"})
    events.append({"tick": 61, "kind": "step_done", **s1, "goal": "p1 is 0.5"})
    assert A.recurring_conflicts(_memory(tmp_path / "c", events)) == []


def test_the_step_that_realises_the_broken_condition_is_added_under_the_step_lacking_it(
        tmp_path: Path) -> None:
    recurring = [A.Recurring("grid", "S1", "p2 is 1", "0", 50, 60, 2),
                 A.Recurring("grid", "S0", "p1 is 0.5", "S1 failed", 20, 20, 2)]
    additions = A.repairs(load_library(UNLINKED), recurring, linked_steps(load_pool(POOL)))
    assert [(a.parent, a.child, a.source) for a in additions] == [("S1", "S2", "pool")]
    assert A.repairs(pet.LIBRARY, recurring, linked_steps(load_pool(POOL))) == []  # S1 has S2
    again = [recurring[0], A.Recurring("mujoco", "S1", "p2 is 1", "-1", 30, 60, 1)]
    assert len(A.repairs(load_library(UNLINKED), again, linked_steps(load_pool(POOL)))) == 1


def test_a_step_is_never_added_under_itself_and_a_child_already_there_is_not_doubled() -> None:
    """S1 also expects its own goal, p1 is 0.5 (planted): the only steps realising it are S1
    itself and the pool's S1, both refused (a step of the same name would be a cycle); its
    p2 is 1 gets the pool's S2. S4's broken p8 is its child S3's failing: nothing is added."""
    from embodied_pet.core.conditions import Condition
    from embodied_pet.core.library import ProcessSpec, StepLibrary
    from embodied_pet.core.outcomes import Amplitude, Change

    s1 = pet.S1.with_children(())
    s1 = type(s1)("S1", s1.goal, (Condition("p2", Change(1)), Condition("p1", Amplitude(0.5))))
    s0 = pet.S0.with_children((s1,))
    lib = StepLibrary("planted", pet.PRIMITIVES,
                      (ProcessSpec("hunger", "hunger", (s0,), "eating"),
                       ProcessSpec("play", "play", pet.PLAY_PATH, "playing")),
                      pet.LIBRARY.policies)
    recurring = [A.Recurring("grid", "S1", "p1 is 0.5", "0.3", 40, 50, 2),
                 A.Recurring("grid", "S1", "p2 is 1", "0", 30, 50, 2)]
    additions = A.repairs(lib, recurring, linked_steps(load_pool(POOL)))
    assert [(a.parent, a.child, a.source) for a in additions] == [("S1", "S2", "pool")]
    with_s3 = [A.Recurring("grid", "S4", "p8 is matches(p9)", "S3 failed", 40, 50, 2)]
    assert A.repairs(pet.LIBRARY, with_s3, {}) == []  # S4 has S3: the child's failing


def test_the_adapted_library_is_the_papers_when_s2_returns_under_s1() -> None:
    adapted = A.adapted_library(UNLINKED, [("S1", "S2", "pool")], pool_name=POOL)
    for mine, paper in zip(adapted.make_processes(), pet.LIBRARY.make_processes(), strict=True):
        assert render_tree(mine, adapted.primitives) == render_tree(paper, pet.PRIMITIVES)
    with pytest.raises(ConfigError, match="no step 'S9' in the pool"):
        A.adapted_library(UNLINKED, [("S1", "S9", "pool")], pool_name=POOL)
    with pytest.raises(ConfigError, match="no step 'S2' in the library"):
        A.adapted_library(UNLINKED, [("S1", "S2", "library")], pool_name=POOL)
    with pytest.raises(ConfigError, match="'S7', which is not a step of unlinked-s1"):
        A.adapted_library(UNLINKED, [("S7", "S2", "pool")], pool_name=POOL)
    with pytest.raises(ConfigError, match="cannot rebuild S1 with its new children"):
        A.adapted_library(UNLINKED, [("S1", "S3", "pool")], pool_name=POOL)  # p8: no anticipation


def test_the_adapted_module_and_report_name_what_was_added_and_why() -> None:
    conflict = A.Recurring("grid", "S1", "p2 is 1", "0", 50, 60, 2)
    other = A.Recurring("grid", "S1", "p2 is 1", "-1", 12, 60, 2)  # the same repair covers it
    addition = A.Addition("S1", "S2", conflict, "pool")
    module = A.adapted_module(UNLINKED, POOL, [addition], [conflict, other])
    assert "[('S1', 'S2', 'pool')], pool_name='embodied_pet.skills.pool:POOL'" in module
    assert "S1: p2 is 1 broke with 0 in 50 of 60 checks" in module
    md = A.markdown(UNLINKED, [conflict, other], [addition])
    assert md.count("| S2 under S1 |") == 2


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
