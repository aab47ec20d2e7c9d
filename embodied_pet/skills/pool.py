"""The paper's steps S1, S2 and S3 as a pool: goals and anticipations, no process paths and no
children (``embodied-pet learn --pool embodied_pet.skills.pool:POOL`` discovers them)."""

from __future__ import annotations

from embodied_pet.core.arbiter import paper_policies
from embodied_pet.core.pool import NeedGoal, StepPool
from embodied_pet.core.steps import Step
from embodied_pet.skills import pet


def unlinked(step: Step) -> Step:
    """A copy of ``step`` without its children."""
    return step.with_children(())


POOL = StepPool(
    name="paper-pool",
    primitives=pet.PRIMITIVES,
    steps=(unlinked(pet.S1), unlinked(pet.S2), pet.S3),
    needs=(NeedGoal("hunger", activity="eating"), NeedGoal("play", activity="playing")),
    policies=paper_policies(),
    description="the paper's S1, S2 and S3 without S0, S4 or any child: the paths are learnt",
)
"""The pool {S1, S2, S3} and the paper's two needs."""
