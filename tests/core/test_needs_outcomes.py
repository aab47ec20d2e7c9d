"""Needs (section II.A), the typed outcomes of Table I, conditions and step definitions (II.C):
the values they accept, how they compare, and how they describe themselves in traces and trees."""

import copy
import math
import pickle
import re

import pytest

from embodied_pet.core.conditions import (
    ANYTHING,
    ASSIGNED,
    Condition,
    Matches,
    Tolerance,
    format_value,
    value_matches,
)
from embodied_pet.core.display import render_tree
from embodied_pet.core.needs import Need
from embodied_pet.core.outcomes import (
    AMPLITUDE_MAX,
    EVENT_KINDS,
    OUTCOME_TYPES,
    Amplitude,
    Change,
    Result,
    Vector,
    change_of,
)
from embodied_pet.core.primitives import PrimitiveSpec
from embodied_pet.core.process import Process
from embodied_pet.core.steps import Step

# -- needs -----------------------------------------------------------------------------------


def test_a_need_is_a_named_signal_that_stays_in_0_1():
    need = Need("hunger", 0.95)
    assert need.name == "hunger" and need.value == 0.95
    assert need.change(0.1) == 1.0 and need.value == 1.0
    assert need.change(-0.3) == pytest.approx(0.7)
    assert need.change(-2.0) == 0.0 and need.value == 0.0


def test_a_need_starts_at_zero_by_default():
    assert Need("play").value == 0.0


def test_a_need_accepts_the_ends_of_0_1_as_initial_values():
    assert Need("hunger", 0.0).value == 0.0
    assert Need("hunger", 1.0).value == 1.0
    assert type(Need("hunger", 1).value) is float


@pytest.mark.parametrize("bad", [-0.01, 1.01, 2.0])
def test_an_initial_need_outside_0_1_is_rejected_naming_need_and_value(bad):
    with pytest.raises(ValueError, match=rf"need hunger: initial value must be in \[0, 1\], got {bad}"):
        Need("hunger", bad)


def test_a_need_shows_its_name_and_level():
    assert repr(Need("hunger", 0.25)) == "Need(hunger=0.250)"


# -- outcomes --------------------------------------------------------------------------------

def test_amplitudes_span_0_to_half_inclusive():
    assert AMPLITUDE_MAX == 0.5
    assert Amplitude(0.0).value == 0.0 and Amplitude(0.5).value == 0.5


def test_the_outcome_kinds_are_tables_ones():
    assert OUTCOME_TYPES == {"Amplitude": Amplitude, "Change": Change, "Result": Result,
                             "Vector": Vector}
    assert {t.kind for t in OUTCOME_TYPES.values()} == set(OUTCOME_TYPES)


def test_change_and_result_report_events_and_the_others_states():
    """A Change or Result can only be observed after an action; an Amplitude or Vector may hold
    before a step starts (executor: when a goal is checked)."""
    assert EVENT_KINDS == {"Change", "Result"}


def test_every_outcome_is_written_to_json_as_its_value():
    assert Amplitude(0.25).to_json() == 0.25
    assert Change(-1).to_json() == -1
    assert Result(1).to_json() == 1
    assert Vector(1 / 3, -2 / 3).to_json() == [0.333333, -0.666667]


@pytest.mark.parametrize("value", [-1, 0, 1])
def test_change_accepts_its_three_values(value):
    assert Change(value).value == value


@pytest.mark.parametrize("value", [0, 1])
def test_result_accepts_its_two_values(value):
    assert Result(value).value == value


@pytest.mark.parametrize("bad,match", [(2, r"Change must be -1, 0 or 1, got 2"),
                                       (False, r"Change must be -1, 0 or 1, got False")])
def test_change_rejects_other_values_naming_them(bad, match):
    with pytest.raises(ValueError, match=match):
        Change(bad)


@pytest.mark.parametrize("bad,match", [(-1, r"Result must be 0 or 1, got -1"),
                                       (True, r"Result must be 0 or 1, got True")])
def test_result_rejects_other_values_naming_them(bad, match):
    with pytest.raises(ValueError, match=match):
        Result(bad)


def test_amplitude_rejects_values_naming_the_range_and_the_value():
    with pytest.raises(ValueError, match=r"Amplitude must be in \[0, 0.5\], got 0.6"):
        Amplitude(0.6)
    with pytest.raises(ValueError, match=r"got nan"):
        Amplitude(math.nan)


@pytest.mark.parametrize("x,y", [(math.nan, 0.0), (0.0, math.inf), (0.0, -math.inf)])
def test_vector_rejects_non_finite_components_naming_them(x, y):
    with pytest.raises(ValueError, match=r"Vector components must be finite, got \("):
        Vector(x, y)


def test_a_vector_has_a_length_and_an_angle_to_another():
    assert Vector(3, 4).norm == 5.0
    assert Vector(1, 0).angle_to(Vector(2, 0)) == 0.0
    assert Vector(1, 0).angle_to(Vector(0, 3)) == pytest.approx(math.pi / 2)
    assert Vector(1, 0).angle_to(Vector(-5, 0)) == pytest.approx(math.pi)
    assert Vector(1, 1).angle_to(Vector(1, 0)) == pytest.approx(math.pi / 4)


def test_the_angle_to_a_zero_vector_is_pi():
    assert Vector(0, 0).angle_to(Vector(1, 0)) == math.pi
    assert Vector(1, 0).angle_to(Vector(0, 0)) == math.pi


def test_the_angle_between_nearly_parallel_vectors_is_defined():
    """Rounding can put the cosine just past 1; the angle is still 0 (or pi), never an error."""
    v = Vector(0.1, 0.1)  # the cosine to (0.2, 0.2) computes as 1.0000000000000002
    assert v.angle_to(Vector(0.2, 0.2)) == 0.0
    assert v.angle_to(Vector(-0.2, -0.2)) == math.pi


def test_change_of_reads_a_difference_as_increase_decrease_or_no_change():
    assert change_of(0.01) == Change(1)
    assert change_of(-0.01) == Change(-1)
    assert change_of(0.0) == Change(0)


def test_a_difference_within_the_dead_band_edges_included_is_no_change():
    assert change_of(1e-9) == Change(0)
    assert change_of(-1e-9) == Change(0)
    assert change_of(0.05, dead_band=0.05) == Change(0)
    assert change_of(-0.05, dead_band=0.05) == Change(0)
    assert change_of(0.0500001, dead_band=0.05) == Change(1)
    assert change_of(-0.0500001, dead_band=0.05) == Change(-1)


# -- conditions ------------------------------------------------------------------------------

def test_levels_match_within_the_tolerance_its_edge_included():
    tol = Tolerance(level=0.25)
    assert value_matches(0.5, 0.75, tol) and value_matches(0.5, 0.25, tol)
    assert not value_matches(0.5, 0.7500001, tol)
    assert value_matches(Amplitude(0.5), Amplitude(0.25), tol)
    assert not value_matches(Amplitude(0.5), Amplitude(0.2), tol)


def test_a_level_is_compared_with_an_amplitudes_value():
    tol = Tolerance()
    assert value_matches(0.5, Amplitude(0.5), tol)
    assert not value_matches(0.5, Amplitude(0.25), tol)


def test_a_level_never_matches_something_that_is_no_number():
    tol = Tolerance(level=1.0)
    assert not value_matches(0.5, "0.5", tol)
    assert not value_matches(0.5, None, tol)
    assert not value_matches(0.5, Vector(0.5, 0), tol)


def test_an_amplitude_matches_only_an_amplitude():
    assert not value_matches(Amplitude(0.5), 0.5, Tolerance(level=1.0))


def test_a_vector_matches_only_a_vector_within_the_heading_tolerance():
    tol = Tolerance(heading_deg=45.5)
    assert value_matches(Vector(1, 0), Vector(1, 1), tol)
    assert value_matches(Vector(2, 0), Vector(1, -1), tol)
    assert not value_matches(Vector(1, 0), Vector(1, 1.1), tol)
    assert not value_matches(Vector(1, 0), Amplitude(0.5), tol)
    assert not value_matches(Vector(0, 0), Vector(1, 0), tol)
    assert not value_matches(Vector(1, 0), Vector(-1, 0), Tolerance(heading_deg=89))


def test_the_heading_tolerance_is_kept_as_its_cosine():
    assert Tolerance(heading_deg=60).cos_heading == pytest.approx(0.5)
    assert Tolerance().level == 1e-9


def test_a_marker_cannot_be_compared_before_it_is_resolved():
    for marker in (ASSIGNED, Matches("p7")):
        text = re.escape(f"expected value {marker!r} must be resolved before it is compared")
        with pytest.raises(ValueError, match=text):
            value_matches(marker, Vector(1, 0), Tolerance())


def test_changes_and_results_match_only_their_own_kind_and_value():
    tol = Tolerance()
    assert value_matches(Change(1), Change(1), tol)
    assert value_matches(Result(0), Result(0), tol)
    assert not value_matches(Result(1), Result(0), tol)
    assert not value_matches(Change(0), Result(0), tol)


def test_markers_keep_their_identity_when_copied_or_pickled():
    """Step definitions travel to worker processes; ANYTHING must stay ANYTHING."""
    for marker in (ANYTHING, ASSIGNED):
        assert pickle.loads(pickle.dumps(marker)) is marker
        assert copy.deepcopy(marker) is marker
    assert repr(ANYTHING) == "ANYTHING" and repr(ASSIGNED) == "ASSIGNED"


def test_conditions_describe_themselves_in_the_papers_words():
    assert Condition("p1", Amplitude(0.5)).describe() == "p1 is 0.5"
    assert Condition("p2", Change(1)).describe() == "p2 is 1"
    assert Condition("p7", ANYTHING).describe() == "p7 is ANYTHING"
    assert Condition("p8", Vector(0.123456, -1)).describe() == "p8 is (0.123, -1)"
    assert Condition("hunger", 0.0).describe() == "hunger is 0"
    assert Condition("hunger", 0.123456).describe() == "hunger is 0.1235"
    assert format_value(Result(0)) == "0"


def test_assign_gives_a_copy_with_another_expected_value():
    goal = Condition("p8", ASSIGNED)
    assigned = goal.assign(Vector(1, 0))
    assert assigned == Condition("p8", Vector(1, 0))
    assert goal.expected is ASSIGNED


@pytest.mark.parametrize("bad", ["", None, 3])
def test_a_condition_needs_a_source_name(bad):
    with pytest.raises(ValueError, match=rf"a condition's source must be a non-empty name, got {bad!r}"):
        Condition(bad, ANYTHING)


def test_any_heading_tolerance_strictly_between_0_and_90_is_accepted():
    assert Tolerance(heading_deg=0.5).heading_deg == 0.5
    assert Tolerance(heading_deg=89.5).heading_deg == 89.5


@pytest.mark.parametrize("deg", [0.0, 90.0])
def test_the_heading_tolerance_must_be_strictly_between_0_and_90(deg):
    with pytest.raises(ValueError, match=rf"heading tolerance must be in \(0, 90\) degrees, got {deg}"):
        Tolerance(heading_deg=deg)


def test_a_negative_level_tolerance_is_rejected():
    assert Tolerance(level=0.0).level == 0.0
    with pytest.raises(ValueError, match=r"level tolerance must be >= 0, got -0.1"):
        Tolerance(level=-0.1)


# -- step definitions ------------------------------------------------------------------------

def leaf(name="C", source="s_amp"):
    return Step(name, goal=Condition(source, Amplitude(0.5)), anticipations=(Condition("m_a", Result(1)),))


def test_a_step_realises_an_anticipation_through_the_child_whose_goal_names_its_source():
    child = leaf()
    parent = Step("P", goal=Condition("need", 0.0), anticipations=(Condition("s_amp", Amplitude(0.5)),),
                  children=[child], description="why")
    assert parent.child_for == {"s_amp": child}
    assert parent.children == (child,) and parent.anticipations == (Condition("s_amp", Amplitude(0.5)),)
    assert parent.description == "why" and parent.max_conflicts == 3
    assert [s.name for s in parent.walk()] == ["P", "C"]
    assert repr(parent) == "Step(P: goal need is 0)"


def test_a_step_without_description_shows_none_in_the_tree():
    step = leaf("S")
    tree = render_tree(Process("proc", "need", (step,)), {"m_a": PrimitiveSpec("m_a", "Result", "move",
                                                                             motor=True)})
    assert "S  goal s_amp is 0.5\n" in tree + "\n"
    assert "(" not in tree.splitlines()[1]


def test_the_default_hooks_keep_the_goal_and_composition_and_adapt_nothing():
    step = leaf()
    goal = Condition("s_amp", Amplitude(0.25))
    assert step.begin(goal, {}) is goal
    assert step.compose(goal, {}) == step.anticipations
    assert step.adapt(goal, step.anticipations[0], {}) is None


def test_a_negative_max_conflicts_is_rejected_naming_the_step():
    with pytest.raises(ValueError, match=r"step S: max_conflicts must be >= 0, got -1"):
        Step("S", goal=Condition("need", 0.0), max_conflicts=-1)
    assert Step("S", goal=Condition("need", 0.0), max_conflicts=0).max_conflicts == 0


def test_two_children_for_one_source_are_rejected():
    with pytest.raises(ValueError, match=r"step P: two children have goal source 's_amp'"):
        Step("P", goal=Condition("need", 0.0), anticipations=(Condition("s_amp", Amplitude(0.5)),),
             children=(leaf("C1"), leaf("C2")))


def test_a_child_that_no_anticipation_names_is_rejected_naming_the_anticipations():
    with pytest.raises(ValueError, match=r"step P: child C realises 's_vec', which no anticipation "
                                         r"names \(anticipations: \['m_a', 's_amp'\]\)"):
        Step("P", goal=Condition("need", 0.0),
             anticipations=(Condition("s_amp", ANYTHING), Condition("m_a", Result(1))),
             children=(leaf("C", "s_vec"),))
