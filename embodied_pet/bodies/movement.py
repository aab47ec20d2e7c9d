"""The movement a body's motor primitives initiate for its next tick, shared by every body that
moves along the world's axes (the grid pet, the MuJoCo pet, a plug-in such as the disc)."""

from __future__ import annotations

import functools
from collections.abc import Callable, Mapping

Axis = tuple[int, int]


class Movement:
    """One world-axis component per axis, as the motor primitives initiate them (p3: +x, ...):
    two axes make a diagonal, the same axis twice one move. The tick takes it (and clears it)."""

    __slots__ = ("x", "y")

    def __init__(self) -> None:
        self.x = self.y = 0

    def initiate(self, axis: Axis) -> None:
        """Add an axis's component to the next tick's movement."""
        if axis[0]:
            self.x = axis[0]
        if axis[1]:
            self.y = axis[1]

    def take(self) -> Axis:
        """The movement initiated since the last tick, cleared for the next."""
        out = (self.x, self.y)
        self.x = self.y = 0
        return out

    def initiators(self, axes: Mapping[str, Axis]) -> dict[str, Callable[[], None]]:
        """Each motor primitive's ``initiate`` (``axes``: symbol -> its axis)."""
        return {symbol: functools.partial(self.initiate, axis) for symbol, axis in axes.items()}
