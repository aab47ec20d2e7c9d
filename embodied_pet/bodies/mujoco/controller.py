"""The low-level drive controller: steers the pet along a commanded world direction.

It runs inside the tick, every ``substeps`` physics steps (the wheel-speed servo itself is
MuJoCo's velocity actuator, at the physics rate): yaw rate proportional to the heading error,
forward speed falling with the error's cosine to zero at ``turn_in_place`` (turn in place beyond).
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class ControllerConfig:
    """Drive controller gains and limits.

    Attributes:
        cruise_speed: forward speed when aligned, m/s.
        max_turn_rate: largest yaw-rate command, rad/s.
        heading_gain: yaw rate per radian of heading error, 1/s.
        turn_in_place: heading error (rad) beyond which the pet turns without driving.
    """

    cruise_speed: float = 0.5
    max_turn_rate: float = 2.0
    heading_gain: float = 3.0
    turn_in_place: float = math.radians(90.0)

    def __post_init__(self) -> None:
        if self.cruise_speed <= 0 or self.max_turn_rate <= 0 or self.heading_gain <= 0:
            raise ValueError(
                f"mujoco.controller: cruise_speed ({self.cruise_speed}), max_turn_rate "
                f"({self.max_turn_rate}) and heading_gain ({self.heading_gain}) must be > 0")


def wrap(angle: float) -> float:
    """Angle wrapped to (-pi, pi]."""
    return math.atan2(math.sin(angle), math.cos(angle))


def drive_command(cfg: ControllerConfig, heading: float, target: float | None) -> tuple[float, float]:
    """(forward speed, yaw rate) that turn ``heading`` towards ``target`` (None: stop)."""
    if target is None:
        return 0.0, 0.0
    error = wrap(target - heading)
    turn = max(-cfg.max_turn_rate, min(cfg.max_turn_rate, cfg.heading_gain * error))
    off = abs(error)
    if off >= cfg.turn_in_place:
        return 0.0, turn
    return cfg.cruise_speed * math.cos(off * (math.pi / 2) / cfg.turn_in_place), turn
