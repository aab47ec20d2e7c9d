"""The pet's tasks as dm_env environments, loaded like dm_control's suite.

::

    from embodied_pet import suite
    env = suite.load(task="forage", seed=0)  # the MuJoCo pet; body= names another
    timestep = env.reset()
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from embodied_pet.bodies import registry
from embodied_pet.envs.dm import PetEnvironment
from embodied_pet.envs.task import REWARDS, TASKS, PetTask

ALL_TASKS = tuple((body, task) for body in registry.names() for task in TASKS)
"""Every (built-in body, task) pair ``load`` accepts (a plug-in body runs every task too)."""


def load(body: str = registry.DEFAULT_BODY, task: str = "forage", room: str | None = None,
         seed: int | None = None, *, ticks: int | None = None, library: str | None = None,
         config: Mapping[str, Any] | str | Path | None = None, pixels: bool = False,
         size: tuple[int, int] = (320, 240), camera: str | None = None,
         quality: str = "fast", reward: str = REWARDS[0]) -> PetEnvironment:
    """A dm_env environment of ``task`` on ``body``.

    Args:
        body: a registered body (``mujoco``, ``grid``) or a plug-in (``module:attr``,
            ``path/to/file.py:attr``).
        task: ``forage``.
        room: a room of the body, or ``default``.
        seed: the first episode's seed (later ones are drawn from a generator it seeds).
        ticks: the tick limit (truncation; default 2000).
        library, config: the step library and run-configuration fields (as for
            ``embodied-pet run --library/--config``).
        pixels, size, camera, quality: a rendered ``pixels`` observation and how it is drawn.
        reward: ``comfort`` (the default) or ``drive_reduction``, as in the Gymnasium env (see
            :mod:`embodied_pet.envs.task`).

    Raises:
        ConfigError: an unknown body, task, room or reward (or a bad field), naming the value
            and the allowed ones.
    """
    return PetEnvironment(PetTask(config, body=body, room=room, seed=seed, ticks=ticks,
                                  library=library, task=task, pixels=pixels, size=size,
                                  camera=camera, quality=quality, reward=reward))
