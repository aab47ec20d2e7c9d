"""Finds step libraries by name: ``module:attr`` (a dotted import path) or ``path/to/file.py:attr``.

``attr`` defaults to ``LIBRARY``. A library is loaded once per name and process, so every episode of
a sweep runs the very same step objects.
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.util
import sys
from pathlib import Path

from embodied_pet.core.library import StepLibrary
from embodied_pet.errors import ConfigError

DEFAULT_LIBRARY = "embodied_pet.skills.pet:LIBRARY"
"""The paper's pet, the library every command uses unless told otherwise."""

_LOADED: dict[str, StepLibrary] = {}


def load_library(name: str) -> StepLibrary:
    """The :class:`StepLibrary` that ``name`` points to.

    Raises:
        ConfigError: the module or file cannot be imported, has no such attribute, or the
            attribute is not a StepLibrary; the message names ``name`` and what to fix.
    """
    if not isinstance(name, str) or not name.strip():
        raise ConfigError(f"library must be 'module:attr' or 'path/to/file.py:attr', got {name!r}")
    cached = _LOADED.get(name)
    if cached is not None:
        return cached
    where, _, attr = name.rpartition(":") if ":" in name else (name, ":", "LIBRARY")
    attr = attr or "LIBRARY"
    module = _import(where, name)
    library = getattr(module, attr, None)
    if library is None:
        found = sorted(k for k, v in vars(module).items() if isinstance(v, StepLibrary))
        raise ConfigError(f"library {name!r}: {where} has no attribute {attr!r}"
                          + (f"; its step libraries: {found}" if found else
                             "; it defines no StepLibrary"))
    if not isinstance(library, StepLibrary):
        raise ConfigError(f"library {name!r} is a {type(library).__name__}, not a StepLibrary "
                          "(embodied_pet.core.library.StepLibrary)")
    _LOADED[name] = library
    return library


def _import(where: str, name: str) -> object:
    if where.endswith(".py") or "/" in where or "\\" in where:
        path = Path(where).expanduser().resolve()
        if not path.is_file():
            raise ConfigError(f"library {name!r}: the file {str(path)!r} does not exist")
        key = "embodied_pet_library_" + hashlib.sha1(str(path).encode()).hexdigest()[:12]
        module = sys.modules.get(key)
        if module is None:
            spec = importlib.util.spec_from_file_location(key, path)
            if spec is None or spec.loader is None:
                raise ConfigError(f"library {name!r}: {str(path)!r} is not a Python file")
            module = importlib.util.module_from_spec(spec)
            sys.modules[key] = module
            try:
                spec.loader.exec_module(module)
            except Exception as exc:  # noqa: BLE001 - a user's library may raise anything
                del sys.modules[key]
                raise ConfigError(f"library {name!r}: importing {str(path)!r} failed: "
                                  f"{type(exc).__name__}: {exc}") from None
        return module
    try:
        return importlib.import_module(where)
    except ModuleNotFoundError as exc:
        raise ConfigError(f"library {name!r}: no module named {exc.name!r} (give 'module:attr' "
                          "with the module importable, or 'path/to/file.py:attr')") from None
    except Exception as exc:  # noqa: BLE001 - a user's library may raise anything
        raise ConfigError(f"library {name!r}: importing {where!r} failed: "
                          f"{type(exc).__name__}: {exc}") from None
