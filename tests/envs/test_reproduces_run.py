"""The structural policy through either interface reproduces `embodied-pet run` tick for tick."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import gymnasium
import pytest

from embodied_pet import suite
from embodied_pet.envs import EpisodeLog, StructuralPolicy
from embodied_pet.envs.episode import play
from embodied_pet.runner.table import EpisodeTable

TICKS = 300
SEED = 1


@pytest.fixture(scope="module")
def run_folders(tmp_path_factory: pytest.TempPathFactory):
    """``body -> run folder`` of ``embodied-pet run --body B --seed 1 --ticks 300 --no-video
    --no-rerun``, each made on first use."""
    made: dict[str, Path] = {}

    def folder(body: str) -> Path:
        if body not in made:
            out = tmp_path_factory.mktemp(f"run-{body}") / "run"
            done = subprocess.run(
                [sys.executable, "-m", "embodied_pet", "run", "--body", body, "--seed",
                 str(SEED), "--ticks", str(TICKS), "--no-video", "--no-rerun",
                 "--no-figures", "--quiet",
                 "--out", str(out)], capture_output=True, text=True, timeout=300, check=False)
            assert done.returncode == 0, done.stderr
            made[body] = out
        return made[body]

    return folder


def gym_episode(body: str, **kwargs):
    env = gymnasium.make("embodied_pet/Pet-v0", body=body, ticks=TICKS, **kwargs)
    policy = StructuralPolicy(library=kwargs.get("library"))
    played = play(env, policy, seed=SEED)
    env.close()
    return played.table, policy


def dm_episode(body: str):
    env = suite.load(body=body, seed=SEED, ticks=TICKS)
    policy = StructuralPolicy()
    timestep = env.reset()
    recorder = EpisodeLog(env.task, policy)
    while not timestep.last():
        timestep = env.step(policy(timestep.observation))
        recorder.record()
    policy.close()
    env.close()
    return recorder.table, policy


@pytest.fixture(scope="module")
def episodes():
    """``(interface, body) -> (episode table, policy)``, each run once."""
    made: dict[tuple[str, str], tuple[EpisodeTable, StructuralPolicy]] = {}

    def episode(interface: str, body: str):
        key = (interface, body)
        if key not in made:
            made[key] = gym_episode(body) if interface == "gymnasium" else dm_episode(body)
        return made[key]

    return episode


def trace_events(folder) -> list[dict]:
    return [json.loads(line) for line in (folder / "trace.jsonl").read_text().splitlines()]


@pytest.mark.slow
@pytest.mark.parametrize("body", ["grid", "mujoco"])
@pytest.mark.parametrize("interface", ["gymnasium", "dm_env"])
def test_the_structural_policy_writes_the_episode_csv_of_embodied_pet_run(
        run_folders, episodes, interface: str, body: str) -> None:
    table, _ = episodes(interface, body)
    assert table.to_csv() == (run_folders(body) / "episode.csv").read_text()


def test_on_mujoco_the_policys_trace_is_the_runs_trace(run_folders, episodes) -> None:
    _, policy = episodes("gymnasium", "mujoco")
    assert json.loads(json.dumps(policy.trace.events)) == trace_events(run_folders("mujoco"))


def test_on_the_grid_the_trace_differs_only_in_vectors_written_at_unit_length(
        run_folders, episodes) -> None:
    """Grid directions are lattice vectors, (1, -1); the observation gives them at unit length,
    (0.707, -0.707). Steps use their signs and angles only, so every event is the same but for
    how a vector value is written."""
    _, policy = episodes("gymnasium", "grid")
    vector_text = ("observed", "expected", "goal", "detail")
    theirs = trace_events(run_folders("grid"))
    ours = json.loads(json.dumps(policy.trace.events))
    assert len(ours) == len(theirs)
    written = 0
    for a, b in zip(ours, theirs, strict=True):
        assert {k: v for k, v in a.items() if k not in vector_text} == \
            {k: v for k, v in b.items() if k not in vector_text}
        written += a != b
    assert written > 0  # the claim is exercised: some vectors were diagonals


def test_a_librarys_derived_needs_are_the_environments_and_reproduce_the_run() -> None:
    """The example library derives curiosity from p2; the env updates it after each tick and
    the policy reads it from the observation."""
    from embodied_pet import config, runner

    lib = "examples/explorer.py"
    cfg = config.defaults(config.load_library(lib))
    cfg.update(body="grid", seed=SEED, ticks=TICKS, library=lib)
    expected = runner.simulate(config.validate(cfg)).table
    table, _ = gym_episode("grid", library=lib)
    assert "curiosity" in table.columns
    assert "exploring" in table.column("activity")
    assert table.to_csv() == expected.to_csv()


@pytest.mark.parametrize("body", ["grid", "mujoco"])
def test_a_process_served_by_a_body_activity_is_the_same_in_the_env_as_in_a_run(body):
    """The rest library declares ``served_by``: the env's table names resting where run does."""
    import gymnasium

    from embodied_pet import config, runner
    from embodied_pet.envs import StructuralPolicy, play

    lib = str(Path(__file__).parents[1] / "validate" / "libs" / "rest.py")
    cfg = config.validate(config.resolve({"body": body, "ticks": 300, "seed": 1}, lib))
    ran = runner.simulate(cfg).table.to_csv()
    env = gymnasium.make("embodied_pet/Pet-v0", body=body, ticks=300, library=lib)
    played = play(env, StructuralPolicy(config=cfg), seed=1)
    env.close()
    assert played.table.to_csv() == ran
    assert "resting" in ran
