"""Errors the command line reports as one line with exit code 2."""

from collections.abc import Iterable


class ConfigError(ValueError):
    """A configuration value is invalid; the message names the field and the allowed values."""


def check_one_of(field: str, value: object, allowed: Iterable[object]) -> None:
    """Raise ConfigError naming ``field``, the bad ``value`` and the ``allowed`` values."""
    options = list(allowed)
    if value not in options:
        raise ConfigError(f"{field} must be one of {options}, got {value!r}")
