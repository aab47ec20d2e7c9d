"""Typed outcomes of primitives (the paper's Table I): Amplitude, Change, Result, Vector."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

AMPLITUDE_MAX = 0.5


@dataclass(frozen=True, slots=True)
class Amplitude:
    """Strength of a sense, a float in [0, 0.5]."""

    value: float
    kind: ClassVar[str] = "Amplitude"

    def __post_init__(self) -> None:
        if not (0.0 <= self.value <= AMPLITUDE_MAX) or math.isnan(self.value):
            raise ValueError(f"Amplitude must be in [0, {AMPLITUDE_MAX}], got {self.value!r}")

    def to_json(self) -> float:
        return self.value


@dataclass(frozen=True, slots=True)
class Change:
    """Direction of a change: -1 decrease, 0 no change, 1 increase."""

    value: int
    kind: ClassVar[str] = "Change"

    def __post_init__(self) -> None:
        if self.value not in (-1, 0, 1) or isinstance(self.value, bool):
            raise ValueError(f"Change must be -1, 0 or 1, got {self.value!r}")

    def to_json(self) -> int:
        return self.value


@dataclass(frozen=True, slots=True)
class Result:
    """Whether a primitive executed successfully: 0 or 1."""

    value: int
    kind: ClassVar[str] = "Result"

    def __post_init__(self) -> None:
        if self.value not in (0, 1) or isinstance(self.value, bool):
            raise ValueError(f"Result must be 0 or 1, got {self.value!r}")

    def to_json(self) -> int:
        return self.value


@dataclass(frozen=True, slots=True)
class Vector:
    """End point (x, y) of a heading vector that starts at the agent's position."""

    x: float
    y: float
    kind: ClassVar[str] = "Vector"

    def __post_init__(self) -> None:
        if not (math.isfinite(self.x) and math.isfinite(self.y)):
            raise ValueError(f"Vector components must be finite, got ({self.x!r}, {self.y!r})")

    @property
    def norm(self) -> float:
        return math.hypot(self.x, self.y)

    def angle_to(self, other: Vector) -> float:
        """Unsigned angle in radians between this vector and ``other`` (pi if either is zero)."""
        n = self.norm * other.norm
        if n == 0.0:
            return math.pi
        c = (self.x * other.x + self.y * other.y) / n
        return math.acos(max(-1.0, min(1.0, c)))

    def to_json(self) -> list[float]:
        return [round(self.x, 6), round(self.y, 6)]


Outcome = Amplitude | Change | Result | Vector
OUTCOME_TYPES: dict[str, type] = {t.kind: t for t in (Amplitude, Change, Result, Vector)}

#: Outcome kinds that report an event produced by an action (they can only be observed after it),
#: as opposed to a state that may already hold when a step starts.
EVENT_KINDS = frozenset({"Change", "Result"})


def change_of(delta: float, dead_band: float = 1e-9) -> Change:
    """The Change outcome of a signal difference, with a dead band around zero."""
    if delta > dead_band:
        return Change(1)
    if delta < -dead_band:
        return Change(-1)
    return Change(0)
