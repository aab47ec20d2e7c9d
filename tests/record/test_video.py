"""video.mp4: H.264 yuv420p from MuJoCo (EGL and OSMesa) and grid episodes; no broken files; HUD."""

from __future__ import annotations

import ctypes.util
import json
import os
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import imageio_ffmpeg
import numpy as np
import pytest

from embodied_pet import config, runner
from embodied_pet.record.hud import HudState, draw_hud, layout
from embodied_pet.record.video import VideoWriter
from embodied_pet.record.video_recorder import VideoRecorder

SIZE = (320, 240)
HAS_OSMESA = ctypes.util.find_library("OSMesa") is not None

RECORD = r"""
import json, sys
from embodied_pet import gl
info = gl.select()
from embodied_pet import config, runner
from embodied_pet.record.video_recorder import VideoRecorder
cfg = config.validate({**config.defaults(), "ticks": 30})
runner.run(cfg, sys.argv[1], recorders=[VideoRecorder(size=(320, 240), every=2)])
print(json.dumps({"backend": info.backend, "renderer": info.renderer}))
"""


def decode(path: Path) -> tuple[dict, list[np.ndarray]]:
    """The video's metadata and its frames as (H, W, 3) arrays."""
    gen = imageio_ffmpeg.read_frames(str(path))
    meta = next(gen)
    w, h = meta["size"]
    return meta, [np.frombuffer(f, np.uint8).reshape(h, w, 3) for f in gen]


def assert_valid_video(path: Path, frames: int) -> list[np.ndarray]:
    """h264/yuv420p at SIZE with ``frames`` frames that are not blank and show motion."""
    assert imageio_ffmpeg.count_frames_and_secs(str(path))[0] == frames
    meta, images = decode(path)
    assert meta["codec"] == "h264"
    assert meta["pix_fmt"].startswith("yuv420p")
    assert tuple(meta["size"]) == SIZE
    assert all(img.std() > 20 for img in images)
    below_hud = slice(layout(SIZE).height, None)
    changed = np.abs(images[0][below_hud].astype(int) - images[-1][below_hud]).max(axis=2) > 40
    assert changed.sum() > 30, "the scene does not move between the first and the last frame"
    return images


@pytest.mark.slow
@pytest.mark.parametrize("backend", [
    "egl",
    pytest.param("osmesa", marks=pytest.mark.skipif(
        not HAS_OSMESA, reason="libOSMesa is not installed (apt-get install -y libosmesa6)")),
])
def test_mujoco_episode_records_an_h264_video(backend: str, tmp_path: Path) -> None:
    env = {k: v for k, v in os.environ.items() if k != "PYOPENGL_PLATFORM"}
    env["MUJOCO_GL"] = backend
    done = subprocess.run([sys.executable, "-c", RECORD, str(tmp_path / "run")], env=env,
                          capture_output=True, text=True, timeout=180, check=False)
    assert done.returncode == 0, done.stderr
    info = json.loads(done.stdout.strip().splitlines()[-1])
    assert info["backend"] == backend and info["renderer"]
    assert_valid_video(tmp_path / "run" / "video.mp4", frames=15)
    assert [p.name for p in tmp_path.iterdir()] == ["run"]


def grid_config(ticks: int) -> dict:
    return config.validate({**config.defaults(), "body": "grid", "ticks": ticks})


def test_grid_episode_records_an_h264_video(tmp_path: Path) -> None:
    runner.run(grid_config(40), tmp_path / "run", recorders=[VideoRecorder(size=SIZE)])
    assert_valid_video(tmp_path / "run" / "video.mp4", frames=40)


@pytest.mark.parametrize("size", [(330, 240), (320, 250), (0, 240)])
def test_a_size_not_a_multiple_of_16_is_rejected(size: tuple[int, int], tmp_path: Path) -> None:
    text = f"{size[0]}x{size[1]}"
    with pytest.raises(ValueError, match=text):
        VideoRecorder(size=size)
    with pytest.raises(ValueError, match="multiple of 16"):
        VideoWriter(tmp_path / "v.mp4", size)


@pytest.mark.parametrize("options, names", [
    ({"every": 0}, ["0", ">= 1"]),
    ({"fps": 0}, ["0", "> 0"]),
    ({"quality": "ultra"}, ["'ultra'", "fast", "balanced", "high"]),
])
def test_bad_recorder_options_name_the_value_and_the_allowed_ones(options: dict,
                                                                   names: list[str]) -> None:
    with pytest.raises(ValueError) as err:
        VideoRecorder(**options)
    assert all(n in str(err.value) for n in names)


def test_an_exception_mid_run_leaves_no_video_and_no_partial_file(tmp_path: Path) -> None:
    rec = VideoRecorder(size=SIZE)

    def fail(done: int) -> None:
        if done == 10:
            raise RuntimeError("boom")

    with pytest.raises(RuntimeError, match="boom"):
        runner.run(grid_config(40), tmp_path / "run", recorders=[rec], progress=fail)
    assert not (tmp_path / "run").exists()
    assert list(tmp_path.rglob("*.mp4")) == []
    assert rec.writer is not None and not rec.writer.tmp.exists()


def frames(n: int, size: tuple[int, int] = SIZE) -> Iterator[np.ndarray]:
    for i in range(n):
        yield np.full((size[1], size[0], 3), (i * 8) % 256, np.uint8)


@pytest.mark.parametrize("interrupt", [RuntimeError, KeyboardInterrupt])
def test_an_exception_inside_the_writer_block_deletes_the_partial_file(
        interrupt: type[BaseException], tmp_path: Path) -> None:
    with pytest.raises(interrupt), VideoWriter(tmp_path / "v.mp4", SIZE, 30) as writer:
        for frame in frames(10):
            writer.write(frame)
        raise interrupt()
    assert list(tmp_path.iterdir()) == []


def _process_state(pid: int) -> str | None:
    """A process's state letter from /proc ('Z' for a zombie), or None if there is none."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return None


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs Linux's /proc")
def test_an_aborted_writer_leaves_no_ffmpeg_not_even_a_zombie(tmp_path: Path) -> None:
    writer = VideoWriter(tmp_path / "v.mp4", SIZE, 30)
    for frame in frames(5):
        writer.write(frame)
    ffmpeg = writer._ffmpeg
    assert ffmpeg is not None and _process_state(ffmpeg.pid) not in (None, "Z")
    writer.abort()
    assert _process_state(ffmpeg.pid) is None
    assert list(tmp_path.iterdir()) == []


def test_the_file_appears_under_its_name_only_when_closed(tmp_path: Path) -> None:
    writer = VideoWriter(tmp_path / "v.mp4", SIZE, 30)
    for frame in frames(5):
        writer.write(frame)
    assert not (tmp_path / "v.mp4").exists()
    writer.close()
    assert [p.name for p in tmp_path.iterdir()] == ["v.mp4"]
    assert imageio_ffmpeg.count_frames_and_secs(str(tmp_path / "v.mp4"))[0] == 5


def test_an_encoder_error_reraises_in_the_caller(tmp_path: Path,
                                                 monkeypatch: pytest.MonkeyPatch) -> None:
    def failing_encoder(path: str, *args: object, **kwargs: object) -> Iterator[None]:
        Path(path).write_bytes(b"partial")
        n = 0
        while True:
            yield
            n += 1
            if n == 3:
                raise OSError("ffmpeg died")

    monkeypatch.setattr(imageio_ffmpeg, "write_frames", failing_encoder)
    writer = VideoWriter(tmp_path / "v.mp4", SIZE, 30, queue_size=1)
    with pytest.raises(OSError, match="ffmpeg died"):
        for frame in frames(50):
            writer.write(frame)
        writer.close()
    assert list(tmp_path.iterdir()) == []


def test_a_frame_of_the_wrong_shape_is_rejected(tmp_path: Path) -> None:
    with VideoWriter(tmp_path / "v.mp4", SIZE, 30) as writer:
        writer.write(next(frames(1)))
        with pytest.raises(ValueError, match=r"\(240, 320, 3\)"):
            writer.write(np.zeros((240, 330, 3), np.uint8))


@pytest.mark.parametrize("size", [(640, 480), (320, 240)])
def test_the_hud_bar_changes_when_a_need_changes(size: tuple[int, int]) -> None:
    def drawn(hunger: float) -> np.ndarray:
        state = HudState({"hunger": hunger, "play": 0.5}, {"hunger": [0.2, 0.7], "play": [0.8]},
                         "hunger", "hunger/S1:p3", 12, 6.0, "moving")
        return draw_hud(np.full((size[1], size[0], 3), 128, np.uint8), state)

    low, high = drawn(0.1), drawn(0.9)
    lay = layout(size)
    x0, y0, x1, y1 = lay.bars["hunger"]
    assert (low[y0:y1, x0:x1] != high[y0:y1, x0:x1]).any()
    px0, py0, px1, py1 = lay.bars["play"]
    assert (low[py0:py1, px0:px1] == high[py0:py1, px0:px1]).all()
    assert (low[lay.height:] == 128).all(), "the HUD draws only into its strip"


@pytest.fixture(scope="module")
def mujoco_physics():
    from embodied_pet.bodies.mujoco.body import MujocoBody

    return MujocoBody().physics


def test_mujoco_frames_reject_an_unknown_camera_listing_the_model_cameras(mujoco_physics) -> None:
    from embodied_pet.bodies.rendering import MujocoFrames

    with pytest.raises(ValueError, match="'overview', 'track', 'chase', 'follow'.*'top'"):
        MujocoFrames(mujoco_physics, SIZE, camera="top")


def test_mujoco_frames_reject_a_size_beyond_the_offscreen_buffer(mujoco_physics) -> None:
    from embodied_pet.bodies.rendering import MujocoFrames

    with pytest.raises(ValueError, match="2560x1440.*1920x1080"):
        MujocoFrames(mujoco_physics, (2560, 1440))


def test_mujoco_frames_need_a_headless_backend(mujoco_physics,
                                               monkeypatch: pytest.MonkeyPatch) -> None:
    from embodied_pet import gl
    from embodied_pet.bodies.rendering import MujocoFrames

    monkeypatch.setattr(gl, "imported_backend", lambda: "glfw")
    with pytest.raises(gl.GLBackendError, match="'glfw'.*gl.select\\(\\) before importing mujoco"):
        MujocoFrames(mujoco_physics, SIZE)


def test_grid_frames_draw_the_pet_food_walls_and_toy_where_the_body_has_them() -> None:
    from embodied_pet.bodies.grid.body import GridBody
    from embodied_pet.bodies.grid.view import ACTIVITY_COLOURS, FOOD_CELL, PLAY, WALL, GridFrames
    from embodied_pet.bodies.grid.world import wall_layout

    body = GridBody(wall_layout())
    body.activity = "eating"
    src = GridFrames(body, SIZE, top=layout(SIZE).height)
    img = src.render()

    def at(cell: tuple[int, int], dx: float = 0.5, dy: float = 0.5) -> tuple[int, ...]:
        x0, y0 = src.cell_origin(*cell)
        return tuple(img[y0 + int(dy * src.cell_px), x0 + int(dx * src.cell_px)])

    assert at(body.cell, 0.3, 0.5) == ACTIVITY_COLOURS["eating"]
    assert at(body.toy, 0.3, 0.5) == PLAY
    assert at(body.layout.walls[0]) == WALL
    assert at(body.layout.food[0], 0.1, 0.5) == FOOD_CELL
    assert at((-1, 0)) == WALL  # the outer wall


def test_the_latest_frame_is_offered_to_other_recorders(tmp_path: Path) -> None:
    rec = VideoRecorder(size=SIZE, every=3)
    seen: list[int] = []

    class Peek:
        def start(self, episode: object, folder: object) -> None:
            assert rec.latest_frame() is None

        def on_tick(self, episode: object) -> None:
            frame = rec.latest_frame()
            assert frame is not None and frame.shape == (SIZE[1], SIZE[0], 3)
            seen.append(id(frame))

        def finish(self, episode: object) -> None: ...
        def abort(self) -> None: ...

    runner.run(grid_config(7), tmp_path / "run", recorders=[rec, Peek()])
    assert len(set(seen)) == 3 and rec.frames == 3  # frames after ticks 1, 4 and 7


def _fake_ffmpeg(folder: Path, script: str) -> Path:
    exe = folder / "ffmpeg"
    exe.write_text(f"#!/bin/sh\n{script}\n")
    exe.chmod(0o755)
    return exe


@pytest.mark.parametrize("script,says", [
    ("exit 3", "(exit status 3)"),  # fails at once: the frames meet a broken pipe
    ("cat > /dev/null; exit 5", "(exit status 5)"),  # takes every frame, fails on the trailer
    ("kill -KILL $$", "(killed by SIGKILL)"),  # as the out-of-memory killer would
])
def test_an_ffmpeg_that_fails_raises_one_line_naming_how_and_leaves_no_file(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, script: str, says: str) -> None:
    monkeypatch.setenv("IMAGEIO_FFMPEG_EXE", str(_fake_ffmpeg(tmp_path, script)))
    out = tmp_path / "out"
    out.mkdir()
    writer = VideoWriter(out / "v.mp4", SIZE, 30)
    with pytest.raises(OSError) as err:
        for frame in frames(40):
            writer.write(frame)
        writer.close()
    text = str(err.value)
    assert text.startswith("ffmpeg stopped encoding v.mp4 " + says) and "\n" not in text, text
    assert list(out.iterdir()) == []


def test_an_overlay_that_raises_is_raised_as_it_is(tmp_path: Path) -> None:
    def broken(frame: np.ndarray) -> None:
        raise ZeroDivisionError("overlay bug")

    writer = VideoWriter(tmp_path / "v.mp4", SIZE, 30)
    with pytest.raises(ZeroDivisionError, match="overlay bug"):
        for frame in frames(20):
            writer.write(frame, broken)
        writer.close()
    assert list(tmp_path.iterdir()) == []
