"""Process-path discovery: links by goal source, the candidates, the learned library (its tree, its
module, its episodes), the two-stage exploration on the grid, the budget and the command."""

from __future__ import annotations

from pathlib import Path

import pytest

from embodied_pet import config
from embodied_pet.bodies import registry
from embodied_pet.core.conditions import Condition
from embodied_pet.core.display import render_tree
from embodied_pet.core.outcomes import Amplitude, Change
from embodied_pet.core.pool import NeedGoal, StepPool
from embodied_pet.core.steps import Step
from embodied_pet.errors import ConfigError
from embodied_pet.learning import discovery
from embodied_pet.learning.discovery import Candidate
from embodied_pet.libraries import load_library
from embodied_pet.runner.folder import RunFolder
from embodied_pet.skills import pet
from embodied_pet.skills.pool import POOL
from embodied_pet.validate.jobs import Job, job_config, run_job

from helpers import cli, one_line

POOL_NAME = "embodied_pet.skills.pool:POOL"
PAPER_CHOICE = {"hunger": ("via", "S1"), "play": ("follow", "p9", "S3")}


def test_the_pool_links_by_goal_source_and_offers_four_candidates() -> None:
    assert discovery.links(POOL) == {"S1": ("S2",), "S2": ("S3",), "S3": ()}
    assert discovery.candidates(POOL, "hunger") == discovery.candidates(POOL, "play") == [
        Candidate("via", "S1"), Candidate("via", "S2"),
        Candidate("follow", "p7", "S3"), Candidate("follow", "p9", "S3")]


def test_the_papers_choice_rebuilds_the_papers_paths_step_for_step() -> None:
    learned = discovery.build_library(POOL_NAME, PAPER_CHOICE)
    for mine, paper in zip(learned.make_processes(), pet.LIBRARY.make_processes(), strict=True):
        tree = render_tree(mine, learned.primitives).splitlines()
        expected = render_tree(paper, pet.PRIMITIVES).splitlines()
        assert tree[0] == expected[0]  # the process, its need and activity
        assert tree[2:] == expected[2:]  # below the process step, every line is the paper's
        assert tree[1].split("  goal ")[1].split("  (")[0] == \
            expected[1].split("  goal ")[1].split("  (")[0]  # the same goal


def test_a_link_that_would_close_a_cycle_is_left_out() -> None:
    a = Step("A", Condition("p1", Amplitude(0.5)), (Condition("p2", Change(1)),))
    b = Step("B", Condition("p2", Change(1)), (Condition("p1", Amplitude(0.5)),))
    pool = StepPool("cycle", pet.PRIMITIVES, (a, b), (NeedGoal("hunger", "eating"),),
                    pet.LIBRARY.policies[:1])
    assert discovery.links(pool) == {"A": ("B",), "B": ()}
    assert discovery.linked_steps(pool)["A"].children[0].name == "B"


def test_a_link_needs_the_childs_goal_to_be_what_the_parent_expects() -> None:
    falls = Step("F", Condition("p1", Amplitude(0.5)), (Condition("p2", Change(-1)),))
    pool = StepPool("falls", pet.PRIMITIVES, (falls, POOL.steps[1]),
                    (NeedGoal("hunger", "eating"),), pet.LIBRARY.policies[:1])
    assert discovery.links(pool) == {"F": (), "S2": ()}  # S2 makes p2 1, F expects -1


EXPLORER = str(Path(__file__).parent / "libs" / "explorer_pool.py")


def test_a_step_whose_goal_is_on_a_need_is_that_needs_own_candidate() -> None:
    pool = discovery.load_pool(EXPLORER)
    assert discovery.links(pool)["S5"] == ("S3",)  # not S2: S5 expects the smell to fall
    options = discovery.options_of(pool)
    assert options["curiosity"][0] == Candidate("step", "S5")
    assert Candidate("via", "S5") not in options["hunger"] + options["play"]
    assert discovery.budget(pool, 4, 2) == 4 * 5 + (4 + 5 + 4) * 2


@pytest.mark.slow
def test_an_unseen_pool_with_three_needs_learns_a_path_for_each(tmp_path: Path) -> None:
    found = discovery.explore(EXPLORER, ["grid"], rounds=5, confirm=1, ticks=600, seed=7)
    assert set(found.chosen) == {"hunger", "curiosity", "play"}
    assert found.chosen["play"] == Candidate("follow", "p9", "S3")
    assert found.episodes_per_body() <= 50
    library = found.library()
    assert [p.name for p in library.processes] == ["hunger", "explore", "play"]
    assert library.derived_needs and library.derived_needs[0].name == "curiosity"


def test_a_pool_refuses_a_policy_for_a_need_it_lacks() -> None:
    with pytest.raises(ValueError, match="policy 'play' \\(play\\) must be one of its needs' "
                                         "processes"):
        StepPool("p", pet.PRIMITIVES, POOL.steps, (NeedGoal("hunger", "eating"),),
                 pet.LIBRARY.policies)


def test_a_budget_over_fifty_episodes_a_body_is_refused_naming_what_fits() -> None:
    with pytest.raises(ConfigError, match=r"up to 64 exploration episodes per body .* above the "
                                          r"50 allowed; e\.g\. --rounds 4 --confirm 4"):
        discovery.check_budget(POOL, 4, 6)
    assert discovery.budget(POOL, 4, 3) == 40


@pytest.fixture(scope="module")
def found() -> discovery.Discovery:
    return discovery.explore(POOL_NAME, ["grid"], rounds=4, confirm=2, ticks=800, seed=40)


@pytest.mark.slow
def test_exploring_on_the_grid_finds_the_toy_for_play_and_a_way_to_food(found) -> None:
    assert found.chosen["play"] == Candidate("follow", "p9", "S3")
    hunger = found.scores["hunger"]  # compared again: every candidate that served hunger
    assert set(hunger) == {Candidate("via", "S1"), Candidate("via", "S2"),
                           Candidate("follow", "p7", "S3")}
    assert found.chosen["hunger"] == max(hunger, key=lambda c: hunger[c]["grid"] or -1)
    stages = [t.stage for t in found.trials]
    assert stages.count("rotation") == 16 and 0 < stages.count("confirm") <= 2 * 4 * 2
    assert found.episodes_per_body() == len(found.trials) <= 50
    assert {t.seed for t in found.trials if t.stage == "rotation"} == {40, 41, 42, 43}
    assert {t.seed for t in found.trials if t.stage == "confirm"} == {44, 45}
    confirm = [t for t in found.trials if t.stage == "confirm"]
    assert all(t.chosen["play"] == found.chosen["play"] for t in confirm)  # the others at best
    chosen = [e for e in found.events if e["kind"] == "chosen"]
    assert [e["need"] for e in chosen] == ["hunger", "play"]
    assert "the only one that served it" in chosen[1]["evidence"]
    links = [e for e in found.events if e["kind"] == "link"]
    assert [(e["parent"], e["child"]) for e in links] == [("S1", "S2"), ("S2", "S3")]
    assert all(e["checked"] > 0 and e["held"] <= e["checked"] for e in links)


@pytest.mark.slow
def test_exploration_is_the_same_for_the_same_seed(found) -> None:
    again = discovery.explore(POOL_NAME, ["grid"], rounds=4, confirm=2, ticks=800, seed=40)
    assert again.events == found.events and again.chosen == found.chosen


@pytest.mark.slow
def test_the_learned_module_loads_explains_and_reruns_an_exploration_episode(
        found, tmp_path: Path) -> None:
    with RunFolder(tmp_path / "learned") as folder:
        discovery.write(found, folder)
    module = tmp_path / "learned" / "learned.py"
    library = load_library(str(module))
    res = cli("explain", "--library", str(module))
    assert res.returncode == 0 and "L1  goal play is 0  (learned: bring play to 0 following p9" \
        in res.stdout
    kept = next(t for t in found.trials if t.chosen == found.chosen)  # the pair ran together
    base = config.validate({**config.defaults(), "library": str(module)})
    kind = registry.get("grid")
    row = run_job(Job(0, "grid", "open", kept.seed,
                      job_config(base, kind, "grid", "open", kept.seed, 800)))["episode"]
    assert library.name == "learned"
    for need in ("hunger", "play"):
        assert row[f"{need}.efficiency"] == kept.efficiency[need]
    text = (tmp_path / "learned" / "discovery.md").read_text()
    assert "| follow p9 through S3 |" in text and "S2 chosen under S1" in text


@pytest.mark.slow
def test_a_need_no_candidate_served_is_an_error_and_no_library(tmp_path: Path) -> None:
    """One round pairs each candidate with itself: only following p9 plays, and it never eats."""
    out = tmp_path / "o"
    res = cli("learn", "--bodies", "grid", "--rounds", "1", "--confirm", "0", "--ticks", "300",
              "--out", str(out))
    assert res.returncode == 2 and "no candidate served hunger on every body (grid)" \
        in one_line(res)
    assert not out.exists()


def test_the_rotation_pairs_every_candidate_of_one_need_with_every_one_of_the_other() -> None:
    trials = discovery.rotation(POOL, ["grid"], 4, 7)
    pairs = [(t.chosen["hunger"], t.chosen["play"]) for t in trials]
    options = discovery.candidates(POOL, "hunger")
    assert sorted(pairs) == sorted((h, p) for h in options for p in options)
    assert [t.seed for t in trials] == [7] * 4 + [8] * 4 + [9] * 4 + [10] * 4


def _trial(hunger: Candidate, efficiency: float | None, body: str = "grid") -> discovery.Trial:
    return discovery.Trial("rotation", body, 0, {"hunger": hunger, "play": hunger},
                           {"hunger": efficiency, "play": None})


def test_an_episode_whose_process_never_ran_is_no_evidence_for_its_candidate() -> None:
    via_s1, via_s2 = Candidate("via", "S1"), Candidate("via", "S2")
    trials = [_trial(via_s1, None), _trial(via_s1, 0.3), _trial(via_s2, 0.2), _trial(via_s2, None)]
    table = discovery._scores(trials, "hunger", [via_s1, via_s2], ["grid"])
    assert table == {via_s1: {"grid": 0.3}, via_s2: {"grid": 0.2}}  # not 0.15 and 0.1
    assert discovery._best(table, [via_s2, via_s1]) == via_s1
    never = {via_s1: {"grid": None, "mujoco": 0.5}, via_s2: {"grid": 0.1, "mujoco": 0.1}}
    assert discovery._best(never, [via_s1, via_s2]) == via_s2  # it must work on every body


def test_a_learned_module_naming_no_candidate_of_its_pool_is_refused() -> None:
    with pytest.raises(ConfigError, match=r"\('walk', 'S1'\) for hunger is not a candidate"):
        discovery.build_library(POOL_NAME, {"hunger": ("walk", "S1"), "play": ("via", "S1")})
    with pytest.raises(ConfigError, match="no process step for need 'play'"):
        discovery.build_library(POOL_NAME, {"hunger": ("via", "S1")})


def test_learn_refuses_bad_input_in_one_line_before_any_episode(tmp_path: Path) -> None:
    out = tmp_path / "o"
    res = cli("learn", "--rounds", "9", "--out", str(out))
    assert res.returncode == 2 and "above the 50 allowed" in one_line(res)
    res = cli("learn", "--rounds", "0", "--out", str(out))
    assert res.returncode == 2 and "--rounds must be at least 1" in one_line(res)
    res = cli("learn", "--pool", "embodied_pet.skills.pet:LIBRARY", "--out", str(out))
    assert res.returncode == 2 and "not a StepPool" in one_line(res)
    res = cli("learn", "--bodies", "grid,nobody", "--out", str(out))
    assert res.returncode == 2 and "nobody" in one_line(res)
    assert not out.exists()


@pytest.mark.slow
def test_learn_writes_the_library_its_evidence_and_its_figure(tmp_path: Path) -> None:
    out = tmp_path / "learned"
    res = cli("learn", "--bodies", "grid,grid", "--rounds", "4", "--confirm", "0", "--ticks",
              "300", "--out", str(out))  # a body named twice is explored once
    assert res.returncode == 0, res.stderr
    assert "16 exploration episodes of 300 ticks per body (grid)" in res.stdout
    assert {p.name for p in out.iterdir()} >= {"learned.py", "discovery.md", "discovery.jsonl",
                                               "discovery.png"}
