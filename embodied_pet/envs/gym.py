"""The pet as a Gymnasium environment, ``embodied_pet/Pet-v0``: a thin adapter over :class:`PetTask`.

Observation and action spaces are those of :mod:`embodied_pet.envs.interface` (a ``Dict`` of the
nine primitives' outcomes and the needs, each a 1-d ``Box`` or a ``Discrete`` from 0;
``Discrete(9)`` movements): Gymnasium's and Stable-Baselines3's checkers pass, and SB3's
``MultiInputPolicy`` takes it as it is. ``reset(seed=S)`` starts the episode ``embodied-pet run
--seed S`` runs (S in [0, :data:`~embodied_pet.config.MAX_SEED`], as ``run`` bounds it; another
seed is a ValueError); ``reset()`` without a seed starts the configuration's seed (plus the
copy's ``index`` in a vector env) first, then seeds drawn from the env's generator. ``step()``
after the episode terminated or was truncated raises :class:`~embodied_pet.envs.task.EpisodeEnded`.

**Vector envs.** ``gymnasium.make_vec("embodied_pet/Pet-v0", num_envs=N, ...)`` (no
``vectorization_mode``) goes through :func:`make_vector`, which gives copy ``i`` ``index=i``: an
unseeded first reset starts the seeds ``seed + i`` (``seed``: the configuration's), as
``reset(seed=S)`` of any vector env starts ``S + i`` (Gymnasium's convention); each copy then
draws its later seeds (resets, autoresets) from its own generator, so the copies stay distinct
and the whole sequence repeats for the same seed. An explicit ``vectorization_mode="sync"`` or
``"async"`` builds copies that cannot know their index: give their first reset a seed.

**Episode statistics.** The last step of an episode (terminated or truncated) adds to ``info``
``mean_drive`` (the drive averaged over the episode's ticks) and ``episode_stats``, ``{"r":
return, "l": ticks, "mean_drive": ...}`` in the style of ``RecordEpisodeStatistics``'s
``episode`` (a key of its own, so that wrapper and SB3's ``Monitor`` still add theirs;
``Monitor(env, info_keywords=("mean_drive",))`` logs the mean drive).
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

from embodied_pet.bodies import registry
from embodied_pet.config import MAX_SEED
from embodied_pet.envs.interface import MOVEMENTS, Field
from embodied_pet.envs.task import REWARDS, SEED_BOUND, EpisodeEnded, PetTask, check_seed
from embodied_pet.errors import ConfigError, check_one_of

ENV_ID = "embodied_pet/Pet-v0"
"""The env's Gymnasium id (registered when :mod:`embodied_pet.envs` is imported)."""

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
        room, seed, ticks, library, config, task, pixels, size, camera, quality, reward: as for
            :class:`~embodied_pet.envs.task.PetTask` (``reward``: ``comfort``, the default, or
            ``drive_reduction``).
        index: the env's copy number in a vector env (:func:`make_vector` gives it): an
            unseeded first reset starts the configuration's seed + ``index``.
    """

    metadata = {"render_modes": list(RENDER_MODES), "render_fps": 2}  # noqa: RUF012 - Gymnasium's

    def __init__(self, body: str = registry.DEFAULT_BODY, render_mode: str | None = None, *,
                 room: str | None = None, seed: int | None = None, ticks: int | None = None,
                 library: str | None = None, config: Mapping[str, Any] | str | Path | None = None,
                 task: str = "forage", pixels: bool = False, size: tuple[int, int] = (320, 240),
                 camera: str | None = None, quality: str = "fast", reward: str = REWARDS[0],
                 index: int = 0) -> None:
        check_one_of("render_mode", render_mode, (None, *RENDER_MODES))
        if not isinstance(index, (int, np.integer)) or isinstance(index, bool) or index < 0:
            raise ConfigError(f"index must be an integer >= 0, got {index!r}")
        self.task = PetTask(config, body=body, room=room, seed=seed, ticks=ticks, library=library,
                            task=task, pixels=pixels, size=size, camera=camera, quality=quality,
                            render=render_mode is not None, reward=reward)
        self.index = int(index)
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
            seed = self._first_seed()
        if seed is not None:  # before Gymnasium's generator takes any integer >= 0
            seed = check_seed(seed)
        super().reset(seed=seed)
        self._first = False
        episode = seed if seed is not None else int(self.np_random.integers(SEED_BOUND))
        obs = self.task.reset(episode)
        return obs, {**self._info(), "seed": episode}

    def _first_seed(self) -> int:
        """An unseeded first reset's seed: the configuration's + the copy's index."""
        first = int(self.task.config["seed"]) + self.index
        if first > MAX_SEED:
            raise ConfigError(f"seed {self.task.config['seed']} + index {self.index} makes the "
                              f"first episode's seed {first}, above the largest seed, "
                              f"{MAX_SEED:,}: give a lower seed or reset(seed=...)")
        return first

    def step(self, action: Any) -> tuple[dict[str, Any], float, bool, bool, dict[str, Any]]:
        obs, reward, terminated, truncated = self.task.step(action)
        info = self._info()
        if terminated or truncated:
            stats = self.task.episode_stats()
            info.update(ended=self.task.ended, mean_drive=stats["mean_drive"],
                        episode_stats=stats)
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


def make_vector(num_envs: int = 1, *, asynchronous: bool = False,
                **kwargs: Any) -> gymnasium.vector.VectorEnv:
    """``num_envs`` copies of the env, copy ``i`` made with ``index=i`` (see the module
    docstring): what ``gymnasium.make_vec("embodied_pet/Pet-v0", num_envs, ...)`` returns when
    no ``vectorization_mode`` is named.

    Args:
        asynchronous: each copy in its own process (``AsyncVectorEnv``), else all in this one
            (``SyncVectorEnv``).
        kwargs: the env's keyword arguments (``body``, ``ticks``, ...), as for ``make``.
    """
    if not isinstance(num_envs, int) or isinstance(num_envs, bool) or num_envs < 1:
        raise ConfigError(f"num_envs must be an integer >= 1, got {num_envs!r}")
    if "index" in kwargs:
        raise ConfigError("make_vector gives each copy its index; do not pass index")
    fns = [functools.partial(gymnasium.make, ENV_ID, **kwargs, index=i) for i in range(num_envs)]
    if asynchronous:
        return gymnasium.vector.AsyncVectorEnv(fns)
    return gymnasium.vector.SyncVectorEnv(fns)
