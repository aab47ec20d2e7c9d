"""The dog as a registered body: its maker, settings, rooms, cameras and view.

Importing this module imports no engine: MuJoCo loads when a body is made.
"""

from __future__ import annotations

from embodied_pet.bodies.arena.faults import check_within
from embodied_pet.bodies.arena.rooms import ROOM_VARIANTS
from embodied_pet.bodies.contract import Body, BodyView
from embodied_pet.bodies.dog.settings import DOG_FAULTS, DogSettings
from embodied_pet.bodies.kind import BodyKind

CAMERAS = ("overview", "quadruped/x", "quadruped/egocentric")
"""The room's overview, the quadruped's own tracking side view and its head camera."""


def make(settings: DogSettings, seed: int) -> Body:
    from embodied_pet.bodies.dog.body import DogBody

    return DogBody(settings, seed=seed)


def view(body: Body) -> BodyView:
    from embodied_pet.bodies.dog.body import DogBody
    from embodied_pet.bodies.dog.view import DogView

    assert isinstance(body, DogBody)
    return DogView(body)


def check(settings: DogSettings, ticks: int) -> None:
    """A fault must come within the run."""
    check_within(settings.faults, ticks)


KIND = BodyKind(
    name="dog", make=make, settings=DogSettings, rooms=tuple(ROOM_VARIANTS),
    default_room="default", view=view, cameras=CAMERAS, gl=True, check=check,
    faults=DOG_FAULTS, watchdog_field="watchdog",
    summary="dm_control's suite quadruped as a robot dog: a trot in the primitives, battery as "
            "hunger, odor at its nose, a room scaled to it")
