"""Shared test helpers: a scripted body for the core's semantics, and a cached grid episode."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any, ClassVar

import pytest

from embodied_pet.core.outcomes import Amplitude, Change, Result, Vector
from embodied_pet.core.primitives import Primitive, PrimitiveSpec


class ScriptedBody:
    """A body whose sensor values the test sets, and whose motor Results follow a script.

    Attributes:
        values: current outcome of every sensor primitive and need.
        motor_results: per motor symbol, a list of Results popped at each executed movement
            (the last one repeats); default Result(1).
        on_tick: called at every tick with the movements (sets of motor symbols) initiated.

    Nothing may loop without time passing (DESIGN section 3): a tick with more than
    ``MAX_READS_PER_TICK`` primitive or need reads fails the test instead of hanging it.
    """

    MAX_READS_PER_TICK = 10_000

    SPECS: ClassVar[dict[str, PrimitiveSpec]] = {
        "s_amp": PrimitiveSpec("s_amp", "Amplitude", "a level"),
        "s_chg": PrimitiveSpec("s_chg", "Change", "a change"),
        "s_vec": PrimitiveSpec("s_vec", "Vector", "a direction"),
        "s_dir": PrimitiveSpec("s_dir", "Vector", "own heading"),
        "m_a": PrimitiveSpec("m_a", "Result", "move a", motor=True),
        "m_b": PrimitiveSpec("m_b", "Result", "move b", motor=True),
    }

    def __init__(self) -> None:
        self.values: dict[str, Any] = {"s_amp": Amplitude(0.0), "s_chg": Change(0),
                                       "s_vec": Vector(1, 0), "s_dir": Vector(0, 1),
                                       "need": 0.5}
        self.motor_results: dict[str, list[Result]] = {"m_a": [Result(1)], "m_b": [Result(1)]}
        self.last_result = {"m_a": Result(1), "m_b": Result(1)}
        self.initiated: list[str] = []
        self.movements: list[tuple[str, ...]] = []
        self.ticks = 0
        self.reads = 0  # primitive and need reads since the last tick
        self.on_tick: Callable[[ScriptedBody, tuple[str, ...]], None] | None = None
        self.primitives: dict[str, Primitive] = {}
        for s, spec in self.SPECS.items():
            if spec.motor:
                self.primitives[s] = Primitive(spec, (lambda s=s: self._read(self.last_result, s)),
                                               (lambda s=s: self.initiated.append(s)))
            else:
                self.primitives[s] = Primitive(spec, (lambda s=s: self._read(self.values, s)))

    def _read(self, table: dict[str, Any], name: str) -> Any:
        self.reads += 1
        if self.reads > self.MAX_READS_PER_TICK:
            raise AssertionError(f"{self.reads} reads without a tick passing: a loop in zero time")
        return table[name]

    def need(self, name: str) -> float:
        return self._read(self.values, name)

    def tick(self) -> None:
        moved = tuple(self.initiated)
        self.initiated = []
        for s in moved:
            script = self.motor_results[s]
            self.last_result[s] = script.pop(0) if len(script) > 1 else script[0]
        self.reads = 0
        self.movements.append(moved)
        if self.on_tick is not None:
            self.on_tick(self, moved)
        self.ticks += 1


def drive(run, body: ScriptedBody, max_ticks: int = 100) -> tuple[bool | None, int]:
    """Run a step generator against ``body``: (its return value or None if still running, ticks)."""
    ticks = 0
    try:
        while ticks < max_ticks:
            next(run)
            body.tick()
            ticks += 1
    except StopIteration as stop:
        return stop.value, ticks
    return None, ticks


@pytest.fixture
def body() -> ScriptedBody:
    return ScriptedBody()


@pytest.fixture(name="drive")
def drive_fixture():
    return drive


def session_processes(sid: int, zombies: bool = True) -> list[int]:
    """The pids of session ``sid``'s processes (a child started with ``start_new_session``),
    zombies (exited, never waited for) included unless ``zombies`` is False."""
    found = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[3]) == sid and (zombies or fields[0] != "Z"):
            found.append(int(stat.parent.name))
    return found


@pytest.fixture(name="session_processes")
def session_processes_fixture() -> Callable[..., list[int]]:
    return session_processes


@pytest.fixture(scope="session")
def grid_episode():
    """A 2000-tick grid episode with the paper's defaults (seed 0)."""
    from embodied_pet import config, runner

    cfg = config.validate({**config.defaults(), "body": "grid"})
    ep = runner.build(cfg)
    for _ in range(cfg["ticks"]):
        runner.step(ep)
    return ep
