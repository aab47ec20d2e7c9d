"""A plug-in body that kills its process when built for an odd seed (as a segfaulting extension
would): the grid pet otherwise. The probe builds the last seed of the sweep, an odd one."""

import os

from embodied_pet.bodies.grid import kind as grid
from embodied_pet.bodies.kind import BodyKind


def make(settings, seed):
    if seed % 2:
        os._exit(3)
    return grid.KIND.make(settings, seed)


BODY = BodyKind(name="diegrid", make=make, settings=grid.KIND.settings, rooms=grid.KIND.rooms,
                default_room=grid.KIND.default_room, room_field=grid.KIND.room_field,
                view=grid.KIND.view, summary="the grid pet, whose odd seeds kill their process")
