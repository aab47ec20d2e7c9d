"""The disc as a plug-in body: its maker, settings, rooms, cameras and view in one record,
``BODY`` (``--body examples/disc``, or ``examples/disc/kind.py:BODY``)."""

from __future__ import annotations

from embodied_pet.bodies.contract import Body, BodyView
from embodied_pet.bodies.kind import BodyKind

from .model import CAMERAS
from .settings import ROOMS, DiscSettings


def make(settings: DiscSettings, seed: int) -> Body:
    """A disc (MuJoCo is imported here, not when the plug-in loads)."""
    from .body import DiscBody

    return DiscBody(settings, seed)


def view(body: Body) -> BodyView:
    from .body import DiscBody
    from .view import DiscView

    assert isinstance(body, DiscBody)
    return DiscView(body)


BODY = BodyKind(
    name="disc", make=make, settings=DiscSettings, rooms=tuple(ROOMS), default_room="default",
    view=view, cameras=CAMERAS, gl=True, watchdog_field="watchdog",
    summary="an example plug-in: a holonomic disc in MuJoCo (examples/disc), odor at its nose, "
            "two docks and a ball")
