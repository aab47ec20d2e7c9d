"""What one env step exchanges, whatever the interface: the observation's fields and the action.

The **observation** holds the outcome of each of Table I's primitives, typed by its outcome kind,
and the level of each need of the step library, plus ``pixels`` when asked for:

======================  ========================  ============================================
field                   outcome kind              value
======================  ========================  ============================================
``p1``                  Amplitude                 float64 (1,) in [0, 0.5]
``p2``                  Change                    int64 scalar in {0, 1, 2}: the change + 1
                                                  (0 fell, 1 no change, 2 rose)
``p3`` .. ``p6``        Result                    int64 scalar in {0, 1} (the last movement's)
``p7`` .. ``p9``        Vector                    float64 (2,), a unit vector (zero only when
                                                  the body reports no direction)
``hunger``, ``play``..  a need                    float64 (1,) in [0, 1]
``pixels``              (optional)                uint8 (H, W, 3)
======================  ========================  ============================================

Every continuous field is an array of at least one dimension and every discrete one counts from
0, as RL libraries need (Stable-Baselines3's ``check_env`` refuses 0-d ``Box`` observations and
``Discrete`` spaces that do not start at 0, and its ``MultiInputPolicy`` takes only 1-d or image
``Dict`` entries). :func:`encode` and :func:`decode` map an outcome to its value and back
exactly; :func:`encode_level` and :func:`decode_level` do the same for a need's level.

The **action** is the movement the motor primitives initiate in this tick, one of nine (what the
structural agent does each tick: at most one x and one y component, S3's composition):

====  ========  ===================
 0    none      nothing initiated
 1    +x        p3
 2    -x        p4
 3    +y        p5
 4    -y        p6
 5    +x+y      p3 + p5
 6    -x+y      p4 + p5
 7    -x-y      p4 + p6
 8    +x-y      p3 + p6
====  ========  ===================
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from embodied_pet.core.outcomes import AMPLITUDE_MAX, Amplitude, Change, Outcome, Result, Vector
from embodied_pet.core.primitives import PrimitiveSpec
from embodied_pet.skills.movement import AXIS_PRIMITIVES

MOVEMENTS: tuple[tuple[int, int], ...] = (
    (0, 0), (1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (-1, 1), (-1, -1), (1, -1))
"""The (x, y) signs of each action's movement, by action index."""

ACTION_NAMES = ("none", "+x", "-x", "+y", "-y", "+x+y", "-x+y", "-x-y", "+x-y")
"""What each action does, by index."""

ACTION_OF: dict[tuple[int, int], int] = {m: i for i, m in enumerate(MOVEMENTS)}

PRIMITIVES_OF: tuple[tuple[str, ...], ...] = tuple(
    tuple(AXIS_PRIMITIVES[a] for a in ((m[0], 0), (0, m[1])) if a != (0, 0)) for m in MOVEMENTS)
"""The motor primitives each action initiates (``("p3", "p5")`` for ``+x+y``)."""

ALLOWED_ACTIONS = ", ".join(f"{i} {n}" for i, n in enumerate(ACTION_NAMES))

_UNIT = 1e-12  # a vector whose norm is within this of 1 is kept as it is


class ActionError(ValueError):
    """An action outside the action space; the message names it and the allowed actions."""


def check_action(action: Any) -> int:
    """The action index of ``action`` (an int, a NumPy integer or a 0-d integer array).

    Raises:
        ActionError: ``action`` is not one of the nine movements.
    """
    value = action
    if isinstance(value, np.ndarray) and value.shape == ():
        value = value.item()
    ok = isinstance(value, numbers.Integral) and not isinstance(value, (bool, np.bool_))
    if not ok or not 0 <= int(value) < len(MOVEMENTS):
        raise ActionError(f"action {action!r} is not in the action space; allowed: integers "
                          f"0..{len(MOVEMENTS) - 1} ({ALLOWED_ACTIONS})")
    return int(value)


@dataclass(frozen=True)
class Field:
    """One entry of the observation.

    Attributes:
        name: its key (``p1``, ``hunger``, ``pixels``).
        kind: an outcome kind (Amplitude, Change, Result, Vector), ``need`` or ``pixels``.
        shape, dtype: of the array.
        low, high: the bounds of its values.
    """

    name: str
    kind: str
    shape: tuple[int, ...]
    dtype: type
    low: float
    high: float

    @property
    def discrete(self) -> bool:
        """Whether the values are integers (a Change or a Result)."""
        return self.kind in ("Change", "Result")


CHANGE_OFFSET = 1
"""Added to a Change (-1, 0, 1) to give its observed value (0, 1, 2): discrete fields start at 0."""

_KINDS: dict[str, tuple[tuple[int, ...], type, float, float]] = {
    "Amplitude": ((1,), np.float64, 0.0, AMPLITUDE_MAX),
    "Change": ((), np.int64, 0, 2),
    "Result": ((), np.int64, 0, 1),
    "Vector": ((2,), np.float64, -1.0, 1.0),
    "need": ((1,), np.float64, 0.0, 1.0),
}


def fields(primitives: Mapping[str, PrimitiveSpec], needs: Sequence[str],
           pixels: tuple[int, int] | None = None) -> tuple[Field, ...]:
    """The observation's fields: each primitive by its outcome kind, each need, and ``pixels``
    of (width, height) when given.

    Raises:
        ValueError: a need has the name of a primitive (the keys would collide).
    """
    clash = sorted(set(primitives) & set(needs))
    if clash:
        raise ValueError(f"needs {clash} have the names of primitives; the observation keys "
                         "would collide")
    out = [Field(s, spec.outcome, *_KINDS[spec.outcome]) for s, spec in primitives.items()]
    out += [Field(n, "need", *_KINDS["need"]) for n in needs]
    if pixels is not None:
        w, h = pixels
        out.append(Field("pixels", "pixels", (h, w, 3), np.uint8, 0, 255))
    return tuple(out)


def encode(outcome: Outcome) -> np.ndarray | np.int64:
    """An outcome as its observation value; a vector scaled to unit length."""
    kind = type(outcome)
    if kind is Vector:
        x, y = outcome.x, outcome.y  # type: ignore[union-attr]
        n = math.hypot(x, y)
        if n > 0.0 and abs(n - 1.0) > _UNIT:
            x, y = x / n, y / n
        return np.array((x, y), np.float64)
    if kind is Amplitude:
        return np.array((outcome.value,), np.float64)  # type: ignore[union-attr]
    if kind is Change:
        return np.int64(outcome.value + CHANGE_OFFSET)  # type: ignore[union-attr]
    return np.int64(outcome.value)  # type: ignore[union-attr]


def decode(kind: str, value: Any) -> Outcome:
    """The typed outcome of an observation value of ``kind`` (the inverse of :func:`encode`)."""
    if kind == "Vector":
        x, y = value
        return Vector(float(x), float(y))
    if kind == "Amplitude":
        return Amplitude(float(np.asarray(value).item()))
    if kind == "Change":
        return Change(int(np.asarray(value).item()) - CHANGE_OFFSET)
    if kind == "Result":
        return Result(int(np.asarray(value).item()))
    raise ValueError(f"outcome kind {kind!r} is not one of Amplitude, Change, Result, Vector")


def encode_level(level: float) -> np.ndarray:
    """A need's level as its observation value, a float64 array of shape (1,)."""
    return np.array((level,), np.float64)


def decode_level(value: Any) -> float:
    """The level of a need's observation value (the inverse of :func:`encode_level`)."""
    return float(np.asarray(value).item())
