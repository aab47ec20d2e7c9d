"""Finds plug-ins by name: ``module:attr`` (a dotted import path), ``path/to/file.py:attr`` or
``path/to/package:attr`` (a folder with an ``__init__.py``).

A file in a folder with an ``__init__.py`` is loaded as a module of that package, so a plug-in
can be several modules that import each other relatively (``from .settings import ...``).

Step libraries (``--library``) and bodies (``--body``) are both found this way. A plug-in is
loaded once per name and process, so every episode of a sweep runs the very same objects.
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.util
import sys
import traceback
from pathlib import Path
from typing import TypeVar

from embodied_pet.core.steps import Step
from embodied_pet.errors import ConfigError, Interrupted

T = TypeVar("T")

_LOADED: dict[tuple[str, str], object] = {}
_ROOTS: dict[Path, tuple[str, str]] = {}
"""Where each loaded plug-in's own code lies (its file, or its package's folder) -> (what, name),
so an exception can be told to be the plug-in's (:func:`blame`)."""
_OURS = Path(__file__).resolve().parent


def is_file_spec(where: str) -> bool:
    """Whether the module part of a plug-in name is a file path (not a dotted import path)."""
    return where.endswith(".py") or "/" in where or "\\" in where


def split(name: str, default_attr: str) -> tuple[str, str]:
    """(module or file, attribute) of ``name``; the attribute defaults to ``default_attr``."""
    where, _, attr = name.rpartition(":") if ":" in name else (name, ":", default_attr)
    return where, attr or default_attr


def canonical(name: str, default_attr: str) -> str:
    """``name`` as a configuration stores it: a plug-in file's or folder's path made absolute
    (so that a worker, or a later run, in another folder finds it), anything else as it is."""
    if not isinstance(name, str):
        return name
    where, attr = split(name, default_attr)
    if not is_file_spec(where):
        return name
    return f"{Path(where).expanduser().resolve()}:{attr}"


def source(name: str, default_attr: str) -> dict[str, str] | None:
    """The file a loaded plug-in's object comes from and its content's SHA-256 (``path``,
    ``sha256``), to tell later whether it changed; None when there is no such file."""
    where, _ = split(name, default_attr)
    if is_file_spec(where):
        path = Path(where).expanduser().resolve()
        path = path / "__init__.py" if path.is_dir() else path
    else:
        module = sys.modules.get(where)
        found = getattr(module, "__file__", None)
        if found is None:
            return None
        path = Path(found)
    try:
        digest = hashlib.sha256(path.read_bytes()).hexdigest()
    except OSError:
        return None
    return {"path": str(path), "sha256": digest}


def loaded(kind: type[T]) -> list[T]:
    """The plug-ins of type ``kind`` loaded in this process so far."""
    return [v for v in _LOADED.values() if isinstance(v, kind)]


def load(name: str, what: str, kind: type[T], default_attr: str) -> T:
    """The object of type ``kind`` that ``name`` points to.

    Args:
        name: ``module:attr`` or ``path/to/file.py:attr`` (``attr`` defaults to ``default_attr``).
        what: the plug-in's role in messages (``library``, ``body``).
        kind: the type the object must have.

    Raises:
        ConfigError: the module or file cannot be imported, has no such attribute, or the
            attribute is not a ``kind``; the message names ``name`` and what to fix.
    """
    if not isinstance(name, str) or not name.strip():
        raise ConfigError(f"{what} must be 'module:attr' or 'path/to/file.py:attr', got {name!r}")
    cached = _LOADED.get((what, name))
    if cached is not None:
        return cached  # type: ignore[return-value]
    where, attr = split(name, default_attr)
    module = _import(where, name, what)
    found = getattr(module, attr, None)
    label = f"{kind.__module__}.{kind.__qualname__}"
    if found is None:
        named = sorted(k for k, v in vars(module).items() if isinstance(v, kind))
        raise ConfigError(f"{what} {name!r}: {where} has no attribute {attr!r}"
                          + (f"; its {kind.__name__} objects: {named}" if named else
                             f"; it defines no {kind.__name__}"))
    if not isinstance(found, kind):
        raise ConfigError(f"{what} {name!r} is of type {type(found).__name__}, not a "
                          f"{kind.__name__} ({label})")
    _LOADED[(what, name)] = found
    root = _root(where)
    if root is not None and not root.is_relative_to(_OURS):
        _ROOTS[root] = (what, name)
    return found


def _root(where: str) -> Path | None:
    """The file or package folder a plug-in's code is in (the top-level package for a module)."""
    if is_file_spec(where):
        path = Path(where).expanduser().resolve()
        return path if path.is_dir() or not (path.parent / "__init__.py").is_file() \
            else path.parent
    top = sys.modules.get(where.split(".")[0])
    paths = list(getattr(top, "__path__", ()))
    found = paths[0] if paths else getattr(top, "__file__", None)
    return Path(found).resolve() if found else None


def blame(exc: BaseException) -> str | None:
    """One line saying which loaded plug-in's code raised ``exc`` and where, or None when the
    exception did not come from a plug-in's code (a signal never does).

    The line names the plug-in (``library 'my_lib.py:LIBRARY'``), the step whose code ran (the
    innermost :class:`Step` method on the stack), the exception and the plug-in's innermost
    ``file:line``; ``SystemExit`` reads as the ``sys.exit`` call it was.
    """
    if isinstance(exc, Interrupted) or not _ROOTS:
        return None
    frames = list(traceback.walk_tb(exc.__traceback__))
    owner: tuple[str, str] | None = None
    where = ""
    for frame, line in reversed(frames):
        path = Path(frame.f_code.co_filename)
        hit = next((v for root, v in _ROOTS.items()
                    if path == root or path.is_relative_to(root)), None)
        if hit is not None:
            owner, where = hit, f"{path.name}:{line}"
            break
    if owner is None:
        return None
    step = next((f.f_locals["self"].name for f, _ in reversed(frames)
                 if isinstance(f.f_locals.get("self"), Step)), None)
    if isinstance(exc, SystemExit):
        what = f"called sys.exit({exc.code!r})"
    else:
        text = " ".join(str(exc).split())
        what = f"raised {type(exc).__name__}" + (f": {text}" if text else "")
    return (f"{owner[0]} {owner[1]!r}: " + (f"step {step} " if step else "") + f"{what} "
            f"({where})")


def _import(where: str, name: str, what: str) -> object:
    if is_file_spec(where):
        return _import_file(Path(where).expanduser().resolve(), name, what)
    try:
        return importlib.import_module(where)
    except ModuleNotFoundError as exc:
        raise ConfigError(f"{what} {name!r}: no module named {exc.name!r} (give 'module:attr' "
                          "with the module importable, or 'path/to/file.py:attr')") from None
    except Interrupted:
        raise
    except BaseException as exc:  # noqa: BLE001 - a user's plug-in may raise anything
        raise ConfigError(f"{what} {name!r}: importing {where!r} {_failed(exc)}") from None


def _import_file(path: Path, name: str, what: str) -> object:
    """A plug-in's file, or its folder: in a folder with an ``__init__.py`` the file is a module
    of that package (its relative imports work), and the folder itself names the package."""
    if path.is_dir():
        if not (path / "__init__.py").is_file():
            raise ConfigError(f"{what} {name!r}: the folder {str(path)!r} has no __init__.py; "
                              "name a file of it, or make it a package")
        return _exec(path / "__init__.py", _key(what, path), name, what, package=True)
    if not path.is_file():
        raise ConfigError(f"{what} {name!r}: the file {str(path)!r} does not exist")
    if not (path.parent / "__init__.py").is_file():
        return _exec(path, _key(what, path), name, what)
    package = _key(what, path.parent)
    _exec(path.parent / "__init__.py", package, name, what, package=True)
    return _exec(path, f"{package}.{path.stem}", name, what)


def _key(what: str, path: Path) -> str:
    """The module name a plug-in file or folder is loaded under (the same in every process)."""
    return f"embodied_pet_{what}_" + hashlib.sha1(str(path).encode()).hexdigest()[:12]


def _exec(path: Path, key: str, name: str, what: str, package: bool = False) -> object:
    module = sys.modules.get(key)
    if module is not None:
        return module
    spec = importlib.util.spec_from_file_location(
        key, path, submodule_search_locations=[str(path.parent)] if package else None)
    if spec is None or spec.loader is None:
        raise ConfigError(f"{what} {name!r}: {str(path)!r} is not a Python file")
    module = importlib.util.module_from_spec(spec)
    sys.modules[key] = module
    try:
        spec.loader.exec_module(module)
    except Interrupted:
        del sys.modules[key]
        raise
    except BaseException as exc:  # noqa: BLE001 - a user's plug-in may raise anything, even
        del sys.modules[key]      # SystemExit: importing it is then no success either
        raise ConfigError(f"{what} {name!r}: importing {str(path)!r} {_failed(exc)}") from None
    return module


def _failed(exc: BaseException) -> str:
    """How importing a plug-in failed, for its one line (with the plug-in's file:line)."""
    if isinstance(exc, SystemExit):
        text = f"called sys.exit({exc.code!r})"
    else:
        text = f"failed: {type(exc).__name__}: {' '.join(str(exc).split())}"
    tb = [f for f in traceback.extract_tb(exc.__traceback__)  # the plug-in's own lines
          if not f.filename.startswith("<") and not Path(f.filename).is_relative_to(_OURS)]
    return text + (f" ({Path(tb[-1].filename).name}:{tb[-1].lineno})" if tb else "")
