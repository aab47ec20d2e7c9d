"""Geometry of a body's room, pet and ball (metres, z up) and per-tick pose samplers, for rerun.

Nothing here imports rerun: :mod:`embodied_pet.record.rerun_log` turns these arrays into archetypes.
The grid pet becomes a flat 3D scene, one cell ``figure_geometry()['cell']`` metres wide; the MuJoCo
pet's room is read from its :class:`RoomSpec` and physics.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

PoseSampler = Callable[[], list[float]]
"""Returns 14 floats: the pet's x, y, z, qw, qx, qy, qz, then the ball's (MuJoCo's order, m)."""


@dataclass(frozen=True)
class Boxes:
    """Axis-aligned boxes: (n, 3) centres and half sizes in m."""

    centers: np.ndarray
    half_sizes: np.ndarray

    @classmethod
    def of(cls, items: list[tuple[float, float, float, float, float, float]]) -> Boxes:
        """Boxes from (cx, cy, cz, hx, hy, hz) tuples."""
        a = np.array(items, dtype=np.float32).reshape(-1, 6)
        return cls(a[:, :3], a[:, 3:])

    def __len__(self) -> int:
        return len(self.centers)


@dataclass(frozen=True)
class Scene:
    """What a recording draws statically, in m.

    Attributes:
        floor, walls, obstacles: the room (outer walls, interior walls or obstacle boxes).
        skirting: the MuJoCo room's skirting drawn as flat bands at its mean height (its slopes
            are not axis-aligned boxes); empty on the grid.
        coves: (n, 3) vertices, three per triangle: the sloped faces of the MuJoCo room's corner
            coves; empty on the grid.
        food: grid food cells as flat boxes (empty on MuJoCo).
        docks: (n, 3) centres of MuJoCo charging zones (empty on the grid); ``dock_radius`` in m.
        pet_center, pet_half_size: the pet's body as an ellipsoid in the pet frame.
        arrow_origin, arrow_vector: the heading arrow in the pet frame (+x faces forward).
        ball_radius: the ball's (grid: toy's) radius.
        trail_z: height of the trail above the floor.
    """

    floor: Boxes
    walls: Boxes
    obstacles: Boxes
    food: Boxes
    docks: np.ndarray
    dock_radius: float
    pet_center: tuple[float, float, float]
    pet_half_size: tuple[float, float, float]
    arrow_origin: tuple[float, float, float]
    arrow_vector: tuple[float, float, float]
    ball_radius: float
    trail_z: float
    skirting: Boxes = dataclasses.field(default_factory=lambda: Boxes.of([]))
    coves: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros((0, 3), np.float32))


def _outer(extent: tuple[float, float, float, float], thick: float, height: float) -> Boxes:
    x0, x1, y0, y1 = extent
    cx, cy, hx, hy = (x0 + x1) / 2, (y0 + y1) / 2, (x1 - x0) / 2, (y1 - y0) / 2
    t, hz = thick / 2, height / 2
    return Boxes.of([(cx, y0 - t, hz, hx + thick, t, hz), (cx, y1 + t, hz, hx + thick, t, hz),
                     (x0 - t, cy, hz, t, hy, hz), (x1 + t, cy, hz, t, hy, hz)])


def _floor(extent: tuple[float, float, float, float], thick: float) -> Boxes:
    x0, x1, y0, y1 = extent
    return Boxes.of([((x0 + x1) / 2, (y0 + y1) / 2, -thick / 2, (x1 - x0) / 2, (y1 - y0) / 2,
                      thick / 2)])


def grid_scene(body: Any) -> Scene:
    """The grid room: cells become ``cell``-metre squares; walls are half a cell high."""
    geo = body.figure_geometry()
    u = float(geo["cell"])
    x0, x1, y0, y1 = (v * u for v in geo["extent"])
    extent = (x0, x1, y0, y1)
    walls = Boxes.of([((x + w / 2) * u, (y + h / 2) * u, 0.25 * u, w / 2 * u, h / 2 * u, 0.25 * u)
                      for x, y, w, h in geo["walls"]])
    food = Boxes.of([(x * u, y * u, 0.01 * u, 0.45 * u, 0.45 * u, 0.01 * u)
                     for x, y in geo["food"]])
    return Scene(floor=_floor(extent, 0.02 * u), walls=_outer(extent, 0.3 * u, 0.5 * u),
                 obstacles=walls, food=food, docks=np.zeros((0, 3), np.float32), dock_radius=0.0,
                 pet_center=(0.0, 0.0, 0.2 * u), pet_half_size=(0.35 * u, 0.25 * u, 0.2 * u),
                 arrow_origin=(0.0, 0.0, 0.45 * u), arrow_vector=(0.6 * u, 0.0, 0.0),
                 ball_radius=0.25 * u, trail_z=0.05 * u)


def mujoco_scene(body: Any) -> Scene:
    """The MuJoCo room from the body's RoomSpec and physics (walls, docks, obstacle heights)."""
    from embodied_pet.bodies.mujoco.models import BALL_RADIUS, CORNERS, WALL_HEIGHT, WALL_THICKNESS
    from embodied_pet.bodies.mujoco.skirting import SKIRTING_HEIGHT, cove_top, skirting_width

    spec, phys = body.spec, body.physics
    hx, hy = spec.size[0] / 2, spec.size[1] / 2
    extent = (-hx, hx, -hy, hy)
    obstacles = Boxes.of([(o.center[0], o.center[1], o.height / 2, o.half_size[0], o.half_size[1],
                           o.height / 2) for o in spec.obstacles])
    docks = np.array([(x, y, 0.002) for x, y in phys.dock_positions()], np.float32).reshape(-1, 3)
    w, h = skirting_width(), SKIRTING_HEIGHT / 2
    bands = [(0.0, hy - w / 2, h / 2, hx, w / 2, h / 2), (0.0, -hy + w / 2, h / 2, hx, w / 2, h / 2),
             (hx - w / 2, 0.0, h / 2, w / 2, hy, h / 2), (-hx + w / 2, 0.0, h / 2, w / 2, hy, h / 2)]
    for o in spec.obstacles:
        (cx, cy), (ox, oy) = o.center, o.half_size
        bands.append((cx, cy, h / 2, ox + w, oy + w, h / 2))
    coves = np.array([(sx * hx + x, sy * hy + y, z) for sx, sy in CORNERS.values()
                      for x, y, z in cove_top((sx, sy))], np.float32)
    return Scene(floor=_floor(extent, 0.01), walls=_outer(extent, WALL_THICKNESS, WALL_HEIGHT),
                 obstacles=obstacles, food=Boxes.of([]), docks=docks,
                 dock_radius=float(phys.dock_radius),
                 pet_center=(0.0, 0.0, 0.01), pet_half_size=(0.1, 0.1, 0.025),
                 arrow_origin=(0.0, 0.0, 0.045), arrow_vector=(0.22, 0.0, 0.0),
                 ball_radius=BALL_RADIUS, trail_z=0.003, skirting=Boxes.of(bands),
                 coves=coves)


def grid_sampler(body: Any) -> PoseSampler:
    """Pose of the grid pet (its cell and heading, a turn about z) and of the toy, in m."""
    u = float(body.figure_geometry()["cell"])
    toy_z = 0.25 * u

    def sample() -> list[float]:
        (x, y), (hx, hy), (tx, ty) = body.cell, body.heading, body.toy
        half = 0.5 * math.atan2(hy, hx)
        return [x * u, y * u, 0.0, math.cos(half), 0.0, 0.0, math.sin(half),
                tx * u, ty * u, toy_z, 1.0, 0.0, 0.0, 0.0]

    return sample


def mujoco_sampler(body: Any) -> PoseSampler:
    """Pose of the bodies ``pet`` and ``ball``: MuJoCo's xpos and xquat (w, x, y, z)."""
    m, d = body.physics.model.ptr, body.physics.data.ptr
    pet, ball = m.body("pet").id, m.body("ball").id
    xpos, xquat = d.xpos, d.xquat

    def sample() -> list[float]:
        return xpos[pet].tolist() + xquat[pet].tolist() + xpos[ball].tolist() + xquat[ball].tolist()

    return sample


def split_poses(samples: list[list[float]]) -> tuple[np.ndarray, ...]:
    """Pet translation and quaternion, ball translation and quaternion (quaternions x, y, z, w)."""
    a = np.array(samples, dtype=np.float64).reshape(-1, 14)
    return a[:, 0:3], a[:, [4, 5, 6, 3]], a[:, 7:10], a[:, [11, 12, 13, 10]]


def for_body(episode: Any) -> tuple[Scene, PoseSampler]:
    """The scene and pose sampler of an episode's body (``config['body']``: grid or mujoco)."""
    kind = episode.config["body"]
    if kind == "grid":
        return grid_scene(episode.body), grid_sampler(episode.body)
    if kind == "mujoco":
        return mujoco_scene(episode.body), mujoco_sampler(episode.body)
    raise ValueError(f"rerun recording supports the bodies ['grid', 'mujoco'], got {kind!r}")
