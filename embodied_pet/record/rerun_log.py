"""Records an episode as a rerun recording (recording.rrd): room, pet, needs, step path and events.

Every ``rr.`` call of the project lives in this module. Per-tick data is buffered and sent with
``send_columns`` every ``chunk_ticks`` ticks and at the end (a per-tick ``log`` call costs 35-80 µs,
a column row ~2 µs); the room, the pet's and the ball's shapes and the series styles are static.

Entities: ``world/room/{floor,walls,obstacles,skirting,coves,food,docks}`` (static), ``world/pet`` (Transform3D per
tick) with ``world/pet/body`` and ``world/pet/heading`` under it, ``world/ball`` (+ ``/shape``),
``world/trail``, ``needs/<need>`` (the paper's pet: hunger, play), ``needs/thresholds/<name>``,
``processes/<process>`` (0/1), ``body/{soc,upright}`` (MuJoCo), ``log/steps``, ``log/events``, ``camera/image`` (optional).
Timelines: ``tick`` (sequence) and ``sim_time`` (duration, s). Open with ``rerun recording.rrd``.
"""

from __future__ import annotations

import contextlib
import ctypes
import errno
import hashlib
import io
import json
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

# rerun's own log (Rust) would print a second line beside ours when a write fails, e.g. on a
# full disk; the recorder reports its failures itself. RUST_LOG set by the user wins.
os.environ.setdefault("RUST_LOG", "off")

import rerun as rr
import rerun.blueprint as rrb
from rerun.components import FillMode, InterpolationMode

from embodied_pet.bodies.contract import Folder
from embodied_pet.bodies.scene import Scene
from embodied_pet.colours import need_colour
from embodied_pet.record.disk import write_failure
from embodied_pet.record.explain import event_text
from embodied_pet.record.watch import Watched

APPLICATION_ID = "embodied_pet"
FrameSource = Callable[[], np.ndarray | None]
L = rr.TextLogLevel
EVENT_LEVELS = {"conflict": L.WARN, "adaptation": L.INFO, "step_failed": L.ERROR,
                "step_preempted": L.INFO, "process_on": L.INFO, "process_off": L.INFO}
SOLID = FillMode.Solid
FLUSH_SECONDS = 10.0
"""How long finishing a recording waits for rerun to write what it holds to recording.rrd."""
FLUSH_SLICE_SECONDS = 0.5
"""How long one wait for a flush lasts before the file's growth and the file system are asked."""
ABORT_FLUSH_SECONDS = 1.0
"""How long aborting one waits (its file is deleted anyway)."""
RRD_FOOTER_MAGIC = b"RRF2FOOT"
"""How a complete rrd file (rerun 0.41, written with its footer) ends, before a 4-byte version."""


def recording_id(cfg: dict[str, Any], body: str | None = None) -> str:
    """``<body>-seed<seed>-<config hash>``: equal for equal runs, so ``rrd compare`` works.

    Args:
        body: the body's name (default: the configuration's ``body``).
    """
    digest = hashlib.sha1(json.dumps(cfg, sort_keys=True, default=str).encode()).hexdigest()[:8]
    return f"{body or cfg['body']}-seed{cfg['seed']}-{digest}"


def split_poses(samples: list[list[float]]) -> tuple[np.ndarray, ...]:
    """Pet translation and quaternion, ball translation and quaternion (quaternions x, y, z, w)."""
    a = np.array(samples, dtype=np.float64).reshape(-1, 14)
    return a[:, 0:3], a[:, [4, 5, 6, 3]], a[:, 7:10], a[:, [11, 12, 13, 10]]


def threshold_levels(episode: Watched) -> dict[str, tuple[str, float]]:
    """``{series name: (need, level)}`` for every arbiter threshold, e.g. ``hunger_on``."""
    out: dict[str, tuple[str, float]] = {}
    for p in episode.agent.arbiter.policies:
        for suffix, level in (("on", p.on_above), ("off", p.off_at), ("yields", p.yields_below)):
            if level is not None:
                out[f"{p.process}_{suffix}"] = (p.need, float(level))
        for need, level in p.requires_below.items():
            out[f"{p.process}_requires_{need}"] = (need, float(level))
    return out


def blueprint(scene: Scene, images: bool) -> rrb.Blueprint:
    """The default layout: the 3D world, the needs and process series and the text log, in a row."""
    (x0, y0, _), (hx, hy, _) = scene.floor.centers[0], scene.floor.half_sizes[0]
    eye = rrb.EyeControls3D(position=(x0, y0 - 2.2 * hy, 1.8 * max(hx, hy)),
                            look_target=(x0, y0, 0.0), eye_up=(0.0, 0.0, 1.0))
    series: list[rrb.View] = [
        rrb.TimeSeriesView(origin="needs", name="needs and thresholds"),
        rrb.TimeSeriesView(origin="/", contents=["/processes/**", "/body/**"],
                           name="process triggers and body")]
    if images:
        series.append(rrb.Spatial2DView(origin="camera", name="camera"))
    return rrb.Blueprint(rrb.Horizontal(
        rrb.Spatial3DView(origin="world", name="world", eye_controls=eye),
        rrb.Vertical(*series), rrb.TextLogView(origin="log", name="steps and events"),
        column_shares=[2.0, 2.0, 1.5]), collapse_panels=True)


class RerunRecorder:
    """A Recorder (see :mod:`embodied_pet.runner`) that writes ``recording.rrd`` in the run folder.

    Args:
        images: also log a JPEG camera frame from ``frame_source`` every ``image_every`` ticks.
        frame_source: returns the current frame as an HxWx3 uint8 array (None: no frame yet,
            skipped); required with images.
        image_every: ticks between camera frames.
        chunk_ticks: ticks buffered before they are sent to the file.
        trail_every: ticks between updates of the trail.
        trail_ticks: how many recent ticks the trail shows.

    Raises:
        ValueError: for ``images=True`` without a ``frame_source``, or a period below 1.
    """

    def __init__(self, images: bool = False, frame_source: FrameSource | None = None, *,
                 image_every: int = 10, chunk_ticks: int = 1000, trail_every: int = 10,
                 trail_ticks: int = 200) -> None:
        if images and frame_source is None:
            raise ValueError("RerunRecorder(images=True) needs a frame_source: a callable that "
                             "returns the current frame as an HxWx3 uint8 array")
        for name, v in (("image_every", image_every), ("chunk_ticks", chunk_ticks),
                        ("trail_every", trail_every), ("trail_ticks", trail_ticks)):
            if v < 1:
                raise ValueError(f"RerunRecorder {name} must be >= 1, got {v!r}")
        self.images, self.frame_source = images, frame_source
        self.image_every, self.chunk_ticks = image_every, chunk_ticks
        self.trail_every, self.trail_ticks = trail_every, trail_ticks
        self.path: Path | None = None
        self._rec: rr.RecordingStream | None = None

    # -- the Recorder protocol --------------------------------------------------------------
    def start(self, episode: Watched, folder: Folder) -> None:
        """Open the recording, send the blueprint and the static scene, subscribe to the trace."""
        view = episode.view()
        scene, self._sample = view.scene(), view.sampler()
        self.path = Path(folder.file("recording.rrd"))
        cfg, name = episode.config, episode.body_name
        self._rec = rec = rr.RecordingStream(APPLICATION_ID, recording_id=recording_id(cfg, name))
        rec.save(self.path, default_blueprint=blueprint(scene, self.images))
        rec.send_recording_name(f"{name} pet, seed {cfg['seed']}")
        self._trail_z = scene.trail_z
        self._thresholds = threshold_levels(episode)
        self._col = {c: i for i, c in enumerate(episode.table.columns)}
        self._needs = tuple(episode.needs)
        self._processes = tuple((p.name, p.need) for p in episode.library.processes)
        self._body_series = [c for c in scene.series if c in self._col]
        self._rows: list[tuple[Any, ...]] = []  # rows not sent yet
        self._last: tuple[Any, ...] | None = None
        self._first: tuple[int, float] | None = None
        self._poses: list[list[float]] = []
        self._frames: list[tuple[int, float, bytes]] = []
        self._events: list[dict[str, Any]] = []
        self._tail = np.zeros((0, 3), np.float32)
        self._last_step: str | None = None
        self._log_static(rec, scene)
        episode.trace.subscribe(self._on_event)

    def on_tick(self, episode: Watched) -> None:
        """Buffer this tick's poses (and camera frame); send a chunk every ``chunk_ticks``."""
        self._poses.append(self._sample())
        row = self._last = episode.table.rows[-1]
        self._rows.append(row)
        tick = row[self._col["tick"]]
        if self.images and tick % self.image_every == 0:
            frame = self.frame_source()  # type: ignore[misc]
            if frame is not None:
                self._frames.append((tick, row[self._col["time"]], _jpeg(frame)))
        if len(self._rows) >= self.chunk_ticks:
            self._send(self._stream)

    def finish(self, episode: Watched) -> None:
        """Send what is buffered and the thresholds, flush, and close the file (with its footer)."""
        rec, last = self._stream, self._last
        self._send(rec, final=True)
        if self._first is not None and last is not None:  # thresholds: first to last tick
            ticks = np.array([self._first[0], last[self._col["tick"]]])
            times = np.array([self._first[1], last[self._col["time"]]], np.float64)
            for name, (_, level) in self._thresholds.items():
                rec.send_columns(f"needs/thresholds/{name}", _index(ticks, times),
                                 rr.Scalars.columns(scalars=np.full(2, level)))
        self._rec = None
        assert self.path is not None
        enabled = rr.is_enabled(rec)  # RERUN=off: rerun writes nothing, by the user's wish
        failure = _close(rec, FLUSH_SECONDS, self.path)
        if failure is None and enabled and not _complete(self.path):
            failure = "the file ends before its footer"  # rerun may lose a failed write silently
        if failure is not None:
            raise _write_error(self.path, failure)

    def abort(self) -> None:
        """Close the stream and remove the partial file."""
        if self._rec is not None:
            _close(self._rec, ABORT_FLUSH_SECONDS)
            self._rec = None
        if self.path is not None:
            with contextlib.suppress(OSError):  # an abandoned stream keeps the file open:
                os.truncate(self.path, 0)  # free its space now, not at the process's exit
            self.path.unlink(missing_ok=True)

    # -- internals --------------------------------------------------------------------------
    @property
    def _stream(self) -> rr.RecordingStream:
        if self._rec is None:
            raise RuntimeError("RerunRecorder is not recording: call start() first")
        return self._rec

    def _on_event(self, event: dict[str, Any]) -> None:
        if self._rec is not None and event["kind"] in EVENT_LEVELS:
            self._events.append(event)

    def _log_static(self, rec: rr.RecordingStream, scene: Scene) -> None:
        def log(path: str, *parts: Any) -> None:
            rec.log(path, *parts, static=True)

        log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP)
        for name, boxes, colour in (("floor", scene.floor, (205, 200, 190)),
                                    ("walls", scene.walls, (120, 120, 130)),
                                    ("obstacles", scene.obstacles, (90, 90, 105)),
                                    ("skirting", scene.skirting, (158, 145, 128)),
                                    ("food", scene.food, (123, 44, 191))):
            if len(boxes):
                log(f"world/room/{name}", rr.Boxes3D(centers=boxes.centers, colors=colour,
                                                     half_sizes=boxes.half_sizes, fill_mode=SOLID))
        if len(scene.coves):
            log("world/room/coves", rr.Mesh3D(vertex_positions=scene.coves,
                                              albedo_factor=(158, 145, 128)))
        if len(scene.docks):
            log("world/room/docks", rr.Cylinders3D(
                centers=scene.docks, radii=scene.dock_radius, lengths=0.004, fill_mode=SOLID,
                colors=(60, 170, 90, 160), labels=[f"dock {i}" for i in range(len(scene.docks))]))
        log("world/pet/body", rr.Ellipsoids3D(centers=[scene.pet_center], colors=(242, 166, 51),
                                              half_sizes=[scene.pet_half_size], fill_mode=SOLID))
        log("world/pet/heading", rr.Arrows3D(origins=[scene.arrow_origin], colors=(30, 30, 30),
                                             vectors=[scene.arrow_vector]))
        r = scene.ball_radius
        log("world/ball/shape", rr.Ellipsoids3D(half_sizes=[(r, r, r)], colors=(214, 40, 40),
                                                fill_mode=FillMode.MajorWireframe))
        for need in self._needs:
            log(f"needs/{need}", rr.SeriesLines(colors=need_colour(need), names=need, widths=2.0))
        for process, need in self._processes:
            log(f"processes/{process}", rr.SeriesLines(
                colors=need_colour(need), names=f"{process} process",
                interpolation_mode=InterpolationMode.StepAfter))
        for name, (need, _) in self._thresholds.items():
            colour = need_colour(need)
            log(f"needs/thresholds/{name}", rr.SeriesLines(colors=colour, names=name, widths=0.75))
        for name in self._body_series:
            log(f"body/{name}", rr.SeriesLines(names=name))

    def _send(self, rec: rr.RecordingStream, final: bool = False) -> None:
        """Send the buffered rows with their poses, frames and events as columns."""
        chunk, c = self._rows, self._col
        self._rows = []
        if chunk:
            cols = list(zip(*chunk, strict=True))
            ticks = np.asarray(cols[c["tick"]], np.int64)
            times = np.asarray(cols[c["time"]], np.float64)
            idx = _index(ticks, times)
            if self._first is None:
                self._first = (int(ticks[0]), float(times[0]))

            def scalars(entity: str, column: str) -> None:
                values = np.asarray(cols[c[column]], np.float64)
                rec.send_columns(entity, idx, rr.Scalars.columns(scalars=values))

            for need in self._needs:
                scalars(f"needs/{need}", need)
            for process, _ in self._processes:
                scalars(f"processes/{process}", f"{process}_active")
            for name in self._body_series:
                scalars(f"body/{name}", name)
            pet_xyz, pet_q, ball_xyz, ball_q = split_poses(self._poses[:len(chunk)])
            del self._poses[:len(chunk)]
            rec.send_columns("world/pet", idx,
                             rr.Transform3D.columns(translation=pet_xyz, quaternion=pet_q))
            rec.send_columns("world/ball", idx,
                             rr.Transform3D.columns(translation=ball_xyz, quaternion=ball_q))
            self._send_trail(rec, ticks, times, pet_xyz, final)
            self._send_steps(rec, ticks, times, cols[c["step"]])
        if self._events and self._last is not None:  # agent.close()'s come after the last row
            ref = chunk or [self._last]
            self._send_events(rec, np.array([r[c["tick"]] for r in ref], np.int64),
                              np.array([r[c["time"]] for r in ref], np.float64))
        if self._frames:
            f_ticks, f_times, blobs = zip(*self._frames, strict=True)
            rec.send_columns("camera/image", _index(np.asarray(f_ticks), np.asarray(f_times)),
                             rr.EncodedImage.columns(blob=list(blobs),
                                                     media_type=["image/jpeg"] * len(blobs)))
            self._frames.clear()

    def _send_trail(self, rec: rr.RecordingStream, ticks: np.ndarray, times: np.ndarray,
                    xyz: np.ndarray, final: bool) -> None:
        """The last ``trail_ticks`` positions, every ``trail_every`` ticks and at the last tick.

        Every strip has ``trail_ticks`` points (the start repeats the first position), so the
        strips go to rerun as one (n, trail_ticks, 3) array, its fast path.
        """
        new = np.column_stack((xyz[:, :2], np.full(len(xyz), self._trail_z))).astype(np.float32)
        if not len(self._tail):
            self._tail = np.repeat(new[:1], self.trail_ticks - 1, axis=0)
        path = np.concatenate((self._tail, new))
        at = np.flatnonzero(ticks % self.trail_every == 0)
        if final and (not len(at) or at[-1] != len(ticks) - 1):
            at = np.append(at, len(ticks) - 1)
        if len(at):
            ends = at + len(self._tail) + 1
            strips = path[ends[:, None] + np.arange(-self.trail_ticks, 0)]
            rec.send_columns("world/trail", _index(ticks[at], times[at]),
                             rr.LineStrips3D.columns(strips=strips))
        self._tail = path[-(self.trail_ticks - 1):] if self.trail_ticks > 1 else path[:0]

    def _send_steps(self, rec: rr.RecordingStream, ticks: np.ndarray, times: np.ndarray,
                    steps: tuple[str, ...]) -> None:
        """The active step path at each tick where it changed."""
        at, text, last = [], [], self._last_step
        for i, s in enumerate(steps):
            if s != last:
                at.append(i)
                text.append(s or "(no active process)")
                last = s
        self._last_step = last
        if at:
            rec.send_columns("log/steps", _index(ticks[at], times[at]),
                             rr.TextLog.columns(text=text, level=[L.INFO] * len(at)))

    def _send_events(self, rec: rr.RecordingStream, ticks: np.ndarray, times: np.ndarray) -> None:
        """Buffered conflicts, adaptations and process switches, at their tick's sim time."""
        ev_ticks = np.array([e["tick"] for e in self._events], np.int64)
        i = np.clip(np.searchsorted(ticks, ev_ticks), 0, len(ticks) - 1)
        rec.send_columns("log/events", _index(ev_ticks, times[i]),
                         rr.TextLog.columns(text=[event_text(e) for e in self._events],
                                            level=[EVENT_LEVELS[e["kind"]] for e in self._events]))
        self._events.clear()


def _close(rec: rr.RecordingStream, timeout: float, path: Path | None = None) -> str | None:
    """Flushes and closes a recording stream; returns why rerun could not write it, or None.

    The flush is waited for in slices of :data:`FLUSH_SLICE_SECONDS`. After a slice in which
    ``path`` did not grow, the wait ends at once when the file system says why a write fails
    (a full disk, the file size limit: rerun's writer has failed, and its flush never returns;
    waiting out ``timeout`` twice made a full disk take 20 s to report), else once ``timeout``
    has passed without growth (a slow disk is waited for). When rerun's file writer has failed,
    whatever flushes the stream again waits for good (rerun 0.41): ``disconnect``, the stream's
    destructor and rerun's exit hook, which also ignore signals. Such a stream is abandoned:
    kept alive, and rerun's exit hook removed, which leaves a user's own recordings in this
    process to be closed by the user.
    """
    size, still = _size(path), 0.0
    wait = min(FLUSH_SLICE_SECONDS, timeout)
    while True:
        try:
            rec.flush(timeout_sec=wait)
            break
        except Exception as exc:  # noqa: BLE001 - rerun raises RuntimeError, its text says why
            now = _size(path)
            if now > size:
                size, still = now, 0.0
                continue
            still += wait
            if still >= timeout or (path is not None and write_failure(path) is not None):
                ctypes.pythonapi.Py_IncRef(ctypes.py_object(rec))
                rr.unregister_shutdown()
                return str(exc)
    rec.disconnect()
    return None


def _size(path: Path | None) -> int:
    try:
        return path.stat().st_size if path is not None else 0
    except OSError:
        return 0


def _complete(path: Path) -> bool:
    """Whether the rrd file at ``path`` ends with its footer (rerun wrote all of it)."""
    try:
        with path.open("rb") as f:
            f.seek(-(len(RRD_FOOTER_MAGIC) + 4), os.SEEK_END)
            return f.read(len(RRD_FOOTER_MAGIC)) == RRD_FOOTER_MAGIC
    except OSError:
        return False


def _write_error(path: Path, failure: str) -> OSError:
    """The OSError behind rerun's failing to write ``path`` (its message names no errno)."""
    code = write_failure(path) or errno.EIO
    return OSError(code, f"{os.strerror(code)} (rerun: {failure})", path.name)


def _index(ticks: np.ndarray, times: np.ndarray) -> list[rr.TimeColumn]:
    return [rr.TimeColumn("tick", sequence=ticks), rr.TimeColumn("sim_time", duration=times)]


def _jpeg(frame: np.ndarray, quality: int = 85) -> bytes:
    """A camera frame (HxWx3 uint8) as JPEG bytes."""
    from PIL import Image

    buf = io.BytesIO()
    image = Image.fromarray(np.ascontiguousarray(frame, dtype=np.uint8))
    image.save(buf, format="JPEG", quality=quality)
    return buf.getvalue()
