"""Trace events in words, the same in the rerun log and on the video's overlay."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

Event = Mapping[str, Any]


def event_text(e: Event) -> str:
    """One line for a trace event: the step, and the source, expected and observed values."""
    k, where = e["kind"], f"step {e.get('step')} ({e.get('path')})"
    if k == "conflict":
        return (f"conflict in {where}: {e['source']} expected {e['expected']}, "
                f"observed {e['observed']}")
    if k == "adaptation":
        return f"adaptation in {where}: {e['action']}: {e['detail']}"
    if k == "step_failed":
        return f"step failed: {where} after {e['conflicts']} conflicts"
    if k == "step_preempted":
        return f"step preempted: {where} ({e['reason']}) after {e['ticks']} ticks"
    if k in ("process_on", "process_off"):
        why = f" ({e['reason']})" if k == "process_off" else ""
        return f"process {e['process']} {k[8:]}{why}: {e['need']} = {e['value']}"
    return f"{k}: {e}"


def _value(v: Any) -> str:
    if isinstance(v, list):
        return "(" + ", ".join(f"{x:.2g}" for x in v) + ")"
    return str(v)


def why_text(conflict: Event | None, adaptation: Event | None,
             motors: frozenset[str] = frozenset()) -> str:
    """Why the agent changed course, in a few words: the latest conflict, then what the step
    did about it (``S3: p3 blocked -> recompose: p3 blocked: recompose S3 as p6 ...``).

    Args:
        motors: the motor primitives' symbols (a motor primitive that returns 0 was blocked).
    """
    parts = []
    if conflict is not None:
        observed = conflict["observed"]
        broke = ("blocked" if observed == 0 and conflict["source"] in motors
                 else f"expected {_value(conflict['expected'])}, saw {_value(observed)}")
        parts.append(f"{conflict['step']}: {conflict['source']} {broke}")
    if adaptation is not None:
        parts.append(f"{adaptation['action']}: {adaptation['detail']}")
    return " -> ".join(parts)  # the overlay's font has no arrow glyph


HOLD_SECONDS = 3.0
"""How long the overlay keeps saying why (seconds of video)."""

ROUTINE = frozenset({"assign_goal"})
"""Adaptations too frequent to explain on the overlay (a new heading each time a target moves);
the rerun log has them all."""


class Explainer:
    """Watches a trace and says, at any tick, why the agent last changed course.

    Args:
        trace: the episode's trace (its events are watched as they are emitted).
        motors: the motor primitives' symbols.
        hold_ticks: how many ticks an explanation or a threshold crossing stays shown.
    """

    def __init__(self, trace: Any, motors: frozenset[str], hold_ticks: float) -> None:
        self.motors, self.hold = motors, hold_ticks
        self.conflict: Event | None = None
        self.adaptation: Event | None = None
        self.crossings: list[Event] = []
        trace.subscribe(self._on_event)

    def _on_event(self, e: Event) -> None:
        kind = e["kind"]
        if kind == "conflict" and not isinstance(e["observed"], str):
            self.conflict = e  # a primitive's outcome (a parent's "S3 failed" follows from it)
        elif kind == "adaptation" and e["action"] not in ROUTINE:
            self.adaptation = e
        elif kind == "threshold":
            self.crossings.append(e)

    def _fresh(self, e: Event | None, tick: int) -> Event | None:
        return e if e is not None and tick - e["tick"] <= self.hold else None

    def why(self, tick: int) -> str:
        """The latest conflict and adaptation in words, while they are fresh; else empty."""
        adaptation = self._fresh(self.adaptation, tick)
        conflict = self._fresh(self.conflict, tick)
        if conflict is not None and adaptation is not None and adaptation["tick"] < conflict["tick"]:
            adaptation = None  # a newer conflict: its own adaptation has not come yet
        return why_text(conflict, adaptation, self.motors) if (conflict or adaptation) else ""

    def crossed(self, tick: int) -> dict[str, list[float]]:
        """Per need, the thresholds it crossed within the hold (older crossings are forgotten)."""
        self.crossings = [e for e in self.crossings if tick - e["tick"] <= self.hold]
        out: dict[str, list[float]] = {}
        for e in self.crossings:
            out.setdefault(e["need"], []).append(e["threshold"])
        return out
