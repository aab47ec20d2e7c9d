"""Validate a step library across bodies, rooms and seeds: metrics, parity, criteria, a report.

``embodied-pet validate`` wraps :func:`validate`; use it from your own tests::

    from embodied_pet.bodies.registry import DEFAULT_BODIES
    from embodied_pet.validate import validate

    def test_my_steps_are_reusable_on_both_bodies():
        report = validate(library="my_pkg.steps:LIBRARY", bodies=DEFAULT_BODIES,
                          seeds=range(2), ticks=600)
        assert report.passed, report.summary()
"""

from __future__ import annotations

import contextlib
import dataclasses
import itertools
import math
import os
import re
import shutil
import tempfile
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import Any

from embodied_pet import config as config_mod
from embodied_pet.bodies import registry
from embodied_pet.bodies.kind import DEFAULT_ROOM, BodyKind
from embodied_pet.config.checks import integer
from embodied_pet.errors import ConfigError
from embodied_pet.libraries import DEFAULT_LIBRARY
from embodied_pet.preload import preload
from embodied_pet.validate.backends import Workers, check_backend, default_workers, run_jobs
from embodied_pet.validate.criteria import (
    DEFAULT_CRITERIA,
    Criterion,
    closest,
    load_criteria,
    step_columns,
    unknown_metrics,
)
from embodied_pet.validate.jobs import MAX_EPISODES, Job, make_jobs, probe_job
from embodied_pet.validate.report import Report

__all__ = ["MAX_EPISODES", "Criterion", "Report", "parse_seeds", "validate"]

VIDEO_CHOICES = ("none", "worst")
PARITY_CHOICES = ("report", "fail")


def parse_seeds(text: str) -> list[int]:
    """Seeds from ``"0-7"``, ``"0,3,5"`` or ``"2"`` (ranges inclusive, combinable), each in
    [0, :data:`~embodied_pet.config.MAX_SEED`], at most :data:`MAX_EPISODES` of them (checked
    before any range is expanded).

    Raises:
        ConfigError: a malformed or empty range, a seed out of bounds, too many seeds.
    """
    spans: list[tuple[int, int]] = []
    for part in str(text).split(","):
        m = re.fullmatch(r"\s*(\d+)\s*(?:-\s*(\d+)\s*)?", part)
        if m is None:
            raise ConfigError(f"--seeds must look like 0-7 or 0,3,5 (seeds >= 0), got {text!r}")
        lo, hi = _seed(m.group(1)), _seed(m.group(2) or m.group(1))
        if hi < lo:
            raise ConfigError(f"--seeds range {part.strip()!r} is empty (its end is below its "
                              f"start); e.g. 0-7")
        spans.append((lo, hi))
    count = _count(spans)
    if count > MAX_EPISODES:
        raise ConfigError(f"--seeds {text!r} names {count:,} seeds; a sweep runs at most "
                          f"{MAX_EPISODES:,} episodes: give fewer seeds")
    return list(dict.fromkeys(s for lo, hi in spans for s in range(lo, hi + 1)))


def _seed(digits: str) -> int:
    """A seed of ``--seeds``, in [0, MAX_SEED] (a long digit string is refused unread)."""
    value = int(digits) if len(digits.lstrip("0")) <= 10 else config_mod.MAX_SEED + 1
    if value > config_mod.MAX_SEED:
        shown = digits if len(digits) <= 20 else f"{digits[:12]}... ({len(digits)} digits)"
        raise ConfigError(f"--seeds: seed {shown} is out of bounds: seeds must be in "
                          f"[0, {config_mod.MAX_SEED:,}]")
    return value


def _count(spans: list[tuple[int, int]]) -> int:
    """How many distinct integers the inclusive ranges ``spans`` cover."""
    count, end = 0, -1
    for lo, hi in sorted(spans):
        if hi > end:
            count += hi - max(lo, end + 1) + 1
            end = hi
    return count


def _check_sweep(bodies: Sequence[str], rooms: Sequence[str], seeds: Sequence[int],
                 ticks: int) -> list[BodyKind]:
    """The bodies of a valid sweep.

    Raises:
        ConfigError: no or an unknown body, room or seed, or a bad tick count.
    """
    if not bodies:
        raise ConfigError(f"--bodies names no body; choose from {list(registry.names())} or "
                          "give a plug-in, 'module:attr' or 'path/to/file.py:attr'")
    for body in bodies:
        if not isinstance(body, str) or (body not in registry.BUILTIN
                                         and not registry.is_plugin(body)):
            raise ConfigError(f"--bodies: unknown body {body!r}; valid bodies: "
                              f"{list(registry.names())} or a plug-in, 'module:attr' or "
                              "'path/to/file.py:attr'")
    kinds = [kind for _, kind in registry.get_all(bodies)]
    known = {DEFAULT_ROOM} | {r for k in kinds for r in k.rooms}
    for room in rooms:
        if room not in known:
            raise ConfigError(f"--rooms: no body of {list(bodies)} has a room {room!r}; rooms: "
                              f"{sorted(known)}")
    if not rooms:
        raise ConfigError("--rooms names no room; e.g. default")
    if not seeds:
        raise ConfigError("--seeds is empty; e.g. 0-7")
    if len(seeds) > MAX_EPISODES:
        raise ConfigError(f"--seeds names more than {MAX_EPISODES:,} seeds; a sweep runs at most "
                          f"{MAX_EPISODES:,} episodes: give fewer seeds")
    for seed in seeds:
        integer(seed, "--seeds: a seed", 0, config_mod.MAX_SEED)
    integer(ticks, "--ticks", 1, config_mod.MAX_TICKS)  # as run refuses it
    return kinds


def _probe(jobs: list[Job], workers: Workers | None) -> dict[str, dict[str, Any]]:
    """Check each (body, room)'s configuration as its episodes run it (with the sweep's ticks: a
    fault at tick 20 of 60 is fine) and that it builds with the library (exit 2 before any
    episode runs); return, per body, the metrics of its first tick (which names the metrics
    criteria may use). The started ``workers`` probe (see :class:`Workers`); without them
    (Ray), this process does."""
    if workers is not None:
        probes, rows = workers.probes, workers.probed()
    else:
        probes = _probes(jobs)
        rows = [probe_job(j) for j in probes]
    names: dict[str, dict[str, Any]] = {}
    for job, row in zip(probes, rows, strict=True):
        if row is not None and job.body not in names:
            names[job.body] = row
    return names


def _probes(jobs: list[Job]) -> list[Job]:
    """One job of each (body, room): the one with its last seed."""
    return list({(j.body, j.room): j for j in jobs}.values())


def validate(library: str = DEFAULT_LIBRARY, bodies: Sequence[str] = registry.DEFAULT_BODIES,
             rooms: Sequence[str] = (DEFAULT_ROOM,), seeds: Iterable[int] = range(8),
             ticks: int = 2000, workers: int | None = None, backend: str = "process",
             ray_address: str | None = None,
             criteria: str | Path | Sequence[Criterion] | None = None, videos: str = "none",
             out: str | Path | None = None, config: str | Path | dict[str, Any] | None = None,
             parity_margin: float = 0.1, parity: str = "report", keep_runs: bool = False,
             progress: Callable[[int, int], None] | None = None) -> Report:
    """Run the library on every (body, room, seed) headless and report how its steps fare.

    Args:
        library: the step library, ``module:attr`` or ``path/to/file.py:attr``.
        bodies: registered bodies (``grid``, ``mujoco``) or plug-ins (``module:attr``,
            ``path/to/file.py:attr``).
        rooms: room names; each applies to the bodies that have it (``default``: every body's
            default room; grid rooms are its layouts ``open`` and ``wall``).
        seeds: the seeds of each (body, room).
        ticks: ticks per episode.
        workers: episodes in parallel (default: the cores).
        backend: ``process`` or ``ray``; ray_address: a Ray cluster (default: a local one).
        criteria: a TOML criteria file, criteria, or None for :data:`DEFAULT_CRITERIA`.
        videos: ``worst`` renders the worst episode of each body with video (needs ``out``).
        out: the folder to write (atomically; an earlier sweep's folder is replaced whole);
            None writes nothing.
        config: a config file or dict of overrides for every episode.
        parity_margin: see :attr:`Report.parity_margin`.
        parity: ``report`` (a parity gap is flagged in the report) or ``fail`` (it fails the
            sweep too, as a broken criterion does).
        keep_runs: also write each episode's run folder to ``out/runs/<body>-<room>-seed<S>``
            (the memory ``embodied-pet mine`` and ``adapt`` read; needs ``out``, and workers
            that write to this machine's disk: not a Ray cluster at ``ray_address``).
        progress: called with (episodes done, episodes in all) as each episode finishes.

    Raises:
        ConfigError: bad input (unknown body, room, library; empty seeds; a seed, tick count
            or number of episodes out of bounds; a bad criteria file; a Ray cluster that does
            not answer); nothing is written.
        LibraryError: a body lacks a primitive or a need the library uses.
    """
    seeds = list(itertools.islice(seeds, MAX_EPISODES + 1))  # range(10**12) is not expanded
    bodies, rooms = list(bodies), list(rooms)
    kinds = _check_sweep(bodies, rooms, seeds, ticks)
    seeds = list(dict.fromkeys(seeds))  # each episode once, as rooms are
    bodies = list(dict.fromkeys(registry.canonical(b) for b in bodies))
    if keep_runs and (out is None or ray_address):
        raise ConfigError("--keep-runs writes the run folders into --out on this machine: give "
                          "--out" + (", and no --ray-address (a cluster's workers write to "
                                     "their own disks)" if ray_address else ""))
    check_backend(backend, ray_address)
    if videos not in VIDEO_CHOICES:
        raise ConfigError(f"--videos must be one of {list(VIDEO_CHOICES)}, got {videos!r}")
    if videos != "none" and out is None:
        raise ConfigError("videos need a folder to go to: give out (--out)")
    if not (isinstance(parity_margin, (int, float)) and 0.0 <= parity_margin <= 1.0):
        raise ConfigError(f"parity margin must be in [0, 1], got {parity_margin!r}")
    if parity not in PARITY_CHOICES:
        raise ConfigError(f"--parity must be one of {list(PARITY_CHOICES)}, got {parity!r}")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int)
                                or workers < 1):
        raise ConfigError(f"--workers must be an integer >= 1, got {workers!r}")
    base = config_mod.resolve(config, library)
    jobs = make_jobs(base, bodies, rooms, seeds, ticks)
    # a file may speak of built-in bodies not swept
    room_names = {k.name: k.rooms for k in (*registry.kinds(), *kinds)}
    if criteria is None:
        chosen: tuple[Criterion, ...] = DEFAULT_CRITERIA
    elif isinstance(criteria, (str, Path)):
        chosen = load_criteria(criteria, list(room_names), room_names)
    else:
        chosen = tuple(criteria)
    kept = _kept_runs(Path(out)) if keep_runs and out is not None else None
    try:
        if kept is not None:
            jobs = [dataclasses.replace(j, keep=str(kept / j.name)) for j in jobs]
        return _sweep(library, base, jobs, chosen, workers, backend, ray_address, videos, out,
                      parity_margin, parity, progress, kept)
    finally:
        if kept is not None:
            shutil.rmtree(kept, ignore_errors=True)  # moved into the sweep's folder, or failed


def _kept_runs(out: Path) -> Path:
    """A scratch folder beside ``out`` for the episodes' run folders (moved into the sweep's
    folder as ``runs/`` when it is written: nothing half-written reaches ``out``)."""
    out.parent.mkdir(parents=True, exist_ok=True)
    return Path(tempfile.mkdtemp(prefix=f".{out.name}.runs-", dir=out.parent))


def _sweep(library: str, base: dict[str, Any], jobs: list[Job], chosen: tuple[Criterion, ...],
           workers: int | None, backend: str, ray_address: str | None, videos: str,
           out: str | Path | None, parity_margin: float, parity: str,
           progress: Callable[[int, int], None] | None, kept: Path | None) -> Report:
    """The sweep of :func:`validate` once its input is checked: the episodes, the report."""
    pool = (Workers(min(workers or default_workers(), len(jobs)), _probes(jobs))
            if backend == "process" else None)  # the workers start while this process goes on
    with pool or contextlib.nullcontext():
        if out is not None:  # the report's figures need matplotlib (a 10-tick sweep spent a
            preload("embodied_pet.validate.plots")  # quarter of its 1.9 s importing it after)
        steps = [s.name for s in config_mod.library(base).steps()]
        _check_metrics(chosen, steps, _probe(jobs, pool))
        finished = 0

        def note(_result: dict[str, Any]) -> None:
            nonlocal finished
            finished += 1
            if progress is not None:
                progress(finished, len(jobs))

        results = run_jobs(jobs, backend, workers, ray_address, note, pool)
    report = Report(library, jobs, results, chosen, parity_margin, parity == "fail")
    if out is not None:
        from embodied_pet.runner.folder import RunFolder

        with RunFolder(out) as folder:
            if videos == "worst":
                from embodied_pet.validate.videos import render_worst

                report.videos = render_worst(report, folder)
            report.write(folder)
            if kept is not None:
                os.replace(kept, folder.file("runs"))
    return report


def _check_metrics(chosen: Sequence[Criterion], steps: list[str],
                   probed: dict[str, dict[str, Any]]) -> None:
    """Every criterion names a metric its bodies' episodes have (the probe's first tick names
    them), else ConfigError with the nearest name and the metrics there are."""
    for body, row in probed.items():
        scoped = [c for c in chosen if c.body in (None, body)]
        names = {**row, **step_columns((), steps)}
        missing = unknown_metrics(scoped, names)
        if missing:
            valid = sorted(k for k, v in names.items()  # NaN too: a process that never ran
                           if isinstance(v, (int, float)) and not isinstance(v, bool))
            hint = closest(missing[0], valid)
            raise ConfigError(f"criteria name metrics {missing}, which {body} episodes do not "
                              f"have" + (f" (did you mean {hint!r}?)" if hint else "")
                              + f"; metrics: {valid}")


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and not (
        isinstance(value, float) and math.isnan(value))


def worst_episodes(report: Report) -> dict[str, Job]:
    """Per body, its worst episode: one that broke a criterion (or did not run), else the one
    with the lowest mean efficiency over its processes."""
    failing = {name for f in report.failures for name, _, _ in f.episodes}
    out: dict[str, Job] = {}
    keyed: dict[str, list[tuple[tuple[int, float], Job]]] = {}
    for job, row in zip(report.jobs, report.episodes, strict=True):
        effs = [v for k, v in row.items() if k.endswith(".efficiency") and _is_number(v)]
        mean = sum(effs) / len(effs) if effs else math.inf
        broke = job.name in failing
        keyed.setdefault(job.body, []).append(((0 if broke else 1, mean), job))
    for body, items in keyed.items():
        out[body] = min(items, key=lambda kv: (kv[0], kv[1].index))[1]
    return out
