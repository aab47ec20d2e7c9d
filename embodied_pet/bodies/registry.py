"""The one registry of bodies: the built-in ones by name, any other as a plug-in.

Each built-in body registers here with one line (its name and where its :class:`BodyKind`
lives); everything that names a body (``--body``, ``--room``, ``validate --bodies/--rooms``,
``compare``, the envs' ``body=``) asks this module. A body from outside the package is found
like a step library: ``module:attr`` or ``path/to/file.py:attr`` (``attr`` defaults to ``BODY``).
"""

from __future__ import annotations

import importlib
from collections.abc import Sequence

from embodied_pet import plugins
from embodied_pet.bodies.kind import DEFAULT_ROOM, BodyKind
from embodied_pet.errors import ConfigError

__all__ = ["BUILTIN", "DEFAULT_BODIES", "DEFAULT_BODY", "DEFAULT_ROOM", "LAYOUT_BODY",
           "BodyKind", "builtin", "get", "kinds", "names"]

BUILTIN: dict[str, str] = {
    "mujoco": "embodied_pet.bodies.mujoco.kind:KIND",
    "grid": "embodied_pet.bodies.grid.kind:KIND",
    "dog": "embodied_pet.bodies.dog.kind:KIND",
}
"""The built-in bodies: name -> ``module:attr`` of its BodyKind (imported when first asked)."""

DEFAULT_BODY = "mujoco"
"""The body ``run`` and the envs use unless told otherwise."""
DEFAULT_BODIES = ("grid", "mujoco")
"""The bodies ``validate`` sweeps and ``compare`` puts side by side (left to right)."""
LAYOUT_BODY = "grid"
"""The body whose room ``--layout`` names (the grid's rooms were first called layouts)."""

PLUGIN_ATTR = "BODY"


def names() -> tuple[str, ...]:
    """The built-in bodies' names."""
    return tuple(BUILTIN)


def builtin(name: str) -> BodyKind:
    """A built-in body by name (KeyError for another)."""
    module, attr = BUILTIN[name].split(":")
    found: BodyKind = getattr(importlib.import_module(module), attr)
    return found


def kinds() -> list[BodyKind]:
    """Every built-in body."""
    return [builtin(n) for n in BUILTIN]


def is_plugin(name: str) -> bool:
    """Whether ``name`` points to a body outside the registry (``module:attr`` or a file)."""
    return ":" in name or "." in name or plugins.is_file_spec(name)


def canonical(name: str) -> str:
    """``name`` as a configuration stores it: a plug-in file's or folder's path made absolute
    (so that a worker in another folder finds it), anything else as it is."""
    if isinstance(name, str) and name in BUILTIN:
        return name
    return plugins.canonical(name, PLUGIN_ATTR)


def get(name: str) -> BodyKind:
    """The body ``name`` names: a built-in name, ``module:attr`` or ``path/to/file.py:attr``.

    Raises:
        ConfigError: an unknown name (the message lists the built-in bodies), or a plug-in
            that cannot be loaded, naming what to fix.
    """
    if not isinstance(name, str):
        raise ConfigError(f"body must be one of {list(BUILTIN)} or 'module:attr' / "
                          f"'path/to/file.py:attr' of a BodyKind, got {name!r}")
    if name in BUILTIN:
        return builtin(name)
    if not is_plugin(name):
        raise ConfigError(f"body must be one of {list(BUILTIN)} or 'module:attr' / "
                          f"'path/to/file.py:attr' of a BodyKind, got {name!r}")
    kind = plugins.load(name, "body", BodyKind, PLUGIN_ATTR)
    if kind.name in BUILTIN:
        raise ConfigError(f"body {name!r} is named {kind.name!r}, the name of a built-in body; "
                          f"give it a name of its own (not one of {list(BUILTIN)})")
    return kind


def get_all(specs: Sequence[str]) -> list[tuple[str, BodyKind]]:
    """Each body ``specs`` name, once, with the first name given for it: (name, kind) pairs.

    Raises:
        ConfigError: a body that cannot be found, or two different bodies of one name.
    """
    out: dict[str, tuple[str, BodyKind]] = {}
    for spec in specs:
        kind = get(spec)
        if kind.name in out and out[kind.name][1] is not kind:
            raise ConfigError(f"two bodies are named {kind.name!r}; give each its own name")
        out.setdefault(kind.name, (spec, kind))
    return list(out.values())


def loaded() -> list[BodyKind]:
    """The built-in bodies and every plug-in body this process has loaded."""
    plugs = [k for k in plugins.loaded(BodyKind) if k.name not in BUILTIN]
    return [*kinds(), *dict.fromkeys(plugs)]
