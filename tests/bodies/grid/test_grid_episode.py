"""A 2000-tick grid episode with the paper's defaults follows the paper, tick by tick."""

import itertools

import pytest

from embodied_pet import config, runner
from embodied_pet.bodies.grid.world import NEIGHBOURS


def rows(ep):
    cols = ep.table.columns
    return [dict(zip(cols, r)) for r in ep.table.rows]


def next_to_food(ep, row):
    food = ep.body.world.food_set
    x, y = int(row["x"]), int(row["y"])
    return any((x + dx, y + dy) in food for dx, dy in NEIGHBOURS)


def test_needs_follow_the_papers_rates_tick_by_tick(grid_episode):
    rs = rows(grid_episode)
    for prev, row in itertools.pairwise(rs):
        moved = (row["x"], row["y"]) != (prev["x"], prev["y"])
        eating = next_to_food(grid_episode, row)
        hunger = min(1.0, max(0.0, prev["hunger"] + 0.01 * moved))
        hunger = max(0.0, hunger - 0.1 * eating)
        assert row["hunger"] == pytest.approx(hunger, abs=1e-9), row["tick"]
        play = prev["play"] + (-0.1 if row["activity"] == "playing" else 0.05)
        assert row["play"] == pytest.approx(min(1.0, max(0.0, play)), abs=1e-9), row["tick"]


def test_processes_switch_only_at_the_stated_thresholds(grid_episode):
    rs = rows(grid_episode)
    for prev, row in itertools.pairwise(rs):
        h, p = prev["hunger"], prev["play"]  # the arbiter decides on the needs before the tick
        if row["hunger_active"] and not prev["hunger_active"]:
            assert h > 0.7
        if prev["hunger_active"] and not row["hunger_active"]:
            assert h <= 0.0 or (h < 0.2 and p > 0.8)
        if row["play_active"] and not prev["play_active"]:
            assert p > 0.8 and h < 0.2
        if prev["play_active"] and not row["play_active"]:
            assert h > 0.7
        assert not (row["hunger_active"] and row["play_active"])


def test_both_processes_cycle_without_deadlock(grid_episode):
    ons = grid_episode.trace.of_kind("process_on")
    assert sum(e["process"] == "hunger" for e in ons) >= 10
    assert sum(e["process"] == "play" for e in ons) >= 10
    idle = longest = 0
    for row in rows(grid_episode):
        idle = 0 if row["hunger_active"] or row["play_active"] else idle + 1
        longest = max(longest, idle)
    assert longest < 60


def test_eating_happens_only_next_to_food(grid_episode):
    eating = [r for r in rows(grid_episode) if r["activity"] == "eating"]
    assert eating
    assert all(next_to_food(grid_episode, r) for r in eating)


def test_the_step_column_names_the_active_path(grid_episode):
    steps = set(grid_episode.table.column("step"))
    assert any(s.startswith("hunger/S0/S1/S2/S3:p") for s in steps)
    assert any(s.startswith("play/S4/S3:p") for s in steps)


def test_the_wall_layout_shows_conflicts_adaptations_and_their_resolution():
    cfg = config.validate({**config.defaults(), "body": "grid", "ticks": 600,
                           "grid": {**config.defaults()["grid"], "layout": "wall"}})
    ep = runner.build(cfg)
    for _ in range(cfg["ticks"]):
        runner.step(ep)
    events = ep.trace.events
    blocked = [e for e in events if e["kind"] == "conflict" and e["source"] in ("p3", "p4", "p5", "p6")]
    assert blocked, "no move was blocked by a wall"
    first = blocked[0]
    after = [e for e in events if e["tick"] >= first["tick"]]
    assert any(e["kind"] == "adaptation" for e in after)
    resolved = [e for e in after if e["kind"] == "step_done" and e["conflicts"] > 0]
    assert resolved, "no step reached its goal after a conflict"
    assert any(e["kind"] == "adaptation" and e["action"] == "assign_goal" for e in events)


def _csv(seed):
    cfg = config.validate({**config.defaults(), "body": "grid", "ticks": 400, "seed": seed})
    ep = runner.build(cfg)
    for _ in range(cfg["ticks"]):
        runner.step(ep)
    return ep.table.to_csv()


def test_one_seed_gives_an_identical_episode_and_another_seed_another():
    assert _csv(1) == _csv(1)
    assert _csv(1) != _csv(2)
