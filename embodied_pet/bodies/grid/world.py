"""The paper's 2D world: a walled room of cells, food cells, a toy that hops, and smell fields.

Coordinates are cells ``(x, y)``, x to the right and y up; the outer wall surrounds
``[0, width) x [0, height)``. Smell follows the path distance around walls (8-connected: air
passes a corner between two walls, which a body cannot do), 0.5 next to a source and falling by
``smell_decay`` per cell, always in [0, 0.5].

Bodies (the pet and the toy) move by one rule, :meth:`GridWorld.can_step`: to a free
8-neighbour, a diagonal only when both side cells are free (a body cannot cut a corner).
The toy hops only to cells it can step to, so the pet, standing where the toy was, can always
follow it in one move. A toy that hopped diagonally past a food bowl's corner (where smell
passes but a body cannot) used to send the pet into a blocked diagonal and a detour that never
ended (grid seed 4 played 0.14 of its play-active ticks, with one 1400-tick stretch of none).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np

Cell = tuple[int, int]
NEIGHBOURS: tuple[Cell, ...] = ((1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (-1, 1), (1, -1), (-1, -1))
UNREACHABLE = np.iinfo(np.int32).max


@dataclass(frozen=True)
class GridLayout:
    """A room: its size, interior walls, food cells and the start cells of the toy and the agent."""

    width: int = 20
    height: int = 15
    food: tuple[Cell, ...] = ((3, 1), (10, 1), (16, 2))
    walls: tuple[Cell, ...] = ()
    toy_start: Cell = (10, 11)
    agent_start: Cell = (10, 7)
    smell_decay: float = 0.9

    def __post_init__(self) -> None:
        if self.width < 3 or self.height < 3:
            raise ValueError(f"grid size must be at least 3x3, got {self.width}x{self.height}")
        if not 0.0 < self.smell_decay < 1.0:
            raise ValueError(f"smell_decay must be in (0, 1), got {self.smell_decay!r}")
        if not self.food:
            raise ValueError("grid layout needs at least one food cell")
        inside = self.inside
        for name, cells in (("food", self.food), ("walls", self.walls),
                            ("toy_start", (self.toy_start,)),
                            ("agent_start", (self.agent_start,))):
            for cell in cells:
                if not inside(cell):
                    raise ValueError(
                        f"{name} cell {tuple(cell)} is outside the room: x must be in "
                        f"[0, {self.width - 1}] and y in [0, {self.height - 1}]"
                    )
        blocked = set(self.walls) | set(self.food)
        for name, cell in (("toy_start", self.toy_start), ("agent_start", self.agent_start)):
            if tuple(cell) in blocked:
                raise ValueError(f"{name} {tuple(cell)} is on a wall or food cell; pick a free cell")

    def inside(self, cell: Iterable[int]) -> bool:
        x, y = cell
        return 0 <= x < self.width and 0 <= y < self.height


def wall_layout() -> GridLayout:
    """The shipped layout with a wall between the play area (top) and the food (bottom).

    The wall runs along y = 6 from the left edge to x = 14, leaving a gap on the right.
    """
    return GridLayout(walls=tuple((x, 6) for x in range(15)), agent_start=(10, 9))


LAYOUTS = {"open": GridLayout, "wall": wall_layout}


@dataclass
class GridWorld:
    """Static geometry and precomputed path distances of one layout."""

    layout: GridLayout
    free: np.ndarray = field(init=False)
    food_distance: np.ndarray = field(init=False)
    smell_table: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        lay = self.layout
        self.free = np.ones((lay.width, lay.height), dtype=bool)
        for cell in (*lay.walls, *lay.food):
            self.free[cell] = False
        self.food_set = frozenset(lay.food)
        self.wall_set = frozenset(lay.walls)
        self.food_distance = self.distances(lay.food)
        longest = lay.width * lay.height + 2
        d = np.arange(longest, dtype=float)
        self.smell_table = np.where(d <= 1, 0.5, 0.5 * lay.smell_decay ** np.maximum(d - 1, 0))
        self._toy_cache: dict[Cell, np.ndarray] = {}
        self._direction_cache: dict[tuple[int, Cell], Cell] = {}
        # the cells a body can step to from each cell (where the toy can hop)
        self.steps_from: dict[Cell, tuple[Cell, ...]] = {
            (x, y): tuple((x + dx, y + dy) for dx, dy in NEIGHBOURS
                          if self.can_step((x, y), (dx, dy)))
            for x in range(lay.width) for y in range(lay.height)
        }
        self.food_adjacent = frozenset(
            (fx + dx, fy + dy) for fx, fy in lay.food for dx, dy in NEIGHBOURS)

    def passable(self, cell: Cell) -> bool:
        """Whether the agent may stand on ``cell``."""
        x, y = cell
        return 0 <= x < self.layout.width and 0 <= y < self.layout.height and bool(self.free[x, y])

    def can_step(self, cell: Cell, offset: Cell) -> bool:
        """Whether a body on ``cell`` can move by ``offset`` (one of NEIGHBOURS) in one step.

        The target must be free; a diagonal also needs both side cells free (no corner cutting).
        """
        (x, y), (dx, dy) = cell, offset
        free = self.passable
        if not free((x + dx, y + dy)):
            return False
        return dx == 0 or dy == 0 or (free((x + dx, y)) and free((x, y + dy)))

    def distances(self, sources: Iterable[Cell]) -> np.ndarray:
        """Path distance (in cells, 8-connected around walls) from the nearest source to each cell."""
        lay = self.layout
        dist = np.full((lay.width, lay.height), UNREACHABLE, dtype=np.int32)
        queue: deque[Cell] = deque()
        for s in sources:
            dist[s] = 0
            queue.append(s)
        walls = self.wall_set
        while queue:
            x, y = queue.popleft()
            nd = dist[x, y] + 1
            for dx, dy in NEIGHBOURS:
                nx, ny = x + dx, y + dy
                if 0 <= nx < lay.width and 0 <= ny < lay.height and (nx, ny) not in walls \
                        and dist[nx, ny] > nd:
                    dist[nx, ny] = nd
                    if (nx, ny) not in self.food_set:
                        queue.append((nx, ny))
        return dist

    def toy_distance(self, toy: Cell) -> np.ndarray:
        """Path distances from the toy's cell (cached per cell: the toy revisits cells)."""
        cached = self._toy_cache.get(toy)
        if cached is None:
            cached = self._toy_cache[toy] = self.distances((toy,))
        return cached

    def smell(self, distance: np.ndarray, cell: Cell) -> float:
        """Smell in [0, 0.5] at ``cell`` for a path-distance field."""
        d = int(distance[cell])
        return 0.0 if d == UNREACHABLE else float(self.smell_table[d])

    def strongest_neighbour(self, distance: np.ndarray, cell: Cell) -> Cell:
        """Offset to the neighbour with the strongest smell (the first of NEIGHBOURS on ties)."""
        key = (id(distance), cell)  # fields live as long as the world (food, cached toy cells)
        found = self._direction_cache.get(key)
        if found is None:
            found = self._direction_cache[key] = self._strongest(distance, cell)
        return found

    def _strongest(self, distance: np.ndarray, cell: Cell) -> Cell:
        x, y = cell
        best, best_d = (0, 0), UNREACHABLE
        lay = self.layout
        for dx, dy in NEIGHBOURS:
            nx, ny = x + dx, y + dy
            if 0 <= nx < lay.width and 0 <= ny < lay.height:
                d = distance[nx, ny]
                if d < best_d:
                    best, best_d = (dx, dy), d
        return best
