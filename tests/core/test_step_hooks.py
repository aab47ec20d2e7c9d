"""How the executor runs a step (DESIGN section 3, ``core/executor.py``): the hooks a step adapts
through (begin, compose, adapt), the per-process memory they share, bounded consecutive conflicts,
and the goal and anticipation rules that the pet's hierarchy relies on."""

import pytest

from embodied_pet.core.conditions import ANYTHING, ASSIGNED, Condition, Matches, Tolerance
from embodied_pet.core.executor import Executor
from embodied_pet.core.outcomes import Amplitude, Change, Result, Vector
from embodied_pet.core.steps import Step
from embodied_pet.core.trace import Trace

OK = Result(1)
FULL = Amplitude(0.5)


class Recorder(Step):
    """A step that records every hook call, and adapts by switching motor m_a -> m_b."""

    def __init__(self, name="R", goal=None, adapt_to="m_b", max_conflicts=3, reassign=None):
        super().__init__(name, goal=goal or Condition("s_chg", Change(1)),
                         anticipations=(Condition("m_a", OK),), max_conflicts=max_conflicts)
        self.calls = []
        self.adapt_to = adapt_to
        self.reassign = reassign

    def begin(self, goal, memory):
        self.calls.append(("begin", goal))
        memory["runs"] = memory.get("runs", 0) + 1
        return goal.assign(self.reassign) if self.reassign is not None else goal

    def compose(self, goal, memory):
        self.calls.append(("compose", goal))
        return (Condition(memory.get("motor", "m_a"), OK),)

    def adapt(self, goal, failed, memory):
        self.calls.append(("adapt", failed.source))
        if self.adapt_to is None:
            return None
        memory["motor"] = self.adapt_to
        return f"{failed.source} blocked: use {self.adapt_to}"


def raise_change_on(motor):
    def on_tick(body, moved):
        body.values["s_chg"] = Change(1) if motor in moved and body.last_result[motor] == OK \
            else Change(0)
    return on_tick


def test_a_conflict_calls_the_steps_adapt_hook_and_the_next_iteration_uses_its_change(body, drive):
    """Section II.B: a conflict triggers an adaptation within the process; a step that knows how
    (the movement step recomposes) changes its composition, and the trace calls it recompose."""
    body.motor_results["m_a"] = [Result(0)]
    body.on_tick = raise_change_on("m_b")
    step = Recorder()
    trace = Trace()
    done, ticks = drive(Executor(body, trace).run(step), body)
    assert done is True and ticks == 2
    assert body.movements == [("m_a",), ("m_b",)]
    assert ("adapt", "m_a") in step.calls
    recompose = [e for e in trace.of_kind("adaptation") if e["action"] == "recompose"]
    assert [e["detail"] for e in recompose] == ["m_a blocked: use m_b"]
    assert not [e for e in trace.of_kind("adaptation") if e["action"] == "retry"]


def test_a_step_that_does_not_adapt_is_retried_as_it_was(body, drive):
    body.motor_results["m_a"] = [Result(0), Result(1)]
    body.on_tick = raise_change_on("m_a")
    step = Recorder(adapt_to=None)
    trace = Trace()
    done, _ = drive(Executor(body, trace).run(step), body)
    assert done is True
    assert body.movements == [("m_a",), ("m_a",)]
    assert [e["action"] for e in trace.of_kind("adaptation")] == ["retry"]


def test_compose_gets_the_goal_of_the_run_every_iteration(body, drive):
    body.motor_results["m_a"] = [Result(0), Result(0), Result(1)]
    body.on_tick = raise_change_on("m_a")
    step = Recorder(adapt_to=None)
    drive(Executor(body, Trace()).run(step), body)
    composes = [c for c in step.calls if c[0] == "compose"]
    assert len(composes) == 3
    assert all(goal == Condition("s_chg", Change(1)) for _, goal in composes)


def test_the_goal_begin_returns_is_the_one_the_run_works_towards_and_is_traced(body, drive):
    """A goal reassigned from what an earlier run learnt (a detour) is an adaptation."""
    body.values["s_dir"] = Vector(0, 1)
    step = Recorder(goal=Condition("s_dir", Vector(1, 0)), reassign=Vector(0, 1))
    trace = Trace()
    done, ticks = drive(Executor(body, trace).run(step), body)
    assert done is True and ticks == 0  # the reassigned goal holds already
    e = next(e for e in trace.of_kind("adaptation") if e["action"] == "reassign_goal")
    assert e["step"] == "R"
    assert e["detail"] == ("R goal s_dir is (1, 0) -> s_dir is (0, 1) "
                           "(learnt from an earlier conflict)")
    assert next(e for e in trace.of_kind("step_entered"))["goal"] == "s_dir is (0, 1)"


def test_an_unchanged_goal_from_begin_is_no_adaptation(body, drive):
    body.on_tick = raise_change_on("m_a")
    trace = Trace()
    drive(Executor(body, trace).run(Recorder()), body)
    assert trace.of_kind("adaptation") == []


def test_each_step_keeps_its_own_memory_for_the_whole_activation(body, drive):
    """Run-time state lives in the executor's per-process memory, one per step, never in the
    shared step object; it lasts over runs and is forgotten when a process starts."""
    body.on_tick = raise_change_on("m_a")
    first, second = Recorder("R1"), Recorder("R2")
    ex = Executor(body, Trace())
    for step in (first, second, first):
        drive(ex.run(step), body)
    assert ex.memory["R1"]["runs"] == 2 and ex.memory["R2"]["runs"] == 1
    assert not hasattr(first, "runs")
    ex.start_process("other")
    assert ex.memory == {}


def test_what_a_step_adapted_lasts_into_its_next_run(body, drive):
    body.motor_results["m_a"] = [Result(0)]
    body.on_tick = raise_change_on("m_b")
    step = Recorder()
    ex = Executor(body, Trace())
    drive(ex.run(step), body)
    body.movements.clear()
    drive(ex.run(step), body)
    assert body.movements == [("m_b",)]


def test_max_conflicts_bounds_consecutive_conflicts_only(body, drive):
    """A clean iteration resets the count: alternating blocks never fail a step allowed one."""
    body.motor_results["m_a"] = [Result(0), Result(1)] * 10
    step = Step("S", goal=Condition("need", 0.0), anticipations=(Condition("m_a", OK),),
                max_conflicts=1)
    trace = Trace()
    done, ticks = drive(Executor(body, trace).run(step), body, max_ticks=16)
    assert done is None and ticks == 16
    assert trace.of_kind("step_failed") == []
    assert len(trace.of_kind("conflict")) >= 7


def test_a_step_fails_at_the_first_conflict_beyond_max_conflicts(body, drive):
    body.motor_results["m_a"] = [Result(0)]
    for allowed in (0, 1, 3):
        body.movements.clear()
        step = Step("S", goal=Condition("need", 0.0), anticipations=(Condition("m_a", OK),),
                    max_conflicts=allowed)
        done, ticks = drive(Executor(body, Trace()).run(step), body)
        assert done is False and ticks == allowed + 1


def test_the_default_bound_is_three_consecutive_conflicts(body, drive):
    body.motor_results["m_a"] = [Result(0)]
    step = Step("S", goal=Condition("need", 0.0), anticipations=(Condition("m_a", OK),))
    assert step.max_conflicts == 3
    done, ticks = drive(Executor(body, Trace()).run(step), body)
    assert done is False and ticks == 4


def test_every_result_of_a_movement_is_compared_before_the_iteration_stops(body, drive):
    """Consecutive motor anticipations form one movement; all their Results are checked."""
    body.motor_results.update({"m_a": [Result(0)], "m_b": [Result(0)]})
    step = Step("S", goal=Condition("s_chg", Change(1)),
                anticipations=(Condition("m_a", OK), Condition("m_b", OK)), max_conflicts=0)
    trace = Trace()
    drive(Executor(body, trace).run(step), body)
    assert [e["source"] for e in trace.of_kind("anticipation")] == ["m_a", "m_b"]
    assert [e["source"] for e in trace.of_kind("conflict")] == ["m_a", "m_b"]


def test_the_first_broken_result_is_the_one_the_step_adapts_to(body, drive):
    body.motor_results.update({"m_a": [Result(1)], "m_b": [Result(0)]})
    calls = []

    class Both(Step):
        def adapt(self, goal, failed, memory):
            calls.append(failed.source)

    step = Both("S", goal=Condition("s_chg", Change(1)),
                anticipations=(Condition("m_a", OK), Condition("m_b", OK)), max_conflicts=0)
    drive(Executor(body, Trace()).run(step), body)
    assert calls == ["m_b"]


def test_a_broken_anticipation_stops_the_iteration(body, drive):
    body.values["s_vec"] = Vector(0, -1)
    step = Step("S", goal=Condition("need", 0.0),
                anticipations=(Condition("s_vec", Vector(1, 0)), Condition("m_a", OK)),
                max_conflicts=2)
    done, ticks = drive(Executor(body, Trace()).run(step), body)
    assert done is False and ticks == 2  # the third conflict fails the step at once
    assert body.movements == [(), ()]  # a conflicting iteration waits a tick and never moves


def test_an_emerging_need_goal_is_checked_only_after_an_iteration(body, drive):
    """``hunger is 0`` emerges from time and action: even when it already holds the step acts once."""
    body.values["need"] = 0.0
    step = Step("S", goal=Condition("need", 0.0), anticipations=(Condition("m_a", OK),))
    done, ticks = drive(Executor(body, Trace()).run(step), body)
    assert done is True and ticks == 1 and body.movements == [("m_a",)]


def test_a_measured_vector_goal_that_holds_completes_without_time(body, drive):
    body.values["s_dir"] = Vector(0, 1)
    step = Step("S", goal=Condition("s_dir", Vector(0, 1)), anticipations=(Condition("m_a", OK),))
    done, ticks = drive(Executor(body, Trace()).run(step), body)
    assert done is True and ticks == 0


def test_an_assigned_goal_is_checked_after_the_iteration_even_when_it_holds(body, drive):
    """The heading of a blocked, earlier move cannot complete a movement step."""
    body.values["s_dir"] = Vector(1, 0)
    step = Step("M", goal=Condition("s_dir", ASSIGNED), anticipations=(Condition("m_a", OK),))
    done, ticks = drive(Executor(body, Trace()).run(step, Condition("s_dir", Vector(1, 0))), body)
    assert done is True and ticks == 1 and body.movements == [("m_a",)]


def test_a_goal_is_not_complete_while_an_anticipation_is_broken(body, drive):
    body.values["need"] = 0.0
    body.motor_results["m_a"] = [Result(0), Result(1)]
    step = Step("S", goal=Condition("need", 0.0), anticipations=(Condition("m_a", OK),))
    done, ticks = drive(Executor(body, Trace()).run(step), body)
    assert done is True and ticks == 2


def test_an_event_anticipation_always_runs_its_child(body, drive):
    """``p2 is 1`` is an event: a stale reading of it does not stand for the child's action."""
    body.values["s_chg"] = Change(1)
    body.on_tick = raise_change_on("m_a")
    child = Step("C", goal=Condition("s_chg", Change(1)), anticipations=(Condition("m_a", OK),))
    parent = Step("P", goal=Condition("need", 0.0), anticipations=(Condition("s_chg", Change(1)),),
                  children=(child,))
    trace = Trace()
    drive(Executor(body, trace).run(parent), body, max_ticks=1)
    assert [e["step"] for e in trace.of_kind("step_entered")] == ["P", "C"]
    assert body.movements == [("m_a",)]


def test_an_anticipation_with_anything_runs_its_child_towards_the_childs_own_goal(body, drive):
    child = Step("C", goal=Condition("s_amp", FULL), anticipations=(Condition("m_a", OK),))
    parent = Step("P", goal=Condition("need", 0.0), anticipations=(Condition("s_amp", ANYTHING),),
                  children=(child,))
    trace = Trace()
    drive(Executor(body, trace).run(parent), body, max_ticks=2)
    entered = trace.of_kind("step_entered")
    assert [e["step"] for e in entered] == ["P", "C"]
    assert entered[1]["goal"] == "s_amp is 0.5"
    assert body.movements == [("m_a",), ("m_a",)]


def test_a_child_skipped_because_its_goal_holds_lets_the_iteration_go_on(body, drive):
    body.values["s_amp"] = FULL
    body.on_tick = raise_change_on("m_a")
    child = Step("C", goal=Condition("s_amp", FULL), anticipations=(Condition("m_b", OK),))
    parent = Step("P", goal=Condition("s_chg", Change(1)),
                  anticipations=(Condition("s_amp", FULL), Condition("m_a", OK)), children=(child,))
    done, ticks = drive(Executor(body, Trace()).run(parent), body)
    assert done is True and ticks == 1 and body.movements == [("m_a",)]


def test_the_executor_counts_every_tick_its_steps_moved_or_waited(body, drive):
    body.values["need"] = 0.3
    body.on_tick = lambda b, moved: b.values.update(need=max(0.0, round(b.values["need"] - 0.1, 6)))
    ex = Executor(body, Trace())
    mover = Step("M", goal=Condition("s_chg", Change(1)), anticipations=(Condition("m_a", OK),),
                 max_conflicts=0)
    body.motor_results["m_a"] = [Result(0)]
    drive(ex.run(mover), body)
    waiter = Step("W", goal=Condition("need", 0.0), anticipations=(Condition("s_amp", ANYTHING),))
    drive(ex.run(waiter), body)
    assert ex.ticks == body.ticks == 3  # one blocked movement, then two waits for the need


def test_a_child_with_a_goal_of_its_own_runs_towards_that_goal(body, drive):
    body.on_tick = lambda b, moved: b.values.update(s_amp=FULL) if moved else None
    child = Step("C", goal=Condition("s_amp", FULL), anticipations=(Condition("m_a", OK),))
    parent = Step("P", goal=Condition("need", 0.0), anticipations=(Condition("s_amp", FULL),),
                  children=(child,))
    trace = Trace()
    drive(Executor(body, trace).run(parent), body, max_ticks=2)
    assert next(e for e in trace.of_kind("step_entered") if e["step"] == "C")["goal"] == "s_amp is 0.5"
    assert next(e for e in trace.of_kind("step_done") if e["step"] == "C")["iterations"] == 1


def _head_for_targets(body, drive, targets: list[Vector], ticks: int) -> Trace:
    """A parent heads for s_vec through a movement child M; each move turns s_dir to the
    target and the target moves on to the next of ``targets`` (it starts at (1, 0))."""
    seen = iter(targets)
    body.values["s_vec"] = Vector(1, 0)

    def move(b, moved):
        if moved:
            b.values["s_dir"] = b.values["s_vec"]
            b.values["s_vec"] = next(seen, b.values["s_vec"])

    body.on_tick = move
    child = Step("M", goal=Condition("s_dir", ASSIGNED), anticipations=(Condition("m_a", OK),))
    parent = Step("P", goal=Condition("need", 0.0),
                  anticipations=(Condition("s_vec", ANYTHING), Condition("s_dir", Matches("s_vec"))),
                  children=(child,))
    trace = Trace()
    drive(Executor(body, trace).run(parent), body, max_ticks=ticks)
    return trace


def test_matches_uses_the_latest_outcome_of_its_source(body, drive):
    trace = _head_for_targets(body, drive, [Vector(0, 1), Vector(-1, 0)], ticks=3)
    goals = [e["goal"] for e in trace.of_kind("step_entered") if e["step"] == "M"]
    assert goals == ["s_dir is (1, 0)", "s_dir is (0, 1)", "s_dir is (-1, 0)"]


def test_an_assignment_within_the_tolerance_of_the_previous_one_is_no_adaptation(body, drive):
    # 6 and 11 degrees off (1, 0)
    trace = _head_for_targets(body, drive, [Vector(1, 0.1), Vector(1, 0.2)], ticks=4)
    assert not [e for e in trace.of_kind("adaptation") if e["action"] == "assign_goal"]


def test_matches_before_its_source_was_evaluated_is_a_definition_error(body, drive):
    child = Step("M", goal=Condition("s_dir", ASSIGNED), anticipations=(Condition("m_a", OK),))
    parent = Step("P", goal=Condition("need", 0.0),
                  anticipations=(Condition("s_dir", Matches("s_vec")),), children=(child,))
    with pytest.raises(RuntimeError, match=r"s_dir is matches\(s_vec\): s_vec has not been evaluated "
                                           r"yet; put its anticipation before this one"):
        drive(Executor(body, Trace()).run(parent), body)


def test_an_emerging_goal_no_parent_assigned_is_a_definition_error(body, drive):
    step = Step("M", goal=Condition("s_dir", ASSIGNED), anticipations=(Condition("m_a", OK),))
    with pytest.raises(RuntimeError, match=r"goal s_dir is ASSIGNED was never assigned by a parent"):
        drive(Executor(body, Trace()).run(step), body)


def test_a_source_that_is_no_primitive_is_read_as_a_need(body, drive):
    body.values["thirst"] = 0.25
    step = Step("S", goal=Condition("s_chg", Change(1)), anticipations=(Condition("thirst", 0.25),),
                max_conflicts=0)
    trace = Trace()
    drive(Executor(body, trace).run(step), body, max_ticks=1)
    e = trace.of_kind("anticipation")[0]
    assert e["observed"] == 0.25 and e["matched"] is True


def test_the_executor_knows_which_primitives_are_motors_and_which_report_events(body):
    ex = Executor(body, Trace())
    assert ex.motor_sources == {"m_a", "m_b"}
    assert ex.event_sources == {"s_chg", "m_a", "m_b"}
    assert ex.tolerance == Tolerance()


def test_the_active_path_is_empty_without_a_process(body):
    ex = Executor(body, Trace())
    assert ex.path() == ""
    ex.start_process("proc")
    assert ex.path() == "proc"


def test_a_step_copied_with_other_children_keeps_the_rest_and_a_subclass_refuses() -> None:
    from embodied_pet.skills import pet

    copy = pet.S1.with_children(())
    assert (copy.name, copy.goal, copy.anticipations, copy.max_conflicts, copy.description) == (
        pet.S1.name, pet.S1.goal, pet.S1.anticipations, pet.S1.max_conflicts,
        pet.S1.description)
    assert copy.children == () and pet.S1.children == (pet.S2,)  # the original untouched
    assert copy.with_children((pet.S2,)).child_for == {"p2": pet.S2}
    with pytest.raises(TypeError, match="S3 is a MovementStep"):
        pet.S3.with_children(())
