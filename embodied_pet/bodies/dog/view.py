"""What draws the dog: the room's cameras and the quadruped's own (through MujocoFrames), and its
scaled room for rerun."""

from __future__ import annotations

from collections.abc import Mapping

from embodied_pet.bodies.arena.view import arena_scene, body_sampler
from embodied_pet.bodies.contract import RGB, FrameSource
from embodied_pet.bodies.dog.body import DogBody
from embodied_pet.bodies.rendering import MujocoFrames
from embodied_pet.bodies.scene import PoseSampler, Scene


class DogView:
    """The dog's view (see :class:`~embodied_pet.bodies.contract.BodyView`)."""

    def __init__(self, body: DogBody) -> None:
        self.body = body

    def frames(self, size: tuple[int, int], camera: str, quality: str, top: int,
               colours: Mapping[str, RGB]) -> FrameSource:
        return MujocoFrames(self.body.physics, size, camera or "overview", quality)

    def scene(self) -> Scene:
        b = self.body
        return arena_scene(b.spec, b.physics.dock_positions(), b.physics.dock_radius,
                           pet_half_size=(0.45, 0.3, 0.3), arrow_length=0.8)

    def sampler(self) -> PoseSampler:
        return body_sampler(self.body.physics, self.body.prefix + "torso", "ball")
