"""The disc's rooms and settings (the ``disc`` section of a run configuration)."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from embodied_pet.bodies.kind import check_fields
from embodied_pet.errors import ConfigError, check_one_of


@dataclass(frozen=True)
class Room:
    """A square room.

    Attributes:
        size: the side, m.
        docks: (x, y) of the two food docks.
        disc, ball: the start positions used with ``start = "room"``.
    """

    size: float
    docks: tuple[tuple[float, float], tuple[float, float]]
    disc: tuple[float, float]
    ball: tuple[float, float]


ROOMS: dict[str, Room] = {
    "default": Room(3.0, ((-0.9, -0.9), (0.9, -0.9)), disc=(0.0, 0.2), ball=(0.0, 0.8)),
    "small": Room(2.2, ((-0.5, -0.5), (0.5, -0.5)), disc=(0.0, 0.2), ball=(0.0, 0.6)),
}
STARTS = ("random", "room")
WATCHDOGS = ("stop", "report")


@dataclass(frozen=True)
class DiscSettings:
    """Everything that shapes the disc's episode (the ``disc`` section of a run configuration).

    Attributes:
        room: one of :data:`ROOMS`.
        start: ``random``: the disc and the ball start where the seed puts them; ``room``: the
            room's own start positions.
        tick_seconds: simulated time per tick (a multiple of ``control_substeps`` physics
            steps of 0.01 s); at cruise speed a tick moves about a grid cell (0.25 m).
        control_substeps: physics steps per control period (the video's frames and the
            touch sensing fall on these).
        speed: cruise speed, m/s.
        odor_length: m over which an odor falls by 1/e beyond its source's reach.
        ball_reach: m from the ball's centre within which its odor is 0.5.
        odor_noise: standard deviation of the noise on each odor sample.
        change_dead_band: odor changes smaller than this are no change (p2 = 0).
        block_fraction: an axis is blocked below this fraction of its commanded progress.
        soc_per_metre: state of charge used per metre driven.
        idle_drain_per_s: state of charge used per second, whatever the disc does.
        charge_per_tick: state of charge gained per tick docked.
        initial_soc, initial_play: the start levels.
        play_per_idle_tick, play_per_playing_tick: the play need's rates (the paper's).
        max_speed: m/s; a body faster than this is a watchdog failure.
        watchdog: ``stop``: a failed watchdog ends the run; ``report``: only a trace event.
    """

    room: str = "default"
    start: str = "random"
    tick_seconds: float = 0.5
    control_substeps: int = 5
    speed: float = 0.5
    odor_length: float = 1.0
    ball_reach: float = 0.35
    odor_noise: float = 2e-4
    change_dead_band: float = 1e-3
    block_fraction: float = 0.3
    soc_per_metre: float = 0.04
    idle_drain_per_s: float = 0.0004
    charge_per_tick: float = 0.1
    initial_soc: float = 1.0
    initial_play: float = 0.0
    play_per_idle_tick: float = 0.05
    play_per_playing_tick: float = -0.1
    max_speed: float = 5.0
    watchdog: str = "stop"

    def __post_init__(self) -> None:
        check_one_of("disc.room", self.room, tuple(ROOMS))
        check_one_of("disc.start", self.start, STARTS)
        check_one_of("disc.watchdog", self.watchdog, WATCHDOGS)
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if f.type in ("float", "int"):
                kinds = (int,) if f.type == "int" else (int, float)
                if not isinstance(value, kinds) or isinstance(value, bool) \
                        or not math.isfinite(value):
                    kind = "an integer" if f.type == "int" else "a number"
                    raise ConfigError(f"disc.{f.name} must be {kind}, got {value!r}")
        for name in ("tick_seconds", "speed", "odor_length", "ball_reach", "block_fraction",
                     "max_speed", "control_substeps"):
            if getattr(self, name) <= 0:
                raise ConfigError(f"disc.{name} must be > 0, got {getattr(self, name)!r}")
        for name in ("odor_noise", "change_dead_band", "soc_per_metre", "idle_drain_per_s",
                     "charge_per_tick"):
            if getattr(self, name) < 0:
                raise ConfigError(f"disc.{name} must be >= 0, got {getattr(self, name)!r}")
        for name, lo in (("initial_soc", 0.0), ("initial_play", 0.0),
                         ("play_per_idle_tick", -1.0), ("play_per_playing_tick", -1.0)):
            if not lo <= getattr(self, name) <= 1.0:
                raise ConfigError(f"disc.{name} must be in [{lo:g}, 1], got "
                                  f"{getattr(self, name)!r}")
        if self.tick_seconds > 10.0:
            raise ConfigError(f"disc.tick_seconds must be at most 10 s, got {self.tick_seconds!r}")

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> DiscSettings:
        """Settings from a config section; an unknown field raises ConfigError naming it."""
        check_fields(cls, data, "disc")
        return cls(**data)
