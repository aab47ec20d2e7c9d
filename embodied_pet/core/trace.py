"""Trace events: what the agent decided and why, tick by tick (the framework's explainability).

Every event is a flat JSON object with at least ``tick`` and ``kind``. Kinds and their fields:

=====================  ==========================================================================
kind                   fields
=====================  ==========================================================================
``threshold``          need, threshold, direction (``up``/``down``), value
``process_on``         process, need, value
``process_off``        process, need, value, reason (``satisfied``/``preempted``/``yielded``)
``step_entered``       process, path, step, goal [, maintain]
``step_done``          process, path, step, goal, ticks, iterations, conflicts [, maintain]
                       [, stopped: the reason, when the goal was found holding as the process
                       stopped]
``step_failed``        process, path, step, goal, ticks, conflicts [, maintain]
``step_preempted``     process, path, step, goal, ticks, reason (``satisfied``/``preempted``/
                       ``yielded``: the arbiter's; ``episode_end``) [, maintain]
``path_done``          process, path, steps, ticks (the first completion in an activation)
``anticipation``       process, path, step, source, condition, expected, observed, matched
``conflict``           process, path, step, source, expected, observed
``adaptation``         process, path, step, action, detail (``assign_goal``,
                       ``reassign_goal``, ``recompose``, ``retry``, ``replan``)
``watchdog``           check, what, value, message (a body's check failed: see its watchdogs)
``fault``              fault, detail (a fault injected into the body)
=====================  ==========================================================================

``path`` is the active step path, e.g. ``hunger/S0/S1/S2/S3``. Values are JSON numbers, lists (a
vector's x, y) or strings (``ANYTHING``). ``ticks`` counts agent ticks from the step's entry (the
process's activation for ``path_done``). ``condition`` is the anticipation as the step defines it
(``p8 is matches(p7)``), ``expected`` its resolved value; for an anticipation realised by a child
step, ``observed`` is ``"<child> done"`` or ``"<child> failed"``. ``maintain`` (true, only when
set) marks a maintenance run: the process path had already reached its goal in this activation
(see :class:`~embodied_pet.core.process.Process`). How a step run ends is specified in
:mod:`embodied_pet.core.executor`.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from typing import IO, Any

Event = dict[str, Any]

EVENT_KINDS = (
    "threshold",
    "process_on",
    "process_off",
    "step_entered",
    "step_done",
    "step_failed",
    "step_preempted",
    "path_done",
    "anticipation",
    "conflict",
    "adaptation",
    "watchdog",
    "fault",
)


class Trace:
    """Collects trace events; listeners see each event as it is emitted.

    Args:
        enabled: when False, :meth:`emit` is never called by the core (it checks ``enabled``),
            so a run without recording pays nothing for the trace.
        detail: when False, the chatty ``anticipation`` and ``step_entered`` events are dropped
            (a summary trace).
        sink: a text file each event is written to as one JSON line when it is emitted.
        keep: keep the events in :attr:`events` (False with a sink: memory stays flat).
    """

    def __init__(self, enabled: bool = True, detail: bool = True, sink: IO[str] | None = None,
                 keep: bool = True) -> None:
        self.enabled = enabled
        self.detail = detail
        self.events: list[Event] = []
        self._keep = keep
        self._sink = sink
        self._listeners: list[Callable[[Event], None]] = []
        self.tick = 0

    def subscribe(self, listener: Callable[[Event], None]) -> None:
        """Call ``listener(event)`` for every event from now on."""
        self._listeners.append(listener)

    def emit(self, kind: str, **fields: Any) -> None:
        """Record one event at the current tick."""
        if not self.detail and kind in ("anticipation", "step_entered"):
            return
        event: Event = {"tick": self.tick, "kind": kind, **fields}
        if self._keep:
            self.events.append(event)
        if self._sink is not None:
            self._sink.write(json.dumps(event) + "\n")
        for listener in self._listeners:
            listener(event)

    def of_kind(self, kind: str) -> list[Event]:
        """All kept events of one kind, in order."""
        return [e for e in self.events if e["kind"] == kind]
