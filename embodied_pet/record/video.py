"""Writes H.264 video (libx264, yuv420p) from RGB frames, encoding in a background thread.

Files that play everywhere: the index (``moov``) comes first (``+faststart``, so a browser plays
while it downloads), the colours are converted with the BT.709 matrix and tagged as BT.709
(primaries, transfer, matrix, limited range), and a keyframe starts every second of video (a
fixed GOP with no scene-cut keyframes), so seeking is quick.

The caller renders frames and hands them to :meth:`VideoWriter.write`, which queues them (a
bounded queue, so memory stays flat when the encoder falls behind); a thread feeds them to an
ffmpeg process (imageio-ffmpeg), so simulation, rendering and encoding overlap. The file is
written under a hidden temporary name beside ``path`` and renamed to ``path`` only by
:meth:`VideoWriter.close`; :meth:`VideoWriter.abort` (or an exception inside a ``with`` block)
kills ffmpeg, waits for it to exit (no zombie outlives the writer) and deletes the partial
file, so a broken mp4 never appears at ``path``.
"""

from __future__ import annotations

import contextlib
import os
import queue
import signal
import subprocess
import threading
import time
import uuid
from collections.abc import Callable
from pathlib import Path
from types import TracebackType
from typing import Any, Self

import numpy as np

from embodied_pet.record.disk import write_failure

PRESETS = ("ultrafast", "superfast", "veryfast", "faster", "fast", "medium", "slow", "slower",
           "veryslow")
"""libx264 speed presets, fastest first."""

ENCODER_NICE = 10
"""How much lower than the renderer the encoder runs (Linux thread niceness)."""
MACRO_BLOCK = 16
"""Width and height must be multiples of this (H.264 macroblocks; no silent rescaling)."""

BT709_FILTER = ("scale=out_color_matrix=bt709:out_range=tv:flags=fast_bilinear,"
                "setparams=color_primaries=bt709:color_trc=bt709:colorspace=bt709:range=tv")
"""RGB to limited-range YUV with the BT.709 matrix, tagged so (in ffmpeg 9 a frame's own colour
properties win over the -color_* output options, so the filter sets them). The frames are not
resized, so the cheapest scaler only affects the chroma's halving: 2.6 -> 1.7 ms of CPU a
640x480 frame with x264's look-ahead off (measured with scripts/bench_render.py)."""

_STOP = object()
REAP_SECONDS = 5.0
"""How long an aborted writer waits for the killed ffmpeg to exit."""


def _ffmpeg_process(gen: Any) -> subprocess.Popen[bytes] | None:
    """The ffmpeg process behind a started imageio-ffmpeg ``write_frames`` generator, or None.

    imageio-ffmpeg kills ffmpeg on an abort but does not wait for it, which leaves a zombie
    until the Python process exits; the writer waits for it itself. The generator's frame is
    the only handle imageio-ffmpeg gives, so anything unexpected there just means no wait.
    """
    frame = getattr(gen, "gi_frame", None)
    proc = frame.f_locals.get("p") if frame is not None else None
    return proc if isinstance(proc, subprocess.Popen) else None


def _yield_cpu(tid: int) -> None:
    """Let thread ``tid`` (and what it starts) run only when the CPU is otherwise idle: Linux's
    SCHED_IDLE, else a lower priority (``ENCODER_NICE``)."""
    idle = getattr(os, "SCHED_IDLE", None)
    try:
        if idle is not None:
            os.sched_setscheduler(tid, idle, os.sched_param(0))
            return
    except OSError:
        pass
    if hasattr(os, "setpriority"):
        try:
            nice = os.getpriority(os.PRIO_PROCESS, tid) + ENCODER_NICE
            os.setpriority(os.PRIO_PROCESS, tid, min(19, nice))
        except OSError:
            pass


class _Abort(BaseException):
    """Thrown into imageio-ffmpeg's generator so that it kills ffmpeg instead of waiting."""


def check_size(size: tuple[int, int]) -> tuple[int, int]:
    """Validates a (width, height) video size: positive integers, multiples of 16.

    Returns:
        The size as a tuple of ints.

    Raises:
        ValueError: naming the size and the nearest valid one.
    """
    try:
        w, h = (int(v) for v in size)
    except (TypeError, ValueError):
        raise ValueError(f"video size must be (width, height), got {size!r}; e.g. (640, 480)") from None
    if w <= 0 or h <= 0 or w % MACRO_BLOCK or h % MACRO_BLOCK or (w, h) != tuple(size):
        near = (max(MACRO_BLOCK, round(w / MACRO_BLOCK) * MACRO_BLOCK),
                max(MACRO_BLOCK, round(h / MACRO_BLOCK) * MACRO_BLOCK))
        raise ValueError(
            f"video size {w}x{h} is not a multiple of {MACRO_BLOCK} in both dimensions (H.264 "
            f"macroblocks, and frames are never rescaled); use e.g. {near[0]}x{near[1]} "
            "(640x480 and 320x240 are valid)")
    return w, h


def check_encoder(preset: str, crf: int, threads: int | None) -> None:
    """Validates the x264 options.

    Raises:
        ValueError: an unknown preset, a crf outside [0, 51] or threads below 1.
    """
    if preset not in PRESETS:
        raise ValueError(f"x264 preset {preset!r} is unknown; use one of {', '.join(PRESETS)}")
    if isinstance(crf, bool) or not isinstance(crf, int) or not 0 <= crf <= 51:
        raise ValueError(f"x264 crf must be an integer in [0, 51], got {crf!r}; 23 is x264's default")
    if threads is not None and (isinstance(threads, bool) or not isinstance(threads, int)
                                or threads < 1):
        raise ValueError(f"x264 threads must be an integer >= 1 or None (automatic), got {threads!r}")


class VideoWriter:
    """An H.264 mp4 writer whose encoding runs in a background thread.

    Args:
        path: the mp4 to create (appears only on :meth:`close`).
        size: (width, height) in pixels, multiples of 16.
        fps: frames per second of the video.
        preset: libx264 speed preset (see :data:`PRESETS`); ultrafast leaves the most CPU to
            the renderer (640x480: ~3.5 ms CPU a frame, ~2 KB a frame at crf 23; veryfast
            ~4.5 ms, a third of the size).
        crf: libx264 constant rate factor, 0 (lossless) to 51; 23 is x264's default.
        queue_size: frames that may wait for the encoder before :meth:`write` blocks.
        threads: x264 encoder threads; None lets x264 choose (one per core and more), fewer
            leave more of a small machine to the renderer.

    Raises:
        ValueError: a size that is not a multiple of 16, fps <= 0, an unknown preset or a crf
            out of range.
    """

    def __init__(self, path: str | Path, size: tuple[int, int] = (640, 480), fps: float = 30.0,
                 preset: str = "ultrafast", crf: int = 23, queue_size: int = 8,
                 threads: int | None = None) -> None:
        import imageio_ffmpeg

        self.size = check_size(size)
        if not fps > 0:
            raise ValueError(f"video fps must be > 0, got {fps!r}; e.g. 30")
        check_encoder(preset, crf, threads)
        if queue_size < 1:
            raise ValueError(f"queue_size must be >= 1, got {queue_size!r}")
        gop = max(1, round(fps))  # a keyframe every second of video
        params = ["-preset", preset, "-crf", str(crf), "-vf", BT709_FILTER,
                  "-g", str(gop), "-keyint_min", str(gop), "-sc_threshold", "0",
                  "-x264-params", "rc-lookahead=0", "-movflags", "+faststart"]
        if threads is not None:
            params += ["-threads", str(threads)]
        self.path = Path(path)
        self.fps = fps
        self.frames = 0
        self.tmp = self.path.with_name(f".{self.path.stem}.{uuid.uuid4().hex[:8]}.partial.mp4")
        self._shape = (self.size[1], self.size[0], 3)
        self._queue: queue.Queue[Any] = queue.Queue(maxsize=queue_size)
        self._error: BaseException | None = None
        self._aborting = False
        self._closed = False
        self._ffmpeg: subprocess.Popen[bytes] | None = None
        self._gen = imageio_ffmpeg.write_frames(
            str(self.tmp), self.size, fps=fps, codec="libx264", pix_fmt_in="rgb24",
            pix_fmt_out="yuv420p", quality=None, macro_block_size=MACRO_BLOCK,
            ffmpeg_log_level="quiet", output_params=params)
        started = threading.Event()
        self._thread = threading.Thread(target=self._encode, args=(started,),
                                        name=f"video:{self.path.name}", daemon=True)
        self._thread.start()
        try:
            started.wait()
        except BaseException:  # a signal while ffmpeg starts: it must not outlive us
            self.abort()
            raise
        if self._error is not None:
            self._thread.join()
            raise self._error

    # -- the encoder thread -------------------------------------------------------------------
    def _encode(self, started: threading.Event) -> None:
        gen = self._gen
        ffmpeg_failed = False  # the error came from ffmpeg (not from a frame's ``finish``)
        try:
            # Encoding yields to rendering: ffmpeg, started from this thread, inherits its
            # scheduling, so on a busy machine it takes the cycles the renderer leaves idle.
            _yield_cpu(threading.get_native_id())
            gen.send(None)  # starts ffmpeg
            self._ffmpeg = _ffmpeg_process(gen)
        except BaseException as err:  # noqa: BLE001 - re-raised in the caller
            self._error = self._explain(err, None)
            return
        finally:
            started.set()
        while True:
            item = self._queue.get()
            if item is _STOP:
                break
            if self._error is not None or self._aborting:
                continue  # keep draining so that write() never blocks on a dead encoder
            frame, finish = item
            try:
                if finish is not None:
                    finish(frame)
            except BaseException as err:  # noqa: BLE001 - re-raised in the caller
                self._error = err
                continue
            try:
                gen.send(frame)
            except BaseException as err:  # noqa: BLE001 - re-raised in the caller
                self._error, ffmpeg_failed = err, True
        if self._aborting and self._ffmpeg is not None and self._ffmpeg.poll() is None:
            with contextlib.suppress(OSError):
                self._ffmpeg.kill()  # an abort while ffmpeg started: not yet killed
        try:
            if self._aborting or self._error is not None:
                gen.throw(_Abort())
            else:
                gen.close()  # closes ffmpeg's stdin and waits for it to finish the file
        except _Abort:
            pass
        except BaseException as err:  # noqa: BLE001
            if self._error is None:
                self._error, ffmpeg_failed = err, True
        self._reap()
        code = self._ffmpeg.returncode if self._ffmpeg is not None else None
        if self._aborting:
            return
        if self._error is None and code:  # ffmpeg failed finishing the file (its trailer)
            self._error, ffmpeg_failed = OSError(f"ffmpeg exited with code {code}"), True
        if ffmpeg_failed:
            assert self._error is not None
            self._error = self._explain(self._error, code)

    def _explain(self, err: BaseException, code: int | None) -> BaseException:
        """The error to raise for ffmpeg's failure ``err`` (``code``: its exit status).

        ffmpeg runs quiet (its lines would break the one-line error): a cause the file system
        shows, a full disk or the file size limit, is named instead of the broken pipe to
        ffmpeg; any other failure of ffmpeg becomes one line with its exit status."""
        if not isinstance(err, OSError):
            return err  # not ffmpeg's I/O: e.g. imageio-ffmpeg finding no ffmpeg
        failure = write_failure(self.tmp)
        if failure is not None:
            new = OSError(failure, os.strerror(failure), self.path.name)
        else:
            if code is not None and code < 0:
                how = f"killed by {signal.Signals(-code).name}"
            elif code is not None:
                how = f"exit status {code}"
            else:
                how = str(err).strip().splitlines()[0] if str(err).strip() else type(err).__name__
            import imageio_ffmpeg

            new = OSError(f"ffmpeg stopped encoding {self.path.name} ({how}); check that "
                          f"{imageio_ffmpeg.get_ffmpeg_exe()} runs and lists libx264 in its "
                          "-encoders, and that the machine has memory to spare")
        new.__cause__ = err
        return new

    def _reap(self) -> None:
        """Waits for a killed ffmpeg to exit, so that no zombie is left behind."""
        if self._ffmpeg is not None:
            try:
                self._ffmpeg.wait(REAP_SECONDS)
            except subprocess.TimeoutExpired:
                self._ffmpeg.kill()

    # -- the caller's side --------------------------------------------------------------------
    def write(self, frame: np.ndarray, finish: Callable[[np.ndarray], Any] | None = None) -> None:
        """Queues one (height, width, 3) uint8 RGB frame; blocks while the queue is full.

        The writer keeps a reference until the frame is encoded: do not modify it afterwards.

        Args:
            frame: the frame.
            finish: done to the frame in the encoder thread just before it is encoded (an
                overlay drawn there costs the renderer nothing).

        Raises:
            ValueError: the frame's shape or dtype does not match the video.
            RuntimeError: the writer is closed.
            Exception: whatever the encoder thread raised (ffmpeg failing, for instance).
        """
        if self._closed:
            raise RuntimeError(f"video writer for {self.path} is closed; open a new one")
        if self._error is not None:
            self._raise_error()
        if frame.shape != self._shape or frame.dtype != np.uint8:
            raise ValueError(f"video frame must be {self._shape} uint8, got {frame.shape} "
                             f"{frame.dtype}; render at the writer's size {self.size}")
        self._queue.put((np.ascontiguousarray(frame), finish))
        self.frames += 1

    def close(self) -> Path:
        """Encodes the remaining frames, finishes the file and renames it to ``path``.

        Returns:
            ``path``.

        Raises:
            Exception: whatever the encoder raised; the partial file is then deleted.
        """
        if self._closed:
            if self._error is not None:
                self._raise_error()
            return self.path
        self._closed = True
        self._queue.put(_STOP)
        self._thread.join()
        if self._error is not None:
            self._remove_tmp()
            self._raise_error()
        if self.frames == 0:
            self._remove_tmp()
            raise RuntimeError(f"no frames were written to {self.path}; an empty mp4 is invalid")
        os.replace(self.tmp, self.path)
        return self.path

    def abort(self) -> None:
        """Stops ffmpeg without finishing the file and deletes the partial file (idempotent).

        Bounded whatever ffmpeg's state: ffmpeg is killed first (SIGKILL reaches even a stopped
        process), which frees an encoder thread blocked writing to it, so the queue drains."""
        self._aborting = True
        if self._ffmpeg is not None and self._ffmpeg.poll() is None:
            with contextlib.suppress(OSError):
                self._ffmpeg.kill()
        if not self._closed:
            self._closed = True
            deadline = time.monotonic() + REAP_SECONDS
            while time.monotonic() < deadline:
                try:
                    self._queue.put(_STOP, timeout=0.1)
                    break
                except queue.Full:
                    continue
        self._thread.join(REAP_SECONDS)
        self._remove_tmp()

    def _remove_tmp(self) -> None:
        self.tmp.unlink(missing_ok=True)

    def _raise_error(self) -> None:
        if not self._closed:
            self._closed = True
            self._queue.put(_STOP)
        self._thread.join()  # the encoder thread explains the error when it ends
        self._remove_tmp()
        err = self._error
        assert err is not None
        raise err

    def __enter__(self) -> Self:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        if exc_type is None:
            self.close()
        else:
            self.abort()
