"""Anticipation mining: which conditions consistently hold on the way to each step's goal, per
body, held against what the library declares (the paper: "the anticipation can be found through
establishing consistent causality").

For a step and a condition checked in its runs (its own anticipations, and those its direct
children check), per body:

- *reached runs*: the step's runs that reached its goal (``done``); maintenance runs (the goal
  held already) teach nothing and are left out, preempted runs count neither way (the arbiter
  ended them, not the world);
- *support*: the reached runs in which the condition was checked, and *confidence*: the share of
  its checks in those runs that held (an anticipation is what holds in every iteration on the way:
  one that often breaks is no consistent expectation; the iteration that reaches the goal holds
  all of them by construction, so the last check alone would prove nothing);
- *when not reached*: the same share in the runs that failed (the step gave up);
- *lead*: the median number of ticks from the condition's last holding check to the goal.

Verdicts: a declared anticipation is **confirmed** when its confidence is at least
:data:`CONFIRMED_AT`, unless it held at least as often in the runs that failed (with
:data:`CONTRAST_CHECKS` checks there, and only for a condition that can break); otherwise
**weak**, with the reason (it rarely holds, or holds as often when the goal is not reached); **no evidence** when memory
has no run of the step that reached its goal and checked it. A condition a direct child
checks that the step itself does not declare is **proposed** when it would be confirmed and was
checked in at least :data:`PROPOSAL_SUPPORT` of the reached runs (the next link of a causal
chain: ``p2 is 1`` holds on the way to ``hunger is 0`` through ``S1``).
"""

from __future__ import annotations

import statistics
from collections.abc import Iterator
from dataclasses import dataclass, field

from embodied_pet.core.library import StepLibrary
from embodied_pet.core.steps import Step
from embodied_pet.learning.memory import Memory, StepRun

CONFIRMED_AT = 0.9
"""The confidence at and above which a condition is confirmed (or proposed)."""
CONTRAST_CHECKS = 5
"""Checks in failed runs below which they say nothing against a condition."""
PROPOSAL_SUPPORT = 0.5
"""The share of a step's reached runs that must have checked a condition it does not declare
before it is proposed (one seen on the way to the goal now and then is no consistent cause)."""
VERDICTS = ("confirmed", "weak", "proposed", "no evidence")


@dataclass
class Evidence:
    """What memory holds about one condition of one step on one body.

    Attributes:
        body, step, goal: where (``goal`` as the library declares it).
        condition: in the paper's notation (``p2 is 1``).
        checked_by: the step that checks it (the step itself, or a direct child).
        declared: the step declares it as an anticipation.
        reached: the step's runs that reached its goal; failed: those that failed.
        support: reached runs in which it was checked.
        checks, held: its checks in reached runs, and how many held.
        failed_checks, failed_held: the same in failed runs.
        leads: per supporting run, ticks from its last holding check to the goal.
    """

    body: str
    step: str
    goal: str
    condition: str
    checked_by: str
    declared: bool
    reached: int = 0
    failed: int = 0
    support: int = 0
    checks: int = 0
    held: int = 0
    failed_checks: int = 0
    failed_held: int = 0
    leads: list[int] = field(default_factory=list)

    @property
    def confidence(self) -> float:
        """Share of its checks in reached runs that held (0 when never checked there)."""
        return self.held / self.checks if self.checks else 0.0

    @property
    def when_failed(self) -> float | None:
        """Share of its checks in failed runs that held; None when no failed run checked it."""
        return self.failed_held / self.failed_checks if self.failed_checks else None

    @property
    def lead(self) -> float | None:
        """Median ticks from its last holding check to the goal; None without support."""
        return float(statistics.median(self.leads)) if self.leads else None

    @property
    def as_often_when_failed(self) -> bool:
        """It held at least as often in failed runs (of which there are enough checks) as on
        the way to the goal, and it can break at all (``p7 is ANYTHING`` never does: a
        condition that held in every check is a precondition, no evidence either way)."""
        failed = self.when_failed
        breaks = self.held < self.checks or self.failed_held < self.failed_checks
        return (failed is not None and self.failed_checks >= CONTRAST_CHECKS and breaks
                and failed >= self.confidence)

    @property
    def verdict(self) -> str:
        """``confirmed``, ``weak``, ``proposed`` or ``no evidence`` (a declared anticipation
        never checked in a run that reached the goal); ``""``: an undeclared condition that
        does not hold consistently, which is no proposal."""
        if self.declared and not self.checks:
            return "no evidence"
        strong = (self.checks > 0 and self.confidence >= CONFIRMED_AT
                  and not self.as_often_when_failed)
        if self.declared:
            return "confirmed" if strong else "weak"
        return "proposed" if strong and self.support >= PROPOSAL_SUPPORT * self.reached else ""

    @property
    def why(self) -> str:
        """The evidence in one sentence a reader can check against the counts."""
        if not self.checks:
            return (f"never checked in a run that reached {self.goal} ({self.reached} reached "
                    f"runs)")
        text = (f"{self.condition} held in {self.held} of {self.checks} checks on the way to "
                f"{self.goal} ({self.support} of {self.reached} reached runs"
                + (f", last {self.lead:g} ticks before it)" if self.lead is not None else ")"))
        failed = self.when_failed
        if failed is not None:
            text += f"; in failed runs {self.failed_held} of {self.failed_checks}"
        if self.verdict == "weak":
            text += ("; holds as often when the goal is not reached"
                     if self.as_often_when_failed else f"; rarely holds (below {CONFIRMED_AT:g})")
        return text


@dataclass
class Mined:
    """The mined evidence, per body and step in the library's order.

    Attributes:
        library: the library's name.
        bodies: the bodies, in memory's order.
        steps: every step of the library (name -> its goal), in process-path order.
        evidence: every row, grouped by body, then step, declared anticipations first.
        episodes: run folders read, per body.
        unknown: steps in memory that the library does not have (their runs are not mined).
    """

    library: str
    bodies: list[str]
    steps: dict[str, str]
    evidence: list[Evidence]
    episodes: dict[str, int]
    unknown: list[str]

    def of(self, body: str, step: str) -> list[Evidence]:
        """The rows of one step on one body."""
        return [e for e in self.evidence if e.body == body and e.step == step]

    def find(self, body: str, step: str, condition: str) -> Evidence | None:
        """The row of a declared anticipation (or a proposal) of a step on a body."""
        rows = [e for e in self.of(body, step) if e.condition == condition]
        return next((e for e in rows if e.declared), rows[0] if rows else None)


def library_steps(library: StepLibrary) -> list[Step]:
    """Every step of the library's process paths, each once, depth first in process order."""
    seen: dict[str, Step] = {}
    for process in library.processes:
        for top in process.path:
            for step in top.walk():
                seen.setdefault(step.name, step)
    return list(seen.values())


def mine(memory: Memory, library: StepLibrary) -> Mined:
    """The evidence for every step of ``library`` in ``memory``, per body (deterministic: a
    function of memory's order)."""
    steps = library_steps(library)
    by_name = {s.name: s for s in steps}
    children = {s.name: {c.name for c in s.children} for s in steps}
    unknown = sorted({r.step for r in memory.runs} - set(by_name))
    rows: list[Evidence] = []
    for body in memory.bodies():
        runs = [r for r in memory.runs if r.body == body and r.step in by_name
                and not r.maintain]
        for step in steps:
            rows.extend(_evidence(body, step, [r for r in runs if r.step == step.name],
                                  children[step.name]))
    episodes = {b: sum(e.body == b for e in memory.episodes) for b in memory.bodies()}
    return Mined(library.name, memory.bodies(), {s.name: s.goal.describe() for s in steps},
                 rows, episodes, unknown)


def _evidence(body: str, step: Step, runs: list[StepRun], children: set[str]) -> Iterator[
        Evidence]:
    goal = step.goal.describe()
    own = [a.describe() for a in step.anticipations]
    table = {(c, step.name): Evidence(body, step.name, goal, c, step.name, True) for c in own}
    for run in runs:
        if run.outcome == "preempted":
            continue
        reached = run.outcome == "done"
        last: dict[tuple[str, str], int] = {}
        for check in run.checks:
            if check.by == step.name and check.condition not in own:
                continue  # a check the library does not declare (memory of another library)
            if check.by != step.name and (check.by not in children or check.condition in own):
                continue  # deeper than a direct child (its own evidence), or the child's check
                # of what it realises for this step (this step's own check counts that)
            key = (check.condition, check.by)
            row = table.get(key)
            if row is None:
                row = table[key] = Evidence(body, step.name, goal, check.condition, check.by,
                                            False)
            if reached:
                row.checks += 1
                row.held += check.held
                if check.held:
                    last[key] = check.tick
            else:
                row.failed_checks += 1
                row.failed_held += check.held
        if reached:
            checked = {(c.condition, c.by) for c in run.checks}
            for key, row in table.items():
                row.support += key in checked
                if key in last:
                    row.leads.append(run.end - last[key])
    done = sum(r.outcome == "done" for r in runs)
    failed = sum(r.outcome == "failed" for r in runs)
    for row in table.values():
        row.reached, row.failed = done, failed
    yield from (table[(c, step.name)] for c in own)
    yield from sorted((r for r in table.values() if not r.declared),
                      key=lambda r: (r.checked_by, r.condition))
