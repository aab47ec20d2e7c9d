"""Builds the body a configuration names; the MuJoCo stack is imported only when it is needed."""

from __future__ import annotations

import os
from typing import Any

from embodied_pet.config import BODIES
from embodied_pet.errors import ConfigError, SimulationError, check_one_of


def make_body(cfg: dict[str, Any]) -> Any:
    """The body for a validated configuration.

    Raises:
        ConfigError: the MJCF models that ``$EMBODIED_PET_MODELS`` points to cannot be loaded
            (the packaged models are assumed sound: their failure is a bug, not bad input).
    """
    if cfg["body"] == "grid":
        from embodied_pet.bodies.grid.body import GridBody, GridRates
        from embodied_pet.bodies.grid.world import LAYOUTS

        g = cfg["grid"]
        rates = GridRates(**{k: v for k, v in g.items() if k != "layout"})
        return GridBody(LAYOUTS[g["layout"]](), rates, seed=cfg["seed"])
    if cfg["body"] == "mujoco":
        from embodied_pet.bodies.mujoco.body import MujocoBody
        from embodied_pet.bodies.mujoco.models import MODELS_ENV

        if not os.environ.get(MODELS_ENV):
            return MujocoBody.from_config(cfg)
        try:
            return MujocoBody.from_config(cfg)
        except (ConfigError, SimulationError, OSError):
            raise
        except Exception as exc:  # noqa: BLE001 - whatever a hand-edited MJCF makes fail
            why = " ".join(str(exc).split())[:300]
            raise ConfigError(
                f"the MJCF models in ${MODELS_ENV} ({os.environ[MODELS_ENV]!r}) cannot be used: "
                f"{type(exc).__name__}: {why}; fix them (scene.xml must include the pet, the "
                f"room with dock_0 and the ball; see models/README.md) or unset {MODELS_ENV}"
            ) from None
    check_one_of("body", cfg["body"], BODIES)
    raise AssertionError("unreachable")
