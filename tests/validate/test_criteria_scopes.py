"""Criteria narrowed by name, criteria on steps, and a misspelt metric's nearest valid name."""

from __future__ import annotations

import math

import pytest

from embodied_pet.errors import ConfigError
from embodied_pet.validate import validate
from embodied_pet.validate.criteria import DEFAULT_CRITERIA, Criterion, broken, load_criteria

ROW = {"hunger.efficiency": 0.5, "play.efficiency": 0.0, "hunger.activations": 3,
       "play.activations": 3, "hunger.max": 0.8, "longest_idle": 10}


def test_a_named_metric_narrows_the_wildcard_for_that_metric_alone():
    assert [m for _, m, _ in broken(DEFAULT_CRITERIA, "grid", "open", ROW)] == ["play.efficiency"]
    narrowed = (*DEFAULT_CRITERIA, Criterion("play.efficiency", ">=", 0.0))
    assert broken(narrowed, "grid", "open", ROW) == []
    both_zero = {**ROW, "hunger.efficiency": 0.0}
    assert [m for _, m, _ in broken(narrowed, "grid", "open", both_zero)] == ["hunger.efficiency"]


def test_a_criteria_file_narrows_one_metric_without_replace(tmp_path):
    path = tmp_path / "c.toml"
    path.write_text('[grid]\n"play.efficiency" = ">= 0"\n')
    chosen = load_criteria(path, ["grid"], {"grid": ("open",)})
    assert broken(chosen, "grid", "open", ROW) == []
    assert broken(chosen, "mujoco", "default", ROW)  # only the grid's was narrowed


def test_step_criteria_judge_each_episodes_steps_and_name_the_episode(tmp_path):
    path = tmp_path / "c.toml"
    path.write_text('[all]\n"S0.success_rate" = ">= 2"\n"S3.reach_rate" = ">= 0"\n')
    report = validate(bodies=("grid",), seeds=range(1), ticks=300, workers=1, criteria=path)
    assert not report.passed
    (failure,) = report.failures
    assert failure.criterion.metric == "S0.success_rate"
    (name, metric, value), = failure.episodes
    assert name == "grid-open-seed0" and metric == "S0.success_rate" and 0 <= value <= 1


def test_a_misspelt_metric_is_refused_naming_the_nearest_and_every_valid_one(tmp_path):
    path = tmp_path / "c.toml"
    path.write_text('[all]\n"S3.reach_rat" = ">= 0"\n')
    with pytest.raises(ConfigError) as err:
        validate(bodies=("grid",), seeds=range(1), ticks=50, workers=1, criteria=path)
    text = str(err.value)
    assert "did you mean 'S3.reach_rate'?" in text
    assert all(n in text for n in ("'play.efficiency'", "'S0.success_rate'", "'longest_idle'"))


def test_a_step_that_never_finished_has_nan_which_breaks_its_criterion():
    row = {**ROW, "S9.success_rate": math.nan}
    assert broken((Criterion("S9.success_rate", ">=", 0.0),), "grid", "open", row)


def test_a_named_metric_does_not_override_a_wildcard_of_a_narrower_scope():
    criteria = (Criterion("play.efficiency", ">=", 0.0),
                Criterion("*.efficiency", ">", 0.5, "grid", "open"))
    row = {**ROW, "hunger.efficiency": 0.6, "play.efficiency": 0.2}
    assert [m for _, m, _ in broken(criteria, "grid", "open", row)] == ["play.efficiency"]
    assert broken(criteria, "mujoco", "default", row) == []
