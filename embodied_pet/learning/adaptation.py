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

Unlike mining, maintenance runs count: a conflict that recurs while the goal is held recurs all
the same. Outcomes are grouped by their exact text, so a check on a continuous reading (an
Amplitude) rarely breaks ten times with one outcome: recurring conflicts are on discrete
outcomes (Change, Result, a child's ``failed``).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from embodied_pet.core.library import ProcessSpec, StepLibrary
from embodied_pet.core.steps import Step
from embodied_pet.errors import ConfigError
from embodied_pet.learning.discovery import closure, linked_steps, load_pool, realises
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
    the broken condition (the library's, else the pool's), under a step with no child for its
    source. One addition per (step, source); none that would close a cycle, counting the
    additions before it; none under a step that it or a step above it cannot be rebuilt
    (a subclass such as the movement step)."""
    steps = {s.name: s for s in library_steps(library)}
    above = _parents(library)
    graph = {name: {c.name for c in s.children} for name, s in steps.items()}
    out: list[Addition] = []
    done: set[tuple[str, str]] = set()
    for conflict in recurring:
        step = steps.get(conflict.step)
        if step is None:
            continue
        anticipation = next((a for a in step.anticipations
                             if a.describe() == conflict.condition), None)
        if (anticipation is None or anticipation.source in step.child_for
                or (step.name, anticipation.source) in done
                or not all(type(steps[n]) is Step for n in _lineage(step.name, above))):
            continue  # a child realises it already (the conflict is that child's failing)
        for origin, source in (("library", steps), ("pool", pool_steps or {})):
            child = next((c for c in source.values() if c.name != step.name
                          and realises(c, anticipation)
                          and not _reaches(c, step.name, graph)), None)
            if child is not None:
                out.append(Addition(step.name, child.name, conflict, origin))
                done.add((step.name, anticipation.source))
                graph.setdefault(step.name, set()).add(child.name)
                break
    return out


def _parents(library: StepLibrary) -> dict[str, set[str]]:
    """Each step's parents in the library's paths."""
    out: dict[str, set[str]] = {}
    for s in library_steps(library):
        for c in s.children:
            out.setdefault(c.name, set()).add(s.name)
    return out


def _lineage(name: str, parents: dict[str, set[str]]) -> set[str]:
    """The step and every step above it."""
    return closure([name], parents)


def _reaches(child: Step, target: str, graph: dict[str, set[str]]) -> bool:
    """Whether ``target`` is ``child`` or below it, in its own tree or through additions."""
    return target in closure([d.name for d in child.walk()], graph)


def adapted_library(library_name: str, additions: Sequence[Sequence[str]],
                    pool_name: str | None = None, name: str = "") -> StepLibrary:
    """``library_name``'s library with each ``(parent, child, source)`` added: the child is the
    library's step of that name (source ``library``) or the pool's, linked (``pool``); the
    steps above the parent are rebuilt, the others are the library's own objects. What an
    adapted module calls."""
    library = load_library(library_name)
    own = {s.name: s for s in library_steps(library)}
    pool = linked_steps(load_pool(pool_name)) if pool_name else {}
    extra: dict[str, list[Step]] = {}
    for parent, child, source in additions:
        found = (own if source == "library" else pool if source == "pool" else {}).get(child)
        if parent not in own:
            raise ConfigError(f"adapted library: cannot add {child!r} under {parent!r}, which is "
                              f"not a step of {library.name}; its steps: {sorted(own)}")
        if found is None:
            raise ConfigError(f"adapted library: no step {child!r} in the {source} "
                              f"({library.name if source == 'library' else pool_name}); "
                              "the source must be 'library' or 'pool'")
        extra.setdefault(parent, []).append(found)
    built: dict[int, Step] = {}
    under_way: set[int] = set()

    def rebuild(step: Step) -> Step:
        if id(step) in built:
            return built[id(step)]
        if id(step) in under_way:
            raise ConfigError(f"adapted library: adding under {step.name} closes a cycle")
        under_way.add(id(step))
        added = extra.get(step.name, []) if own.get(step.name) is step else []
        kids = [rebuild(c) for c in (*step.children, *added)]
        same = not added and all(a is b for a, b in zip(kids, step.children, strict=True))
        try:
            built[id(step)] = step if same else step.with_children(kids)
        except (TypeError, ValueError) as exc:
            raise ConfigError(f"adapted library: cannot rebuild {step.name} with its new "
                              f"children: {exc}") from None
        under_way.discard(id(step))
        return built[id(step)]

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
    triples = [(a.parent, a.child, a.source) for a in additions]
    pool = pool_name if any(a.source == "pool" for a in additions) else None
    doc = "\n".join(lines)
    return (f'"""{doc}\n"""\n\nfrom embodied_pet.learning.adaptation import adapted_library\n\n'
            f"LIBRARY = adapted_library({library_name!r}, {triples!r}, pool_name={pool!r})\n")


def markdown(library_name: str, recurring: Sequence[Recurring],
             additions: Sequence[Addition]) -> str:
    """``adaptation.md``: every recurring conflict, and what was added for it."""
    fixed = {(a.because.step, a.because.condition): a for a in additions}  # any outcome
    rule = (f"A conflict recurs at {MIN_COUNT} broken checks with one outcome, at least "
            f"{MIN_SHARE:.0%} of the condition's checks at the step.")
    out = [f"# Recurring conflicts of {library_name}", "", rule, "",
           "| body | step | condition | observed | broke / checks | episodes | added |",
           "|---|---|---|---|---|---|---|"]
    for r in recurring:
        a = fixed.get((r.step, r.condition))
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
