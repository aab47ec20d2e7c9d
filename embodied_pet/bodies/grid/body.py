"""The grid pet: Table I's primitives, the paper's need rates and the sensory memory on a GridWorld.

Movement: the motor primitives initiate axis components; at the tick the agent moves one cell in
the composed direction (8 directions). A diagonal move needs both side cells free (a body cannot
cut a corner: ``GridWorld.can_step``); otherwise it slides along a free axis. Playing is the
paper's: the agent on the toy's cell; the toy then hops to a random cell it can step to. Each axis primitive's Result is 1 when the
agent moved along its axis, 0 when that axis was blocked.
"""

from __future__ import annotations

import random
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from typing import Any

from embodied_pet.bodies.contract import FigureGeometry, Folder, Reporter, Violation
from embodied_pet.bodies.grid.world import Cell, GridLayout, GridWorld
from embodied_pet.bodies.movement import Movement
from embodied_pet.core.needs import Need
from embodied_pet.core.outcomes import Amplitude, Result, Vector, change_of
from embodied_pet.core.primitives import Primitive, bind
from embodied_pet.skills.movement import PRIMITIVE_AXES as _AXIS
from embodied_pet.skills.pet import PRIMITIVES

_RESULTS = (Result(0), Result(1))
_VECTORS = {(dx, dy): Vector(dx, dy) for dx in (-1, 0, 1) for dy in (-1, 0, 1)}


@dataclass(frozen=True)
class GridRates:
    """Need rates; the defaults are the paper's (section III)."""

    hunger_per_move: float = 0.01
    hunger_per_eating_tick: float = -0.1
    play_per_idle_tick: float = 0.05
    play_per_playing_tick: float = -0.1
    initial_hunger: float = 0.0
    initial_play: float = 0.0

    def __post_init__(self) -> None:
        for name in ("initial_hunger", "initial_play"):
            v = getattr(self, name)
            if not 0.0 <= v <= 1.0:
                raise ValueError(f"rates.{name} must be in [0, 1], got {v!r}")


class GridBody:
    """The paper's pet on the grid.

    Args:
        layout: the room.
        rates: need rates.
        seed: seeds the toy's hops.
    """

    time_step = 1.0
    need_names = ("hunger", "play")
    extra_columns: tuple[str, ...] = ()
    report: Reporter | None = None  # the grid has no events of its own
    physics = None  # no engine
    violations: tuple[Violation, ...] = ()  # nothing can go wrong in a grid

    def __init__(self, layout: GridLayout | None = None, rates: GridRates | None = None,
                 seed: int = 0) -> None:
        self.layout = layout or GridLayout()
        self.world = GridWorld(self.layout)
        self.rates = rates or GridRates()
        self.rng = random.Random(seed)
        self.cell: Cell = tuple(self.layout.agent_start)  # type: ignore[assignment]
        self.toy: Cell = tuple(self.layout.toy_start)  # type: ignore[assignment]
        self.needs = {"hunger": Need("hunger", self.rates.initial_hunger),
                      "play": Need("play", self.rates.initial_play)}
        self.tick_count = 0
        self.heading: Cell = (1, 0)
        self.activity = "idle"
        self._movement = Movement()
        self._results = {s: _RESULTS[1] for s in _AXIS}
        self._p1 = Amplitude(self._food_smell())
        self._p2 = change_of(0.0)
        self._cache: dict[str, Any] = {}
        functions: dict[str, Callable[[], Any]] = {
            "p1": lambda: self._p1, "p2": lambda: self._p2,
            "p7": self._food_direction, "p8": lambda: _VECTORS[self.heading],
            "p9": self._toy_direction,
            **{s: partial(self._results.__getitem__, s) for s in _AXIS},  # updated in place
        }
        initiators = self._movement.initiators(_AXIS)
        self.primitives: dict[str, Primitive] = bind(PRIMITIVES, functions, initiators)

    # -- the Body protocol ------------------------------------------------------------------
    def need(self, name: str) -> float:
        return self.needs[name].value

    @property
    def time(self) -> float:
        return self.tick_count * self.time_step

    @property
    def tick_seconds(self) -> float:
        """Time per tick (the grid's unit: one tick is one time step)."""
        return self.time_step

    def tick(self) -> None:
        """Execute the initiated movement, then eat, play, update needs and the sensory memory."""
        moved = self._move()
        eating = self.next_to_food()
        playing = self.cell == self.toy
        rates = self.rates
        hunger = self.needs["hunger"]
        if moved:
            hunger.change(rates.hunger_per_move)
        if eating:
            hunger.change(rates.hunger_per_eating_tick)
        self.needs["play"].change(rates.play_per_playing_tick if playing
                                  else rates.play_per_idle_tick)
        if playing:
            self._hop_toy()
        self.activity = ("playing" if playing else "eating" if eating
                         else "moving" if moved else "idle")
        p1 = self._food_smell()
        self._p2 = change_of(p1 - self._p1.value)
        self._p1 = Amplitude(p1)
        self._cache.clear()
        self.tick_count += 1

    # -- state ------------------------------------------------------------------------------
    def next_to_food(self) -> bool:
        """Whether a food cell is among the agent's 8 neighbours."""
        return self.cell in self.world.food_adjacent

    def extras(self) -> tuple[()]:
        """Body-specific episode columns (none on the grid)."""
        return ()

    def describe(self) -> dict[str, Any]:
        """The room, for config.json."""
        lay = self.layout
        return {"width": lay.width, "height": lay.height, "food": [list(c) for c in lay.food],
                "walls": [list(c) for c in lay.walls], "toy_start": list(lay.toy_start),
                "agent_start": list(lay.agent_start), "smell_decay": lay.smell_decay}

    def figure_geometry(self) -> FigureGeometry:
        """Food positions, room extent, cell size and wall rectangles for the figures."""
        lay = self.layout
        return {"food": [(float(c[0]), float(c[1])) for c in lay.food],
                "extent": (-0.5, lay.width - 0.5, -0.5, lay.height - 0.5), "cell": 1.0,
                "walls": [(x - 0.5, y - 0.5, 1.0, 1.0) for x, y in lay.walls]}

    def pose(self) -> tuple[float, float, float, float]:
        """(x, y, heading_x, heading_y) of the agent."""
        return float(self.cell[0]), float(self.cell[1]), float(self.heading[0]), float(self.heading[1])

    def watch_periods(self, watcher: Callable[[], None] | None) -> bool:
        """A grid tick is one move, with no periods inside it."""
        return False

    def write_artifacts(self, folder: Folder) -> None:
        """Nothing of its own: the room is in config.json."""

    def close(self) -> None:
        """Nothing to free."""

    # -- internals --------------------------------------------------------------------------

    def _move(self) -> bool:
        dx, dy = self._movement.take()
        if dx == 0 and dy == 0:
            return False
        x, y = self.cell
        free = self.world.passable
        step = (0, 0)
        if self.world.can_step(self.cell, (dx, dy)):
            step = (dx, dy)
        elif dx and dy:
            step = (dx, 0) if free((x + dx, y)) else (0, dy) if free((x, y + dy)) else (0, 0)
        results = self._results
        if dx:
            results["p3" if dx > 0 else "p4"] = _RESULTS[step[0] != 0]
        if dy:
            results["p5" if dy > 0 else "p6"] = _RESULTS[step[1] != 0]
        if step == (0, 0):
            return False
        self.cell = (x + step[0], y + step[1])
        self.heading = step
        return True

    def _hop_toy(self) -> None:
        options = self.world.steps_from[self.toy]
        if options:
            self.toy = options[self.rng.randrange(len(options))]

    def _food_smell(self) -> float:
        return self.world.smell(self.world.food_distance, self.cell)

    def _food_direction(self) -> Vector:
        v = self._cache.get("p7")
        if v is None:
            v = self._cache["p7"] = _VECTORS[self.world.strongest_neighbour(
                self.world.food_distance, self.cell)]
        return v

    def _toy_direction(self) -> Vector:
        v = self._cache.get("p9")
        if v is None:
            if self.cell == self.toy:
                v = _VECTORS[self.heading]
            else:
                v = _VECTORS[self.world.strongest_neighbour(
                    self.world.toy_distance(self.toy), self.cell)]
            self._cache["p9"] = v
        return v
