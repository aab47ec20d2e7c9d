"""The arbiter: hysteresis thresholds and the binary prioritising policy, at their edges."""

import pytest

from embodied_pet.core.arbiter import Arbiter, TriggerPolicy, paper_policies
from embodied_pet.core.trace import Trace


def arbiter(play_off=None):
    return Arbiter(paper_policies(play_off), Trace())


def test_hunger_triggers_strictly_above_0_7():
    a = arbiter()
    assert a.update({"hunger": 0.7, "play": 0.0}) is None
    assert a.update({"hunger": 0.7000001, "play": 0.0}) == "hunger"


def test_hunger_stays_on_inside_the_hysteresis_band_and_switches_off_at_0():
    a = arbiter()
    a.update({"hunger": 0.75, "play": 0.0})
    for level in (0.6, 0.3, 0.1, 0.0001):
        assert a.update({"hunger": level, "play": 0.0}) == "hunger"
    assert a.update({"hunger": 0.0, "play": 0.0}) is None


def test_hunger_below_0_2_yields_to_play_when_play_triggers():
    a = arbiter()
    a.update({"hunger": 0.75, "play": 0.0})
    assert a.update({"hunger": 0.2, "play": 0.9}) == "hunger"  # not below 0.2 yet
    assert a.update({"hunger": 0.19, "play": 0.8}) == "hunger"  # play not above 0.8
    assert a.update({"hunger": 0.19, "play": 0.81}) == "play"
    off = a.trace.of_kind("process_off")[-1]
    assert off["process"] == "hunger" and off["reason"] == "yielded"


def test_play_needs_hunger_below_0_2_to_trigger():
    a = arbiter()
    assert a.update({"hunger": 0.2, "play": 0.95}) is None
    assert a.update({"hunger": 0.199, "play": 0.95}) == "play"


def test_hunger_preempts_play():
    a = arbiter()
    a.update({"hunger": 0.1, "play": 0.9})
    assert a.update({"hunger": 0.69, "play": 0.0}) == "play"
    assert a.update({"hunger": 0.71, "play": 0.0}) == "hunger"
    assert a.trace.of_kind("process_off")[-1]["reason"] == "preempted"


def test_by_default_play_runs_until_hunger_preempts_it():
    a = arbiter()
    a.update({"hunger": 0.1, "play": 0.9})
    assert a.update({"hunger": 0.5, "play": 0.0}) == "play"


def test_a_play_off_level_switches_play_off_and_can_leave_nothing_to_trigger():
    a = arbiter(play_off=0.0)
    a.update({"hunger": 0.1, "play": 0.9})
    assert a.update({"hunger": 0.3, "play": 0.0}) is None
    # hunger parked between 0.2 and 0.7: neither process can trigger, whatever play does
    assert a.update({"hunger": 0.3, "play": 1.0}) is None


def test_at_most_one_process_is_active_whatever_the_needs():
    a = arbiter()
    levels = [i / 20 for i in range(21)]
    for h in levels:
        for p in levels:
            active = a.update({"hunger": h, "play": p})
            assert active in (None, "hunger", "play")


def test_threshold_crossings_are_traced_with_their_direction():
    a = arbiter()
    a.update({"hunger": 0.65, "play": 0.0})
    a.update({"hunger": 0.75, "play": 0.0})
    crossing = a.trace.of_kind("threshold")[0]
    assert crossing["need"] == "hunger" and crossing["threshold"] == 0.7
    assert crossing["direction"] == "up"


@pytest.mark.parametrize("field,value", [("on_above", 1.2), ("off_at", -0.1), ("yields_below", 2.0)])
def test_levels_outside_0_1_are_rejected(field, value):
    kwargs = {"process": "x", "need": "x", "on_above": 0.5, field: value}
    with pytest.raises(ValueError, match=field):
        TriggerPolicy(**kwargs)


def test_an_on_level_below_the_off_level_is_rejected():
    with pytest.raises(ValueError, match="on_above"):
        TriggerPolicy("x", "x", on_above=0.2, off_at=0.5)
