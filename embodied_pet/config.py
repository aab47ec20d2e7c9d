"""Run configuration: every threshold, rate and option, the paper's values as defaults, validated.

A configuration is plain data (JSON-able): the run's fields, the arbiter's levels (from the step
library's policies), one section per body (its settings type's fields, named by the body) and
the recording's options. :func:`resolve` builds it from the defaults of its library and body and
a config file's fields; :func:`validate` checks every field; a bad value raises
:class:`ConfigError` naming the field and the allowed values.
"""

from __future__ import annotations

import copy
import dataclasses
import json
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from embodied_pet.bodies import contract, registry
from embodied_pet.bodies.kind import BodyKind, Settings
from embodied_pet.core.arbiter import TriggerPolicy
from embodied_pet.core.library import StepLibrary
from embodied_pet.errors import ConfigError, check_one_of
from embodied_pet.gl import BACKENDS
from embodied_pet.libraries import DEFAULT_LIBRARY, load_library

__all__ = [
    "DEFAULTS",
    "DEFAULT_LIBRARY",
    "ConfigError",
    "body_kind",
    "body_settings",
    "defaults",
    "library",
    "load",
    "load_library",
    "merge",
    "policies",
    "read",
    "validate",
]


DEFAULTS: dict[str, Any] = {
    "body": registry.DEFAULT_BODY,
    "ticks": 2000,
    "seed": 0,
    "library": DEFAULT_LIBRARY,
    "arbiter": {},  # the library's policies (the paper's), below
    "heading_tolerance_deg": 30.0,
    "trace": "full",
    # then a section per built-in body: its settings' defaults, below
    "record": {
        "video": True,
        "camera": None,  # the body's first camera (the MuJoCo pet: overview)
        "size": [640, 480],
        "fps": 30,
        "video_every": 1,
        "speed": 10.0,
        "video_ticks": None,
        "quality": "fast",
        "rerun": True,
        "rerun_images": False,
        "gl": None,
    },
}

TRACE_MODES = ("full", "summary", "off")
"""full: every event; summary: without the anticipation and step_entered events; off: none."""

MAX_TICKS = 10_000_000
"""The longest episode (about 58 days of simulated time at 0.5 s a tick)."""
MAX_SEED = 2**32 - 1
MAX_FPS = 240
MIN_FPS = 1
MIN_SPEED, MAX_SPEED = 0.05, 1000.0
"""Playback speeds (simulated seconds per video second) a video may have."""

MIN_SIZE = (320, 240)
MAX_SIZE = (1920, 1080)
QUALITIES = contract.QUALITIES
GL_BACKENDS = BACKENDS


def defaults(lib: StepLibrary | None = None,
             bodies: tuple[BodyKind, ...] = ()) -> dict[str, Any]:
    """A fresh copy of the default configuration; with ``lib``, its policies as the arbiter's;
    with ``bodies`` (plug-ins), their sections too."""
    cfg = copy.deepcopy(DEFAULTS)
    if lib is not None:
        cfg["arbiter"] = arbiter_fields(lib.policies)
    for kind in bodies:
        cfg.setdefault(kind.name, kind.defaults())
    return cfg


def body_kind(cfg: Mapping[str, Any]) -> BodyKind:
    """The kind of body a configuration names (``body``: a registered name or a plug-in)."""
    return registry.get(cfg["body"])


def camera(cfg: Mapping[str, Any]) -> str:
    """The video camera: ``record.camera``, else the body's first (empty: it has none)."""
    kind = body_kind(cfg)
    chosen = cfg["record"]["camera"]
    return chosen if chosen is not None else (kind.cameras[0] if kind.cameras else "")


def body_settings(cfg: Mapping[str, Any]) -> Settings:
    """The validated settings of the configuration's body (its section)."""
    kind = body_kind(cfg)
    return kind.parse(cfg[kind.name])


def library(cfg: dict[str, Any]) -> StepLibrary:
    """The step library a configuration names (``library``: ``module:attr`` or a file path)."""
    return load_library(cfg.get("library", DEFAULT_LIBRARY))


def arbiter_fields(policies: tuple[TriggerPolicy, ...]) -> dict[str, float | None]:
    """The ``arbiter`` config section for ``policies``: ``<process>_on``, ``<process>_off``,
    ``<process>_yields_below`` (where a policy yields) and ``<process>_requires_<need>_below``."""
    out: dict[str, float | None] = {}
    for p in policies:
        out[f"{p.process}_on"] = p.on_above
        out[f"{p.process}_off"] = p.off_at
        if p.yields_below is not None:
            out[f"{p.process}_yields_below"] = p.yields_below
        for need, level in p.requires_below.items():
            out[f"{p.process}_requires_{need}_below"] = level
    return out


def merge(base: dict[str, Any], override: dict[str, Any], where: str = "") -> dict[str, Any]:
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
                          "(see the fields of DEFAULTS in embodied_pet/config.py)") from None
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


def _number(cfg: dict[str, Any], key: str, where: str, lo: float, hi: float,
            allow_none: bool = False) -> None:
    value = cfg[key]
    if value is None and allow_none:
        return
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    if not ok or not lo <= value <= hi:
        extra = " or null" if allow_none else ""
        raise ConfigError(f"{where}{key} must be a number in [{lo}, {hi}]{extra}, got {value!r}")


def _integer(cfg: dict[str, Any], key: str, lo: int, hi: int, where: str = "") -> None:
    value = cfg[key]
    if not isinstance(value, int) or isinstance(value, bool) or not lo <= value <= hi:
        raise ConfigError(f"{where}{key} must be an integer in [{lo}, {hi:,}], got {value!r}")


def validate(cfg: dict[str, Any]) -> dict[str, Any]:
    """Check every field; return ``cfg`` unchanged or raise ConfigError."""
    kind = body_kind(cfg)
    _integer(cfg, "ticks", 1, MAX_TICKS)
    _integer(cfg, "seed", 0, MAX_SEED)
    lib = library(cfg)
    arb = cfg["arbiter"]
    expected = arbiter_fields(lib.policies)
    unknown = sorted(set(arb) - set(expected))
    if unknown:
        raise ConfigError(f"unknown arbiter fields {unknown} for library {lib.name!r}; valid "
                          f"fields: {sorted(expected)}")
    for key, default in expected.items():
        if key not in arb:
            raise ConfigError(f"arbiter.{key} is missing (library {lib.name!r}); the default is "
                              f"{default!r}")
        _number(arb, key, "arbiter.", 0.0, 1.0, allow_none=key.endswith("_off"))
    for p in lib.policies:
        on, off = f"{p.process}_on", f"{p.process}_off"
        if arb[off] is not None and arb[on] < arb[off]:
            raise ConfigError(
                f"arbiter.{on} ({arb[on]}) must not be below arbiter.{off} ({arb[off]}): "
                f"the process would switch off before it switches on"
            )
    _number(cfg, "heading_tolerance_deg", "", 1.0, 89.0)
    check_one_of("trace", cfg["trace"], TRACE_MODES)
    for other in registry.kinds():  # every section a file may set, the run's body's or not
        if other.name != kind.name and other.name in cfg:
            other.parse(cfg[other.name])
    if kind.name not in cfg:
        raise ConfigError(f"the configuration has no {kind.name!r} section for its body "
                          f"{cfg['body']!r}")
    settings = kind.parse(cfg[kind.name])
    if kind.check is not None:
        kind.check(settings, cfg["ticks"])
    _validate_record(cfg["record"], kind)
    stretch, ticks = cfg["record"]["video_ticks"], cfg["ticks"]
    if cfg["record"]["video"] and stretch is not None and stretch[1] > ticks:
        raise ConfigError(f"record.video_ticks {stretch[0]}:{stretch[1]} ends after the run "
                          f"({ticks} ticks, the last is {ticks - 1}): give A < B <= {ticks}, "
                          "or more --ticks")
    return cfg


def _validate_record(rec: dict[str, Any], kind: BodyKind) -> None:
    for key in ("video", "rerun", "rerun_images"):
        if not isinstance(rec[key], bool):
            raise ConfigError(f"record.{key} must be true or false, got {rec[key]!r}")
    if rec["camera"] is not None:
        if not kind.cameras:
            raise ConfigError(f"record.camera: the {kind.name} body has no cameras (it draws "
                              f"itself); got {rec['camera']!r}, give none")
        check_one_of(f"record.camera (a camera of the {kind.name} body)", rec["camera"],
                     kind.cameras)
    check_one_of("record.quality", rec["quality"], QUALITIES)
    check_one_of("record.gl", rec["gl"], (*GL_BACKENDS, None))
    size = rec["size"]
    ok = (isinstance(size, (list, tuple)) and len(size) == 2
          and all(isinstance(v, int) and not isinstance(v, bool) and v > 0 for v in size))
    if not ok or size[0] % 16 or size[1] % 16:
        raise ConfigError(
            f"record.size must be WIDTHxHEIGHT with both multiples of 16 (H.264, yuv420p), "
            f"e.g. 640x480 or 1280x720; got {size!r}")
    if not (MIN_SIZE[0] <= size[0] <= MAX_SIZE[0] and MIN_SIZE[1] <= size[1] <= MAX_SIZE[1]):
        raise ConfigError(
            f"record.size must be between {MIN_SIZE[0]}x{MIN_SIZE[1]} and {MAX_SIZE[0]}x"
            f"{MAX_SIZE[1]} (the scene's off-screen buffer); got {size[0]}x{size[1]}")
    if rec["rerun_images"] and not rec["video"]:
        raise ConfigError("record.rerun_images needs record.video: the images are the video's "
                          "frames (drop --no-video or --rerun-images)")
    _number(rec, "fps", "record.", MIN_FPS, MAX_FPS)
    _integer(rec, "video_every", 1, MAX_TICKS, "record.")
    _number(rec, "speed", "record.", MIN_SPEED, MAX_SPEED, allow_none=True)
    stretch = rec["video_ticks"]
    if stretch is not None:
        ok = (isinstance(stretch, (list, tuple)) and len(stretch) == 2
              and all(isinstance(v, int) and not isinstance(v, bool) for v in stretch)
              and 0 <= stretch[0] < stretch[1] <= MAX_TICKS)
        if not ok:
            raise ConfigError(f"record.video_ticks must be [A, B] with 0 <= A < B (the ticks "
                              f"A <= t < B), e.g. 40:60; got {stretch!r}")


def policies(cfg: dict[str, Any]) -> tuple[TriggerPolicy, ...]:
    """The arbiter's policies (the library's, with the configured levels) by priority."""
    arb = cfg["arbiter"]
    return tuple(
        dataclasses.replace(
            p, on_above=arb[f"{p.process}_on"], off_at=arb[f"{p.process}_off"],
            yields_below=arb.get(f"{p.process}_yields_below"),
            requires_below={n: arb[f"{p.process}_requires_{n}_below"] for n in p.requires_below})
        for p in library(cfg).policies)


def _body_defaults() -> None:
    """Fill DEFAULTS from the one place each default lives (the paper's values): the default
    library's policies and each built-in body's settings."""
    DEFAULTS["arbiter"] = arbiter_fields(load_library(DEFAULT_LIBRARY).policies)
    for kind in registry.kinds():
        DEFAULTS[kind.name] = kind.defaults()


_body_defaults()
