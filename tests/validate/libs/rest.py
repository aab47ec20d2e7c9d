"""A step library whose third need, rest, no body knows: the paper's pet that also rests at a dock.

Rest is a need the library derives itself: it rises by 0.02 a tick and falls by 0.03 on each tick
the food smell stays the same (``p2 is 0``: the pet keeps still, or goes round the food). The
*rest* process (between hunger and play) goes to the strongest food smell through the shared
S1 (and so S2 and S3) and stays there until rested. The body has no word for resting: at a dock
it reports ``eating`` (the grid pet: next to food; the MuJoCo pet: the nose saturated by a
dock's odor). The process declares that this report serves it, ``served_by="eating"``, so while
rest is active the pet at a dock is ``resting`` in the episode table, the metrics (rest's
efficiency), Fig. 5 and the overlay; with hunger active the same report is ``eating``.
"""

from embodied_pet.core.arbiter import TriggerPolicy, paper_policies
from embodied_pet.core.conditions import Condition
from embodied_pet.core.library import ProcessSpec, StepLibrary
from embodied_pet.core.needs import DerivedNeed
from embodied_pet.core.outcomes import Amplitude, Change
from embodied_pet.core.steps import Step
from embodied_pet.skills import pet

R0 = Step(
    "R0",
    goal=Condition("rest", 0.0),
    anticipations=(Condition("p1", Amplitude(0.5)),),
    children=(pet.S1,),  # the shared steps that reach the strongest food smell, unchanged
    max_conflicts=10,
    description="rest until rested: stay where the food smell is strongest (at a dock)",
)

REST = DerivedNeed("rest", per_tick=0.02, while_=Condition("p2", Change(0)), per_tick_while=-0.03)

hunger, play = paper_policies()

LIBRARY = StepLibrary(
    name="rest",
    primitives=pet.PRIMITIVES,
    processes=(*pet.LIBRARY.processes,
               ProcessSpec("rest", "rest", (R0,), activity="resting", served_by="eating")),
    policies=(hunger, TriggerPolicy("rest", "rest", on_above=0.6, off_at=0.0), play),
    derived_needs=(REST,),
    description="the paper's pet, which also rests at a dock when rest rises above 0.6",
)
