"""Builds the body a configuration names; the MuJoCo stack is imported only when it is needed."""

from __future__ import annotations

from typing import Any

from embodied_pet.config import BODIES
from embodied_pet.errors import check_one_of


def make_body(cfg: dict[str, Any]) -> Any:
    """The body for a validated configuration."""
    if cfg["body"] == "grid":
        from embodied_pet.bodies.grid.body import GridBody, GridRates
        from embodied_pet.bodies.grid.world import LAYOUTS

        g = cfg["grid"]
        rates = GridRates(**{k: v for k, v in g.items() if k != "layout"})
        return GridBody(LAYOUTS[g["layout"]](), rates, seed=cfg["seed"])
    if cfg["body"] == "mujoco":
        from embodied_pet.bodies.mujoco.body import MujocoBody

        return MujocoBody.from_config(cfg)
    check_one_of("body", cfg["body"], BODIES)
    raise AssertionError("unreachable")
