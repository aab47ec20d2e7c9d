"""The same step library on two to four bodies, side by side in one video, aligned by tick.

``embodied-pet compare`` steps an episode of the same library and seed on each body together,
tick for tick, and writes ``compare.mp4``: one panel per body, left to right in the order given
(by default the grid pet, then the MuJoCo pet), each with its overlay (needs, process, the
process's steps with the running ones bright, why). When the bodies run the same process their
step rows list the same steps: a viewer sees the very same step objects take turns on every
body. Each body's episode files go to a folder named after the body, beside the video.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from embodied_pet import config as config_mod
from embodied_pet.bodies import registry
from embodied_pet.errors import ConfigError
from embodied_pet.record.explain import HOLD_SECONDS
from embodied_pet.record.frame_clock import FrameClock
from embodied_pet.record.hud import HudState, draw_hud
from embodied_pet.record.video import VideoWriter
from embodied_pet.record.video_recorder import POSTER_NAME, Panel, write_png
from embodied_pet.runner.episode import Episode, build, step
from embodied_pet.runner.folder import RunFolder
from embodied_pet.runner.runs import write_artifacts

VIDEO_NAME = "compare.mp4"
MAX_PANELS = 4
"""The most bodies one compare video shows (each panel is a full video frame wide)."""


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


def body_configs(cfg: dict[str, Any], bodies: Sequence[str]) -> list[dict[str, Any]]:
    """``cfg`` for each body (its section added where ``cfg`` has none), validated.

    Raises:
        ConfigError: fewer than two or more than :data:`MAX_PANELS` bodies, one named twice, or
            a field a body refuses.
    """
    pairs = registry.get_all(bodies)
    if not 2 <= len(bodies) <= MAX_PANELS or len(pairs) != len(bodies):
        raise ConfigError(f"compare puts two to {MAX_PANELS} different bodies side by side, got "
                          f"{list(bodies)}: give them comma-separated, e.g. grid,mujoco or "
                          "grid,mujoco,dog")
    out = []
    for spec, kind in pairs:
        bcfg = config_mod.for_body(cfg, spec)
        if not kind.cameras:  # the camera is the other body's
            bcfg["record"]["camera"] = None
        out.append(config_mod.validate(bcfg))
    return out


def compare(cfg: dict[str, Any], out: str | Path, size: tuple[int, int] = (640, 480),
            progress: Callable[[int], None] | None = None,
            bodies: Sequence[str] = registry.DEFAULT_BODIES) -> Path:
    """Run the configuration on each body and write the side-by-side video into ``out``.

    Every episode takes tick ``t`` before a frame of tick ``t`` is drawn. The video's clock runs
    on the time of the last body with control periods (the MuJoCo pet, the dog; else the last
    body): with a playback speed the frames fall inside its ticks, at its control periods, and
    the other bodies are drawn the same part of the way along their moves, so the panels stay
    aligned by tick.

    Args:
        cfg: a validated configuration (its ``body`` is ignored; ``record`` gives the fps, the
            speed or the ticks per frame, the stretch of ticks, the camera, quality).
        out: the folder to write (atomically, like a run folder).
        size: (width, height) of each panel; the video is as many panels wide as bodies.
        progress: called with the ticks done after each tick.
        bodies: two to :data:`MAX_PANELS` bodies, left to right: registered names or plug-ins.

    Returns:
        The folder written.

    Raises:
        ConfigError: fewer than two or too many bodies, or a body without a view.
    """
    configs = body_configs(cfg, bodies)
    rec = config_mod.typed(configs[0]).record  # what all share
    clock = FrameClock(rec.fps, rec.video_every, rec.speed, rec.video_ticks)
    with RunFolder(out) as folder:
        sinks = []
        episodes: list[tuple[Episode, _Subfolder]] = []
        panels: list[Panel] = []
        writer = None
        try:
            for bcfg in configs:
                sub = _Subfolder(folder, config_mod.typed(bcfg).kind.name)
                table = open(sub.file("episode.csv"), "w", newline="")  # noqa: SIM115
                trace = open(sub.file("trace.jsonl"), "w")  # noqa: SIM115
                sinks += [table, trace]
                episodes.append((build(bcfg, table_sink=table, trace_sink=trace), sub))
            timed = [ep for ep, _ in episodes if ep.body.watch_periods(None)]
            clocked = (timed or [ep for ep, _ in episodes])[-1]  # whose time the clock runs on
            length = clocked.body.tick_seconds
            hold = HOLD_SECONDS * clock.ticks_per_video_second(length)
            panels = [Panel(ep, size, ep.run.camera, rec.quality, hold_ticks=hold, chain=True)
                      for ep, _ in episodes]
            writer = VideoWriter(folder.file(VIDEO_NAME), (len(panels) * size[0], size[1]),
                                 rec.fps)
            poster = (clock.frames(cfg["ticks"], length) // 2, Path(folder.file(POSTER_NAME)))
            start = [clocked.body.time]

            def draw(tick: int, parts: list[float]) -> None:
                for part in parts:
                    pictures = [p.picture(tick, part) for p in panels]
                    save = writer.frames == poster[0]  # type: ignore[union-attr]

                    def finish(image: np.ndarray,
                               huds: tuple[HudState | None, ...] = tuple(h for _, h in pictures),
                               save: bool = save) -> None:
                        # in the encoder thread
                        for i, hud in enumerate(huds):
                            if hud is not None:
                                draw_hud(image[:, i * size[0]:(i + 1) * size[0]], hud)
                        if save:
                            write_png(image, poster[1])

                    writer.write(np.hstack([f for f, _ in pictures]),  # type: ignore[union-attr]
                                 finish)

            if clock.speed is not None:
                clocked.body.watch_periods(lambda: draw(
                    clocked.agent.tick_count,
                    clock.due(clocked.agent.tick_count, start[0], clocked.body.time, length)))
            for t in range(cfg["ticks"]):
                for ep, _ in episodes:
                    step(ep)
                if clock.speed is None:
                    draw(t, clock.due(t, start[0], clocked.body.time, length))
                start[0] = clocked.body.time
                if progress is not None:
                    progress(t + 1)
            clocked.body.watch_periods(None)
            for ep, _ in episodes:
                ep.agent.close()
            writer.close()
            for s in sinks:
                s.close()
            for ep, sub in episodes:
                write_artifacts(ep, sub)
        except BaseException:
            if writer is not None:
                writer.abort()
            raise
        finally:
            for panel in panels:
                panel.close()
            for s in sinks:
                s.close()
    return folder.path
