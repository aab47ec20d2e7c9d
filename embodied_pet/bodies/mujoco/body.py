"""The embodied pet: binds Table I's primitives to a wheeled robot in MuJoCo.

- p1/p7 (p9): the food (ball) odor sampled at the three nose sites, its mean and the direction
  up its gradient; p2: the change of p1 over the last tick; p8: the heading from the chassis
  orientation (IMU frame).
- p3..p6 initiate a world-axis component of the movement; at the tick the low-level controller
  drives along the composed direction (a diagonal is one straight movement) for ``tick_seconds``.
  An axis's Result is 0 when the pet made less than ``block_fraction`` of the progress the
  controller commanded along it while aligned with the direction (contact, no progress);
  turning towards a new direction expects no progress.
- hunger = 1 - state of charge (:mod:`battery`); play falls 0.1 per tick touching the ball and
  rises 0.05 per tick otherwise, the paper's rates.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import mujoco
import numpy as np

from embodied_pet.bodies.mujoco import odor
from embodied_pet.bodies.mujoco.battery import Battery
from embodied_pet.bodies.mujoco.controller import drive_command, wrap
from embodied_pet.bodies.mujoco.models import RoomSpec, build_scene, room_variant
from embodied_pet.bodies.mujoco.physics import PetPhysics
from embodied_pet.bodies.mujoco.settings import MujocoSettings
from embodied_pet.core.needs import Need
from embodied_pet.core.outcomes import Amplitude, Result, Vector, change_of
from embodied_pet.core.primitives import Primitive, bind
from embodied_pet.skills.pet import PRIMITIVES

AXES = {"p3": (1, 0), "p4": (-1, 0), "p5": (0, 1), "p6": (0, -1)}
_RESULTS = (Result(0), Result(1))


class SimulationError(RuntimeError):
    """The physics diverged or MuJoCo raised a warning; the run stops instead of resetting."""


def _start_positions(spec: RoomSpec, rng: np.random.Generator) -> RoomSpec:
    """The room with a seeded random start pose for the pet and the ball, clear of docks."""
    hx, hy = spec.size[0] / 2 - 0.35, spec.size[1] / 2 - 0.35
    docks = np.array(spec.docks)
    for _ in range(1000):
        x, y = rng.uniform(-hx, hx), rng.uniform(-hy, hy)
        bx, by = rng.uniform(-hx, hx), rng.uniform(0.0, hy)
        clear = np.hypot(*(docks - (x, y)).T).min() > 0.7 and math.hypot(bx - x, by - y) > 0.6
        if clear and np.hypot(*(docks - (bx, by)).T).min() > 0.6:
            return dataclasses.replace(spec, ball=(float(bx), float(by)),
                                       pet_start=(float(x), float(y), float(rng.uniform(-math.pi, math.pi))))
    return spec


class MujocoBody:
    """The wheeled pet in its room.

    Args:
        settings: every parameter of the body (see :class:`MujocoSettings`).
        seed: fixes the start pose, the ball position and the sensor and drive noise.
    """

    extra_columns = ("ball_x", "ball_y", "soc", "upright")

    def __init__(self, settings: MujocoSettings | None = None, seed: int = 0) -> None:
        self.settings = s = settings or MujocoSettings()
        self.rng = np.random.default_rng(seed)
        spec = room_variant(s.room)
        own_start = s.start == "room" or (s.start == "auto" and bool(spec.obstacles))
        if not own_start:
            spec = _start_positions(spec, self.rng)
        self.spec = spec
        self.mjcf_model = build_scene(spec)
        self.physics = PetPhysics.from_mjcf_model(self.mjcf_model)
        self.physics.place_pet(*spec.pet_start)
        self.physics.place_ball(*spec.ball)
        self._m, self._d = self.physics.model.ptr, self.physics.data.ptr
        dt = float(self._m.opt.timestep)
        steps = round(s.tick_seconds / dt)
        if steps % s.control_substeps:
            raise ValueError(
                f"mujoco.tick_seconds ({s.tick_seconds}) must be a multiple of control_substeps "
                f"({s.control_substeps}) physics steps of {dt} s")
        self._controls = steps // s.control_substeps
        self._ctrl_dt = s.control_substeps * dt
        self._docks = self.physics.dock_positions()
        self.battery = Battery(s.battery)
        if own_start and spec.start_hunger is not None:
            self.battery.soc = 1.0 - spec.start_hunger
        self.needs = {"hunger": Need("hunger", self.battery.hunger),
                      "play": Need("play", s.initial_play)}
        self.tick_count = 0
        self.activity = "idle"
        self._command = [0, 0]
        self._results = {sym: _RESULTS[1] for sym in AXES}
        self._sense()
        self._p2 = change_of(0.0)
        functions = {"p1": lambda: self._p1, "p2": lambda: self._p2, "p7": lambda: self._p7,
                     "p8": lambda: self._p8, "p9": lambda: self._p9,
                     **{sym: (lambda sym=sym: self._results[sym]) for sym in AXES}}
        initiators = {sym: (lambda a=a: self._initiate(a)) for sym, a in AXES.items()}
        self.primitives: dict[str, Primitive] = bind(PRIMITIVES, functions, initiators)

    @classmethod
    def from_config(cls, cfg: dict[str, Any]) -> MujocoBody:
        """The body for a run configuration (its ``mujoco`` section and seed)."""
        return cls(MujocoSettings.from_dict(cfg["mujoco"]), seed=cfg["seed"])

    # -- the Body protocol ------------------------------------------------------------------
    def need(self, name: str) -> float:
        return self.needs[name].value

    @property
    def time(self) -> float:
        return float(self._d.time)

    def tick(self) -> None:
        """Drive for one tick, then charge, play, update needs and the sensory memory."""
        s, phys = self.settings, self.physics
        cx, cy = self._command
        self._command = [0, 0]
        target = math.atan2(cy, cx) if (cx or cy) else None
        x0, y0, _ = phys.pet_pose()
        gain = 1.0 + s.drive_noise * float(self.rng.standard_normal()) if s.drive_noise else 1.0
        ex = ey = work = 0.0
        touched = False
        m, d, n = self._m, self._d, s.control_substeps
        for _ in range(self._controls):
            _, _, yaw = phys.pet_pose()
            forward, turn = drive_command(s.controller, yaw, target)
            phys.set_drive(forward * gain, turn)
            mujoco.mj_step(m, d, n)
            work += phys.motor_power() * self._ctrl_dt
            touched = touched or phys.pet_ball_contact()
            if target is not None and abs(wrap(target - yaw)) < s.aligned:
                ex += forward * self._ctrl_dt * math.cos(yaw)
                ey += forward * self._ctrl_dt * math.sin(yaw)
        self._check_health()
        x1, y1, _ = phys.pet_pose()
        dx, dy = x1 - x0, y1 - y0
        for sym, (ax, ay) in AXES.items():
            if (ax and ax == cx) or (ay and ay == cy):
                expected = ex * ax + ey * ay
                blocked = expected > s.min_expected_progress and \
                    dx * ax + dy * ay < s.block_fraction * expected
                self._results[sym] = _RESULTS[not blocked]
        previous = self._p1.value
        self._sense()
        docked = self._p1.value >= odor.MAX_ODOR
        self.battery.tick(work, s.tick_seconds, docked)
        self.needs["hunger"].value = self.battery.hunger
        self.needs["play"].change(s.play_per_playing_tick if touched else s.play_per_idle_tick)
        self._p2 = change_of(self._p1.value - previous, s.change_dead_band)
        moved = math.hypot(dx, dy) > 0.02
        self.activity = ("playing" if touched else "eating" if docked
                         else "moving" if moved else "idle")
        self.tick_count += 1

    # -- state for the runner ---------------------------------------------------------------
    def pose(self) -> tuple[float, float, float, float]:
        x, y, yaw = self.physics.pet_pose()
        return x, y, math.cos(yaw), math.sin(yaw)

    def extras(self) -> tuple[float, float, float, float]:
        bx, by = self.physics.ball_position()
        return bx, by, self.battery.soc, self.physics.upright()

    def describe(self) -> dict[str, Any]:
        sp = self.spec
        return {"variant": self.settings.room, "size": list(sp.size),
                "docks": [list(p) for p in sp.docks], "dock_radius": self.physics.dock_radius,
                "obstacles": [{"center": list(o.center), "half_size": list(o.half_size)}
                              for o in sp.obstacles],
                "pet_start": list(sp.pet_start), "ball_start": list(sp.ball),
                "timestep": float(self._m.opt.timestep), "mujoco": mujoco.__version__,
                "settings": self.settings.to_dict()}

    def figure_geometry(self) -> dict[str, Any]:
        hx, hy = self.spec.size[0] / 2, self.spec.size[1] / 2
        walls = [(o.center[0] - o.half_size[0], o.center[1] - o.half_size[1],
                  2 * o.half_size[0], 2 * o.half_size[1]) for o in self.spec.obstacles]
        return {"food": [tuple(p) for p in self.spec.docks], "extent": (-hx, hx, -hy, hy),
                "cell": 0.25, "walls": walls}

    def write_artifacts(self, folder: Any) -> None:
        """model.xml: the exact MJCF this run simulated."""
        folder.write_text("model.xml", self.mjcf_model.to_xml_string())

    # -- internals --------------------------------------------------------------------------
    def _initiate(self, axis: tuple[int, int]) -> None:
        if axis[0]:
            self._command[0] = axis[0]
        if axis[1]:
            self._command[1] = axis[1]

    def _sample(self, sources: np.ndarray, reach: float) -> np.ndarray:
        noses = self.physics.nose_positions()
        values = odor.odor(noses, sources, reach, self.settings.odor_length)
        noise = self.settings.odor_noise
        if noise:  # a saturated reading stays saturated
            noisy = values + noise * self.rng.standard_normal(values.shape)
            values = np.where(values >= odor.MAX_ODOR, values, np.clip(noisy, 0.0, odor.MAX_ODOR))
        return values

    def _sense(self) -> None:
        noses = self.physics.nose_positions().copy()
        _, _, yaw = self.physics.pet_pose()
        heading = (math.cos(yaw), math.sin(yaw))
        food = self._sample(self._docks, self.physics.dock_radius)
        ball = self._sample(np.array([self.physics.ball_position()]), self.settings.ball_reach)
        self._p1 = Amplitude(float(min(odor.MAX_ODOR, food.mean())))
        self._p7 = Vector(*odor.direction(noses, food, heading))
        self._p9 = Vector(*odor.direction(noses, ball, heading))
        self._p8 = Vector(*heading)

    def _check_health(self) -> None:
        warnings = self.physics.warnings()
        if warnings:
            raise SimulationError(
                f"MuJoCo warning {', '.join(warnings)} at tick {self.tick_count} "
                f"(sim time {self.time:.3f} s); the run stops rather than reset the state")
        if not (np.isfinite(self._d.qpos).all() and np.isfinite(self._d.qvel).all()):
            raise SimulationError(
                f"non-finite physics state at tick {self.tick_count} (sim time {self.time:.3f} s)")
