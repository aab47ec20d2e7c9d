"""Steps: a goal, anticipations, and child steps; the building blocks of a process path.

A step is a *definition*: it holds no run-time state, so one step object can serve every body and
every process that uses it (the paper's reusability). What a run assigns or adapts (an emerging
goal, a recomposed movement) lives in the executor's per-process memory, never in the step.
"""

from __future__ import annotations

from collections.abc import Iterator, MutableMapping, Sequence
from typing import Any

from embodied_pet.core.conditions import Condition


class Step:
    """A step of the paper's section II.C.

    An anticipation whose source is the goal source of a child step is evaluated by running that
    child step (``S0``'s anticipation ``p1 is 0.5`` runs ``S1``, whose goal is ``p1 is 0.5``);
    every other anticipation calls its primitive or reads its need.

    How a step runs (:mod:`embodied_pet.core.executor` has the details): it *iterates*. Each
    iteration checks the goal (a measured state such as ``p1 is 0.5`` before the iteration; an
    event, a need level or an assigned goal after it, when no anticipation broke) and walks the
    anticipations in order, every one of them, *in every iteration*. An anticipation is what
    must hold at that moment of the iteration: the first one that does not hold is a conflict at
    that iteration, which stops it; the step adapts or retries, and fails upward after more than
    ``max_conflicts`` consecutive conflicts. So something that *will eventually* hold (the food
    smell is at its strongest once the pet is there) is not an anticipation: it is the goal of a
    child step, which the parent's anticipation on the same source runs until it holds::

        # wrong: p1 is 0.5 only at the food, so each move on the way breaks it (a conflict each)
        EAT = Step("EAT", goal=Condition("hunger", 0.0),
                   anticipations=(Condition("p7", ANYTHING), Condition("p8", Matches("p7")),
                                  Condition("p1", Amplitude(0.5))),
                   children=(S3,))

        # right: the child REACH moves until p1 is 0.5; each move anticipates the smell grows
        REACH = Step("REACH", goal=Condition("p1", Amplitude(0.5)),
                     anticipations=(Condition("p7", ANYTHING), Condition("p8", Matches("p7")),
                                    Condition("p2", Change(1))),
                     children=(S3,))
        EAT = Step("EAT", goal=Condition("hunger", 0.0),
                   anticipations=(Condition("p1", Amplitude(0.5)),),  # runs REACH
                   children=(REACH,))

    (The paper's S0..S2 are the right shape.) A step library checks every goal and anticipation
    against its primitives' outcome kinds and its needs when it is built
    (:class:`~embodied_pet.core.library.StepLibrary`); the conditions :meth:`compose` returns at
    run time are the step's own.

    Args:
        name: short name used in traces and step paths (``S2``).
        goal: the completion condition; ``ASSIGNED`` as expected value makes it an emerging goal
            that the parent assigns (``p8 matches p7``).
        anticipations: conditions walked in order in every iteration; each must hold when it is
            reached (else: a conflict at that iteration).
        children: child steps, each realising the anticipation with its goal's source.
        max_conflicts: consecutive conflicting iterations tolerated before the step fails upward.
        description: what the step is for, shown by :func:`render_tree`.
    """

    def __init__(
        self,
        name: str,
        goal: Condition,
        anticipations: Sequence[Condition] = (),
        children: Sequence[Step] = (),
        max_conflicts: int = 3,
        description: str = "",
    ) -> None:
        if max_conflicts < 0:
            raise ValueError(f"step {name}: max_conflicts must be >= 0, got {max_conflicts}")
        self.name = name
        self.goal = goal
        self.anticipations = tuple(anticipations)
        self.children = tuple(children)
        self.max_conflicts = max_conflicts
        self.description = description
        self.child_for: dict[str, Step] = {}
        for child in self.children:
            if child.goal.source in self.child_for:
                raise ValueError(
                    f"step {name}: two children have goal source {child.goal.source!r}"
                )
            self.child_for[child.goal.source] = child
        sources = {a.source for a in self.anticipations}
        for child in self.children:
            if child.goal.source not in sources:
                raise ValueError(
                    f"step {name}: child {child.name} realises {child.goal.source!r}, "
                    f"which no anticipation names (anticipations: {sorted(sources)})"
                )

    def begin(self, goal: Condition, memory: MutableMapping[str, Any]) -> Condition:
        """The goal for a run that was asked to reach ``goal`` (unchanged by default).

        Subclasses override this to reassign the goal from what earlier runs learnt (a detour).
        """
        return goal

    def compose(self, goal: Condition, memory: MutableMapping[str, Any]) -> tuple[Condition, ...]:
        """The anticipations for one iteration towards ``goal`` (a fixed composition by default).

        Subclasses override this to compose the step from the goal (the movement step).
        """
        return self.anticipations

    def adapt(
        self, goal: Condition, failed: Condition, memory: MutableMapping[str, Any]
    ) -> str | None:
        """Adapt the composition after ``failed`` broke an anticipation; return what changed.

        The default changes nothing and the step simply iterates again (a retry).
        """
        return None

    def with_children(self, children: Sequence[Step]) -> Step:
        """A copy with other children: the same name, goal, anticipations, conflict limit and
        description (how discovery links a pool's steps and adaptation adds one).

        Raises:
            TypeError: the step is a subclass (its own state is not the constructor's).
        """
        if type(self) is not Step:
            raise TypeError(f"step {self.name} is a {type(self).__name__}; only a plain Step "
                            "can be copied with other children")
        return Step(self.name, self.goal, self.anticipations, children=children,
                    max_conflicts=self.max_conflicts, description=self.description)

    def walk(self) -> Iterator[Step]:
        """This step and all its descendants, depth first."""
        yield self
        for child in self.children:
            yield from child.walk()

    def __repr__(self) -> str:
        return f"Step({self.name}: goal {self.goal.describe()})"
