"""Records an episode as video.mp4: frames from the body, the HUD from the episode table, H.264.

:class:`VideoRecorder` implements the runner's Recorder protocol. The body's view gives the
frame source (the MuJoCo pet: a camera through ``mujoco.Renderer``; the grid pet: its room
drawn with numpy); the recorder draws the HUD from the latest table row and hands the frame to a :class:`~embodied_pet.record.video.VideoWriter`, whose
encoder thread works while the next ticks are simulated and rendered. The video appears in the
run folder only when the run succeeds.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from embodied_pet.bodies.contract import QUALITIES, Folder, FrameSource
from embodied_pet.colours import activity_colours
from embodied_pet.errors import check_one_of
from embodied_pet.record.explain import HOLD_SECONDS, Explainer
from embodied_pet.record.frame_clock import FrameClock
from embodied_pet.record.hud import HudState, draw_hud, layout
from embodied_pet.record.video import VideoWriter, check_encoder, check_size
from embodied_pet.record.watch import Watched

VIDEO_NAME = "video.mp4"
POSTER_NAME = "poster.png"
"""The video's poster frame (the frame half-way through), beside it."""


def hud_state(episode: Watched, thresholds: Mapping[str, Sequence[float]] | None = None,
              explainer: Explainer | None = None, chain: bool = False,
              tick: int | None = None) -> HudState:
    """The HUD's content from the episode as it is now (after a tick, or inside one).

    Args:
        episode: the episode (the runner's).
        thresholds: ``episode.thresholds``, when the caller has it at hand.
        explainer: says why (the latest conflict and adaptation) and which thresholds the needs
            just crossed.
        chain: show the active process's steps (all of them, the running ones bright).
        tick: the tick shown; default the last one the agent ran.

    The activity is the agent's (:meth:`~embodied_pet.core.agent.Agent.activity`), the one the
    episode table writes: resting at a dock while a rest process is active, not the body's
    ``eating``.
    """
    agent = episode.agent
    active = agent.arbiter.active_process
    process = agent.processes[active] if active else None
    tick = max(0, agent.tick_count - 1) if tick is None else tick
    return HudState(needs={n: agent.need(n) for n in episode.needs},
                    thresholds=episode.thresholds if thresholds is None else thresholds,
                    active=active, step=agent.path, tick=tick, time=episode.body.time,
                    activity=agent.activity(episode.body.activity),
                    active_need=process.need if process is not None else None,
                    why=explainer.why(tick) if explainer is not None else "",
                    crossed=explainer.crossed(tick) if explainer is not None else {},
                    chain=tuple(s.name for s in process.steps()) if chain and process else ())


class Panel:
    """One episode's picture: its body's frame (from its view) with the HUD over it.

    Args:
        episode: the episode (its first row must exist before :meth:`frame`).
        size: (width, height) of the frame.
        camera, quality: the body's camera and render preset (a body without cameras, the
            grid pet, draws itself).
        hud: draw the overlay.
        hold_ticks: how many ticks the overlay keeps explaining a conflict.
        chain: the step row lists the active process's steps (see :class:`HudState`).
    """

    def __init__(self, episode: Watched, size: tuple[int, int], camera: str = "",
                 quality: str = "fast", hud: bool = True, hold_ticks: float = 90.0,
                 chain: bool = False) -> None:
        self.episode, self.size, self.hud, self.chain = episode, size, hud, chain
        columns = episode.table.columns
        self._xy = tuple(columns.index(n) for n in ("x", "y", "activity"))
        self._thresholds = episode.thresholds
        motors = frozenset(s for s, spec in episode.library.primitives.items() if spec.motor)
        self.explainer = Explainer(episode.trace, motors, hold_ticks)
        top = layout(size, tuple(episode.needs)).height if hud else 0
        self.source: FrameSource = episode.view().frames(
            size, camera, quality, top, activity_colours(episode.library))

    def frame(self, tick: int | None = None, part: float = 1.0) -> np.ndarray:
        """The body now, with the overlay; a new (H, W, 3) uint8 array.

        Args:
            tick: the tick the frame shows (default: the last the agent ran).
            part: how far into that tick the frame lies, in [0, 1]: the grid, which moves a
                cell a tick, draws its pet that far from its last cell to its new one (a
                MuJoCo frame shows the physics as it is).
        """
        frame, state = self.picture(tick, part)
        if state is not None:
            draw_hud(frame, state)
        return frame

    def picture(self, tick: int | None = None,
                part: float = 1.0) -> tuple[np.ndarray, HudState | None]:
        """The body's frame and the overlay's content (None without a HUD), not yet drawn:
        the video writer draws it in its own thread (see :meth:`frame`)."""
        source = self.source
        recent: list[tuple[float, float, str]] = []
        if source.history:
            x, y, a = self._xy
            rows = self.episode.table.rows
            recent = [(r[x], r[y], r[a]) for r in rows[max(0, len(rows) - source.history):]]
        frame = source.render(recent, part)
        if not self.hud:
            return frame, None
        return frame, hud_state(self.episode, self._thresholds, self.explainer, self.chain, tick)

    def close(self) -> None:
        self.source.close()


class VideoRecorder:
    """Writes ``video.mp4`` (and ``poster.png``) into the run folder, with a HUD.

    Frames fall at true simulated times with a ``speed`` (inside the ticks: a MuJoCo body calls
    back at every control period, the grid pet is drawn part of the way along its move), or
    after every ``every``-th tick without one (see :class:`FrameClock`).

    Args:
        camera: the body's camera (the MuJoCo pet: overview, chase, follow); empty for a
            body without cameras.
        size: (width, height), multiples of 16.
        fps: frames per second of the video.
        every: without a speed, a frame after every ``every``-th tick.
        quality: MuJoCo render preset: fast, balanced or high.
        preset: libx264 preset; crf: libx264 constant rate factor (see VideoWriter).
        threads: x264 threads; one leaves the most of a small machine to llvmpipe.
        hud: draw the heads-up overlay.
        speed: simulated seconds per video second (1: real time), or None.
        ticks: (A, B): record only the ticks A <= t < B.

    Raises:
        ValueError: an option out of range, naming the value and the allowed ones.
    """

    def __init__(self, camera: str = "", size: tuple[int, int] = (640, 480),
                 fps: float = 30, every: int = 1, quality: str = "fast",
                 preset: str = "ultrafast", crf: int = 23, threads: int | None = 1,
                 hud: bool = True, speed: float | None = None,
                 ticks: tuple[int, int] | None = None) -> None:
        self.size = check_size(size)
        if isinstance(every, bool) or not isinstance(every, int) or every < 1:
            raise ValueError(f"video every must be an integer >= 1 (ticks per frame), got {every!r}")
        if isinstance(fps, bool) or not isinstance(fps, (int, float)) or not fps > 0:
            raise ValueError(f"video fps must be a number > 0, got {fps!r}; e.g. 30")
        check_one_of("video quality", quality, QUALITIES)
        check_encoder(preset, crf, threads)
        self.camera, self.fps, self.every, self.quality = camera, fps, every, quality
        self.preset, self.crf, self.threads, self.hud = preset, crf, threads, hud
        self.speed, self.ticks = speed, ticks
        self.clock = FrameClock(fps, every, speed, ticks)
        self.writer: VideoWriter | None = None
        self.panel: Panel | None = None
        self._episode: Watched | None = None
        self._poster: Path | None = None
        self._poster_at = 0
        self._tick_start = 0.0
        self._latest: np.ndarray | None = None
        self._periods = False  # the body calls back inside its ticks (frames at their times)

    # -- the Recorder protocol ----------------------------------------------------------------
    def start(self, episode: Watched, folder: Folder) -> None:
        """Opens the frame source for the episode's body and the writer at the run folder."""
        body = episode.body
        self.clock = FrameClock(self.fps, self.every, self.speed, self.ticks)
        length = body.tick_seconds
        hold = HOLD_SECONDS * self.clock.ticks_per_video_second(length)
        self.panel = panel = Panel(episode, self.size, self.camera, self.quality, self.hud, hold)
        try:
            self.writer = VideoWriter(folder.file(VIDEO_NAME), self.size, self.fps,
                                      preset=self.preset, crf=self.crf, threads=self.threads)
        except BaseException:
            panel.close()
            raise
        self._episode, self._latest = episode, None
        self._tick_start = body.time
        self._poster_at = self.clock.frames(episode.config["ticks"], length) // 2
        self._poster = Path(folder.file(POSTER_NAME))
        self._periods = self.speed is not None and body.watch_periods(self._on_period)

    def _on_period(self) -> None:
        """Inside a tick (MuJoCo): the frames whose simulated time the physics has reached."""
        ep = self._episode
        assert ep is not None
        body = ep.body
        tick = ep.agent.tick_count
        for _ in self.clock.due(tick, self._tick_start, body.time, body.tick_seconds):
            self._write(*self.panel.picture(tick))  # type: ignore[union-attr]

    def on_tick(self, episode: Watched) -> None:
        """After a tick: its frames (all of them for a body without control periods, the grid;
        without a speed, the tick's)."""
        body = episode.body
        tick = episode.agent.tick_count - 1
        if not self._periods:
            for part in self.clock.due(tick, self._tick_start, body.time, body.tick_seconds):
                self._write(*self.panel.picture(tick, part))  # type: ignore[union-attr]
        self._tick_start = body.time

    def _write(self, frame: np.ndarray, state: HudState | None) -> None:
        """Queue a frame; the encoder thread draws its overlay (and saves the poster)."""
        assert self.writer is not None, "start() first"
        poster = self._poster if self.writer.frames == self._poster_at else None

        def finish(image: np.ndarray) -> None:
            if state is not None:
                draw_hud(image, state)
            if poster is not None:
                write_png(image, poster)

        self.writer.write(frame, finish)
        self._latest = frame

    def finish(self, episode: Watched) -> None:
        """Finishes the video (renamed to video.mp4 in the run folder's staging area)."""
        try:
            if self.writer is not None:
                self.writer.close()
        finally:
            self._close_source()

    def abort(self) -> None:
        """Stops the encoder and deletes the partial video and the poster (idempotent)."""
        try:
            if self.writer is not None:
                self.writer.abort()
        finally:
            self._close_source()
            if self._poster is not None:
                self._poster.unlink(missing_ok=True)

    # -- helpers ------------------------------------------------------------------------------
    def latest_frame(self) -> np.ndarray | None:
        """The last frame queued for the video (its HUD drawn once the encoder reaches it);
        None before the first.

        A frame source for other recorders (rerun images): treat it as read-only, the encoder
        may still be reading it.
        """
        return self._latest

    @property
    def frames(self) -> int:
        """Frames queued so far."""
        return self.writer.frames if self.writer is not None else 0

    def _close_source(self) -> None:
        if self._episode is not None and self._periods:
            self._episode.body.watch_periods(None)
        if self.panel is not None:
            self.panel.close()
            self.panel = None


def write_png(frame: np.ndarray, path: Path) -> None:
    from PIL import Image

    Image.fromarray(frame).save(path)
