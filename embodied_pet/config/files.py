"""Configurations from files and mappings: read a JSON file, merge it over the defaults of its
step library and body."""

from __future__ import annotations

import copy
import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from embodied_pet import libraries
from embodied_pet.bodies import registry
from embodied_pet.config.run import TRACE_MODES, defaults
from embodied_pet.errors import ConfigError
from embodied_pet.libraries import DEFAULT_LIBRARY

LIBRARY_SOURCE = "_library_source"
"""Where :func:`read` keeps a run's ``library_source`` for :func:`resolve` to check."""


def merge(base: dict[str, Any], override: Mapping[str, Any], where: str = "") -> dict[str, Any]:
    """``base`` updated with ``override``; unknown keys raise ConfigError naming the valid ones."""
    out = copy.deepcopy(base)
    for key, value in override.items():
        name = f"{where}{key}"
        if key not in base:
            raise ConfigError(f"unknown config field {name!r}; valid fields: {sorted(base)}")
        if isinstance(base[key], dict):
            if not isinstance(value, dict):
                raise ConfigError(f"config field {name!r} must be an object, got {value!r}")
            out[key] = merge(base[key], value, f"{name}.")
        else:
            out[key] = value
    return out


def read(path: str | Path) -> dict[str, Any]:
    """The fields a JSON config file sets (a run's ``config.json``: the configuration it ran)."""
    p = Path(path)
    try:
        data = json.loads(p.read_text())
    except FileNotFoundError:
        raise ConfigError(f"config file {str(p)!r} does not exist") from None
    except OSError as exc:
        raise ConfigError(f"config file {str(p)!r} cannot be read: {exc.strerror}") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise ConfigError(f"config file {str(p)!r} is not valid JSON: {exc}") from None
    except ValueError as exc:  # an integer of more digits than Python converts
        raise ConfigError(f"config file {str(p)!r} holds a number no field can take "
                          f"({str(exc).split(':')[0]})") from None
    except RecursionError:
        raise ConfigError(f"config file {str(p)!r} is nested too deeply to be a configuration "
                          "(see the fields of embodied_pet.config.DEFAULTS)") from None
    if not isinstance(data, dict):
        raise ConfigError(f"config file {str(p)!r} must hold a JSON object, got {type(data).__name__}")
    if isinstance(data.get("config"), dict) and "versions" in data:
        source = data.get("library_source")  # the library file the run ran
        data = dict(data["config"])  # a run's config.json: run it again
        if isinstance(source, dict):
            data[LIBRARY_SOURCE] = source
    if "trace_detail" in data:  # the field's old name (true: full, false: summary)
        detail = data.pop("trace_detail")
        if not isinstance(detail, bool):
            raise ConfigError(f"trace_detail must be true or false, got {detail!r} (or use "
                              f"trace: one of {list(TRACE_MODES)})")
        data.setdefault("trace", "full" if detail else "summary")
    return data


def load(path: str | Path, library_name: str | None = None) -> dict[str, Any]:
    """A config file (fields as in :data:`DEFAULTS`, all optional) over the defaults of its
    library (``library_name`` when given, else the file's ``library``, else the default)."""
    return resolve(read(path), library_name)


def refuse_empty(flag: str, given: object) -> None:
    """A plug-in name that is given must name something: ``--library ''`` is no default."""
    if given is not None and not str(given).strip():
        raise ConfigError(f"{flag} {given!r} names nothing; give 'module:attr' or "
                          f"'path/to/file.py:attr', or leave {flag} out for the default")


def resolve(config: Mapping[str, Any] | str | Path | None = None,
            library_name: str | None = None, body: str | None = None) -> dict[str, Any]:
    """A configuration (not yet validated): the defaults of its step library and body, then
    ``config`` (a config file's path, or its fields as a mapping), with ``library`` and
    ``body`` set.

    The library is ``library_name`` when given, else the one ``config`` names, else the
    default; its policies give the ``arbiter`` section's fields. The body likewise; a body
    from outside the registry adds its section.

    Raises:
        ConfigError: an unknown library, body or field.
    """
    refuse_empty("--library", library_name)
    refuse_empty("--body", body)
    if isinstance(config, (str, Path)):
        config = read(config)
    data = dict(config or {})
    ran = data.pop(LIBRARY_SOURCE, None)
    name = libraries.canonical(library_name or data.get("library") or DEFAULT_LIBRARY)
    if ran is not None and library_name is None:
        _check_unchanged(name, ran)
    body = registry.canonical(body or data.get("body") or registry.DEFAULT_BODY)
    plugins = tuple(registry.get(b) for b in dict.fromkeys((body, data.get("body")))
                    if isinstance(b, str) and b not in registry.BUILTIN)
    return merge(defaults(libraries.load_library(name) if isinstance(name, str) else None,
                          plugins),
                 {**data, "library": name, "body": body})


def _check_unchanged(name: str, ran: dict[str, str]) -> None:
    """A run's library file must be the one it ran, or the run is not the same run.

    Raises:
        ConfigError: the file changed (or is gone), naming it and the way out.
    """
    if not (isinstance(ran.get("path"), str) and isinstance(ran.get("sha256"), str)):
        raise ConfigError(f"the run's library_source {ran!r} is not a path and a sha256; fix "
                          "config.json or give --library")
    libraries.load_library(name)
    now = libraries.source(name)
    if now is None or now.get("sha256") != ran.get("sha256"):
        raise ConfigError(
            f"the step library {name!r} is not the file the run ran: {ran.get('path')!r} "
            + ("is gone" if now is None else f"has changed (sha256 {ran.get('sha256', '?')[:12]} "
                                             f"then, {now['sha256'][:12]} now)")
            + "; give --library to run it as it is now")
