"""Runs one episode and writes its run folder (DESIGN section 6): the episode table and the
trace as the run goes, then ``config.json``, the figures and the body's own files; the video and
the recording from their recorders."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, Protocol

from embodied_pet import config as config_mod
from embodied_pet import interrupts
from embodied_pet.bodies.contract import Folder
from embodied_pet.record.watch import Recorder
from embodied_pet.runner.episode import Episode, build, failure, resolved_config, step
from embodied_pet.runner.figure_process import FigureJob, draw
from embodied_pet.runner.folder import RunFolder


def run(cfg: dict[str, Any], out: str | Path, recorders: Sequence[Recorder] = (),
        progress: Callable[[int], None] | None = None, keep_failed: bool = False,
        unique: bool = False, figures: Callable[[FigureJob], None] = draw) -> Episode:
    """Run an episode and write its folder; nothing reaches ``out`` if anything fails.

    The episode table and the trace stream to their files in the run's temporary folder as the
    run goes, so memory does not grow with the episode.

    Args:
        cfg: a validated configuration.
        out: the run folder.
        recorders: video or rerun writers that also watch the episode.
        progress: called with the number of ticks done after each tick.
        keep_failed: keep a failed run's partial folder as ``<out>.failed/`` with the trace so
            far and ``failure.json``.
        unique: if ``out`` exists or another run holds it, write ``<out>-2``, ``<out>-3``...
        figures: draws the figures (see :func:`write_artifacts`).

    Returns:
        The episode; ``episode.folder`` is the run folder written.
    """
    started: list[Recorder] = []
    ep: Episode | None = None
    with RunFolder(out, keep_failed=keep_failed, unique=unique) as folder, \
            open(folder.file("episode.csv"), "w", newline="") as table_sink, \
            open(folder.file("trace.jsonl"), "w") as trace_sink:
        try:
            ep = build(cfg, table_sink=table_sink, trace_sink=trace_sink)
            for rec in recorders:
                started.append(rec)  # aborted on failure, even when start() itself fails
                rec.start(ep, folder)
            for i in range(cfg["ticks"]):
                step(ep)
                for rec in recorders:
                    rec.on_tick(ep)
                if progress is not None:
                    progress(i + 1)
            ep.agent.close()
            for rec in recorders:
                rec.finish(ep)
            table_sink.close()
            trace_sink.close()
            write_artifacts(ep, folder, figures)
        except BaseException as exc:
            with interrupts.critical():  # a second signal does not cut the clean-up short
                for rec in started:
                    rec.abort()
                folder.fail(failure(ep, exc))
            raise
    assert ep is not None
    ep.folder = folder.path
    return ep


def recorders_for(cfg: dict[str, Any]) -> list[Recorder]:
    """The video and rerun recorders a configuration asks for (imported only when asked)."""
    run = config_mod.typed(cfg)
    rec = run.record
    out: list[Recorder] = []
    video = None
    if rec.video:
        from embodied_pet.record.video_recorder import VideoRecorder

        video = VideoRecorder(camera=run.camera, size=rec.size, fps=rec.fps,
                              every=rec.video_every, quality=rec.quality, speed=rec.speed,
                              ticks=rec.video_ticks)
        out.append(video)
    if rec.rerun:
        from embodied_pet.record.rerun_log import RerunRecorder

        frames = video.latest_frame if (video is not None and rec.rerun_images) else None
        every = rec.video_every  # an image on ticks the video rendered, about every 10 ticks
        out.append(RerunRecorder(images=rec.rerun_images, frame_source=frames,
                                 image_every=every * max(1, round(10 / every))))
    return out


class ArtifactFolder(Folder, Protocol):
    """Where an episode's files go: a run folder, or one body's part of a side-by-side pair."""

    def write_json(self, name: str, data: Any) -> Path: ...


def write_artifacts(ep: Episode, folder: ArtifactFolder,
                    figures: Callable[[FigureJob], None] = draw) -> None:
    """config.json, the figures (from the streamed episode.csv; unless ``record.figures`` is
    off) and what the body adds (model.xml); episode.csv and trace.jsonl are already written.

    Args:
        figures: draws Fig. 4 and Fig. 5 (here, by default; ``embodied-pet run`` passes a
            :class:`FigureProcess`'s ``draw``, which draws them in a process started earlier).
    """
    folder.write_json("config.json", resolved_config(ep))
    if ep.config["record"]["figures"]:
        _figures(ep, folder, figures)
    ep.body.write_artifacts(folder)


def _figures(ep: Episode, folder: ArtifactFolder, figures: Callable[[FigureJob], None]) -> None:
    geo = ep.body.figure_geometry()
    figures(FigureJob(
        episode=folder.file("episode.csv"),
        processes=[(p.name, p.need, p.activity) for p in ep.library.processes],
        cell=geo["cell"], thresholds={k: list(v) for k, v in ep.thresholds.items()},
        food=geo["food"], extent=geo["extent"], walls=geo["walls"],
        fig4=folder.file("fig4_needs.png"), fig5=folder.file("fig5_occurrences.png"),
        body=ep.body_name, seed=ep.config["seed"]))
