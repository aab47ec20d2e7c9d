"""One episode of the agent on a body: build it from a configuration and tick it."""

from __future__ import annotations

import functools
import platform
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path
from typing import IO, Any

from embodied_pet import config as config_mod
from embodied_pet import libraries
from embodied_pet.bodies.contract import Body, BodyView
from embodied_pet.bodies.kind import BodyKind
from embodied_pet.config import RunConfig
from embodied_pet.core import primitives as core_primitives
from embodied_pet.core.agent import Agent
from embodied_pet.core.arbiter import Arbiter
from embodied_pet.core.conditions import Tolerance
from embodied_pet.core.library import StepLibrary
from embodied_pet.core.trace import Trace
from embodied_pet.errors import ConfigError
from embodied_pet.runner.table import EpisodeTable, columns


@dataclass
class Episode:
    """Everything one run is made of: its configuration (as ``config.json`` holds it, and typed),
    step library, body, agent, trace and table."""

    config: dict[str, Any]
    run: RunConfig
    library: StepLibrary
    kind: BodyKind
    body: Body
    agent: Agent
    trace: Trace
    table: EpisodeTable
    folder: Path | None = None
    _view: BodyView | None = field(default=None, init=False, repr=False)

    @property
    def body_name(self) -> str:
        """The body's name (its kind's)."""
        return self.kind.name

    def view(self) -> BodyView:
        """What draws the body (made once).

        Raises:
            ConfigError: the body has no view: it cannot be filmed or recorded.
        """
        if self._view is None:
            if self.kind.view is None:
                raise ConfigError(f"the {self.kind.name} body has no view, so it has no video "
                                  "or recording; run it with --no-video --no-rerun")
            self._view = self.kind.view(self.body)
        return self._view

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
    run = config_mod.typed(cfg)
    library, kind = run.step_library, run.kind
    body = kind.make(run.settings, run.seed)
    library.check(body.primitives, body.need_names, kind.name)
    trace = make_trace(cfg, record_trace, trace_sink)
    if trace.enabled:  # the body's own events (the MuJoCo pet's watchdogs and faults)
        body.report = lambda event, fields: trace.emit(event, **fields)
    agent = make_agent(cfg, library, body, trace)
    table = EpisodeTable(columns(library.needs, [p.name for p in library.processes],
                                 body.extra_columns), sink=table_sink)
    return Episode(cfg, run, library, kind, body, agent, trace, table)


def make_trace(cfg: dict[str, Any], record: bool = True, sink: IO[str] | None = None) -> Trace:
    """The trace a configuration asks for (``cfg["trace"]``; ``record`` False turns it off),
    streamed to ``sink`` (then no event stays in memory) or kept."""
    mode = cfg["trace"] if record else "off"
    return Trace(enabled=mode != "off", detail=mode == "full", sink=sink, keep=sink is None)


def make_agent(cfg: dict[str, Any], library: StepLibrary, body: core_primitives.Body, trace: Trace,
               derived: bool = True) -> Agent:
    """The library's agent on ``body``: fresh processes, the configured arbiter and tolerance.

    Args:
        derived: the agent updates the library's derived needs; False when someone else does
            (an environment, whose observation carries them).
    """
    run = config_mod.typed(cfg)
    arbiter = Arbiter(run.policies, trace)
    return Agent(body, library.make_processes(), arbiter, trace,
                 Tolerance(heading_deg=run.heading_tolerance_deg),
                 library.derived_needs if derived else ())


def episode_row(tick: int, body: Body, need: Callable[[str], float], needs: Sequence[str],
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
                                ep.process_names, agent.activity(ep.body.activity), agent.path))


def simulate(cfg: dict[str, Any]) -> Episode:
    """Run a whole episode in memory (no run folder, no recorders); the agent is closed."""
    ep = build(cfg)
    for _ in range(cfg["ticks"]):
        step(ep)
    ep.agent.close()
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


VERSIONED = ("mujoco", "dm-control", "numpy", "rerun-sdk", "gymnasium")
"""The distributions whose versions ``config.json`` records (with embodied_pet's and Python's)."""


def resolved_config(ep: Episode) -> dict[str, Any]:
    """The configuration as run, with the room (and its cell size), the step library's file
    and its SHA-256 (a re-run checks it is the same), and the software versions."""
    room = {**ep.body.describe(), "cell": ep.body.figure_geometry()["cell"]}
    return {"config": ep.config, "seed": ep.config["seed"], "room": room,
            "library_source": libraries.source(ep.config["library"]), "versions": versions()}


def versions() -> dict[str, str | None]:
    """embodied_pet's, Python's and :data:`VERSIONED`'s versions (None: not installed)."""
    from embodied_pet import __version__

    out: dict[str, str | None] = {"embodied_pet": __version__,
                                  "python": platform.python_version()}
    for dist in VERSIONED:
        try:
            out[dist] = metadata.version(dist)
        except metadata.PackageNotFoundError:
            out[dist] = None
    return out
