"""The movement step S3: composes the axis primitives p3..p6 by the signs of the target heading.

The goal ``p8 is (x, y)`` is assigned by the parent (``p8 matches p7``). Each iteration is one
movement: the primitives for the target's non-zero components (after a dead zone, so a target
within 22.5 degrees of an axis moves along it, and with hysteresis, so a target near a sector
boundary keeps the last composition) are initiated together: a diagonal target gives one
diagonal movement, not a zig-zag.

Adaptation: a detour round an obstacle, a bug-style wall following kept in the step's
per-process memory (so it lasts over the parent's retries and re-plans within one activation).

- When an axis primitive returns Result 0 (blocked), the step recomposes: the blocked axis is
  replaced by a perpendicular *side*. For a diagonal target the side is the target's other
  component; for a single axis it is the side chosen the last time this axis was blocked in this
  activation, else the side the raw target leans to.
- While the detour lasts, every run whose target pushes into the blocked axis gets the side as a
  reassigned goal (turn that way and move). Progress counts the runs that start facing the side
  and end without a conflict: the run that turns the agent round does not count, however many
  ticks the turn takes.
- After a leg of ``detour_moves`` such moves the step probes round the corner: a diagonal of the
  blocked axis and the side, which the next runs get as their goal. ``probe_runs`` clean runs
  end the detour; a block resumes it on the same side, with a leg one move longer each time.
- The side blocked too: the other side, once, with a first leg long enough to pass where the
  first side was tried. A diagonal whose other component is blocked too (a corner, or a stall
  against one wall that cannot tell the two axes apart) follows the second blocked axis's wall,
  away from the first. Both sides blocked: back away for a leg, then start afresh.
- A target that points away from the blocked axis (the obstacle is behind) ends the detour.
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
AXIS_VECTORS = {s: Vector(float(a[0]), float(a[1])) for s, a in PRIMITIVE_AXES.items()}
_DEAD_ZONE = math.sin(math.radians(22.5))
_SUCCESS = Result(1)
_MOVES = {s: Condition(s, _SUCCESS) for s in AXIS_PRIMITIVES.values()}
_MAX_LEG = 8  # the longest detour leg between two probes, in moves
_PROBE_SIDE = 0.8  # the side component of a probe: a diagonal, the blocked axis compared first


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


def _opposite(symbol: str) -> str:
    ax, ay = PRIMITIVE_AXES[symbol]
    return AXIS_PRIMITIVES[(-ax, -ay)]


def _composition(signs: tuple[int, int], target: Vector | None = None) -> list[str]:
    """The axis primitives for ``signs``; for a diagonal, the target's larger component first.

    The order is the order in which the Results are compared: when a diagonal movement stalls
    on both axes, the first (the component that matters more for the target) is the blocked one.
    """
    sx, sy = signs
    axes = [a for a in ((sx, 0), (0, sy)) if a != (0, 0)]
    if len(axes) == 2 and target is not None and abs(target.y) > abs(target.x):
        axes.reverse()
    return [AXIS_PRIMITIVES[a] for a in axes]


class MovementStep(Step):
    """S3: move so that the agent's heading p8 becomes the assigned target vector.

    Args:
        name: step name.
        detour_moves: moves along the side before the blocked axis is probed again.
        probe_runs: clean runs towards the assigned goal that end a detour.
        max_conflicts: blocked movements tolerated before the step fails upward. The default, 0,
            hands a blocked movement straight back to the parent, which re-reads the direction
            from where the agent now is; the recomposition is remembered for the next movement.
    """

    def __init__(self, name: str = "S3", detour_moves: int = 1, probe_runs: int = 2,
                 max_conflicts: int = 0) -> None:
        super().__init__(
            name,
            goal=Condition("p8", ASSIGNED),
            anticipations=tuple(_MOVES.values()),
            max_conflicts=max_conflicts,
            description="movement step: p3/p4 for the target's x sign, p5/p6 for its y sign",
        )
        if detour_moves < 1 or probe_runs < 1:
            raise ValueError(f"{name}: detour_moves ({detour_moves}) and probe_runs "
                             f"({probe_runs}) must be >= 1")
        self.detour_moves = detour_moves
        self.probe_runs = probe_runs

    # -- the Step hooks ----------------------------------------------------------------------
    def begin(self, goal: Condition, memory: MutableMapping[str, Any]) -> Condition:
        """The goal for this run: the assigned heading, or the detour's side (a reassigned goal)."""
        target = _vector(self.name, goal)
        used_before, clean = memory.get("used"), memory.get("clean", True)
        memory["clean"] = True
        used = self._choose(target, memory.get("detour"), used_before, clean, memory)
        memory["used"] = used
        return goal if used is target else goal.assign(used)

    def compose(self, goal: Condition, memory: MutableMapping[str, Any]) -> tuple[Condition, ...]:
        target = _vector(self.name, goal)
        memory["signs"] = signs = axis_signs(target, memory.get("signs"))
        return tuple(_MOVES[s] for s in _composition(signs, target))

    def adapt(self, goal: Condition, failed: Condition, memory: MutableMapping[str, Any]) -> str:
        blocked = failed.source
        memory["clean"] = False
        sides: dict[str, str] = memory.setdefault("sides", {})
        det: dict[str, Any] | None = memory.get("detour")
        probing = det is not None and det["probe"] and memory.get("used") == _probe(det)
        if det is not None and not probing and blocked == det["side"]:
            return self._side_blocked(memory, sides)
        if det is not None and (probing or blocked == det["blocked"]):
            det["grow"] = min(det["grow"] + 1, _MAX_LEG)
            det.update(probe=0, leg=det["grow"])
            return (f"{det['blocked']} still blocked: keep going round by {det['side']} "
                    f"for {det['leg']} moves")
        target = _vector(self.name, goal)
        composition = _composition(axis_signs(target), target)
        others = [s for s in composition if s != blocked]
        diagonal = len(composition) == 2 and bool(others)
        side = sides.get(blocked) or (others[0] if diagonal else _lean(blocked, target))
        sides[blocked] = side
        diagonal = diagonal and side == others[0]
        memory["detour"] = _detour(blocked, side, self.detour_moves, diagonal=diagonal)
        if diagonal:
            return f"{blocked} blocked: move along the free axis {side} only"
        return f"{blocked} blocked: recompose {self.name} as {side} instead of {blocked}"

    # -- the detour policy -------------------------------------------------------------------
    # The streak (clean runs on the side) is recomputed by every run that follows a conflict,
    # and ``travelled`` is read only at the first flip: neither needs resetting elsewhere.
    def _choose(self, target: Vector, det: dict[str, Any] | None, used_before: object,
                clean: bool, memory: MutableMapping[str, Any]) -> Vector:
        if det is None:
            return target
        bx, by = PRIMITIVE_AXES[det["blocked"]]
        sx, sy = axis_signs(target)
        along = sx * bx + sy * by
        if along < 0:  # the target points away from the obstacle
            memory["detour"] = None
            return target
        if along == 0:  # the target does not push into the blocked axis: no need to go round
            return target
        side = AXIS_VECTORS[det["side"]]
        if det["probe"]:
            probe = _probe(det)
            if clean and used_before == probe:
                det["probe"] -= 1
            if det["probe"] <= 0:
                memory["detour"] = None
                return target
            return probe
        det["streak"] = det["streak"] + 1 if (clean and used_before == side) else 0
        if det["streak"] > 1:
            det["travelled"] += 1
        if det["streak"] - 1 >= det["leg"]:  # the first run on the side turns the agent
            if det["retreat"]:
                memory["detour"] = None
                return target
            det["probe"] = self.probe_runs
            return _probe(det)
        return side

    def _side_blocked(self, memory: MutableMapping[str, Any], sides: dict[str, str]) -> str:
        det = memory["detour"]
        blocked, side = det["blocked"], det["side"]
        if det["diagonal"]:  # both axes of the diagonal: follow the second wall, away from the first
            away = _opposite(blocked)  # never back towards the first wall, whatever was learnt
            sides[side] = away
            memory["detour"] = _detour(side, away, self.detour_moves)
            return f"{side} blocked too: follow {side}'s obstacle by {away}, away from {blocked}"
        if not det["flipped"]:
            other = _opposite(side)
            sides[blocked] = other
            # back past where the first side was tried before probing again
            det.update(side=other, flipped=True, leg=det["travelled"] + self.detour_moves,
                       grow=self.detour_moves)
            return f"{side} blocked too: go round the other side, {other} instead of {blocked}"
        if not det["retreat"]:
            back = _opposite(blocked)
            det.update(side=back, retreat=True, leg=self.detour_moves)
            return (f"both sides of {blocked} blocked: back away by {back} "
                    f"for {self.detour_moves} moves")
        memory["detour"] = None
        return f"{side} blocked while backing away from {blocked}: start afresh"


def _detour(blocked: str, side: str, leg: int, diagonal: bool = False) -> dict[str, Any]:
    return {"blocked": blocked, "side": side, "diagonal": diagonal, "flipped": False,
            "retreat": False, "probe": 0, "streak": 0, "leg": leg, "grow": leg, "travelled": 0}


def _probe(det: dict[str, Any]) -> Vector:
    """The probe heading: diagonally round the corner, mainly along the blocked axis."""
    bx, by = PRIMITIVE_AXES[det["blocked"]]
    sx, sy = PRIMITIVE_AXES[det["side"]]
    return Vector(bx + _PROBE_SIDE * sx, by + _PROBE_SIDE * sy)


def _lean(blocked: str, target: Vector) -> str:
    """The perpendicular axis on the side the raw target leans to (+ when it does not lean)."""
    ax, _ = PRIMITIVE_AXES[blocked]
    lean = target.y if ax else target.x
    sign = 1 if lean >= 0 else -1
    return AXIS_PRIMITIVES[(0, sign) if ax else (sign, 0)]


def _vector(name: str, goal: Condition) -> Vector:
    target = goal.expected
    if not isinstance(target, Vector):
        raise TypeError(f"{name}: goal must be a Vector, got {target!r}")
    return target
