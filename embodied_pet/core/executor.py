"""Executes steps tick by tick: goals, anticipations, conflicts and adaptation (DESIGN section 3).

A step run is a generator that yields once for every tick it needs the body to advance, so the
hierarchy resumes where it stopped on the next tick. Rules:

- A *measured* goal, a sensor's state (an Amplitude, a Vector), is checked at the start of every
  iteration. A goal on an *event* (a Change or a Result) and an *emerging* goal (a need level such
  as hunger -> 0, or a goal the parent assigned, ``p8 matches p7``) are checked after the
  iteration, and only when none of its anticipations broke: they emerge from the step's own
  action, so a stale reading (the heading of a movement that was blocked) cannot complete it.
- An anticipation that names a child step's goal source runs that child; when the condition is a
  measured state that already holds, the child has nothing to do and is not run.
- ``matches(X)`` assigns the latest outcome of ``X`` as the child step's goal (Fig. 2).
- Motor primitives *initiate* movement; consecutive motor anticipations form one movement, the
  tick passes, then their Results are compared with the expected values.
- An iteration during which no tick passed waits one tick (an emerging goal such as hunger -> 0
  needs time, not action), so no iteration can loop without time passing.
- A broken anticipation is a conflict: the iteration stops, the step adapts (its composition, or
  a plain retry) and iterates again; at the first conflict beyond ``max_conflicts`` consecutive
  ones it fails upward and the parent sees a conflict of its own.

How a step run ends (what per-step success and ticks-to-goal count):

- *done* (``step_done``): its goal held at a goal check, or when its process stopped (see below);
- *failed* (``step_failed``): it failed upward after too many consecutive conflicts;
- *preempted* (``step_preempted``): its process stopped (the arbiter switched it off, or the
  episode ended) before the goal held. When a process stops, :meth:`Executor.stop` ends the runs
  still on the stack, innermost first: a run waiting for the Results of its movement is
  preempted (the movement's outcome is unknown); any other run whose goal holds at that moment is
  done (an emerging goal such as ``hunger is 0`` is typically reached just as the arbiter switches
  its process off); the rest are preempted. A goal on an event (a Change, a Result) cannot be
  observed without an action and never holds at a stop.

Every end event carries ``ticks``: agent ticks from the run's entry. A success rate is done /
(done + failed); preempted runs had no chance to finish and are counted apart.
"""

from __future__ import annotations

from collections.abc import Callable, Generator
from dataclasses import dataclass
from typing import Any

from embodied_pet.core.conditions import (
    ANYTHING,
    ASSIGNED,
    Condition,
    Matches,
    Tolerance,
    format_value,
    value_matches,
)
from embodied_pet.core.outcomes import EVENT_KINDS
from embodied_pet.core.primitives import Body
from embodied_pet.core.steps import Step
from embodied_pet.core.trace import Trace

StepRun = Generator[None, None, bool]


def _json(value: object) -> object:
    to_json = getattr(value, "to_json", None)
    if to_json is not None:
        return to_json()
    if isinstance(value, float):
        return round(value, 6)
    return value if isinstance(value, (int, str)) or value is None else repr(value)


@dataclass(slots=True)
class _Run:
    """A step run on the executor's stack."""

    step: Step
    goal: Condition
    entered: int  # the agent tick of its entry
    maintain: bool
    pending: bool = False  # waiting for the Results of a movement it initiated
    iterations: int = 0
    conflicts: int = 0  # in all its iterations


class Executor:
    """Runs steps of one agent against one body.

    Args:
        body: the body whose primitives and needs the steps use.
        trace: where events go.
        tolerance: how close observed values must be to expected ones.
        need: reads a need by name (the agent's, which adds derived needs); ``body.need`` when
            None.
    """

    def __init__(self, body: Body, trace: Trace, tolerance: Tolerance | None = None,
                 need: Callable[[str], float] | None = None) -> None:
        self.body = body
        self.need = need or body.need
        self.primitives = body.primitives
        self.trace = trace
        self.tolerance = tolerance or Tolerance()
        self.event_sources = frozenset(
            s for s, p in self.primitives.items() if p.spec.outcome in EVENT_KINDS
        )
        self.motor_sources = frozenset(s for s, p in self.primitives.items() if p.spec.motor)
        self.process = ""
        self.stack: list[_Run] = []
        self.last: dict[str, object] = {}
        self.memory: dict[str, dict[str, Any]] = {}
        self.assigned: dict[str, object] = {}
        self.initiated: list[str] = []
        self.ticks = 0  # ticks this executor has waited for; a step acted when it grew

    # -- bookkeeping ------------------------------------------------------------------------
    def start_process(self, name: str) -> None:
        """Forget the run-time state of the previous process activation."""
        self.process = name
        self.stack.clear()
        self.memory.clear()
        self.assigned.clear()
        self.initiated.clear()

    def _names(self) -> str:
        return "/".join([self.process, *(r.step.name for r in self.stack)])

    def path(self) -> str:
        """The active step path, e.g. ``hunger/S0/S1/S2/S3:p3+p5``."""
        text = self._names() if self.process else ""
        if self.initiated:
            text += ":" + "+".join(self.initiated)
        return text

    def _emit(self, kind: str, step: Step, **fields: Any) -> None:
        self.trace.emit(kind, process=self.process, path=self._names(), step=step.name, **fields)

    def _end(self, kind: str, run: _Run, **fields: Any) -> None:
        """A run's end event (done, failed, preempted) with its goal and ticks from its entry."""
        if run.maintain:
            fields["maintain"] = True
        self._emit(kind, run.step, goal=run.goal.describe(),
                   ticks=self.trace.tick - run.entered, **fields)

    def stop(self, reason: str) -> None:
        """End the runs on the stack because their process stops (``reason``: the arbiter's, or
        ``episode_end``), innermost first; see the module docstring. Call before closing the
        process's generator, which then unwinds without further events."""
        if not self.trace.enabled:
            return
        while self.stack:
            run = self.stack[-1]
            goal = run.goal
            reached = (not run.pending and goal.source not in self.event_sources
                       and goal.expected is not ASSIGNED and self.holds(goal))
            if reached:
                self._end("step_done", run, iterations=run.iterations, conflicts=run.conflicts,
                          stopped=reason)
            else:
                self._end("step_preempted", run, reason=reason)
            self.stack.pop()

    # -- evaluation -------------------------------------------------------------------------
    def observe(self, source: str) -> object:
        """Call a primitive (or read a need) and remember its outcome for ``matches``."""
        primitive = self.primitives.get(source)
        value: object = primitive.read() if primitive is not None else self.need(source)
        self.last[source] = value
        return value

    def resolve(self, condition: Condition) -> Condition:
        """Replace ``matches(X)`` by the latest outcome of ``X``."""
        expected = condition.expected
        if isinstance(expected, Matches):
            if expected.source not in self.last:
                raise RuntimeError(
                    f"{condition.describe()}: {expected.source} has not been evaluated yet; "
                    "put its anticipation before this one"
                )
            return Condition(condition.source, self.last[expected.source])  # type: ignore[arg-type]
        return condition

    def holds(self, condition: Condition) -> bool:
        """Evaluate ``condition`` now."""
        if condition.expected is ASSIGNED:
            raise RuntimeError(f"goal {condition.describe()} was never assigned by a parent step")
        return value_matches(condition.expected, self.observe(condition.source), self.tolerance)

    # -- running ----------------------------------------------------------------------------
    def run(self, step: Step, goal: Condition | None = None, maintain: bool = False) -> StepRun:
        """Run ``step`` until its goal holds (returns True) or it fails upward (returns False).

        Args:
            step: the step.
            goal: the goal its parent assigned (``matches``); the step's own goal when None.
            maintain: a maintenance run of a path that already reached its goal (see
                :class:`~embodied_pet.core.process.Process`); its events say so.
        """
        asked = goal or step.goal
        memory = self.memory.setdefault(step.name, {})
        goal = step.begin(asked, memory) if asked.expected is not ASSIGNED else asked
        check_after = (goal.source in self.event_sources or step.goal.expected is ASSIGNED
                       or goal.source not in self.primitives)
        tracing = self.trace.enabled
        run = _Run(step, goal, self.trace.tick, maintain)
        self.stack.append(run)
        if tracing:
            if goal != asked:
                self._emit("adaptation", step, action="reassign_goal",
                           detail=f"{step.name} goal {asked.describe()} -> {goal.describe()} "
                           "(learnt from an earlier conflict)")
            if maintain:
                self._emit("step_entered", step, goal=goal.describe(), maintain=True)
            else:
                self._emit("step_entered", step, goal=goal.describe())
        conflicts = 0  # consecutive ones
        try:
            while True:
                if not check_after and self.holds(goal):
                    break
                run.iterations += 1
                start = self.ticks
                failed = yield from self._iterate(run, memory)
                if check_after and failed is None and self.holds(goal):
                    break
                if failed is not None:
                    conflicts += 1
                    run.conflicts += 1
                    action = step.adapt(goal, failed, memory)
                    if tracing and action:
                        self._emit("adaptation", step, action="recompose", detail=action)
                    if conflicts > step.max_conflicts:
                        if tracing:
                            self._end("step_failed", run, conflicts=conflicts)
                        return False
                    if tracing and not action:
                        self._emit("adaptation", step, action="retry",
                                   detail=f"try {conflicts + 1} of {step.max_conflicts + 1} "
                                   f"after {failed.describe()} broke")
                else:
                    conflicts = 0
                if self.ticks == start:
                    self.ticks += 1
                    yield
            if tracing:
                self._end("step_done", run, iterations=run.iterations, conflicts=run.conflicts)
            return True
        finally:
            if self.stack and self.stack[-1] is run:  # Executor.stop may have ended it already
                self.stack.pop()

    def _iterate(self, run: _Run, memory: dict[str, Any]) -> Generator[None, None, Condition | None]:
        """One walk over the anticipations; returns the condition that broke, or None."""
        step, goal = run.step, run.goal
        pending: list[Condition] = []
        anticipations = step.compose(goal, memory)
        last = len(anticipations) - 1
        for i, condition in enumerate(anticipations):
            source = condition.source
            if source in self.motor_sources:
                self.primitives[source].initiate()  # type: ignore[misc]
                self.initiated.append(source)
                pending.append(condition)
                if i < last and anticipations[i + 1].source in self.motor_sources:
                    continue
                self.ticks += 1
                run.pending = True
                yield
                run.pending = False
                self.initiated.clear()
                broken = [m for m in pending
                          if not self._check(step, m, m, self.observe(m.source))]
                if broken:
                    return broken[0]
                pending.clear()
                continue
            child = step.child_for.get(source)
            if child is None:
                if not self._check(step, condition, condition, self.observe(source)):
                    return condition
                continue
            resolved = self.resolve(condition)
            emerging = child.goal.expected is ASSIGNED
            if not emerging and source not in self.event_sources \
                    and resolved.expected is not ANYTHING and self.holds(resolved):
                self._check(step, condition, resolved, self.last[source])
                continue
            if isinstance(condition.expected, Matches):
                self._assign(child, resolved)
            done = yield from self.run(child, resolved if emerging else None)
            if self.trace.enabled:
                outcome = f"{child.name} {'done' if done else 'failed'}"
                self._emit("anticipation", step, source=source, condition=condition.describe(),
                           expected=_json(resolved.expected), observed=outcome, matched=done)
                if not done:
                    self._emit("conflict", step, source=source,
                               expected=_json(resolved.expected), observed=outcome)
            if not done:
                return condition
        return None

    def _check(self, step: Step, condition: Condition, resolved: Condition,
               observed: object) -> bool:
        """Compare ``observed`` with ``resolved`` (``condition`` as the step defines it)."""
        matched = value_matches(resolved.expected, observed, self.tolerance)
        if self.trace.enabled:
            expected, seen = _json(resolved.expected), _json(observed)
            self._emit("anticipation", step, source=condition.source,
                       condition=condition.describe(), expected=expected, observed=seen,
                       matched=matched)
            if not matched:
                self._emit("conflict", step, source=condition.source, expected=expected,
                           observed=seen)
        return matched

    def _assign(self, child: Step, goal: Condition) -> None:
        """Record the Fig. 2 adaptation when the goal assigned to ``child`` changes."""
        previous = self.assigned.get(child.name)
        if previous is not None and value_matches(previous, goal.expected, self.tolerance):  # type: ignore[arg-type]
            return
        self.assigned[child.name] = goal.expected
        if self.trace.enabled and previous is not None:
            self._emit("adaptation", child, action="assign_goal",
                       detail=f"{child.name} goal {child.goal.source} is "
                       f"{format_value(previous)} -> {format_value(goal.expected)}")
