"""The MuJoCo pet as a registered body: its maker, settings, rooms, cameras and view.

Importing this module imports no engine: MuJoCo loads when a body is made.
"""

from __future__ import annotations

import os

from embodied_pet.bodies.arena.faults import FAULTS, check_within
from embodied_pet.bodies.arena.rooms import ROOM_VARIANTS
from embodied_pet.bodies.contract import Body, BodyView
from embodied_pet.bodies.kind import BodyKind
from embodied_pet.bodies.mujoco.settings import MujocoSettings
from embodied_pet.errors import ConfigError, SimulationError

CAMERAS = ("track", "overview", "chase", "follow")
"""The pet scene's cameras (models/scene.xml, pet.xml); the first, which follows the pet, is the
default view (videos, env frames)."""


def make(settings: MujocoSettings, seed: int) -> Body:
    """The body for validated settings.

    Raises:
        ConfigError: the MJCF models that ``$EMBODIED_PET_MODELS`` points to cannot be loaded
            (the packaged models are assumed sound: their failure is a bug, not bad input).
    """
    from embodied_pet.bodies.arena.models import MODELS_ENV
    from embodied_pet.bodies.mujoco.body import MujocoBody

    if not os.environ.get(MODELS_ENV):
        return MujocoBody(settings, seed=seed)
    try:
        return MujocoBody(settings, seed=seed)
    except (ConfigError, SimulationError, OSError):
        raise
    except Exception as exc:  # noqa: BLE001 - whatever a hand-edited MJCF makes fail
        why = " ".join(str(exc).split())[:300]
        raise ConfigError(
            f"the MJCF models in ${MODELS_ENV} ({os.environ[MODELS_ENV]!r}) cannot be used: "
            f"{type(exc).__name__}: {why}; fix them (scene.xml must include the pet, the "
            f"room with dock_0 and the ball; see models/README.md) or unset {MODELS_ENV}"
        ) from None


def view(body: Body) -> BodyView:
    from embodied_pet.bodies.mujoco.body import MujocoBody
    from embodied_pet.bodies.mujoco.view import MujocoView

    assert isinstance(body, MujocoBody)
    return MujocoView(body)


def check(settings: MujocoSettings, ticks: int) -> None:
    """A fault must come within the run."""
    check_within(settings.faults, ticks)


KIND = BodyKind(
    name="mujoco", make=make, settings=MujocoSettings, rooms=tuple(ROOM_VARIANTS),
    default_room="default", view=view, cameras=CAMERAS, gl=True, check=check,
    faults=tuple(FAULTS), watchdog_field="watchdog",
    summary="the wheeled pet in MuJoCo: battery as hunger, odor at its nose, docks and a ball")
