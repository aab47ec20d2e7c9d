"""Adaptation with new knowledge: a conflict that recurs at the same step under the same outcome
adds a step to the process path (the paper: an adaptation resolves a conflict "by using the
pre-existing knowledge or by acquiring new knowledge", and may "add additional steps to the
process path").

From memory (:mod:`.memory`), a conflict *recurs* when one step's check of one condition broke
with the same observed outcome at least :data:`MIN_COUNT` times, in at least
:data:`MIN_SHARE` of that condition's checks at the step. The repair is structural, as the
executor reads a path: when the step has no child realising the condition's source, a step whose
goal realises it (the library's own, else a pool's, linked as discovery links them) becomes its
child, so the anticipation is reached by acting instead of broken by waiting (a step that
expects the food smell to grow, with no child to make it grow, breaks on every tick at rest).
The adapted library is a module that rebuilds the same steps (:func:`adapted_library`): the
knowledge is kept across episodes.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from embodied_pet.core.conditions import ASSIGNED
from embodied_pet.core.library import ProcessSpec, StepLibrary
from embodied_pet.core.steps import Step
from embodied_pet.errors import ConfigError
from embodied_pet.learning.discovery import linked_steps, load_pool
from embodied_pet.learning.memory import Memory
from embodied_pet.learning.mining import library_steps
from embodied_pet.libraries import load_library

MIN_COUNT = 10
"""Broken checks with one outcome, at one step, before a conflict counts as recurring."""
MIN_SHARE = 0.25
"""The share of the condition's checks at the step that must have broken that way."""


@dataclass(frozen=True)
class Recurring:
    """A conflict that recurs: ``step``'s check of ``condition`` observed ``observed``."""

    body: str
    step: str
    condition: str
    observed: str
    count: int
    checks: int
    episodes: int

    @property
    def share(self) -> float:
        return self.count / self.checks

    def describe(self) -> str:
        return (f"{self.step}: {self.condition} broke with {self.observed} in {self.count} of "
                f"{self.checks} checks ({self.episodes} episodes, {self.body})")


@dataclass(frozen=True)
class Addition:
    """A step added to the path: ``child`` under ``parent``, for the conflict ``because``."""

    parent: str
    child: str
    because: Recurring
    source: str  # where the child comes from: the library or the pool

    def describe(self) -> str:
        return (f"{self.child} added under {self.parent} (from the {self.source}): "
                f"{self.because.describe()}; {self.child}'s goal realises it")


def recurring_conflicts(memory: Memory, min_count: int = MIN_COUNT,
                        min_share: float = MIN_SHARE) -> list[Recurring]:
    """The conflicts that recur, per body, most frequent first (ties in name order)."""
    broke: Counter[tuple[str, str, str, str]] = Counter()
    checked: Counter[tuple[str, str, str]] = Counter()
    episodes: dict[tuple[str, str, str, str], set[str]] = {}
    for run in memory.runs:
        for check in run.checks:
            if check.by != run.step:  # each check once: in the run of the step that made it
                continue
            key = (run.body, run.step, check.condition)
            checked[key] += 1
            if not check.held:
                full = (*key, check.observed)
                broke[full] += 1
                episodes.setdefault(full, set()).add(run.episode)
    out = [Recurring(body, step, condition, observed, n, checked[(body, step, condition)],
                     len(episodes[(body, step, condition, observed)]))
           for (body, step, condition, observed), n in broke.items()
           if n >= min_count and n >= min_share * checked[(body, step, condition)]]
    return sorted(out, key=lambda r: (-r.count, r.body, r.step, r.condition, r.observed))


def repairs(library: StepLibrary, recurring: Sequence[Recurring],
            pool_steps: dict[str, Step] | None = None) -> list[Addition]:
    """The additions that resolve ``recurring`` conflicts: for each, a step whose goal realises
    the broken condition, under a step with no child for its source (one addition per
    (step, source); none that would make a cycle)."""
    steps = {s.name: s for s in library_steps(library)}
    out: list[Addition] = []
    for conflict in recurring:
        step = steps.get(conflict.step)
        if step is None:
            continue
        anticipation = next((a for a in step.anticipations
                             if a.describe() == conflict.condition), None)
        if anticipation is None or anticipation.source in step.child_for:
            continue  # a child realises it already: the conflict is that child's failing
        if any(a.parent == step.name and _goal_source(a.child, steps, pool_steps)
               == anticipation.source for a in out):
            continue
        for origin, pool in (("library", steps), ("pool", pool_steps or {})):
            child = next((s for s in pool.values() if s.name != step.name
                          and s.goal.source == anticipation.source
                          and (s.goal.expected is ASSIGNED
                               or s.goal.expected == anticipation.expected)
                          and step.name not in {d.name for d in s.walk()}), None)
            if child is not None:
                out.append(Addition(step.name, child.name, conflict, origin))
                break
    return out


def _goal_source(name: str, steps: dict[str, Step],
                      pool_steps: dict[str, Step] | None) -> str:
    step = steps.get(name) or (pool_steps or {}).get(name)
    return step.goal.source if step is not None else ""


def adapted_library(library_name: str, additions: Sequence[Sequence[str]],
                    pool_name: str | None = None, name: str = "") -> StepLibrary:
    """``library_name``'s library with each ``(parent, child)`` added: the child is the
    library's step of that name, else the pool's (linked); the steps above the parent are
    rebuilt, the others are the library's own objects. What an adapted module calls."""
    library = load_library(library_name)
    own = {s.name: s for s in library_steps(library)}
    pool = linked_steps(load_pool(pool_name)) if pool_name else {}
    extra: dict[str, list[Step]] = {}
    for parent, child in additions:
        found = own.get(child) or pool.get(child)
        if parent not in own or found is None:
            raise ConfigError(f"adapted library: cannot add {child!r} under {parent!r}: "
                              f"{parent!r} is not a step of {library.name}"
                              if parent not in own else
                              f"adapted library: no step {child!r} in {library.name} or the pool")
        extra.setdefault(parent, []).append(found)
    built: dict[str, Step] = {}

    def rebuild(step: Step) -> Step:
        if step.name in built:
            return built[step.name]
        kids = [rebuild(c) for c in step.children] + extra.get(step.name, [])
        same = len(kids) == len(step.children) and all(
            a is b for a, b in zip(kids, step.children, strict=True))
        try:
            built[step.name] = step if same else step.with_children(kids)
        except TypeError as exc:
            raise ConfigError(f"adapted library: {exc}; no step can be added under it") from None
        return built[step.name]

    processes = tuple(ProcessSpec(p.name, p.need, tuple(rebuild(s) for s in p.path),
                                  p.activity, p.served_by) for p in library.processes)
    return StepLibrary(name=name or f"{library.name}-adapted", primitives=library.primitives,
                       processes=processes, policies=library.policies,
                       derived_needs=library.derived_needs,
                       description=f"{library.name} with steps added for its recurring conflicts")


def adapted_module(library_name: str, pool_name: str | None, additions: Sequence[Addition],
                   recurring: Sequence[Recurring]) -> str:
    """The adapted library as a module ``--library`` loads, its evidence in the docstring."""
    head = (f"The step library {library_name} adapted by 'embodied-pet adapt' from its "
            "recurring conflicts:")
    lines = [head, ""]
    lines += [a.describe() for a in additions] or ["(no addition)"]
    pairs = [(a.parent, a.child) for a in additions]
    doc = "\n".join(lines)
    return (f'"""{doc}\n"""\n\nfrom embodied_pet.learning.adaptation import adapted_library\n\n'
            f"LIBRARY = adapted_library({library_name!r}, {pairs!r}, pool_name={pool_name!r})\n")


def markdown(library_name: str, recurring: Sequence[Recurring],
             additions: Sequence[Addition]) -> str:
    """``adaptation.md``: every recurring conflict, and what was added for it."""
    fixed = {(a.because.step, a.because.condition, a.because.observed): a for a in additions}
    rule = (f"A conflict recurs at {MIN_COUNT} broken checks with one outcome, at least "
            f"{MIN_SHARE:.0%} of the condition's checks at the step.")
    out = [f"# Recurring conflicts of {library_name}", "", rule, "",
           "| body | step | condition | observed | broke / checks | episodes | added |",
           "|---|---|---|---|---|---|---|"]
    for r in recurring:
        a = fixed.get((r.step, r.condition, r.observed))
        out.append(f"| {r.body} | {r.step} | {r.condition} | {r.observed} | {r.count} / "
                   f"{r.checks} | {r.episodes} | {f'{a.child} under {a.parent}' if a else '-'} |")
    if not recurring:
        out.append("| - | - | - | - | - | - | - |")
    out += ["", *[f"- {a.describe()}" for a in additions]]
    return "\n".join(out) + "\n"


def write(library_name: str, pool_name: str | None, recurring: Sequence[Recurring],
          additions: Sequence[Addition], folder: Any) -> None:
    """``adaptation.md``, and ``adapted.py`` when something was added, into ``folder``."""
    folder.write_text("adaptation.md", markdown(library_name, recurring, additions))
    if additions:
        folder.write_text("adapted.py", adapted_module(library_name, pool_name, additions,
                                                       recurring))
