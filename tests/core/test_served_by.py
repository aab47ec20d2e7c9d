"""A process declares which of the body's reports serve it (``served_by``): while it is active,
such a tick is the process's own activity, whatever the body calls it (issue 17, item 3)."""

import pytest

from embodied_pet.core.agent import Agent
from embodied_pet.core.arbiter import Arbiter, TriggerPolicy
from embodied_pet.core.conditions import Condition
from embodied_pet.core.library import LibraryError, ProcessSpec, StepLibrary
from embodied_pet.core.needs import DerivedNeed
from embodied_pet.core.outcomes import Amplitude, Change
from embodied_pet.core.process import Process, ServedBy
from embodied_pet.core.steps import Step
from embodied_pet.core.trace import Trace
from embodied_pet.skills import pet

WAIT = Step("W", goal=Condition("duty", 0.0), anticipations=(Condition("s_amp", Amplitude(0.0)),))


def agent_with(body, served_by=None, derived=(), on=True):
    trace = Trace()
    body.values["duty"] = 1.0 if on else 0.0
    policy = TriggerPolicy("chore", "duty", on_above=0.5)
    process = Process("chore", "duty", (WAIT,), activity="resting", served_by=served_by)
    return Agent(body, [process], Arbiter([policy], trace), trace, derived=derived)


def test_a_tick_the_body_calls_eating_is_the_active_processs_activity(body):
    agent = agent_with(body, ServedBy(("eating",)))
    agent.tick()
    assert agent.arbiter.active_process == "chore"
    assert agent.activity("eating") == "resting"
    assert agent.activity("moving") == "moving"  # a report that does not serve it stands
    assert agent.activity("playing") == "playing"


def test_while_the_process_is_inactive_the_bodys_report_stands(body):
    agent = agent_with(body, ServedBy(("eating",)), on=False)
    agent.tick()
    assert agent.arbiter.active_process is None
    assert agent.activity("eating") == "eating"


def test_a_served_by_condition_is_read_after_the_tick(body):
    agent = agent_with(body, ServedBy(("eating",), while_=Condition("s_chg", Change(0))))
    body.values["s_chg"] = Change(0)
    agent.tick()
    assert agent.activity("eating") == "resting"
    body.values["s_chg"] = Change(1)
    assert agent.activity("eating") == "eating"
    assert agent.served("eating") == ""
    # where the condition reads its source can be given (an environment's body and needs)
    assert agent.served("eating", {}, lambda source: Change(0)) == "resting"


def test_a_served_by_without_activities_reads_only_its_condition(body):
    agent = agent_with(body, ServedBy(while_=Condition("s_chg", Change(0))))
    body.values["s_chg"] = Change(0)
    agent.tick()
    assert agent.activity("idle") == agent.activity("eating") == "resting"


def test_the_served_process_comes_before_a_derived_needs_activity_which_comes_before_the_body(
        body):
    curious = DerivedNeed("c", 0.1, Condition("s_chg", Change(0)), -0.1, activity="exploring")
    agent = agent_with(body, ServedBy(("idle",)), derived=(curious,))
    body.values["s_chg"] = Change(0)
    agent.tick()
    assert agent.activity("idle") == "resting"     # the process's declaration
    assert agent.activity("moving") == "exploring"  # the derived need's, as before
    assert agent.activity("eating") == "eating"    # the body's consummatory report


def test_without_served_by_the_activity_is_what_it_always_was(body):
    agent = agent_with(body)
    agent.tick()
    assert agent.activity("eating") == "eating" and agent.activity("idle") == "idle"


def test_served_by_takes_a_name_or_names():
    one = ProcessSpec("rest", "rest", (pet.S0,), activity="resting", served_by="eating")
    assert one.served_by == ServedBy(("eating",))
    two = ProcessSpec("rest", "rest", (pet.S0,), activity="resting",
                      served_by=("eating", "idle"))
    assert two.served_by == ServedBy(("eating", "idle"))
    assert ServedBy("eating").activities == ("eating",)
    assert two.make().served_by == two.served_by and two.make().activity == "resting"


@pytest.mark.parametrize("kwargs,message", [
    ({}, "served_by needs the body's activities"),
    ({"activities": ("",)}, "activities must be non-empty names"),
])
def test_a_served_by_that_says_nothing_is_refused(kwargs, message):
    with pytest.raises(ValueError, match=message):
        ServedBy(**kwargs)


def test_served_by_needs_an_activity_to_report():
    with pytest.raises(ValueError, match="process rest: served_by .* give it one"):
        ProcessSpec("rest", "rest", (pet.S0,), served_by="eating")
    with pytest.raises(TypeError, match="served_by must be a ServedBy"):
        ProcessSpec("rest", "rest", (pet.S0,), activity="resting", served_by=3)  # type: ignore[arg-type]


def _library(served_by):
    hunger, play = pet.LIBRARY.policies
    rest = DerivedNeed("rest", 0.02, Condition("p2", Change(0)), -0.05)
    return StepLibrary(
        name="rest", primitives=pet.PRIMITIVES,
        processes=(*pet.LIBRARY.processes,
                   ProcessSpec("rest", "rest", (pet.S0,), activity="resting",
                               served_by=served_by)),
        policies=(hunger, TriggerPolicy("rest", "rest", on_above=0.6), play),
        derived_needs=(rest,))


def test_a_libraries_served_by_condition_is_checked_and_typed_like_a_derived_needs():
    lib = _library(ServedBy(("eating",), while_=Condition("p2", 0)))
    assert lib.processes[2].served_by == ServedBy(("eating",), Condition("p2", Change(0)))
    with pytest.raises(LibraryError, match=r"process rest's served_by.while_ .* can never match"):
        _library(ServedBy(("eating",), while_=Condition("p2", 2)))
    with pytest.raises(LibraryError, match=r"process rest reads 'p99'"):
        _library(ServedBy(("eating",), while_=Condition("p99", 0)))


def test_a_typed_library_is_left_as_it_is():
    served = ServedBy(("eating",), while_=Condition("p2", Change(0)))
    lib = _library(served)
    assert lib.processes[2].served_by is served


def test_the_paper_library_declares_no_served_by():
    assert all(p.served_by is None for p in pet.LIBRARY.processes)


def test_a_served_by_describes_itself_for_explain():
    assert ServedBy(("eating", "idle")).describe() == "eating or idle"
    assert ServedBy(("eating",), Condition("p2", Change(0))).describe() == "eating while p2 is 0"
