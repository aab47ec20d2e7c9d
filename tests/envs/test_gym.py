"""The Gymnasium environment `embodied_pet/Pet-v0`: Gymnasium's checker, seeding, vectorising,
the spaces, the reward and how an episode ends."""

from __future__ import annotations

import math
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from embodied_pet.envs import ENV_ID, EpisodeEnded
from embodied_pet.envs.gym import PetEnv
from embodied_pet.envs.task import drive
from embodied_pet.errors import ConfigError, SimulationError


def make(body: str = "grid", **kwargs) -> gymnasium.Env:
    return gymnasium.make(ENV_ID, body=body, **kwargs)


@pytest.mark.slow
@pytest.mark.parametrize("body", ["grid", "mujoco", "dog"])
def test_gymnasiums_env_checker_passes_wrapped_and_unwrapped(body: str) -> None:
    env = make(body, ticks=50, render_mode="rgb_array")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped)
        check_env(env)
    complaints = [str(w.message) for w in caught if "different from the unwrapped" not in
                  str(w.message)]
    assert complaints == []
    env.close()


@pytest.mark.parametrize("body", ["grid", "mujoco", "dog"])
def test_the_same_seed_gives_the_same_observations_rewards_and_frames(body: str) -> None:
    env = make(body, pixels=True, render_mode="rgb_array", size=(160, 128))
    actions = np.random.default_rng(7).integers(9, size=15)

    def episode() -> list:
        obs, _ = env.reset(seed=5)
        out = [(obs, None, env.render())]
        for a in actions:
            obs, reward, *_ = env.step(a)
            out.append((obs, reward, env.render()))
        return out

    first, second = episode(), episode()
    for (o1, r1, f1), (o2, r2, f2) in zip(first, second, strict=True):
        assert o1.keys() == o2.keys() and all(np.array_equal(o1[k], o2[k]) for k in o1)
        assert r1 == r2 and np.array_equal(f1, f2)
        assert f1.shape == (128, 160, 3) and f1.dtype == np.uint8
        assert np.array_equal(o1["pixels"], f1)
    assert not np.array_equal(first[0][2], first[-1][2])  # the pet moved
    env.close()


def test_reset_without_a_seed_starts_the_configured_seed_then_draws_new_ones() -> None:
    env = make(seed=3)
    _, first = env.reset()
    _, second = env.reset()
    _, again = env.reset(seed=3)
    _, after = env.reset()
    assert first["seed"] == again["seed"] == 3
    assert second["seed"] == after["seed"] != 3


def test_an_async_vector_env_runs_both_bodies_in_subprocesses() -> None:
    for body in ("grid", "mujoco"):
        envs = gymnasium.make_vec(ENV_ID, num_envs=2, vectorization_mode="async", body=body,
                                  ticks=20)
        obs, info = envs.reset(seed=11)
        assert obs["p1"].shape == (2, 1) and obs["p2"].shape == (2,)
        assert obs["p7"].shape == (2, 2)
        assert list(info["seed"]) == [11, 12]
        obs, reward, terminated, truncated, info = envs.step(np.array([1, 5]))
        assert reward.shape == (2,) and not terminated.any() and not truncated.any()
        assert obs in envs.observation_space
        envs.close()


def test_the_observation_spaces_are_the_primitives_outcome_types_and_the_needs() -> None:
    env = make(pixels=True, size=(320, 240))
    space = env.observation_space
    assert list(space) == ["p1", "p2", "p3", "p4", "p5", "p6", "p7", "p8", "p9", "hunger",
                           "play", "pixels"]
    assert (space["p1"].low, space["p1"].high, space["p1"].shape) == (0.0, 0.5, (1,))
    assert (space["p2"].n, space["p2"].start) == (3, 0)  # a Change + 1: 0 fell, 2 rose
    assert all((space[p].n, space[p].start) == (2, 0) for p in ("p3", "p4", "p5", "p6"))
    assert all(space[p].shape == (2,) and space[p].low.min() == -1 for p in ("p7", "p8", "p9"))
    assert (space["hunger"].low, space["hunger"].high, space["hunger"].shape) == (0.0, 1.0, (1,))
    assert space["pixels"].shape == (240, 320, 3) and space["pixels"].dtype == np.uint8
    assert env.action_space == gymnasium.spaces.Discrete(9)
    obs, _ = env.reset(seed=0)
    for p in ("p7", "p8", "p9"):
        assert math.isclose(float(np.hypot(*obs[p])), 1.0)


def levels(obs) -> list[float]:
    return [obs["hunger"].item(), obs["play"].item()]


def test_the_drive_reduction_reward_is_the_reduction_of_the_drive_over_the_tick() -> None:
    env = make(reward="drive_reduction")
    obs, _ = env.reset(seed=0)
    rewards = []
    for action in [1, 3, 5, 0, 0, 8] * 10:
        before = drive(levels(obs))
        obs, reward, *_ = env.step(action)
        assert reward == pytest.approx(before - drive(levels(obs)))
        rewards.append(reward)
    assert min(rewards) < 0  # the needs grow while the pet neither eats nor plays


def test_the_default_reward_is_one_minus_the_normalised_drive_after_the_tick() -> None:
    env = make()
    env.reset(seed=0)
    ret, drives = 0.0, []
    for action in [1, 3, 5, 0, 0, 8] * 10:
        obs, reward, terminated, truncated, info = env.step(action)
        assert reward == pytest.approx(1 - drive(levels(obs)) / math.sqrt(2))
        assert 0.0 <= reward <= 1.0 and not terminated and not truncated
        ret += reward
        drives.append(info["drive"])
    task = env.unwrapped.task
    assert task.ret == pytest.approx(ret) and task.mean_drive == pytest.approx(np.mean(drives))


def test_a_bad_reward_names_it_and_the_allowed_ones() -> None:
    with pytest.raises(ConfigError, match="'comfort', 'drive_reduction'.*got 'pleasure'"):
        make(reward="pleasure")


def test_an_empty_battery_terminates_the_episode_and_stepping_on_raises() -> None:
    env = make(config={"grid": {"initial_hunger": 0.98}})
    env.reset(seed=0)
    terminated = False
    for _ in range(5):
        *_, terminated, truncated, info = env.step(1)  # each move costs 0.01 hunger
        if terminated:
            break
    assert terminated and not truncated and info["ended"] == "battery empty"
    with pytest.raises(EpisodeEnded, match="battery empty at tick 2.*reset"):
        env.step(0)


def test_a_pet_that_tips_over_terminates_the_episode() -> None:
    env = make("mujoco")
    env.reset(seed=0)
    physics = env.unwrapped.task.physics
    x, y, _ = physics.pet_pose()
    q = physics.model.ptr.jnt_qposadr[physics.model.ptr.joint("pet_root").id]
    physics.data.ptr.qpos[q:q + 7] = (x, y, 0.2, math.cos(math.pi / 4), math.sin(math.pi / 4), 0, 0)
    physics.forward()  # on its side
    *_, terminated, _, info = env.step(0)
    assert terminated and info["ended"] == "tipped over"


def test_a_ball_flung_out_of_the_room_is_a_simulation_error_not_an_ending() -> None:
    env = make("mujoco")
    env.reset(seed=0)
    physics = env.unwrapped.task.physics
    q = physics.model.ptr.jnt_qposadr[physics.model.ptr.joint("ball_root").id]
    physics.data.ptr.qpos[q:q + 3] = (5.0, 0.0, 0.08)  # beyond the east wall
    physics.forward()
    with pytest.raises(SimulationError, match="the ball left the room"):
        env.step(0)


def test_the_tick_limit_truncates() -> None:
    env = make(ticks=3)
    env.reset(seed=0)
    ends = [env.step(0)[2:4] for _ in range(3)]
    assert ends == [(False, False), (False, False), (False, True)]
    with pytest.raises(EpisodeEnded, match="tick limit at tick 3"):
        env.unwrapped.step(0)


@pytest.mark.parametrize("action", [9, -1, 2.0, "1", True, np.array([1, 2])])
def test_an_action_outside_the_space_names_it_and_the_allowed_ones(action) -> None:
    env = make()
    env.reset(seed=0)
    with pytest.raises(ValueError, match="not in the action space") as err:
        env.unwrapped.step(action)
    assert repr(action) in str(err.value) or str(action) in str(err.value)
    assert "0..8" in str(err.value) and "5 +x+y" in str(err.value)


@pytest.mark.parametrize("kwargs,named", [
    ({"body": "hovercraft"}, ["'hovercraft'", "'mujoco'", "'grid'"]),
    ({"body": "mujoco", "room": "attic"}, ["'attic'", "'default'", "'blocked'", "'small'"]),
    ({"body": "grid", "room": "blocked"}, ["'blocked'", "'open'", "'wall'"]),
    ({"body": "grid", "task": "fetch"}, ["'fetch'", "'forage'"]),
])
def test_an_unknown_body_room_or_task_names_it_and_the_allowed_ones(kwargs, named) -> None:
    with pytest.raises(ConfigError) as err:
        gymnasium.make(ENV_ID, **kwargs)
    assert all(text in str(err.value) for text in named), str(err.value)
    allowed = str(err.value).split("one of ")[1]
    assert all(allowed.count(text) == 1 for text in named[1:]), allowed  # each listed once


def test_an_unknown_render_mode_names_it_and_the_allowed_ones() -> None:
    with pytest.raises(ConfigError, match="'rgb_array'.*got 'depth'"):
        PetEnv("grid", render_mode="depth")


def test_a_room_and_a_config_file_mean_what_they_mean_for_embodied_pet_run(tmp_path) -> None:
    path = tmp_path / "config.json"
    path.write_text('{"grid": {"initial_play": 0.5}, "ticks": 7}')
    env = make(room="wall", config=str(path))
    obs, _ = env.reset(seed=0)
    task = env.unwrapped.task
    assert task.config["grid"]["layout"] == "wall" and task.ticks == 7
    assert obs["play"].item() == 0.5
