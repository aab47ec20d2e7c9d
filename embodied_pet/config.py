"""Run configuration: every threshold, rate and option, the paper's values as defaults, validated.

A configuration is plain data (JSON-able). :func:`load` merges a JSON file over the defaults and
:func:`validate` checks every field; a bad value raises :class:`ConfigError` naming the field and
the allowed values.
"""

from __future__ import annotations

import copy
import json
import math
from pathlib import Path
from typing import Any

from embodied_pet.core.arbiter import TriggerPolicy
from embodied_pet.errors import ConfigError, check_one_of
from embodied_pet.gl import BACKENDS

__all__ = ["DEFAULTS", "ConfigError", "defaults", "load", "merge", "policies", "validate"]


BODIES = ("mujoco", "grid")

DEFAULTS: dict[str, Any] = {
    "body": "mujoco",
    "ticks": 2000,
    "seed": 0,
    "arbiter": {},  # the paper's policies, below
    "heading_tolerance_deg": 30.0,
    "trace_detail": True,
    "grid": {},  # the layout and GridRates' defaults (the paper's rates), below
    "mujoco": {},  # MujocoSettings' defaults, below
    "record": {
        "video": True,
        "camera": "overview",
        "size": [640, 480],
        "fps": 30,
        "video_every": 1,
        "quality": "fast",
        "rerun": True,
        "rerun_images": False,
        "gl": None,
    },
}

CAMERAS = ("overview", "chase", "follow")
"""The pet scene's cameras (models/scene.xml, pet.xml)."""
MIN_SIZE = (320, 240)
MAX_SIZE = (1920, 1080)
QUALITIES = ("fast", "balanced", "high")
GL_BACKENDS = BACKENDS


def defaults() -> dict[str, Any]:
    """A fresh copy of the default configuration."""
    return copy.deepcopy(DEFAULTS)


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


def load(path: str | Path) -> dict[str, Any]:
    """Read a JSON config file (fields as in :data:`DEFAULTS`, all optional) over the defaults."""
    p = Path(path)
    try:
        data = json.loads(p.read_text())
    except FileNotFoundError:
        raise ConfigError(f"config file {str(p)!r} does not exist") from None
    except OSError as exc:
        raise ConfigError(f"config file {str(p)!r} cannot be read: {exc.strerror}") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise ConfigError(f"config file {str(p)!r} is not valid JSON: {exc}") from None
    if not isinstance(data, dict):
        raise ConfigError(f"config file {str(p)!r} must hold a JSON object, got {type(data).__name__}")
    if isinstance(data.get("config"), dict) and "versions" in data:
        data = data["config"]  # a run's config.json: run it again
    return merge(DEFAULTS, data)


def _number(cfg: dict[str, Any], key: str, where: str, lo: float, hi: float,
            allow_none: bool = False) -> None:
    value = cfg[key]
    if value is None and allow_none:
        return
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    if not ok or not lo <= value <= hi:
        extra = " or null" if allow_none else ""
        raise ConfigError(f"{where}{key} must be a number in [{lo}, {hi}]{extra}, got {value!r}")


def _integer(cfg: dict[str, Any], key: str, lo: int) -> None:
    value = cfg[key]
    if not isinstance(value, int) or isinstance(value, bool) or value < lo:
        raise ConfigError(f"{key} must be an integer >= {lo}, got {value!r}")


def validate(cfg: dict[str, Any]) -> dict[str, Any]:
    """Check every field; return ``cfg`` unchanged or raise ConfigError."""
    check_one_of("body", cfg["body"], BODIES)
    _integer(cfg, "ticks", 1)
    _integer(cfg, "seed", 0)
    arb = cfg["arbiter"]
    for key in ("hunger_on", "hunger_off", "hunger_yields_below", "play_on",
                "play_requires_hunger_below"):
        _number(arb, key, "arbiter.", 0.0, 1.0)
    _number(arb, "play_off", "arbiter.", 0.0, 1.0, allow_none=True)
    for on, off in (("hunger_on", "hunger_off"), ("play_on", "play_off")):
        if arb[off] is not None and arb[on] < arb[off]:
            raise ConfigError(
                f"arbiter.{on} ({arb[on]}) must not be below arbiter.{off} ({arb[off]}): "
                f"the process would switch off before it switches on"
            )
    _number(cfg, "heading_tolerance_deg", "", 1.0, 89.0)
    if not isinstance(cfg["trace_detail"], bool):
        raise ConfigError(f"trace_detail must be true or false, got {cfg['trace_detail']!r}")
    grid = cfg["grid"]
    from embodied_pet.bodies.grid.world import LAYOUTS

    check_one_of("grid.layout", grid["layout"], sorted(LAYOUTS))
    for key in ("hunger_per_move", "hunger_per_eating_tick", "play_per_idle_tick",
                "play_per_playing_tick"):
        _number(grid, key, "grid.", -1.0, 1.0)
    for key in ("initial_hunger", "initial_play"):
        _number(grid, key, "grid.", 0.0, 1.0)
    from embodied_pet.bodies.mujoco.settings import MujocoSettings

    MujocoSettings.from_dict(cfg["mujoco"])
    _validate_record(cfg["record"])
    return cfg


def _validate_record(rec: dict[str, Any]) -> None:
    for key in ("video", "rerun", "rerun_images"):
        if not isinstance(rec[key], bool):
            raise ConfigError(f"record.{key} must be true or false, got {rec[key]!r}")
    check_one_of("record.camera", rec["camera"], CAMERAS)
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
    fps = rec["fps"]
    if not isinstance(fps, (int, float)) or isinstance(fps, bool) or not 0 < fps <= 240:
        raise ConfigError(f"record.fps must be a number in (0, 240], got {fps!r}")
    every = rec["video_every"]
    if not isinstance(every, int) or isinstance(every, bool) or every < 1:
        raise ConfigError(f"record.video_every must be an integer >= 1, got {every!r}")


def policies(cfg: dict[str, Any]) -> tuple[TriggerPolicy, TriggerPolicy]:
    """The arbiter's policies from a validated configuration."""
    arb = cfg["arbiter"]
    hunger = TriggerPolicy("hunger", "hunger", on_above=arb["hunger_on"],
                           off_at=arb["hunger_off"], yields_below=arb["hunger_yields_below"])
    play = TriggerPolicy("play", "play", on_above=arb["play_on"], off_at=arb["play_off"],
                         requires_below={"hunger": arb["play_requires_hunger_below"]})
    return hunger, play


def _body_defaults() -> None:
    """Fill DEFAULTS from the one place each default lives (the paper's values)."""
    import dataclasses

    from embodied_pet.bodies.grid.body import GridRates
    from embodied_pet.bodies.mujoco.settings import MujocoSettings
    from embodied_pet.core.arbiter import paper_policies

    hunger, play = paper_policies()
    DEFAULTS["arbiter"] = {
        "hunger_on": hunger.on_above, "hunger_off": hunger.off_at,
        "hunger_yields_below": hunger.yields_below, "play_on": play.on_above,
        "play_requires_hunger_below": play.requires_below["hunger"], "play_off": play.off_at,
    }
    DEFAULTS["grid"] = {"layout": "open", **dataclasses.asdict(GridRates())}
    DEFAULTS["mujoco"] = MujocoSettings().to_dict()


_body_defaults()
