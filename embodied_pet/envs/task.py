"""The forage task on one body: the one place the dm_env and the Gymnasium interfaces step.

A :class:`PetTask` builds the body from a validated run configuration (the runner's: rooms,
seeds, rates and ``--config``-style overrides mean the same here), and for each env step it
initiates the action's motor primitives, advances the body one tick, updates the step
library's derived needs and reads the observation (:mod:`embodied_pet.envs.interface`).

- **Reward** (``reward=``, one of :data:`REWARDS`), from the *drive*: the Euclidean norm of the
  need levels above their rest level, 0 (the goal level of every need in the paper's steps:
  hunger is 0, play is 0), at most ``sqrt(N)`` for N needs in [0, 1].

  - ``comfort`` (the default): ``1 - drive(after) / sqrt(N)`` per tick, in [0, 1]. An
    episode's return is its ticks times one minus its mean normalised drive, so it tells
    policies apart by how low they keep the needs *and* how long the battery lasts. Each tick
    is worth at least 0, so ending an episode early never pays (with minus the drive per tick
    it would: the quickest way to a high return is to empty the battery).
  - ``drive_reduction`` (Keramati & Gutkin's homeostatic RL): ``drive(before) - drive(after)``.
    Undiscounted, a return telescopes to ``drive(first) - drive(last)``: every episode that ends
    with the battery empty and every need at 1 returns ``-sqrt(N)`` whatever the policy did;
    discounted, it rewards keeping the drive low early.

  Whichever reward, :attr:`PetTask.ret` is the episode's return so far and
  :attr:`PetTask.mean_drive` its drive averaged over the ticks (what says how well a policy
  keeps the pet's needs down).
- **Termination**: the battery is empty (``hunger`` reaches 1; on the MuJoCo pet hunger is
  1 - state of charge) or the pet tips over (the chassis' up axis more than 60 degrees from
  vertical: ``physics.upright() < 0.5``, the MuJoCo body's ``tipped_over`` watchdog: a
  violation that ``ends_episode``). The body's other watchdogs (a body out of the room or
  above ``max_speed``, a MuJoCo warning) raise
  :class:`~embodied_pet.errors.SimulationError`, as a diverged dm_control physics does.
- **Truncation**: after the configuration's ``ticks`` (default 2000).
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from embodied_pet import config as config_mod
from embodied_pet.bodies.contract import QUALITIES, Body, FrameSource
from embodied_pet.bodies.kind import BodyKind
from embodied_pet.config import RunConfig
from embodied_pet.config.checks import integer
from embodied_pet.core.conditions import Tolerance
from embodied_pet.core.needs import DerivedNeeds
from embodied_pet.envs.frames import frame_source, select_gl
from embodied_pet.envs.interface import (
    PRIMITIVES_OF,
    Field,
    check_action,
    encode,
    encode_level,
    fields,
)
from embodied_pet.errors import ConfigError, SimulationError, check_one_of
from embodied_pet.skills.pet import PRIMITIVES

TASKS = ("forage",)
"""The tasks: ``forage``, the paper's pet keeping its needs low (eat at the docks, play)."""

REST_LEVEL = 0.0
"""Every need's rest level: the drive counts how far the needs are above it."""


REWARDS = ("comfort", "drive_reduction")
"""The rewards (see the module docstring); the first is the default."""

SEED_BOUND = 2**31 - 1
"""Episode seeds drawn from an env's random generator lie in [0, SEED_BOUND) (below
:data:`~embodied_pet.config.MAX_SEED`, the bound of every seed)."""

TRAIL = 40  # recent positions a grid frame draws


class EpisodeEnded(RuntimeError):
    """``step()`` after the episode terminated or was truncated, without ``reset()``."""


def check_seed(seed: Any) -> int:
    """``seed`` as an int: an episode's seed is an integer in [0, MAX_SEED], as ``run --seed``'s.

    Raises:
        ConfigError: (a ValueError) another value, naming it and the bound.
    """
    value = int(seed) if isinstance(seed, np.integer) else seed
    integer(value, "seed", 0, config_mod.MAX_SEED)
    return int(value)


def task_config(config: Mapping[str, Any] | str | Path | None = None, *, body: str | None = None,
                room: str | None = None, seed: int | None = None, ticks: int | None = None,
                library: str | None = None) -> dict[str, Any]:
    """A validated run configuration for an env: the library's defaults, then ``config`` (the
    fields of a ``--config`` file, as a mapping or the file's path), then the keywords; video
    and recording off.

    Args:
        body: a registered body (``mujoco``, ``grid``) or a plug-in (``module:attr``,
            ``path/to/file.py:attr``).
        room: a room of the body (MuJoCo: default, blocked, three_docks, small; grid: open,
            wall), or ``default`` for the body's default room.
        seed: the first episode's seed.
        ticks: the tick limit (truncation).
        library: a step library, ``module:attr`` or ``path/to/file.py:attr``.

    Raises:
        ConfigError: an unknown body, room or field, or a value out of range; the message
            names the value and the allowed ones.
    """
    cfg = config_mod.resolve(config, library, body)
    kind = config_mod.body_kind(cfg)
    if room is not None:
        kind.place(cfg, room)
    cfg.update(seed=cfg["seed"] if seed is None else seed,
               ticks=cfg["ticks"] if ticks is None else ticks)
    cfg["record"].update(video=False, rerun=False, rerun_images=False)
    if kind.watchdog_field is not None:  # ``_end`` decides: tipping over terminates
        cfg[kind.name][kind.watchdog_field] = "report"
    return config_mod.validate(cfg)


def drive(levels: Iterable[float]) -> float:
    """The Euclidean norm of the need levels above :data:`REST_LEVEL`."""
    return math.sqrt(sum(max(0.0, v - REST_LEVEL) ** 2 for v in levels))


class PetTask:
    """The forage task on one body, episode after episode.

    Args:
        config, body, room, seed, ticks, library: the run configuration (see
            :func:`task_config`); ``seed`` is the first episode's.
        task: the task's name (``forage``).
        pixels: add the ``pixels`` field (a rendered frame) to every observation.
        size: (width, height) of rendered frames.
        camera: the body's camera (the MuJoCo pet: overview, chase, follow; default its
            first); a body without cameras (the grid) draws itself.
        quality: the MuJoCo render preset (fast, balanced, high).
        render: frames will be rendered (the GL backend is chosen now, before MuJoCo loads).
        reward: one of :data:`REWARDS` (see the module docstring).

    Raises:
        ConfigError: a bad body, room, task, reward or field, naming the value and the allowed
            ones.
    """

    def __init__(self, config: Mapping[str, Any] | str | Path | None = None, *,
                 body: str | None = None, room: str | None = None, seed: int | None = None,
                 ticks: int | None = None, library: str | None = None, task: str = "forage",
                 pixels: bool = False, size: tuple[int, int] = (320, 240),
                 camera: str | None = None, quality: str = "fast",
                 render: bool = False, reward: str = REWARDS[0]) -> None:
        check_one_of("task", task, TASKS)
        check_one_of("reward", reward, REWARDS)
        self.reward = reward
        self.config = task_config(config, body=body, room=room, seed=seed, ticks=ticks,
                                  library=library)
        self.name = task
        self.run: RunConfig = config_mod.typed(self.config)
        self.library = self.run.step_library
        self.kind: BodyKind = self.run.kind
        self.ticks: int = self.run.ticks
        self.tolerance = Tolerance(heading_deg=self.run.heading_tolerance_deg)
        kind = self.kind
        if camera is None:
            camera = kind.cameras[0] if kind.cameras else ""
        elif kind.cameras:
            check_one_of(f"camera (of the {kind.name} body)", camera, kind.cameras)
        check_one_of("quality", quality, QUALITIES)
        ok = (isinstance(size, (tuple, list)) and len(size) == 2
              and all(isinstance(v, int) and not isinstance(v, bool) and v > 0 for v in size))
        if not ok:
            raise ConfigError(f"size must be (width, height) in pixels, got {size!r}")
        self.size, self.camera, self.quality = (size[0], size[1]), camera, quality
        self.pixels = pixels
        self.fields: tuple[Field, ...] = fields(PRIMITIVES, self.library.needs,
                                                self.size if pixels else None)
        self._primitive_fields = tuple(f.name for f in self.fields if f.name in PRIMITIVES)
        self.body: Body | None = None
        self.physics: Any = None  # the body's dm_control Physics (the MuJoCo pet's); or None
        self.seed: int | None = None
        self.tick = 0
        self.ended: str | None = None  # why the episode ended, once it has
        self.derived = DerivedNeeds(self.library.derived_needs, self.tolerance)
        self.ret = 0.0  # the episode's return so far
        self._drive = 0.0
        self._drive_sum = 0.0  # of the drive after each tick of the episode
        self._max_drive = math.sqrt(len(self.library.needs)) or 1.0  # every need at 1
        self._trail: deque[tuple[float, float, str]] = deque(maxlen=TRAIL)
        self._frames: FrameSource | None = None
        self._frame: tuple[int, np.ndarray] | None = None
        if kind.gl and (pixels or render):
            select_gl()  # before MuJoCo is imported, so EGL then OSMesa can be tried

    # -- episodes ---------------------------------------------------------------------------
    def reset(self, seed: int) -> dict[str, Any]:
        """Start an episode with a fresh body built for ``seed``; returns its first observation.

        Raises:
            ConfigError: ``seed`` is not an integer in [0, MAX_SEED] (:func:`check_seed`).
        """
        seed = check_seed(seed)
        self._close_episode()
        kind = self.kind
        body = kind.make(self.run.settings, seed)
        self.library.check(body.primitives, body.need_names, kind.name)
        self.body, self.seed, self.tick, self.ended = body, seed, 0, None
        self.physics = body.physics
        self.derived = DerivedNeeds(self.library.derived_needs, self.tolerance)
        self._drive = drive([self.need(n) for n in self.library.needs])
        self.ret = self._drive_sum = 0.0
        return self.observation()

    def step(self, action: Any) -> tuple[dict[str, Any], float, bool, bool]:
        """Initiate the action's movement, advance one tick; (observation, reward, terminated,
        truncated).

        Raises:
            ActionError: the action is not one of the nine movements.
            EpisodeEnded: the episode has ended (or never started); reset first.
        """
        body = self.body
        if body is None:
            raise EpisodeEnded("step() before reset(): call reset() first")
        if self.ended is not None:
            raise EpisodeEnded(f"step() after the episode ended ({self.ended} at tick "
                               f"{self.tick}); call reset() first")
        for symbol in PRIMITIVES_OF[check_action(action)]:
            initiate = body.primitives[symbol].initiate
            assert initiate is not None  # a motor primitive (the library checked the body)
            initiate()
        body.tick()
        if self.derived.levels:
            self.derived.update(body.primitives, self.need)
        self.tick += 1
        x, y, _, _ = body.pose()  # the frames' trail (a body drawn without a physics)
        self._trail.append((x, y, self.activity))
        before, self._drive = self._drive, drive([self.need(n) for n in self.library.needs])
        self._drive_sum += self._drive
        if self.reward == "comfort":
            reward = 1.0 - self._drive / self._max_drive
        else:
            reward = before - self._drive
        self.ret += reward
        self.ended = self._end()
        terminated = self.ended is not None
        truncated = not terminated and self.tick >= self.ticks
        if truncated:
            self.ended = "tick limit"
        return self.observation(), reward, terminated, truncated

    def close(self) -> None:
        """Free the episode's body and frame source (idempotent)."""
        self._close_episode(closing=True)
        self.body = self.physics = None

    # -- what the episode is now --------------------------------------------------------------
    def need(self, name: str) -> float:
        """A need's level now: a derived one, else the body's."""
        level = self.derived.levels.get(name)
        return level.value if level is not None else self._body().need(name)

    @property
    def activity(self) -> str:
        """What the pet did in the last tick (eating, playing, moving, idle, a derived need's)."""
        return self.derived.activity(self._body().activity)

    @property
    def drive_level(self) -> float:
        """The drive now (see the module docstring)."""
        return self._drive

    @property
    def mean_drive(self) -> float:
        """The drive after each tick of the episode, averaged (the drive now before the first
        tick)."""
        return self._drive_sum / self.tick if self.tick else self._drive

    def episode_stats(self) -> dict[str, float | int]:
        """The episode so far in the style of Gymnasium's ``RecordEpisodeStatistics``: ``r``
        the return, ``l`` the ticks, and ``mean_drive``."""
        return {"r": self.ret, "l": self.tick, "mean_drive": self.mean_drive}

    def observation(self) -> dict[str, Any]:
        """The observation now: fresh arrays, in the order of :attr:`fields`."""
        primitives = self._body().primitives
        obs: dict[str, Any] = {s: encode(primitives[s].read()) for s in self._primitive_fields}
        for n in self.library.needs:
            obs[n] = encode_level(self.need(n))
        if self.pixels:
            obs["pixels"] = self.render()
        return obs

    def render(self) -> np.ndarray:
        """A frame of the pet now, a new (height, width, 3) uint8 array: the MuJoCo camera
        through dm_control's ``physics.render``, or the grid room drawn with numpy."""
        if self.body is None:
            raise EpisodeEnded("render() before reset()")
        if self._frame is not None and self._frame[0] == self.tick:
            return self._frame[1].copy()
        if self._frames is None:
            self._frames = frame_source(self.kind, self.body, self.library, self.size,
                                        self.camera, self.quality)
        frame = self._frames.render(self._trail)
        self._frame = (self.tick, frame)
        return frame.copy()

    # -- internals --------------------------------------------------------------------------
    def _body(self) -> Body:
        if self.body is None:
            raise EpisodeEnded("no episode yet: call reset() first")
        return self.body

    def _end(self) -> str | None:
        """Why the episode terminates now, or None."""
        if "hunger" in self.library.needs and self.need("hunger") >= 1.0:
            return "battery empty"
        for v in self._body().violations:  # the body's watchdogs only report here
            if v.ends_episode:  # the pet fell over: a state the episode ends in
                return v.check.replace("_", " ")
            if v.stops:  # out of the room, too fast: the physics went wrong, as before
                raise SimulationError(v.message)
        return None

    def _close_episode(self, closing: bool = False) -> None:
        if self._frames is not None:
            self._frames.close()
        if self.body is not None and closing:
            # a caller's physics.render() GL contexts: left to dm_control's exit hook, OSMesa's
            # would be freed after the executor it needs has shut down; a caller's reference
            # to an earlier episode's physics stays usable until the env closes
            self.body.close()
        self._frames, self._frame = None, None
        self._trail.clear()
