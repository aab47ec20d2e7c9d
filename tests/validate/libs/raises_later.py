"""A step library whose step raises once it has iterated 20 times (a broken plug-in): LIBRARY
raises a RuntimeError, EXITS calls sys.exit(0), INTERRUPTS raises KeyboardInterrupt itself (a
failed episode each, never a success nor a signal)."""

from embodied_pet.core.arbiter import TriggerPolicy
from embodied_pet.core.conditions import ANYTHING, Condition
from embodied_pet.core.library import ProcessSpec, StepLibrary
from embodied_pet.core.steps import Step
from embodied_pet.skills import pet


class Brittle(Step):
    def __init__(self, error: BaseException, **kw):
        super().__init__(**kw)
        self.error = error

    def compose(self, goal, memory):
        memory["n"] = memory.get("n", 0) + 1
        if memory["n"] > 20:
            raise self.error  # the 21st iteration
        return self.anticipations


def brittle(error: BaseException) -> StepLibrary:
    look = Brittle(error, name="LOOK", goal=Condition("play", 0.0),
                   anticipations=(Condition("p9", ANYTHING),))
    return StepLibrary(
        name="brittle", primitives=pet.PRIMITIVES,
        processes=(ProcessSpec("play", "play", (look,), activity="playing"),),
        policies=(TriggerPolicy("play", "play", on_above=0.1),))


LIBRARY = brittle(RuntimeError("brittle step broke on its 21st iteration"))
EXITS = brittle(SystemExit(0))
INTERRUPTS = brittle(KeyboardInterrupt())
