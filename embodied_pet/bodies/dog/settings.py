"""Parameters of the dog, validated; plain data so they fit in config.json (no engine import)."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from embodied_pet.bodies.arena.battery import BatteryConfig
from embodied_pet.bodies.arena.rooms import ROOM_VARIANTS
from embodied_pet.bodies.arena.watchdog import WATCHDOGS
from embodied_pet.bodies.dog.gait import TICK_SECONDS
from embodied_pet.bodies.kind import check_bounds, check_faults, check_fields
from embodied_pet.errors import ConfigError, check_one_of

ROOMS = tuple(ROOM_VARIANTS)
STARTS = ("auto", "random", "room")
ROOM_SCALE = 2.0
"""The dog's rooms are the wheeled pet's, every length times this (a 10 m default room: the dog
is about 1.2 m across the feet, the wheeled pet 0.25 m wide)."""
DOG_FAULTS = ("push", "flip", "nan", "dock_off", "ball_stuck", "odor_noise", "foot_slip")
"""The faults a dog run may have: the wheeled pet's, with ``foot_slip`` (the toes' friction
drops) for its ``wheel_slip``."""

BOUNDS: dict[str, tuple[float, float, bool]] = {
    "odor_length": (0.01, 100.0, False),
    "ball_reach": (0.0, 5.0, True),
    "block_fraction": (0.0, 1.0, True),
    "max_speed": (0.0, 100.0, True),
    "odor_noise": (0.0, 0.5, False),
    "change_dead_band": (0.0, 0.5, False),
    "min_expected_progress": (0.0, 10.0, False),
    "initial_play": (0.0, 1.0, False),
    "play_per_idle_tick": (-1.0, 1.0, False),
    "play_per_playing_tick": (-1.0, 1.0, False),
}
"""(low, high, low excluded) per number field: a value outside is refused, never clipped."""


def _dog_battery() -> BatteryConfig:
    """The battery calibrated for the dog's servos: one free move (0.54 m, the dog's cell)
    draws 0.01 of charge, the paper's cost per movement step."""
    return BatteryConfig(soc_per_joule=DOG_SOC_PER_JOULE, drive_loss_per_metre=0.0,
                         idle_drain_per_s=0.0004 / 1.5 * 0.5, charge_per_tick=0.1)


DOG_SOC_PER_JOULE = 3.68e-6
"""State of charge per joule of the servos' positive mechanical work: a free move does 2,661 ±
2 J of it (8 straight moves from two starts), so one costs 0.0098 with the idle drain 0.0002 per
tick the wheeled pet also has; standing does next to none."""


@dataclass(frozen=True)
class DogSettings:
    """Everything that shapes the dog's episode.

    Attributes:
        room: a room variant (the wheeled pet's, scaled by :data:`ROOM_SCALE`).
        start: ``random`` (seeded pose and ball), ``room`` (the variant's own), or ``auto``
            (the variant's own when it has obstacles).
        odor_length, ball_reach, odor_noise, change_dead_band: the odor field at the nose, as
            the wheeled pet's, its lengths scaled to the room.
        block_fraction: an axis is blocked below this fraction of a free move's progress along
            it (``min_expected_progress`` m at least).
        initial_play, play_per_idle_tick, play_per_playing_tick: the play need's start and rates.
        max_speed: a safety net, m/s (the dog walks at ~0.3 m/s; its feet kick the ball at up
            to ~5 m/s).
        watchdog: ``stop`` (a failed watchdog ends the run, exit 3) or ``report``.
        faults: (name, tick) pairs (see :data:`DOG_FAULTS`).
        battery: the battery (calibrated to the servos' work).
    """

    room: str = "default"
    start: str = "auto"
    odor_length: float = 1.0 * ROOM_SCALE
    ball_reach: float = 0.5 * ROOM_SCALE
    odor_noise: float = 2e-4
    change_dead_band: float = 1e-3
    block_fraction: float = 0.3
    min_expected_progress: float = 0.05 * ROOM_SCALE
    initial_play: float = 0.0
    play_per_idle_tick: float = 0.05
    play_per_playing_tick: float = -0.1
    max_speed: float = 10.0
    watchdog: str = "stop"
    faults: tuple[tuple[str, int], ...] = ()
    battery: BatteryConfig = field(default_factory=_dog_battery)

    def __post_init__(self) -> None:
        check_one_of("dog.room", self.room, ROOMS)
        check_one_of("dog.start", self.start, STARTS)
        check_one_of("dog.watchdog", self.watchdog, WATCHDOGS)
        check_bounds(self, "dog", BOUNDS)
        check_faults(self.faults, "dog", DOG_FAULTS)

    @property
    def tick_seconds(self) -> float:
        """A tick is one move of the gait, the length its repeatability was measured at."""
        return TICK_SECONDS

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> DogSettings:
        """Settings from a config section; unknown fields raise ConfigError naming the valid ones."""
        check_fields(cls, data, "dog")
        values = dict(data)
        if isinstance(values.get("faults"), list):
            values["faults"] = tuple(tuple(f) if isinstance(f, list) else f
                                     for f in values["faults"])
        try:
            if isinstance(values.get("battery"), dict):
                values["battery"] = BatteryConfig(**values["battery"])
            return cls(**values)
        except (TypeError, ValueError) as exc:
            raise ConfigError(str(exc)) from None
