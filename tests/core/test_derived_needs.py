"""A step library's own needs (section II.A: a need is a signal derived from the agent's
self-experience): updated by the agent after every tick from a primitive's outcome."""

import pytest

from embodied_pet.core.agent import Agent
from embodied_pet.core.arbiter import Arbiter, TriggerPolicy
from embodied_pet.core.conditions import Condition
from embodied_pet.core.needs import DerivedNeed
from embodied_pet.core.outcomes import Amplitude, Change
from embodied_pet.core.process import Process
from embodied_pet.core.steps import Step
from embodied_pet.core.trace import Trace

WAIT = Step("W", goal=Condition("duty", 0.0), anticipations=(Condition("s_amp", Amplitude(0.0)),))


def agent_with(body, *derived):
    trace = Trace()
    policy = TriggerPolicy("chore", "duty", on_above=0.99)
    body.values["duty"] = 0.0
    return Agent(body, [Process("chore", "duty", (WAIT,))], Arbiter([policy], trace), trace,
                 derived=derived)


@pytest.mark.parametrize("field,value", [("per_tick", 1.5), ("per_tick_while", float("nan")),
                                         ("per_tick", "0.1")])
def test_a_rate_outside_minus_1_to_1_is_rejected_naming_it(field, value):
    kwargs = {"per_tick": 0.1, "per_tick_while": -0.1, field: value}
    with pytest.raises(ValueError, match=rf"need boredom: {field} must be in \[-1, 1\]"):
        DerivedNeed("boredom", while_=Condition("s_chg", Change(1)), **kwargs)


def test_an_initial_level_outside_0_to_1_is_rejected():
    with pytest.raises(ValueError, match=r"need boredom: initial must be in \[0, 1\], got 1.5"):
        DerivedNeed("boredom", 0.1, Condition("s_chg", Change(1)), -0.1, initial=1.5)


def test_a_derived_need_rises_per_tick_and_falls_while_its_primitive_says_so(body):
    boredom = DerivedNeed("boredom", 0.1, Condition("s_chg", Change(1)), -0.25, initial=0.5,
                          activity="exploring")
    agent = agent_with(body, boredom)
    levels = []
    for change in (0, 0, 1, 1, 0):
        body.values["s_chg"] = Change(change)
        agent.tick()
        levels.append(round(agent.need("boredom"), 6))
    assert levels == [0.6, 0.7, 0.45, 0.2, 0.3]


def test_a_derived_need_may_follow_another_need(body):
    """The condition may read a need as well as a primitive."""
    tired = DerivedNeed("tired", 0.1, Condition("duty", 0.0), 0.2)
    agent = agent_with(body, tired)
    agent.tick()
    assert agent.need("tired") == pytest.approx(0.2)  # duty is 0: the need changes by 0.2


def test_the_activity_is_the_first_served_derived_needs_while_the_body_reports_none(body):
    body.activity = "moving"
    first = DerivedNeed("a", 0.1, Condition("s_chg", Change(1)), -0.1, activity="exploring")
    second = DerivedNeed("b", 0.1, Condition("s_chg", Change(1)), -0.1, activity="sniffing")
    agent = agent_with(body, first, second)
    body.values["s_chg"] = Change(1)
    agent.tick()
    assert agent.activity(body.activity) == "exploring"
    body.activity = "eating"  # the body's own consummatory activity wins
    assert agent.activity(body.activity) == "eating"
    body.activity = "moving"
    body.values["s_chg"] = Change(0)
    agent.tick()
    assert agent.activity(body.activity) == "moving"
