"""The ``embodied-pet`` command: ``run`` an episode (the default), ``explain`` a step library's
process paths, or ``validate`` a step library over bodies, rooms and seeds."""

from __future__ import annotations

import argparse
import contextlib
import logging
import signal
import sys
import threading
import time
import traceback
from collections.abc import Iterator
from pathlib import Path
from typing import Any, NoReturn

from embodied_pet import config as config_mod
from embodied_pet.core.library import LibraryError
from embodied_pet.errors import (
    EXIT_BAD_INPUT,
    EXIT_SIMULATION,
    EXIT_UNEXPECTED,
    ConfigError,
    Interrupted,
    SimulationError,
    check_one_of,
)

STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)
WEB_VIEWER = ("http://127.0.0.1:9090/?url=rerun%2Bhttp%3A%2F%2F127.0.0.1%3A9876%2Fproxy"
              "&renderer=webgl")
"""The web viewer that ``rerun --serve-web`` hosts, with WebGL (WebGPU on a software
rasterizer runs out of buffer space)."""


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line, with exit code 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message} (see --help)\n")


LIBRARY_HELP = ("step library, 'module:attr' or 'path/to/file.py:attr' (default: the paper's pet, "
                "embodied_pet.skills.pet:LIBRARY)")


def _add_run_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--body", help="mujoco (default) or grid")
    p.add_argument("--library", help=LIBRARY_HELP)
    p.add_argument("--ticks", type=int, help="number of agent ticks (default 2000)")
    p.add_argument("--seed", type=int, help="random seed (default 0)")
    p.add_argument("--out", type=Path, help="run folder (default runs/<body>-seed<seed>-<time>)")
    p.add_argument("--config", type=Path, help="JSON file with configuration fields to override")
    p.add_argument("--layout", help="grid layout: open (default) or wall")
    p.add_argument("--room", help="the body's room: MuJoCo default, blocked, three_docks, small; "
                                  "grid open (default) or wall, as --layout")
    p.add_argument("--play-off", type=float, default=None,
                   help="also switch play off when play falls to this level (default: only when "
                        "hunger preempts; 0.0 can deadlock, see the README)")
    v = p.add_argument_group("video and recording")
    v.add_argument("--no-video", action="store_true", help="do not render video.mp4")
    v.add_argument("--no-rerun", action="store_true", help="do not write recording.rrd")
    v.add_argument("--gl", help="off-screen GL backend: egl or osmesa (default: MUJOCO_GL, "
                                "else EGL, then OSMesa)")
    v.add_argument("--camera", help="video camera: overview (default), chase or follow")
    v.add_argument("--size", help="video size WIDTHxHEIGHT, multiples of 16 (default 640x480)")
    v.add_argument("--fps", type=float, help="video frame rate (default 30)")
    v.add_argument("--video-every", type=int,
                   help="without a speed, a video frame every K ticks (default 1)")
    v.add_argument("--speed", type=float,
                   help="playback speed: simulated seconds per video second, frames at their "
                        "true simulated times inside the ticks (1: real time; default 10)")
    v.add_argument("--video-ticks", help="record only the ticks A <= t < B, e.g. 40:60")
    v.add_argument("--quality", help="render quality: fast (default: no MSAA, no shadows), "
                                     "balanced (shadows) or high (4x MSAA and shadows)")
    v.add_argument("--rerun-images", action="store_true",
                   help="also log the camera image to the recording")
    p.add_argument("--trace", choices=config_mod.TRACE_MODES,
                   help="what trace.jsonl records: full (default), summary (no anticipation "
                        "and step_entered events) or off")
    p.add_argument("--fault", action="append", metavar="NAME@TICK",
                   help="inject a fault into the MuJoCo pet at a tick (repeatable): push, flip, "
                        "nan, dock_off, ball_stuck, odor_noise, wheel_slip (see the README)")
    p.add_argument("--keep-failed", action="store_true",
                   help="keep a failed run's partial folder as <out>.failed/ with the trace so "
                        "far and failure.json")
    p.add_argument("--quiet", action="store_true", help="no progress bar (there is none when stderr is not a terminal)")
    _add_debug(p)


def _add_debug(p: argparse.ArgumentParser) -> None:
    p.add_argument("--debug", action="store_true", help="show full tracebacks")


def parser() -> argparse.ArgumentParser:
    p = _Parser(prog="embodied-pet", description=__doc__)
    sub = p.add_subparsers(dest="command", parser_class=_Parser)
    _add_run_options(sub.add_parser("run", help="run an episode and write its run folder"))
    explain = sub.add_parser("explain", help="print the library's process paths (steps, goals, "
                                             "anticipations, primitives) as trees")
    explain.add_argument("--library", help=LIBRARY_HELP)
    _add_debug(explain)
    _add_compare_options(sub.add_parser(
        "compare", help="run one step library on both bodies and write a side-by-side video"))
    _add_validate_options(sub.add_parser(
        "validate", help="run a step library on many bodies, rooms and seeds; write metrics, "
                         "parity and a report; exit 1 if a criterion fails"))
    return p


def _add_compare_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--seed", type=int, help="random seed (default 0)")
    p.add_argument("--ticks", type=int, default=600, help="ticks (default 600)")
    p.add_argument("--out", type=Path, required=True, help="the folder to write")
    p.add_argument("--library", help=LIBRARY_HELP)
    p.add_argument("--config", type=Path, help="JSON file with configuration fields")
    p.add_argument("--layout", help="grid layout: open (default) or wall")
    p.add_argument("--room", help="MuJoCo room variant (default, blocked, three_docks, small)")
    p.add_argument("--gl", help="off-screen GL backend: egl or osmesa")
    p.add_argument("--camera", help="MuJoCo camera: overview (default), chase or follow")
    p.add_argument("--size", help="size of each panel, WIDTHxHEIGHT (default 640x480)")
    p.add_argument("--fps", type=float, help="video frame rate (default 30)")
    p.add_argument("--video-every", type=int, help="without a speed, a frame every K ticks")
    p.add_argument("--speed", type=float, help="simulated seconds per video second "
                                                "(default 10)")
    p.add_argument("--video-ticks", help="record only the ticks A <= t < B, e.g. 40:60")
    p.add_argument("--quality", help="MuJoCo render quality: fast (default), balanced, high")
    p.add_argument("--quiet", action="store_true", help="no progress bar (there is none when stderr is not a terminal)")
    _add_debug(p)
    p.set_defaults(body=None, play_off=None, trace=None, no_video=False, no_rerun=True,
                   rerun_images=False, fault=None)


def _add_validate_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--library", help=LIBRARY_HELP)
    p.add_argument("--bodies", default="grid,mujoco", help="comma-separated (default grid,mujoco)")
    p.add_argument("--rooms", default="default",
                   help="comma-separated room names, each for the bodies that have it: MuJoCo "
                        "default, blocked, three_docks, small; grid open, wall; 'default' is "
                        "every body's default room (default: default)")
    p.add_argument("--seeds", default="0-7", help="seeds, e.g. 0-7 or 0,3,5 (default 0-7)")
    p.add_argument("--ticks", type=int, default=2000, help="ticks per episode (default 2000)")
    p.add_argument("--workers", type=int, help="episodes in parallel (default: the cores)")
    p.add_argument("--backend", default="process",
                   help="process (default: a local process pool) or ray (pip install -e "
                        "'.[ray]')")
    p.add_argument("--ray-address", help="a Ray cluster to use (default: start a local one)")
    p.add_argument("--criteria", type=Path, help="TOML file adding or replacing criteria per "
                                                 "body and room (see the README)")
    p.add_argument("--videos", default="none",
                   help="worst: also render the worst episode of each body (default none)")
    p.add_argument("--config", type=Path, help="JSON file with configuration fields for every "
                                               "episode")
    p.add_argument("--parity-margin", type=float, default=0.1,
                   help="flag a step where a body's success rate is this far below the best "
                        "body's (default 0.1)")
    p.add_argument("--out", type=Path, required=True, help="the folder to write")
    p.add_argument("--quiet", action="store_true", help="no progress bar (there is none when stderr is not a terminal)")
    _add_debug(p)


def _set_room(cfg: dict[str, Any], room: str) -> None:
    """The run's body's room: a MuJoCo room variant or a grid layout (``default``: its own)."""
    from embodied_pet.validate.jobs import resolve_room, room_choices

    body = cfg["body"]
    if body not in ("grid", "mujoco"):
        return  # validation names the bad body
    check_one_of(f"--room (of the {body} body)", room, room_choices(body))
    if body == "grid":
        cfg["grid"]["layout"] = resolve_room(body, room)
    else:
        cfg["mujoco"]["room"] = resolve_room(body, room)


def resolve_config(args: argparse.Namespace) -> dict[str, Any]:
    """Defaults, then the config file, then the command-line options; validated."""
    cfg = config_mod.resolve(args.config, args.library)
    for key in ("body", "ticks", "seed"):
        value = getattr(args, key)
        if value is not None:
            cfg[key] = value
    if args.layout is not None:
        cfg["grid"]["layout"] = args.layout
    if args.room is not None:
        if args.command == "compare":  # both bodies: --room is the MuJoCo pet's, --layout the grid's
            cfg["mujoco"]["room"] = args.room
        elif args.layout is not None and cfg["body"] == "grid":
            raise ConfigError("give the grid's room as --room or as --layout, not both")
        else:
            _set_room(cfg, args.room)
    if args.play_off is not None:
        cfg["arbiter"]["play_off"] = args.play_off
    if args.trace is not None:
        cfg["trace"] = args.trace
    if getattr(args, "fault", None):
        from embodied_pet.bodies.mujoco.faults import parse

        if cfg["body"] != "mujoco":
            raise ConfigError(f"--fault applies to the MuJoCo pet; the body is {cfg['body']!r}")
        try:
            cfg["mujoco"]["faults"] = [list(parse(f)) for f in args.fault]
        except ValueError as exc:
            raise ConfigError(str(exc)) from None
    rec = cfg["record"]
    if args.no_video:
        rec["video"] = False
    if args.no_rerun:
        rec["rerun"] = False
    if args.rerun_images:
        rec["rerun_images"] = True
    if args.video_every is not None:
        rec["speed"] = None  # a time-lapse of ticks instead of a playback speed
    for key, value in (("gl", args.gl), ("camera", args.camera), ("fps", args.fps),
                       ("video_every", args.video_every), ("quality", args.quality),
                       ("speed", args.speed)):
        if value is not None:
            rec[key] = value
    if args.size is not None:
        rec["size"] = _size(args.size)
    if args.video_ticks is not None:
        rec["video_ticks"] = _stretch(args.video_ticks)
    return config_mod.validate(cfg)


def _stretch(text: str) -> list[int]:
    try:
        a, b = (int(v) for v in text.split(":"))
    except ValueError:
        raise ConfigError(f"--video-ticks must look like 40:60 (ticks A <= t < B), "
                          f"got {text!r}") from None
    return [a, b]


def _size(text: str) -> list[int]:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise ConfigError(f"--size must look like 640x480, got {text!r}") from None
    return [w, h]


def _select_gl(cfg: dict[str, Any]) -> None:
    """Pick the off-screen GL backend before anything imports mujoco (probed when rendering)."""
    rec = cfg["record"]
    renders = cfg["body"] == "mujoco" and (rec["video"] or rec["rerun_images"])
    if cfg["body"] == "mujoco" or rec["gl"] is not None:
        from embodied_pet import gl

        info = gl.select(rec["gl"], probe=renders)
        if renders:
            print(f"rendering with {info.backend}: {info.renderer}")


class _Progress:
    """A tqdm progress bar on a terminal that appears with its first update and is cleared when
    done, so a failure is still one line on stderr; nothing when ``quiet`` or when stderr is not
    a terminal (a log, a CI job)."""

    def __init__(self, quiet: bool, unit: str, desc: str, total: int | None = None) -> None:
        self.quiet = quiet or not sys.stderr.isatty()
        self.unit, self.desc, self.total = unit, desc, total
        self._bar: Any = None

    def at(self, done: int, total: int | None = None) -> None:
        """``done`` units of ``total`` (default: the total given at the start) done."""
        if self.quiet:
            return
        if self._bar is None:
            from tqdm import tqdm

            self._bar = tqdm(total=total or self.total, unit=self.unit, desc=self.desc,
                             leave=False, mininterval=0.2)
        if total is not None:
            self._bar.total = total
        self._bar.update(done - self._bar.n)

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()


def _explain(args: argparse.Namespace) -> int:
    from embodied_pet.core.display import render_tree

    library = config_mod.load_library(args.library or config_mod.DEFAULT_LIBRARY)
    for process in library.make_processes():
        print(render_tree(process, library.primitives))
        print()
    return 0


def _compare(args: argparse.Namespace) -> int:
    from embodied_pet.record.compare import compare

    cfg = resolve_config(args)
    cfg["body"] = "mujoco"
    _select_gl(cfg)
    w, h = cfg["record"]["size"]
    if 2 * w > config_mod.MAX_SIZE[0]:
        raise ConfigError(f"--size {w}x{h} makes a compare video {2 * w} pixels wide; each "
                          f"panel may be at most {config_mod.MAX_SIZE[0] // 2} wide (e.g. 640x480)")
    bar = _Progress(args.quiet, "tick", "grid + mujoco", cfg["ticks"])
    try:
        out = compare(cfg, args.out, (w, h), progress=bar.at)
    finally:
        bar.close()
    print(f"side-by-side video: {out / 'compare.mp4'} (episodes in {out / 'grid'} and "
          f"{out / 'mujoco'})")
    return 0


def _validate(args: argparse.Namespace) -> int:
    from embodied_pet.validate import parse_seeds, validate

    names = [b.strip() for b in args.bodies.split(",") if b.strip()]
    rooms = [r.strip() for r in args.rooms.split(",") if r.strip()]
    seeds = parse_seeds(args.seeds)
    bar = _Progress(args.quiet, "episode", "validate")
    try:
        report = validate(library=args.library or config_mod.DEFAULT_LIBRARY, bodies=names,
                          rooms=rooms, seeds=seeds, ticks=args.ticks, workers=args.workers,
                          backend=args.backend, ray_address=args.ray_address,
                          criteria=args.criteria, videos=args.videos, out=args.out,
                          config=args.config, parity_margin=args.parity_margin,
                          progress=bar.at)
    finally:
        bar.close()
    print(report.summary())
    print(f"report: {args.out / 'report.html'} (and report.md, episodes.csv, steps.csv, "
          "anticipations.csv)")
    return 0 if report.passed else 1


def _run(args: argparse.Namespace) -> int:
    from embodied_pet import runner

    cfg = resolve_config(args)
    _select_gl(cfg)
    out = args.out or Path("runs") / (
        f"{cfg['body']}-seed{cfg['seed']}-{time.strftime('%Y%m%d-%H%M%S')}")
    bar = _Progress(args.quiet, "tick", f"{cfg['body']} pet", cfg["ticks"])
    try:
        ep = runner.run(cfg, out, recorders=runner.recorders_for(cfg), progress=bar.at,
                        keep_failed=args.keep_failed, unique=args.out is None)
    finally:
        bar.close()
    assert ep.folder is not None
    out = ep.folder
    print(f"run folder: {out}")
    for name in sorted(p.name for p in out.iterdir()):
        print(f"  {out / name}")
    if (out / "recording.rrd").exists():
        rrd = out / "recording.rrd"
        print(f"open the recording with:  rerun {rrd}")
        print(f"no display? serve it to a browser:  rerun --serve-web --bind 127.0.0.1 {rrd}  "
              f"then open {WEB_VIEWER}")
    return 0


@contextlib.contextmanager
def _signals_stop_the_run() -> Iterator[None]:
    """SIGINT, SIGTERM and SIGHUP raise :class:`Interrupted` (like Ctrl-C) while the command
    runs, so every one of them stops the workers and ffmpeg and removes the temporary folder."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def stop(signum: int, _frame: object) -> None:
        raise Interrupted(signum)

    previous = {s: signal.signal(s, stop) for s in STOP_SIGNALS}
    try:
        yield
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)


def _one_line(exc: BaseException) -> str:
    text = " ".join(str(exc).split()) or type(exc).__name__
    notes = [n for n in getattr(exc, "__notes__", ()) if n.startswith("kept ")]
    return text + "".join(f"; {n}" for n in notes)


def _unexpected(exc: BaseException) -> int:
    frames = traceback.extract_tb(exc.__traceback__)[-3:]
    print("embodied-pet: unexpected error (this is a bug in embodied-pet; please report it with "
          "the command you ran, and run it with --debug for the full traceback):",
          file=sys.stderr)
    print("".join(traceback.format_list(frames)).rstrip(), file=sys.stderr)
    print(f"{type(exc).__name__}: {_one_line(exc)}", file=sys.stderr)
    return EXIT_UNEXPECTED


def main(argv: list[str] | None = None) -> int:
    """Entry point; returns the exit code (see :mod:`embodied_pet.errors`)."""
    argv = sys.argv[1:] if argv is None else argv
    if not argv or argv[0].startswith("-") and argv[0] not in ("-h", "--help"):
        argv = ["run", *argv]
    args = parser().parse_args(argv)
    logging.getLogger("absl").setLevel(logging.ERROR)  # dm_control.mjcf's parser warnings
    commands = {"explain": _explain, "validate": _validate, "run": _run, "compare": _compare}
    with _signals_stop_the_run():
        if args.debug:
            return commands[args.command](args)
        try:
            return commands[args.command](args)
        except (ConfigError, LibraryError) as exc:
            print(f"embodied-pet: error: {_one_line(exc)}", file=sys.stderr)
            return EXIT_BAD_INPUT
        except SimulationError as exc:
            print(f"embodied-pet: the simulation failed: {_one_line(exc)}", file=sys.stderr)
            return EXIT_SIMULATION
        except KeyboardInterrupt as exc:
            code = exc.exit_code if isinstance(exc, Interrupted) else 128 + signal.SIGINT
            name = signal.Signals(code - 128).name
            kept = [n for n in getattr(exc, "__notes__", ()) if n.startswith("kept ")]
            print(f"embodied-pet: interrupted ({name}); "
                  + (kept[0] if kept else "nothing was written"), file=sys.stderr)
            return code
        except OSError as exc:  # a file or folder the user named or must fix
            print(f"embodied-pet: error: {_one_line(exc)}", file=sys.stderr)
            return EXIT_BAD_INPUT
        except Exception as exc:  # noqa: BLE001 - the last resort: a bug, reported as one
            return _unexpected(exc)


if __name__ == "__main__":
    sys.exit(main())
