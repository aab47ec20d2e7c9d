"""Configurations from files and mappings: read a JSON file, merge it over the defaults of its
step library and body."""

from __future__ import annotations

import copy
import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from embodied_pet.bodies import registry
from embodied_pet.config.run import TRACE_MODES, defaults
from embodied_pet.errors import ConfigError
from embodied_pet.libraries import DEFAULT_LIBRARY, load_library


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
    except RecursionError:
        raise ConfigError(f"config file {str(p)!r} is nested too deeply to be a configuration "
                          "(see the fields of embodied_pet.config.DEFAULTS)") from None
    if not isinstance(data, dict):
        raise ConfigError(f"config file {str(p)!r} must hold a JSON object, got {type(data).__name__}")
    if isinstance(data.get("config"), dict) and "versions" in data:
        data = data["config"]  # a run's config.json: run it again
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
    if isinstance(config, (str, Path)):
        config = read(config)
    data = dict(config or {})
    name = library_name or data.get("library") or DEFAULT_LIBRARY
    body = registry.canonical(body or data.get("body") or registry.DEFAULT_BODY)
    plugins = tuple(registry.get(b) for b in dict.fromkeys((body, data.get("body")))
                    if isinstance(b, str) and b not in registry.BUILTIN)
    return merge(defaults(load_library(name) if isinstance(name, str) else None, plugins),
                 {**data, "library": name, "body": body})
