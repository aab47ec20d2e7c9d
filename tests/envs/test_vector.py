"""Vector envs: copy i starts seed + i (Gymnasium's convention), seeded or not, and the seeds of
later resets and autoresets stay distinct across copies and repeat for the same seed."""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest

from embodied_pet.envs import ENV_ID
from embodied_pet.envs.gym import make_vector
from embodied_pet.errors import ConfigError

TICKS = 3  # every copy truncates on its 3rd step and autoresets on the next


def seed_rounds(envs: gymnasium.vector.VectorEnv, seed: int | None, rounds: int = 3) -> list:
    """The copies' seeds: of ``reset(seed=seed)``, of each round of autoresets, then of an
    unseeded ``reset()``."""
    _, info = envs.reset(seed=seed)
    out = [list(info["seed"])]
    actions = np.zeros(envs.num_envs, np.int64)
    for _ in range(rounds):
        for _ in range(TICKS):
            *_, info = envs.step(actions)
            assert "seed" not in info or not info["_seed"].any()
        *_, info = envs.step(actions)  # the next step resets every copy (next-step autoreset)
        assert info["_seed"].all()
        out.append(list(info["seed"]))
    out.append(list(envs.reset()[1]["seed"]))
    envs.close()
    return out


def distinct(rounds: list) -> bool:
    return all(len(set(r)) == len(r) for r in rounds) and len({s for r in rounds for s in r}) \
        == sum(len(r) for r in rounds)


def test_make_vec_gives_an_unseeded_copy_i_the_configured_seed_plus_i() -> None:
    def vec() -> gymnasium.vector.VectorEnv:
        return gymnasium.make_vec(ENV_ID, num_envs=4, body="grid", ticks=TICKS, seed=5)

    envs = vec()
    assert isinstance(envs, gymnasium.vector.SyncVectorEnv)
    rounds = seed_rounds(envs, None)
    assert rounds[0] == [5, 6, 7, 8] and distinct(rounds)
    assert seed_rounds(vec(), None) == rounds  # reproducible
    assert seed_rounds(vec(), 5) == rounds  # the same as seeding it with the configured seed


@pytest.mark.parametrize("mode", [None, "sync"])
def test_a_seeded_reset_gives_copy_i_seed_plus_i_in_either_mode(mode: str | None) -> None:
    def vec() -> gymnasium.vector.VectorEnv:
        return gymnasium.make_vec(ENV_ID, num_envs=4, vectorization_mode=mode, body="grid",
                                  ticks=TICKS)

    rounds = seed_rounds(vec(), 7)
    assert rounds[0] == [7, 8, 9, 10] and distinct(rounds)
    assert seed_rounds(vec(), 7) == rounds
    assert seed_rounds(vec(), 8)[0] == [8, 9, 10, 11]


@pytest.mark.slow
def test_asynchronous_copies_get_the_same_seeds_as_synchronous_ones() -> None:
    def vec(asynchronous: bool) -> gymnasium.vector.VectorEnv:
        return gymnasium.make_vec(ENV_ID, num_envs=2, body="grid", ticks=TICKS,
                                  asynchronous=asynchronous)

    envs = vec(True)
    assert isinstance(envs, gymnasium.vector.AsyncVectorEnv)
    rounds = seed_rounds(envs, None, rounds=1)
    assert rounds[0] == [0, 1] and rounds == seed_rounds(vec(False), None, rounds=1)


def test_the_episode_statistics_come_back_per_copy_with_their_mask() -> None:
    envs = gymnasium.make_vec(ENV_ID, num_envs=2, body="grid", ticks=TICKS)
    envs.reset()
    for _ in range(TICKS):
        *_, truncated, info = envs.step(np.array([1, 0]))
    assert truncated.all() and info["_mean_drive"].all()
    assert info["episode_stats"]["l"].tolist() == [TICKS, TICKS]
    assert info["episode_stats"]["mean_drive"].tolist() == info["mean_drive"].tolist()
    envs.close()


def test_copies_are_counted_from_0_and_the_index_is_make_vectors() -> None:
    with pytest.raises(ConfigError, match="index must be an integer >= 0, got -1"):
        gymnasium.make(ENV_ID, body="grid", index=-1)
    with pytest.raises(ConfigError, match="do not pass index"):
        make_vector(2, body="grid", index=1)
    with pytest.raises(ConfigError, match="num_envs must be an integer >= 1, got 0"):
        make_vector(0, body="grid")
    env = gymnasium.make(ENV_ID, body="grid", seed=4, index=2)
    assert env.reset()[1]["seed"] == 6 and env.reset(seed=4)[1]["seed"] == 4
