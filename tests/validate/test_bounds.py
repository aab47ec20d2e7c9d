"""A sweep's bounds are checked before any work: each seed and a range's ends in [0, MAX_SEED],
at most MAX_EPISODES episodes (a range is never expanded to be counted), --ticks as ``run``
bounds it; the same body named twice runs once."""

from __future__ import annotations

import pytest

from embodied_pet import config
from embodied_pet.config import MAX_SEED, MAX_TICKS
from embodied_pet.errors import ConfigError
from embodied_pet.validate import MAX_EPISODES, parse_seeds, validate
from embodied_pet.validate.jobs import make_jobs

from helpers import cli, one_line

SWEEP = ("validate", "--bodies", "grid", "--workers", "1", "--quiet")


@pytest.mark.parametrize("args,says", [
    (["--seeds", "0-99999999999", "--ticks", "50"],
     f"seed 99999999999 is out of bounds: seeds must be in [0, {MAX_SEED:,}]"),
    (["--seeds", "4294967296,0", "--ticks", "50"], "seed 4294967296 is out of bounds"),
    (["--seeds", "0-4294967295", "--ticks", "50"],
     f"names 4,294,967,296 seeds; a sweep runs at most {MAX_EPISODES:,} episodes"),
    (["--seeds", "9" * 5000, "--ticks", "50"], "(5000 digits) is out of bounds"),
    (["--seeds", "0", "--ticks", str(2 * MAX_TICKS)],
     f"--ticks must be an integer in [1, {MAX_TICKS:,}], got {2 * MAX_TICKS}"),
    (["--seeds", "0", "--ticks", "0"], f"--ticks must be an integer in [1, {MAX_TICKS:,}]"),
])
def test_out_of_bounds_exits_2_before_any_work(tmp_path, args, says):
    out = tmp_path / "v"
    res = cli(*SWEEP, *args, "--out", str(out), timeout=60)
    assert res.returncode == 2, res.stderr
    assert says in one_line(res)
    assert not out.exists()


def test_run_refuses_the_same_ticks_with_the_same_words(tmp_path):
    res = cli("run", "--body", "grid", "--ticks", str(MAX_TICKS + 1), "--quiet", "--no-video",
              "--no-rerun", "--out", str(tmp_path / "run"))
    assert res.returncode == 2 and f"ticks must be an integer in [1, {MAX_TICKS:,}], got " \
        f"{MAX_TICKS + 1}" in one_line(res)


def test_seed_bounds_are_inclusive_and_counted_without_duplicates():
    assert parse_seeds(f"{MAX_SEED}") == [MAX_SEED]
    assert parse_seeds(f"{MAX_SEED - 1}-{MAX_SEED}") == [MAX_SEED - 1, MAX_SEED]
    assert len(parse_seeds(f"0-{MAX_EPISODES - 1},5-10")) == MAX_EPISODES  # overlaps count once
    with pytest.raises(ConfigError, match=f"names {MAX_EPISODES + 1:,} seeds"):
        parse_seeds(f"0-{MAX_EPISODES - 1},{MAX_EPISODES}")


@pytest.mark.parametrize("seeds,says", [
    ([2**64], "--seeds: a seed must be an integer in [0, 4,294,967,295], got 18446744073709551616"),
    ([-1], "got -1"),
    ([0.5], "got 0.5"),
    (range(10**12), f"more than {MAX_EPISODES:,} seeds"),  # not expanded
])
def test_validate_refuses_seeds_out_of_bounds(seeds, says):
    with pytest.raises(ConfigError) as err:
        validate(bodies=("grid",), seeds=seeds, ticks=5, workers=1)
    assert says in str(err.value)


def test_a_sweep_of_too_many_episodes_is_refused_before_its_jobs_are_made():
    seeds = range(MAX_EPISODES // 2 + 1)
    with pytest.raises(ConfigError, match=f"it may have at most {MAX_EPISODES:,}"):
        make_jobs(config.defaults(), ["grid"], ["open", "wall"], seeds, 5)


def test_a_body_named_twice_runs_once():
    report = validate(bodies=("grid", "grid"), seeds=[0, 0], ticks=20, workers=1)
    assert [(j.body, j.seed) for j in report.jobs] == [("grid", 0)]
