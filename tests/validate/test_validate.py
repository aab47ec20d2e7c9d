"""``embodied-pet validate``: rows that agree with ``run``, identical for any worker count and on
Ray, criteria and exit codes, failed episodes as rows, Ctrl-C leaving nothing."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from embodied_pet import config, metrics
from embodied_pet.skills import pet
from embodied_pet.validate import parse_seeds, validate
from embodied_pet.validate.backends import run_jobs
from embodied_pet.validate.jobs import make_jobs

from helpers import cli, one_line

LIBS = Path(__file__).parent / "libs"
EXAMPLE = Path(__file__).parents[2] / "examples" / "explorer.py"
CSVS = ("episodes.csv", "steps.csv", "anticipations.csv")


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    """Grid and MuJoCo, seeds 0-1, 300 ticks, two workers: the report and its folder."""
    out = tmp_path_factory.mktemp("sweep") / "validation"
    report = validate(bodies=("grid", "mujoco"), seeds=range(2), ticks=300, workers=2, out=out)
    return report, out


def test_a_sweep_writes_every_file(sweep):
    report, out = sweep
    names = {p.name for p in out.iterdir()}
    assert {"episodes.csv", "steps.csv", "anticipations.csv", "timings.csv", "report.md",
            "report.html", "figures"} <= names
    html = (out / "report.html").read_text()
    assert "data:image/png;base64," in html and "<script" not in html
    assert "src='figures/" not in html and 'href="' not in html  # self-contained
    assert len(report.episodes) == 4 and [e["body"] for e in report.episodes] == [
        "grid", "grid", "mujoco", "mujoco"]
    assert "Parity of steps across bodies" in (out / "report.md").read_text()


@pytest.mark.parametrize("body", ["grid", "mujoco"])
def test_a_validate_row_agrees_with_a_run_of_the_same_episode(sweep, tmp_path, body):
    """Recomputed from the run folder's episode.csv, trace.jsonl and config.json."""
    report, _ = sweep
    run = tmp_path / "run"
    res = cli("run", "--body", body, "--seed", "1", "--ticks", "300", "--out", str(run),
              "--no-video", "--no-rerun", "--no-figures", "--quiet")
    assert res.returncode == 0, res.stderr
    again = metrics.from_run_folder(run, metrics.processes_of(pet.LIBRARY))
    index = next(i for i, j in enumerate(report.jobs) if j.body == body and j.seed == 1)
    row = {k: v for k, v in report.episodes[index].items()
           if k not in ("body", "room", "seed", "status", "error")}
    assert row == again["episode"]
    steps = [{k: v for k, v in s.items() if k not in ("body", "room", "seed")}
             for s in report.steps if s["body"] == body and s["seed"] == 1]
    assert str(steps) == str(again["steps"])  # str: NaN == NaN
    antic = [{k: v for k, v in a.items() if k not in ("body", "room", "seed")}
             for a in report.anticipations if a["body"] == body and a["seed"] == 1]
    assert antic == again["anticipations"]


@pytest.mark.slow
def test_one_worker_two_workers_and_ray_write_identical_csvs(sweep, tmp_path):
    _, out = sweep
    one = tmp_path / "one"
    validate(bodies=("grid", "mujoco"), seeds=range(2), ticks=300, workers=1, out=one)
    for name in CSVS:
        assert (one / name).read_bytes() == (out / name).read_bytes(), name
    pytest.importorskip("ray", reason="Ray is the optional extra: pip install -e '.[ray]'")
    ray_out = tmp_path / "ray"
    validate(bodies=("grid", "mujoco"), seeds=range(2), ticks=300, workers=2, backend="ray",
             out=ray_out)
    for name in CSVS:
        assert (ray_out / name).read_bytes() == (out / name).read_bytes(), name


def test_step_success_counts_attempts_not_maintenance_runs(sweep):
    report, _ = sweep
    s4 = [s for s in report.steps if s["body"] == "grid" and s["step"] == "S4"]
    assert all(s["maintenance"] > s["entered"] > 0 for s in s4)
    assert all(s["done"] + s["failed"] + s["preempted"] <= s["entered"] for s in s4)
    s0 = [s for s in report.steps if s["body"] == "grid" and s["step"] == "S0"]
    assert sum(s["done"] for s in s0) > 0, "S0 reaches hunger 0 as the arbiter satisfies it"


def test_a_criterion_that_cannot_hold_exits_1_naming_it_and_the_episodes(tmp_path):
    crit = tmp_path / "criteria.toml"
    crit.write_text('[grid]\n"play.efficiency" = ">= 1.5"\n')
    out = tmp_path / "v"
    res = cli("validate", "--bodies", "grid", "--seeds", "0-1", "--ticks", "200",
              "--criteria", str(crit), "--out", str(out), "--quiet")
    assert res.returncode == 1, res.stderr
    assert "play.efficiency >= 1.5 [grid] fails on grid-open-seed0" in res.stdout
    assert "grid-open-seed1" in res.stdout
    assert (out / "report.html").exists()


def test_a_narrower_scope_replaces_a_criterion(tmp_path):
    crit = tmp_path / "criteria.toml"
    crit.write_text('replace = true\n[all]\n"hunger.max" = "<= 0.01"\n'
                    '[grid.rooms.open]\n"hunger.max" = "<= 1"\n')
    report = validate(bodies=("grid",), seeds=[0], ticks=200, criteria=crit)
    assert report.passed and [c.text for c in report.criteria] == ["hunger.max <= 0.01",
                                                                    "hunger.max <= 1"]


@pytest.mark.parametrize("args,says", [
    (["--criteria", "{bad}"], "not valid TOML"),
    (["--criteria", "{rule}"], "must be a comparison and a number"),
    (["--criteria", "{typo}"], "criteria name metrics ['play.efficiensy']"),
    (["--library", "no_such_module:LIBRARY"], "no module named 'no_such_module'"),
    (["--library", "embodied_pet.skills.pet:NOPE"], "has no attribute 'NOPE'"),
    (["--library", str(LIBS / "needs_a_nose.py")],
     "needs primitive p10 (Wet nose), which the grid body does not provide"),
    (["--bodies", "hovercraft"], "unknown body 'hovercraft'"),
    (["--rooms", "attic"], "has a room 'attic'"),
    (["--seeds", "5-2"], "is empty"),
    (["--workers", "0"], "--workers must be an integer >= 1"),
])
def test_bad_input_exits_2_with_one_line_and_no_folder(tmp_path, args, says):
    files = {"{bad}": "[all\n", "{rule}": '[all]\n"play.efficiency" = "at least half"\n',
             "{typo}": '[all]\n"play.efficiensy" = ">= 0.5"\n'}
    for i, a in enumerate(args):
        if a in files:
            (tmp_path / "c.toml").write_text(files[a])
            args[i] = str(tmp_path / "c.toml")
    out = tmp_path / "v"
    res = cli("validate", "--bodies", "grid", "--seeds", "0", "--ticks", "50", "--out", str(out),
              *args)  # not --quiet: no progress bar may come before the error
    assert res.returncode == 2, res.stderr
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and says in lines[0] and "Traceback" not in res.stderr
    assert not out.exists() and not list(tmp_path.glob(".v.*"))


def test_an_episode_that_raises_is_a_failed_row_and_the_sweep_exits_1(tmp_path):
    out = tmp_path / "v"
    lib = LIBS / "raises_later.py"
    res = cli("validate", "--library", str(lib), "--bodies", "grid",
              "--seeds", "0-2", "--ticks", "100", "--out", str(out), "--quiet")
    assert res.returncode == 1, res.stderr
    episodes = (out / "episodes.csv").read_text().splitlines()
    named = f",error,library '{lib}:LIBRARY': step LOOK raised RuntimeError: brittle step broke"
    assert len(episodes) == 4 and all(named in line and f"({lib.name}:{_line(lib, 'raise ')})"
                                      in line for line in episodes[1:]), episodes
    assert "episode runs == 1 [all] fails on grid-open-seed0" in res.stdout


@pytest.mark.parametrize("attr,says", [
    ("EXITS", "step LOOK called sys.exit(0)"),
    ("INTERRUPTS", "step LOOK raised KeyboardInterrupt"),
])
@pytest.mark.parametrize("workers", ["1", "2"])
def test_a_step_that_exits_or_raises_keyboardinterrupt_is_a_failed_row(tmp_path, attr, says,
                                                                       workers):
    """Neither a success (exit 0, no report) nor a Ctrl-C (exit 130): the sweep goes on."""
    out = tmp_path / "v"
    lib = LIBS / "raises_later.py"
    res = cli("validate", "--library", f"{lib}:{attr}", "--bodies", "grid", "--seeds", "0-1",
              "--ticks", "100", "--workers", workers, "--out", str(out), "--quiet")
    assert res.returncode == 1, res.stderr
    episodes = (out / "episodes.csv").read_text().splitlines()
    line = f"({lib.name}:{_line(lib, 'raise ')})"
    assert len(episodes) == 3 and all(says in e and line in e for e in episodes[1:]), episodes
    assert "episode runs == 1 [all] fails on grid-open-seed0" in res.stdout
    assert "interrupted" not in res.stderr


def test_a_body_plug_in_that_raises_in_the_probe_fails_its_episodes_not_the_sweep(tmp_path):
    """The probe builds seed 1, which the body cannot: that episode is a failed row naming the
    body, seed 0 runs, and the sweep exits 1 with its report."""
    body = LIBS / "odd_seeds_body.py"
    out = tmp_path / "v"
    res = cli("validate", "--bodies", str(body), "--seeds", "0-1", "--ticks", "50", "--workers",
              "1", "--out", str(out), "--quiet")
    assert res.returncode == 1, res.stderr
    rows = (out / "episodes.csv").read_text().splitlines()[1:]
    assert rows[0].startswith("oddgrid,open,0,ok,"), rows
    assert rows[1].startswith(f"oddgrid,open,1,error,body '{body}:BODY': raised RuntimeError: no "
                              f"body for the odd seed 1 ({body.name}:{_line(body, 'raise ')})"), rows


def _line(path: Path, needle: str) -> int:
    """The number of the first line of ``path`` that holds ``needle``."""
    return next(i for i, text in enumerate(path.read_text().splitlines(), 1) if needle in text)


def test_a_worker_that_dies_costs_only_its_own_episode():
    base = config.defaults()
    jobs = make_jobs(base, ["grid"], ["default"], range(4), 60)
    crash = dict(jobs[2].config, library=str(LIBS / "crashes_on_import.py"))
    jobs[2] = type(jobs[2])(2, "grid", "open", 2, crash)
    results = run_jobs(jobs, workers=2)
    assert [("error" in r) for r in results] == [False, False, True, False]
    assert "worker process crashed running grid-open-seed2" in results[2]["error"]


def test_the_example_library_validates_on_both_bodies(tmp_path):
    report = validate(library=f"{EXAMPLE}:LIBRARY", bodies=("grid", "mujoco"), seeds=[0],
                      ticks=400, workers=2)
    for row in report.episodes:
        assert row["status"] == "ok" and row["explore.activations"] >= 1, row
    assert {s["step"] for s in report.steps} >= {"S0", "S3", "S4", "S5"}


@pytest.mark.slow
def test_ctrl_c_stops_the_workers_and_leaves_no_folder(tmp_path, session_processes):
    out = tmp_path / "v"
    proc = subprocess.Popen([sys.executable, "-m", "embodied_pet.cli", "validate", "--bodies",
                             "mujoco", "--seeds", "0-3", "--ticks", "5000", "--workers", "2",
                             "--out", str(out), "--quiet"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True)
    deadline = time.monotonic() + 60
    while len(session_processes(proc.pid, zombies=False)) < 3 and time.monotonic() < deadline:
        time.sleep(0.2)  # the command and its two workers
    time.sleep(1.0)
    os.kill(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "interrupted" in err and "Traceback" not in err
    time.sleep(0.5)
    assert session_processes(proc.pid, zombies=False) == []
    assert not out.exists() and not list(tmp_path.iterdir())


def test_seed_ranges():
    assert parse_seeds("0-3") == [0, 1, 2, 3]
    assert parse_seeds("5, 1-2,5") == [5, 1, 2]


@pytest.mark.slow
def test_the_video_of_the_worst_episode_is_that_very_episode(tmp_path):
    out = tmp_path / "v"
    report = validate(bodies=("grid",), seeds=range(3), ticks=150, videos="worst", out=out)
    (video,) = report.videos
    folder = out / Path(video).parent
    assert (out / video).stat().st_size > 0
    name = folder.name
    index = next(i for i, j in enumerate(report.jobs) if j.name == name)
    effs = [e["play.efficiency"] + e["hunger.efficiency"] for e in report.episodes]
    assert effs[index] == min(effs)  # no criterion failed: the lowest efficiency
    again = metrics.from_run_folder(folder, metrics.processes_of(pet.LIBRARY))
    row = {k: v for k, v in report.episodes[index].items()
           if k not in ("body", "room", "seed", "status", "error")}
    assert row == again["episode"]
    assert video in (out / "report.md").read_text()


@pytest.mark.slow
@pytest.mark.parametrize("body", ["grid", "mujoco", "dog"])
def test_the_example_library_runs_and_explains(tmp_path, body):
    res = cli("explain", "--library", str(EXAMPLE))
    assert res.returncode == 0 and "explore process  (need: curiosity, activity: exploring)" \
        in res.stdout
    assert "S5  goal curiosity is 0" in res.stdout and "p8 is matches(p9)  ->  S3" in res.stdout
    out = tmp_path / "run"
    extra: list[str] = []
    if body != "grid":  # play held flat: when explore first wins in a physical body's long plays
        # turns on the last bits of the physics, which differ between machines (the same dog
        # seed: at tick 881 on one, never in 1500 on another); with play flat curiosity wins
        # as it reaches 0.8
        (tmp_path / "flat.json").write_text(f'{{"{body}": {{"play_per_idle_tick": 0.0}}}}')
        extra = ["--config", str(tmp_path / "flat.json")]
    res = cli("run", "--library", str(EXAMPLE), "--body", body, "--ticks", "300", "--out",
              str(out), "--no-video", "--no-rerun", "--no-figures", "--quiet", *extra)
    assert res.returncode == 0, res.stderr
    header = (out / "episode.csv").read_text().splitlines()[0].split(",")
    assert header[2:8] == ["hunger", "play", "curiosity", "hunger_active", "play_active",
                           "explore_active"]
    assert "explore/S5/S3:p" in (out / "episode.csv").read_text()


def test_a_body_that_kills_its_process_in_the_probe_costs_only_its_episodes(tmp_path):
    """The probe runs in a worker: the worker dies, not the sweep; seed 1's episode is a row
    saying its worker crashed, seed 0 runs, and the report is written (exit 1)."""
    out = tmp_path / "v"
    res = cli("validate", "--bodies", str(LIBS / "dies_on_odd_seeds.py"), "--seeds", "0-1",
              "--ticks", "50", "--workers", "2", "--out", str(out), "--quiet")
    assert res.returncode == 1, res.stderr
    rows = (out / "episodes.csv").read_text().splitlines()[1:]
    assert rows[0].startswith("diegrid,open,0,ok,"), rows
    assert rows[1].startswith("diegrid,open,1,error,the worker process crashed running "
                              "diegrid-open-seed1"), rows


def test_the_workers_probe_the_bodies_and_this_process_imports_no_engine():
    """Each worker starts while the parent goes on and probes a (body, room) there: a MuJoCo
    sweep's parent never imports mujoco (it did, to build the probe's episode)."""
    code = ("import sys; from embodied_pet.validate import validate; "
            "r = validate(bodies=['mujoco', 'grid'], seeds=[0], ticks=5, workers=2); "
            "print(len(r.episodes), 'mujoco' in sys.modules, 'dm_control' in sys.modules)")
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=False, timeout=300)
    assert res.returncode == 0, res.stderr
    assert res.stdout.split() == ["2", "False", "False"], res.stdout


def test_a_probe_that_kills_its_worker_leaves_the_other_bodies_probed(tmp_path):
    """The dying probe breaks the pool, and every probe not yet done with it: those are probed
    again, each alone, so the grid's criteria are still checked against its metrics (exit 2
    for a typo) rather than skipped."""
    crit = tmp_path / "c.toml"
    crit.write_text('[grid]\n"play.efficiensy" = ">= 0.5"\n')
    res = cli("validate", "--bodies", f"{LIBS / 'dies_on_odd_seeds.py'},grid", "--seeds", "0-1",
              "--ticks", "20", "--workers", "2", "--criteria", str(crit), "--out",
              str(tmp_path / "v"), "--quiet")
    assert res.returncode == 2, res.stderr
    assert "criteria name metrics ['play.efficiensy'], which grid episodes do not have" in \
        one_line(res)
    assert not (tmp_path / "v").exists()


def test_kept_runs_are_the_sweeps_episodes_and_memory_for_mining(sweep, tmp_path):
    """--keep-runs writes each episode's run folder into OUT/runs/ and changes no CSV."""
    _, out = sweep
    kept = tmp_path / "kept"
    validate(bodies=("grid", "mujoco"), seeds=range(2), ticks=300, workers=2, out=kept,
             keep_runs=True)
    for name in CSVS:
        assert (kept / name).read_bytes() == (out / name).read_bytes(), name
    runs = sorted(p.name for p in (kept / "runs").iterdir())
    assert runs == ["grid-open-seed0", "grid-open-seed1", "mujoco-default-seed0",
                    "mujoco-default-seed1"]
    assert {"episode.csv", "trace.jsonl", "config.json"} <= {
        p.name for p in (kept / "runs" / runs[0]).iterdir()}
    assert [p.name for p in tmp_path.iterdir()] == ["kept"]  # no scratch folder beside it
    res = cli("mine", str(kept / "runs"), "--out", str(tmp_path / "mined"))
    assert res.returncode == 0 and "grid (2 episodes)" in res.stdout, res.stderr


def test_keep_runs_needs_a_folder_on_this_machine(tmp_path):
    with pytest.raises(config.ConfigError, match="--keep-runs writes the run folders into --out"):
        validate(bodies=("grid",), seeds=[0], ticks=10, keep_runs=True)
    with pytest.raises(config.ConfigError, match="no --ray-address"):
        validate(bodies=("grid",), seeds=[0], ticks=10, keep_runs=True, out=tmp_path / "o",
                 backend="ray", ray_address="127.0.0.1:1")
    assert list(tmp_path.iterdir()) == []
