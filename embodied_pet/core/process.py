"""Processes: the execution context that answers one need by running its process path."""

from __future__ import annotations

from collections.abc import Callable, Generator, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from embodied_pet.core.conditions import Condition, Tolerance, value_matches
from embodied_pet.core.executor import Executor
from embodied_pet.core.steps import Step


@dataclass(frozen=True)
class ServedBy:
    """When a tick of its process is the process's own activity: a predicate over what the body
    reports in the tick, for a process whose activity the body does not know.

    A body knows only its own activities (the pets: ``eating``, ``playing``, ``moving``,
    ``idle``). A process whose need the library derives (resting, say) is served by one of them
    (resting at a dock is what the body reports as ``eating``); while the process is active,
    a tick in which the body reports one of ``activities`` and ``while_`` holds is the process's
    activity (``resting``) in the episode table, the metrics, the figures and the overlay.

    Attributes:
        activities: the body's activities that serve the process (``("eating",)``: at a dock);
            empty: any.
        while_: a condition on a primitive's outcome or a need level read after the tick
            (``Condition("p2", Change(0))``: the food smell did not change), as a derived
            need's ``while_``; None: none.

    Raises:
        ValueError: neither is given (every tick the process is active would serve it), or an
            activity is not a non-empty name.
    """

    activities: tuple[str, ...] = ()
    while_: Condition | None = None

    def __post_init__(self) -> None:
        activities = self.activities
        if isinstance(activities, str):  # ServedBy("eating"): one activity, not five letters
            activities = (activities,)
        activities = tuple(activities)
        if any(not isinstance(a, str) or not a for a in activities):
            raise ValueError(f"served_by: activities must be non-empty names, got {activities!r}")
        if not activities and self.while_ is None:
            raise ValueError("served_by needs the body's activities that serve the process, a "
                             "while_ condition, or both; e.g. ServedBy(('eating',))")
        object.__setattr__(self, "activities", activities)

    def holds(self, body_activity: str, read: Callable[[str], Any], tolerance: Tolerance) -> bool:
        """Whether a tick in which the body reported ``body_activity`` serves the process;
        ``read(source)`` gives the ``while_`` source's outcome or level after the tick."""
        if self.activities and body_activity not in self.activities:
            return False
        cond = self.while_
        return cond is None or value_matches(cond.expected, read(cond.source), tolerance)

    def describe(self) -> str:
        """``eating while p2 is 0``."""
        parts = [" or ".join(self.activities)] if self.activities else []
        if self.while_ is not None:
            parts.append(f"while {self.while_.describe()}")
        return " ".join(parts)


def served_activity(process: Process | None, body_activity: str,
                    primitives: Mapping[str, Any], need: Callable[[str], float],
                    tolerance: Tolerance) -> str:
    """The activity of the active ``process`` when the tick served it (see :class:`ServedBy`),
    else ``""``: the body's report (or a derived need's activity) stands.

    Args:
        process: the process active in the tick, or None.
        body_activity: what the body reported for the tick.
        primitives: the body's primitives (a ``while_`` on a primitive reads it now).
        need: a need's level now (a ``while_`` on a need).
        tolerance: how the ``while_`` condition matches.
    """
    if process is None or process.served_by is None:
        return ""

    def read(source: str) -> Any:
        primitive = primitives.get(source)
        return primitive.read() if primitive is not None else need(source)

    return process.activity if process.served_by.holds(body_activity, read, tolerance) else ""


class Process:
    """A process bound to one need, with its ordered process path. What it adapted is in the
    trace: its ``adaptation`` events carry its name (``process``).

    The path advances only after the current step's goal is reached (Fig. 1). When a step fails
    upward to the process, the process adapts by re-planning: it restarts its path.

    A process stays active until the arbiter switches it off, which may be after its path is
    complete (the paper's play runs until hunger preempts it). The first completion in an
    activation is a ``path_done`` event; the process then keeps re-running its path to maintain
    the goal, and these *maintenance runs* are marked (``maintain: true`` on the top steps'
    events), so a step's success and ticks-to-goal count the runs that worked towards the goal.

    Args:
        name: the process's name (``hunger``).
        need: the need it answers.
        path: the steps of the process path, in order.
        activity: the activity that serves its need (``eating``), or ``""``.
        served_by: when a tick of the process is ``activity`` though the body reports another
            (see :class:`ServedBy`); None: when the body reports ``activity`` itself.
    """

    def __init__(self, name: str, need: str, path: Sequence[Step], activity: str = "",
                 served_by: ServedBy | None = None) -> None:
        if not path:
            raise ValueError(f"process {name}: the process path needs at least one step")
        if served_by is not None and not activity:
            raise ValueError(f"process {name}: served_by says when a tick is the process's "
                             "activity, so the process needs an activity")
        self.name = name
        self.need = need
        self.path = tuple(path)
        self.activity = activity
        self.served_by = served_by

    def run(self, executor: Executor) -> Generator[None, None, None]:
        """Run the path tick by tick for as long as the arbiter keeps this process active."""
        executor.start_process(self.name)
        trace = executor.trace
        activated, completed = trace.tick, False
        while True:
            start = executor.ticks
            for step in self.path:
                done = yield from executor.run(step, maintain=completed)
                if not done:
                    if trace.enabled:
                        trace.emit(
                            "adaptation", process=self.name, path=self.name, step=step.name,
                            action="replan", detail=f"{step.name} failed: restart the path",
                        )
                    break
            else:
                if not completed and trace.enabled:
                    trace.emit("path_done", process=self.name, path=self.name,
                               steps=[s.name for s in self.path], ticks=trace.tick - activated)
                completed = True
            if executor.ticks == start:
                executor.ticks += 1
                yield

    def steps(self) -> list[Step]:
        """Every step the path uses, depth first, each once."""
        seen: dict[int, Step] = {}
        for top in self.path:
            for step in top.walk():
                seen.setdefault(id(step), step)
        return list(seen.values())

    def __repr__(self) -> str:
        return f"Process({self.name}: {' -> '.join(s.name for s in self.path)})"
