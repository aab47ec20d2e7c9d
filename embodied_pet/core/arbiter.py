"""The arbiter: hysteresis thresholds and the binary prioritising policy (section III).

Policies are listed by priority, highest first. Each tick the arbiter decides which process is
active, at most one:

- a process *triggers* when its need is above ``on_above`` and every need in ``requires_below``
  is below its level (play triggers only while hunger < 0.2);
- an active process switches off when its need falls to ``off_at`` (``None``: never by itself);
- a triggering process of higher priority preempts the active one (hunger preempts play);
- an active process whose need is below ``yields_below`` gives way to any other process that
  triggers (hunger < 0.2 yields to play);
- with nothing active, the highest-priority triggering process switches on.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

from embodied_pet.core.trace import Trace


def _check_level(owner: str, name: str, value: float | None) -> None:
    if value is not None and not (0.0 <= value <= 1.0):
        raise ValueError(f"{owner}.{name} must be in [0, 1], got {value!r}")


@dataclass(frozen=True)
class TriggerPolicy:
    """When the process of one need switches on and off.

    Attributes:
        process: the process's name.
        need: the need it serves.
        on_above: triggers when the need is strictly above this level.
        off_at: switches off when the need is at or below this level; None: only by priority.
        requires_below: other needs that must be strictly below these levels for it to trigger.
        yields_below: when active and its need is below this, it gives way to a triggering process.
    """

    process: str
    need: str
    on_above: float
    off_at: float | None = None
    requires_below: Mapping[str, float] = field(default_factory=dict)
    yields_below: float | None = None

    def __post_init__(self) -> None:
        owner = f"arbiter.{self.process}"
        for name in ("on_above", "off_at", "yields_below"):
            _check_level(owner, name, getattr(self, name))
        for need, level in self.requires_below.items():
            _check_level(owner, f"requires_below.{need}", level)
        if self.off_at is not None and self.on_above < self.off_at:
            raise ValueError(
                f"{owner}.on_above ({self.on_above}) must not be below {owner}.off_at "
                f"({self.off_at}): the hysteresis band would be empty"
            )

    def triggers(self, needs: Mapping[str, float]) -> bool:
        """Whether this process's trigger condition holds for these need values."""
        if needs[self.need] <= self.on_above:
            return False
        return all(needs[n] < level for n, level in self.requires_below.items())

    def thresholds(self) -> list[tuple[str, float]]:
        """(need, level) pairs worth reporting when crossed."""
        out = [(self.need, self.on_above)]
        if self.off_at is not None:
            out.append((self.need, self.off_at))
        if self.yields_below is not None:
            out.append((self.need, self.yields_below))
        out.extend(self.requires_below.items())
        return out


def paper_policies(play_off_at: float | None = None) -> tuple[TriggerPolicy, TriggerPolicy]:
    """The paper's hunger and play policies (section III) with its threshold values.

    Args:
        play_off_at: the paper states no off-condition for play. ``None`` (the default): play runs
            until hunger preempts it. A level such as 0.0 also switches it off there, which can
            deadlock: hunger then rests between 0.2 and 0.7 and grows only by moving.
    """
    hunger = TriggerPolicy("hunger", "hunger", on_above=0.7, off_at=0.0, yields_below=0.2)
    play = TriggerPolicy("play", "play", on_above=0.8, off_at=play_off_at,
                         requires_below={"hunger": 0.2})
    return hunger, play


class Arbiter:
    """Chooses the active process from the need values, with hysteresis and priority.

    Args:
        policies: by priority, highest first.
        trace: receives ``threshold``, ``process_on`` and ``process_off`` events.
    """

    def __init__(self, policies: Sequence[TriggerPolicy], trace: Trace | None = None) -> None:
        names = [p.process for p in policies]
        if len(set(names)) != len(names):
            raise ValueError(f"arbiter: process names must be unique, got {names}")
        self.policies = tuple(policies)
        self.trace = trace
        self.active: TriggerPolicy | None = None
        self.switch_reason = ""  # why the last active process switched off
        self._thresholds = sorted({t for p in policies for t in p.thresholds()})
        self._previous: dict[str, float] | None = None

    @property
    def thresholds(self) -> list[tuple[str, float]]:
        """Every (need, level) pair the policies use, sorted."""
        return list(self._thresholds)

    @property
    def active_process(self) -> str | None:
        """Name of the active process, or None."""
        return self.active.process if self.active else None

    def update(self, needs: Mapping[str, float]) -> str | None:
        """Decide the active process for these need values and return its name."""
        self._report_crossings(needs)
        active = self.active
        reason = ""
        if active is not None and active.off_at is not None and needs[active.need] <= active.off_at:
            active, reason = None, "satisfied"
        for policy in self.policies:
            if policy is active:
                break
            if policy.triggers(needs):
                if active is not None:
                    reason = "preempted"
                active = policy
                break
        if active is not None and active is self.active and active.yields_below is not None \
                and needs[active.need] < active.yields_below:
            for policy in self.policies:
                if policy is not active and policy.triggers(needs):
                    active, reason = policy, "yielded"
                    break
        self._switch(active, reason or "satisfied", needs)
        return self.active_process

    def _switch(self, new: TriggerPolicy | None, reason: str, needs: Mapping[str, float]) -> None:
        old = self.active
        if new is old:
            return
        tr = self.trace
        if old is not None:
            self.switch_reason = reason
        if old is not None and tr is not None and tr.enabled:
            tr.emit("process_off", process=old.process, need=old.need,
                    value=round(needs[old.need], 6), reason=reason)
        self.active = new
        if new is not None and tr is not None and tr.enabled:
            tr.emit("process_on", process=new.process, need=new.need,
                    value=round(needs[new.need], 6))

    def _report_crossings(self, needs: Mapping[str, float]) -> None:
        tr = self.trace
        if tr is None or not tr.enabled:
            return
        prev = self._previous
        if prev is not None:
            for need, level in self._thresholds:
                a, b = prev[need], needs[need]
                if (a <= level) != (b <= level):
                    tr.emit("threshold", need=need, threshold=level,
                            direction="up" if b > level else "down", value=round(b, 6))
        self._previous = dict(needs)
