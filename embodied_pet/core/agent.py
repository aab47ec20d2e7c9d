"""The agent: needs, arbiter and processes driving one body, one tick at a time."""

from __future__ import annotations

from collections.abc import Callable, Generator, Mapping, Sequence
from typing import Any

from embodied_pet.core.arbiter import Arbiter
from embodied_pet.core.conditions import Tolerance
from embodied_pet.core.executor import Executor
from embodied_pet.core.needs import DerivedNeed, DerivedNeeds
from embodied_pet.core.primitives import Body
from embodied_pet.core.process import Process, served_activity
from embodied_pet.core.trace import Trace


class Agent:
    """Runs the active process's path on a body.

    Each :meth:`tick`: read the needs, let the arbiter choose the process, resume that process
    until it waits for the body, then advance the body one tick and update the derived needs.

    Args:
        body: the body to drive.
        processes: one process per arbiter policy.
        arbiter: decides which process is active.
        trace: receives every event.
        tolerance: matching tolerances for conditions.
        derived: needs the step library derives from primitive outcomes (the body's own needs
            are read from the body).
    """

    def __init__(self, body: Body, processes: Sequence[Process], arbiter: Arbiter,
                 trace: Trace, tolerance: Tolerance | None = None,
                 derived: Sequence[DerivedNeed] = ()) -> None:
        by_name = {p.name: p for p in processes}
        missing = [pol.process for pol in arbiter.policies if pol.process not in by_name]
        if missing:
            raise ValueError(f"arbiter policies name processes {missing} that were not given")
        self.body = body
        self.processes = by_name
        self.arbiter = arbiter
        self.trace = trace
        self.executor = Executor(body, trace, tolerance, need=self.need)
        self.derived = DerivedNeeds(derived, self.executor.tolerance)
        self.need_names = tuple(dict.fromkeys(pol.need for pol in arbiter.policies))
        for pol in arbiter.policies:
            for need in pol.requires_below:
                if need not in self.need_names:
                    self.need_names += (need,)
        self.tick_count = 0
        self.path = ""
        self._running: str | None = None
        self._run: Generator[None, None, None] | None = None

    def need(self, name: str) -> float:
        """The current value of a need: a derived one, else the body's."""
        derived = self.derived.levels.get(name)
        return derived.value if derived is not None else self.body.need(name)

    def needs(self) -> dict[str, float]:
        """Current need values."""
        return {n: self.need(n) for n in self.need_names}

    def activity(self, body_activity: str) -> str:
        """What the agent did in the last tick, as the episode table, the figures and the
        overlay say it: the active process's activity when the tick served it (its
        ``served_by``: resting, when the body reports ``eating`` at a dock while ``rest`` is
        active), else the activity of the derived need served in the last tick when the body
        reports no consummatory activity (it is only ``moving`` or ``idle``), else the body's
        activity (what it reports)."""
        return self.served(body_activity) or self.derived.activity(body_activity)

    def served(self, body_activity: str, primitives: Mapping[str, Any] | None = None,
               need: Callable[[str], float] | None = None) -> str:
        """The active process's activity when the last tick served it (see
        :class:`~embodied_pet.core.process.ServedBy`), else ``""``.

        Args:
            body_activity: what the body reported for the tick.
            primitives, need: where a ``served_by`` condition reads its source after the tick;
                default this agent's body and needs (an agent over an observed body, the
                environments' policy, is given the environment's).
        """
        active = self.arbiter.active_process
        process = self.processes[active] if active is not None else None
        if process is None or process.served_by is None:
            return ""
        return served_activity(process, body_activity,
                               self.body.primitives if primitives is None else primitives,
                               self.need if need is None else need, self.executor.tolerance)

    def tick(self) -> None:
        """One agent tick; afterwards :attr:`path` is the step path that acted in it."""
        self.trace.tick = self.tick_count
        active = self.arbiter.update(self.needs())
        if active != self._running:
            if self._run is not None:
                self.executor.stop(self.arbiter.switch_reason)
                self._run.close()
            self._running = active
            self._run = self.processes[active].run(self.executor) if active else None
            if active is None:
                self.executor.start_process("")
        if self._run is not None:
            next(self._run)
        self.path = self.executor.path()
        self.body.tick()
        if self.derived.levels:
            self.derived.update(self.body.primitives, self.need)
        self.tick_count += 1

    def close(self) -> None:
        """End the episode: the running process stops (its running steps end as
        ``episode_end``) and its steps exit cleanly."""
        if self._run is not None:
            self.trace.tick = self.tick_count
            self.executor.stop("episode_end")
            self._run.close()
            self._run = None
