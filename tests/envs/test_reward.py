"""The default reward tells policies apart, and the last step reports the episode's statistics."""

from __future__ import annotations

import math

import gymnasium
import numpy as np
import pytest

from embodied_pet import suite
from embodied_pet.envs import ENV_ID, StructuralPolicy, play
from embodied_pet.envs.gym import task_of

SEEDS = (0, 1, 2)


def episodes(reward: str, ticks: int = 300) -> dict[str, list]:
    env = gymnasium.make(ENV_ID, body="grid", ticks=ticks, reward=reward)
    structural = StructuralPolicy(config=task_of(env).config)
    out = {"structural": [play(env, structural, s) for s in SEEDS],
           "random": [play(env, lambda obs: env.action_space.sample(), s) for s in SEEDS]}
    env.close()
    return out


@pytest.mark.slow
def test_the_default_return_tells_the_structural_policy_from_a_random_one() -> None:
    """Random pets empty the battery; the drive-reduction return of each is then -sqrt(2) (the
    issue: it says nothing about the policy), the default return counts the ticks lived and how
    low the needs were."""
    comfort, reduction = episodes("comfort"), episodes("drive_reduction")
    assert all(p.ended == "battery empty" for p in reduction["random"])
    assert all(p.ret == pytest.approx(-math.sqrt(2)) for p in reduction["random"])
    assert min(p.ret for p in comfort["structural"]) > max(p.ret for p in comfort["random"])
    assert len({round(p.ret, 9) for p in comfort["random"]}) == len(SEEDS)
    for played in comfort["structural"] + comfort["random"]:
        ticks = len(played.table.column("tick"))
        assert played.ret == pytest.approx(ticks * (1 - played.mean_drive / math.sqrt(2)))
    for a, b in zip(comfort["structural"], reduction["structural"], strict=True):
        assert a.table.to_csv() == b.table.to_csv()  # the reward changes no episode


def test_the_last_step_reports_the_return_the_ticks_and_the_mean_drive() -> None:
    env = gymnasium.wrappers.RecordEpisodeStatistics(gymnasium.make(ENV_ID, body="grid",
                                                                    ticks=20))
    env.reset(seed=0)
    drives, ret, done = [], 0.0, False
    while not done:
        _, reward, terminated, truncated, info = env.step(env.action_space.sample())
        done = terminated or truncated
        assert ("episode_stats" in info) == ("mean_drive" in info) == done
        drives.append(info["drive"])
        ret += reward
    stats = info["episode_stats"]
    assert stats == {"r": pytest.approx(ret), "l": 20, "mean_drive": pytest.approx(np.mean(drives))}
    assert info["mean_drive"] == stats["mean_drive"]
    assert info["episode"]["l"] == 20 and info["episode"]["r"] == pytest.approx(stats["r"])


def test_dm_env_takes_the_same_rewards() -> None:
    def rewards(reward: str) -> list[float]:
        env = suite.load(body="grid", seed=0, ticks=10, reward=reward)
        env.reset()
        return [env.step(a).reward for a in (1, 3, 5, 0, 8)]

    gym = gymnasium.make(ENV_ID, body="grid", ticks=10, reward="drive_reduction")
    gym.reset(seed=0)
    assert rewards("drive_reduction") == [gym.step(a)[1] for a in (1, 3, 5, 0, 8)]
    assert all(0.0 <= r <= 1.0 for r in rewards("comfort"))
