"""Checks of single configuration values; each failure is a ConfigError naming the field."""

from __future__ import annotations

import math

from embodied_pet.errors import ConfigError


def show(value: object) -> str:
    """``repr(value)``, short: an integer of hundreds of digits is named by its size."""
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 200:
        return f"an integer of about {int(value.bit_length() * 0.30103)} digits"
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def number(value: object, name: str, lo: float, hi: float, allow_none: bool = False) -> None:
    """``value`` is a finite number in [lo, hi] (or None where ``allow_none``)."""
    if value is None and allow_none:
        return
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    if not ok or not lo <= value <= hi:  # type: ignore[operator]
        extra = " or null" if allow_none else ""
        raise ConfigError(f"{name} must be a number in [{lo}, {hi}]{extra}, got {show(value)}")


def integer(value: object, name: str, lo: int, hi: int) -> None:
    """``value`` is an integer in [lo, hi]."""
    if not isinstance(value, int) or isinstance(value, bool) or not lo <= value <= hi:
        raise ConfigError(f"{name} must be an integer in [{lo}, {hi:,}], got {show(value)}")


def flag(value: object, name: str) -> None:
    """``value`` is true or false."""
    if not isinstance(value, bool):
        raise ConfigError(f"{name} must be true or false, got {show(value)}")
