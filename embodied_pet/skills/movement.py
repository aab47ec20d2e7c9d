"""The movement step S3: composes the axis primitives p3..p6 by the signs of the target heading.

The goal ``p8 is (x, y)`` is assigned by the parent (``p8 matches p7``). Each iteration is one
movement: the primitives for the target's non-zero components (after a dead zone, so a target
within 22.5 degrees of an axis moves along it, and with hysteresis, so a target near a sector
boundary keeps the last composition) are initiated together: a diagonal target gives one
diagonal movement, not a zig-zag.

Adaptation: when an axis primitive returns Result 0 (blocked), the step recomposes. A blocked axis
of a diagonal composition is dropped; a blocked single axis is replaced by a perpendicular one
(a detour, on the side the target leans to, kept until the detour is over). The next runs of the
step get the detour as their goal (a reassigned goal: turn that way and move), and the blocked
axis is tried again after ``detour_moves`` runs.
"""

from __future__ import annotations

import math
from collections.abc import MutableMapping
from typing import Any

from embodied_pet.core.conditions import ASSIGNED, Condition
from embodied_pet.core.outcomes import Result, Vector
from embodied_pet.core.steps import Step

AXIS_PRIMITIVES = {(1, 0): "p3", (-1, 0): "p4", (0, 1): "p5", (0, -1): "p6"}
PRIMITIVE_AXES = {s: a for a, s in AXIS_PRIMITIVES.items()}
_DEAD_ZONE = math.sin(math.radians(22.5))
_SUCCESS = Result(1)
_MOVES = {s: Condition(s, _SUCCESS) for s in AXIS_PRIMITIVES.values()}


def axis_signs(target: Vector, previous: tuple[int, int] | None = None,
               hysteresis_deg: float = 5.0) -> tuple[int, int]:
    """Signs of the target's components, zero where a component is within the dead zone.

    With ``previous`` signs, they are kept while the target stays within ``hysteresis_deg`` of
    their sector, so a target near a sector boundary does not flip the composition every move.
    """
    if previous is not None and previous != (0, 0) and target.norm > 0.0:
        off = math.atan2(target.y, target.x) - math.atan2(previous[1], previous[0])
        off = abs(math.atan2(math.sin(off), math.cos(off)))
        if off <= math.radians(22.5 + hysteresis_deg):
            return previous
    norm = target.norm
    if norm == 0.0:
        return 0, 0
    sx = 0 if abs(target.x) < _DEAD_ZONE * norm else (1 if target.x > 0 else -1)
    sy = 0 if abs(target.y) < _DEAD_ZONE * norm else (1 if target.y > 0 else -1)
    return sx, sy


class MovementStep(Step):
    """S3: move so that the agent's heading p8 becomes the assigned target vector.

    Args:
        name: step name.
        detour_moves: movements a blocked axis stays replaced before it is tried again.
        max_conflicts: blocked movements tolerated before the step fails upward. The default, 0,
            hands a blocked movement straight back to the parent, which re-reads the direction
            from where the agent now is; the recomposition is remembered for the next movement.
    """

    def __init__(self, name: str = "S3", detour_moves: int = 6, max_conflicts: int = 0) -> None:
        super().__init__(
            name,
            goal=Condition("p8", ASSIGNED),
            anticipations=tuple(_MOVES.values()),
            max_conflicts=max_conflicts,
            description="movement step: p3/p4 for the target's x sign, p5/p6 for its y sign",
        )
        if detour_moves < 1:
            raise ValueError(f"{name}: detour_moves must be >= 1, got {detour_moves}")
        self.detour_moves = detour_moves

    def begin(self, goal: Condition, memory: MutableMapping[str, Any]) -> Condition:
        """The goal for this run: the assigned heading, or the detour that replaces a blocked axis.

        Each run that uses a detour counts it down; at zero the blocked axis is tried again.
        """
        target = goal.expected
        if not isinstance(target, Vector):
            raise TypeError(f"{self.name}: goal must be a Vector, got {target!r}")
        detours: dict[str, list[Any]] = memory.setdefault("detours", {})
        if not detours:
            return goal
        sx, sy = axis_signs(target, memory.get("signs"))
        symbols = [AXIS_PRIMITIVES[a] for a in ((sx, 0), (0, sy)) if a != (0, 0)]
        used: list[str] = []
        for symbol in symbols:
            detour = detours.get(symbol)
            if detour is None:
                used.append(symbol)
                continue
            substitute, left = detour
            if left <= 1:
                del detours[symbol]
            else:
                detour[1] = left - 1
            if substitute is not None:
                used.append(substitute)
        if not used or sorted(used) == sorted(symbols):
            return goal
        x = sum(PRIMITIVE_AXES[u][0] for u in dict.fromkeys(used))
        y = sum(PRIMITIVE_AXES[u][1] for u in dict.fromkeys(used))
        if x == 0 and y == 0:
            return goal
        return goal.assign(Vector(float(x), float(y)))

    def compose(self, goal: Condition, memory: MutableMapping[str, Any]) -> tuple[Condition, ...]:
        target = goal.expected
        if not isinstance(target, Vector):
            raise TypeError(f"{self.name}: goal must be a Vector, got {target!r}")
        sx, sy = memory["signs"] = axis_signs(target, memory.get("signs"))
        return tuple(_MOVES[AXIS_PRIMITIVES[a]] for a in ((sx, 0), (0, sy)) if a != (0, 0))

    def adapt(self, goal: Condition, failed: Condition, memory: MutableMapping[str, Any]) -> str:
        target = goal.expected
        assert isinstance(target, Vector)
        detours: dict[str, list[Any]] = memory.setdefault("detours", {})
        sides: dict[str, str] = memory.setdefault("sides", {})
        blocked = failed.source
        for axis, detour in detours.items():
            if detour[0] == blocked:  # the detour is blocked too: go round the other side
                px, py = PRIMITIVE_AXES[blocked]
                other = AXIS_PRIMITIVES[(-px, -py)]
                detours[axis] = [other, self.detour_moves]
                sides[axis] = other
                return f"{blocked} blocked too: recompose {self.name} as {other} instead of {axis}"
        sx, sy = axis_signs(target)
        if sx != 0 and sy != 0:
            detours[blocked] = [None, self.detour_moves]
            return f"{blocked} blocked: move along the free axis only for {self.detour_moves} moves"
        substitute = sides.get(blocked)
        if substitute is None:  # perpendicular, on the side the raw target leans to
            ax, _ = PRIMITIVE_AXES[blocked]
            lean = target.y if ax else target.x
            sign = 1 if lean >= 0 else -1
            substitute = AXIS_PRIMITIVES[(0, sign) if ax else (sign, 0)]
            sides[blocked] = substitute
        detours[blocked] = [substitute, self.detour_moves]
        return f"{blocked} blocked: recompose {self.name} as {substitute} for {self.detour_moves} moves"
