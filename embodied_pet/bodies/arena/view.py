"""The room of a MuJoCo body for rerun (walls, docks, obstacles, the skirting's bands and the
corner coves, at the room's scale) and the pose sampler of a body and the ball."""

from __future__ import annotations

from typing import Any

import numpy as np

from embodied_pet.bodies.arena.models import BALL_RADIUS, CORNERS, WALL_HEIGHT, WALL_THICKNESS
from embodied_pet.bodies.arena.rooms import RoomSpec
from embodied_pet.bodies.arena.skirting import cove_top
from embodied_pet.bodies.scene import Boxes, PoseSampler, Scene, floor_box, outer_walls


def arena_scene(spec: RoomSpec, docks: Any, dock_radius: float,
                pet_half_size: tuple[float, float, float], arrow_length: float) -> Scene:
    """The room ``spec`` describes, its docks at ``docks`` ((n, 2) xy), with a box of
    ``pet_half_size`` for the body and a heading arrow of ``arrow_length``."""
    k = spec.scale
    hx, hy = spec.size[0] / 2, spec.size[1] / 2
    extent = (-hx, hx, -hy, hy)
    obstacles = Boxes.of([(o.center[0], o.center[1], o.height / 2, o.half_size[0], o.half_size[1],
                           o.height / 2) for o in spec.obstacles])
    pads = np.array([(x, y, 0.002 * k) for x, y in docks], np.float32).reshape(-1, 3)
    w, h = spec.skirting.width * k, spec.skirting.height * k / 2
    bands = [(0.0, hy - w / 2, h / 2, hx, w / 2, h / 2), (0.0, -hy + w / 2, h / 2, hx, w / 2, h / 2),
             (hx - w / 2, 0.0, h / 2, w / 2, hy, h / 2), (-hx + w / 2, 0.0, h / 2, w / 2, hy, h / 2)]
    w, h = spec.skirting.obstacle_width * k, spec.skirting.obstacle_height * k / 2
    for o in spec.obstacles:
        (cx, cy), (ox, oy) = o.center, o.half_size
        bands.append((cx, cy, h / 2, ox + w, oy + w, h / 2))
    coves = np.array([(sx * hx + x * k, sy * hy + y * k, z * k) for sx, sy in CORNERS.values()
                      for x, y, z in cove_top((sx, sy), spec.skirting)], np.float32)
    hz = pet_half_size[2]
    return Scene(floor=floor_box(extent, 0.01 * k),
                 walls=outer_walls(extent, WALL_THICKNESS * k, WALL_HEIGHT * k),
                 obstacles=obstacles, food=Boxes.of([]), docks=pads,
                 dock_radius=float(dock_radius), pet_center=(0.0, 0.0, 0.4 * hz),
                 pet_half_size=pet_half_size, arrow_origin=(0.0, 0.0, 1.8 * hz),
                 arrow_vector=(arrow_length, 0.0, 0.0), ball_radius=BALL_RADIUS * k,
                 trail_z=0.003 * k, skirting=Boxes.of(bands), coves=coves,
                 series=("soc", "upright"))


def body_sampler(physics: Any, body: str, ball: str) -> PoseSampler:
    """Pose of the bodies ``body`` and ``ball``: MuJoCo's xpos and xquat (w, x, y, z)."""
    m, d = physics.model.ptr, physics.data.ptr
    b, t = m.body(body).id, m.body(ball).id
    xpos, xquat = d.xpos, d.xquat

    def sample() -> list[float]:
        return xpos[b].tolist() + xquat[b].tolist() + xpos[t].tolist() + xquat[t].tolist()

    return sample
