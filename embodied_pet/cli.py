"""The ``embodied-pet`` command: ``run`` an episode, ``compare`` two bodies side by side,
``explain`` a step library's process paths, ``validate`` a step library over bodies, rooms
and seeds, ``mine`` the anticipations in runs, ``learn`` a pool's process paths, or ``adapt`` a
library to its recurring conflicts. With no arguments it prints this usage; options alone are
``run``'s."""

from __future__ import annotations

import argparse
import contextlib
import logging
import os
import signal
import sys
import time
import traceback
from pathlib import Path
from typing import Any, NoReturn

from embodied_pet import __version__, interrupts, libraries, plugins
from embodied_pet import config as config_mod
from embodied_pet.bodies import registry
from embodied_pet.bodies.kind import BodyKind
from embodied_pet.config.checks import integer
from embodied_pet.core.library import LibraryError
from embodied_pet.errors import (
    EXIT_BAD_INPUT,
    EXIT_SIMULATION,
    EXIT_UNEXPECTED,
    EXIT_USER_CODE,
    ConfigError,
    Interrupted,
    SimulationError,
)

WEB_VIEWER = ("http://127.0.0.1:9090/?url=rerun%2Bhttp%3A%2F%2F127.0.0.1%3A9876%2Fproxy"
              "&renderer=webgl")
"""The web viewer that ``rerun --serve-web`` hosts, with WebGL (WebGPU on a software
rasterizer runs out of buffer space)."""


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line, with exit code 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message} (see --help)\n")


DEFAULT_POOL = "embodied_pet.skills.pool:POOL"
"""The step pool ``learn`` explores by default: the paper's S1, S2 and S3."""
LIBRARY_HELP = ("step library, 'module:attr' or 'path/to/file.py:attr' (default: the paper's pet, "
                "embodied_pet.skills.pet:LIBRARY)")


def _bodies_help() -> str:
    """The registered bodies and how to name another, for ``--body`` and ``--bodies``."""
    return ", ".join(registry.names()) + " or a plug-in body, 'module:attr' or 'path/to/file.py:attr'"


def _rooms_help() -> str:
    """Each registered body's rooms, for ``--room`` and ``--rooms``."""
    return "; ".join(f"{k.name}: {', '.join(k.rooms)}" for k in registry.kinds())


def _add_common(p: argparse.ArgumentParser, ticks: int | None, ticks_help: str) -> None:
    """The options every command that runs episodes shares."""
    p.add_argument("--library", help=LIBRARY_HELP)
    p.add_argument("--config", type=Path, help="JSON file with configuration fields to override "
                                               "(a run's config.json runs it again)")
    p.add_argument("--ticks", type=int, default=ticks, help=f"number of agent ticks ({ticks_help})")
    p.add_argument("--quiet", action="store_true",
                   help="no progress bar (there is none when stderr is not a terminal)")
    _add_debug(p)


def _add_room(p: argparse.ArgumentParser, many: bool) -> None:
    """``--room`` (one body: its room; two: each body that has it) and ``--layout``."""
    p.add_argument("--room", help=("the room, for each body that has it" if many else
                                   "the body's room") + f" ({_rooms_help()}; 'default' is "
                                   "each body's first)")
    p.add_argument("--layout", help=f"the {registry.LAYOUT_BODY} body's room, as --room")


def _add_video(p: argparse.ArgumentParser) -> None:
    """How a video is drawn: run and compare."""
    v = p.add_argument_group("video")
    v.add_argument("--gl", help="off-screen GL backend: egl or osmesa (default: MUJOCO_GL, "
                                "else EGL, then OSMesa)")
    v.add_argument("--camera", help="video camera, one of the body's (the MuJoCo pet: track "
                                    "(default, follows the pet), overview, chase or follow; "
                                    "the grid has none)")
    v.add_argument("--size", help="video size WIDTHxHEIGHT (compare: of each panel), multiples "
                                  "of 16 (default 640x480)")
    v.add_argument("--fps", type=float, help="video frame rate (default 30)")
    v.add_argument("--video-every", type=int,
                   help="without a speed, a video frame every K ticks (default 1)")
    v.add_argument("--speed", type=float,
                   help="playback speed: simulated seconds per video second, frames at their "
                        "true simulated times inside the ticks (1: real time; default 20)")
    v.add_argument("--video-ticks", help="record only the ticks A <= t < B, e.g. 40:60")
    v.add_argument("--quality", help="render quality: fast (default: no MSAA, no shadows), "
                                     "balanced (shadows) or high (4x MSAA and shadows)")


def _add_run_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--body", help=f"the body: {_bodies_help()} (default {registry.DEFAULT_BODY})")
    _add_common(p, None, "default 2000")
    p.add_argument("--seed", type=int, help="random seed (default 0)")
    p.add_argument("--out", type=Path, help="run folder (default runs/<body>-seed<seed>-<time>)")
    _add_room(p, many=False)
    p.add_argument("--play-off", type=float, default=None,
                   help="also switch play off when play falls to this level (default: only when "
                        "hunger preempts; 0.0 can deadlock, see the README)")
    _add_video(p)
    r = p.add_argument_group("recording")
    r.add_argument("--no-video", action="store_true", help="do not render video.mp4")
    r.add_argument("--no-rerun", action="store_true", help="do not write recording.rrd")
    r.add_argument("--rerun-images", action="store_true",
                   help="also log the camera image to the recording")
    r.add_argument("--no-figures", action="store_true",
                   help="do not draw fig4_needs.png and fig5_occurrences.png")
    p.add_argument("--trace", choices=config_mod.TRACE_MODES,
                   help="what trace.jsonl records: full (default), summary (no anticipation "
                        "and step_entered events) or off")
    faults = {k.name: k.faults for k in registry.kinds() if k.faults}
    p.add_argument("--fault", action="append", metavar="NAME@TICK",
                   help="inject a fault at a tick (repeatable), into a body that has faults: "
                        + "; ".join(f"{b}: {', '.join(f)}" for b, f in faults.items())
                        + " (added to the faults --config gives; see the README)")
    p.add_argument("--keep-failed", action="store_true",
                   help="keep a failed run's partial folder as <out>.failed/ with the trace so "
                        "far and failure.json")


def _add_debug(p: argparse.ArgumentParser) -> None:
    p.add_argument("--debug", action="store_true", help="show full tracebacks")


def parser() -> argparse.ArgumentParser:
    p = _Parser(prog="embodied-pet", description=__doc__,
                epilog="'embodied-pet run' runs the showcase: the MuJoCo pet, 2000 ticks, with "
                       "video and a rerun recording (about a minute on 2 cores)")
    p.add_argument("--version", action="version", version=f"embodied-pet {__version__}")
    sub = p.add_subparsers(dest="command", parser_class=_Parser)
    _add_run_options(sub.add_parser("run", help="run an episode and write its run folder"))
    explain = sub.add_parser("explain", help="print the library's process paths (steps, goals, "
                                             "anticipations, primitives) as trees, its arbiter "
                                             "policies and its derived needs")
    explain.add_argument("--library", help=LIBRARY_HELP)
    _add_debug(explain)
    _add_compare_options(sub.add_parser(
        "compare", help="run one step library on two to four bodies and write a side-by-side "
                        "video"))
    _add_validate_options(sub.add_parser(
        "validate", help="run a step library on many bodies, rooms and seeds; write metrics, "
                         "parity and a report; exit 1 if a criterion fails"))
    _add_learning(sub)
    return p


def _add_learning(sub: Any) -> None:
    """``mine``, ``learn`` and ``adapt``: the commands that learn from runs."""
    mine = sub.add_parser("mine", help="mine the anticipations that consistently precede each "
                                       "step's goal from run folders; write mine.md, mine.html "
                                       "and mine.csv")
    _add_memory(mine, "whose declarations the runs are held against")
    learn = sub.add_parser("learn", help="discover a pool's process paths by exploring; write "
                                         "the learned library (learned.py) and its evidence")
    learn.add_argument("--pool", default=DEFAULT_POOL,
                       help=f"step pool, 'module:attr' or 'path/to/file.py:attr' (default "
                            f"{DEFAULT_POOL}: the paper's S1, S2, S3)")
    learn.add_argument("--bodies", default="grid,mujoco",
                       help=f"bodies to explore on, comma-separated: {_bodies_help()} "
                            "(default grid,mujoco)")
    learn.add_argument("--rounds", type=int, default=4,
                       help="rotation rounds: each runs one episode per candidate process step "
                            "on every body (default 4)")
    learn.add_argument("--confirm", type=int, default=3,
                       help="seeds on which a need's contenders are compared again, the other "
                            "needs at their best (default 3; the paper's pool: at most 16 + "
                            "2 x 4 x 3 = 40 episodes per body, the limit is 50)")
    learn.add_argument("--ticks", type=int, default=2000, help="ticks per episode (default 2000)")
    learn.add_argument("--seed", type=int, default=1000,
                       help="round r explores on seed + r (default 1000)")
    learn.add_argument("--workers", type=int, help="parallel episodes (default: the cores)")
    _add_output(learn)
    adapt = sub.add_parser("adapt", help="add steps to a library's paths for the conflicts that "
                                         "recur in its runs; write adapted.py and "
                                         "adaptation.md")
    adapt.add_argument("--pool", default=DEFAULT_POOL,
                       help=f"where steps the library lacks come from (default {DEFAULT_POOL})")
    _add_memory(adapt, "to adapt")


def _add_memory(p: argparse.ArgumentParser, library_role: str) -> None:
    """The run folders a command reads, the library it holds them against, its output."""
    p.add_argument("runs", nargs="+", type=Path, metavar="RUNS",
                   help="run folders of one library, or folders that hold them (at any depth)")
    p.add_argument("--library", help=LIBRARY_HELP.split(" (default")[0] + f" {library_role} "
                                     "(default: the library the runs ran)")
    _add_output(p)


def _add_output(p: argparse.ArgumentParser) -> None:
    p.add_argument("--out", type=Path, required=True, help="the folder to write")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    _add_debug(p)


def _add_compare_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--bodies", default=",".join(registry.DEFAULT_BODIES),
                   help=f"two to four bodies, left to right, comma-separated: {_bodies_help()} "
                        f"(default {','.join(registry.DEFAULT_BODIES)})")
    _add_common(p, 600, "default 600")
    p.add_argument("--seed", type=int, help="random seed (default 0)")
    p.add_argument("--out", type=Path, required=True, help="the folder to write")
    _add_room(p, many=True)
    _add_video(p)
    p.set_defaults(body=None, play_off=None, trace=None, no_video=False, no_rerun=True,
                   rerun_images=False, no_figures=False, fault=None)


def _add_validate_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--bodies", default=",".join(registry.DEFAULT_BODIES),
                   help=f"comma-separated: {_bodies_help()} (default "
                        f"{','.join(registry.DEFAULT_BODIES)})")
    _add_common(p, 2000, "per episode, default 2000")
    p.add_argument("--rooms", default="default",
                   help=f"comma-separated room names, each for the bodies that have it "
                        f"({_rooms_help()}); 'default' is every body's default room (default: "
                        "default)")
    p.add_argument("--seeds", default="0-7", help="seeds, e.g. 0-7 or 0,3,5 (default 0-7)")
    p.add_argument("--workers", type=int, help="episodes in parallel (default: the cores)")
    p.add_argument("--backend", default="process",
                   help="process (default: a local process pool) or ray (pip install -e "
                        "'.[ray]')")
    p.add_argument("--ray-address", help="a Ray cluster to use (default: start a local one)")
    p.add_argument("--criteria", type=Path, help="TOML file adding or replacing criteria per "
                                                 "body and room (see the README)")
    p.add_argument("--videos", default="none",
                   help="worst: also render the worst episode of each body (default none)")
    p.add_argument("--keep-runs", action="store_true",
                   help="also write each episode's run folder (episode.csv, trace.jsonl, "
                        "config.json) to OUT/runs/, for 'embodied-pet mine' and 'adapt'")
    p.add_argument("--parity-margin", type=float, default=0.1,
                   help="flag a step where a body's success or reach rate is more than this "
                        "below the best body's (default 0.1)")
    p.add_argument("--parity", default="report",
                   help="report (default: flag parity gaps in the report) or fail (a flagged "
                        "step also fails the sweep, exit 1)")
    p.add_argument("--out", type=Path, required=True, help="the folder to write")


def _names(text: str) -> list[str]:
    return [b.strip() for b in text.split(",") if b.strip()]


def options(args: argparse.Namespace) -> config_mod.Options:
    """The run options a command's arguments give."""
    return config_mod.Options(
        config=args.config, library=args.library, body=args.body,
        bodies=tuple(_names(args.bodies)) if args.command == "compare" else (),
        ticks=args.ticks, seed=args.seed, room=args.room, layout=args.layout,
        play_off=args.play_off, trace=args.trace, faults=tuple(args.fault or ()),
        no_video=args.no_video, no_rerun=args.no_rerun, rerun_images=args.rerun_images,
        no_figures=args.no_figures,
        gl=args.gl, camera=args.camera, fps=args.fps, video_every=args.video_every,
        speed=args.speed, quality=args.quality, size=args.size, video_ticks=args.video_ticks)


def resolve_config(args: argparse.Namespace) -> dict[str, Any]:
    """The configuration the arguments ask for (see :func:`embodied_pet.config.run_config`);
    compare: the one both bodies share."""
    opts = options(args)
    return config_mod.pair_config(opts) if opts.bodies else config_mod.run_config(opts)


def _select_gl(cfg: dict[str, Any], kinds: list[BodyKind]) -> None:
    """Pick the off-screen GL backend before anything imports mujoco (probed when rendering)."""
    rec = cfg["record"]
    gl_bodies = any(k.gl for k in kinds)
    renders = gl_bodies and (rec["video"] or rec["rerun_images"])
    if gl_bodies or rec["gl"] is not None:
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

            tqdm.monitor_interval = 0  # no monitor thread: a fork (the figures) stays safe
            self._bar = tqdm(total=total or self.total, unit=self.unit, desc=self.desc,
                             leave=False, mininterval=0.2)
        if total is not None:
            self._bar.total = total
        self._bar.update(done - self._bar.n)

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()


def _explain(args: argparse.Namespace) -> int:
    from embodied_pet.core.display import render_derived, render_policies, render_tree

    library = config_mod.load_library(_library(args))
    for process in library.make_processes():
        print(render_tree(process, library.primitives))
        print()
    print(render_policies(library.policies))
    if library.derived_needs:
        print()
        print(render_derived(library.derived_needs))
    return 0


def _memory(args: argparse.Namespace, command: str) -> tuple[Any, str]:
    """The memory of ``args.runs`` (a progress bar as it reads) and the library to hold it
    against: ``--library`` (loaded first: a bad name fails before any reading), else the one
    the runs ran; runs of several libraries are refused (one's declarations would hold
    another's runs to the wrong steps)."""
    from embodied_pet.learning import Memory

    config_mod.refuse_empty("--library", args.library)
    if args.library:
        config_mod.load_library(args.library)
    bar = _Progress(args.quiet, "episode", command)
    try:
        memory = Memory.from_folders(args.runs, progress=bar.at)
    except ConfigError as exc:  # a run folder that cannot be read: the command says it
        raise ConfigError(f"{command}: {exc}") from None
    finally:
        bar.close()
    names = memory.libraries()
    if len(names) > 1:
        raise ConfigError(f"{command}: the runs ran {len(names)} libraries "
                          f"({', '.join(names)}); {command} the runs of one library at a time")
    return memory, libraries.canonical(args.library) if args.library else names[0]


def _mine(args: argparse.Namespace) -> int:
    from embodied_pet.learning import mine
    from embodied_pet.learning import report as mine_report
    from embodied_pet.runner.folder import RunFolder

    memory, name = _memory(args, "mine")
    mined = mine(memory, config_mod.load_library(name))
    with RunFolder(args.out) as folder:
        mine_report.write(mined, folder)
    for line in mine_report.summary_lines(mined):
        print(line)
    print(f"report: {args.out / 'mine.md'} (and mine.html, mine.csv)")
    return 0


def _learn(args: argparse.Namespace) -> int:
    from embodied_pet.learning import discovery
    from embodied_pet.runner.folder import RunFolder

    config_mod.refuse_empty("--pool", args.pool)
    bodies = list(dict.fromkeys(registry.canonical(b) for b in _names(args.bodies)))
    integer(args.ticks, "--ticks", 1, config_mod.MAX_TICKS)
    integer(args.seed, "--seed", 0, config_mod.MAX_SEED)
    if args.workers is not None:
        integer(args.workers, "--workers", 1, 256)
    registry.get_all(bodies)  # bad input before any episode
    discovery.check_budget(discovery.load_pool(args.pool), args.rounds, args.confirm)
    bar = _Progress(args.quiet, "episode", "explore")
    try:
        found = discovery.explore(args.pool, bodies, args.rounds, args.confirm, args.ticks,
                                  args.seed, args.workers, progress=bar.at)
    finally:
        bar.close()
    with RunFolder(args.out) as folder:
        discovery.write(found, folder)
        from embodied_pet.learning import figure

        figure.draw(found, folder.file("discovery.png"))
    print(f"{found.episodes_per_body()} exploration episodes of {args.ticks} ticks per body "
          f"({', '.join(found.bodies)})")
    for event in found.events:
        if event["kind"] in ("link", "chosen"):
            print(f"  {event['evidence']}")
    print(f"learned library: {args.out / 'learned.py'} (and discovery.md, discovery.jsonl, "
          f"discovery.png); "
          f"embodied-pet explain --library {args.out / 'learned.py'}")
    return 0


def _adapt(args: argparse.Namespace) -> int:
    from embodied_pet.learning import adaptation
    from embodied_pet.learning.discovery import linked_steps, load_pool
    from embodied_pet.runner.folder import RunFolder

    config_mod.refuse_empty("--pool", args.pool)
    pool = linked_steps(load_pool(args.pool))
    memory, name = _memory(args, "adapt")
    recurring = adaptation.recurring_conflicts(memory)
    additions = adaptation.repairs(config_mod.load_library(name), recurring, pool)
    with RunFolder(args.out) as folder:  # the pool's name as it loads from anywhere
        adaptation.write(name, plugins.canonical(args.pool, "POOL"), recurring, additions,
                         folder)
    print(f"{len(recurring)} recurring conflicts in {len(memory.episodes)} episodes")
    for r in recurring:
        print(f"  {r.describe()}")
    for a in additions:
        print(f"  {a.describe()}")
    print(f"adapted library: {args.out / 'adapted.py'} (and adaptation.md)" if additions else
          f"nothing to add: {args.out / 'adaptation.md'} lists the conflicts")
    return 0


def _library(args: argparse.Namespace) -> str:
    """``--library``, or the default library when it is not given (never when it is empty)."""
    config_mod.refuse_empty("--library", args.library)
    return args.library or config_mod.DEFAULT_LIBRARY


def _compare(args: argparse.Namespace) -> int:
    from embodied_pet.record.video import MACRO_BLOCK
    from embodied_pet.runner.pair import body_configs, compare

    cfg = resolve_config(args)
    bodies = [registry.canonical(b) for b in _names(args.bodies)]
    configs = body_configs(cfg, bodies)  # each validated, before anything runs
    kinds = [config_mod.body_kind(c) for c in configs]
    _select_gl(cfg, kinds)
    w, h = cfg["record"]["size"]
    n = len(configs)
    if n * w > config_mod.MAX_SIZE[0]:
        pw = config_mod.MAX_SIZE[0] // n // MACRO_BLOCK * MACRO_BLOCK  # a valid 4:3 panel
        ph = pw * 3 // 4 // MACRO_BLOCK * MACRO_BLOCK
        raise ConfigError(f"--size {w}x{h} makes a compare video of {n} panels {n * w} pixels "
                          f"wide; each panel may be at most {config_mod.MAX_SIZE[0] // n} wide "
                          f"(e.g. {pw}x{ph})")
    names = [k.name for k in kinds]
    bar = _Progress(args.quiet, "tick", " + ".join(names), cfg["ticks"])
    try:
        out = compare(cfg, args.out, (w, h), progress=bar.at, bodies=bodies)
    finally:
        bar.close()
    print(f"side-by-side video: {out / 'compare.mp4'} (episodes in "
          f"{', '.join(str(out / n) for n in names)})")
    return 0


def _validate(args: argparse.Namespace) -> int:
    from embodied_pet.validate import parse_seeds, validate

    names = _names(args.bodies)
    rooms = _names(args.rooms)
    seeds = parse_seeds(args.seeds)
    bar = _Progress(args.quiet, "episode", "validate")
    try:
        report = validate(library=_library(args), bodies=names,
                          rooms=rooms, seeds=seeds, ticks=args.ticks, workers=args.workers,
                          backend=args.backend, ray_address=args.ray_address,
                          criteria=args.criteria, videos=args.videos, out=args.out,
                          config=args.config, parity_margin=args.parity_margin,
                          parity=args.parity, keep_runs=args.keep_runs,
                          progress=bar.at)
    finally:
        bar.close()
    print(report.summary())
    print(f"report: {args.out / 'report.html'} (and report.md, episodes.csv, steps.csv, "
          "anticipations.csv)")
    return 0 if report.passed else 1


def _run(args: argparse.Namespace) -> int:
    from embodied_pet import runner
    from embodied_pet.runner.figure_process import FigureProcess

    cfg = resolve_config(args)
    kind = config_mod.body_kind(cfg)
    _select_gl(cfg, [kind])
    out = args.out or Path("runs") / (
        f"{kind.name}-seed{cfg['seed']}-{time.strftime('%Y%m%d-%H%M%S')}")
    with FigureProcess(cfg["record"]["figures"]) as figures:  # matplotlib imports there
        bar = _Progress(args.quiet, "tick", f"{kind.name} pet", cfg["ticks"])
        try:
            ep = runner.run(cfg, out, recorders=runner.recorders_for(cfg), progress=bar.at,
                            keep_failed=args.keep_failed, unique=args.out is None,
                            figures=figures.draw)
        finally:
            bar.close()
    assert ep.folder is not None
    out = ep.folder
    try:
        print(f"run folder: {out}")
        for name in sorted(p.name for p in out.iterdir()):
            print(f"  {out / name}")
        if (out / "recording.rrd").exists():
            rrd = out / "recording.rrd"
            print(f"open the recording with:  rerun {rrd}")
            print(f"no display? serve it to a browser:  rerun --serve-web --bind 127.0.0.1 "
                  f"{rrd}  then open {WEB_VIEWER}")
    except Interrupted as stop:
        stop.add_note(f"kept the complete run in {out}")
        raise
    return 0


class _Stdout:
    """Standard output for a command whose writes cannot fail it: a failure to print (a full
    disk, a closed pipe) is not a failed run. It is remembered, said once on stderr at the end,
    and the command keeps its own exit code."""

    def __init__(self, real: Any) -> None:
        self.real = real
        self.failed: OSError | None = None

    def write(self, text: str) -> int:
        if self.failed is None:
            try:
                return int(self.real.write(text))
            except OSError as exc:
                self.failed = exc
        return len(text)

    def flush(self) -> None:
        if self.failed is None:
            try:
                self.real.flush()
            except OSError as exc:
                self.failed = exc

    def __getattr__(self, name: str) -> Any:
        return getattr(self.real, name)

    def end(self) -> None:
        """Flush; after a failure, say so (not for a closed pipe: ``| head`` is no error) and
        point the descriptor at /dev/null so that Python's own last flush cannot fail."""
        self.flush()
        if self.failed is None:
            return
        if not isinstance(self.failed, BrokenPipeError):
            print(f"embodied-pet: could not write to standard output ({_one_line(self.failed)});"
                  " the command itself finished", file=sys.stderr)
        with contextlib.suppress(OSError, ValueError, AttributeError):
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, self.real.fileno())
            os.close(devnull)


def _one_line(exc: BaseException) -> str:
    text = " ".join(str(exc).split()) or type(exc).__name__
    notes = [n for n in getattr(exc, "__notes__", ()) if n.startswith("kept ")]
    return text + "".join(f"; {n}" for n in notes)


def _bug(exc: BaseException) -> str:
    frames = traceback.extract_tb(exc.__traceback__)[-3:]
    return ("embodied-pet: unexpected error (this is a bug in embodied-pet; please report it with "
            "the command you ran, and run it with --debug for the full traceback):\n"
            + "".join(traceback.format_list(frames)).rstrip()
            + f"\n{type(exc).__name__}: {_one_line(exc)}")


def failure(exc: BaseException) -> tuple[int, str]:
    """The exit code and the message for a command that ended in ``exc``.

    A stop signal decides first (whatever it made a library raise), then the project's own
    errors (bad input, a failed simulation), then the user's code (a step library or a plug-in
    body that raised, or called ``sys.exit``), then the file system; anything else is a bug.
    """
    signum = exc.signum if isinstance(exc, Interrupted) else interrupts.received()
    if signum:
        kept = [n for n in getattr(exc, "__notes__", ()) if n.startswith("kept ")]
        return 128 + signum, (f"embodied-pet: interrupted ({signal.Signals(signum).name}); "
                              + (kept[0] if kept else "nothing was written"))
    if isinstance(exc, (ConfigError, LibraryError)):
        return EXIT_BAD_INPUT, f"embodied-pet: error: {_one_line(exc)}"
    if isinstance(exc, SimulationError):
        return EXIT_SIMULATION, f"embodied-pet: the simulation failed: {_one_line(exc)}"
    blamed = plugins.blame(exc)
    if blamed is not None:
        kept = [n for n in getattr(exc, "__notes__", ()) if n.startswith("kept ")]
        return EXIT_USER_CODE, (f"embodied-pet: {blamed}" + "".join(f"; {k}" for k in kept)
                                + "; --debug shows the traceback")
    if isinstance(exc, KeyboardInterrupt):
        return 128 + signal.SIGINT, "embodied-pet: interrupted (SIGINT); nothing was written"
    if isinstance(exc, OSError):  # a file or folder the user named or must fix
        return EXIT_BAD_INPUT, f"embodied-pet: error: {_one_line(exc)}"
    return EXIT_UNEXPECTED, _bug(exc)


def _command(argv: list[str]) -> int:
    if not argv:  # the usage, not a two-minute showcase: that is `embodied-pet run`
        parser().print_help()
        return 0
    if argv[0].startswith("-") and argv[0] not in ("-h", "--help", "--version"):
        argv = ["run", *argv]  # options alone are run's
    args = parser().parse_args(argv)
    logging.getLogger("absl").setLevel(logging.ERROR)  # dm_control.mjcf's parser warnings
    commands = {"explain": _explain, "validate": _validate, "run": _run, "compare": _compare,
                "mine": _mine, "learn": _learn, "adapt": _adapt}
    return commands[args.command](args)


def main(argv: list[str] | None = None) -> int:
    """Entry point; returns the exit code (see :mod:`embodied_pet.errors`).

    Every failure ends as one line on stderr with its code; ``--debug`` adds the full traceback
    and changes nothing else.
    """
    argv = sys.argv[1:] if argv is None else argv
    debug = "--debug" in argv
    out = _Stdout(sys.stdout)
    sys.stdout = out  # type: ignore[assignment]
    try:
        with interrupts.handled():
            return _command(argv)
    except SystemExit as exc:
        if plugins.blame(exc) is None:
            raise  # argparse: --help, --version, a usage error
        return _report(exc, debug)
    except BaseException as exc:  # noqa: BLE001 - each kind has its code and line
        return _report(exc, debug)
    finally:
        sys.stdout = out.real
        out.end()


def _report(exc: BaseException, debug: bool) -> int:
    """Print the failure's line (and under ``debug`` its traceback first); a second signal
    meanwhile changes nothing."""
    with interrupts.held():
        code, line = failure(exc)
        if debug:
            traceback.print_exception(exc, file=sys.stderr)
        print(line, file=sys.stderr)
    return code


if __name__ == "__main__":
    sys.exit(main())
