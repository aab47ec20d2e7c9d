"""The disc example (examples/disc), a body defined outside the package, run from its own file as
a user would: run (headless, and with video and a recording), validate, compare, explain, and
both environments."""

from __future__ import annotations

import csv
import json
import os
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

from embodied_pet.errors import ConfigError

import helpers

ROOT = Path(__file__).resolve().parents[2]
DISC = ROOT / "examples" / "disc"
SPEC = f"{DISC}:BODY"
"""The disc named as a user names their robot: its package's folder (BODY is its attribute)."""


def cli(*args: str, cwd: Path = ROOT) -> subprocess.CompletedProcess[str]:
    return helpers.cli(*args, cwd=cwd, timeout=300)


def rows(path: Path) -> list[dict[str, str]]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


@pytest.mark.slow
def test_a_seeded_run_eats_plays_and_is_the_same_from_any_folder(tmp_path: Path) -> None:
    here = cli("run", "--body", SPEC, "--ticks", "400", "--seed", "0", "--no-video",
               "--no-rerun", "--out", str(tmp_path / "a"))
    assert here.returncode == 0, here.stderr
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    relative = os.path.relpath(DISC, elsewhere)  # another working directory, a relative path
    there = cli("run", "--body", f"{relative}:BODY", "--ticks", "400", "--seed", "0",
                "--no-video", "--no-rerun",
                "--no-figures", "--out", str(tmp_path / "b"), cwd=elsewhere)
    assert there.returncode == 0, there.stderr
    other = cli("run", "--body", SPEC, "--ticks", "50", "--seed", "1", "--no-video",
                "--no-rerun", "--out", str(tmp_path / "c"))
    assert other.returncode == 0, other.stderr

    a, b = (tmp_path / n / "episode.csv" for n in "ab")
    assert a.read_text() == b.read_text()  # one seed, one episode
    assert a.read_text().splitlines()[:51] != (tmp_path / "c" / "episode.csv").read_text() \
        .splitlines()[:51]  # another seed, another start
    episode = rows(a)
    assert len(episode) == 400
    assert list(episode[0])[-3:] == ["ball_x", "ball_y", "soc"]  # the disc's own columns
    activities = {r["activity"] for r in episode}
    assert {"eating", "playing"} <= activities <= {"eating", "playing", "moving", "idle"}
    assert any(r["hunger_active"] == "1" and r["activity"] == "eating" for r in episode)
    assert any(r["play_active"] == "1" and r["activity"] == "playing" for r in episode)
    assert max(float(r["hunger"]) for r in episode) < 0.9
    eating = [r for r in episode if r["activity"] == "eating"]
    docks = json.loads((tmp_path / "a" / "config.json").read_text())["room"]["docks"]
    assert all(min(np.hypot(float(r["x"]) - x, float(r["y"]) - y) for x, y in docks) < 0.3
               for r in eating)  # it eats only in a dock's charging zone
    config = json.loads((tmp_path / "b" / "config.json").read_text())
    assert config["config"]["body"] == SPEC  # the plug-in's path, made absolute
    assert config["room"]["size"] == [3.0, 3.0]
    assert ET.parse(tmp_path / "a" / "model.xml").getroot().find(".//body[@name='disc']") \
        is not None


def test_a_run_with_video_and_recording_in_the_small_room(tmp_path: Path) -> None:
    out = tmp_path / "run"
    res = cli("run", "--body", SPEC, "--room", "small", "--ticks", "30", "--size", "320x240",
              "--out", str(out))
    assert res.returncode == 0, res.stderr
    for name in ("video.mp4", "recording.rrd", "poster.png", "fig4_needs.png",
                 "fig5_occurrences.png", "model.xml", "episode.csv", "trace.jsonl"):
        assert (out / name).stat().st_size > 0, name
    room = json.loads((out / "config.json").read_text())["room"]
    assert room["room"] == "small" and room["size"] == [2.2, 2.2]
    wall = ET.parse(out / "model.xml").getroot().find(".//geom[@name='wall_north']")
    assert wall is not None
    assert float(wall.get("pos", "").split()[1]) == pytest.approx(1.125)  # the room it ran


@pytest.mark.slow
def test_validate_puts_the_disc_beside_the_built_in_bodies(tmp_path: Path) -> None:
    out = tmp_path / "v"
    res = cli("validate", "--bodies", f"grid,mujoco,{SPEC}", "--seeds", "0", "--ticks", "300",
              "--workers", "2", "--out", str(out))
    assert res.returncode in (0, 1), res.stderr  # 1: a criterion short episodes may miss
    episodes = {r["body"]: r for r in rows(out / "episodes.csv")}
    assert sorted(episodes) == ["disc", "grid", "mujoco"]
    assert all(r["status"] == "ok" for r in episodes.values())
    disc = episodes["disc"]
    assert float(disc["hunger.efficiency"]) > 0 and float(disc["play.efficiency"]) > 0
    report = (out / "report.md").read_text()
    header = next(line for line in report.splitlines() if line.startswith("| step |"))
    for body in ("grid", "mujoco", "disc"):
        assert f"{body} success" in header
    steps = {(r["body"], r["step"]) for r in rows(out / "steps.csv")}
    assert {("disc", s) for s in ("S0", "S1", "S2", "S3", "S4")} <= steps  # every step ran


def test_compare_films_the_grid_and_the_disc_side_by_side(tmp_path: Path) -> None:
    out = tmp_path / "c"
    res = cli("compare", "--bodies", f"grid,{SPEC}", "--ticks", "20", "--size", "320x240",
              "--out", str(out))
    assert res.returncode == 0, res.stderr
    assert (out / "compare.mp4").stat().st_size > 0
    from PIL import Image

    assert Image.open(out / "poster.png").size == (640, 240)  # two panels of 320x240
    for body in ("grid", "disc"):
        assert len(rows(out / body / "episode.csv")) == 20
    assert (out / "disc" / "model.xml").exists()


def test_explain_needs_no_body(capsys: pytest.CaptureFixture[str]) -> None:
    from embodied_pet.cli import main

    assert main(["explain"]) == 0
    text = capsys.readouterr().out
    assert all(step in text for step in ("S0", "S1", "S2", "S3", "S4"))


def test_the_settings_refuse_an_unknown_field_or_a_bad_value() -> None:
    from embodied_pet.bodies import registry

    kind = registry.get(SPEC)
    assert kind.name == "disc" and kind.rooms == ("default", "small")
    assert kind.parse(kind.defaults()) == kind.settings()
    with pytest.raises(ConfigError, match="speeed"):
        kind.parse({"speeed": 1.0})
    with pytest.raises(ConfigError, match="disc.speed"):
        kind.parse({"speed": "fast"})
    with pytest.raises(ConfigError, match="disc.room"):
        kind.parse({"room": "wall"})


def test_gymnasium_env_on_the_disc() -> None:
    import gymnasium
    from gymnasium.utils.env_checker import check_env

    import embodied_pet.envs  # noqa: F401 - registers embodied_pet/Pet-v0

    env = gymnasium.make("embodied_pet/Pet-v0", body=SPEC, render_mode="rgb_array", ticks=30)
    try:
        check_env(env.unwrapped)
        first, _ = env.reset(seed=3)
        again, _ = env.reset(seed=3)
        assert all(np.array_equal(first[k], again[k]) for k in first)
        x0 = env.unwrapped.task.body.pose()[0]
        for _ in range(4):
            obs, _, terminated, truncated, info = env.step(1)  # +x
        assert not terminated and not truncated
        assert env.unwrapped.task.body.pose()[0] > x0 + 0.5  # four ticks at ~0.25 m each
        assert obs["p8"] == pytest.approx([1.0, 0.0], abs=0.05)  # heading: the last move
        assert info["activity"] in ("moving", "playing")
        assert env.render().shape == (240, 320, 3)
    finally:
        env.close()


def test_dm_env_on_the_disc() -> None:
    from dm_control.mujoco import Physics

    from embodied_pet import suite

    env = suite.load(body=SPEC, pixels=True, ticks=10)
    try:
        step = env.reset()
        assert step.observation["pixels"].shape == (240, 320, 3)
        assert isinstance(env.physics, Physics)
        assert env.physics.render(60, 80, camera_id="top").shape == (60, 80, 3)
        n = 0
        while not step.last():
            step = env.step(5)  # +x+y
            n += 1
        assert n == 10 and step.discount == 1.0  # truncated at the tick limit
    finally:
        env.close()
