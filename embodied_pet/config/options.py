"""A run configuration from command-line options: the defaults, then ``--config``, then the
options, in one place (the CLI only collects them into :class:`Options`)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from embodied_pet.bodies import registry
from embodied_pet.bodies.kind import BodyKind
from embodied_pet.config.files import resolve
from embodied_pet.config.run import body_kind, validate
from embodied_pet.errors import ConfigError


@dataclass(frozen=True)
class Options:
    """What a command asks of a run (None: not given, the configuration's value stands).

    Attributes:
        config: a JSON file of configuration fields (a run's ``config.json``).
        library, body: the step library and the body (a registered name or a plug-in).
        bodies: the bodies of a side-by-side pair (``compare``), left to right.
        ticks, seed: the episode's length and seed.
        room: the body's room (a pair: each body's that has it); ``layout``: the grid's room.
        play_off, trace, faults: ``--play-off``, ``--trace``, ``--fault NAME@TICK`` texts.
        no_video, no_rerun, rerun_images, no_figures: the recording switches.
        gl, camera, fps, video_every, speed, quality: the video's options.
        size, video_ticks: ``640x480`` and ``40:60`` texts.
    """

    config: Path | None = None
    library: str | None = None
    body: str | None = None
    bodies: tuple[str, ...] = ()
    ticks: int | None = None
    seed: int | None = None
    room: str | None = None
    layout: str | None = None
    play_off: float | None = None
    trace: str | None = None
    faults: tuple[str, ...] = ()
    no_video: bool = False
    no_rerun: bool = False
    rerun_images: bool = False
    no_figures: bool = False
    gl: str | None = None
    camera: str | None = None
    fps: float | None = None
    video_every: int | None = None
    speed: float | None = None
    quality: str | None = None
    size: str | None = None
    video_ticks: str | None = None


def run_config(opts: Options) -> dict[str, Any]:
    """The validated configuration of a run on ``opts.body``.

    Raises:
        ConfigError: a bad option or field, naming it and the allowed values.
    """
    cfg = resolve(opts.config, opts.library, opts.body)
    _apply(cfg, opts, [body_kind(cfg)])
    return validate(cfg)


def pair_config(opts: Options) -> dict[str, Any]:
    """The configuration two bodies (``opts.bodies``) share, each one's section in it (each
    body's configuration is validated when the pair is made: ``runner.pair.body_configs``)."""
    cfg = resolve(opts.config, opts.library, opts.body)
    kinds = [k for _, k in registry.get_all([registry.canonical(b) for b in opts.bodies])]
    for kind in kinds:
        cfg.setdefault(kind.name, kind.defaults())
    _apply(cfg, opts, kinds)
    return cfg


def _apply(cfg: dict[str, Any], opts: Options, kinds: list[BodyKind]) -> None:
    for key in ("ticks", "seed"):
        value = getattr(opts, key)
        if value is not None:
            cfg[key] = value
    _set_rooms(cfg, kinds, opts.room, opts.layout)
    if opts.play_off is not None:
        cfg["arbiter"]["play_off"] = opts.play_off
    if opts.trace is not None:
        cfg["trace"] = opts.trace
    if opts.faults:  # added to the faults the config file gives
        section = cfg[kinds[0].name]
        given = [*section.get("faults", ()), *_faults(kinds[0], opts.faults)]
        section["faults"] = [list(f) for f in dict.fromkeys(
            tuple(f) if isinstance(f, (list, tuple)) else f for f in given)]
    rec = cfg["record"]
    if opts.no_video:
        rec["video"] = False
    if opts.no_rerun:
        rec["rerun"] = False
    if opts.rerun_images:
        rec["rerun_images"] = True
    if opts.no_figures:
        rec["figures"] = False
    if opts.video_every is not None:
        rec["speed"] = None  # a time-lapse of ticks instead of a playback speed
    for key in ("gl", "camera", "fps", "video_every", "quality", "speed"):
        value = getattr(opts, key)
        if value is not None:
            rec[key] = value
    if opts.size is not None:
        rec["size"] = parse_size(opts.size)
    if opts.video_ticks is not None:
        rec["video_ticks"] = parse_stretch(opts.video_ticks)


def _set_rooms(cfg: dict[str, Any], kinds: list[BodyKind], room: str | None,
               layout: str | None) -> None:
    """``--room`` for the run's body (a pair: for each body that has it), then ``--layout``."""
    owner = registry.builtin(registry.LAYOUT_BODY)
    if room is not None:
        having = [k for k in kinds if k.resolve_room(room) is not None]
        if layout is not None and owner.name in [k.name for k in (having or kinds)]:
            raise ConfigError(f"give the {owner.name}'s room as --room or as --layout, not both")
        for kind in (having if len(kinds) > 1 else []) or kinds[-1:]:
            kind.place(cfg, room, "--room")  # a room no body has: the last one's error
    if layout is not None:
        cfg[owner.name][owner.room_field] = layout


def _faults(kind: BodyKind, faults: tuple[str, ...]) -> list[list[Any]]:
    """``NAME@TICK`` texts as the [name, tick] pairs of the body's ``faults`` field."""
    if not kind.faults:
        having = [k.name for k in registry.kinds() if k.faults]
        raise ConfigError(f"--fault applies to a body with faults ({', '.join(having)}); the "
                          f"{kind.name} body has none")
    pairs: list[list[Any]] = []
    for text in faults:
        name, _, tick = str(text).partition("@")
        if name not in kind.faults or not (tick.isascii() and tick.isdigit()):
            raise ConfigError(f"--fault must be NAME@TICK with NAME one of {list(kind.faults)} "
                              f"and TICK an integer >= 0, e.g. {kind.faults[0]}@100; got {text!r}")
        pairs.append([name, int(tick)])
    return pairs


def parse_stretch(text: str) -> list[int]:
    """``A:B`` as [A, B]."""
    try:
        a, b = (int(v) for v in text.split(":"))
    except ValueError:
        raise ConfigError(f"--video-ticks must look like 40:60 (ticks A <= t < B), "
                          f"got {text!r}") from None
    return [a, b]


def parse_size(text: str) -> list[int]:
    """``WIDTHxHEIGHT`` as [width, height]."""
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise ConfigError(f"--size must look like 640x480, got {text!r}") from None
    return [w, h]
