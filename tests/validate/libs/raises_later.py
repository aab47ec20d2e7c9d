"""A step library whose step raises an error once it has iterated 20 times (a broken plug-in)."""

from embodied_pet.core.arbiter import TriggerPolicy
from embodied_pet.core.conditions import ANYTHING, Condition
from embodied_pet.core.library import ProcessSpec, StepLibrary
from embodied_pet.core.steps import Step
from embodied_pet.skills import pet


class Brittle(Step):
    def compose(self, goal, memory):
        memory["n"] = memory.get("n", 0) + 1
        if memory["n"] > 20:
            raise RuntimeError("brittle step broke on its 21st iteration")
        return self.anticipations


LOOK = Brittle("LOOK", goal=Condition("play", 0.0), anticipations=(Condition("p9", ANYTHING),))

LIBRARY = StepLibrary(
    name="brittle", primitives=pet.PRIMITIVES,
    processes=(ProcessSpec("play", "play", (LOOK,), activity="playing"),),
    policies=(TriggerPolicy("play", "play", on_above=0.1),))
