"""What draws the disc: its cameras (through the package's MujocoFrames) and its rerun scene."""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from embodied_pet.bodies.arena.skirting import SKIRTING, cove_top
from embodied_pet.bodies.contract import RGB, FrameSource
from embodied_pet.bodies.rendering import MujocoFrames
from embodied_pet.bodies.scene import Boxes, PoseSampler, Scene, floor_box, outer_walls

from .body import DiscBody
from .model import BALL_RADIUS, CAMERAS, CORNERS, DISC_RADIUS, WALL_HEIGHT, WALL_THICKNESS


class DiscView:
    """What draws the disc: its cameras (through the package's MujocoFrames) and rerun scene."""

    def __init__(self, body: DiscBody) -> None:
        self.body = body

    def frames(self, size: tuple[int, int], camera: str, quality: str, top: int,
               colours: Mapping[str, RGB]) -> FrameSource:
        return MujocoFrames(self.body.physics, size, camera or CAMERAS[0], quality)

    def scene(self) -> Scene:
        b = self.body
        h = b.room.size / 2
        extent = (-h, h, -h, h)
        docks = np.array([(x, y, 0.002) for x, y in b.docks], np.float32).reshape(-1, 3)
        w, t = SKIRTING.width, SKIRTING.height / 2  # the skirting as flat bands, half as high
        bands = [(0.0, h - w / 2, t / 2, h, w / 2, t / 2), (0.0, -h + w / 2, t / 2, h, w / 2, t / 2),
                 (h - w / 2, 0.0, t / 2, w / 2, h, t / 2), (-h + w / 2, 0.0, t / 2, w / 2, h, t / 2)]
        coves = np.array([(sx * h + x, sy * h + y, z) for sx, sy in CORNERS.values()
                          for x, y, z in cove_top((sx, sy))], np.float32)
        return Scene(floor=floor_box(extent, 0.01),
                     walls=outer_walls(extent, WALL_THICKNESS, WALL_HEIGHT),
                     obstacles=Boxes.of([]), food=Boxes.of([]), docks=docks,
                     dock_radius=b.dock_radius, pet_center=(0.0, 0.0, 0.0),
                     pet_half_size=(DISC_RADIUS, DISC_RADIUS, 0.06),
                     arrow_origin=(0.0, 0.0, 0.07), arrow_vector=(0.25, 0.0, 0.0),
                     ball_radius=BALL_RADIUS, trail_z=0.003, skirting=Boxes.of(bands),
                     coves=coves, series=("soc",))

    def sampler(self) -> PoseSampler:
        """The disc's position with its heading as the orientation (the disc itself never
        turns), then the ball's position and orientation."""
        b = self.body
        m, d = b.physics.model.ptr, b.physics.data.ptr
        disc, ball = m.body("disc").id, m.body("ball").id
        xpos, xquat = d.xpos, d.xquat

        def sample() -> list[float]:
            half = 0.5 * math.atan2(b.heading[1], b.heading[0])
            return (xpos[disc].tolist() + [math.cos(half), 0.0, 0.0, math.sin(half)]
                    + xpos[ball].tolist() + xquat[ball].tolist())

        return sample
