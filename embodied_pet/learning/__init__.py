"""Learning from experience (the paper's section on learnt process paths): the memory of what the
agent lived through, read from run folders, and the anticipations mined from it.

    from embodied_pet.learning import Memory, mine
    from embodied_pet.libraries import load_library

    mined = mine(Memory.from_folders(["runs/"]), load_library("embodied_pet.skills.pet:LIBRARY"))
    mined.find("mujoco", "S1", "p2 is 1").verdict   # 'confirmed'

``embodied-pet mine RUNS... --out DIR`` writes the report (:mod:`.report`).
"""

from embodied_pet.learning.memory import Check, Episode, Memory, StepRun
from embodied_pet.learning.mining import CONFIRMED_AT, Evidence, Mined, mine

__all__ = ["CONFIRMED_AT", "Check", "Episode", "Evidence", "Memory", "Mined", "StepRun", "mine"]
