"""Stable-Baselines3 takes the env as it is, on both bodies: its checker passes with no warning
about the spaces, and PPO's MultiInputPolicy learns with no wrapper (the ``rl`` extra:
``pip install "torch==2.13.0+cpu"`` then ``pip install -e ".[test,rl]"``)."""

from __future__ import annotations

import importlib.util
import math
import warnings
from pathlib import Path

import gymnasium
import pytest

from embodied_pet.envs import ENV_ID, play
from embodied_pet.envs.policy_table import as_policy

WITHOUT = ("Stable-Baselines3 is not installed: pip install 'torch==2.13.0+cpu' and then "
           "pip install -e '.[test,rl]' (the rl extra)")
if not all(importlib.util.find_spec(name) for name in ("stable_baselines3", "torch")):
    pytest.skip(WITHOUT, allow_module_level=True)
# Stable-Baselines3 and torch (2 s to import) are imported by the tests that use them, not when
# the suite is collected: every pytest-xdist worker collects every module.

BODIES = ["grid", "mujoco"]
DISC = f"{Path(__file__).resolve().parents[2] / 'examples' / 'disc'}:BODY"  # a plug-in body
TICKS = 200  # short episodes, so PPO's 2048 steps see resets


@pytest.fixture(autouse=True)
def one_torch_thread():
    """Torch's default threads make PPO ~20x slower on a busy 2-core machine."""
    import torch

    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(threads)


@pytest.mark.parametrize("body,kwargs", [
    pytest.param("grid", {}, id="grid"), pytest.param("mujoco", {}, id="mujoco"),
    pytest.param("grid", {"pixels": True}, id="grid-pixels"),
    pytest.param("grid", {"reward": "drive_reduction"}, id="grid-drive_reduction"),
    pytest.param(DISC, {}, id="plug-in")])
def test_stable_baselines3s_env_checker_passes_with_no_warning(body: str, kwargs: dict) -> None:
    from stable_baselines3.common.env_checker import check_env

    env = gymnasium.make(ENV_ID, body=body, ticks=50, **kwargs)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped, warn=True)
        check_env(env, warn=True)
    assert [str(w.message) for w in caught] == []
    env.close()


@pytest.mark.slow
@pytest.mark.parametrize("body", BODIES)
def test_ppo_with_the_multi_input_policy_learns_2048_steps(body: str) -> None:
    from stable_baselines3 import PPO
    from stable_baselines3.common.monitor import Monitor

    env = Monitor(gymnasium.make(ENV_ID, body=body, ticks=TICKS), info_keywords=("mean_drive",))
    model = PPO("MultiInputPolicy", env, n_steps=512, batch_size=128, n_epochs=4, seed=0,
                device="cpu")
    model.learn(2048)
    assert model.num_timesteps == 2048
    episodes = list(model.ep_info_buffer)  # Monitor's r, l and the env's mean_drive
    assert episodes and all(0 < e["l"] <= TICKS and 0.0 <= e["r"] <= e["l"] for e in episodes)
    assert all(0.0 <= e["mean_drive"] <= math.sqrt(2) for e in episodes)
    assert len({round(e["r"], 6) for e in episodes}) > 1  # the returns differ
    played = play(env, as_policy(model), seed=3)  # predict() on the env's own observations
    assert played.ret > 0 and played.ended in ("battery empty", "tick limit", "tipped over")
    env.close()
