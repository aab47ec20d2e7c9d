"""The grid pet as a registered body: its maker, settings, rooms (the layouts) and view."""

from __future__ import annotations

from embodied_pet.bodies.contract import Body, BodyView
from embodied_pet.bodies.grid.settings import GridSettings
from embodied_pet.bodies.grid.world import LAYOUTS
from embodied_pet.bodies.kind import BodyKind


def make(settings: GridSettings, seed: int) -> Body:
    from embodied_pet.bodies.grid.body import GridBody

    return GridBody(LAYOUTS[settings.layout](), settings.rates, seed=seed)


def view(body: Body) -> BodyView:
    from embodied_pet.bodies.grid.body import GridBody
    from embodied_pet.bodies.grid.view import GridView

    assert isinstance(body, GridBody)
    return GridView(body)


KIND = BodyKind(
    name="grid", make=make, settings=GridSettings, rooms=tuple(LAYOUTS), default_room="open",
    room_field="layout", view=view,
    summary="the paper's pet in its 2D room of cells, with the paper's need rates")
