"""Parameters of the grid pet, validated: the layout and the need rates (the paper's by default)."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from embodied_pet.bodies.grid.body import GridRates
from embodied_pet.bodies.grid.world import LAYOUTS
from embodied_pet.bodies.kind import check_fields
from embodied_pet.errors import ConfigError, check_one_of

RATE_FIELDS = ("hunger_per_move", "hunger_per_eating_tick", "play_per_idle_tick",
               "play_per_playing_tick")
LEVEL_FIELDS = ("initial_hunger", "initial_play")


@dataclass(frozen=True)
class GridSettings:
    """Everything that shapes the grid pet's episode.

    Attributes:
        layout: the room, one of :data:`~embodied_pet.bodies.grid.world.LAYOUTS`.
        hunger_per_move ... initial_play: the need rates and start levels (:class:`GridRates`).
    """

    layout: str = "open"
    hunger_per_move: float = GridRates.hunger_per_move
    hunger_per_eating_tick: float = GridRates.hunger_per_eating_tick
    play_per_idle_tick: float = GridRates.play_per_idle_tick
    play_per_playing_tick: float = GridRates.play_per_playing_tick
    initial_hunger: float = GridRates.initial_hunger
    initial_play: float = GridRates.initial_play

    def __post_init__(self) -> None:
        check_one_of("grid.layout", self.layout, sorted(LAYOUTS))
        for name in (*RATE_FIELDS, *LEVEL_FIELDS):
            lo = -1.0 if name in RATE_FIELDS else 0.0
            v = getattr(self, name)
            ok = isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
            if not ok or not lo <= v <= 1.0:
                raise ConfigError(f"grid.{name} must be a number in [{lo}, 1.0], got {v!r}")

    @property
    def tick_seconds(self) -> float:
        """A tick is the grid's time step."""
        return 1.0

    @property
    def rates(self) -> GridRates:
        return GridRates(**{f: getattr(self, f) for f in (*RATE_FIELDS, *LEVEL_FIELDS)})

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> GridSettings:
        """Settings from a config section; unknown fields raise ConfigError naming the valid ones."""
        check_fields(cls, data, "grid")
        return cls(**data)
