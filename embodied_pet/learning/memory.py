"""The memory of experience: what the agent lived through, read from the run folders that ``run``
writes (its ``trace.jsonl`` and ``config.json``), as step runs and the checks made in them.

No second logging path: a step run is the trace's ``step_entered`` event and the event that ends
it at the same step path (``step_done``, ``step_failed`` or ``step_preempted``); its checks are
the ``anticipation`` events in between at that path or below it (the checks of its descendants,
each with the step that made it). A check of an anticipation that a child step realises holds
when the child is done (``observed`` is ``"S2 done"``).
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from embodied_pet.errors import ConfigError

TRACE, CONFIG = "trace.jsonl", "config.json"
"""The files of a run folder that memory reads."""
ENDS = {"step_done": "done", "step_failed": "failed", "step_preempted": "preempted"}
"""The trace events that end a step run, and the run's outcome."""


@dataclass(frozen=True)
class Check:
    """One check of a condition in a step run.

    Attributes:
        condition: the condition as its step declares it (``p8 is matches(p7)``).
        by: the step that checked it (the run's step or one below it).
        held: whether it held.
        tick: the agent tick of the check.
        observed: what the source gave, as the trace has it (a number, a vector's [x, y], or
            ``"S2 failed"`` for a child's run), as text.
    """

    condition: str
    by: str
    held: bool
    tick: int
    observed: str = ""


@dataclass(frozen=True)
class StepRun:
    """A step's run from its entry to its end, with the checks made in it.

    Attributes:
        episode: the run folder it comes from.
        body, seed: that episode's body and seed.
        process, path, step, goal: as the trace gives them (``goal`` resolved: an assigned
            goal carries its value).
        start, end: the ticks of its entry and its end.
        outcome: ``done`` (the goal reached), ``failed`` or ``preempted``.
        maintain: a maintenance run (the process path had reached its goal already), or a run
            inside one.
        checks: the checks at its path and below, in order.
    """

    episode: str
    body: str
    seed: int
    process: str
    path: str
    step: str
    goal: str
    start: int
    end: int
    outcome: str
    maintain: bool
    checks: tuple[Check, ...]


@dataclass(frozen=True)
class Episode:
    """A run folder memory read: its path, body, seed and the library it ran."""

    folder: Path
    body: str
    seed: int
    library: str


class Memory:
    """The step runs of many episodes, in a fixed order (the episodes' folders sorted, then
    the runs by their end in each trace), so anything computed from it is deterministic.

    Build it with :meth:`from_folders`.
    """

    def __init__(self, episodes: list[Episode], runs: list[StepRun]) -> None:
        self.episodes = episodes
        self.runs = runs

    @classmethod
    def from_folders(cls, paths: Iterable[str | Path],
                     progress: Callable[[int, int], None] | None = None) -> Memory:
        """The memory of every run folder among ``paths`` (a run folder, or a folder holding
        run folders at any depth); ``progress(done, total)`` after each episode read.

        Raises:
            ConfigError: a path that does not exist or holds no run folder; a trace or
                configuration that cannot be read (naming the file and the line).
        """
        folders = sorted({f for p in paths for f in _run_folders(Path(p))})
        episodes = [_episode(f) for f in folders]
        runs: list[StepRun] = []
        for done, episode in enumerate(episodes, 1):
            runs.extend(_step_runs(episode))
            if progress is not None:
                progress(done, len(episodes))
        return cls(episodes, runs)

    def bodies(self) -> list[str]:
        """The bodies of the episodes, in the order they first appear."""
        return list(dict.fromkeys(e.body for e in self.episodes))

    def libraries(self) -> list[str]:
        """The libraries the episodes ran, in the order they first appear."""
        return list(dict.fromkeys(e.library for e in self.episodes))


def _run_folders(path: Path) -> Iterator[Path]:
    if not path.exists():
        raise ConfigError(f"{str(path)!r} does not exist; give run folders (each with "
                          f"{TRACE} and {CONFIG}) or folders that hold them")
    if (path / TRACE).is_file():
        yield path.resolve()
        return
    found = sorted(t.parent.resolve() for t in path.rglob(TRACE)) if path.is_dir() else []
    if not found:
        raise ConfigError(f"{str(path)!r} holds no run folder (a folder with {TRACE} "
                          "and config.json, as 'embodied-pet run' writes)")
    yield from found


def _episode(folder: Path) -> Episode:
    config = _json(folder / CONFIG)
    try:
        cfg = config["config"]
        episode = Episode(folder, str(cfg["body"]), int(config["seed"]), str(cfg["library"]))
        trace = cfg.get("trace", "full")
    except KeyError as exc:
        raise ConfigError(f"{str(folder / CONFIG)!r} is not a run's configuration "
                          f"(it has no {exc}); give folders that 'embodied-pet run' wrote") \
            from None
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"{str(folder / CONFIG)!r} is not a run's configuration "
                          f"({exc}); give folders that 'embodied-pet run' wrote") from None
    if trace != "full":
        raise ConfigError(f"{str(folder)!r} was run with --trace {trace}, which leaves out "
                          "the step entries and anticipation checks mining reads; run it again "
                          "with --trace full (the default)")
    return episode


def _json(path: Path) -> Any:
    try:
        return json.loads(path.read_text())
    except OSError as exc:
        raise ConfigError(f"cannot read {str(path)!r}: {exc.strerror}") from None
    except ValueError as exc:
        raise ConfigError(f"{str(path)!r} is not JSON ({exc})") from None


def _events(path: Path) -> Iterator[tuple[int, dict[str, Any]]]:
    try:
        with path.open() as lines:
            for number, line in enumerate(lines, 1):
                try:
                    event = json.loads(line)
                except ValueError:
                    event = None
                if not isinstance(event, dict):
                    raise ConfigError(_not_an_event(path, number, "not a JSON object"))
                yield number, event
    except OSError as exc:
        raise ConfigError(f"cannot read {str(path)!r}: {exc.strerror}") from None


def _not_an_event(path: Path, number: int, why: str) -> str:
    return (f"line {number} of {str(path)!r} is not a trace event ({why}); give run "
            "folders that 'embodied-pet run' wrote, or run the episode again")


class _Open:
    """A step run under way while the trace is read."""

    def __init__(self, event: dict[str, Any], maintain: bool) -> None:
        self.event, self.maintain = event, maintain
        self.checks: list[Check] = []


def _step_runs(episode: Episode) -> Iterator[StepRun]:
    open_runs: dict[str, _Open] = {}
    path = episode.folder / TRACE
    for number, event in _events(path):
        try:
            yield from _read(event, open_runs, episode)
        except (KeyError, TypeError, ValueError) as exc:
            raise ConfigError(_not_an_event(path, number, f"{type(exc).__name__}: {exc}")) \
                from None


def _read(e: dict[str, Any], open_runs: dict[str, _Open], episode: Episode) -> Iterator[StepRun]:
    """One trace event: a step run begins, gets a check, or ends (then it is yielded)."""
    kind = e.get("kind")
    if kind == "step_entered":
        path = e["path"]
        if path in open_runs:
            raise ValueError(f"{path} entered again while its run is open")
        # a run inside a maintenance run maintains too (the trace marks only the top step's)
        maintain = bool(e.get("maintain")) or any(
            run.maintain for under, run in open_runs.items() if path.startswith(under + "/"))
        open_runs[path] = _Open(e, maintain)
    elif kind == "anticipation":
        check = Check(e["condition"], e["step"], _held(e), int(e["tick"]),
                      _text(e.get("observed")))
        path = e["path"]
        for under, run in open_runs.items():
            if path == under or path.startswith(under + "/"):
                run.checks.append(check)
    elif kind in ENDS:
        ended = open_runs.pop(e["path"], None)
        if ended is None:
            raise ValueError(f"{e['path']} ends without having been entered")
        entered = ended.event
        yield StepRun(str(episode.folder), episode.body, episode.seed, entered["process"],
                      entered["path"], entered["step"], e["goal"], int(entered["tick"]),
                      int(e["tick"]), ENDS[kind], ended.maintain, tuple(ended.checks))


def _text(observed: Any) -> str:
    """An observed value as one short text: ``0``, ``(1, -1)``, ``S2 failed``."""
    if isinstance(observed, list):
        return "(" + ", ".join(f"{v:g}" if isinstance(v, float) else str(v)
                               for v in observed) + ")"
    return f"{observed:g}" if isinstance(observed, float) else str(observed)


def _held(event: dict[str, Any]) -> bool:
    """Whether an anticipation check held (a child's run realises it: ``"S2 done"``)."""
    observed = event.get("observed")
    if isinstance(observed, str) and observed.endswith((" done", " failed")):
        return observed.endswith(" done")
    return bool(event.get("matched"))
