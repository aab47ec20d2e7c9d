"""What a recording draws of a body: its room, the body and the toy (metres, z up), and the
poses that animate them. Each body's view builds its :class:`Scene` (see ``BodyView``).

Nothing here imports rerun: :mod:`embodied_pet.record.rerun_log` turns these arrays into archetypes.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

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
        series: the body's own episode columns plotted over time (the MuJoCo pet: ``soc``,
            ``upright``).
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
    series: tuple[str, ...] = ()


def outer_walls(extent: tuple[float, float, float, float], thick: float, height: float) -> Boxes:
    x0, x1, y0, y1 = extent
    cx, cy, hx, hy = (x0 + x1) / 2, (y0 + y1) / 2, (x1 - x0) / 2, (y1 - y0) / 2
    t, hz = thick / 2, height / 2
    return Boxes.of([(cx, y0 - t, hz, hx + thick, t, hz), (cx, y1 + t, hz, hx + thick, t, hz),
                     (x0 - t, cy, hz, t, hy, hz), (x1 + t, cy, hz, t, hy, hz)])


def floor_box(extent: tuple[float, float, float, float], thick: float) -> Boxes:
    x0, x1, y0, y1 = extent
    return Boxes.of([((x0 + x1) / 2, (y0 + y1) / 2, -thick / 2, (x1 - x0) / 2, (y1 - y0) / 2,
                      thick / 2)])
