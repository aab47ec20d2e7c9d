"""Every failure a user can meet: one line, a documented exit code, no debris; signals; locks;
streamed artefacts that match the in-memory ones; two episodes in one process."""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from embodied_pet import cli as cli_mod
from embodied_pet import config, runner
from embodied_pet.errors import EXIT_BAD_INPUT, EXIT_UNEXPECTED, EXIT_USER_CODE
from embodied_pet.runner import runs

from helpers import cli, one_line

LIBS = Path(__file__).parent / "validate" / "libs"
MODELS = Path(__file__).parents[1] / "models"


def debris(parent: Path) -> list[str]:
    return sorted(p.name for p in parent.iterdir() if p.name.startswith("."))


GRID = ("run", "--body", "grid", "--quiet", "--no-video", "--no-rerun", "--no-figures")


# -- exit 2: bad input, the environment, the run folder ----------------------------------------

@pytest.mark.parametrize("args,says", [
    (["--ticks", "10000000000000"], "ticks must be an integer in [1, 10,000,000]"),
    (["--seed", "-3"], "seed must be an integer in [0, 4,294,967,295]"),
    (["--fps", "1e-7"], "record.fps must be a number in [1, 240]"),
    (["--trace", "some"], "invalid choice: 'some'"),
])
def test_values_out_of_bounds_exit_2(tmp_path, args, says):
    res = cli(*GRID, "--out", str(tmp_path / "run"), *args)
    assert res.returncode == EXIT_BAD_INPUT and says in one_line(res)
    assert list(tmp_path.iterdir()) == []


def test_a_config_nested_too_deeply_exits_2(tmp_path):
    deep = tmp_path / "deep.json"
    deep.write_text('{"a":' * 200_000 + "1" + "}" * 200_000)
    res = cli(*GRID, "--config", str(deep), "--out", str(tmp_path / "run"))
    assert res.returncode == EXIT_BAD_INPUT and "nested too deeply" in one_line(res)


def test_an_out_below_a_file_exits_2(tmp_path):
    (tmp_path / "afile").write_text("x")
    res = cli(*GRID, "--ticks", "5", "--out", str(tmp_path / "afile" / "run"))
    assert res.returncode == EXIT_BAD_INPUT and "a file is in the way" in one_line(res)


def test_an_out_on_a_read_only_file_system_exits_2(tmp_path):
    res = cli(*GRID, "--ticks", "5", "--out", "/sys/kernel/embodied-pet-run")
    assert res.returncode == EXIT_BAD_INPUT
    assert "cannot write the run folder '/sys/kernel/embodied-pet-run'" in one_line(res)


def test_a_full_disk_exits_2_and_leaves_nothing(tmp_path, monkeypatch, capsys):
    """A run folder whose writes fail with ENOSPC (as on a full disk)."""
    import errno

    def full(*_a, **_k):
        raise OSError(errno.ENOSPC, "No space left on device", "fig4_needs.png")

    monkeypatch.setattr(runs, "write_artifacts", full)
    code = cli_mod.main([*GRID, "--ticks", "20", "--out", str(tmp_path / "run")])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == EXIT_BAD_INPUT and len(err) == 1 and "the disk is full" in err[0]
    assert list(tmp_path.iterdir()) == []


def _file_size_limit(limit: int):
    """A child's ``preexec_fn``: files may grow to ``limit`` bytes (``ulimit -f``), so writes
    past it fail (EFBIG) the way they fail on a full disk, for rerun and ffmpeg as for us."""
    import resource

    return lambda: resource.setrlimit(resource.RLIMIT_FSIZE,
                                      (limit, resource.getrlimit(resource.RLIMIT_FSIZE)[1]))


@pytest.mark.slow
@pytest.mark.parametrize("args", [
    # rerun's writer fails mid-run (recording.rrd passes the limit, episode.csv does not): rerun
    # once hung for good on closing, or left a truncated recording with exit 0
    ["--no-video", "--trace", "off", "--ticks", "1500"],
    # ffmpeg fails: its own lines and imageio-ffmpeg's many-line broken pipe once reached stderr
    ["--no-rerun", "--trace", "off", "--ticks", "600"],
])
def test_a_writer_that_cannot_write_exits_2_with_one_line_and_leaves_nothing(tmp_path, args):
    out = tmp_path / "runs" / "run"
    res = cli("run", "--body", "grid", "--quiet", "--out", str(out), *args,
              preexec_fn=_file_size_limit(300_000), timeout=120)
    assert res.returncode == EXIT_BAD_INPUT
    assert "a file would pass the file size limit (ulimit -f)" in one_line(res)
    assert list(out.parent.iterdir()) == []


def test_a_run_that_cannot_write_its_lock_sweeps_dead_runs_and_leaves_no_lock(tmp_path):
    """Nothing can be written (as on a full disk): the run still removes what a killed run left
    (its temporary folder may be what fills the disk), then refuses in one line."""
    dead = tmp_path / ".old.a1b2c3.tmp"
    dead.mkdir()
    (dead / ".embodied-pet-owner").write_text("999999\n")
    (dead / "episode.csv").write_text("tick\n" * 1000)
    (tmp_path / ".old.embodied-pet.lock").write_text("999999\n")
    res = cli(*GRID, "--ticks", "5", "--out", str(tmp_path / "run"),
              preexec_fn=_file_size_limit(1), timeout=60)
    assert res.returncode == EXIT_BAD_INPUT and "file size limit" in one_line(res)
    assert list(tmp_path.iterdir()) == []


def test_a_sweep_never_creates_the_lock_it_looks_at(tmp_path):
    """A live run removes its owner file just before renaming its folder in: a sweeper that
    listed the folder earlier must not recreate the file, lock it and remove the folder."""
    from embodied_pet.runner.folder import _acquire_quietly, _Lock

    gone = tmp_path / ".run.abc.tmp" / ".embodied-pet-owner"
    gone.parent.mkdir()
    assert not _acquire_quietly(_Lock(gone)) and list(gone.parent.iterdir()) == []


def test_an_ffmpeg_that_fails_is_one_line_and_leaves_nothing(tmp_path):
    exe = tmp_path / "ffmpeg"
    exe.write_text("#!/bin/sh\nexit 3\n")
    exe.chmod(0o755)
    res = cli("run", "--body", "grid", "--ticks", "50", "--no-rerun", "--quiet", "--out",
              str(tmp_path / "runs" / "run"), env={"IMAGEIO_FFMPEG_EXE": str(exe)})
    assert res.returncode == EXIT_BAD_INPUT
    assert "ffmpeg stopped encoding video.mp4 (exit status 3)" in one_line(res)
    assert list((tmp_path / "runs").iterdir()) == []


def test_rerun_switched_off_by_the_user_is_no_failure(tmp_path):
    out = tmp_path / "run"
    res = cli("run", "--body", "grid", "--ticks", "50", "--no-video", "--quiet", "--out", str(out),
              env={"RERUN": "off"})
    assert res.returncode == 0, res.stderr
    assert (out / "episode.csv").exists() and not (out / "recording.rrd").exists()


def _models(tmp_path: Path, edit) -> Path:
    folder = tmp_path / "models"
    folder.mkdir()
    for name in ("pet.xml", "room.xml", "scene.xml"):
        (folder / name).write_text((MODELS / name).read_text())
    edit(folder)
    return folder


@pytest.mark.parametrize("case,edit,says", [
    ("missing", None, "holds no scene.xml"),
    ("broken", lambda f: (f / "pet.xml").write_text((f / "pet.xml").read_text() + "<geom"), ""),
    ("nan", lambda f: (f / "pet.xml").write_text(
        (f / "pet.xml").read_text().replace('mass="1.4"', 'mass="nan"')), ""),
    ("pet-less", lambda f: (f / "scene.xml").write_text(
        (f / "scene.xml").read_text().replace('<include file="pet.xml"/>', "")),
     "the scene has no body named 'pet'"),
    ("dock-less", lambda f: (f / "room.xml").write_text(re.sub(
        r'<body name="dock_\d".*?</body>', "", (f / "room.xml").read_text(), flags=re.DOTALL)),
     "the scene has no body named 'dock_0'"),
])
def test_models_that_cannot_be_used_exit_2_naming_the_folder(tmp_path, case, edit, says):
    folder = tmp_path / "nowhere" if edit is None else _models(tmp_path, edit)
    out = tmp_path / "run"
    res = cli("run", "--ticks", "5", "--no-video", "--no-rerun",
              "--no-figures", "--quiet", "--out", str(out),
              env={"EMBODIED_PET_MODELS": str(folder)})
    assert res.returncode == EXIT_BAD_INPUT
    line = one_line(res)
    assert str(folder) in line and "EMBODIED_PET_MODELS" in line and says in line
    assert not out.exists() and debris(tmp_path) == []


# -- exit 1: a bug; --debug -------------------------------------------------------------------

def test_an_unexpected_error_exits_1_with_a_short_traceback_and_a_request_to_report(
        tmp_path, monkeypatch, capsys):
    def broken(*_args, **_kw):
        return {}["a bug of ours"]

    monkeypatch.setattr(runner, "run", broken)
    code = cli_mod.main([*GRID, "--ticks", "5", "--out", str(tmp_path / "run")])
    err = capsys.readouterr().err
    assert code == EXIT_UNEXPECTED
    assert "this is a bug in embodied-pet; please report it" in err and "KeyError" in err
    assert len(err.splitlines()) <= 12 and list(tmp_path.iterdir()) == []


def test_debug_shows_the_full_traceback_and_changes_no_exit_code(tmp_path):
    res = cli(*GRID, "--debug", "--ticks", "0", "--out", str(tmp_path / "run"))
    assert res.returncode == EXIT_BAD_INPUT and "Traceback (most recent call last)" in res.stderr
    assert "ConfigError" in res.stderr
    assert res.stderr.strip().splitlines()[-1].startswith("embodied-pet: error: ticks must be")


# -- --keep-failed ------------------------------------------------------------------------------

def test_keep_failed_keeps_the_partial_run_with_its_trace_and_a_failure_report(tmp_path):
    out = tmp_path / "run"
    res = cli(*GRID, "--library", str(LIBS / "raises_later.py"), "--ticks", "100",
              "--keep-failed", "--out", str(out))
    assert res.returncode == EXIT_USER_CODE
    kept = tmp_path / "run.failed"
    assert not out.exists() and kept.is_dir() and f"kept the partial run in {kept}" in res.stderr
    failure = json.loads((kept / "failure.json").read_text())
    assert failure["error"].startswith("RuntimeError: brittle step broke")
    tick = failure["tick"]
    rows = (kept / "episode.csv").read_text().splitlines()
    assert 0 < tick < 100 and len(rows) == tick + 1  # the header and every tick before it
    events = [json.loads(line) for line in (kept / "trace.jsonl").read_text().splitlines()]
    assert events and tick - 2 <= events[-1]["tick"] <= tick  # the trace up to the failing tick
    assert debris(tmp_path) == []


def test_without_keep_failed_a_failed_run_leaves_nothing(tmp_path):
    res = cli(*GRID, "--library", str(LIBS / "raises_later.py"), "--ticks", "100",
              "--out", str(tmp_path / "run"))
    assert res.returncode == EXIT_USER_CODE and list(tmp_path.iterdir()) == []


# -- signals, locks, debris ---------------------------------------------------------------------

def _start_mujoco_run(out: Path) -> subprocess.Popen:
    """A MuJoCo run with video (ffmpeg) and rerun, in its own session; returns once it writes
    its video into its temporary folder."""
    proc = subprocess.Popen([sys.executable, "-m", "embodied_pet", "run", "--ticks", "4000",
                             "--out", str(out), "--quiet"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True)
    deadline = time.monotonic() + 60
    while not list(out.parent.glob(f".{out.name}.*.tmp/.video.*.partial.mp4")):
        assert time.monotonic() < deadline and proc.poll() is None, "the run never started"
        time.sleep(0.1)
    return proc


@pytest.mark.slow
@pytest.mark.parametrize("sig,code", [(signal.SIGTERM, 143), (signal.SIGHUP, 129)])
def test_sigterm_and_sighup_stop_the_run_ffmpeg_included_and_leave_nothing(tmp_path, sig, code,
                                                                           session_processes):
    proc = _start_mujoco_run(tmp_path / "run")
    time.sleep(1.0)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == code, err
    assert f"interrupted ({signal.Signals(sig).name}); nothing was written" in err
    assert session_processes(proc.pid) == []  # ffmpeg is gone too, and was waited for
    assert list(tmp_path.iterdir()) == []


@pytest.mark.slow
def test_after_a_sigkill_the_next_run_removes_the_dead_runs_temporary_folder(tmp_path):
    proc = _start_mujoco_run(tmp_path / "run")
    os.killpg(proc.pid, signal.SIGKILL)
    proc.communicate(timeout=30)
    assert any(name.endswith(".tmp") for name in debris(tmp_path))
    res = cli(*GRID, "--ticks", "5", "--out", str(tmp_path / "other"))
    assert res.returncode == 0, res.stderr
    assert debris(tmp_path) == [] and sorted(p.name for p in tmp_path.iterdir()) == ["other"]


@pytest.mark.slow
def test_a_second_run_into_a_folder_a_live_run_holds_is_refused(tmp_path):
    out = tmp_path / "run"
    proc = _start_mujoco_run(out)
    try:
        res = cli(*GRID, "--ticks", "5", "--out", str(out))
        assert res.returncode == EXIT_BAD_INPUT
        assert f"is being written by another run (pid {proc.pid})" in one_line(res)
    finally:
        os.killpg(proc.pid, signal.SIGTERM)
        proc.communicate(timeout=60)


@pytest.mark.slow
def test_default_run_folder_names_never_collide(tmp_path):
    procs = [subprocess.Popen([sys.executable, "-m", "embodied_pet", *GRID, "--ticks", "5"],
                              cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
             for _ in range(6)]
    for p in procs:
        p.communicate(timeout=120)
        assert p.returncode == 0
    folders = [p for p in (tmp_path / "runs").iterdir() if not p.name.startswith(".")]
    assert len(folders) == 6 and debris(tmp_path / "runs") == []


# -- streaming and the trace option -------------------------------------------------------------

@pytest.mark.parametrize("body", ["grid", "mujoco"])
def test_streamed_files_are_the_bytes_an_in_memory_episode_gives(tmp_path, body):
    cfg = config.validate({**config.defaults(), "body": body, "ticks": 150, "seed": 2})
    cfg["record"].update(video=False, rerun=False)
    runner.run(cfg, tmp_path / "run")
    ep = runner.simulate(cfg)
    assert (tmp_path / "run" / "episode.csv").read_text() == ep.table.to_csv()
    assert (tmp_path / "run" / "trace.jsonl").read_text() == "".join(
        json.dumps(e) + "\n" for e in ep.trace.events)


def test_a_streamed_table_keeps_only_recent_rows_in_memory(tmp_path):
    cfg = config.validate({**config.defaults(), "body": "grid", "ticks": 3000})
    cfg["record"].update(video=False, rerun=False)
    ep = runner.run(cfg, tmp_path / "run")
    assert ep.table.count == 3000 and len(ep.table.rows) < 2000 and ep.trace.events == []
    assert len((tmp_path / "run" / "episode.csv").read_text().splitlines()) == 3001


@pytest.mark.parametrize("mode,kinds", [("off", set()), ("summary", {"anticipation", "step_entered"}),
                                        ("full", set())])
def test_the_trace_option_says_what_trace_jsonl_records(tmp_path, mode, kinds):
    out = tmp_path / "run"
    assert cli(*GRID, "--ticks", "200", "--trace", mode, "--out", str(out)).returncode == 0
    events = [json.loads(line) for line in (out / "trace.jsonl").read_text().splitlines()]
    seen = {e["kind"] for e in events}
    if mode == "off":
        assert events == []
    elif mode == "summary":
        assert seen and not seen & kinds and "step_done" in seen
    else:
        assert {"anticipation", "step_entered", "step_done"} <= seen


# -- two episodes in one process ---------------------------------------------------------------

@pytest.mark.slow
def test_episodes_one_after_another_in_one_process(tmp_path):
    code = """
import sys
from embodied_pet import cli
out = sys.argv[1]
codes = [cli.main(["run", "--body", "grid", "--ticks", "20", "--out", out + "/a", "--quiet"]),
         cli.main(["run", "--ticks", "20", "--out", out + "/b", "--quiet", "--no-rerun"]),
         cli.main(["run", "--ticks", "20", "--out", out + "/c", "--quiet", "--no-rerun"])]
print(codes)
"""
    res = subprocess.run([sys.executable, "-c", code, str(tmp_path)], capture_output=True,
                         text=True, check=False)
    assert res.stdout.strip().splitlines()[-1] == "[0, 0, 0]", res.stderr
    for name in "abc":
        assert (tmp_path / name / "video.mp4").stat().st_size > 0


# -- watchdogs and faults (the MuJoCo pet) ------------------------------------------------------

MUJOCO = ("run", "--quiet", "--no-video", "--no-rerun", "--no-figures")


def test_a_tipped_pet_stops_the_run_with_exit_3_naming_the_tick_and_a_watchdog_event(tmp_path):
    out = tmp_path / "run"
    res = cli(*MUJOCO, "--ticks", "60", "--fault", "flip@30", "--keep-failed", "--out", str(out))
    assert res.returncode == 3
    line = res.stderr.strip().splitlines()[-1]
    assert "the pet tipped over" in line and "at tick 30 (sim time 15.5" in line
    events = [json.loads(x) for x in (tmp_path / "run.failed" / "trace.jsonl").read_text()
              .splitlines()]
    fault = next(e for e in events if e["kind"] == "fault")
    watch = next(e for e in events if e["kind"] == "watchdog")
    assert fault["fault"] == "flip" and fault["tick"] == 30
    assert watch["check"] == "tipped_over" and watch["tick"] == 30 and watch["value"] < 0.5
    assert json.loads((tmp_path / "run.failed" / "failure.json").read_text())["tick"] == 30


def test_with_the_report_policy_a_watchdog_is_an_event_and_the_run_goes_on(tmp_path):
    cfg = config.validate({**config.defaults(), "ticks": 60,
                           "mujoco": {**config.defaults()["mujoco"], "watchdog": "report",
                                      "faults": [["flip", 30]]}})
    ep = runner.simulate(cfg)
    watch = [e for e in ep.trace.events if e["kind"] == "watchdog"]
    assert len(watch) == 1 and watch[0]["check"] == "tipped_over"  # reported once, as it began
    assert ep.agent.tick_count == 60


@pytest.mark.parametrize("fault", ["push", "dock_off", "ball_stuck", "odor_noise", "wheel_slip"])
def test_a_fault_the_pet_survives_is_a_trace_event_and_the_run_finishes(fault):
    cfg = config.validate({**config.defaults(), "ticks": 200, "seed": 1,
                           "mujoco": {**config.defaults()["mujoco"], "faults": [[fault, 50]]}})
    ep = runner.simulate(cfg)
    (event,) = [e for e in ep.trace.events if e["kind"] == "fault"]
    assert event["fault"] == fault and event["tick"] == 50 and event["detail"]
    assert ep.agent.tick_count == 200  # finished
    assert not [e for e in ep.trace.events if e["kind"] == "watchdog"]  # and no watchdog fired


def _faulty_body(*faults: tuple[str, int]):
    from embodied_pet.bodies.mujoco.body import MujocoBody
    from embodied_pet.bodies.mujoco.settings import MujocoSettings

    return MujocoBody(MujocoSettings(start="room", drive_noise=0.0, faults=faults), seed=0)


def _nose_at(body, x: float, y: float) -> None:
    """The pet facing +x with its nose over (x, y), the ball far away."""
    body.physics.place_pet(x - 0.125, y, 0.0)
    body.physics.place_ball(0.0, 1.5)


def test_a_dock_that_goes_dark_no_longer_charges_nor_smells():
    body = _faulty_body(("dock_off", 0))
    dark, live = body.physics.dock_positions().tolist()
    _nose_at(body, *dark)  # the dock nearest the pet goes dark
    body.tick()
    for _ in range(2):  # at the dark dock: no food odor to saturate the nose, no charge
        soc = body.battery.soc
        body.tick()
        assert body.activity != "eating" and body.battery.soc <= soc
        assert body.primitives["p1"].read().value < 0.5
    _nose_at(body, *live)  # the other dock still feeds
    body.tick()
    body.tick()
    assert body.activity == "eating" and body.primitives["p1"].read().value == 0.5


def _wheel_contact_friction(body) -> list[float]:
    m, d = body._m, body._d
    wheels = {m.geom(n).id for n in ("left_wheel", "right_wheel")}
    return [float(d.contact.friction[i][0]) for i in range(d.ncon)
            if {int(d.contact.geom1[i]), int(d.contact.geom2[i])} & wheels]


def test_wheel_slip_makes_the_wheels_slip_and_ends_where_the_last_one_does():
    body = _faulty_body(("wheel_slip", 2), ("wheel_slip", 12))  # the second extends the first
    m = body._m
    wheels = [m.geom(n).id for n in ("left_wheel", "right_wheel")]
    friction, priority = m.geom_friction[wheels].copy(), m.geom_priority[wheels].copy()
    body.tick()
    grip = _wheel_contact_friction(body)
    for _ in range(2):
        body.tick()
    slip = _wheel_contact_friction(body)
    assert grip and slip and max(slip) <= 0.1 * min(grip)  # the contacts, not just the geoms
    for _ in range(12 + 40 - 3):
        body.tick()
    assert body.tick_count == 52 and max(_wheel_contact_friction(body)) <= 0.1 * min(grip)
    body.tick()  # tick 52 (ticks count from 0): the second slip's 40 ticks are over
    assert (m.geom_friction[wheels] == friction).all() and (m.geom_priority[wheels] == priority).all()
    assert min(_wheel_contact_friction(body)) >= min(grip)


def test_odor_noise_bursts_that_overlap_end_with_the_last_and_restore_the_noise():
    body = _faulty_body(("odor_noise", 1), ("odor_noise", 5))
    quiet = body.odor_noise
    for _ in range(25):
        body.tick()
    assert body.tick_count == 25 and body.odor_noise == 0.05
    body.tick()  # tick 25 starts with the second burst over
    assert body.odor_noise == quiet


@pytest.mark.parametrize("args,says", [
    (["--fault", "meteor@10"], "--fault must be NAME@TICK with NAME one of"),
    (["--fault", "push"], "--fault must be NAME@TICK"),
    (["--body", "grid", "--fault", "push@3"],
     "--fault applies to a body with faults (mujoco, dog); the grid body has none"),
    (["--fault", "push@\u00b2"], "--fault must be NAME@TICK"),
    (["--fault", "flip@5"], "fault flip@5 comes after the run's last tick (4)"),
])
def test_a_bad_fault_exits_2(tmp_path, args, says):
    res = cli(*MUJOCO, "--ticks", "5", "--out", str(tmp_path / "run"), *args)
    assert res.returncode == EXIT_BAD_INPUT and says in one_line(res)


def test_a_tick_longer_than_the_bound_exits_2(tmp_path):
    cfg = tmp_path / "c.json"
    cfg.write_text('{"mujoco": {"tick_seconds": 1000000.0}}')
    res = cli(*MUJOCO, "--config", str(cfg), "--out", str(tmp_path / "run"))
    assert res.returncode == EXIT_BAD_INPUT and "mujoco.tick_seconds must be a number in (0, 10]" in one_line(res)


def test_an_empty_battery_stops_the_motors_not_the_run():
    cfg = config.validate({**config.defaults(), "ticks": 30,
                           "mujoco": {**config.defaults()["mujoco"], "start": "room",
                                      "battery": {**config.defaults()["mujoco"]["battery"],
                                                  "initial_soc": 0.0}}})
    ep = runner.simulate(cfg)
    xs, ys = ep.table.column("x"), ep.table.column("y")
    assert max(xs) - min(xs) < 0.02 and max(ys) - min(ys) < 0.02  # it cannot move
    assert [e["check"] for e in ep.trace.events if e["kind"] == "watchdog"] == ["battery_empty"]


@pytest.mark.parametrize("faults", [5, "push@3", [["push"]], [["push", -1]], [["meteor", 3]]])
def test_a_bad_faults_field_in_a_config_names_the_field(faults):
    from embodied_pet.errors import ConfigError

    with pytest.raises(ConfigError, match="mujoco.faults"):
        config.validate({**config.defaults(),
                         "mujoco": {**config.defaults()["mujoco"], "faults": faults}})


# -- bounded shutdown --------------------------------------------------------------------------

def _ffmpeg_of(session_processes, sid: int) -> int:
    for pid in session_processes(sid, zombies=False):
        if b"ffmpeg" in Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0")[0]:
            return pid
    raise AssertionError("the run has no ffmpeg")


@pytest.mark.slow
def test_a_stopped_ffmpeg_does_not_keep_a_terminated_run_alive(tmp_path, session_processes):
    proc = _start_mujoco_run(tmp_path / "run")
    ffmpeg = _ffmpeg_of(session_processes, proc.pid)
    os.kill(ffmpeg, signal.SIGSTOP)  # the encoder's pipe fills; the renderer blocks on it
    time.sleep(1.5)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 143 and "interrupted (SIGTERM)" in err, err
    assert session_processes(proc.pid) == []  # the stopped ffmpeg was killed and reaped
    assert list(tmp_path.iterdir()) == []


def _catches_sigterm(pid: int) -> bool:
    """Whether the process has a handler for SIGTERM (Python sets none of its own)."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("SigCgt:"):
            return bool(int(line.split()[1], 16) >> (signal.SIGTERM - 1) & 1)
    return False


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM, signal.SIGHUP])
def test_a_signal_during_start_up_is_one_line(tmp_path, sig):
    """The moment the console script's handler is in, the imports are still to come (a
    second of them): a signal then is one line too (before it, Python is still starting)."""
    proc = subprocess.Popen([sys.executable, "-m", "embodied_pet", *GRID, "--ticks", "50",
                             "--out", str(tmp_path / "run")], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 30
    while not _catches_sigterm(proc.pid):
        assert time.monotonic() < deadline and proc.poll() is None
        time.sleep(0.002)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 128 + sig, err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err, err
    assert f"interrupted ({signal.Signals(sig).name})" in err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.slow
def test_signals_at_random_moments_of_a_run_with_video_end_in_their_code():
    done = subprocess.run([sys.executable, "scripts/signal_suite.py", "--moments", "5",
                           "--ticks", "20", "--seed", "7"], cwd=Path(__file__).parents[1],
                          capture_output=True, text=True, check=False, timeout=600)
    assert done.returncode == 0, done.stdout + done.stderr
    assert "5 of 5 moments clean" in done.stdout
