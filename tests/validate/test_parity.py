"""The parity table: attempts, preemptions apart from misses, too few attempts, and its gate."""

from __future__ import annotations

import math

import pytest

from embodied_pet.validate import validate

from helpers import cli


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    out = tmp_path_factory.mktemp("parity") / "v"
    return validate(bodies=("grid", "mujoco"), seeds=range(1), ticks=300, workers=2,
                    criteria=(), parity_margin=0.0, parity="fail", out=out), out


def test_a_rate_counts_the_attempts_that_ran_their_course(sweep):
    report, _ = sweep
    for row in report.steps:
        preempted = sum(row[k] for k in row if k.startswith("preempted."))
        assert preempted == row["preempted"]
        done, entered = row["done"], row["entered"] - row["preempted"]
        assert math.isnan(row["reach_rate"]) if not entered else \
            row["reach_rate"] == pytest.approx(done / entered)
    for row in report.parity():
        for body in ("grid", "mujoco"):
            attempts = row[f"{body}.attempts"]
            assert isinstance(attempts, int)
            if attempts < report.min_attempts:
                assert math.isnan(row[f"{body}.reach"]) and math.isnan(row[f"{body}.success"])


def test_the_report_says_too_few_attempts_instead_of_a_rate(sweep):
    report, out = sweep
    few = [r for r in report.parity()
           if 0 < r["grid.attempts"] < report.min_attempts
           or 0 < r["mujoco.attempts"] < report.min_attempts]
    text = (out / "report.md").read_text()
    assert ("too few attempts" in text) == bool(few)
    assert "grid attempts" in text and "mujoco preempted" in text


def test_the_parity_gate_fails_a_sweep_with_a_flagged_step(sweep):
    report, _ = sweep
    assert report.parity_gaps, "margin 0: two bodies never agree to the last digit"
    assert not report.passed and not report.failures  # no criterion broke: the gate did
    assert "steps short of parity" in report.summary()


def test_the_gate_is_opt_in_and_its_value_is_checked(tmp_path):
    report = validate(bodies=("grid", "mujoco"), seeds=range(1), ticks=100, workers=2,
                      criteria=(), parity_margin=0.0)
    assert report.parity_gaps and report.passed
    res = cli("validate", "--parity", "strict", "--seeds", "0", "--ticks", "5", "--out",
              str(tmp_path / "v"))
    assert res.returncode == 2 and "--parity must be one of ['report', 'fail']" in res.stderr
