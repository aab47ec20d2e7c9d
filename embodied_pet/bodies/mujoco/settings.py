"""Parameters of the MuJoCo pet, validated; plain data so they fit in config.json.

Imports no engine: the run configuration can be checked before MuJoCo is loaded.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from embodied_pet.bodies.arena.battery import BatteryConfig
from embodied_pet.bodies.arena.faults import FAULTS
from embodied_pet.bodies.arena.rooms import ROOM_VARIANTS
from embodied_pet.bodies.arena.watchdog import WATCHDOGS
from embodied_pet.bodies.kind import check_bounds, check_faults, check_fields
from embodied_pet.bodies.mujoco.controller import ControllerConfig
from embodied_pet.errors import ConfigError, check_one_of

ROOMS = tuple(ROOM_VARIANTS)
STARTS = ("auto", "random", "room")
ODOR_FLOWS = ("around", "straight")
MAX_TICK_SECONDS = 10.0
"""The longest tick, s (a tick runs in control periods, so Ctrl-C still answers within one)."""
MAX_CONTROL_SUBSTEPS = 1000
BOUNDS: dict[str, tuple[float, float, bool]] = {
    "tick_seconds": (0.0, MAX_TICK_SECONDS, True),
    "odor_length": (0.01, 100.0, False),  # an e-fold per 1 cm at least: exp() stays finite
    "ball_reach": (0.0, 2.0, True),       # saturated within 2 m of the ball at most
    "block_fraction": (0.0, 1.0, True),
    "aligned": (0.0, math.pi, True),
    "max_speed": (0.0, 100.0, True),
    "odor_noise": (0.0, 0.5, False),
    "drive_noise": (0.0, 1.0, False),
    "change_dead_band": (0.0, 0.5, False),
    "min_expected_progress": (0.0, 10.0, False),
}
"""(low, high, low excluded) per number field: a value outside is refused, never clipped."""


@dataclass(frozen=True)
class MujocoSettings:
    """Everything that shapes the embodied pet's episode.

    Attributes:
        room: a room variant (see ``models.ROOM_VARIANTS``).
        start: ``random`` (seeded pose and ball), ``room`` (the variant's own), or ``auto``
            (the variant's own when it has obstacles, as in the blocked-path scenario).
        tick_seconds: simulated time per agent tick; at cruise speed one tick moves one grid
            cell (0.25 m), so grid and MuJoCo rates compare.
        control_substeps: physics steps between two runs of the drive controller (2: 50 Hz at
            the 0.01 s timestep; the wheel-speed servo is MuJoCo's velocity actuator, at the
            physics rate).
        odor_length: length scale (m) over which an odor falls by 1/e outside its source's reach.
        odor_flow: ``around``: odor flows round the room's obstacles (the distance that sets a
            concentration is the shortest path round them, as the grid's smell follows the path
            round its walls); ``straight``: it passes over them (the straight-line distance), so
            an obstacle between the pet and a dock is met head-on and gone round by S3's detour.
        ball_reach: distance from the ball's centre within which its odor is 0.5.
        odor_noise: standard deviation of the noise on each odor sample.
        drive_noise: relative standard deviation of the forward speed per tick.
        change_dead_band: odor changes smaller than this count as no change (p2 = 0).
        block_fraction: an axis is blocked below this fraction of the progress the drive model
            predicts along it (see ``controller.Drive``).
        min_expected_progress: below this predicted progress (m) along the movement an axis
            cannot be blocked (each axis of a diagonal: this over sqrt 2).
        aligned: heading error (rad) below which the drive is expected to make progress.
        initial_play, play_per_idle_tick, play_per_playing_tick: the play need's start and rates.
        watchdog: ``stop``: a failed watchdog (the pet tipped over or out of the room, a body
            too fast) ends the run with exit code 3; ``report``: it is only a trace event.
        faults: (name, tick) pairs of faults to inject (see :mod:`faults`).
        max_speed: a safety net, m/s: the ball or the pet moving faster than this ends the run
            with a SimulationError, as a MuJoCo warning does (the pet drives at <= 0.6 m/s and
            its pushes send the ball off at ~1 m/s; a contact that goes wrong can fling the ball
            away with no MuJoCo warning at all).
    """

    room: str = "default"
    start: str = "auto"
    tick_seconds: float = 0.5
    control_substeps: int = 2
    odor_length: float = 1.0
    odor_flow: str = "around"
    ball_reach: float = 0.2
    odor_noise: float = 2e-4
    drive_noise: float = 0.02
    change_dead_band: float = 1e-3
    block_fraction: float = 0.3
    min_expected_progress: float = 0.05
    aligned: float = math.radians(15.0)
    initial_play: float = 0.0
    play_per_idle_tick: float = 0.05
    play_per_playing_tick: float = -0.1
    max_speed: float = 5.0
    watchdog: str = "stop"
    faults: tuple[tuple[str, int], ...] = ()
    controller: ControllerConfig = field(default_factory=ControllerConfig)
    battery: BatteryConfig = field(default_factory=BatteryConfig)

    def __post_init__(self) -> None:
        check_one_of("mujoco.room", self.room, ROOMS)
        check_one_of("mujoco.start", self.start, STARTS)
        check_one_of("mujoco.odor_flow", self.odor_flow, ODOR_FLOWS)
        check_one_of("mujoco.watchdog", self.watchdog, WATCHDOGS)
        check_faults(self.faults, "mujoco", FAULTS)
        check_bounds(self, "mujoco", BOUNDS)
        substeps = self.control_substeps
        if not isinstance(substeps, int) or not 1 <= substeps <= MAX_CONTROL_SUBSTEPS:
            raise ConfigError(f"mujoco.control_substeps must be an integer in [1, "
                              f"{MAX_CONTROL_SUBSTEPS}], got {substeps!r}")
        if not 0.0 <= self.initial_play <= 1.0:
            raise ConfigError(f"mujoco.initial_play must be in [0, 1], got {self.initial_play!r}")
        for name in ("play_per_idle_tick", "play_per_playing_tick"):
            if not -1.0 <= getattr(self, name) <= 1.0:
                raise ConfigError(f"mujoco.{name} must be in [-1, 1], got {getattr(self, name)!r}")

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> MujocoSettings:
        """Settings from a config section; unknown fields raise ConfigError naming the valid ones."""
        check_fields(cls, data, "mujoco")
        _check_numbers(cls(), data, "mujoco.")
        values = dict(data)
        if isinstance(values.get("faults"), list):  # JSON: a list of [name, tick] lists
            values["faults"] = tuple(tuple(f) if isinstance(f, list) else f
                                     for f in values["faults"])
        try:
            for name, kind in (("controller", ControllerConfig), ("battery", BatteryConfig)):
                if name in values and isinstance(values[name], dict):
                    values[name] = kind(**values[name])
            return cls(**values)
        except (TypeError, ValueError) as exc:
            raise ConfigError(str(exc)) from None


def _check_numbers(defaults: object, data: Mapping[str, Any], where: str) -> None:
    """Every value whose default is a number must be one (an integer where the default is)."""
    for name, value in data.items():
        default = getattr(defaults, name, None)
        if dataclasses.is_dataclass(default):
            if not isinstance(value, dict):
                raise ConfigError(f"{where}{name} must be an object, got {value!r}")
            known = {f.name for f in dataclasses.fields(default)}
            unknown = sorted(set(value) - known)
            if unknown:
                raise ConfigError(f"unknown {where}{name} fields {unknown}; valid: {sorted(known)}")
            _check_numbers(default, value, f"{where}{name}.")
        elif isinstance(default, (int, float)) and not isinstance(default, bool):
            kinds = (int,) if isinstance(default, int) else (int, float)
            ok = isinstance(value, kinds) and not isinstance(value, bool) and math.isfinite(value)
            if not ok:
                kind = "an integer" if kinds == (int,) else "a number"
                raise ConfigError(f"{where}{name} must be {kind}, got {value!r}")

