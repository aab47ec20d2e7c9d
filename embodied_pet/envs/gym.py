"""The pet as a Gymnasium environment, ``embodied_pet/Pet-v0``: a thin adapter over :class:`PetTask`.

Observation and action spaces are those of :mod:`embodied_pet.envs.interface` (a ``Dict`` of the
nine primitives' outcomes and the needs, ``Discrete(9)`` movements). ``reset(seed=S)`` starts
the episode ``embodied-pet run --seed S`` runs; ``reset()`` without a seed starts the
configuration's seed first, then seeds drawn from the env's generator. ``step()`` after the
episode terminated or was truncated raises :class:`~embodied_pet.envs.task.EpisodeEnded`.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

from embodied_pet.bodies import registry
from embodied_pet.envs.interface import MOVEMENTS, Field
from embodied_pet.envs.task import SEED_BOUND, EpisodeEnded, PetTask
from embodied_pet.errors import ConfigError, check_one_of

RENDER_MODES = ("rgb_array",)


def space(field: Field) -> spaces.Space[Any]:
    """The Gymnasium space of an observation field."""
    if field.discrete:
        return spaces.Discrete(int(field.high - field.low) + 1, start=int(field.low))
    return spaces.Box(field.low, field.high, field.shape, field.dtype)


class PetEnv(gymnasium.Env[dict[str, Any], np.int64]):
    """The pet's forage task as a Gymnasium environment (one step is one tick).

    Args:
        body: a registered body (``mujoco``, ``grid``) or a plug-in (``module:attr``,
            ``path/to/file.py:attr``).
        render_mode: ``rgb_array`` or None.
        room, seed, ticks, library, config, task, pixels, size, camera, quality: as for
            :class:`~embodied_pet.envs.task.PetTask`.
    """

    metadata = {"render_modes": list(RENDER_MODES), "render_fps": 2}  # noqa: RUF012 - Gymnasium's

    def __init__(self, body: str = registry.DEFAULT_BODY, render_mode: str | None = None, *,
                 room: str | None = None, seed: int | None = None, ticks: int | None = None,
                 library: str | None = None, config: Mapping[str, Any] | str | Path | None = None,
                 task: str = "forage", pixels: bool = False, size: tuple[int, int] = (320, 240),
                 camera: str | None = None, quality: str = "fast") -> None:
        check_one_of("render_mode", render_mode, (None, *RENDER_MODES))
        self.task = PetTask(config, body=body, room=room, seed=seed, ticks=ticks, library=library,
                            task=task, pixels=pixels, size=size, camera=camera, quality=quality,
                            render=render_mode is not None)
        self.render_mode = render_mode
        self.observation_space = spaces.Dict([(f.name, space(f)) for f in self.task.fields])
        self.action_space = spaces.Discrete(len(MOVEMENTS))
        seconds = self.task.run.settings.tick_seconds
        self.metadata = {**self.metadata, "render_fps": 1.0 / seconds}
        self._first = True

    def reset(self, *, seed: int | None = None,
              options: dict[str, Any] | None = None) -> tuple[dict[str, Any], dict[str, Any]]:
        if options:
            raise ConfigError(f"reset options {sorted(options)} are not supported; allowed: none")
        if seed is None and self._first:
            seed = self.task.config["seed"]
        super().reset(seed=seed)
        self._first = False
        episode = seed if seed is not None else int(self.np_random.integers(SEED_BOUND))
        obs = self.task.reset(episode)
        return obs, {**self._info(), "seed": episode}

    def step(self, action: Any) -> tuple[dict[str, Any], float, bool, bool, dict[str, Any]]:
        obs, reward, terminated, truncated = self.task.step(action)
        info = self._info()
        if terminated or truncated:
            info["ended"] = self.task.ended
        return obs, float(reward), terminated, truncated, info

    def render(self) -> np.ndarray | None:  # type: ignore[override]
        if self.render_mode is None:
            gymnasium.logger.warn("render() without a render_mode: make the env with "
                                  "render_mode='rgb_array'")
            return None
        if self.task.body is None:
            raise EpisodeEnded("render() before reset(): call reset() first")
        return self.task.render()

    def close(self) -> None:
        self.task.close()

    def _info(self) -> dict[str, Any]:
        task = self.task
        return {"tick": task.tick, "time": float(task._body().time), "activity": task.activity,
                "drive": task.drive_level}


def task_of(env: gymnasium.Env[Any, Any]) -> PetTask:
    """The task under a (wrapped) pet env.

    Raises:
        TypeError: ``env`` is not a pet env.
    """
    unwrapped = env.unwrapped
    if not isinstance(unwrapped, PetEnv):
        raise TypeError(f"{env} is not a PetEnv (embodied_pet/Pet-v0)")
    return unwrapped.task
