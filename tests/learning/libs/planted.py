"""The paper's pet with a wrong anticipation planted in its play step: S4 expects the food smell
to grow while it follows the toy (``p2 is 1``), which holds only when the toy happens to lie
towards the food. Mining must report it weak; the rest of the library stays confirmed."""

from embodied_pet.core.conditions import ANYTHING, Condition, Matches
from embodied_pet.core.library import ProcessSpec, StepLibrary
from embodied_pet.core.outcomes import Change
from embodied_pet.core.steps import Step
from embodied_pet.skills import pet

S4 = Step(
    "S4",
    goal=Condition("play", 0.0),
    anticipations=(Condition("p9", ANYTHING), Condition("p8", Matches("p9")),
                   Condition("p2", Change(1))),
    children=(pet.S3,),
    max_conflicts=10,
    description="play, expecting (wrongly) that the food smell grows as the pet follows the toy",
)

LIBRARY = StepLibrary(
    name="planted",
    primitives=pet.PRIMITIVES,
    processes=(ProcessSpec("hunger", "hunger", pet.HUNGER_PATH, activity="eating"),
               ProcessSpec("play", "play", (S4,), activity="playing")),
    policies=pet.LIBRARY.policies,
    description="the paper's pet, S4 with a wrong anticipation (p2 is 1)",
)
