"""Prints a process's step hierarchy as a tree, with no body attached (like py_trees' unicode_tree)."""

from __future__ import annotations

from collections.abc import Mapping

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
    lines = [f"{process.name} process  (need: {process.need})"]
    for i, step in enumerate(process.path):
        last = i == len(process.path) - 1
        lines.append(("└── " if last else "├── ") + _header(step, specs))
        lines.extend(_step_lines(step, specs, "    " if last else "│   "))
    return "\n".join(lines)
