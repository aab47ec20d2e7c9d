"""Step execution: goals, anticipations, matches, conflicts, adaptation and failing upward."""

from embodied_pet.core.conditions import ANYTHING, Condition, Matches
from embodied_pet.core.executor import Executor
from embodied_pet.core.outcomes import Amplitude, Change, Result, Vector
from embodied_pet.core.steps import Step
from embodied_pet.core.trace import Trace

from helpers import mover, turn_towards_target

OK = Result(1)


def test_a_measured_goal_that_holds_completes_the_step_without_time(body, drive):
    body.values["s_amp"] = Amplitude(0.5)
    step = Step("S", goal=Condition("s_amp", Amplitude(0.5)), anticipations=(Condition("m_a", OK),))
    done, ticks = drive(Executor(body, Trace()).run(step), body)
    assert done is True and ticks == 0 and body.movements == []


def test_an_event_goal_is_not_met_by_a_stale_reading(body, drive):
    body.values["s_chg"] = Change(1)  # stale: produced before the step started
    step = Step("S", goal=Condition("s_chg", Change(1)), anticipations=(Condition("m_a", OK),))
    done, ticks = drive(Executor(body, Trace()).run(step), body)
    assert done is True and ticks == 1 and body.movements == [("m_a",)]


def test_an_iteration_that_does_nothing_waits_a_tick(body, drive):
    """An emerging need goal: anticipations hold, the need falls with time, one tick per iteration."""
    body.values.update({"s_amp": Amplitude(0.5), "need": 0.3})

    def eat(b, moved):
        b.values["need"] = max(0.0, round(b.values["need"] - 0.1, 6))

    body.on_tick = eat
    step = Step("S", goal=Condition("need", 0.0), anticipations=(Condition("s_amp", Amplitude(0.5)),))
    done, ticks = drive(Executor(body, Trace()).run(step), body)
    assert done is True and ticks == 3


def test_an_anticipation_on_a_state_that_holds_does_not_run_its_child(body, drive):
    body.values.update({"s_amp": Amplitude(0.5), "need": 0.0})
    child = Step("C", goal=Condition("s_amp", Amplitude(0.5)), anticipations=(Condition("m_a", OK),))
    parent = Step("P", goal=Condition("need", 0.0), anticipations=(Condition("s_amp", Amplitude(0.5)),),
                  children=(child,))
    trace = Trace()
    done, ticks = drive(Executor(body, trace).run(parent), body)
    assert done is True and ticks == 0 and body.movements == []
    assert not [e for e in trace.events if e["kind"] == "step_entered" and e["step"] == "C"]


def test_matches_assigns_the_outcome_of_the_other_source_as_the_childs_goal(body, drive):
    body.values["s_vec"] = Vector(-1, 0)
    body.on_tick = turn_towards_target
    child = mover()
    parent = Step("P", goal=Condition("s_chg", Change(1)),
                  anticipations=(Condition("s_vec", ANYTHING), Condition("s_dir", Matches("s_vec"))),
                  children=(child,))
    trace = Trace()

    def succeed(b, moved):
        turn_towards_target(b, moved)
        b.values["s_chg"] = Change(1)

    body.on_tick = succeed
    done, ticks = drive(Executor(body, trace).run(parent), body)
    assert done is True and ticks == 1
    entered = [e for e in trace.events if e["kind"] == "step_entered" and e["step"] == "M"]
    assert entered[0]["goal"] == "s_dir is (-1, 0)"


def test_a_changed_assignment_is_recorded_as_an_adaptation(body, drive):
    directions = iter([Vector(1, 0), Vector(0, -1), Vector(0, -1)])

    def wander(b, moved):
        turn_towards_target(b, moved)
        b.values["s_vec"] = next(directions, Vector(0, -1))

    body.on_tick = wander
    body.values["s_vec"] = Vector(1, 0)
    parent = Step("P", goal=Condition("need", 0.0),
                  anticipations=(Condition("s_vec", ANYTHING), Condition("s_dir", Matches("s_vec"))),
                  children=(mover(),))
    trace = Trace()
    drive(Executor(body, trace).run(parent), body, max_ticks=4)
    assigned = [e for e in trace.events if e["kind"] == "adaptation" and e["action"] == "assign_goal"]
    assert len(assigned) == 1 and "(1, 0) -> (0, -1)" in assigned[0]["detail"]


def test_a_blocked_motor_is_a_conflict_then_an_adaptation_then_a_retry(body, drive):
    body.motor_results["m_a"] = [Result(0), Result(1)]
    body.on_tick = turn_towards_target
    trace = Trace()
    run = Executor(body, trace).run(mover(max_conflicts=2), Condition("s_dir", Vector(1, 0)))
    done, ticks = drive(run, body)
    assert done is True and ticks == 2
    kinds = [e["kind"] for e in trace.events if e["kind"] in ("conflict", "adaptation", "step_done")]
    assert kinds == ["conflict", "adaptation", "step_done"]
    conflict = next(e for e in trace.events if e["kind"] == "conflict")
    assert conflict["source"] == "m_a" and conflict["expected"] == 1 and conflict["observed"] == 0
    assert next(e for e in trace.events if e["kind"] == "step_done")["conflicts"] == 1


def test_retries_are_bounded_and_the_step_fails_upward(body, drive):
    body.motor_results["m_a"] = [Result(0)]
    trace = Trace()
    child = mover(max_conflicts=2)
    parent = Step("P", goal=Condition("s_chg", Change(1)),
                  anticipations=(Condition("s_vec", ANYTHING), Condition("s_dir", Matches("s_vec"))),
                  children=(child,), max_conflicts=1)
    done, ticks = drive(Executor(body, trace).run(parent), body)
    assert done is False
    assert ticks == 6  # the child tries 3 times, for each of the parent's 2 tries
    failed = [e["step"] for e in trace.events if e["kind"] == "step_failed"]
    assert failed == ["M", "M", "P"]
    parent_conflicts = [e for e in trace.events if e["kind"] == "conflict" and e["step"] == "P"]
    assert parent_conflicts and parent_conflicts[0]["observed"] == "M failed"


def test_consecutive_motor_anticipations_form_one_movement_per_tick(body, drive):
    step = Step("S", goal=Condition("s_chg", Change(1)),
                anticipations=(Condition("m_a", OK), Condition("m_b", OK), Condition("s_vec", ANYTHING),
                               Condition("m_a", OK)))

    def finish(b, moved):
        if len(b.movements) == 2:
            b.values["s_chg"] = Change(1)

    body.on_tick = finish
    done, _ = drive(Executor(body, Trace()).run(step), body)
    assert done is True
    assert body.movements == [("m_a", "m_b"), ("m_a",)]


def test_the_active_path_names_the_steps_and_the_initiated_primitives(body):
    ex = Executor(body, Trace())
    ex.process = "proc"
    step = Step("S", goal=Condition("s_chg", Change(1)),
                anticipations=(Condition("m_a", OK), Condition("m_b", OK)))
    run = ex.run(step)
    next(run)
    assert ex.path() == "proc/S:m_a+m_b"


def test_a_disabled_trace_records_nothing(body, drive):
    trace = Trace(enabled=False)
    drive(Executor(body, trace).run(mover(), Condition("s_dir", Vector(1, 0))), body, max_ticks=3)
    assert trace.events == []
