"""Goals and anticipations: conditions ``source -> expected value``.

A source is a primitive symbol (``"p1"``) or a need name (``"hunger"``). The expected value is an
outcome (or a need level), :data:`ANYTHING` (the call is made for its outcome), :class:`Matches`
(the outcome of another source becomes the expected value: the paper's Fig. 2 adaptation), or
:data:`ASSIGNED` (an emerging goal that the parent assigns at run time).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from embodied_pet.core.outcomes import Amplitude, Outcome, Vector


class _Marker:
    __slots__ = ("name",)

    def __init__(self, name: str) -> None:
        self.name = name

    def __repr__(self) -> str:
        return self.name

    def __reduce__(self) -> str:
        return self.name


ANYTHING = _Marker("ANYTHING")
"""Expected value that accepts every outcome."""

ASSIGNED = _Marker("ASSIGNED")
"""Expected value of an emerging goal: the parent step assigns it when it runs the step."""


@dataclass(frozen=True, slots=True)
class Matches:
    """Expected value taken from the latest outcome of another source (``p8 matches p7``)."""

    source: str

    def __repr__(self) -> str:
        return f"matches({self.source})"


Expected = Outcome | float | _Marker | Matches


@dataclass(frozen=True, slots=True)
class Tolerance:
    """How close an observed value must be to the expected one to match.

    Attributes:
        level: absolute tolerance for amplitudes and need levels.
        heading_deg: largest angle between two vectors that still match.
    """

    level: float = 1e-9
    heading_deg: float = 30.0
    cos_heading: float = field(init=False, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "cos_heading", math.cos(math.radians(self.heading_deg)))
        if not (0.0 < self.heading_deg < 90.0):
            raise ValueError(
                f"heading tolerance must be in (0, 90) degrees, got {self.heading_deg!r}"
            )
        if self.level < 0.0:
            raise ValueError(f"level tolerance must be >= 0, got {self.level!r}")


@dataclass(frozen=True, slots=True)
class Condition:
    """A pair *source -> expected value*, used for goals and anticipations.

    The expected value has the type of what the source gives: an outcome of the primitive's
    kind (``Condition("p2", Change(1))``, ``Condition("p1", Amplitude(0.5))``) or, for a need,
    a level in [0, 1] (``Condition("hunger", 0.0)``). A condition alone does not know its
    source's kind; the :class:`~embodied_pet.core.library.StepLibrary` that uses it does, and
    when it is built it types a bare number the kind can take (``Condition("p2", 0)`` becomes
    ``Condition("p2", Change(0))``) and refuses, naming the step, one that could never match (a
    Change of 2, a Result of 0.5, an Amplitude of 0.7, a number for a Vector, an outcome of
    another kind, a level outside [0, 1], ``Matches`` of a source of another kind, an unknown
    source).

    As an anticipation, a condition is checked in *every* iteration of its step, when the walk
    reaches it, and it breaks (a conflict at that iteration) whenever it does not hold then;
    what only holds in the end is a goal: the goal of a child step, which the anticipation on the
    same source runs until it holds (see :class:`~embodied_pet.core.steps.Step`)::

        # wrong: "will hold once at the food"        # right: REACH's goal is p1 is 0.5
        Step("EAT", goal=Condition("hunger", 0.0),    Step("EAT", goal=Condition("hunger", 0.0),
             anticipations=(...,                           anticipations=(
                 Condition("p1", Amplitude(0.5))),             Condition("p1", Amplitude(0.5)),),
             children=(S3,))                               children=(REACH,))
    """

    source: str
    expected: Expected

    def __post_init__(self) -> None:
        if not isinstance(self.source, str) or not self.source:
            raise ValueError(f"a condition's source must be a non-empty name, got {self.source!r}")

    def describe(self) -> str:
        """Human-readable form, e.g. ``p1 is 0.5``."""
        return f"{self.source} is {format_value(self.expected)}"

    def assign(self, expected: Expected) -> Condition:
        """A copy with another expected value (used to assign emerging goals)."""
        return Condition(self.source, expected)


def format_value(value: object) -> str:
    """Short text for an outcome, level or marker, used in traces and trees."""
    if isinstance(value, Vector):
        return f"({value.x:.3g}, {value.y:.3g})"
    if hasattr(value, "value") and hasattr(value, "kind"):
        return f"{value.value}"  # type: ignore[attr-defined]
    if isinstance(value, float):
        return f"{value:.4g}"
    return repr(value)


def value_matches(expected: Expected, observed: object, tol: Tolerance) -> bool:
    """Whether ``observed`` satisfies ``expected``. Markers must be resolved before calling."""
    kind = type(expected)
    if kind is Vector:
        if type(observed) is not Vector:
            return False
        ex, ob = expected, observed
        n = math.hypot(ex.x, ex.y) * math.hypot(ob.x, ob.y)  # type: ignore[union-attr]
        return n > 0.0 and (ex.x * ob.x + ex.y * ob.y) >= n * tol.cos_heading  # type: ignore[union-attr]
    if kind is Amplitude:
        return type(observed) is Amplitude and abs(observed.value - expected.value) <= tol.level  # type: ignore[union-attr]
    if expected is ANYTHING:
        return True
    if kind is float or kind is int:
        level = observed.value if type(observed) is Amplitude else observed  # type: ignore[union-attr]
        return isinstance(level, (int, float)) and abs(float(level) - float(expected)) <= tol.level  # type: ignore[arg-type]
    if kind is _Marker or kind is Matches:
        raise ValueError(f"expected value {expected!r} must be resolved before it is compared")
    return type(observed) is kind and observed == expected
