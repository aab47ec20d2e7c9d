"""Playback speed: frames at their true simulated times inside the ticks; clips of a stretch."""

from __future__ import annotations

import math
import subprocess
import sys

import imageio_ffmpeg
import numpy as np
import pytest

from embodied_pet import config, runner
from embodied_pet.bodies.grid.body import GridBody
from embodied_pet.bodies.grid.view import GridFrames
from embodied_pet.record.frame_clock import FrameClock
from embodied_pet.record.video_recorder import VideoRecorder

PET_LENGTH = 0.245  # m (models/README.md)


class Watched(VideoRecorder):
    """A VideoRecorder that notes where the pet is in every frame it writes."""

    poses: list[tuple[float, float, float]]

    def _write(self, frame: np.ndarray, state) -> None:
        x, y, _, _ = self._episode.body.pose()
        self.poses.append((self._episode.body.time, x, y))
        super()._write(frame, state)


@pytest.mark.slow
def test_a_real_time_clip_has_its_frames_and_the_pet_moves_little_between_them(tmp_path):
    cfg = config.validate({**config.defaults(), "ticks": 70, "seed": 2})
    rec = Watched(size=(320, 240), fps=30, speed=1.0, ticks=(40, 60))
    rec.poses = []
    runner.run(cfg, tmp_path / "run", recorders=[rec])
    frames, _ = imageio_ffmpeg.count_frames_and_secs(str(tmp_path / "run" / "video.mp4"))
    assert abs(frames - (60 - 40) * 0.5 * 30) <= 1
    times = [t for t, _, _ in rec.poses]
    assert 20.0 - 1e-6 <= times[0] <= 20.05 and times[-1] <= 30.0 + 1e-6  # ticks 40..59
    steps = [math.hypot(b[1] - a[1], b[2] - a[2]) for a, b in zip(rec.poses, rec.poses[1:])]
    assert max(steps) < PET_LENGTH / 4
    gaps = np.diff(times)
    assert gaps.max() < 2 / 30 and gaps.mean() == pytest.approx(1 / 30, rel=0.05)


@pytest.mark.slow
def test_the_cli_takes_a_speed_and_a_stretch_of_ticks(tmp_path):
    out = tmp_path / "run"
    res = subprocess.run([sys.executable, "-m", "embodied_pet", "run", "--body", "grid",
                          "--ticks", "30", "--speed", "2", "--video-ticks", "10:20", "--fps", "10",
                          "--no-rerun", "--quiet", "--out", str(out)],
                         capture_output=True, text=True, check=False)
    assert res.returncode == 0, res.stderr
    frames, _ = imageio_ffmpeg.count_frames_and_secs(str(out / "video.mp4"))
    assert frames == 10 * 1.0 * 10 / 2  # 10 grid ticks of 1 s at 10 fps, twice real time


@pytest.mark.parametrize("arg", ["--video-ticks=20:10", "--video-ticks=a:b", "--speed=0"])
def test_a_bad_speed_or_stretch_exits_2(tmp_path, arg):
    res = subprocess.run([sys.executable, "-m", "embodied_pet", "run", "--body", "grid",
                          "--quiet", "--out", str(tmp_path / "run"), arg],
                         capture_output=True, text=True, check=False)
    assert res.returncode == 2 and len(res.stderr.strip().splitlines()) == 1
    assert ("video_ticks" in res.stderr or "video-ticks" in res.stderr or "speed" in res.stderr)


def test_the_grid_pet_is_drawn_part_of_the_way_along_its_move():
    body = GridBody(seed=0)
    frames = GridFrames(body, (640, 480))
    src = body.cell
    body.cell = (src[0] + 1, src[1])  # it moved one cell east in the last tick

    def centre(part: float) -> float:
        img = frames.render([(*src, "moving"), (*body.cell, "moving")], part=part).astype(int)
        dark = np.all(np.abs(img - (40, 40, 40)) < 3, axis=2)  # the pet's body colour
        return float(np.nonzero(dark)[1].mean())

    a, half, b = centre(0.0), centre(0.5), centre(1.0)
    assert b - a == pytest.approx(frames.cell_px, abs=1.5)
    assert half == pytest.approx((a + b) / 2, abs=1.5)


def test_the_clock_gives_each_frame_once_at_its_time_and_nothing_outside_the_stretch():
    clock = FrameClock(fps=10, speed=1.0, ticks=(2, 4))
    assert clock.due(1, 0.5, 1.0, 0.5) == []  # before the stretch
    got = []
    for tick, start in ((2, 1.0), (3, 1.5)):
        for k in range(1, 26):
            got += [(tick, round(p, 3)) for p in clock.due(tick, start, start + k * 0.02, 0.5)]
    assert got == [(2, p / 5) for p in range(5)] + [(3, p / 5) for p in range(5)]
    assert clock.due(4, 2.0, 2.5, 0.5) == [] and clock.frames(10, 0.5) == 10
