"""An example step library: the paper's pet plus a third need, curiosity, and an *explore* process.

Written as a user would write a plug-in library: it imports the framework and the paper's step
objects, adds one step built from the existing Table I primitives, and reuses the shared movement
step S3 unchanged. Run it on either body::

    embodied-pet explain --library examples/explorer.py
    embodied-pet run --library examples/explorer.py --body grid
    embodied-pet validate --library examples/explorer.py --bodies grid,mujoco --seeds 0-3

Curiosity is a need the library derives itself (no body knows of it): it rises by 0.04 a tick
and falls by 0.1 on each tick the food smell falls (``p2 is -1``), i.e. while the pet ventures
away from the food it knows. It ranks between hunger and play and needs no other need to be low, so
the pet never rests for good: exploring moves it, and moving makes it hungry. The explore step S5 follows the toy's smell (``p9``, through S3) and
anticipates that the food smell falls as it goes; where it does not (the toy lies towards the
food), the anticipation breaks: a conflict, and the step retries from where the pet now is.
"""

from embodied_pet.core.arbiter import TriggerPolicy, paper_policies
from embodied_pet.core.conditions import ANYTHING, Condition, Matches
from embodied_pet.core.library import ProcessSpec, StepLibrary
from embodied_pet.core.needs import DerivedNeed
from embodied_pet.core.outcomes import Change
from embodied_pet.core.steps import Step
from embodied_pet.skills import pet

S5 = Step(
    "S5",
    goal=Condition("curiosity", 0.0),
    anticipations=(
        Condition("p9", ANYTHING),
        Condition("p8", Matches("p9")),
        Condition("p2", Change(-1)),
    ),
    children=(pet.S3,),  # the shared movement step object, unchanged
    max_conflicts=10,
    description="explore: follow the toy's smell away from the food, expect the food smell to fall",
)

CURIOSITY = DerivedNeed("curiosity", per_tick=0.04, while_=Condition("p2", Change(-1)),
                        per_tick_while=-0.1, activity="exploring")

hunger, play = paper_policies()

LIBRARY = StepLibrary(
    name="explorer",
    primitives=pet.PRIMITIVES,
    processes=(*pet.LIBRARY.processes,
               ProcessSpec("explore", "curiosity", (S5,), activity="exploring")),
    policies=(hunger,
              TriggerPolicy("explore", "curiosity", on_above=0.8, off_at=0.0),
              play),
    derived_needs=(CURIOSITY,),
    description="the paper's pet, curious: it also explores when curiosity rises above 0.8",
)
