"""A step library declares its primitives, processes and policies; bodies are checked against it."""

import pytest

from embodied_pet.core.arbiter import TriggerPolicy
from embodied_pet.core.conditions import ANYTHING, Condition
from embodied_pet.core.library import LibraryError, ProcessSpec, StepLibrary
from embodied_pet.core.primitives import PrimitiveSpec
from embodied_pet.core.steps import Step
from embodied_pet.skills import pet

SMELL = PrimitiveSpec("s", "Amplitude", "a smell")
LOOK = Step("L", goal=Condition("fun", 0.0), anticipations=(Condition("s", ANYTHING),))


def library(**changes):
    fields = {"name": "toy", "primitives": {"s": SMELL},
              "processes": (ProcessSpec("fun", "fun", (LOOK,)),),
              "policies": (TriggerPolicy("fun", "fun", on_above=0.5, off_at=0.0),)}
    return StepLibrary(**{**fields, **changes})


def test_the_default_library_is_the_papers_pet():
    lib = pet.LIBRARY
    assert [p.name for p in lib.processes] == ["hunger", "play"]
    assert lib.processes[0].path == (pet.S0,) and lib.processes[1].path == (pet.S4,)
    assert lib.needs == ("hunger", "play")
    assert [s.name for s in lib.steps()] == ["S0", "S1", "S2", "S3", "S4"]
    assert sorted(lib.primitives) == [f"p{i}" for i in range(1, 10)]


def test_fresh_processes_share_the_step_objects_but_are_new_processes():
    first, second = pet.LIBRARY.make_processes(), pet.LIBRARY.make_processes()
    assert first[0].path[0] is second[0].path[0] is pet.S0
    assert first[0] is not second[0] and first[1] is not second[1]


def test_a_step_reading_an_undeclared_primitive_is_rejected_naming_it():
    with pytest.raises(LibraryError, match=r"step L reads 's'.*primitive of the library \(\[\]\)"):
        library(primitives={})


def test_a_policy_for_an_undeclared_process_is_rejected():
    extra = TriggerPolicy("nap", "sleepy", on_above=0.5)
    with pytest.raises(LibraryError, match=r"policy for process 'nap'"):
        library(policies=(*library().policies, extra))


def test_a_process_without_a_policy_is_rejected():
    with pytest.raises(LibraryError, match=r"processes \['fun'\] have no trigger policy"):
        library(policies=())


def test_a_policy_watching_another_need_than_its_process_is_rejected():
    with pytest.raises(LibraryError, match=r"watches need 'joy' but the process answers 'fun'"):
        library(policies=(TriggerPolicy("fun", "joy", on_above=0.5),))


class FakePrimitive:
    def __init__(self, spec):
        self.spec = spec


def test_a_body_without_a_primitive_gets_an_error_naming_library_symbol_and_body():
    with pytest.raises(LibraryError, match=r"'toy' needs primitive s \(a smell\), which the grid "
                                           r"body does not provide; it provides \['p1'\]"):
        library().check({"p1": FakePrimitive(SMELL)}, ("fun",), "grid")


def test_a_body_whose_primitive_has_another_outcome_is_rejected():
    vector = PrimitiveSpec("s", "Vector", "a direction")
    with pytest.raises(LibraryError, match=r"needs primitive s as a sensor with a Amplitude "
                                           r"outcome; the mujoco body's s is a sensor with a Vector"):
        library().check({"s": FakePrimitive(vector)}, ("fun",), "mujoco")


def test_a_body_without_a_need_gets_an_error_naming_it():
    with pytest.raises(LibraryError, match=r"needs the need 'fun', which the grid body does not "
                                           r"provide; it provides \['hunger', 'play'\]"):
        library().check({"s": FakePrimitive(SMELL)}, ("hunger", "play"), "grid")


def test_a_body_whose_motor_primitive_is_a_sensor_is_rejected():
    move = PrimitiveSpec("m", "Result", "move", motor=True)
    lib = library(primitives={"s": SMELL, "m": move})
    sensor = PrimitiveSpec("m", "Result", "a bump")
    with pytest.raises(LibraryError, match=r"needs primitive m as a motor with a Result outcome; "
                                           r"the grid body's m is a sensor with a Result outcome"):
        lib.check({"s": FakePrimitive(SMELL), "m": FakePrimitive(sensor)}, ("fun",), "grid")
