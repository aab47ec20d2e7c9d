"""Comparing policies on the same seeds: the structural agent, a random one, one by import path."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import pytest

from embodied_pet import metrics
from embodied_pet.envs.policy_table import play_policies, table
from embodied_pet.errors import ConfigError

IDLE = textwrap.dedent("""
    class Idle:
        '''Stable-Baselines3's shape: predict(obs) -> (action, state).'''
        def __init__(self, env):
            self.env = env
        def predict(self, obs, deterministic=True):
            return 0, None
""")


def test_each_policy_runs_the_same_seeds_and_its_needs_and_visits_are_measured(
        tmp_path, monkeypatch) -> None:
    (tmp_path / "my_agents.py").write_text(IDLE)
    monkeypatch.syspath_prepend(str(tmp_path))
    episodes = play_policies(["structural", "random", "my_agents:Idle"], "grid", [0, 1], ticks=400)
    assert [(e.policy, e.seed) for e in episodes] == [
        ("structural", 0), ("structural", 1), ("random", 0), ("random", 1),
        ("my_agents:Idle", 0), ("my_agents:Idle", 1)]
    structural, idle = episodes[0], episodes[-1]
    assert structural.ticks == 400 and structural.visits["eating"] > 0
    assert idle.visits == {"eating": 0.0, "playing": 0.0} and idle.above["hunger"] == 0.0
    assert idle.above["play"] > 0.5  # it never plays: play rises 0.05 a tick, above 0.8 at 17
    text = table(episodes, {"hunger": 0.7, "play": 0.8})
    assert "dock visits/1000" in text and "hunger>0.7" in text
    assert [line.split()[:2] for line in text.splitlines()[-3:]] == [
        ["structural", "mean"], ["random", "mean"], ["my_agents:Idle", "mean"]]


def test_an_unknown_policy_names_what_is_allowed() -> None:
    with pytest.raises(ConfigError, match="'structural', 'random'.*module:attr"):
        play_policies(["greedy"], "grid", [0], ticks=5)


def test_dock_visits_count_the_starts_of_eating() -> None:
    rows = [{"activity": a} for a in ["moving", "eating", "eating", "moving", "eating"]]
    assert metrics.visits_per_1000(rows, "eating") == 400.0
    assert metrics.share_above([{"hunger": "0.7"}, {"hunger": "0.71"}], "hunger", 0.7) == 0.5


def test_the_script_prints_the_table() -> None:
    done = subprocess.run([sys.executable, "scripts/compare_policies.py", "--body", "grid",
                           "--seeds", "0", "--ticks", "50"], capture_output=True, text=True,
                          timeout=120, check=False)
    assert done.returncode == 0, done.stderr
    assert "structural" in done.stdout and "random" in done.stdout
