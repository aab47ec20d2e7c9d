"""validate checks a config as its episodes run it: with the sweep's ticks, not the one tick of
its probe, so a fault at tick 20 of a 60-tick sweep runs and one after the last tick is refused."""

from __future__ import annotations

import json

from helpers import cli, one_line


def _sweep(tmp_path, tick: int):
    path = tmp_path / "c.json"
    path.write_text(json.dumps({"mujoco": {"faults": [["push", tick]]}}))
    out = tmp_path / "v"
    res = cli("validate", "--bodies", "mujoco", "--ticks", "60", "--seeds", "0", "--workers",
              "1", "--config", str(path), "--out", str(out), "--quiet")
    return res, out


def test_a_fault_within_the_sweeps_ticks_runs(tmp_path):
    res, out = _sweep(tmp_path, 20)
    assert res.returncode in (0, 1), res.stderr  # the criteria decide, not the config
    rows = (out / "episodes.csv").read_text().splitlines()
    assert len(rows) == 2 and rows[1].startswith("mujoco,default,0,ok,,60,"), rows


def test_a_fault_after_the_sweeps_last_tick_is_refused(tmp_path):
    res, out = _sweep(tmp_path, 60)
    assert res.returncode == 2, res.stderr
    assert "fault push@60 comes after the run's last tick (59)" in one_line(res)
    assert not out.exists()
