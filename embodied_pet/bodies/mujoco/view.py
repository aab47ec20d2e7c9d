"""What draws the MuJoCo pet: its scene's cameras (:class:`~embodied_pet.bodies.rendering.
MujocoFrames`) and its room for rerun, read from the body's :class:`RoomSpec` and physics
(walls, docks, obstacles, the skirting's bands and the corner coves).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from embodied_pet.bodies.contract import RGB, FrameSource
from embodied_pet.bodies.mujoco.body import MujocoBody
from embodied_pet.bodies.mujoco.models import BALL_RADIUS, CORNERS, WALL_HEIGHT, WALL_THICKNESS
from embodied_pet.bodies.mujoco.skirting import SKIRTING_HEIGHT, cove_top, skirting_width
from embodied_pet.bodies.rendering import MujocoFrames
from embodied_pet.bodies.scene import Boxes, PoseSampler, Scene, floor_box, outer_walls


def mujoco_scene(body: MujocoBody) -> Scene:
    """The MuJoCo room from the body's RoomSpec and physics (walls, docks, obstacle heights)."""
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
    return Scene(floor=floor_box(extent, 0.01), walls=outer_walls(extent, WALL_THICKNESS, WALL_HEIGHT),
                 obstacles=obstacles, food=Boxes.of([]), docks=docks,
                 dock_radius=float(phys.dock_radius),
                 pet_center=(0.0, 0.0, 0.01), pet_half_size=(0.1, 0.1, 0.025),
                 arrow_origin=(0.0, 0.0, 0.045), arrow_vector=(0.22, 0.0, 0.0),
                 ball_radius=BALL_RADIUS, trail_z=0.003, skirting=Boxes.of(bands),
                 coves=coves, series=("soc", "upright"))


def mujoco_sampler(body: MujocoBody) -> PoseSampler:
    """Pose of the bodies ``pet`` and ``ball``: MuJoCo's xpos and xquat (w, x, y, z)."""
    m, d = body.physics.model.ptr, body.physics.data.ptr
    pet, ball = m.body("pet").id, m.body("ball").id
    xpos, xquat = d.xpos, d.xquat

    def sample() -> list[float]:
        return xpos[pet].tolist() + xquat[pet].tolist() + xpos[ball].tolist() + xquat[ball].tolist()

    return sample


class MujocoView:
    """The MuJoCo pet's view (see :class:`~embodied_pet.bodies.contract.BodyView`)."""

    def __init__(self, body: MujocoBody) -> None:
        self.body = body

    def frames(self, size: tuple[int, int], camera: str, quality: str, top: int,
               colours: Mapping[str, RGB]) -> FrameSource:
        """A camera of the scene through ``mujoco.Renderer`` (the overlay draws over it);
        no camera: the overview."""
        return MujocoFrames(self.body.physics, size, camera or "overview", quality)

    def scene(self) -> Scene:
        return mujoco_scene(self.body)

    def sampler(self) -> PoseSampler:
        return mujoco_sampler(self.body)
