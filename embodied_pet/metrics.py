"""What an episode achieved, computed from what a run writes: episode rows, trace events, the room.

Every figure of ``embodied-pet validate`` comes from here, and from the same inputs a run folder
holds (``episode.csv`` read as text, ``trace.jsonl``, ``config.json``'s room), so a validate row
and a run of the same body, room and seed agree exactly (:func:`from_run_folder`). Engine-free.

Per-step figures follow the core's definitions (``core/executor.py``): an *attempt* is a step
entry that is not a maintenance run; success rate = done / (done + failed) over attempts (a
preempted attempt had no chance to finish); reach rate = done / the attempts not preempted (how
often the goal was reached when the step was not cut short by the arbiter or the episode's end);
ticks-to-goal are the ``ticks`` of the attempts that were done.
"""

from __future__ import annotations

import csv
import json
import math
import statistics
from collections import Counter, defaultdict
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

Row = Mapping[str, str]
Event = Mapping[str, Any]

ADAPTATIONS = ("assign_goal", "reassign_goal", "recompose", "retry", "replan")
"""The adaptation actions of the trace schema (``core/trace.py``)."""

CELL_SPAN = 2
"""Activity places are counted in squares of two cells (0.5 m for the MuJoCo pet)."""

CORNER_REACH = 0.4
"""A ball within this distance (m) of two walls of the room is in a corner, unless the room
(the body's ``describe()``) gives its ``body_length``: then within one body length."""


@dataclass(frozen=True)
class ProcessInfo:
    """What the metrics need of a library's process: its name, need, consummatory activity.

    The activity is matched against the episode table's ``activity`` column, the agent's: a
    process that declares which of the body's reports serve it (``served_by``: resting at a
    dock, which the body reports as ``eating``) has its ticks there under its own activity, so
    its efficiency (ticks of its activity / ticks active) and places count them.
    """

    name: str
    need: str
    activity: str = ""


def processes_of(library: Any) -> tuple[ProcessInfo, ...]:
    """The ProcessInfo of each process of a step library."""
    return tuple(ProcessInfo(p.name, p.need, p.activity) for p in library.processes)


def _ratio(a: float, b: float) -> float:
    return round(a / b, 6) if b else math.nan


def _longest(flags: Iterable[bool]) -> int:
    longest = run = 0
    for flag in flags:
        run = run + 1 if flag else 0
        longest = max(longest, run)
    return longest


def episode_metrics(rows: Sequence[Row], events: Sequence[Event], room: Mapping[str, Any],
                    processes: Sequence[ProcessInfo]) -> dict[str, Any]:
    """One row of ``episodes.csv``: per process, per need, and for the whole episode.

    Args:
        rows: the episode table as ``episode.csv`` holds it (values as text).
        events: the trace events (``trace.jsonl``).
        room: the run's room description (``config.json``'s ``room``; ``cell`` is its cell size).
        processes: the library's processes.
    """
    ticks = len(rows)
    out: dict[str, Any] = {"ticks": ticks}
    ons = Counter(e["process"] for e in events if e["kind"] == "process_on")
    activities = [r["activity"] for r in rows]
    active_any = [False] * ticks
    for p in processes:
        active = [r[f"{p.name}_active"] == "1" for r in rows]
        active_any = [a or b for a, b in zip(active_any, active, strict=True)]
        n = sum(active)
        serving = [a and act == p.activity for a, act in zip(active, activities, strict=True)]
        out[f"{p.name}.activations"] = ons[p.name]
        out[f"{p.name}.active_share"] = _ratio(n, ticks)
        if p.activity:
            out[f"{p.name}.efficiency"] = _ratio(sum(serving), n)
            out[f"{p.name}.longest_without_{p.activity}"] = _longest(
                a and not s for a, s in zip(active, serving, strict=True))
    for need in dict.fromkeys(p.need for p in processes):
        out[f"{need}.max"] = max((float(r[need]) for r in rows), default=math.nan)
    out["longest_idle"] = _longest(not a for a in active_any)
    if rows and "upright" in rows[0]:  # a body that can tip over: its lowest uprightness
        out["upright.min"] = min(float(r["upright"]) for r in rows)
    out.update(_places(rows, room, processes))
    per_100 = 100.0 / ticks if ticks else math.nan
    kinds = Counter(e["kind"] for e in events)
    actions = Counter(e["action"] for e in events if e["kind"] == "adaptation")
    out["conflicts_per_100"] = round(kinds["conflict"] * per_100, 6)
    for action in ADAPTATIONS:
        out[f"adaptations_per_100.{action}"] = round(actions[action] * per_100, 6)
    out["step_failures"] = kinds["step_failed"]
    return out


def _places(rows: Sequence[Row], room: Mapping[str, Any],
            processes: Sequence[ProcessInfo]) -> dict[str, Any]:
    """Where each consummatory activity happened, and how often the ball lay in a corner."""
    out: dict[str, Any] = {}
    span = CELL_SPAN * float(room.get("cell", 1.0))
    for p in processes:
        if not p.activity:
            continue
        cells = Counter((math.floor(float(r["x"]) / span), math.floor(float(r["y"]) / span))
                        for r in rows if r["activity"] == p.activity)
        total = sum(cells.values())
        out[f"{p.activity}.places"] = len(cells)
        out[f"{p.activity}.top_place_share"] = _ratio(max(cells.values(), default=0), total)
    size = room.get("size")
    if rows and "ball_x" in rows[0] and size:
        reach = float(room.get("body_length", CORNER_REACH))
        hx, hy = size[0] / 2 - reach, size[1] / 2 - reach
        corner = sum(abs(float(r["ball_x"])) > hx and abs(float(r["ball_y"])) > hy for r in rows)
        out["ball.corner_share"] = _ratio(corner, len(rows))
    return out


def _quantile(values: Sequence[float], q: float) -> float:
    if not values:
        return math.nan
    if len(values) == 1:
        return float(values[0])
    return round(statistics.quantiles(values, n=100, method="inclusive")[round(q * 100) - 1], 6)


PREEMPTIONS = ("satisfied", "preempted", "yielded", "episode_end")
"""Why an attempt was preempted (``step_preempted``'s reason): the arbiter switched its process
off because the need was satisfied, a higher process preempted it or it yielded; the episode
ended."""


def step_metrics(events: Sequence[Event]) -> list[dict[str, Any]]:
    """One row of ``steps.csv`` per step the trace names, in the order the steps first appear.

    ``success_rate`` is done / (done + failed); ``reach_rate`` done / the attempts that were not
    preempted (an attempt cut short by the arbiter or the episode's end says nothing of whether
    the step reaches its goal); ``preempted.<reason>`` counts the preempted ones by reason.
    """
    stats: dict[str, Counter[str]] = defaultdict(Counter)
    ticks: dict[str, list[float]] = defaultdict(list)
    for e in events:
        kind = e["kind"]
        if kind in ("step_entered", "step_done", "step_failed", "step_preempted"):
            step = e["step"]
            if e.get("maintain"):
                stats[step][f"maintain_{kind}"] += 1
                continue
            stats[step][kind] += 1
            if kind == "step_preempted":
                stats[step][f"preempted.{e.get('reason', '')}"] += 1
            if kind == "step_done":
                ticks[step].append(float(e["ticks"]))
        elif kind == "conflict":
            stats[e["step"]]["conflicts"] += 1
    rows = []
    for step, c in stats.items():
        entered = c["step_entered"]
        finished = c["step_done"] + c["step_failed"]
        rows.append({
            "step": step, "entered": entered, "done": c["step_done"], "failed": c["step_failed"],
            "preempted": c["step_preempted"],
            **{f"preempted.{r}": c[f"preempted.{r}"] for r in PREEMPTIONS},
            "maintenance": c["maintain_step_entered"],
            "success_rate": _ratio(c["step_done"], finished),
            "reach_rate": _ratio(c["step_done"], entered - c["step_preempted"]),
            "ticks_median": _quantile(ticks[step], 0.5), "ticks_p90": _quantile(ticks[step], 0.9),
            "conflicts": c["conflicts"],
            "conflicts_per_entry": _ratio(c["conflicts"],
                                          entered + c["maintain_step_entered"]),
        })
    return rows


def anticipation_metrics(events: Sequence[Event]) -> list[dict[str, Any]]:
    """One row of ``anticipations.csv`` per (step, anticipation as the step defines it)."""
    counts: dict[tuple[str, str], list[int]] = {}
    for e in events:
        if e["kind"] == "anticipation":
            c = counts.setdefault((e["step"], e.get("condition") or e["source"]), [0, 0])
            c[0] += 1
            c[1] += bool(e["matched"])
    return [{"step": step, "anticipation": cond, "checked": n, "matched": m,
             "match_rate": _ratio(m, n)} for (step, cond), (n, m) in counts.items()]


HISTOGRAM_BINS = 10


def need_histograms(rows: Sequence[Row], needs: Sequence[str]) -> dict[str, list[int]]:
    """Per need, how many ticks its level spent in each tenth of [0, 1] (1.0 in the last)."""
    out = {}
    for need in needs:
        counts = [0] * HISTOGRAM_BINS
        for r in rows:
            counts[min(HISTOGRAM_BINS - 1, int(float(r[need]) * HISTOGRAM_BINS))] += 1
        out[need] = counts
    return out


def share_above(rows: Sequence[Row], need: str, level: float) -> float:
    """The share of ticks ``need`` spent strictly above ``level`` (its on-threshold: where its
    process triggers)."""
    return _ratio(sum(float(r[need]) > level for r in rows), len(rows))


def visits_per_1000(rows: Sequence[Row], activity: str) -> float:
    """How often ``activity`` began per 1000 ticks (a tick of it after a tick without it):
    dock visits, for ``eating``."""
    starts = sum(r["activity"] == activity and (i == 0 or rows[i - 1]["activity"] != activity)
                 for i, r in enumerate(rows))
    return _ratio(starts * 1000, len(rows))


def read_rows(csv_text: str) -> list[dict[str, str]]:
    """Episode rows from ``episode.csv`` text."""
    return list(csv.DictReader(csv_text.splitlines()))


def read_run_folder(folder: str | Path) -> tuple[list[dict[str, str]], list[dict[str, Any]]]:
    """A run folder's episode rows and trace events, as its files hold them."""
    folder = Path(folder)
    rows = read_rows((folder / "episode.csv").read_text())
    events = [json.loads(line) for line in (folder / "trace.jsonl").read_text().splitlines()]
    return rows, events


def from_run_folder(folder: str | Path, processes: Sequence[ProcessInfo]) -> dict[str, Any]:
    """Episode, step and anticipation metrics recomputed from a run folder's files."""
    folder = Path(folder)
    rows, events = read_run_folder(folder)
    room = json.loads((folder / "config.json").read_text())["room"]
    return {"episode": episode_metrics(rows, events, room, processes),
            "steps": step_metrics(events), "anticipations": anticipation_metrics(events)}
