"""Errors the command line reports as one line with exit code 2."""


class ConfigError(ValueError):
    """A configuration value is invalid; the message names the field and the allowed values."""
