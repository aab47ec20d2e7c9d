"""Primitives: indivisible sensor or motor functions, called without arguments, with typed outcomes.

A body binds each primitive symbol of the step library to its own functions. A *sensor* primitive
reads the sensory memory and costs no time. A *motor* primitive *initiates* movement; the body
executes what was initiated when the tick passes, and the primitive's Result is read afterwards.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Protocol

from embodied_pet.core.outcomes import OUTCOME_TYPES, Outcome


@dataclass(frozen=True, slots=True)
class PrimitiveSpec:
    """What a primitive is: its symbol, outcome kind, the experience it gives, motor or sensor."""

    symbol: str
    outcome: str
    experience: str
    motor: bool = False

    def __post_init__(self) -> None:
        if self.outcome not in OUTCOME_TYPES:
            raise ValueError(
                f"primitive {self.symbol}: outcome kind {self.outcome!r} is not one of "
                f"{sorted(OUTCOME_TYPES)}"
            )
        if self.motor and self.outcome != "Result":
            raise ValueError(f"motor primitive {self.symbol} must have a Result outcome")


@dataclass(frozen=True, slots=True)
class Primitive:
    """A primitive bound to a body.

    Attributes:
        spec: the primitive's specification.
        read: returns the outcome (for a motor primitive: the Result of the last executed movement).
        initiate: motor primitives only: initiates the movement, executed at the next tick.
    """

    spec: PrimitiveSpec
    read: Callable[[], Outcome]
    initiate: Callable[[], None] | None = None

    def __post_init__(self) -> None:
        if self.spec.motor != (self.initiate is not None):
            raise ValueError(
                f"primitive {self.spec.symbol}: a motor primitive needs `initiate`, "
                "a sensor primitive must not have one"
            )


class Body(Protocol):
    """What the cognitive core needs from a body: primitives, need signals and a clock."""

    @property
    def primitives(self) -> Mapping[str, Primitive]:
        """The body's primitives by symbol."""
        ...

    def need(self, name: str) -> float:
        """Current value of a need signal, in [0, 1]."""
        ...

    def tick(self) -> None:
        """Advance one tick: execute initiated movement, update needs and the sensory memory."""
        ...


def bind(specs: Mapping[str, PrimitiveSpec], functions: Mapping[str, Callable[..., object]],
         initiators: Mapping[str, Callable[[], None]]) -> dict[str, Primitive]:
    """Bind a step library's primitive specs to a body's read and initiate functions.

    Raises:
        ValueError: when a spec has no function, naming the missing symbols.
    """
    missing = sorted(s for s in specs if s not in functions or (specs[s].motor and s not in initiators))
    if missing:
        raise ValueError(f"the body provides no function for primitives {missing}")
    return {
        s: Primitive(spec, functions[s], initiators.get(s) if spec.motor else None)  # type: ignore[arg-type]
        for s, spec in specs.items()
    }
