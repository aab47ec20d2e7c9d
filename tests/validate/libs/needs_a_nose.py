"""A step library that needs a primitive no body provides."""

from embodied_pet.core.arbiter import TriggerPolicy
from embodied_pet.core.conditions import ANYTHING, Condition
from embodied_pet.core.library import ProcessSpec, StepLibrary
from embodied_pet.core.primitives import PrimitiveSpec
from embodied_pet.core.steps import Step

SNIFF = Step("SNIFF", goal=Condition("play", 0.0), anticipations=(Condition("p10", ANYTHING),))

LIBRARY = StepLibrary(
    name="wet-nose", primitives={"p10": PrimitiveSpec("p10", "Amplitude", "Wet nose")},
    processes=(ProcessSpec("play", "play", (SNIFF,)),),
    policies=(TriggerPolicy("play", "play", on_above=0.5),))
