"""video.mp4 plays everywhere (index first, BT.709, a keyframe a second) and the overlay says why."""

from __future__ import annotations

import re
import struct
import subprocess
from pathlib import Path

import imageio_ffmpeg
import numpy as np
import pytest

from embodied_pet import config, runner
from embodied_pet.core.trace import Trace
from embodied_pet.record.explain import Explainer, why_text
from embodied_pet.record.hud import HudState, draw_hud, layout
from embodied_pet.record.video_recorder import POSTER_NAME, VideoRecorder


@pytest.fixture(scope="module")
def grid_video(tmp_path_factory) -> Path:
    """A grid run (wall layout: walls block moves, so there are conflicts) with video."""
    out = tmp_path_factory.mktemp("video") / "run"
    cfg = config.validate({**config.defaults(), "body": "grid", "ticks": 120,
                           "grid": {**config.defaults()["grid"], "layout": "wall",
                                    "initial_hunger": 0.75}})
    runner.run(cfg, out, recorders=[VideoRecorder(size=(320, 240), fps=10)])
    return out


def top_level_boxes(path: Path) -> list[str]:
    data, boxes, i = path.read_bytes(), [], 0
    while i + 8 <= len(data):
        size, kind = struct.unpack(">I4s", data[i:i + 8])
        if size == 1:
            size = struct.unpack(">Q", data[i + 8:i + 16])[0]
        boxes.append(kind.decode("latin-1"))
        i += size if size else len(data)
    return boxes


def test_the_index_comes_before_the_data(grid_video):
    boxes = top_level_boxes(grid_video / "video.mp4")
    assert "moov" in boxes and "mdat" in boxes and boxes.index("moov") < boxes.index("mdat")


def test_the_video_is_tagged_bt709_and_decodes_without_error(grid_video):
    ffmpeg = imageio_ffmpeg.get_ffmpeg_exe()
    info = subprocess.run([ffmpeg, "-hide_banner", "-i", str(grid_video / "video.mp4")],
                          capture_output=True, text=True, check=False).stderr
    assert re.search(r"yuv420p\(tv, bt709(/bt709/bt709)?", info), info
    decode = subprocess.run([ffmpeg, "-v", "error", "-i", str(grid_video / "video.mp4"), "-f",
                             "null", "-"], capture_output=True, text=True, check=False)
    assert decode.returncode == 0 and decode.stderr == ""


def test_a_keyframe_starts_every_second(grid_video):
    ffmpeg = imageio_ffmpeg.get_ffmpeg_exe()
    out = subprocess.run([ffmpeg, "-hide_banner", "-skip_frame", "nokey", "-i",
                          str(grid_video / "video.mp4"), "-vf", "showinfo", "-f", "null", "-"],
                         capture_output=True, text=True, check=False).stderr
    times = [float(t) for t in re.findall(r"pts_time:([\d.]+)", out)]
    assert times == [float(i) for i in range(12)]  # 120 frames at 10 fps


def test_a_poster_frame_lies_beside_the_video(grid_video):
    from PIL import Image

    poster = np.asarray(Image.open(grid_video / POSTER_NAME))
    assert poster.shape == (240, 320, 3) and poster.std() > 20


def test_the_overlay_says_why_after_a_conflict():
    trace = Trace()
    explainer = Explainer(trace, frozenset({"p3", "p4", "p5", "p6"}), hold_ticks=30)
    trace.tick = 10
    trace.emit("conflict", step="S3", path="hunger/S0/S1/S2/S3", source="p6", expected=1,
               observed=0)
    trace.emit("adaptation", step="S3", path="hunger/S0/S1/S2/S3", action="recompose",
               detail="p6 blocked: recompose S3 as p3 instead of p6")
    trace.emit("threshold", need="hunger", threshold=0.7, direction="up", value=0.71)
    assert explainer.why(25) == "S3: p6 blocked -> recompose: p6 blocked: recompose S3 as p3 " \
                                "instead of p6"
    assert explainer.crossed(25) == {"hunger": [0.7]}
    assert explainer.why(41) == "" and explainer.crossed(41) == {}  # held for 30 ticks


def test_the_why_row_and_a_crossed_threshold_are_drawn():
    size = (640, 480)
    state = HudState(needs={"hunger": 0.72, "play": 0.1}, thresholds={"hunger": [0.7, 0.2]},
                     active="hunger", step="hunger/S0/S1/S2/S3:p3", tick=3, time=1.5)
    plain = draw_hud(np.zeros((480, 640, 3), np.uint8), state)
    told = draw_hud(np.zeros((480, 640, 3), np.uint8), HudState(
        **{**state.__dict__, "why": why_text({"step": "S3", "source": "p3", "observed": 0,
                                               "expected": 1}, None, frozenset({"p3"})),
           "crossed": {"hunger": [0.7]}}))
    lay = layout(size)
    why_row = slice(lay.rows[-1], lay.height)
    assert plain[why_row].max() < told[why_row].max()
    x0, y0, x1, y1 = lay.bars["hunger"]
    tick_x = x0 + round(0.7 * (x1 - x0))
    yellow = told[y0:y1, tick_x - 3:tick_x + 4]
    assert (yellow == (255, 214, 0)).all(axis=2).any()
    assert not (plain[y0:y1, tick_x - 3:tick_x + 4] == (255, 214, 0)).all(axis=2).any()
