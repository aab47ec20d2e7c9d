"""Specification of MuJoCo episodes: a 2000-tick default episode, the blocked path, other rooms.

One full default episode is shared by the module (it takes most of this file's time); the
blocked-path scenario runs for a few hundred ticks.
"""

from __future__ import annotations

import math
import os

os.environ.setdefault("MUJOCO_GL", "egl")

import itertools
from collections import Counter

import pytest

from embodied_pet import config, runner
from embodied_pet.skills import pet

MOTORS = ("p3", "p4", "p5", "p6")
NOSES = ((0.09, 0.05), (0.09, -0.05), (0.13, 0.0))  # the nose sites in the pet's frame (pet.xml)


def _episode(ticks: int, room: str = "default", seed: int = 0, **mujoco) -> runner.Episode:
    cfg = config.validate({**config.defaults(), "ticks": ticks, "seed": seed,
                           "mujoco": {**config.defaults()["mujoco"], "room": room, **mujoco}})
    ep = runner.build(cfg)
    for _ in range(ticks):
        runner.step(ep)
    return ep


def _rows(ep: runner.Episode) -> list[dict]:
    return [dict(zip(ep.table.columns, row)) for row in ep.table.rows]


def _docked(ep: runner.Episode, row: dict) -> bool:
    """Whether every nose site of the pet in ``row`` lies in a dock's charging zone."""
    x, y, hx, hy = row["x"], row["y"], row["heading_x"], row["heading_y"]
    radius = ep.body.physics.dock_radius + 1e-3
    for nx, ny in NOSES:
        px, py = x + nx * hx - ny * hy, y + nx * hy + ny * hx
        if not any(math.hypot(px - dx, py - dy) <= radius for dx, dy in ep.body.spec.docks):
            return False
    return True


@pytest.fixture(scope="module")
def default_episode() -> runner.Episode:
    return _episode(2000)


# -- the default episode ---------------------------------------------------------------------

def test_each_process_turns_on_at_least_five_times(default_episode: runner.Episode) -> None:
    ons = [e["process"] for e in default_episode.trace.of_kind("process_on")]
    assert ons.count("hunger") >= 5 and ons.count("play") >= 5


def test_hunger_never_exceeds_0_9(default_episode: runner.Episode) -> None:
    assert max(default_episode.table.column("hunger")) <= 0.9


def test_the_pet_eats_only_when_docked(default_episode: runner.Episode) -> None:
    rows = _rows(default_episode)
    eating = [r for r in rows if r["activity"] == "eating"]
    assert len(eating) > 20
    assert all(_docked(default_episode, r) for r in eating)
    for before, row in itertools.pairwise(rows):
        if row["hunger"] < before["hunger"] - 1e-9:  # charged: only in a dock's zone
            assert _docked(default_episode, row), row["tick"]


def _efficiency(ep: runner.Episode) -> float:
    """Playing ticks over the ticks the play process is active."""
    rows = _rows(ep)
    active = [r for r in rows if r["play_active"]]
    return sum(r["activity"] == "playing" for r in active) / len(active)


def test_the_pet_plays_on_most_ticks_its_play_process_is_active(
        default_episode: runner.Episode) -> None:
    assert _efficiency(default_episode) >= 0.6


def test_the_ball_is_rarely_in_a_corner(default_episode: runner.Episode) -> None:
    rows = _rows(default_episode)
    cornered = [r for r in rows if 2.0 - abs(r["ball_x"]) < 0.4 and 2.0 - abs(r["ball_y"]) < 0.4]
    assert len(cornered) <= 0.1 * len(rows)


def test_playing_spreads_over_the_room(default_episode: runner.Episode) -> None:
    cells = Counter((math.floor(r["x"] / 0.5), math.floor(r["y"] / 0.5))
                    for r in _rows(default_episode) if r["activity"] == "playing")
    assert len(cells) >= 8
    assert max(cells.values()) <= 0.35 * sum(cells.values())


def test_some_process_is_always_about_to_run(default_episode: runner.Episode) -> None:
    idle = longest = 0
    for row in _rows(default_episode):
        idle = 0 if row["hunger_active"] or row["play_active"] else idle + 1
        longest = max(longest, idle)
    assert longest < 60


def test_never_both_processes_are_active(default_episode: runner.Episode) -> None:
    assert not any(r["hunger_active"] and r["play_active"] for r in _rows(default_episode))


def test_the_pet_stays_upright(default_episode: runner.Episode) -> None:
    assert min(default_episode.table.column("upright")) > 0.9


def test_the_pet_runs_the_papers_process_paths(default_episode: runner.Episode) -> None:
    paths = set(default_episode.table.column("step"))
    assert any(p.startswith("hunger/S0/S1/S2/S3:p") for p in paths)
    assert any(p.startswith("play/S4/S3:p") for p in paths)


# -- the blocked path ------------------------------------------------------------------------

@pytest.fixture(scope="module")
def blocked_episode() -> runner.Episode:
    """Odor passing straight over the obstacle: the pet meets it head-on (the paper's case of a
    blocked motor primitive, a conflict and an adaptation)."""
    return _episode(150, room="blocked", odor_flow="straight")


@pytest.fixture(scope="module")
def around_episode() -> runner.Episode:
    """The default: odor flows round the obstacle, as the grid's smell follows its walls."""
    return _episode(150, room="blocked")


def test_the_blocked_path_shows_result_0_conflict_adaptation_then_eating(
        blocked_episode: runner.Episode) -> None:
    ep = blocked_episode
    activity = ep.table.column("activity")
    assert "eating" in activity, "the pet never reached a dock"
    eat = activity.index("eating")
    assert eat < 80, f"the pet took {eat} ticks to reach a dock"
    events = [e for e in ep.trace.events if e["tick"] <= eat]
    blocked = [e for e in events if e["kind"] == "conflict" and e["source"] in MOTORS
               and e["observed"] == 0]
    assert blocked, "no motor primitive returned Result 0"
    first = blocked[0]
    assert first["source"] == "p6"  # south, into the obstacle, towards the nearest dock
    row = _rows(ep)[first["tick"]]
    assert -0.55 < row["y"] < -0.3 and -1.5 < row["x"] < -0.8  # at the obstacle
    after = [e for e in events if e["tick"] >= first["tick"]]
    assert any(e["kind"] == "adaptation" and e["action"] == "recompose" for e in after)
    assert any(e["kind"] == "adaptation" and e["action"] == "reassign_goal" for e in after)
    assert _docked(ep, _rows(ep)[eat])


@pytest.mark.parametrize("name", ["blocked_episode", "around_episode"])
def test_the_blocked_path_goes_round_the_obstacle_not_through_it(name: str,
                                                                 request: pytest.FixtureRequest):
    ep = request.getfixturevalue(name)
    rows = _rows(ep)
    eat = ep.table.column("activity").index("eating")
    for row in rows[:eat]:  # the obstacle spans x in [-2.0, -0.7], y in [-0.65, -0.55]
        assert not (-2.0 < row["x"] < -0.7 and -0.75 < row["y"] < -0.45)
    crossing = [r for r in rows[:eat + 1] if r["y"] < -0.75]
    assert crossing and crossing[0]["x"] > -0.7  # by its free end, east


def test_odor_flowing_round_the_obstacle_leads_the_pet_round_it_without_a_blocked_move(
        around_episode: runner.Episode) -> None:
    ep = around_episode
    activity = ep.table.column("activity")
    eat = activity.index("eating")
    blocked = [e for e in ep.trace.events if e["tick"] <= eat and e["kind"] == "conflict"
               and e["source"] in MOTORS]
    assert blocked == [] and eat < 40 and _docked(ep, _rows(ep)[eat])
    assert max(ep.table.column("hunger")[:eat + 1]) <= 0.9


# -- the shared step library and the other rooms ---------------------------------------------

def test_the_grid_and_mujoco_bodies_run_the_same_step_objects(
        default_episode: runner.Episode) -> None:
    grid = runner.build(config.validate({**config.defaults(), "body": "grid", "ticks": 300}))
    for _ in range(300):
        runner.step(grid)
    for ep in (grid, default_episode):
        hunger, play = ep.agent.processes["hunger"], ep.agent.processes["play"]
        assert hunger.path == pet.HUNGER_PATH and hunger.path[0] is pet.S0
        assert play.path[0] is pet.S4
        assert [s for s in hunger.steps()] == [pet.S0, pet.S1, pet.S2, pet.S3]
        assert play.steps()[1] is pet.S3
        assert any(p.startswith("hunger/S0/S1/S2/S3:p") for p in ep.table.column("step"))
    assert type(grid.body).__name__ == "GridBody"
    assert type(default_episode.body).__name__ == "MujocoBody"


@pytest.fixture(scope="module", params=["small", "three_docks", "blocked"])
def room_episode(request: pytest.FixtureRequest) -> runner.Episode:
    return _episode(1200, room=request.param, seed=1)


def test_every_room_plays_and_eats(room_episode: runner.Episode) -> None:
    ons = [e["process"] for e in room_episode.trace.of_kind("process_on")]
    assert "play" in ons
    hunger = room_episode.table.column("hunger")
    assert any(b < a - 0.05 for a, b in itertools.pairwise(hunger))  # it charged at a dock
    assert _efficiency(room_episode) >= 0.5


def test_every_room_keeps_hunger_below_0_9(room_episode: runner.Episode) -> None:
    assert max(room_episode.table.column("hunger")) <= 0.9
