"""Finds step libraries by name: ``module:attr`` (a dotted import path) or ``path/to/file.py:attr``.

``attr`` defaults to ``LIBRARY``. A library is loaded once per name and process (see
:mod:`embodied_pet.plugins`), so every episode of a sweep runs the very same step objects.
"""

from __future__ import annotations

from embodied_pet import plugins
from embodied_pet.core.library import StepLibrary

DEFAULT_LIBRARY = "embodied_pet.skills.pet:LIBRARY"
"""The paper's pet, the library every command uses unless told otherwise."""


def canonical(name: str) -> str:
    """``name`` as a configuration stores it (a library file's path made absolute)."""
    return plugins.canonical(name, "LIBRARY")


def source(name: str) -> dict[str, str] | None:
    """The file a loaded library comes from and its SHA-256 (see :func:`plugins.source`)."""
    return plugins.source(name, "LIBRARY")


def load_library(name: str) -> StepLibrary:
    """The :class:`StepLibrary` that ``name`` points to.

    Raises:
        ConfigError: the module or file cannot be imported, has no such attribute, or the
            attribute is not a StepLibrary; the message names ``name`` and what to fix.
    """
    return plugins.load(name, "library", StepLibrary, "LIBRARY")
