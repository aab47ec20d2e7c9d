"""A step library checks every condition against its primitives' outcome kinds and its needs when
it is built: a bare number the kind can take is typed (and behaves exactly as the typed spelling),
a condition that could never match is one line naming the library, the step, the condition and
the fix (issue #17)."""

import re
import textwrap

import pytest

from embodied_pet import config, runner
from embodied_pet.core.arbiter import TriggerPolicy
from embodied_pet.core.conditions import ANYTHING, ASSIGNED, Condition, Matches
from embodied_pet.core.library import LibraryError, ProcessSpec, StepLibrary
from embodied_pet.core.needs import DerivedNeed
from embodied_pet.core.outcomes import Amplitude, Change, Result, Vector
from embodied_pet.core.steps import Step
from embodied_pet.skills import pet

from helpers import cli, one_line

FUN = Condition("fun", 0.0)


def library(*anticipations, goal=FUN, children=(), derived=(), name="X"):
    """A one-step library over Table I's primitives, its step named ``name``."""
    step = Step(name, goal=goal, anticipations=anticipations, children=children)
    return StepLibrary("toy", pet.PRIMITIVES, (ProcessSpec("fun", "fun", (step,)),),
                       (TriggerPolicy("fun", "fun", on_above=0.5),), derived_needs=derived), step


def refused(*anticipations, **kw) -> str:
    with pytest.raises(LibraryError) as info:
        library(*anticipations, **kw)
    message = str(info.value)
    assert "\n" not in message and message.startswith("step library 'toy': "), message
    return message


@pytest.mark.parametrize(("condition", "says"), [
    (Condition("p2", 2), (r"Condition\('p2', 2\) can never match: p2 \(Change in p1\) has Change "
                         r"outcomes and 2 is none of them; write Change\(-1\), Change\(0\) or "
                         r"Change\(1\)$")),
    (Condition("p2", 0.5), r"Condition\('p2', 0.5\) can never match.*write Change\(-1\)"),
    (Condition("p3", 0.5), (r"Condition\('p3', 0.5\) can never match: p3 \(Move to x\) has Result "
                           r"outcomes.*write Result\(0\) or Result\(1\)$")),
    (Condition("p3", -1), r"Condition\('p3', -1\) can never match.*Result\(0\) or Result\(1\)"),
    (Condition("p1", 0.7), (r"Condition\('p1', 0.7\) can never match: p1 \(Food smell\) has "
                           r"Amplitude outcomes and 0.7 is none of them; write Amplitude\(x\) "
                           r"\(or the bare number x\) with 0 <= x <= 0.5$")),
    (Condition("p1", -0.1), r"Condition\('p1', -0.1\) can never match"),
    (Condition("p7", 1.0), (r"Condition\('p7', 1.0\) can never match: p7 \(Food direction\) has "
                           r"Vector outcomes.*write Vector\(x, y\), ANYTHING or Matches")),
    (Condition("p7", (1.0, 0.0)), (r"Condition\('p7', \(1.0, 0.0\)\).*is not an outcome; write "
                                  r"Vector\(x, y\)")),
    (Condition("p3", True), r"Condition\('p3', True\).*is not an outcome; write Result\(0\)"),
    (Condition("p1", Change(1)), (r"Condition\('p1', Change\(1\)\) can never match: p1 \(Food "
                                 r"smell\) has Amplitude outcomes, not Change ones; write "
                                 r"Amplitude\(x\)")),
    (Condition("p2", Result(1)), (r"Condition\('p2', Result\(1\)\).*has Change outcomes, not "
                                 r"Result ones")),
    (Condition("p7", Amplitude(0.5)), r"Condition\('p7', Amplitude\(0.5\)\).*not Amplitude"),
    (Condition("p8", Matches("p1")), (r"Condition\('p8', Matches\('p1'\)\) can never match: p8 "
                                     r"\(Agent direction\) has Vector outcomes but p1 \(Food "
                                     r"smell\) has Amplitude ones; Matches needs a source of the "
                                     r"same kind \(p7, p9\)$")),
    (Condition("p1", Matches("fun")), (r"Condition\('p1', Matches\('fun'\)\) can never match: .*"
                                      r"but fun is a need")),
    (Condition("p8", Matches("p10")), (r"Condition\('p8', Matches\('p10'\)\): matches 'p10', "
                                      r"which is neither a primitive")),
    (Condition("fun", 1.5), (r"Condition\('fun', 1.5\) can never match: fun is a need, whose "
                            r"levels are numbers in \[0, 1\] and 1.5 is none of them")),
    (Condition("fun", -0.1), r"Condition\('fun', -0.1\) can never match"),
    (Condition("fun", Amplitude(0.0)), (r"Condition\('fun', Amplitude\(0.0\)\) can never match: "
                                       r"fun is a need.*not Amplitude ones; write "
                                       r"Condition\('fun', 0.0\)$")),
    (Condition("p8", ASSIGNED), (r"Condition\('p8', ASSIGNED\): ASSIGNED is only the goal of a "
                                r"child step")),
])
def test_an_anticipation_that_can_never_match_is_one_line_naming_step_source_and_value(
        condition, says):
    message = refused(Condition("p9", ANYTHING), condition)
    assert "step X's anticipation 2 " in message
    assert f"'{condition.source}'" in message
    assert re.search(says, message), message


def test_an_unknown_source_is_refused_naming_step_source_and_value():
    message = refused(Condition("p10", 0.3))
    assert "step X reads 'p10' (p10 is 0.3, its anticipation 1 Condition('p10', 0.3)), which " \
           "is neither a primitive of the library (['p1', " in message
    assert "nor one of its needs (['fun'])" in message


@pytest.mark.parametrize(("goal", "says"), [
    (Condition("p2", 3), r"step X's goal Condition\('p2', 3\) can never match"),
    (Condition("fun", 2), r"step X's goal Condition\('fun', 2\) can never match"),
    (Condition("hunger", 0.0), r"step X reads 'hunger'"),
    (Condition("p8", ASSIGNED), (r"step X's goal Condition\('p8', ASSIGNED\): the step starts a "
                                r"process path, so no parent step assigns its goal")),
    (Condition("p8", Matches("p7")), (r"step X's goal Condition\('p8', Matches\('p7'\)\): "
                                     r"Matches\(...\) is resolved in an anticipation only")),
])
def test_a_goal_that_can_never_match_is_refused(goal, says):
    assert re.search(says, refused(goal=goal))


def test_a_child_steps_goal_is_checked_too():
    child = Step("C", goal=Condition("p1", 0.9), anticipations=(Condition("p2", Change(1)),))
    message = refused(Condition("p1", Amplitude(0.5)), children=(child,))
    assert "step C's goal Condition('p1', 0.9) can never match" in message


def test_a_derived_needs_condition_is_checked_and_typed():
    bad = DerivedNeed("cur", 0.04, Condition("p2", -2), -0.1)
    message = refused(derived=(bad,))
    assert "derived need cur's while_ Condition('p2', -2) can never match" in message
    lib, _ = library(derived=(DerivedNeed("cur", 0.04, Condition("p2", -1), -0.1),))
    assert lib.derived_needs[0].while_ == Condition("p2", Change(-1))
    assert type(lib.derived_needs[0].while_.expected) is Change


def test_typed_outcomes_of_the_wrong_range_fail_where_they_are_written():
    # Change(2), Amplitude(0.7), Result(2) cannot exist: they fail before any step does (the
    # command line reports the import of such a library in one line, see below).
    for make, value in ((Change, 2), (Amplitude, 0.7), (Result, 2)):
        with pytest.raises(ValueError, match=f"got {value}"):
            make(value)


def test_bare_numbers_the_kind_can_take_are_typed_in_the_step():
    lib, step = library(Condition("p2", 0), Condition("p1", 0.5), Condition("p3", 1),
                        Condition("p2", -1.0), Condition("p1", 0), Condition("fun", 1),
                        goal=Condition("fun", 0))
    assert step.anticipations == (Condition("p2", Change(0)), Condition("p1", Amplitude(0.5)),
                                  Condition("p3", Result(1)), Condition("p2", Change(-1)),
                                  Condition("p1", Amplitude(0.0)), Condition("fun", 1.0))
    assert [type(a.expected) for a in step.anticipations] == [
        Change, Amplitude, Result, Change, Amplitude, float]
    assert type(step.anticipations[3].expected.value) is int  # Change(-1), not Change(-1.0)
    assert type(step.goal.expected) is float and step.goal.expected == 0.0
    assert lib.steps() == [step]  # the very step object, typed in place


def test_a_typed_library_is_left_exactly_as_it_is():
    before = {id(s): (s.goal, s.anticipations) for s in pet.LIBRARY.steps()}
    again = StepLibrary("again", pet.PRIMITIVES, pet.LIBRARY.processes, pet.LIBRARY.policies)
    for step in again.steps():
        goal, anticipations = before[id(step)]
        assert step.goal is goal and step.anticipations is anticipations
    assert [s.name for s in again.steps()] == ["S0", "S1", "S2", "S3", "S4"]
    assert again.steps()[0] is pet.S0


def test_a_refused_library_changes_no_step():
    typed_later = Step("A", goal=Condition("fun", 0.0), anticipations=(Condition("p2", 0),))
    broken = Step("B", goal=Condition("fun", 0.0), anticipations=(Condition("p2", 2),))
    with pytest.raises(LibraryError, match="step B's anticipation 1"):
        StepLibrary("toy", pet.PRIMITIVES,
                    (ProcessSpec("fun", "fun", (typed_later,)),
                     ProcessSpec("joy", "joy", (broken,))),
                    (TriggerPolicy("fun", "fun", on_above=0.5),
                     TriggerPolicy("joy", "joy", on_above=0.5)))
    assert type(typed_later.anticipations[0].expected) is int


def test_markers_and_same_kind_matches_are_accepted_unchanged():
    conditions = (Condition("p7", ANYTHING), Condition("p9", Matches("p7")),
                  Condition("p7", Vector(1.0, 0.0)), Condition("fun", Matches("fun")))
    _, step = library(*conditions)
    assert all(a is b for a, b in zip(step.anticipations, conditions, strict=True))


LIB = '''
from embodied_pet.core.arbiter import paper_policies
from embodied_pet.core.conditions import ANYTHING, Condition, Matches
from embodied_pet.core.library import ProcessSpec, StepLibrary
from embodied_pet.core.outcomes import Change
from embodied_pet.core.steps import Step
from embodied_pet.skills import pet

PLAY = Step("PLAY", goal=Condition("play", 0.0),
            anticipations=(Condition("p9", ANYTHING), Condition("p8", Matches("p9")),
                           Condition("p2", {p2})),
            children=(pet.S3,), max_conflicts=10)
LIBRARY = StepLibrary("watch", pet.PRIMITIVES,
                      (pet.LIBRARY.processes[0], ProcessSpec("play", "play", (PLAY,))),
                      paper_policies())
'''


def write_library(folder, name, p2):
    path = folder / f"{name}.py"
    path.write_text(textwrap.dedent(LIB).replace("{p2}", p2))
    return path


def test_a_typed_bare_number_gives_the_very_episode_of_the_typed_spelling(tmp_path):
    def episode(path):
        cfg = config.validate({**config.defaults(), "body": "grid",
                               "library": f"{path}:LIBRARY", "ticks": 300})
        return runner.simulate(cfg)

    bare = episode(write_library(tmp_path, "bare", "0"))
    typed = episode(write_library(tmp_path, "typed", "Change(0)"))
    assert bare.table.columns == typed.table.columns and bare.table.rows == typed.table.rows
    assert bare.trace.events == typed.trace.events
    p2 = [e for e in bare.trace.events if e["kind"] == "anticipation" and e["step"] == "PLAY"
          and e["source"] == "p2"]
    assert any(e["matched"] for e in p2)  # untyped, `p2 is 0` never matched a Change(0)


@pytest.mark.parametrize(("p2", "says"), [
    ("2", "step library 'watch': step PLAY's anticipation 3 Condition('p2', 2) can never match"),
    ("Change(2)", "importing"),
])
def test_the_command_line_reports_a_refused_library_in_one_line_with_exit_2(tmp_path, p2, says):
    path = write_library(tmp_path, "bad", p2)
    for args in (("explain", "--library", str(path)),
                 ("run", "--body", "grid", "--ticks", "10", "--no-video", "--no-rerun",
                  "--no-figures", "--library", str(path), "--out", str(tmp_path / "run")),
                 ("validate", "--library", str(path), "--bodies", "grid", "--seeds", "0",
                  "--ticks", "10", "--out", str(tmp_path / "val"))):
        res = cli(*args)
        assert res.returncode == 2, (args, res.stderr)
        line = one_line(res)
        assert says in line, line
        if p2 == "Change(2)":
            assert "ValueError: Change must be -1, 0 or 1, got 2" in line
    assert not (tmp_path / "run").exists()


def test_the_papers_library_is_written_typed():
    for step in pet.LIBRARY.steps():
        for condition in (step.goal, *step.anticipations):
            expected = condition.expected
            assert expected in (ANYTHING, ASSIGNED) or isinstance(
                expected, (Matches, Amplitude, Change, Result, Vector)) or (
                condition.source in pet.LIBRARY.needs and type(expected) is float)
