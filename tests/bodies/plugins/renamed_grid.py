"""A plug-in body for the registry's tests: the grid pet under another name, from its own file."""

from embodied_pet.bodies.grid import kind as grid
from embodied_pet.bodies.kind import BodyKind

BODY = BodyKind(name="renamed", make=grid.KIND.make, settings=grid.KIND.settings, rooms=grid.KIND.rooms,
                default_room=grid.KIND.default_room, room_field=grid.KIND.room_field, view=grid.KIND.view,
                summary="the grid pet, registered from outside the package")
NOT_A_BODY = 42
SHADOW = BodyKind(name="grid", make=grid.KIND.make, settings=grid.KIND.settings, rooms=grid.KIND.rooms,
                  default_room=grid.KIND.default_room, room_field=grid.KIND.room_field)
