"""The agent: each tick the arbiter picks the process from the needs, that process's path acts, then
the body advances one tick (paper, section III: discrete time, one movement step per time step)."""

import pytest

from embodied_pet.core.agent import Agent
from embodied_pet.core.arbiter import Arbiter, TriggerPolicy
from embodied_pet.core.conditions import Condition, Tolerance
from embodied_pet.core.outcomes import Result, Vector
from embodied_pet.core.process import Process
from embodied_pet.core.steps import Step
from embodied_pet.core.trace import Trace

OK = Result(1)
EAT = TriggerPolicy("eat", "hunger", on_above=0.7, off_at=0.0, yields_below=0.2)
PLAY = TriggerPolicy("play", "play", on_above=0.8, requires_below={"hunger": 0.2})


def eat_step(*anticipations):
    return Step("E", goal=Condition("hunger", 0.0),
                anticipations=anticipations or (Condition("m_a", OK),), max_conflicts=100)


def play_step():
    return Step("P", goal=Condition("play", 0.0), anticipations=(Condition("m_b", OK),))


def make_agent(body, *, eat=None, tolerance=None, policies=(EAT, PLAY)):
    body.values.update({"hunger": 0.0, "play": 0.0})
    trace = Trace()
    processes = [Process("eat", "hunger", (eat or eat_step(),)), Process("play", "play", (play_step(),))]
    return Agent(body, processes, Arbiter(policies, trace), trace, tolerance)


def test_every_event_carries_the_tick_it_happened_in(body):
    """The trace is read tick by tick: an event's ``tick`` is the agent tick that produced it."""
    agent = make_agent(body)
    for _ in range(3):
        agent.tick()
    body.values["hunger"] = 0.9
    agent.tick()
    agent.tick()
    on = agent.trace.of_kind("process_on")[0]
    assert on["tick"] == 3 and on["process"] == "eat"
    assert {e["tick"] for e in agent.trace.events} == {3, 4}
    assert agent.tick_count == 5 and body.ticks == 5


def test_each_agent_tick_advances_the_body_exactly_once(body):
    agent = make_agent(body)
    body.values["hunger"] = 0.9
    for n in range(1, 4):
        agent.tick()
        assert body.ticks == n == agent.tick_count
    assert body.movements == [("m_a",)] * 3


def test_the_path_that_acted_in_a_tick_is_reported_after_it(body):
    agent = make_agent(body)
    assert agent.path == "" and agent.tick_count == 0
    agent.tick()
    assert agent.path == ""
    body.values["hunger"] = 0.9
    agent.tick()
    assert agent.path == "eat/E:m_a"


def test_a_switch_closes_the_previous_process_and_starts_the_new_one_afresh(body):
    """Hunger below 0.2 yields to play: the eat path stops and the play path starts from its
    first step, with none of the eat activation's run-time state."""
    agent = make_agent(body)
    body.values["hunger"] = 0.9
    agent.tick()
    agent.executor.memory["E"]["learnt"] = True
    body.values.update({"hunger": 0.1, "play": 0.9})
    agent.tick()
    assert agent.arbiter.active_process == "play"
    assert [run.step.name for run in agent.executor.stack] == ["P"]
    assert agent.executor.memory == {"P": {}}
    assert agent.path == "play/P:m_b"
    assert body.movements == [("m_a",), ("m_b",)]


def test_with_no_process_active_the_agent_does_nothing(body):
    """A satisfied need switches its process off; the body still ticks, nothing moves."""
    agent = make_agent(body)
    body.values["hunger"] = 0.9
    agent.tick()
    body.values["hunger"] = 0.0
    agent.tick()
    agent.tick()
    assert agent.arbiter.active_process is None
    assert agent.path == "" and agent.executor.process == ""
    assert [run.step.name for run in agent.executor.stack] == []
    assert body.movements == [("m_a",), (), ()]


def test_close_stops_the_running_process_cleanly(body):
    agent = make_agent(body)
    body.values["hunger"] = 0.9
    agent.tick()
    assert [run.step.name for run in agent.executor.stack] == ["E"]
    agent.close()
    assert [run.step.name for run in agent.executor.stack] == []
    agent.close()  # closing twice is harmless


def test_the_agent_matches_conditions_with_the_tolerance_it_is_given(body):
    """Tolerances are configuration (the heading tolerance): an agent keeps a custom one."""
    heading = Condition("s_vec", Vector(1.0, 0.0))
    body.values["s_vec"] = Vector(1.0, 0.9)  # 42 degrees off
    matched = {}
    for deg in (30.0, 60.0):
        agent = make_agent(body, eat=eat_step(heading), tolerance=Tolerance(heading_deg=deg))
        body.values["hunger"] = 0.9
        agent.tick()
        matched[deg] = agent.trace.of_kind("anticipation")[0]["matched"]
        assert agent.executor.tolerance.heading_deg == deg
    assert matched == {30.0: False, 60.0: True}


def test_the_default_tolerance_is_thirty_degrees(body):
    agent = make_agent(body)
    assert agent.executor.tolerance == Tolerance()
    assert Tolerance().heading_deg == 30.0


def test_each_process_s_adaptations_are_in_the_trace_under_its_name(body):
    """Section II.B: the process accumulates what it adapted; the trace's adaptation events name
    the process that adapted, in order, and no other."""
    body.motor_results["m_a"] = [Result(0)]
    agent = make_agent(body)
    body.values["hunger"] = 0.9
    for _ in range(3):
        agent.tick()
    adaptations = agent.trace.of_kind("adaptation")
    assert len(adaptations) == 2  # the third movement's Result is read at the next tick
    assert [e["process"] for e in adaptations] == ["eat", "eat"]
    assert [e["tick"] for e in adaptations] == sorted(e["tick"] for e in adaptations)


def test_the_arbiter_sees_every_need_its_policies_name(body):
    """Play triggers only while hunger is below 0.2: the agent reads hunger for it even when no
    policy of its own serves hunger."""
    trace = Trace()
    body.values.update({"hunger": 0.5, "play": 0.9})
    agent = Agent(body, [Process("play", "play", (play_step(),))], Arbiter((PLAY,), trace), trace)
    assert agent.needs() == {"play": 0.9, "hunger": 0.5}
    agent.tick()
    assert agent.arbiter.active_process is None
    body.values["hunger"] = 0.1
    agent.tick()
    assert agent.arbiter.active_process == "play"


def test_a_policy_for_a_process_that_was_not_given_is_rejected(body):
    trace = Trace()
    with pytest.raises(ValueError, match=r"processes \['play'\] that were not given"):
        Agent(body, [Process("eat", "hunger", (eat_step(),))], Arbiter((EAT, PLAY), trace), trace)
