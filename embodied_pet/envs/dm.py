"""The pet as a dm_env environment, in the style of dm_control's suite: a thin adapter over PetTask.

``reset()`` starts the first episode with the configuration's seed, later ones with seeds drawn
from a generator seeded by it (the same sequence as the Gymnasium env's unseeded resets). As
the dm_env contract says, ``step()`` after a LAST step (or before any reset) starts a new
episode and ignores its action. A terminated episode ends with discount 0, a truncated one
with discount 1. Pixels: ``environment.physics.render(height, width, camera_id=...)`` (MuJoCo),
``environment.render()`` (both bodies), or ``pixels=True`` for a ``pixels`` observation.

The specs match the Gymnasium spaces, field for field: both interfaces return the same
observation arrays (a continuous field a ``BoundedArray`` of shape (1,), (2,) or (H, W, 3), a
discrete one a scalar ``DiscreteArray`` counting from 0; see :mod:`embodied_pet.envs.interface`),
so one policy (:class:`~embodied_pet.envs.policy.StructuralPolicy`, an agent ported from one
interface to the other) reads either.
"""

from __future__ import annotations

from typing import Any

import dm_env
import numpy as np
from dm_env import specs

from embodied_pet.envs.interface import MOVEMENTS, Field
from embodied_pet.envs.task import SEED_BOUND, PetTask


def spec(field: Field) -> specs.Array:
    """The dm_env spec of an observation field."""
    if field.kind == "Result":
        return specs.DiscreteArray(int(field.high) + 1, dtype=field.dtype, name=field.name)
    return specs.BoundedArray(field.shape, field.dtype, field.low, field.high, name=field.name)


class PetEnvironment(dm_env.Environment):
    """The pet's forage task as a dm_env environment (one step is one tick).

    Args:
        task: the task (see :func:`embodied_pet.suite.load`).
    """

    def __init__(self, task: PetTask) -> None:
        self.task = task
        self._rng = np.random.default_rng(task.config["seed"])
        self._episodes = 0
        self._needs_reset = True
        self._observation_spec = {f.name: spec(f) for f in task.fields}

    def reset(self) -> dm_env.TimeStep:
        seed = self.task.config["seed"] if self._episodes == 0 else int(
            self._rng.integers(SEED_BOUND))
        self._episodes += 1
        self._needs_reset = False
        return dm_env.restart(self.task.reset(seed))

    def step(self, action: Any) -> dm_env.TimeStep:
        if self._needs_reset:
            return self.reset()
        obs, reward, terminated, truncated = self.task.step(action)
        if terminated:
            self._needs_reset = True
            return dm_env.termination(reward, obs)
        if truncated:
            self._needs_reset = True
            return dm_env.truncation(reward, obs)
        return dm_env.transition(reward, obs)

    def observation_spec(self) -> dict[str, specs.Array]:
        return dict(self._observation_spec)

    def action_spec(self) -> specs.DiscreteArray:
        return specs.DiscreteArray(len(MOVEMENTS), dtype=np.int64, name="action")

    def reward_spec(self) -> specs.Array:
        return specs.Array((), np.float64, name="reward")

    @property
    def physics(self) -> Any:
        """The MuJoCo pet's dm_control Physics (``physics.render()``); None on the grid."""
        return self.task.physics

    def render(self) -> np.ndarray:
        """A frame of the pet now, (height, width, 3) uint8."""
        return self.task.render()

    def close(self) -> None:
        self.task.close()
