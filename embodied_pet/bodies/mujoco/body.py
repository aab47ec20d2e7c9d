"""The embodied pet: binds Table I's primitives to a wheeled robot in MuJoCo.

- p1/p7 (p9): the food (ball) odor sampled at the three nose sites: p1 the mean reading, p7
  (p9) the direction up the concentration's gradient (:mod:`odor`); p2: the change of p1 over
  the last tick; p8: the heading from the chassis orientation.
- p3..p6 initiate a world-axis component of the movement; at the tick the low-level controller
  (:class:`controller.Drive`, with its bumper back-off reflex) drives along the composed
  direction (a diagonal is one straight movement) for ``tick_seconds``. An axis's Result is 0
  when, while aligned with the direction, the pet made less than ``block_fraction`` of the
  progress the drive model predicts along that axis (contact, no progress); turning towards a
  new direction expects no progress, so a turn is never reported as blocked.
- Eating: the food odor is saturated at the nose (every nose site in a dock's charging zone).
  Playing: the ball's odor is saturated at the nose (every nose site within ``ball_reach`` of
  the ball: the pet is at the toy, as the grid pet is on the toy's cell) on a tick the pet
  drives (it acts on the toy, as the grid pet's visit makes the toy hop). Both are decided by
  the senses, never by the ball's coordinates. A tick without a movement is never playing: a
  pet resting in a dock beside a resting ball would otherwise eat and play at once and keep
  both needs at 0 (a deadlock: nothing ever triggers).
- hunger = 1 - state of charge (:mod:`battery`); play falls 0.1 per playing tick and rises
  0.05 per tick otherwise, the paper's rates.

A tick without movement is one ``mj_step`` call of ``steps_per_tick`` steps; a moving tick runs
the controller once per control period (``control_substeps`` physics steps).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import mujoco
import numpy as np
from dm_control import mjcf

from embodied_pet.bodies.arena import odor
from embodied_pet.bodies.arena.body import RESULTS, ArenaBody
from embodied_pet.bodies.arena.compiled import CompiledScenes
from embodied_pet.bodies.arena.faults import Faults
from embodied_pet.bodies.arena.models import build_scene, model_dir, room_variant
from embodied_pet.bodies.arena.rooms import RoomSpec, random_start
from embodied_pet.bodies.mujoco.controller import ControllerConfig, Drive, heading_of
from embodied_pet.bodies.mujoco.physics import DriveLimits, PetPhysics
from embodied_pet.bodies.mujoco.settings import MujocoSettings
from embodied_pet.core.outcomes import Amplitude, Vector, change_of
from embodied_pet.errors import ConfigError
from embodied_pet.skills.movement import PRIMITIVE_AXES as AXES


def _compile(spec: RoomSpec) -> tuple[mjcf.RootElement, PetPhysics]:
    root = build_scene(spec)
    return root, PetPhysics.from_mjcf_model(root)


SCENES = CompiledScenes(_compile, model_dir)
"""The wheeled pet's compiled scenes in this process (:mod:`embodied_pet.bodies.arena.compiled`)."""


class MujocoBody(ArenaBody):
    """The wheeled pet in its room.

    Args:
        settings: every parameter of the body (see :class:`MujocoSettings`).
        seed: fixes the start pose, the ball position and the sensor and drive noise.
    """

    def __init__(self, settings: MujocoSettings | None = None, seed: int = 0) -> None:
        self.settings = s = settings or MujocoSettings()
        self.rng = np.random.default_rng(seed)
        spec = room_variant(s.room)
        own_start = s.start == "room" or (s.start == "auto" and bool(spec.obstacles))
        if not own_start:
            spec = random_start(spec, self.rng)
        self.spec = spec
        self.mjcf_model, self.physics = SCENES.get(spec)
        self.physics.place_pet(*spec.pet_start)
        self.physics.place_ball(*spec.ball)
        m = self._m = self.physics.model.ptr
        self._d = self.physics.data.ptr
        dt = float(m.opt.timestep)
        self.steps_per_tick = steps = round(s.tick_seconds / dt)
        period = s.control_substeps * dt
        if (steps < s.control_substeps or steps % s.control_substeps
                or abs(steps * dt - s.tick_seconds) > 1e-9 * max(1.0, s.tick_seconds)):
            near = max(1, round(s.tick_seconds / period)) * period
            raise ConfigError(
                f"mujoco.tick_seconds ({s.tick_seconds}) must be a whole number of control "
                f"periods (control_substeps {s.control_substeps} x the {dt:g} s physics step = "
                f"{period:g} s), e.g. {near:g}; it is never rounded")
        _check_drive(s.controller, self.physics.drive_speed_limits())
        self._controls = steps // s.control_substeps
        self._resolve(m)
        margin = (self.spec.skirting.obstacle_width * self.spec.scale
                  if s.odor_flow == "around" else None)
        self._odor_field(margin, ball_margin=margin)
        self._start(s.battery, own_start, s.initial_play)
        self.drive_joules = 0.0  # energy the drive has drawn so far (for calibration)
        self.odor_noise = s.odor_noise  # the sensor noise now (a fault may raise it for a while)
        self._faults = Faults(self, s.faults)
        self._sense()
        self._p2 = change_of(0.0)
        self._bind()

    def _resolve(self, m: mujoco.MjModel) -> None:
        """Index ranges the tick and the senses read, resolved by name once."""
        s = self.settings
        self._pet_q = int(m.jnt_qposadr[m.joint("pet_root").id])
        self._ball_q = int(m.jnt_qposadr[m.joint("ball_root").id])
        self._pet_v = int(m.jnt_dofadr[m.joint("pet_root").id])
        self._ball_v = int(m.jnt_dofadr[m.joint("ball_root").id])
        self._warning_numbers = self._d.warning.number
        self.drive = Drive(s.controller, m, self._d, mujoco.mj_step, s.control_substeps,
                           self._controls, s.aligned, self._toy_at_nose)

    @classmethod
    def from_config(cls, cfg: dict[str, Any]) -> MujocoBody:
        """The body for a run configuration (its ``mujoco`` section and seed)."""
        return cls(MujocoSettings.from_dict(cfg["mujoco"]), seed=cfg["seed"])

    # -- the Body protocol ------------------------------------------------------------------
    @property
    def tick_seconds(self) -> float:
        """Simulated seconds per tick."""
        return self.settings.tick_seconds

    def watch_periods(self, watcher: Callable[[], None] | None) -> bool:
        """Call ``watcher`` after every control period inside a tick (frames at their true
        simulated times); None stops."""
        self.drive.on_period = watcher
        return True

    def tick(self) -> None:
        """Drive for one tick, then charge, play, update needs and the sensory memory."""
        s = self.settings
        for fault in self._faults.before(self.tick_count):
            self._report("fault", fault)
        cx, cy = self._movement_now()
        q = self._pet_q
        x0, y0 = self._d.qpos[q:q + 2].tolist()
        driving = bool(cx or cy)
        if driving:
            gain = 1.0 + s.drive_noise * float(self.rng.standard_normal()) if s.drive_noise else 1.0
            work, travel, (ex, ey), (mx, my), pressed = self.drive.run(
                math.atan2(cy, cx), gain, self._toy >= odor.MAX_ODOR)
        else:
            work = travel = ex = ey = mx = my = 0.0
            pressed = None
            self.drive.coast()
        self._watch()
        least = s.min_expected_progress / (1.4142135623730951 if cx and cy else 1.0)  # per axis
        for sym, (ax, ay) in AXES.items():
            if (ax and ax == cx) or (ay and ay == cy):
                self._results[sym] = RESULTS[not self._blocked(
                    (ax, ay), (ex, ey, mx, my), pressed, least)]
        x1, y1 = self._d.qpos[q:q + 2].tolist()
        previous = self._p1.value
        self._sense()
        playing = driving and self._toy >= odor.MAX_ODOR
        docked = not playing and self._p1.value >= odor.MAX_ODOR
        self.drive_joules += self.battery.drive_energy(work, travel)
        self.battery.tick(work, travel, s.tick_seconds, docked)
        self.needs["play"].change(s.play_per_playing_tick if playing else s.play_per_idle_tick)
        self._p2 = change_of(self._p1.value - previous, s.change_dead_band)
        moved = math.hypot(x1 - x0, y1 - y0) > 0.02
        self.activity = ("playing" if playing else "eating" if docked
                         else "moving" if moved else "idle")
        self.tick_count += 1

    def _blocked(self, axis: tuple[int, int], progress: tuple[float, float, float, float],
                 pressed: tuple[float, float, float, float] | None, least: float) -> bool:
        """An axis is blocked when, while aligned, the pet made less than ``block_fraction`` of
        the progress the drive model predicts along it, or it ends the tick pressed against
        something (the bumper touches) at less than that fraction of the predicted speed.

        The second part catches a move that hits a wall halfway: the progress before the hit
        hides the stall, and a pet in a corner pocket then never learns that its detour's side
        is blocked too (it inched into the pocket, turned, and inched again, for good).
        """
        (ax, ay), (ex, ey, mx, my) = axis, progress
        fraction = self.settings.block_fraction
        expected = ex * ax + ey * ay
        if expected > least and mx * ax + my * ay < fraction * expected:
            return True
        if pressed is None:
            return False
        expected = pressed[0] * ax + pressed[1] * ay
        return (expected > least / self.settings.tick_seconds
                and pressed[2] * ax + pressed[3] * ay < fraction * expected)

    # -- state for the runner ---------------------------------------------------------------
    def pose(self) -> tuple[float, float, float, float]:
        x, y, yaw = self.physics.pet_pose()
        return x, y, math.cos(yaw), math.sin(yaw)

    def extras(self) -> tuple[float, float, float, float]:
        bx, by = self.physics.ball_position()
        return bx, by, self.battery.soc, self.physics.upright()

    # -- internals --------------------------------------------------------------------------
    def _sense(self) -> None:
        noses = self.physics.nose_positions().tolist()
        q = self._pet_q
        yaw = heading_of(*self._d.qpos[q + 3:q + 7].tolist())
        heading = (math.cos(yaw), math.sin(yaw))
        food, food_c = self._sample(noses, self._docks, self.physics.dock_radius,
                                    self._dock_routes, self._obstacles)
        ball_xy = self._ball_xy()
        ball, ball_c = self._sample(noses, [ball_xy], self.settings.ball_reach,
                                    self._ball_routes(ball_xy), self._ball_obstacles)
        self._p1 = Amplitude(sum(food) / len(food))
        self._toy = sum(ball) / len(ball)  # the ball's odor at the nose: playing when saturated
        self._p7 = Vector(*odor.direction(noses, food_c, heading))
        self._p9 = Vector(*odor.direction(noses, ball_c, heading))
        self._p8 = Vector(*heading)

    def _ball_xy(self) -> tuple[float, float]:
        b = self._ball_q
        return self._d.qpos[b], self._d.qpos[b + 1]

    def _toy_at_nose(self) -> bool:
        """Whether the ball's odor saturates every nose site now (the bumper reflex asks)."""
        noses = self.physics.nose_positions().tolist()
        ball = self._ball_xy()
        return min(odor.odor(noses, [ball], self.settings.ball_reach, self.settings.odor_length,
                             self._ball_obstacles, self._ball_routes(ball))) >= odor.MAX_ODOR


def _check_drive(c: ControllerConfig, limits: DriveLimits) -> None:
    """The controller's speeds must lie within the actuators' ranges: a speed the motors cannot
    reach would be capped without a word, and config.json would record what did not run."""
    fast = max(limits.forward[1], -limits.forward[0])
    for name in ("cruise_speed", "play_speed", "backoff_speed"):
        if getattr(c, name) > fast:
            raise ConfigError(f"mujoco.controller.{name} ({getattr(c, name)!r} m/s) exceeds the "
                              f"drive actuator's range, {fast:g} m/s; give at most {fast:g}")
    turn = max(limits.turn[1], -limits.turn[0])
    if c.max_turn_rate > turn:
        raise ConfigError(f"mujoco.controller.max_turn_rate ({c.max_turn_rate!r} rad/s) exceeds "
                          f"the turn actuator's range, {turn:g} rad/s; give at most {turn:g}")
