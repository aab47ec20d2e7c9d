"""Needs: signals in [0, 1] whose distance from a reference triggers a process (section II.A).

A body provides its needs (the pet's hunger is its battery); a step library may also derive a
need of its own from the agent's experience (:class:`DerivedNeed`), so that a library can add a
process without a body that knows of it.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from embodied_pet.core.conditions import Condition, Tolerance, value_matches


class Need:
    """A need signal; the body decides how it changes, the need keeps it in [0, 1].

    Args:
        name: the need's name (``hunger``, ``play``).
        value: the initial value.
    """

    __slots__ = ("name", "value")

    def __init__(self, name: str, value: float = 0.0) -> None:
        if not 0.0 <= value <= 1.0:
            raise ValueError(f"need {name}: initial value must be in [0, 1], got {value!r}")
        self.name = name
        self.value = float(value)

    def change(self, delta: float) -> float:
        """Add ``delta``, clip to [0, 1], return the new value."""
        v = self.value + delta
        self.value = 0.0 if v < 0.0 else min(v, 1.0)
        return self.value

    def __repr__(self) -> str:
        return f"Need({self.name}={self.value:.3f})"


@dataclass(frozen=True)
class DerivedNeed:
    """A need a step library derives from primitive outcomes, updated once per tick.

    After each tick it changes by ``per_tick``, or by ``per_tick_while`` when ``while_`` holds
    (a primitive's outcome read after the tick), like the paper's rates: play rises 0.05 a tick,
    and falls 0.1 a tick while the agent plays.

    Attributes:
        name: the need's name; it must not be one the body provides.
        per_tick: the change on other ticks (boredom: > 0).
        while_: the condition under which the need is being served (``p2 is -1``).
        per_tick_while: the change while ``while_`` holds (< 0 serves the need).
        initial: the value at the start of an episode.
        activity: what the agent is doing while ``while_`` holds (``exploring``), reported when
            the body reports no consummatory activity of its own. A tick the body does report
            as consummatory but that serves another process (resting at a dock, which the body
            calls ``eating``) is the process's to declare: ``ProcessSpec.served_by``, which
            comes before this.
    """

    name: str
    per_tick: float
    while_: Condition
    per_tick_while: float
    initial: float = 0.0
    activity: str = ""

    def __post_init__(self) -> None:
        for field_name in ("per_tick", "per_tick_while"):
            v = getattr(self, field_name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and -1.0 <= v <= 1.0):
                raise ValueError(f"need {self.name}: {field_name} must be in [-1, 1], got {v!r}")
        if not 0.0 <= self.initial <= 1.0:
            raise ValueError(f"need {self.name}: initial must be in [0, 1], got {self.initial!r}")


class DerivedNeeds:
    """The levels of a library's derived needs over one episode, updated once after every tick.

    The agent keeps one; so does an environment that advances a body for an outside policy
    (``embodied_pet.envs``), so a derived need changes by one rule wherever the body ticks.

    Args:
        derived: the library's derived needs.
        tolerance: how a need's ``while_`` condition matches an outcome.
    """

    def __init__(self, derived: Sequence[DerivedNeed], tolerance: Tolerance) -> None:
        self.derived = tuple(derived)
        self.tolerance = tolerance
        self.levels = {d.name: Need(d.name, d.initial) for d in self.derived}
        self.serving: DerivedNeed | None = None  # the derived need served in the last tick

    def update(self, primitives: Mapping[str, Any], need: Callable[[str], float]) -> None:
        """After a tick: each need changes by ``per_tick_while`` where its condition holds on
        its source (a primitive of ``primitives``, read now, else ``need(source)``), else by
        ``per_tick``."""
        self.serving = None
        for d in self.derived:
            source = d.while_.source
            primitive = primitives.get(source)
            value = primitive.read() if primitive is not None else need(source)
            served = value_matches(d.while_.expected, value, self.tolerance)
            self.levels[d.name].change(d.per_tick_while if served else d.per_tick)
            if served and self.serving is None:
                self.serving = d

    def activity(self, body_activity: str) -> str:
        """The body's activity, or the activity of the derived need served in the last tick
        when the body reports no consummatory activity (it is only ``moving`` or ``idle``).

        The agent's activity is this unless the active process declares that the tick served
        it (:meth:`Agent.activity <embodied_pet.core.agent.Agent.activity>`), which only
        whoever knows the active process can say."""
        if self.serving is not None and body_activity in ("moving", "idle", ""):
            return self.serving.activity or body_activity
        return body_activity
