"""The episodes of a sweep (body x room x seed) and running one of them headless, in any process.

A :class:`Job` carries its whole resolved configuration, so a worker (a local process or a Ray
task on another machine) needs nothing but the package and the step library's import path.
:func:`run_job` never raises for a failing episode: the error becomes the result, so one bad
episode is a failed row, never a lost sweep; a step library that calls ``sys.exit`` or raises
``KeyboardInterrupt`` fails its episode too (only a real signal, :class:`Interrupted`, stops it).
"""

from __future__ import annotations

import json
import time
import traceback
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from embodied_pet import config, metrics, plugins
from embodied_pet.bodies import registry
from embodied_pet.bodies.kind import BodyKind
from embodied_pet.core.library import LibraryError
from embodied_pet.errors import ConfigError, Interrupted

if TYPE_CHECKING:
    from embodied_pet.runner import Episode

MAX_EPISODES = 100_000
"""The most episodes (bodies x rooms x seeds) one sweep runs, so the most seeds it takes."""


@dataclass(frozen=True)
class Job:
    """One episode of a sweep.

    Attributes:
        index: position in the sweep (results are ordered by it, whatever finishes first).
        body, room, seed: what the episode is (``body``: the body's name).
        config: the episode's validated configuration (recording off).
        keep: a run folder to write the episode to (``validate --keep-runs``: its
            episode.csv, trace.jsonl and config.json, for ``embodied-pet mine``); None: the
            episode stays in memory.
    """

    index: int
    body: str
    room: str
    seed: int
    config: dict[str, Any]
    keep: str | None = None

    @property
    def name(self) -> str:
        return f"{self.body}-{self.room}-seed{self.seed}"


def job_config(base: dict[str, Any], kind: BodyKind, spec: str, room: str, seed: int,
               ticks: int) -> dict[str, Any]:
    """``base`` for one episode: body, room, seed and ticks set, video and recording off.

    Args:
        kind, spec: the body and how it was named (a registered name or a plug-in's).
        room: one of the body's rooms.
    """
    cfg = config.for_body(base, spec)
    cfg.update(seed=seed, ticks=ticks)
    kind.place(cfg, room)
    cfg["record"].update(video=False, rerun=False, rerun_images=False)
    return cfg


def make_jobs(base: dict[str, Any], bodies: Sequence[str], rooms: Sequence[str],
              seeds: Sequence[int], ticks: int) -> list[Job]:
    """Every (body, room, seed), bodies outermost; ``rooms`` apply to the bodies that have them.

    Args:
        bodies: registered names or plug-ins (``module:attr``, ``path/to/file.py:attr``).

    Raises:
        ConfigError: more than :data:`MAX_EPISODES` episodes.
    """
    places: list[tuple[str, BodyKind, str]] = []  # (body as named, body, room)
    for spec, kind in registry.get_all([registry.canonical(b) for b in bodies]):
        names = [r for r in (kind.resolve_room(room) for room in rooms) if r is not None]
        places.extend((spec, kind, room) for room in dict.fromkeys(names))
    if len(places) * len(seeds) > MAX_EPISODES:
        raise ConfigError(f"the sweep has {len(places) * len(seeds):,} episodes ({len(places)} "
                          f"(body, room) x {len(seeds):,} seeds); it may have at most "
                          f"{MAX_EPISODES:,}: give fewer seeds, rooms or bodies")
    jobs: list[Job] = []
    for spec, kind, room in places:
        for seed in seeds:
            cfg = job_config(base, kind, spec, room, seed, ticks)
            jobs.append(Job(len(jobs), kind.name, room, seed, cfg))
    return jobs


def run_job(job: Job) -> dict[str, Any]:
    """Run the episode and compute its metrics; an exception becomes ``{"error": ...}``.

    Returns:
        ``index``, ``episode`` (one episodes.csv row), ``steps`` and ``anticipations`` rows,
        ``need_histograms`` (for the report), ``wall_s``; or ``index``, ``error`` and ``wall_s``.
    """
    from embodied_pet import runner

    start = time.perf_counter()
    try:
        if job.keep is None:
            ep = runner.simulate(job.config)
            rows = metrics.read_rows(ep.table.to_csv())
            events = json.loads(json.dumps(ep.trace.events))  # what trace.jsonl holds
        else:  # the run folder's streamed files are the same rows and events
            ep = runner.run({**job.config, "record": {**job.config["record"], "figures": False}},
                            job.keep)
            rows, events = metrics.read_run_folder(job.keep)
        return {"index": job.index, "episode": _episode_row(ep, rows, events),
                "steps": metrics.step_metrics(events),
                "anticipations": metrics.anticipation_metrics(events),
                "need_histograms": metrics.need_histograms(rows, ep.needs),
                "wall_s": time.perf_counter() - start}
    except Interrupted:  # a real SIGINT, SIGTERM or SIGHUP stops the sweep
        raise
    except BaseException as exc:  # noqa: BLE001 - any failure of the episode is its result,
        return {"index": job.index, "error": error_text(exc),  # a plug-in's sys.exit too
                "wall_s": time.perf_counter() - start}


def probe_job(job: Job) -> dict[str, Any] | None:
    """The job's configuration checked as its episode runs it, the episode built with the
    library and run for one tick: the metrics of that tick (which name the metrics criteria may
    use); None when a plug-in's own code raises there (its episodes then fail as rows that name
    it). Raises ``ConfigError`` or ``LibraryError`` for bad input, and a bug of ours as it is."""
    from embodied_pet import runner

    cfg = config.validate(job.config)
    try:
        ep = runner.build(cfg)
        runner.step(ep)
        ep.agent.close()
    except (ConfigError, LibraryError, Interrupted):
        raise
    except BaseException as exc:  # a plug-in may raise anything, even SystemExit
        if plugins.blame(exc) is None:
            raise
        return None
    return _episode_row(ep, metrics.read_rows(ep.table.to_csv()), ep.trace.events)


def _episode_row(ep: Episode, rows: Sequence[metrics.Row],
                 events: Sequence[metrics.Event]) -> dict[str, Any]:
    """The episode's episodes.csv row, from its table's rows and its trace's events."""
    from embodied_pet import runner

    return metrics.episode_metrics(rows, events, runner.resolved_config(ep)["room"],
                                   metrics.processes_of(ep.library))


def error_text(exc: BaseException) -> str:
    """A failed episode's ``error``: the plug-in, step and line that raised (see
    :func:`embodied_pet.plugins.blame`), else the exception and its innermost ``file:line``."""
    blamed = plugins.blame(exc)
    if blamed is not None:
        return blamed
    last = traceback.extract_tb(exc.__traceback__)[-1:]
    where = f" ({last[0].filename.rsplit('/', 1)[-1]}:{last[0].lineno})" if last else ""
    return f"{type(exc).__name__}: {exc}{where}"
