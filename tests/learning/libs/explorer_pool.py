"""A pool nobody tuned discovery on: the explorer example's steps (the paper's S1, S2, S3 and
the explore step S5, all unlinked) with three needs, one of them derived (curiosity), whose
process is named ``explore``. S5's goal is on a need, so it is curiosity's own candidate; its
``p2 is -1`` must not link S2 (whose goal is that the smell grows)."""

import sys
from pathlib import Path

from embodied_pet.core.pool import NeedGoal, StepPool
from embodied_pet.skills import pet
from embodied_pet.skills.pool import unlinked

sys.path.insert(0, str(Path(__file__).parents[3] / "examples"))
import explorer

POOL = StepPool(
    name="explorer-pool",
    primitives=pet.PRIMITIVES,
    steps=(unlinked(pet.S1), unlinked(pet.S2), pet.S3, unlinked(explorer.S5)),
    needs=(NeedGoal("hunger", "eating"), NeedGoal("curiosity", "exploring", process="explore"),
           NeedGoal("play", "playing")),
    policies=explorer.LIBRARY.policies,
    derived_needs=explorer.LIBRARY.derived_needs,
    description="the explorer's steps without paths or children",
)
