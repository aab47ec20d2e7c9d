"""Typed outcomes reject invalid values; conditions match as the paper reads them."""

import math

import pytest

from embodied_pet.core.conditions import ANYTHING, Condition, Matches, Tolerance, value_matches
from embodied_pet.core.outcomes import Amplitude, Change, Result, Vector, change_of


@pytest.mark.parametrize("bad", [-0.01, 0.5000001, math.nan, 1.0])
def test_amplitude_rejects_values_outside_0_to_half(bad):
    with pytest.raises(ValueError, match="Amplitude"):
        Amplitude(bad)


@pytest.mark.parametrize("bad", [2, -2, 0.5, True])
def test_change_accepts_only_minus_one_zero_one(bad):
    with pytest.raises(ValueError, match="Change"):
        Change(bad)


@pytest.mark.parametrize("bad", [2, -1, True])
def test_result_accepts_only_zero_or_one(bad):
    with pytest.raises(ValueError, match="Result"):
        Result(bad)


def test_vector_rejects_non_finite_components():
    with pytest.raises(ValueError, match="finite"):
        Vector(math.inf, 0.0)


def test_change_of_has_a_dead_band():
    assert change_of(0.1) == Change(1)
    assert change_of(-0.1) == Change(-1)
    assert change_of(1e-12) == Change(0)


def test_anything_accepts_every_outcome():
    tol = Tolerance()
    for observed in (Amplitude(0.1), Change(-1), Result(0), Vector(3, 4), 0.7):
        assert value_matches(ANYTHING, observed, tol)


def test_vectors_match_within_the_heading_tolerance_only():
    tol = Tolerance(heading_deg=30)
    assert value_matches(Vector(1, 0), Vector(10, 5), tol)  # 26.6 degrees
    assert not value_matches(Vector(1, 0), Vector(1, 1), tol)  # 45 degrees
    assert not value_matches(Vector(1, 0), Vector(0, 0), tol)


def test_amplitude_and_need_levels_match_within_the_level_tolerance():
    tol = Tolerance(level=1e-6)
    assert value_matches(Amplitude(0.5), Amplitude(0.4999995), tol)
    assert not value_matches(Amplitude(0.5), Amplitude(0.49), tol)
    assert value_matches(0.0, 0.0, tol)
    assert not value_matches(0.0, 0.05, tol)


def test_outcomes_of_another_kind_never_match():
    tol = Tolerance()
    assert not value_matches(Result(1), Change(1), tol)
    assert not value_matches(Change(1), Change(0), tol)


def test_unresolved_matches_cannot_be_compared():
    with pytest.raises(ValueError, match="resolved"):
        value_matches(Matches("p7"), Vector(1, 0), Tolerance())


def test_condition_describes_itself_in_the_papers_words():
    assert Condition("p8", Matches("p7")).describe() == "p8 is matches(p7)"
    assert Condition("p1", Amplitude(0.5)).describe() == "p1 is 0.5"


@pytest.mark.parametrize("deg", [0, 90, -5])
def test_tolerance_rejects_heading_outside_0_90(deg):
    with pytest.raises(ValueError, match="heading"):
        Tolerance(heading_deg=deg)
