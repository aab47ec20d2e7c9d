"""A step pool: what a library is before it has process paths (the paper's learnt skill).

A pool gives the primitives, the steps (goals and anticipations; their children are what
discovery links), the needs with the activity that serves each, the arbiter's policies and a
derived need's rules: everything :class:`~embodied_pet.core.library.StepLibrary` holds but the
process paths, which :mod:`embodied_pet.learning.discovery` builds.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from embodied_pet.core.arbiter import TriggerPolicy
from embodied_pet.core.needs import DerivedNeed
from embodied_pet.core.primitives import PrimitiveSpec
from embodied_pet.core.process import ServedBy
from embodied_pet.core.steps import Step


@dataclass(frozen=True)
class NeedGoal:
    """A need a process must bring to 0, and the activity that serves it (its efficiency).

    Attributes:
        need: the need's name (``hunger``).
        activity, served_by: as :class:`~embodied_pet.core.library.ProcessSpec`'s.
        process: its process's name; the need's when empty.
    """

    need: str
    activity: str = ""
    served_by: ServedBy | None = None
    process: str = ""

    @property
    def process_name(self) -> str:
        return self.process or self.need


@dataclass(frozen=True)
class StepPool:
    """Steps without process paths.

    Attributes:
        name: the pool's name.
        primitives: symbol -> spec of every primitive the steps and the learnt paths may use.
        steps: the steps; a step's children are ignored (discovery links them by their goals).
        needs: the needs, each of which gets a process.
        policies: the arbiter's policies, one per need's process.
        root_max_conflicts: consecutive conflicting iterations a learnt process step tolerates.
        derived_needs: as the library's.
        description: one line.

    Raises:
        ValueError: no steps, two steps of one name, or a policy for a need the pool lacks.
    """

    name: str
    primitives: Mapping[str, PrimitiveSpec]
    steps: tuple[Step, ...]
    needs: tuple[NeedGoal, ...]
    policies: tuple[TriggerPolicy, ...]
    root_max_conflicts: int = 10
    derived_needs: tuple[DerivedNeed, ...] = ()
    description: str = ""

    def __post_init__(self) -> None:
        names = [s.name for s in self.steps]
        if not names or len(set(names)) != len(names):
            raise ValueError(f"pool {self.name}: its steps must be at least one, each name once, "
                             f"got {names}")
        needs = {n.process_name: n.need for n in self.needs}
        for policy in self.policies:
            if needs.get(policy.process) != policy.need:
                raise ValueError(f"pool {self.name}: policy {policy.process!r} ({policy.need}) "
                                 f"must be one of its needs' processes "
                                 f"{sorted(f'{p} ({n})' for p, n in needs.items())}")
        missing = sorted(set(needs) - {p.process for p in self.policies})
        if missing:
            raise ValueError(f"pool {self.name}: processes {missing} have no policy; without "
                             "one a process never turns on (give a TriggerPolicy for each)")
