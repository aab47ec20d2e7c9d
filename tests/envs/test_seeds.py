"""An env's episode seeds are ``run --seed``'s: integers in [0, MAX_SEED]; anything else is a
ValueError naming the seed and the bound, in both interfaces, before any episode starts."""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest

import embodied_pet.envs  # noqa: F401 - registers the env
from embodied_pet import suite
from embodied_pet.config import MAX_SEED
from embodied_pet.envs import ENV_ID, PetTask
from embodied_pet.envs.gym import make_vector

BOUND = f"[0, {MAX_SEED:,}]"
BAD = [2**64, MAX_SEED + 1, -1, 1.5, True]


def _grid_env() -> gymnasium.Env:
    return gymnasium.make(ENV_ID, body="grid", ticks=3)


@pytest.mark.parametrize("seed", BAD)
def test_gymnasium_reset_refuses_a_seed_out_of_bounds(seed) -> None:
    env = _grid_env()
    with pytest.raises(ValueError, match=rf"seed must be an integer in \[0, {MAX_SEED:,}\], got "
                                         rf"{seed!r}"):
        env.reset(seed=seed)


def test_gymnasium_reset_takes_the_bounds_and_numpy_integers() -> None:
    env = _grid_env()
    assert env.reset(seed=MAX_SEED)[1]["seed"] == MAX_SEED
    assert env.reset(seed=0)[1]["seed"] == 0
    assert env.reset(seed=np.int64(7))[1]["seed"] == 7


def test_a_vector_env_keeps_seed_plus_i_within_the_bound() -> None:
    envs = make_vector(2, body="grid", ticks=3)
    assert list(envs.reset(seed=MAX_SEED - 1)[1]["seed"]) == [MAX_SEED - 1, MAX_SEED]
    with pytest.raises(ValueError, match=rf"got {MAX_SEED + 1}"):
        envs.reset(seed=MAX_SEED)  # copy 1 would start MAX_SEED + 1
    last = gymnasium.make(ENV_ID, body="grid", ticks=3, seed=MAX_SEED, index=1)
    with pytest.raises(ValueError, match=rf"index 1 makes the first episode's seed {MAX_SEED + 1}"):
        last.reset()
    assert last.reset(seed=3)[1]["seed"] == 3  # a seeded reset needs no room for the index


@pytest.mark.parametrize("seed", BAD)
def test_a_task_refuses_a_seed_out_of_bounds(seed) -> None:
    task = PetTask(body="grid", ticks=3)
    with pytest.raises(ValueError, match=rf"seed must be an integer in \[0, {MAX_SEED:,}\]"):
        task.reset(seed)


@pytest.mark.parametrize("seed", [2**64, -1])
def test_dm_env_refuses_a_seed_out_of_bounds(seed) -> None:
    with pytest.raises(ValueError) as err:
        suite.load(body="grid", ticks=3, seed=seed)
    assert str(seed) in str(err.value) and BOUND in str(err.value)


def test_dm_env_takes_the_largest_seed() -> None:
    env = suite.load(body="grid", ticks=3, seed=MAX_SEED)
    assert env.reset().first() and env.task.seed == MAX_SEED
