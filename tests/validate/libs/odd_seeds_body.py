"""A plug-in body that cannot be built for an odd seed: the grid pet, whose maker raises there (a
broken plug-in that breaks some episodes of a sweep, the one its probe builds among them)."""

from embodied_pet.bodies.grid import kind as grid
from embodied_pet.bodies.kind import BodyKind


def make(settings, seed):
    if seed % 2:
        raise RuntimeError(f"no body for the odd seed {seed}")
    return grid.KIND.make(settings, seed)


BODY = BodyKind(name="oddgrid", make=make, settings=grid.KIND.settings, rooms=grid.KIND.rooms,
                default_room=grid.KIND.default_room, room_field=grid.KIND.room_field,
                view=grid.KIND.view, summary="the grid pet, for even seeds only")
