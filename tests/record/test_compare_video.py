"""embodied-pet compare: both bodies side by side, tick-aligned, the same steps in both panels."""

from __future__ import annotations

import imageio_ffmpeg
import pytest

from embodied_pet import config, runner
from embodied_pet.record.video_recorder import hud_state
from embodied_pet.runner.pair import compare


@pytest.fixture(scope="module")
def compared(tmp_path_factory):
    cfg = config.validate({**config.defaults(), "ticks": 120, "seed": 3})
    out = compare(cfg, tmp_path_factory.mktemp("cmp") / "cmp", size=(320, 240))
    return cfg, out


def test_compare_writes_one_two_panel_video_and_both_episodes(compared):
    cfg, out = compared
    frames, _ = imageio_ffmpeg.count_frames_and_secs(str(out / "compare.mp4"))
    rec = cfg["record"]  # the default playback speed: frames at their simulated times
    assert frames == round(cfg["ticks"] * cfg["mujoco"]["tick_seconds"] * rec["fps"] / rec["speed"])
    meta = next(imageio_ffmpeg.read_frames(str(out / "compare.mp4")))
    assert tuple(meta["size"]) == (640, 240)
    for body in ("grid", "mujoco"):
        rows = (out / body / "episode.csv").read_text().splitlines()
        assert len(rows) == cfg["ticks"] + 1
        assert f'"body": "{body}"' in (out / body / "config.json").read_text()
    assert (out / "poster.png").exists()


def test_each_body_episode_is_the_one_run_gives(compared, tmp_path):
    cfg, out = compared
    for body in ("grid", "mujoco"):
        single = runner.simulate({**cfg, "body": body})
        assert (out / body / "episode.csv").read_text() == single.table.to_csv()


def test_panels_list_the_same_steps_whenever_both_bodies_run_the_same_process():
    cfg = config.validate({**config.defaults(), "ticks": 400, "seed": 1})
    grid, mujoco = runner.build({**cfg, "body": "grid"}), runner.build(cfg)
    same = 0
    for _ in range(cfg["ticks"]):
        runner.step(grid)
        runner.step(mujoco)
        g, m = hud_state(grid, chain=True), hud_state(mujoco, chain=True)
        if g.active is not None and g.active == m.active:
            same += 1
            assert g.chain == m.chain and g.chain[0] in ("S0", "S4")
    assert same > 100


def test_three_bodies_make_three_panels_each_its_own_episode(tmp_path):
    cfg = config.validate({**config.defaults(), "ticks": 4, "seed": 2})
    out = compare(cfg, tmp_path / "three", size=(160, 128), bodies=("grid", "mujoco", "dog"))
    meta = next(imageio_ffmpeg.read_frames(str(out / "compare.mp4")))
    assert tuple(meta["size"]) == (480, 128)
    for body in ("grid", "mujoco", "dog"):
        single = runner.simulate(config.validate(config.for_body({**cfg, "body": body}, body)))
        assert (out / body / "episode.csv").read_text() == single.table.to_csv()
