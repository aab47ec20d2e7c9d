"""The pet's step library: Table I's primitives and the process paths S0..S4, defined once.

These objects are shared by every body: the grid pet and the MuJoCo pet run the very same steps;
a body only binds the primitive symbols to its own sensors and actuators. :data:`LIBRARY` is the
default step library (``embodied_pet.skills.pet:LIBRARY``).
"""

from __future__ import annotations

from embodied_pet.core.arbiter import paper_policies
from embodied_pet.core.conditions import ANYTHING, Condition, Matches
from embodied_pet.core.library import ProcessSpec, StepLibrary
from embodied_pet.core.outcomes import Amplitude, Change
from embodied_pet.core.primitives import PrimitiveSpec
from embodied_pet.core.steps import Step
from embodied_pet.skills.movement import MovementStep

#: The paper's Table I.
PRIMITIVES: dict[str, PrimitiveSpec] = {
    spec.symbol: spec
    for spec in (
        PrimitiveSpec("p1", "Amplitude", "Food smell"),
        PrimitiveSpec("p2", "Change", "Change in p1"),
        PrimitiveSpec("p3", "Result", "Move to x", motor=True),
        PrimitiveSpec("p4", "Result", "Move to -x", motor=True),
        PrimitiveSpec("p5", "Result", "Move to y", motor=True),
        PrimitiveSpec("p6", "Result", "Move to -y", motor=True),
        PrimitiveSpec("p7", "Vector", "Food direction"),
        PrimitiveSpec("p8", "Vector", "Agent direction"),
        PrimitiveSpec("p9", "Vector", "Toy direction"),
    )
}

S3 = MovementStep("S3")

S2 = Step(
    "S2",
    goal=Condition("p2", Change(1)),
    anticipations=(
        Condition("p7", ANYTHING),
        Condition("p8", Matches("p7")),
        Condition("p2", Change(1)),
    ),
    children=(S3,),
    max_conflicts=5,
    description="smell the food direction, move that way, expect the smell to grow",
)

S1 = Step(
    "S1",
    goal=Condition("p1", Amplitude(0.5)),
    anticipations=(Condition("p2", Change(1)),),
    children=(S2,),
    max_conflicts=5,
    description="reach the strongest food smell (next to food)",
)

S0 = Step(
    "S0",
    goal=Condition("hunger", 0.0),
    anticipations=(Condition("p1", Amplitude(0.5)),),
    children=(S1,),
    max_conflicts=10,
    description="eat until hunger is 0: stay where the food smell is strongest",
)

S4 = Step(
    "S4",
    goal=Condition("play", 0.0),
    anticipations=(Condition("p9", ANYTHING), Condition("p8", Matches("p9"))),
    children=(S3,),
    max_conflicts=10,
    description="play until the play need is 0: follow the toy's smell",
)

HUNGER_PATH = (S0,)
PLAY_PATH = (S4,)

LIBRARY = StepLibrary(
    name="pet",
    primitives=PRIMITIVES,
    processes=(ProcessSpec("hunger", "hunger", HUNGER_PATH, activity="eating"),
               ProcessSpec("play", "play", PLAY_PATH, activity="playing")),
    policies=paper_policies(),
    description="the paper's pet: eat when hungry (S0..S3), play with the toy (S4, S3)",
)
"""The paper's pet (section III): the default step library."""
