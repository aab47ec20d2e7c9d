"""The dm_env environments of `embodied_pet.suite`: dm_env's own test suite, the specs, seeds."""

from __future__ import annotations

import ctypes.util
import os
import subprocess
import sys

import dm_env
import numpy as np
import pytest
from absl.testing import absltest
from dm_env import specs, test_utils

from embodied_pet import suite
from embodied_pet.envs import ActionError
from embodied_pet.errors import ConfigError

TICKS = 12  # short episodes, so dm_env's action sequence reaches LAST


class _Contract(test_utils.EnvironmentTestMixin):
    body = ""

    def make_object_under_test(self) -> dm_env.Environment:
        return suite.load(body=self.body, ticks=TICKS, seed=2)

    def make_action_sequence(self):
        rng = np.random.default_rng(0)
        for _ in range(3 * TICKS):
            yield np.int64(rng.integers(9))


class GridForageFollowsTheDmEnvContract(_Contract, absltest.TestCase):
    body = "grid"


class MujocoForageFollowsTheDmEnvContract(_Contract, absltest.TestCase):
    body = "mujoco"


def test_every_body_and_task_of_the_suite_loads() -> None:
    assert suite.ALL_TASKS == (("mujoco", "forage"), ("grid", "forage"), ("dog", "forage"))


def test_the_specs_type_the_outcomes_and_the_needs() -> None:
    env = suite.load(body="grid", pixels=True, size=(128, 96))
    obs = env.observation_spec()
    assert obs["p1"] == specs.BoundedArray((1,), np.float64, 0.0, 0.5, name="p1")
    assert obs["p2"] == specs.DiscreteArray(3, dtype=np.int64, name="p2")  # a Change + 1
    assert obs["p3"] == specs.DiscreteArray(2, dtype=np.int64, name="p3")
    assert obs["p7"].shape == (2,)
    assert obs["hunger"] == specs.BoundedArray((1,), np.float64, 0.0, 1.0, name="hunger")
    assert obs["pixels"].shape == (96, 128, 3) and obs["pixels"].dtype == np.uint8
    assert env.action_spec() == specs.DiscreteArray(9, dtype=np.int64, name="action")
    assert env.physics is None  # the grid has no physics; env.render() draws it
    timestep = env.reset()
    assert env.render().shape == (96, 128, 3)
    for name, spec in obs.items():
        spec.validate(timestep.observation[name])


def test_two_environments_loaded_with_one_seed_run_the_same_episodes() -> None:
    def episodes(env) -> list:
        out = []
        for _ in range(2):  # the second episode's seed is drawn from the first's generator
            timestep = env.reset()
            for a in (1, 5, 3, 0, 8, 2):
                timestep = env.step(a)
                out.append((timestep.reward, dict(timestep.observation)))
        return out

    a, b = episodes(suite.load(body="mujoco", seed=4)), episodes(suite.load(body="mujoco", seed=4))
    for (ra, oa), (rb, ob) in zip(a, b, strict=True):
        assert ra == rb and all(np.array_equal(oa[k], ob[k]) for k in oa)
    assert not np.array_equal(a[0][1]["p8"], a[6][1]["p8"])  # the episodes differ


def test_a_terminated_episode_has_discount_0_a_truncated_one_discount_1() -> None:
    env = suite.load(body="grid", ticks=3, config={"grid": {"initial_hunger": 0.995}})
    env.reset()
    end = env.step(1)
    assert end.last() and end.discount == 0.0  # the battery ran out
    assert env.step(1).first()  # dm_env: step after LAST starts a new episode
    truncated = suite.load(body="grid", ticks=2)
    truncated.reset()
    steps = [truncated.step(0), truncated.step(0)]
    assert [s.last() for s in steps] == [False, True] and steps[-1].discount == 1.0


def test_the_mujoco_physics_renders_its_cameras() -> None:
    env = suite.load(body="mujoco")
    env.reset()
    frame = env.physics.render(48, 64, camera_id="overview")
    assert frame.shape == (48, 64, 3) and frame.dtype == np.uint8 and frame.any()
    env.close()


def test_bad_names_and_actions_name_the_value_and_the_allowed_ones() -> None:
    with pytest.raises(ConfigError, match="'forage'.*got 'fetch'"):
        suite.load(body="grid", task="fetch")
    with pytest.raises(ConfigError, match="'grid'.*got 'boat'"):
        suite.load(body="boat")
    with pytest.raises(ConfigError, match="'three_docks'.*got 'attic'"):
        suite.load(body="mujoco", room="attic")
    env = suite.load(body="grid")
    env.reset()
    with pytest.raises(ActionError, match="action 12 .*0 none, 1 \\+x"):
        env.step(12)


def test_episode_seeds_follow_the_same_sequence_as_the_gymnasium_envs() -> None:
    import gymnasium

    import embodied_pet.envs  # noqa: F401 - registers the Gymnasium id

    dm = suite.load(body="grid", seed=9)
    gym = gymnasium.make("embodied_pet/Pet-v0", body="grid", seed=9)
    dm_seeds, gym_seeds = [], []
    for _ in range(3):
        dm.reset()
        dm_seeds.append(dm.task.seed)
        gym_seeds.append(gym.reset()[1]["seed"])
    assert dm_seeds == gym_seeds and dm_seeds[0] == 9 and len(set(dm_seeds)) == 3


@pytest.mark.skipif(ctypes.util.find_library("OSMesa") is None, reason="needs libosmesa6")
def test_closing_frees_a_callers_render_context_so_the_exit_is_quiet_under_osmesa() -> None:
    """physics.render() called by the user makes a GL context dm_control would free in its exit
    hook, after the executor OSMesa needs has shut down (a traceback at exit); close frees it."""
    script = ("from embodied_pet import suite\n"
              "env = suite.load(body='mujoco', room='small')\n"
              "env.reset()\n"
              "assert env.physics.render(120, 160).shape == (120, 160, 3)\n"
              "env.close()\n")
    res = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                         env={**{k: v for k, v in os.environ.items() if k != "PYOPENGL_PLATFORM"},
                              "MUJOCO_GL": "osmesa"}, timeout=120, check=False)
    assert res.returncode == 0 and "Traceback" not in res.stderr, res.stderr


def test_an_earlier_episodes_physics_stays_usable_after_a_reset() -> None:
    env = suite.load(body="mujoco", room="small", seed=3)
    env.reset()
    env.step(1)
    earlier = env.physics
    time = float(earlier.data.time)
    env.reset()
    assert env.physics is not earlier and float(earlier.data.time) == time > 0
    env.close()
