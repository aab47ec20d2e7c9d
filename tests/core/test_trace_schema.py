"""The trace's contents (schema in ``core/trace.py``): every explanation and every validation metric
stands on these events, so their payloads are specified here, field by field.

The tests pick events by kind and check their fields; they never require the complete sequence of
kinds, so new kinds can join the trace."""

import json

import pytest

from embodied_pet.core.arbiter import Arbiter, paper_policies
from embodied_pet.core.conditions import ANYTHING, Condition, Matches
from embodied_pet.core.executor import Executor
from embodied_pet.core.outcomes import Amplitude, Change, Result, Vector
from embodied_pet.core.steps import Step
from embodied_pet.core.trace import EVENT_KINDS, Trace

from helpers import mover, turn_towards_target

OK = Result(1)
STEP_FIELDS = {"process", "path", "step"}


def executor(body, trace, process="proc"):
    ex = Executor(body, trace)
    ex.start_process(process)
    return ex


def one(trace, kind, **match):
    found = [e for e in trace.of_kind(kind) if all(e.get(k) == v for k, v in match.items())]
    assert found, f"no {kind} event with {match}"
    return found[0]


# -- steps -----------------------------------------------------------------------------------

def test_step_entered_names_the_process_the_path_the_step_and_its_goal(body, drive):
    trace = Trace()
    drive(executor(body, trace).run(mover(), Condition("s_dir", Vector(1, 0))), body)
    e = one(trace, "step_entered")
    assert e["process"] == "proc" and e["path"] == "proc/M" and e["step"] == "M"
    assert e["goal"] == "s_dir is (1, 0)"


def test_a_child_steps_events_carry_the_path_down_to_it(body, drive):
    body.values["s_vec"] = Vector(-1, 0)
    body.on_tick = turn_towards_target
    parent = Step("P", goal=Condition("need", 0.0),
                  anticipations=(Condition("s_vec", ANYTHING), Condition("s_dir", Matches("s_vec"))),
                  children=(mover(),))
    trace = Trace()
    drive(executor(body, trace).run(parent), body, max_ticks=2)
    assert one(trace, "step_entered", step="M")["path"] == "proc/P/M"
    assert one(trace, "anticipation", step="M")["path"] == "proc/P/M"
    assert one(trace, "anticipation", step="P")["path"] == "proc/P"


def test_step_done_counts_the_iterations_and_every_conflict_on_the_way(body, drive):
    body.motor_results["m_a"] = [Result(0), Result(0), Result(1)]
    body.on_tick = turn_towards_target
    trace = Trace()
    done, _ = drive(executor(body, trace).run(mover(max_conflicts=5), Condition("s_dir", Vector(1, 0))),
                    body)
    assert done is True
    e = one(trace, "step_done")
    assert e["iterations"] == 3 and e["conflicts"] == 2
    assert e["goal"] == "s_dir is (1, 0)" and e["path"] == "proc/M"


def test_a_step_done_at_once_reports_no_iteration(body, drive):
    body.values["s_amp"] = Amplitude(0.5)
    trace = Trace()
    step = Step("S", goal=Condition("s_amp", Amplitude(0.5)), anticipations=(Condition("m_a", OK),))
    drive(executor(body, trace).run(step), body)
    e = one(trace, "step_done")
    assert e["iterations"] == 0 and e["conflicts"] == 0


def test_step_failed_names_the_goal_and_the_conflicts_that_ended_it(body, drive):
    body.motor_results["m_a"] = [Result(0)]
    trace = Trace()
    done, _ = drive(executor(body, trace).run(mover(max_conflicts=2), Condition("s_dir", Vector(1, 0))),
                    body)
    assert done is False
    e = one(trace, "step_failed")
    assert e["goal"] == "s_dir is (1, 0)" and e["conflicts"] == 3
    assert e["process"] == "proc" and e["path"] == "proc/M" and e["step"] == "M"


# -- anticipations and conflicts ---------------------------------------------------------------

def test_an_anticipation_event_records_expected_observed_and_whether_they_matched(body, drive):
    body.motor_results["m_a"] = [Result(0), Result(1)]
    trace = Trace()
    drive(executor(body, trace).run(mover(max_conflicts=1), Condition("s_dir", Vector(0, 1))), body)
    broken, kept = trace.of_kind("anticipation")[:2]
    assert (broken["source"], broken["expected"], broken["observed"], broken["matched"]) == \
        ("m_a", 1, 0, False)
    assert (kept["source"], kept["expected"], kept["observed"], kept["matched"]) == ("m_a", 1, 1, True)
    assert STEP_FIELDS <= broken.keys()


def test_a_conflict_records_the_source_and_what_was_expected_and_observed(body, drive):
    body.values["s_vec"] = Vector(0, -1)
    step = Step("S", goal=Condition("need", 0.0), anticipations=(Condition("s_vec", Vector(1, 0)),),
                max_conflicts=0)
    trace = Trace()
    drive(executor(body, trace).run(step), body)
    e = one(trace, "conflict")
    assert (e["step"], e["source"], e["expected"], e["observed"]) == ("S", "s_vec", [1.0, 0.0],
                                                                      [0.0, -1.0])
    assert e["path"] == "proc/S"


def test_a_failed_child_is_a_conflict_of_its_parent_with_the_expectation_it_was_given(body, drive):
    body.values["s_vec"] = Vector(-1, 0)
    body.motor_results["m_a"] = [Result(0)]
    parent = Step("P", goal=Condition("s_chg", Change(1)),
                  anticipations=(Condition("s_vec", ANYTHING), Condition("s_dir", Matches("s_vec"))),
                  children=(mover(),), max_conflicts=0)
    trace = Trace()
    drive(executor(body, trace).run(parent), body)
    e = one(trace, "conflict", step="P")
    assert e["source"] == "s_dir" and e["expected"] == [-1.0, 0.0] and e["observed"] == "M failed"
    assert e["path"] == "proc/P"


def test_a_child_skipped_because_its_goal_holds_records_the_reading_that_holds(body, drive):
    """An anticipation on a measured state that already holds is kept without running the child;
    the trace shows the reading that satisfied it, and no conflict."""
    body.values.update({"s_amp": Amplitude(0.5), "need": 0.0})
    child = Step("C", goal=Condition("s_amp", Amplitude(0.5)), anticipations=(Condition("m_a", OK),))
    parent = Step("P", goal=Condition("need", 0.0),
                  anticipations=(Condition("s_amp", Amplitude(0.5)),), children=(child,))
    trace = Trace()
    drive(executor(body, trace).run(parent), body)
    e = one(trace, "anticipation", step="P")
    assert (e["source"], e["expected"], e["observed"], e["matched"]) == ("s_amp", 0.5, 0.5, True)
    assert trace.of_kind("conflict") == []


def test_anything_is_written_by_name_and_vectors_as_x_y_lists(body, drive):
    body.values["s_vec"] = Vector(0.1234567891, -2)
    step = Step("S", goal=Condition("need", 0.0), anticipations=(Condition("s_vec", ANYTHING),))
    trace = Trace()
    drive(executor(body, trace).run(step), body, max_ticks=1)
    e = one(trace, "anticipation")
    assert e["expected"] == "ANYTHING" and e["observed"] == [0.123457, -2.0]


def test_levels_are_written_as_numbers_with_six_decimals(body, drive):
    body.values["need"] = 0.1234567891
    step = Step("S", goal=Condition("s_chg", Change(1)), anticipations=(Condition("need", 0.25),),
                max_conflicts=0)
    trace = Trace()
    drive(executor(body, trace).run(step), body)
    e = one(trace, "conflict")
    assert e["expected"] == 0.25 and e["observed"] == 0.123457


def test_a_level_given_as_an_integer_is_written_as_that_number(body, drive):
    body.values["need"] = 1
    step = Step("S", goal=Condition("s_chg", Change(1)), anticipations=(Condition("need", 0),),
                max_conflicts=0)
    trace = Trace()
    drive(executor(body, trace).run(step), body)
    e = one(trace, "conflict")
    assert e["expected"] == 0 and e["observed"] == 1
    assert type(e["expected"]) is int and type(e["observed"]) is int


# -- adaptations -----------------------------------------------------------------------------

def test_a_plain_retry_says_which_try_comes_next_of_how_many(body, drive):
    body.motor_results["m_a"] = [Result(0)]
    trace = Trace()
    drive(executor(body, trace).run(mover(max_conflicts=2), Condition("s_dir", Vector(1, 0))), body)
    retries = [e for e in trace.of_kind("adaptation") if e["action"] == "retry"]
    assert [e["detail"] for e in retries] == ["try 2 of 3 after m_a is 1 broke",
                                             "try 3 of 3 after m_a is 1 broke"]
    assert all(e["step"] == "M" and e["path"] == "proc/M" for e in retries)


def test_a_changed_assignment_names_the_child_its_goal_source_and_both_values(body, drive):
    headings = iter([Vector(0, -1)])

    def turn(b, moved):
        turn_towards_target(b, moved)
        b.values["s_vec"] = next(headings, b.values["s_vec"])

    body.on_tick = turn
    body.values["s_vec"] = Vector(1, 0)
    parent = Step("P", goal=Condition("need", 0.0),
                  anticipations=(Condition("s_vec", ANYTHING), Condition("s_dir", Matches("s_vec"))),
                  children=(mover(),))
    trace = Trace()
    drive(executor(body, trace).run(parent), body, max_ticks=3)
    e = one(trace, "adaptation", action="assign_goal")
    assert e["step"] == "M" and e["detail"] == "M goal s_dir is (1, 0) -> (0, -1)"
    assert e["process"] == "proc"


# -- the arbiter -------------------------------------------------------------------------------

def test_threshold_events_carry_the_need_the_level_the_direction_and_the_new_value():
    trace = Trace()
    a = Arbiter(paper_policies(), trace)
    a.update({"hunger": 0.65, "play": 0.0})
    a.update({"hunger": 0.7123456789, "play": 0.0})
    a.update({"hunger": 0.15, "play": 0.0})
    up, *down = trace.of_kind("threshold")
    assert (up["need"], up["threshold"], up["direction"], up["value"]) == ("hunger", 0.7, "up", 0.712346)
    assert {(e["threshold"], e["direction"], e["value"]) for e in down} == {(0.7, "down", 0.15),
                                                                          (0.2, "down", 0.15)}


def test_falling_to_a_threshold_is_a_downward_crossing():
    """Hunger reaching 0 crosses its off level 0 downwards (the value is at, not above, it)."""
    trace = Trace()
    a = Arbiter(paper_policies(), trace)
    a.update({"hunger": 0.1, "play": 0.0})
    a.update({"hunger": 0.0, "play": 0.0})
    e = one(trace, "threshold", threshold=0.0)
    assert e["direction"] == "down" and e["value"] == 0.0


def test_no_threshold_event_without_a_crossing():
    trace = Trace()
    a = Arbiter(paper_policies(), trace)
    for level in (0.3, 0.4, 0.5, 0.6):
        a.update({"hunger": level, "play": 0.5})
    assert trace.of_kind("threshold") == []


def test_process_on_and_off_carry_the_process_its_need_the_value_and_the_reason():
    trace = Trace()
    a = Arbiter(paper_policies(), trace)
    a.update({"hunger": 0.7512345678, "play": 0.0})
    a.update({"hunger": 0.0, "play": 0.0})
    on, off = trace.of_kind("process_on")[0], trace.of_kind("process_off")[0]
    assert (on["process"], on["need"], on["value"]) == ("hunger", "hunger", 0.751235)
    assert (off["process"], off["need"], off["value"], off["reason"]) == ("hunger", "hunger", 0.0,
                                                                          "satisfied")


def test_a_preempted_process_goes_off_before_the_preempting_one_comes_on():
    trace = Trace()
    a = Arbiter(paper_policies(), trace)
    a.update({"hunger": 0.1, "play": 0.9})
    a.update({"hunger": 0.75, "play": 0.3123456789})
    off = one(trace, "process_off", process="play")
    on = one(trace, "process_on", process="hunger")
    assert off["reason"] == "preempted" and off["need"] == "play" and off["value"] == 0.312346
    assert trace.events.index(off) < trace.events.index(on)
    assert on["value"] == 0.75


def test_an_arbiter_with_a_disabled_trace_or_none_still_decides():
    for trace in (Trace(enabled=False), None):
        a = Arbiter(paper_policies(), trace)
        assert a.update({"hunger": 0.5, "play": 0.0}) is None
        assert a.update({"hunger": 0.8, "play": 0.0}) == "hunger"
        assert a.update({"hunger": 0.0, "play": 0.0}) is None
    assert trace is None


# -- the trace itself --------------------------------------------------------------------------

def test_every_event_is_a_flat_json_object_with_a_tick_and_a_documented_kind(body, drive):
    body.values["s_vec"] = Vector(-1, 0)
    body.motor_results["m_a"] = [Result(0), Result(1)]
    body.on_tick = turn_towards_target
    parent = Step("P", goal=Condition("s_chg", Change(1)),
                  anticipations=(Condition("s_vec", ANYTHING), Condition("s_dir", Matches("s_vec"))),
                  children=(mover(max_conflicts=1),), max_conflicts=1)
    trace = Trace()
    trace.tick = 7
    drive(executor(body, trace).run(parent), body, max_ticks=5)
    assert trace.events
    for e in trace.events:
        assert e["tick"] == 7 and e["kind"] in EVENT_KINDS
        assert STEP_FIELDS <= e.keys()
        assert json.loads(json.dumps(e)) == e


def test_without_detail_the_chatty_events_are_dropped_and_the_rest_kept(body, drive):
    body.motor_results["m_a"] = [Result(0), Result(1)]
    body.on_tick = turn_towards_target
    trace = Trace(detail=False)
    drive(executor(body, trace).run(mover(max_conflicts=1), Condition("s_dir", Vector(1, 0))), body)
    kinds = {e["kind"] for e in trace.events}
    assert {"conflict", "adaptation", "step_done"} <= kinds
    assert not kinds & {"anticipation", "step_entered"}


def test_listeners_see_every_event_as_it_is_emitted():
    trace = Trace()
    seen = []
    trace.subscribe(seen.append)
    trace.emit("conflict", source="x")
    trace.tick = 3
    trace.emit("adaptation", action="retry")
    assert seen == trace.events
    assert [(e["tick"], e["kind"]) for e in seen] == [(0, "conflict"), (3, "adaptation")]
    assert trace.of_kind("adaptation") == [seen[1]]


@pytest.mark.parametrize("kind", ["anticipation", "step_entered"])
def test_a_trace_without_detail_drops_only_the_chatty_kinds(kind):
    trace = Trace(detail=False)
    trace.emit(kind)
    trace.emit("conflict")
    assert [e["kind"] for e in trace.events] == ["conflict"]
