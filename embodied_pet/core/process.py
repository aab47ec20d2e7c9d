"""Processes: the execution context that answers one need by running its process path."""

from __future__ import annotations

from collections.abc import Generator, Sequence

from embodied_pet.core.executor import Executor
from embodied_pet.core.steps import Step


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
    """

    def __init__(self, name: str, need: str, path: Sequence[Step]) -> None:
        if not path:
            raise ValueError(f"process {name}: the process path needs at least one step")
        self.name = name
        self.need = need
        self.path = tuple(path)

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
