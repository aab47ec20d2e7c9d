"""Needs: signals in [0, 1] whose distance from a reference triggers a process (section II.A)."""

from __future__ import annotations


class Need:
    """A need signal; the body decides how it changes, the need keeps it in [0, 1].

    Args:
        name: the need's name (``hunger``, ``play``).
        value: the initial value.
    """

    __slots__ = ("name", "value")

    def __init__(self, name: str, value: float = 0.0) -> None:
        if not 0.0 <= value <= 1.0:
            raise ValueError(f"need {name}: initial value must be in [0, 1], got {value!r}")
        self.name = name
        self.value = float(value)

    def change(self, delta: float) -> float:
        """Add ``delta``, clip to [0, 1], return the new value."""
        v = self.value + delta
        self.value = 0.0 if v < 0.0 else min(v, 1.0)
        return self.value

    def __repr__(self) -> str:
        return f"Need({self.name}={self.value:.3f})"
