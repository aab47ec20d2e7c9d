"""Step libraries: the unit a user writes, runs and validates (its primitives, processes, policies).

A :class:`StepLibrary` declares the primitives it needs (Table I specs), its processes (each a
need answered by a process path of shared step objects) and the arbiter's trigger policies, by
priority. Bodies know nothing of libraries: :meth:`StepLibrary.check` compares what a library
needs with what a body provides and names the first thing missing.

Every condition of a library (each step's goal and anticipations, each derived need's ``while_``)
is checked against the primitive specs and the need names when the library is built, so that a
condition that could never match is an error naming the step, not a silent run of conflicts:

- a primitive's condition expects an outcome of the primitive's kind (Table I). A bare number
  that the kind can type is typed: ``Condition("p2", 0)`` becomes ``Condition("p2", Change(0))``
  for a Change primitive, ``0.5`` becomes ``Amplitude(0.5)``, ``1`` becomes ``Result(1)``; the
  step then behaves exactly as if it had been written typed. A number a kind cannot take (a
  Change of 2, a Result of 0.5, an Amplitude of 0.7, any number for a Vector) or an outcome of
  another kind (``Condition("p1", Change(1))``) is refused;
- a need's condition expects a level, a number in [0, 1] (an ``int`` becomes a ``float``);
- ``Matches(x)`` needs ``x`` to be a source of the same kind, in an anticipation;
  ``ASSIGNED`` is a child step's goal only;
- an unknown source (neither a primitive of the library nor one of its needs) is refused.

Typing a bare number replaces the condition in the step object itself (steps are definitions
shared by every library that uses them; a typed condition is the same condition for each), and
only when there is a bare number to type: a library written typed is left exactly as it is.
Conditions a step composes at run time (:meth:`~embodied_pet.core.steps.Step.compose`) are the
step's own code and are not checked.

A process's ``activity`` is what serves its need (``eating``): its efficiency is the share of
its active ticks with that activity. A body reports only its own activities; a process whose
activity the body does not know declares which of the body's reports serve it
(``served_by``, a :class:`~embodied_pet.core.process.ServedBy`): while a ``rest`` process is
active, the pet at a dock (the body reports ``eating``) is ``resting``, in the episode table
and everything read from it (the metrics, Fig. 5, the overlay). A ``served_by`` condition is
checked and typed like a derived need's ``while_``.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

from embodied_pet.core.arbiter import TriggerPolicy
from embodied_pet.core.conditions import Condition
from embodied_pet.core.library_checks import LEVEL, Checker, LibraryError
from embodied_pet.core.needs import DerivedNeed
from embodied_pet.core.primitives import PrimitiveSpec
from embodied_pet.core.process import Process, ServedBy
from embodied_pet.core.steps import Step


@dataclass(frozen=True)
class ProcessSpec:
    """A process of a library: the need it answers and its process path.

    Attributes:
        name: the process's name (``hunger``).
        need: the need it answers.
        path: the steps of the process path, in order (shared step objects).
        activity: the consummatory activity that serves the need (``eating``), used for the
            process's efficiency; empty when the library names none. Without ``served_by`` it
            is one the body reports itself.
        served_by: when a tick of the active process is ``activity`` though the body reports
            one of its own activities (``ServedBy(("eating",))``: resting at a dock); a name or
            a tuple of names is short for ``ServedBy(names)``. None: only when the body reports
            ``activity``.

    Raises:
        ValueError: ``served_by`` without an ``activity``.
        TypeError: ``served_by`` is neither a ServedBy nor names.
    """

    name: str
    need: str
    path: tuple[Step, ...]
    activity: str = ""
    served_by: ServedBy | None = None

    def __post_init__(self) -> None:
        served = self.served_by
        if served is None:
            return
        if isinstance(served, (str, tuple, list)):
            served = ServedBy(tuple(served) if not isinstance(served, str) else (served,))
            object.__setattr__(self, "served_by", served)
        if not isinstance(served, ServedBy):
            raise TypeError(f"process {self.name}: served_by must be a ServedBy or the body's "
                             f"activities that serve it, got {served!r}")
        if not self.activity:
            raise ValueError(f"process {self.name}: served_by says when a tick is the "
                             "process's activity, so give it one (activity='resting')")

    def make(self) -> Process:
        """A fresh process over the shared steps."""
        return Process(self.name, self.need, self.path, self.activity, self.served_by)


@dataclass(frozen=True)
class StepLibrary:
    """Primitives, processes and arbiter policies that together make an agent.

    Args:
        name: how errors and reports name the library.
        primitives: symbol -> spec of every primitive the library's steps call.
        processes: the processes, each bound to one need.
        policies: one trigger policy per process, highest priority first.
        description: one line on what the library does.
        derived_needs: needs the library derives from primitive outcomes (any body can run
            them); every other need must be provided by the body.

    Raises:
        LibraryError: a policy or a step names a process, primitive or need the library does not
            declare, two processes share a name, or a condition can never match (a value its
            source's outcome kind cannot take; see the module docstring). The message is one
            line naming the library, the step, the condition as written and the fix.
    """

    name: str
    primitives: Mapping[str, PrimitiveSpec]
    processes: tuple[ProcessSpec, ...]
    policies: tuple[TriggerPolicy, ...]
    description: str = ""
    derived_needs: tuple[DerivedNeed, ...] = ()
    _needs: tuple[str, ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        where = f"step library {self.name!r}"
        names = [p.name for p in self.processes]
        if not names:
            raise LibraryError(f"{where} declares no process")
        if len(set(names)) != len(names):
            raise LibraryError(f"{where}: process names must be unique, got {names}")
        for symbol, spec in self.primitives.items():
            if spec.symbol != symbol:
                raise LibraryError(f"{where}: primitive key {symbol!r} holds the spec of "
                                   f"{spec.symbol!r}")
        by_name = {p.name: p for p in self.processes}
        for policy in self.policies:
            process = by_name.get(policy.process)
            if process is None:
                raise LibraryError(f"{where}: policy for process {policy.process!r}, which the "
                                   f"library does not declare (processes: {names})")
            if process.need != policy.need:
                raise LibraryError(f"{where}: policy {policy.process!r} watches need "
                                   f"{policy.need!r} but the process answers {process.need!r}")
        missing = [n for n in names if n not in {p.process for p in self.policies}]
        if missing:
            raise LibraryError(f"{where}: processes {missing} have no trigger policy")
        needs = dict.fromkeys(p.need for p in self.processes)
        for policy in self.policies:
            needs.update(dict.fromkeys(policy.requires_below))
        derived = [d.name for d in self.derived_needs]
        if len(set(derived)) != len(derived):
            raise LibraryError(f"{where}: derived need names must be unique, got {derived}")
        needs.update(dict.fromkeys(derived))
        object.__setattr__(self, "_needs", tuple(needs))
        kinds: dict[str, str] = {n: LEVEL for n in needs}
        kinds.update((symbol, spec.outcome) for symbol, spec in self.primitives.items())
        checker = Checker(where, self.primitives, kinds, list(needs))
        derived_needs = tuple(
            d if (c := checker.check(d.while_, f"derived need {d.name}", "while_")) is d.while_
            else dataclasses.replace(d, while_=c)
            for d in self.derived_needs)
        processes = tuple(self._checked_served_by(p, checker) for p in self.processes)
        tops = {id(step) for process in self.processes for step in process.path}
        retyped: list[tuple[Step, Condition, tuple[Condition, ...]]] = []
        for step in self.steps():
            who = f"step {step.name}"
            goal = checker.check(step.goal, who, "goal", top=id(step) in tops)
            anticipations = tuple(
                checker.check(a, who, f"anticipation {i}")
                for i, a in enumerate(step.anticipations, 1))
            if goal is not step.goal or any(
                    a is not b for a, b in zip(anticipations, step.anticipations, strict=True)):
                retyped.append((step, goal, anticipations))
        # Every condition is valid: only now type the bare numbers (a refused library changes
        # no step, a typed one nothing at all).
        if any(a is not b for a, b in zip(derived_needs, self.derived_needs, strict=True)):
            object.__setattr__(self, "derived_needs", derived_needs)
        if any(a is not b for a, b in zip(processes, self.processes, strict=True)):
            object.__setattr__(self, "processes", processes)
        for step, goal, anticipations in retyped:
            step.goal = goal
            step.anticipations = anticipations

    @staticmethod
    def _checked_served_by(process: ProcessSpec, checker: Checker) -> ProcessSpec:
        """``process`` with its ``served_by`` condition checked, typed where it was a bare
        number (a new spec) or as it is (the same object)."""
        served = process.served_by
        if served is None or served.while_ is None:
            return process
        cond = checker.check(served.while_, f"process {process.name}", "served_by.while_")
        if cond is served.while_:
            return process
        return dataclasses.replace(process, served_by=dataclasses.replace(served, while_=cond))

    @property
    def needs(self) -> tuple[str, ...]:
        """Every need the processes answer, the policies read or the library derives, in
        declaration order."""
        return self._needs

    @property
    def body_needs(self) -> tuple[str, ...]:
        """The needs a body must provide (all but the derived ones)."""
        derived = {d.name for d in self.derived_needs}
        return tuple(n for n in self._needs if n not in derived)

    def make_processes(self) -> list[Process]:
        """Fresh processes over the library's shared step objects."""
        return [p.make() for p in self.processes]

    def steps(self) -> list[Step]:
        """Every step the processes use, depth first, each once."""
        seen: dict[int, Step] = {}
        for process in self.processes:
            for top in process.path:
                for step in top.walk():
                    seen.setdefault(id(step), step)
        return list(seen.values())

    def check(self, primitives: Mapping[str, object], needs: Sequence[str], body: str) -> None:
        """Raise LibraryError when the ``body`` lacks a primitive or a need the library uses.

        Args:
            primitives: the body's bound primitives by symbol (each with a ``spec``).
            needs: the need signals the body provides.
            body: the body's name, for the message.
        """
        for symbol, spec in self.primitives.items():
            bound = primitives.get(symbol)
            if bound is None:
                raise LibraryError(
                    f"step library {self.name!r} needs primitive {symbol} ({spec.experience}), "
                    f"which the {body} body does not provide; it provides {sorted(primitives)}")
            theirs = getattr(bound, "spec", None)
            if theirs is not None and (theirs.outcome, theirs.motor) != (spec.outcome, spec.motor):
                raise LibraryError(
                    f"step library {self.name!r} needs primitive {symbol} as a "
                    f"{'motor' if spec.motor else 'sensor'} with a {spec.outcome} outcome; the "
                    f"{body} body's {symbol} is a {'motor' if theirs.motor else 'sensor'} with "
                    f"a {theirs.outcome} outcome ({theirs.experience})")
        for need in self.body_needs:
            if need not in needs:
                raise LibraryError(
                    f"step library {self.name!r} needs the need {need!r}, which the {body} body "
                    f"does not provide; it provides {list(needs)}")
