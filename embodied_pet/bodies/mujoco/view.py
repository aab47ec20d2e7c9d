"""What draws the MuJoCo pet: its scene's cameras (:class:`~embodied_pet.bodies.rendering.
MujocoFrames`) and its room for rerun, read from the body's :class:`RoomSpec` and physics
(walls, docks, obstacles, the skirting's bands and the corner coves).
"""

from __future__ import annotations

from collections.abc import Mapping

from embodied_pet.bodies.arena.view import arena_scene, body_sampler
from embodied_pet.bodies.contract import RGB, FrameSource
from embodied_pet.bodies.mujoco.body import MujocoBody
from embodied_pet.bodies.rendering import MujocoFrames
from embodied_pet.bodies.scene import PoseSampler, Scene


def mujoco_scene(body: MujocoBody) -> Scene:
    """The MuJoCo room from the body's RoomSpec and physics (walls, docks, obstacle heights)."""
    return arena_scene(body.spec, body.physics.dock_positions(), body.physics.dock_radius,
                       pet_half_size=(0.1, 0.1, 0.025), arrow_length=0.22)


def mujoco_sampler(body: MujocoBody) -> PoseSampler:
    """Pose of the bodies ``pet`` and ``ball``: MuJoCo's xpos and xquat (w, x, y, z)."""
    return body_sampler(body.physics, "pet", "ball")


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
