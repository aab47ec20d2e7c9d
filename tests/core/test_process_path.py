"""The process path (paper, section II.B and Fig. 1): it advances only after the current step's goal
is reached, re-plans when a step fails upward, and never loops without time passing."""

import pytest

from embodied_pet.core.conditions import Condition
from embodied_pet.core.executor import Executor
from embodied_pet.core.outcomes import Amplitude, Change, Result
from embodied_pet.core.process import Process
from embodied_pet.core.steps import Step
from embodied_pet.core.trace import Trace

OK = Result(1)
FULL = Amplitude(0.5)


def approach(max_conflicts=0):
    """First step: move with m_a until the measured level s_amp is 0.5."""
    return Step("A", goal=Condition("s_amp", FULL), anticipations=(Condition("m_a", OK),),
                max_conflicts=max_conflicts)


def act():
    """Second step: move with m_b until that movement raises s_chg (an event goal)."""
    return Step("B", goal=Condition("s_chg", Change(1)), anticipations=(Condition("m_b", OK),))


def fill_after(n):
    """on_tick: s_amp reaches 0.5 after n executed m_a movements; m_b raises s_chg."""
    count = {"m_a": 0}

    def on_tick(body, moved):
        if "m_a" in moved and body.last_result["m_a"] == OK:
            count["m_a"] += 1
            if count["m_a"] >= n:
                body.values["s_amp"] = FULL
        body.values["s_chg"] = Change(1) if "m_b" in moved else Change(0)

    return on_tick


def run_process(process, body, trace, ticks):
    executor = Executor(body, trace)
    run = process.run(executor)
    for _ in range(ticks):
        next(run)
        body.tick()
    run.close()
    return executor


def entered(trace, step):
    return [e for e in trace.of_kind("step_entered") if e["step"] == step]


def test_the_path_advances_to_the_next_step_once_the_current_goal_is_reached(body):
    """Fig. 1: the process path advances only after the current step's goal is achieved."""
    body.on_tick = fill_after(3)
    trace = Trace()
    run_process(Process("proc", "need", (approach(), act())), body, trace, ticks=4)
    assert body.movements[:4] == [("m_a",), ("m_a",), ("m_a",), ("m_b",)]
    done_a = next(e for e in trace.of_kind("step_done") if e["step"] == "A")
    assert entered(trace, "B")[0]["tick"] >= done_a["tick"]
    assert trace.events.index(done_a) < trace.events.index(entered(trace, "B")[0])


def test_a_step_whose_goal_is_not_reached_keeps_the_path_on_that_step(body):
    """Each step may be executed many times; the next step waits for its goal (Fig. 1)."""
    body.on_tick = fill_after(1000)
    trace = Trace()
    run_process(Process("proc", "need", (approach(), act())), body, trace, ticks=10)
    assert set(body.movements) == {("m_a",)}
    assert entered(trace, "B") == []


def test_a_step_that_fails_upward_makes_the_process_replan_from_the_start(body):
    """A conflict that the step cannot resolve reaches the process, which adapts by re-planning:
    the path restarts at its first step and the next step is not run."""
    body.motor_results["m_a"] = [Result(0)]
    trace = Trace()
    run_process(Process("proc", "need", (approach(max_conflicts=1), act())), body, trace, ticks=6)
    assert ("m_b",) not in body.movements
    assert entered(trace, "B") == []
    assert len(entered(trace, "A")) == 3  # two tries per activation of A, six ticks
    replans = [e for e in trace.of_kind("adaptation") if e["action"] == "replan"]
    assert len(replans) == 2
    assert {(e["process"], e["path"], e["step"]) for e in replans} == {("proc", "proc", "A")}
    assert "A failed" in replans[0]["detail"]


def test_a_failure_in_a_later_step_replans_from_the_first_step(body):
    """Re-planning restarts the whole path (section II.B), not the step that failed."""
    body.on_tick = fill_after(1)
    body.motor_results["m_b"] = [Result(0)]
    trace = Trace()
    failing_b = Step("B", goal=Condition("s_chg", Change(1)), anticipations=(Condition("m_b", OK),),
                     max_conflicts=0)
    run_process(Process("proc", "need", (approach(), failing_b)), body, trace, ticks=4)
    starts = [(e["step"]) for e in trace.of_kind("step_entered")]
    assert starts[:4] == ["A", "B", "A", "B"]
    replan = next(e for e in trace.of_kind("adaptation") if e["action"] == "replan")
    assert replan["step"] == "B"
    assert trace.events.index(replan) < [i for i, e in enumerate(trace.events)
                                         if e["kind"] == "step_entered"][2]


def test_replanning_is_not_traced_when_the_trace_is_disabled(body):
    body.motor_results["m_a"] = [Result(0)]
    trace = Trace(enabled=False)
    run_process(Process("proc", "need", (approach(),)), body, trace, ticks=3)
    assert trace.events == []


def test_a_path_whose_goals_already_hold_waits_a_tick_per_pass(body):
    """Nothing loops in zero time: a pass over a path that has nothing to do takes one tick."""
    body.values["s_amp"] = FULL
    trace = Trace()
    executor = Executor(body, trace)
    run = Process("proc", "need", (approach(),)).run(executor)
    for _ in range(5):
        next(run)  # returns: the process yields once per pass
        body.tick()
    assert body.movements == [()] * 5
    assert executor.ticks == 5
    assert len(trace.of_kind("step_done")) == 5


def test_a_pass_that_took_time_does_not_wait_an_extra_tick(body):
    """The process waits only when a pass used no tick: every tick of a moving path moves."""
    body.on_tick = fill_after(1)
    trace = Trace()
    run_process(Process("proc", "need", (act(),)), body, trace, ticks=5)
    assert body.movements == [("m_b",)] * 5


def test_starting_a_process_forgets_the_previous_activation(body):
    """A process is an execution context: each activation starts with an empty memory."""
    executor = Executor(body, Trace())
    executor.memory["A"] = {"learnt": True}
    executor.assigned["A"] = FULL
    run = Process("proc", "need", (approach(),)).run(executor)
    next(run)
    assert executor.process == "proc"
    assert executor.memory == {"A": {}}
    assert executor.assigned == {}
    assert executor.path() == "proc/A:m_a"


def test_a_process_needs_at_least_one_step():
    with pytest.raises(ValueError, match=r"process hunger: the process path needs at least one step"):
        Process("hunger", "hunger", ())


def test_a_process_lists_every_step_of_its_path_once_depth_first():
    shared = Step("S", goal=Condition("s_amp", FULL), anticipations=(Condition("m_a", OK),))
    first = Step("P", goal=Condition("need", 0.0), anticipations=(Condition("s_amp", FULL),),
                 children=(shared,))
    second = Step("Q", goal=Condition("s_chg", Change(1)), anticipations=(Condition("s_amp", FULL),),
                  children=(shared,))
    process = Process("proc", "need", [first, second])
    assert process.path == (first, second)
    assert [s.name for s in process.steps()] == ["P", "S", "Q"]
    assert process.name == "proc" and process.need == "need"
    assert repr(process) == "Process(proc: P -> Q)"
