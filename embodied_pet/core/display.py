"""Prints a process's step hierarchy as a tree, with no body attached (like py_trees' unicode_tree)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from embodied_pet.core.arbiter import TriggerPolicy
from embodied_pet.core.needs import DerivedNeed
from embodied_pet.core.primitives import PrimitiveSpec
from embodied_pet.core.process import Process
from embodied_pet.core.steps import Step


def _primitive(source: str, specs: Mapping[str, PrimitiveSpec]) -> str:
    spec = specs.get(source)
    if spec is None:
        return f"need {source}"
    kind = "motor" if spec.motor else "sensor"
    return f"{spec.symbol}() -> {spec.outcome}: {spec.experience} [{kind}]"


def _step_lines(step: Step, specs: Mapping[str, PrimitiveSpec], prefix: str) -> list[str]:
    lines = []
    items = list(step.anticipations)
    for i, cond in enumerate(items):
        last = i == len(items) - 1
        branch, cont = ("└── ", "    ") if last else ("├── ", "│   ")
        child = step.child_for.get(cond.source)
        if child is None:
            lines.append(f"{prefix}{branch}anticipation {cond.describe()}  ·  "
                         f"{_primitive(cond.source, specs)}")
        else:
            lines.append(f"{prefix}{branch}anticipation {cond.describe()}  ->  {child.name}")
            lines.append(f"{prefix}{cont}└── {_header(child, specs)}")
            lines.extend(_step_lines(child, specs, prefix + cont + "    "))
    return lines


def _header(step: Step, specs: Mapping[str, PrimitiveSpec]) -> str:
    text = f"{step.name}  goal {step.goal.describe()}"
    if step.description:
        text += f"  ({step.description})"
    return text


def render_tree(process: Process, specs: Mapping[str, PrimitiveSpec]) -> str:
    """The process path of ``process`` as text: steps, goals, anticipations, primitives."""
    served = (f"; served by {process.served_by.describe()}"
              if process.served_by is not None else "")
    activity = f", activity: {process.activity}{served}" if process.activity else ""
    lines = [f"{process.name} process  (need: {process.need}{activity})"]
    for i, step in enumerate(process.path):
        last = i == len(process.path) - 1
        lines.append(("└── " if last else "├── ") + _header(step, specs))
        lines.extend(_step_lines(step, specs, "    " if last else "│   "))
    return "\n".join(lines)


def _level(value: float | None) -> str:
    return "-" if value is None else f"{value:g}"


def render_policies(policies: Sequence[TriggerPolicy]) -> str:
    """The arbiter's trigger policies, by priority: each process's need, its hysteresis
    thresholds, what it requires of the other needs and below which level it yields."""
    lines = ["arbiter policies  (by priority, highest first)"]
    for i, p in enumerate(policies):
        branch = "└── " if i == len(policies) - 1 else "├── "
        parts = [f"on when {p.need} > {_level(p.on_above)}",
                 f"off at {p.need} <= {_level(p.off_at)}" if p.off_at is not None
                 else "off only when another process preempts it"]
        parts += [f"requires {n} < {_level(v)}" for n, v in p.requires_below.items()]
        if p.yields_below is not None:
            parts.append(f"yields below {p.need} {_level(p.yields_below)}")
        lines.append(f"{branch}{i + 1}. {p.process} ({p.need}): " + "; ".join(parts))
    return "\n".join(lines)


def render_derived(derived: Sequence[DerivedNeed]) -> str:
    """The library's derived needs: their rates, when they are served and by what activity."""
    lines = ["derived needs  (the library's own, updated after every tick)"]
    for i, d in enumerate(derived):
        branch = "└── " if i == len(derived) - 1 else "├── "
        served = f" ({d.activity})" if d.activity else ""
        lines.append(f"{branch}{d.name}: starts at {d.initial:g}; {d.per_tick:+g} a tick, "
                     f"{d.per_tick_while:+g} a tick while {d.while_.describe()}{served}")
    return "\n".join(lines)
