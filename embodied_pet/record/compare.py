"""The same step library on both bodies, side by side in one video, time-aligned by tick.

``embodied-pet compare`` steps a grid episode and a MuJoCo episode of the same library and seed
together, tick for tick, and writes ``compare.mp4``: the grid panel on the left, the MuJoCo panel
on the right, each with its overlay (needs, process, the process's steps with the running ones
bright, why). When both bodies run the same process the two step rows list the same steps: a
viewer sees the very same step objects take turns on both bodies. Each body's episode files go
to ``grid/`` and ``mujoco/`` beside the video.
"""

from __future__ import annotations

import copy
import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from embodied_pet import runner
from embodied_pet.record.explain import HOLD_SECONDS
from embodied_pet.record.frame_clock import FrameClock
from embodied_pet.record.hud import draw_hud
from embodied_pet.record.run_folder import RunFolder
from embodied_pet.record.video import VideoWriter
from embodied_pet.record.video_recorder import POSTER_NAME, Panel, write_png

BODIES = ("grid", "mujoco")
VIDEO_NAME = "compare.mp4"


class _Subfolder:
    """A folder inside a run folder, for the files of one body's episode."""

    def __init__(self, folder: RunFolder, name: str) -> None:
        self.folder, self.name = folder, name
        Path(folder.file(name)).mkdir(parents=True, exist_ok=True)

    def file(self, name: str) -> Path:
        return self.folder.file(f"{self.name}/{name}")

    def write_text(self, name: str, text: str) -> Path:
        path = self.file(name)
        path.write_text(text)
        return path

    def write_json(self, name: str, data: Any) -> Path:
        return self.write_text(name, json.dumps(data, indent=2, sort_keys=True) + "\n")


def compare(cfg: dict[str, Any], out: str | Path, size: tuple[int, int] = (640, 480),
            progress: Callable[[int], None] | None = None) -> Path:
    """Run the configuration on both bodies and write the side-by-side video into ``out``.

    Both episodes take tick ``t`` before a frame of tick ``t`` is drawn; with a playback speed
    the frames fall inside the MuJoCo pet's ticks (at its control periods) and the grid pet is
    drawn the same part of the way along its move, so the panels stay aligned by tick.

    Args:
        cfg: a validated configuration (its ``body`` is ignored; ``record`` gives the fps, the
            speed or the ticks per frame, the stretch of ticks, the MuJoCo camera, quality).
        out: the folder to write (atomically, like a run folder).
        size: (width, height) of each panel; the video is twice as wide.
        progress: called with the ticks done after each tick.

    Returns:
        The folder written.
    """
    rec = cfg["record"]
    stretch = tuple(rec["video_ticks"]) if rec["video_ticks"] else None
    clock = FrameClock(rec["fps"], rec["video_every"], rec["speed"], stretch)  # type: ignore[arg-type]
    with RunFolder(out) as folder:
        subs = {b: _Subfolder(folder, b) for b in BODIES}
        sinks = []
        episodes = {}
        panels: dict[str, Panel] = {}
        writer = None
        try:
            for body in BODIES:
                bcfg = copy.deepcopy(cfg)
                bcfg["body"] = body
                table = open(subs[body].file("episode.csv"), "w", newline="")  # noqa: SIM115
                trace = open(subs[body].file("trace.jsonl"), "w")  # noqa: SIM115
                sinks += [table, trace]
                episodes[body] = runner.build(bcfg, table_sink=table, trace_sink=trace)
            grid, mujoco = episodes["grid"], episodes["mujoco"]
            length = mujoco.body.tick_seconds  # the clock runs on the MuJoCo pet's time
            hold = HOLD_SECONDS * clock.ticks_per_video_second(length)
            panels = {b: Panel(ep, size, rec["camera"], rec["quality"], hold_ticks=hold,
                               chain=True) for b, ep in episodes.items()}
            writer = VideoWriter(folder.file(VIDEO_NAME), (2 * size[0], size[1]), rec["fps"])
            poster = (clock.frames(cfg["ticks"], length) // 2, Path(folder.file(POSTER_NAME)))
            start = [mujoco.body.time]

            def draw(tick: int, parts: list[float]) -> None:
                for part in parts:
                    (left, hud_l), (right, hud_r) = (panels["grid"].picture(tick, part),
                                                     panels["mujoco"].picture(tick))
                    save = writer.frames == poster[0]  # type: ignore[union-attr]

                    def finish(image: np.ndarray, a: Any = hud_l, b: Any = hud_r,
                               save: bool = save) -> None:  # in the encoder thread
                        draw_hud(image[:, :size[0]], a)
                        draw_hud(image[:, size[0]:], b)
                        if save:
                            write_png(image, poster[1])

                    writer.write(np.hstack([left, right]), finish)  # type: ignore[union-attr]

            if clock.speed is not None:
                mujoco.body.watch_periods(lambda: draw(
                    mujoco.agent.tick_count,
                    clock.due(mujoco.agent.tick_count, start[0], mujoco.body.time, length)))
            for t in range(cfg["ticks"]):
                runner.step(grid)
                runner.step(mujoco)
                if clock.speed is None:
                    draw(t, clock.due(t, start[0], mujoco.body.time, length))
                start[0] = mujoco.body.time
                if progress is not None:
                    progress(t + 1)
            mujoco.body.watch_periods(None)
            for ep in episodes.values():
                ep.agent.close()
            writer.close()
            for s in sinks:
                s.close()
            for body, ep in episodes.items():
                runner.write_artifacts(ep, subs[body])  # type: ignore[arg-type]
        except BaseException:
            if writer is not None:
                writer.abort()
            raise
        finally:
            for panel in panels.values():
                panel.close()
            for s in sinks:
                s.close()
    return folder.path
