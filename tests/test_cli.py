"""The command line: a grid run writes its folder; bad input exits 2 with one line and no folder."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from embodied_pet import runner
from embodied_pet.config import defaults, validate

from helpers import cli


@pytest.mark.slow
def test_a_grid_run_writes_every_artifact(tmp_path):
    out = tmp_path / "run"
    res = cli("run", "--body", "grid", "--ticks", "300", "--seed", "0", "--out", str(out), "--quiet",
              "--no-video", "--no-rerun")
    assert res.returncode == 0, res.stderr
    names = {p.name for p in out.iterdir()}
    assert names == {"episode.csv", "trace.jsonl", "config.json", "fig4_needs.png",
                     "fig5_occurrences.png", ".embodied-pet-run"}
    header = (out / "episode.csv").read_text().splitlines()[0].split(",")
    assert header[:12] == ["tick", "time", "hunger", "play", "hunger_active", "play_active", "x",
                           "y", "heading_x", "heading_y", "activity", "step"]
    assert len((out / "episode.csv").read_text().splitlines()) == 301
    cfg = json.loads((out / "config.json").read_text())
    assert cfg["seed"] == 0 and cfg["room"]["food"] and cfg["config"]["arbiter"]["hunger_on"] == 0.7
    kinds = {json.loads(line)["kind"] for line in (out / "trace.jsonl").read_text().splitlines()}
    assert {"threshold", "process_on", "step_entered", "step_done", "anticipation"} <= kinds


def test_no_figures_leaves_out_the_two_figures_and_says_so_in_config_json(tmp_path):
    out = tmp_path / "run"
    res = cli("run", "--body", "grid", "--ticks", "40", "--out", str(out), "--quiet",
              "--no-video", "--no-rerun", "--no-figures")
    assert res.returncode == 0, res.stderr
    assert {p.name for p in out.iterdir()} == {"episode.csv", "trace.jsonl", "config.json",
                                               ".embodied-pet-run"}
    assert json.loads((out / "config.json").read_text())["config"]["record"]["figures"] is False
    assert len((out / "episode.csv").read_text().splitlines()) == 41


@pytest.mark.parametrize("args,field", [
    (["--ticks", "-1"], "ticks"),
    (["--body", "hovercraft"], "body"),
    (["--layout", "maze"], "grid.layout"),
    (["--play-off", "1.5"], "play_off"),
    (["--size", "650x480"], "multiples of 16"),
    (["--video-every", "0"], "video_every"),
    (["--quality", "ultra"], "record.quality"),
    (["--room", "blocked"], "--room (of the grid body) must be one of ['default', 'open', 'wall']"),
    (["--ticks", "50", "--video-ticks", "40:60"], "video_ticks 40:60 ends after the run (50 ticks"),
    (["--ticks", "50", "--video-ticks", "60:70"], "video_ticks 60:70 ends after the run"),
    (["--layout", "wall", "--room", "open"], "as --room or as --layout, not both"),
])
def test_bad_input_exits_2_with_one_line_and_no_folder(tmp_path, args, field):
    out = tmp_path / "run"
    res = cli("run", "--body", "grid", "--out", str(out), *args)
    assert res.returncode == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and field in lines[0] and "Traceback" not in res.stderr
    assert not out.exists()


def test_an_unknown_gl_backend_exits_2_listing_the_valid_ones_and_writes_nothing(tmp_path):
    out = tmp_path / "run"
    env = {**os.environ, "MUJOCO_GL": "bogus"}
    res = subprocess.run([sys.executable, "-m", "embodied_pet", "run", "--ticks", "5",
                          "--out", str(out)], capture_output=True, text=True, env=env, cwd=tmp_path,
                         check=False)
    assert res.returncode == 2
    assert "egl" in res.stderr and "osmesa" in res.stderr and "Traceback" not in res.stderr
    assert not out.exists() and not list(tmp_path.rglob("*.mp4"))


def test_explain_prints_both_hierarchies_with_no_body():
    res = cli("explain")
    assert res.returncode == 0
    for text in ("hunger process", "play process", "S0", "S1", "S2", "S3", "S4",
                 "p8 is matches(p7)", "p8 is matches(p9)", "p7() -> Vector: Food direction"):
        assert text in res.stdout


class Exploding:
    def start(self, episode, folder):
        pass

    def on_tick(self, episode):
        if episode.agent.tick_count == 50:
            raise RuntimeError("boom")

    def finish(self, episode):
        pass

    def abort(self):
        self.aborted = True


def test_a_folder_that_holds_no_run_is_never_replaced(tmp_path):
    keep = tmp_path / "keep.txt"
    keep.write_text("mine")
    res = cli("run", "--body", "grid", "--ticks", "5", "--out", str(tmp_path), "--quiet")
    assert res.returncode == 2 and "does not hold an earlier run" in res.stderr
    assert keep.read_text() == "mine" and [p.name for p in tmp_path.iterdir()] == ["keep.txt"]


@pytest.mark.slow
def test_a_runs_config_json_reruns_the_same_episode(tmp_path):
    first = tmp_path / "a"
    assert cli("run", "--body", "grid", "--ticks", "50", "--seed", "3", "--out", str(first),
               "--quiet", "--no-video", "--no-rerun", "--no-figures").returncode == 0
    second = tmp_path / "b"
    res = cli("run", "--config", str(first / "config.json"), "--out", str(second), "--quiet")
    assert res.returncode == 0, res.stderr
    assert (first / "episode.csv").read_text() == (second / "episode.csv").read_text()


@pytest.mark.parametrize("body,content,field", [
    ("grid", '{"arbiter": {"hunger_on": 1.5}}', "arbiter.hunger_on"),
    ("grid", '{"arbiter": {"hunger_on": 0.1, "hunger_off": 0.3}}', "hunger_off"),
    ("grid", '{"arbiter": {"hungry": 1}}', "hungry"),
    ("grid", "{not json", "not valid JSON"),
    ("grid", "[1, 2]", "JSON object"),
    ("grid", '{"trace_detail": "false"}', "trace_detail"),
    ("mujoco", '{"mujoco": {"tick_seconds": 0.25}}', "tick_seconds"),
    ("mujoco", '{"mujoco": {"battery": {"initial_soc": "x"}}}', "mujoco.battery.initial_soc"),
    ("mujoco", '{"mujoco": {"play_per_idle_tick": "x"}}', "play_per_idle_tick"),
])
def test_a_bad_config_file_exits_2_naming_the_field(tmp_path, body, content, field):
    path = tmp_path / "cfg.json"
    path.write_text(content)
    out = tmp_path / "run"
    res = cli("run", "--body", body, "--config", str(path), "--ticks", "3", "--out", str(out),
              "--no-video", "--no-rerun", "--no-figures", "--quiet")
    assert res.returncode == 2 and field in res.stderr and "Traceback" not in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1
    assert not out.exists()


def test_a_failing_run_leaves_no_run_folder_behind(tmp_path):
    cfg = validate({**defaults(), "body": "grid", "ticks": 100})
    rec = Exploding()
    with pytest.raises(RuntimeError, match="boom"):
        runner.run(cfg, tmp_path / "run", recorders=[rec])
    assert list(tmp_path.iterdir()) == []
    assert rec.aborted


@pytest.mark.slow
def test_a_second_run_into_the_same_folder_replaces_the_first_whole(tmp_path):
    out = tmp_path / "run"
    first = cli("run", "--body", "grid", "--ticks", "30", "--out", str(out), "--quiet", "--no-rerun")
    assert first.returncode == 0 and (out / "video.mp4").exists()
    second = cli("run", "--body", "grid", "--ticks", "20", "--out", str(out), "--quiet",
                 "--no-video", "--no-rerun", "--no-figures")
    assert second.returncode == 0
    assert not (out / "video.mp4").exists()  # no stale file from the first run
    assert len((out / "episode.csv").read_text().splitlines()) == 21
    assert [p.name for p in tmp_path.iterdir()] == ["run"]  # no temporary folders left


@pytest.mark.parametrize("room,layout", [("wall", "wall"), ("default", "open")])
def test_room_names_the_grid_layout_for_a_grid_run(tmp_path, room, layout):
    out = tmp_path / "run"
    res = cli("run", "--body", "grid", "--room", room, "--ticks", "5", "--no-video", "--no-rerun",
              "--no-figures", "--quiet", "--out", str(out))
    assert res.returncode == 0, res.stderr
    assert json.loads((out / "config.json").read_text())["config"]["grid"]["layout"] == layout


def test_a_compare_clip_past_the_run_exits_2_before_any_work(tmp_path):
    res = cli("compare", "--ticks", "30", "--video-ticks", "20:40", "--out", str(tmp_path / "c"))
    assert res.returncode == 2 and "video_ticks 20:40 ends after the run" in res.stderr
    assert list(tmp_path.iterdir()) == []


def test_a_bare_command_prints_the_usage_and_runs_nothing(tmp_path):
    res = cli(cwd=tmp_path)
    assert res.returncode == 0 and res.stdout.startswith("usage: embodied-pet")
    assert all(c in res.stdout for c in ("run", "compare", "explain", "validate"))
    assert not (tmp_path / "runs").exists()  # no showcase started


def test_version_prints_the_packages_version():
    from embodied_pet import __version__

    res = cli("--version")
    assert res.returncode == 0 and res.stdout.strip() == f"embodied-pet {__version__}"


def test_a_library_files_run_reruns_from_another_folder_and_refuses_a_changed_file(tmp_path):
    lib = tmp_path / "libs" / "mine.py"
    lib.parent.mkdir()
    lib.write_text((Path(__file__).parents[1] / "examples" / "explorer.py").read_text())
    first = tmp_path / "a"
    first.mkdir()
    res = cli("run", "--body", "grid", "--ticks", "120", "--library", "../libs/mine.py",
              "--no-video", "--no-rerun", "--no-figures", "--quiet", "--out", "run", cwd=first)
    assert res.returncode == 0, res.stderr
    saved = json.loads((first / "run" / "config.json").read_text())
    assert saved["config"]["library"] == f"{lib}:LIBRARY"
    assert saved["library_source"]["path"] == str(lib)
    assert set(saved["versions"]) >= {"embodied_pet", "python", "mujoco", "dm-control", "numpy",
                                      "rerun-sdk", "gymnasium"}
    again = cli("run", "--config", str(first / "run" / "config.json"), "--out",
                str(tmp_path / "b"), "--no-video", "--no-rerun",
                "--no-figures", "--quiet", cwd=tmp_path / "libs")
    assert again.returncode == 0, again.stderr
    assert (tmp_path / "b" / "episode.csv").read_bytes() == \
        (first / "run" / "episode.csv").read_bytes()
    lib.write_text(lib.read_text() + "\n# changed\n")
    changed = cli("run", "--config", str(first / "run" / "config.json"), "--out",
                  str(tmp_path / "c"), "--no-video", "--no-rerun", "--no-figures", "--quiet")
    assert changed.returncode == 2 and "has changed" in changed.stderr and str(lib) in \
        changed.stderr and len(changed.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "c").exists()
    chosen = cli("run", "--config", str(first / "run" / "config.json"), "--library", str(lib),
                 "--out", str(tmp_path / "d"), "--no-video", "--no-rerun",
                 "--no-figures", "--quiet")
    assert chosen.returncode == 0, chosen.stderr  # --library: the file as it is now


def test_a_camera_is_the_mujoco_pets_and_the_grid_which_has_none_ignores_it(tmp_path):
    bad = cli("run", "--body", "mujoco", "--camera", "ceiling", "--out", str(tmp_path / "m"))
    assert bad.returncode == 2 and "record.camera (a camera of the mujoco body)" in bad.stderr
    assert "'ceiling'" in bad.stderr and not (tmp_path / "m").exists()
    grid = cli("run", "--body", "grid", "--camera", "overview", "--ticks", "5", "--no-video",
               "--no-rerun", "--quiet", "--out", str(tmp_path / "g"))
    assert grid.returncode == 0, grid.stderr  # as before: a grid run's config.json says overview


def test_compare_puts_two_to_four_different_bodies_side_by_side(tmp_path):
    for bodies in ("grid,mujoco,grid", "grid", "grid,grid", "grid,mujoco,dog,examples/disc,grid"):
        res = cli("compare", "--bodies", bodies, "--ticks", "5", "--out", str(tmp_path / "c"))
        assert res.returncode == 2 and "two to 4 different bodies" in res.stderr, (bodies,
                                                                                  res.stderr)
    wide = cli("compare", "--bodies", "grid,mujoco,dog,examples/disc", "--size", "640x480",
               "--ticks", "5", "--out", str(tmp_path / "c"))
    assert wide.returncode == 2 and "4 panels 2560 pixels wide" in wide.stderr
    assert "(e.g. 480x352)" in wide.stderr  # a size the video accepts (multiples of 16)
    both = cli("compare", "--room", "wall", "--layout", "open", "--ticks", "5", "--out",
               str(tmp_path / "c"))
    assert both.returncode == 2 and "as --room or as --layout, not both" in both.stderr
    assert not (tmp_path / "c").exists()


def test_explain_shows_the_librarys_policies_and_derived_needs():
    res = cli("explain", "--library", str(Path(__file__).parents[1] / "examples" / "explorer.py"))
    assert res.returncode == 0, res.stderr
    out = res.stdout
    assert "1. hunger (hunger): on when hunger > 0.7; off at hunger <= 0; yields below hunger 0.2" \
        in out
    assert "3. play (play): on when play > 0.8; off only when another process preempts it; " \
        "requires hunger < 0.2" in out
    assert "curiosity: starts at 0; +0.04 a tick, -0.1 a tick while p2 is -1 (exploring)" in out
    assert "derived needs" not in cli("explain").stdout  # the paper's pet derives none
