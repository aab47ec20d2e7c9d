"""The paper's pet with S1 cut off from S2: S1 still expects the food smell to grow (``p2 is 1``)
but has no child to make it grow, so at rest the smell does not change and the check breaks on
every tick (a recurring conflict: ``p2`` observed 0). ``embodied-pet adapt`` adds S2 back."""

from embodied_pet.core.library import ProcessSpec, StepLibrary
from embodied_pet.skills import pet
from embodied_pet.skills.pool import unlinked

S1 = unlinked(pet.S1)
S0 = pet.S0.with_children((S1,))

LIBRARY = StepLibrary(
    name="unlinked-s1",
    primitives=pet.PRIMITIVES,
    processes=(ProcessSpec("hunger", "hunger", (S0,), activity="eating"),
               ProcessSpec("play", "play", pet.PLAY_PATH, activity="playing")),
    policies=pet.LIBRARY.policies,
    description="the paper's pet, S1 without its child S2",
)
