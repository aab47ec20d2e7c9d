"""The checks of a step library's conditions against its sources (the primitive specs and the
need names): a bare number typed where its source's kind can take it, a condition that can
never match refused in one line naming the step (see :mod:`embodied_pet.core.library`)."""

from __future__ import annotations

import numbers
from collections.abc import Mapping

from embodied_pet.core.conditions import ANYTHING, ASSIGNED, Condition, Expected, Matches
from embodied_pet.core.outcomes import (
    AMPLITUDE_MAX,
    OUTCOME_TYPES,
    Amplitude,
    Change,
    Result,
    Vector,
)
from embodied_pet.core.primitives import PrimitiveSpec


class LibraryError(ValueError):
    """A step library is inconsistent, or a body cannot run it; the message names the symbol."""


LEVEL = "level"  # the kind of a need's condition: a level in [0, 1]

#: What each kind of source accepts, as the fix of an error says it.
_SPELLINGS = {
    "Amplitude": f"Amplitude(x) (or the bare number x) with 0 <= x <= {AMPLITUDE_MAX}",
    "Change": "Change(-1), Change(0) or Change(1)",
    "Result": "Result(0) or Result(1)",
    "Vector": "Vector(x, y), ANYTHING or Matches(<a Vector source>)",
    LEVEL: "a number in [0, 1]",
}


def spell(value: object) -> str:
    """``value`` as a library spells it: ``Change(0)``, ``Vector(1.0, 0.0)``, ``Matches('p7')``,
    ``0.5``, ``ANYTHING``."""
    if isinstance(value, Vector):
        return f"Vector({value.x!r}, {value.y!r})"
    if isinstance(value, (Amplitude, Change, Result)):
        return f"{value.kind}({value.value!r})"
    if isinstance(value, Matches):
        return f"Matches({value.source!r})"
    return repr(value)


def written(condition: Condition) -> str:
    """A condition as a library writes it: ``Condition('p2', 0)``."""
    return f"Condition({condition.source!r}, {spell(condition.expected)})"


def typed(kind: str, value: object) -> Expected | None:
    """The bare number ``value`` typed for a source of ``kind`` (an outcome kind, or ``level``
    for a need), or None when the kind cannot take it (a bool is no number)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        return None
    number = float(value)
    if kind == LEVEL:
        return number if 0.0 <= number <= 1.0 else None
    if kind == "Amplitude":
        return Amplitude(number) if 0.0 <= number <= AMPLITUDE_MAX else None
    if kind in ("Change", "Result") and number.is_integer():
        allowed = (-1, 0, 1) if kind == "Change" else (0, 1)
        return OUTCOME_TYPES[kind](int(number)) if int(number) in allowed else None
    return None


class Checker:
    """Checks conditions against a library's sources and types their bare numbers."""

    def __init__(self, where: str, primitives: Mapping[str, PrimitiveSpec],
                 kinds: Mapping[str, str], needs: list[str]) -> None:
        self.where = where
        self.primitives = primitives
        self.kinds = kinds
        self.needs = needs

    def _source(self, source: str) -> str:
        spec = self.primitives.get(source)
        if spec is not None:
            return f"{source} ({spec.experience}) has {spec.outcome} outcomes"
        return f"{source} is a need, whose levels are numbers in [0, 1]"

    @staticmethod
    def _fix(source: str, kind: str, expected: object = None) -> str:
        value = getattr(expected, "value", None)
        if kind == LEVEL and isinstance(value, (int, float)) and 0.0 <= value <= 1.0:
            return f"Condition({source!r}, {float(value)!r})"
        return _SPELLINGS[kind]

    def _of_kind(self, kind: str) -> list[str]:
        return [s for s, k in self.kinds.items() if k == kind]

    def check(self, condition: Condition, who: str, role: str, top: bool = False) -> Condition:
        """``condition`` (the ``role`` of ``who``, e.g. step S2's anticipation 3), with a bare
        number typed (a new condition) or as it is (the same object).

        Raises:
            LibraryError: the condition can never match, or its source is unknown.
        """
        source, expected = condition.source, condition.expected
        kind = self.kinds.get(source)
        head = f"{self.where}: {who}'s {role} {written(condition)}"
        if kind is None:
            raise LibraryError(
                f"{self.where}: {who} reads {source!r} ({condition.describe()}, its {role} "
                f"{written(condition)}), which is neither a primitive of the library "
                f"({sorted(self.primitives)}) nor one of its needs ({self.needs})")
        if expected is ANYTHING:
            return condition
        if expected is ASSIGNED:
            if role != "goal":
                raise LibraryError(
                    f"{head}: ASSIGNED is only the goal of a child step, which its parent "
                    f"assigns at run time (with an anticipation on {source!r}); expect "
                    f"{self._fix(source, kind)} here, or ANYTHING")
            if top:
                raise LibraryError(
                    f"{head}: the step starts a process path, so no parent step assigns its "
                    f"goal; write {self._fix(source, kind)}, or make it a child step")
            return condition
        if isinstance(expected, Matches):
            if not role.startswith("anticipation"):
                raise LibraryError(
                    f"{head}: Matches(...) is resolved in an anticipation only; for a goal "
                    f"assigned at run time write the child's goal as ASSIGNED and the parent's "
                    f"anticipation as Condition({source!r}, {spell(expected)})")
            other = self.kinds.get(expected.source)
            if other is None:
                raise LibraryError(
                    f"{head}: matches {expected.source!r}, which is neither a primitive of the "
                    f"library ({sorted(self.primitives)}) nor one of its needs ({self.needs})")
            if other != kind:
                same = [s for s in self._of_kind(kind) if s != source]
                raise LibraryError(
                    f"{head} can never match: {self._source(source)} but "
                    f"{self._source(expected.source).replace(' outcomes', ' ones')}; Matches "
                    f"needs a source of the same kind"
                    + (f" ({', '.join(same)})" if same else " (the library has no other)"))
            return condition
        if type(expected) in OUTCOME_TYPES.values():
            other_kind = expected.kind  # type: ignore[union-attr]
            if other_kind == kind:
                return condition
            raise LibraryError(f"{head} can never match: {self._source(source)}, not "
                               f"{other_kind} ones; write {self._fix(source, kind, expected)}")
        value = typed(kind, expected)
        if value is None:
            number = isinstance(expected, numbers.Real) and not isinstance(expected, bool)
            what = f"{spell(expected)} is none of them" if number else \
                f"{spell(expected)} is not {'a level' if kind == LEVEL else 'an outcome'}"
            raise LibraryError(f"{head} can never match: {self._source(source)} and {what}; "
                               f"write {self._fix(source, kind)}")
        if type(value) is type(expected) and value == expected:
            return condition
        return Condition(source, value)
