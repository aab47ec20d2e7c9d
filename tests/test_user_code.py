"""The user's own code fails as theirs (exit 4, one line naming the library, the step, the
exception and its file:line); bad values are refused before any work; --debug changes only what
is printed; a failure to print is not a failed run."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from embodied_pet.errors import EXIT_BAD_INPUT, EXIT_USER_CODE

from helpers import cli, one_line

LIBS = Path(__file__).parent / "validate" / "libs"
GRID = ("run", "--body", "grid", "--quiet", "--no-video", "--no-rerun", "--no-figures")
BRITTLE = LIBS / "raises_later.py"


def _raise_line() -> int:
    """The line of raises_later.py where its step raises."""
    return next(i for i, line in enumerate(BRITTLE.read_text().splitlines(), 1)
                if "raise self.error" in line)


@pytest.mark.parametrize("command", [GRID, ("run", "--body", "grid", "--quiet", "--no-video",
                                            "--no-rerun", "--keep-failed"),
                                     ("compare", "--quiet")])
def test_a_step_that_raises_is_the_librarys_error_exit_4(tmp_path, command):
    out = tmp_path / "run"
    res = cli(*command, "--library", str(BRITTLE), "--ticks", "100", "--out", str(out))
    assert res.returncode == EXIT_USER_CODE, res.stderr
    line = one_line(res)
    where = f"raises_later.py:{_raise_line()}"
    assert f"library '{BRITTLE}:LIBRARY': step LOOK raised RuntimeError: brittle step broke" \
        in line and where in line and "a bug in embodied-pet" not in line and "--debug" in line
    assert not out.exists()


@pytest.mark.parametrize("attr,says", [
    ("EXITS", "step LOOK called sys.exit(0)"),
    ("INTERRUPTS", "step LOOK raised KeyboardInterrupt"),
])
def test_a_step_that_exits_or_fakes_ctrl_c_is_neither_success_nor_a_signal(tmp_path, attr, says):
    res = cli(*GRID, "--library", f"{BRITTLE}:{attr}", "--ticks", "100", "--out",
              str(tmp_path / "run"))
    assert res.returncode == EXIT_USER_CODE, res.stderr
    line = one_line(res)
    assert says in line and f"raises_later.py:{_raise_line()}" in line
    assert "interrupted" not in line and not (tmp_path / "run").exists()


@pytest.mark.parametrize("command", [GRID + ("--ticks", "5"), ("explain",),
                                     ("validate", "--bodies", "grid", "--ticks", "5", "--seeds",
                                      "0", "--workers", "1")])
def test_a_library_that_exits_at_import_is_refused_exit_2(tmp_path, command):
    lib = tmp_path / "quits.py"
    lib.write_text("import sys\n\nsys.exit(0)\n")
    out = ("--out", str(tmp_path / "out")) if command[0] != "explain" else ()
    res = cli(*command, "--library", str(lib), *out)
    assert res.returncode == EXIT_BAD_INPUT
    assert "importing" in one_line(res) and "called sys.exit(0) (quits.py:3)" in one_line(res)
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("command", [GRID + ("--ticks", "5"), ("explain",),
                                     ("validate", "--bodies", "grid", "--ticks", "5", "--seeds",
                                      "0", "--workers", "1"), ("compare", "--ticks", "5")])
def test_an_empty_library_name_is_refused_not_the_default(tmp_path, command):
    out = ("--out", str(tmp_path / "out")) if command[0] != "explain" else ()
    res = cli(*command, "--library", "", *out)
    assert res.returncode == EXIT_BAD_INPUT and "--library '' names nothing" in one_line(res)
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("lib,code", [("syntax", EXIT_BAD_INPUT), ("brittle", EXIT_USER_CODE)])
def test_debug_adds_the_traceback_and_keeps_the_exit_code(tmp_path, lib, code):
    path = BRITTLE if lib == "brittle" else tmp_path / "broken.py"
    if lib == "syntax":
        path.write_text("def (:\n")
    args = (*GRID, "--library", str(path), "--ticks", "100", "--out", str(tmp_path / "run"))
    plain, debug = cli(*args), cli(*args, "--debug")
    assert plain.returncode == debug.returncode == code
    assert "Traceback (most recent call last)" in debug.stderr
    assert debug.stderr.strip().splitlines()[-1] == one_line(plain)


# -- values the body cannot honour are refused, never capped or rounded ----------------------

@pytest.mark.parametrize("fields,says", [
    ({"mujoco": {"ball_reach": 1e6}}, "mujoco.ball_reach must be a number in (0, 2], got 1000000.0"),
    ({"mujoco": {"odor_length": 1e-9}}, "mujoco.odor_length must be a number in [0.01, 100]"),
    ({"mujoco": {"tick_seconds": 0.015}}, "whole number of control periods"),
    ({"mujoco": {"controller": {"cruise_speed": 1000}}},
     "mujoco.controller.cruise_speed (1000 m/s) exceeds the drive actuator's range, 0.6 m/s"),
    ({"mujoco": {"controller": {"max_turn_rate": 50}}}, "exceeds the turn actuator's range"),
])
def test_a_config_value_the_body_cannot_honour_exits_2(tmp_path, fields, says):
    path = tmp_path / "c.json"
    path.write_text(json.dumps(fields))
    res = cli("run", "--config", str(path), "--ticks", "2", "--no-video", "--no-rerun",
              "--no-figures", "--quiet", "--out", str(tmp_path / "run"))
    assert res.returncode == EXIT_BAD_INPUT and says in one_line(res)
    assert not (tmp_path / "run").exists()


def test_a_seed_of_thousands_of_digits_is_one_line(tmp_path):
    path = tmp_path / "c.json"
    path.write_text('{"seed": ' + "9" * 5000 + "}")
    res = cli(*GRID, "--config", str(path), "--ticks", "2", "--out", str(tmp_path / "run"))
    assert res.returncode == EXIT_BAD_INPUT and "holds a number no field can take" in one_line(res)


def test_a_tick_length_that_is_whole_control_periods_runs_as_recorded(tmp_path):
    path = tmp_path / "c.json"
    path.write_text(json.dumps({"mujoco": {"tick_seconds": 0.26}}))
    out = tmp_path / "run"
    res = cli("run", "--config", str(path), "--ticks", "3", "--no-video", "--no-rerun",
              "--no-figures", "--quiet", "--out", str(out))
    assert res.returncode == 0, res.stderr
    rows = (out / "episode.csv").read_text().splitlines()
    header = rows[0].split(",")
    times = [float(r.split(",")[header.index("time")]) for r in rows[1:]]
    assert times == pytest.approx([0.26, 0.52, 0.78])


def test_cli_faults_are_added_to_the_configs(tmp_path):
    path = tmp_path / "c.json"
    path.write_text(json.dumps({"mujoco": {"faults": [["push", 3]]}}))
    out = tmp_path / "run"
    res = cli("run", "--config", str(path), "--fault", "dock_off@2", "--fault", "push@3",
              "--ticks", "5", "--no-video", "--no-rerun",
              "--no-figures", "--quiet", "--out", str(out))
    assert res.returncode == 0, res.stderr
    faults = [(e["tick"], e["fault"]) for e in map(json.loads, (out / "trace.jsonl").open())
              if e["kind"] == "fault"]
    assert faults == [(2, "dock_off"), (3, "push")]  # merged, the same fault once


# -- printing ----------------------------------------------------------------------------------

def test_a_failure_to_print_is_not_a_failed_run(tmp_path):
    out = tmp_path / "run"
    with open("/dev/full", "w") as full:
        res = subprocess.run([sys.executable, "-m", "embodied_pet", *GRID, "--ticks", "30",
                              "--out", str(out)], stdout=full, stderr=subprocess.PIPE, text=True,
                             check=False)
    assert res.returncode == 0
    line = one_line(res)
    assert "could not write to standard output" in line and "No space left on device" in line
    assert len((out / "episode.csv").read_text().splitlines()) == 31
