"""Runs one episode of the agent on a body and writes the run folder (DESIGN section 6)."""

from __future__ import annotations

import functools
import platform
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

from embodied_pet import config as config_mod
from embodied_pet.bodies.factory import make_body
from embodied_pet.core.agent import Agent
from embodied_pet.core.arbiter import Arbiter
from embodied_pet.core.conditions import Tolerance
from embodied_pet.core.library import StepLibrary
from embodied_pet.core.trace import Trace
from embodied_pet.record.episode import EpisodeTable, RunFolder, columns


class Recorder(Protocol):
    """Something that watches an episode: video, rerun. Files go into the run folder."""

    def start(self, episode: Episode, folder: RunFolder) -> None: ...
    def on_tick(self, episode: Episode) -> None: ...
    def finish(self, episode: Episode) -> None: ...
    def abort(self) -> None: ...


@dataclass
class Episode:
    """Everything one run is made of."""

    config: dict[str, Any]
    library: StepLibrary
    body: Any
    agent: Agent
    trace: Trace
    table: EpisodeTable
    summary: dict[str, Any] = field(default_factory=dict)

    @property
    def needs(self) -> tuple[str, ...]:
        """The library's needs, in the order of the episode table's columns."""
        return self.library.needs

    @functools.cached_property
    def process_names(self) -> tuple[str, ...]:
        """The library's processes, in priority order of declaration."""
        return tuple(p.name for p in self.library.processes)

    @property
    def thresholds(self) -> dict[str, Sequence[float]]:
        """Threshold levels per need, for figures and overlays."""
        out: dict[str, list[float]] = {}
        for need, level in self.agent.arbiter.thresholds:
            out.setdefault(need, []).append(level)
        return dict(out)


def build(cfg: dict[str, Any], record_trace: bool = True) -> Episode:
    """Library, body, agent and trace for a validated configuration.

    Raises:
        LibraryError: the body lacks a primitive or a need the library uses.
    """
    library = config_mod.library(cfg)
    body = make_body(cfg)
    library.check(body.primitives, body.need_names, cfg["body"])
    trace = Trace(enabled=record_trace, detail=cfg["trace_detail"])
    arbiter = Arbiter(config_mod.policies(cfg), trace)
    agent = Agent(body, library.make_processes(), arbiter, trace,
                  Tolerance(heading_deg=cfg["heading_tolerance_deg"]), library.derived_needs)
    table = EpisodeTable(columns(library.needs, [p.name for p in library.processes],
                                 body.extra_columns))
    return Episode(cfg, library, body, agent, trace, table)


def step(ep: Episode) -> None:
    """One tick of the agent, recorded as a row of the episode table."""
    agent, body = ep.agent, ep.body
    t = agent.tick_count
    agent.tick()
    x, y, hx, hy = body.pose()
    active = agent.arbiter.active_process
    ep.table.append((t, body.time, *(agent.need(n) for n in ep.needs),
                     *(active == p for p in ep.process_names),
                     x, y, hx, hy, agent.activity, agent.path, *body.extras()))


def run(cfg: dict[str, Any], out: str | Path, recorders: Sequence[Recorder] = (),
        progress: Callable[[int], None] | None = None) -> Episode:
    """Run an episode and write its folder; nothing reaches ``out`` if anything fails.

    Args:
        cfg: a validated configuration.
        out: the run folder.
        recorders: video or rerun writers that also watch the episode.
        progress: called with the number of ticks done after each tick.
    """
    ep = build(cfg)
    started: list[Recorder] = []
    try:
        with RunFolder(out) as folder:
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
            write_artifacts(ep, folder)
    except BaseException:
        for rec in started:
            rec.abort()
        raise
    finally:
        close = getattr(ep.body, "close", None)
        if close is not None:
            close()
    return ep


def recorders_for(cfg: dict[str, Any]) -> list[Recorder]:
    """The video and rerun recorders a configuration asks for (imported only when asked)."""
    rec = cfg["record"]
    out: list[Recorder] = []
    video = None
    if rec["video"]:
        from embodied_pet.record.video_recorder import VideoRecorder

        video = VideoRecorder(camera=rec["camera"], size=tuple(rec["size"]), fps=rec["fps"],
                              every=rec["video_every"], quality=rec["quality"])
        out.append(video)
    if rec["rerun"]:
        from embodied_pet.record.rerun_log import RerunRecorder

        frames = video.latest_frame if (video is not None and rec["rerun_images"]) else None
        every = rec["video_every"]  # an image on ticks the video rendered, about every 10 ticks
        out.append(RerunRecorder(images=rec["rerun_images"], frame_source=frames,
                                 image_every=every * max(1, round(10 / every))))
    return out


def write_artifacts(ep: Episode, folder: RunFolder) -> None:
    """episode.csv, trace.jsonl, config.json, the figures, and what the body adds (model.xml)."""
    from embodied_pet.record.figures import fig4_needs, fig5_occurrences

    folder.write_text("episode.csv", ep.table.to_csv())
    folder.write_jsonl("trace.jsonl", ep.trace.events)
    folder.write_json("config.json", resolved_config(ep))
    body_name = ep.config["body"]
    processes = [(p.name, p.need, p.activity) for p in ep.library.processes]
    fig4_needs(ep.table, ep.thresholds, folder.file("fig4_needs.png"),
               title=f"Needs and process triggers ({body_name} pet, seed {ep.config['seed']})",
               processes=processes)
    geo = ep.body.figure_geometry()
    names = [p.activity for p in ep.library.processes if p.activity]
    activities = " and ".join(filter(None, (", ".join(names[:-1]), names[-1]))) if names else "-"
    fig5_occurrences(ep.table, geo["food"], geo["extent"], geo["cell"],
                     folder.file("fig5_occurrences.png"), walls=geo["walls"],
                     title=f"Occurrences of {activities} ({body_name} pet)", processes=processes)
    write_extra = getattr(ep.body, "write_artifacts", None)
    if write_extra is not None:
        write_extra(folder)


def resolved_config(ep: Episode) -> dict[str, Any]:
    """The configuration as run, with the room (and its cell size) and the software versions."""
    from embodied_pet import __version__

    room = {**ep.body.describe(), "cell": ep.body.figure_geometry()["cell"]}
    return {"config": ep.config, "seed": ep.config["seed"], "room": room,
            "versions": {"embodied_pet": __version__, "python": platform.python_version()}}


def simulate(cfg: dict[str, Any]) -> Episode:
    """Run a whole episode in memory (no run folder, no recorders); the agent is closed."""
    ep = build(cfg)
    for _ in range(cfg["ticks"]):
        step(ep)
    ep.agent.close()
    return ep
