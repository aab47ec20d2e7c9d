"""Trigger policies (section III: hysteresis thresholds, binary prioritising policy) as configuration:
the levels they accept, the errors that name a bad one, and their strict inequalities."""

import pytest

from embodied_pet.core.arbiter import Arbiter, TriggerPolicy, paper_policies
from embodied_pet.core.trace import Trace


def test_the_papers_policies_have_its_thresholds():
    hunger, play = paper_policies()
    assert (hunger.process, hunger.need, hunger.on_above, hunger.off_at, hunger.yields_below) == \
        ("hunger", "hunger", 0.7, 0.0, 0.2)
    assert (play.process, play.need, play.on_above, play.off_at) == ("play", "play", 0.8, None)
    assert dict(play.requires_below) == {"hunger": 0.2}
    assert paper_policies(0.0)[1].off_at == 0.0


def test_levels_at_the_ends_of_0_1_are_accepted():
    policy = TriggerPolicy("x", "x", on_above=1.0, off_at=0.0, requires_below={"y": 1.0},
                           yields_below=0.0)
    assert policy.on_above == 1.0


def test_an_empty_hysteresis_band_is_rejected_but_a_single_level_is_not():
    assert TriggerPolicy("x", "x", on_above=0.5, off_at=0.5).off_at == 0.5
    with pytest.raises(ValueError, match=r"arbiter.x.on_above \(0.2\) must not be below "
                                         r"arbiter.x.off_at \(0.5\): the hysteresis band would be empty"):
        TriggerPolicy("x", "x", on_above=0.2, off_at=0.5)


@pytest.mark.parametrize("field,value", [("on_above", 1.5), ("off_at", -0.5), ("yields_below", 1.01)])
def test_a_level_outside_0_1_is_rejected_naming_the_process_the_field_and_the_value(field, value):
    with pytest.raises(ValueError, match=rf"arbiter.hunger.{field} must be in \[0, 1\], got {value}"):
        TriggerPolicy(**{"process": "hunger", "need": "hunger", "on_above": 0.5, field: value})


def test_a_required_level_outside_0_1_is_rejected_naming_the_need():
    with pytest.raises(ValueError, match=r"arbiter.play.requires_below.hunger must be in \[0, 1\], "
                                         r"got 1.5"):
        TriggerPolicy("play", "play", on_above=0.8, requires_below={"hunger": 1.5})


def test_two_policies_for_one_process_are_rejected():
    policy = TriggerPolicy("x", "x", on_above=0.5)
    with pytest.raises(ValueError, match=r"arbiter: process names must be unique, got \['x', 'x'\]"):
        Arbiter([policy, policy])


def test_an_active_process_yields_only_strictly_below_its_level():
    first = TriggerPolicy("a", "a", on_above=0.7, off_at=0.0, yields_below=0.2)
    other = TriggerPolicy("b", "b", on_above=0.8)
    arbiter = Arbiter([first, other], Trace())
    arbiter.update({"a": 0.9, "b": 0.0})
    assert arbiter.update({"a": 0.2, "b": 0.9}) == "a"
    assert arbiter.update({"a": 0.19, "b": 0.9}) == "b"


def test_the_arbiter_lists_every_level_it_watches():
    a = Arbiter(paper_policies())
    assert a.thresholds == [("hunger", 0.0), ("hunger", 0.2), ("hunger", 0.7), ("play", 0.8)]
    assert a.active_process is None
