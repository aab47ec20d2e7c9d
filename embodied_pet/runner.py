"""Runs one episode of the agent on a body and writes the run folder (DESIGN section 6)."""

from __future__ import annotations

import functools
import platform
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any, Protocol

from embodied_pet import config as config_mod
from embodied_pet.bodies.factory import make_body
from embodied_pet.core.agent import Agent
from embodied_pet.core.arbiter import Arbiter
from embodied_pet.core.conditions import Tolerance
from embodied_pet.core.library import StepLibrary
from embodied_pet.core.trace import Trace
from embodied_pet.record.episode import EpisodeTable, columns
from embodied_pet.record.run_folder import RunFolder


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
    folder: Path | None = None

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


def build(cfg: dict[str, Any], record_trace: bool = True, table_sink: IO[str] | None = None,
          trace_sink: IO[str] | None = None) -> Episode:
    """Library, body, agent and trace for a validated configuration.

    Args:
        cfg: the configuration; ``cfg["trace"]`` says how much the trace records.
        record_trace: False turns the trace off whatever the configuration says.
        table_sink, trace_sink: files the episode table and the trace stream to as the run
            goes (then only recent rows, and no events, stay in memory); None keeps them all.

    Raises:
        LibraryError: the body lacks a primitive or a need the library uses.
    """
    library = config_mod.library(cfg)
    body = make_body(cfg)
    library.check(body.primitives, body.need_names, cfg["body"])
    trace = make_trace(cfg, record_trace, trace_sink)
    if hasattr(body, "report") and trace.enabled:  # the body's watchdogs and faults
        body.report = lambda kind, fields: trace.emit(kind, **fields)
    agent = make_agent(cfg, library, body, trace)
    table = EpisodeTable(columns(library.needs, [p.name for p in library.processes],
                                 body.extra_columns), sink=table_sink)
    return Episode(cfg, library, body, agent, trace, table)


def make_trace(cfg: dict[str, Any], record: bool = True, sink: IO[str] | None = None) -> Trace:
    """The trace a configuration asks for (``cfg["trace"]``; ``record`` False turns it off),
    streamed to ``sink`` (then no event stays in memory) or kept."""
    mode = cfg["trace"] if record else "off"
    return Trace(enabled=mode != "off", detail=mode == "full", sink=sink, keep=sink is None)


def make_agent(cfg: dict[str, Any], library: StepLibrary, body: Any, trace: Trace,
               derived: bool = True) -> Agent:
    """The library's agent on ``body``: fresh processes, the configured arbiter and tolerance.

    Args:
        derived: the agent updates the library's derived needs; False when someone else does
            (an environment, whose observation carries them).
    """
    arbiter = Arbiter(config_mod.policies(cfg), trace)
    return Agent(body, library.make_processes(), arbiter, trace,
                 Tolerance(heading_deg=cfg["heading_tolerance_deg"]),
                 library.derived_needs if derived else ())


def episode_row(tick: int, body: Any, need: Callable[[str], float], needs: Sequence[str],
                active: str | None, processes: Sequence[str], activity: str,
                path: str) -> tuple[Any, ...]:
    """One row of episode.csv: the tick, the body's time, each need, each process's state,
    the pose, the activity, the step path and the body's own columns."""
    x, y, hx, hy = body.pose()
    return (tick, body.time, *(need(n) for n in needs), *(active == p for p in processes),
            x, y, hx, hy, activity, path, *body.extras())


def step(ep: Episode) -> None:
    """One tick of the agent, recorded as a row of the episode table."""
    agent = ep.agent
    t = agent.tick_count
    agent.tick()
    ep.table.append(episode_row(t, ep.body, agent.need, ep.needs, agent.arbiter.active_process,
                                ep.process_names, agent.activity, agent.path))


def run(cfg: dict[str, Any], out: str | Path, recorders: Sequence[Recorder] = (),
        progress: Callable[[int], None] | None = None, keep_failed: bool = False,
        unique: bool = False) -> Episode:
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
            write_artifacts(ep, folder)
        except BaseException as exc:
            for rec in started:
                rec.abort()
            folder.fail(failure(ep, exc))
            raise
    assert ep is not None
    ep.folder = folder.path
    return ep


def failure(ep: Episode | None, exc: BaseException) -> dict[str, Any]:
    """What ``failure.json`` says: the error, where the episode stood, its last row."""
    info: dict[str, Any] = {"error": f"{type(exc).__name__}: {exc}"}
    if ep is not None:
        info.update(tick=ep.agent.tick_count, sim_time=ep.body.time,
                    needs={n: ep.agent.need(n) for n in ep.needs},
                    active=ep.agent.arbiter.active_process, step=ep.agent.path)
        if ep.table.rows:
            info["last_row"] = dict(zip(ep.table.columns, ep.table.rows[-1], strict=True))
    return info


def recorders_for(cfg: dict[str, Any]) -> list[Recorder]:
    """The video and rerun recorders a configuration asks for (imported only when asked)."""
    rec = cfg["record"]
    out: list[Recorder] = []
    video = None
    if rec["video"]:
        from embodied_pet.record.video_recorder import VideoRecorder

        stretch = rec["video_ticks"]
        video = VideoRecorder(camera=rec["camera"], size=tuple(rec["size"]), fps=rec["fps"],
                              every=rec["video_every"], quality=rec["quality"],
                              speed=rec["speed"], ticks=tuple(stretch) if stretch else None)
        out.append(video)
    if rec["rerun"]:
        from embodied_pet.record.rerun_log import RerunRecorder

        frames = video.latest_frame if (video is not None and rec["rerun_images"]) else None
        every = rec["video_every"]  # an image on ticks the video rendered, about every 10 ticks
        out.append(RerunRecorder(images=rec["rerun_images"], frame_source=frames,
                                 image_every=every * max(1, round(10 / every))))
    return out


def write_artifacts(ep: Episode, folder: RunFolder) -> None:
    """config.json, the figures (from the streamed episode.csv) and what the body adds
    (model.xml); episode.csv and trace.jsonl are already written."""
    from embodied_pet.record.figures import fig4_needs, fig5_occurrences, read_episode

    folder.write_json("config.json", resolved_config(ep))
    body_name = ep.config["body"]
    processes = [(p.name, p.need, p.activity) for p in ep.library.processes]
    geo = ep.body.figure_geometry()
    series, counts = read_episode(folder.file("episode.csv"), processes, geo["cell"])
    fig4_needs(series, ep.thresholds, folder.file("fig4_needs.png"),
               title=f"Needs and process triggers ({body_name} pet, seed {ep.config['seed']})",
               processes=processes)
    names = [p.activity for p in ep.library.processes if p.activity]
    activities = " and ".join(filter(None, (", ".join(names[:-1]), names[-1]))) if names else "-"
    fig5_occurrences(counts, geo["food"], geo["extent"], folder.file("fig5_occurrences.png"),
                     walls=geo["walls"], title=f"Occurrences of {activities} ({body_name} pet)",
                     processes=processes)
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
