"""What a run records: video, the rerun recording and how frames are drawn, validated."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from embodied_pet.bodies.contract import QUALITIES
from embodied_pet.config.checks import flag, integer, number
from embodied_pet.errors import ConfigError, check_one_of
from embodied_pet.gl import BACKENDS

MAX_VIDEO_TICKS = 10_000_000
MAX_FPS = 240
MIN_FPS = 1
MIN_SPEED, MAX_SPEED = 0.05, 1000.0
"""Playback speeds (simulated seconds per video second) a video may have."""
MIN_SIZE = (320, 240)
MAX_SIZE = (1920, 1080)
GL_BACKENDS = BACKENDS


@dataclass(frozen=True)
class RecordSettings:
    """The ``record`` section of a run configuration.

    Attributes:
        video: render ``video.mp4``.
        camera: the body's camera; None: its first (the MuJoCo pet: overview).
        size: (width, height), multiples of 16.
        fps: video frame rate.
        video_every: without a speed, a frame every this many ticks.
        speed: simulated seconds per video second (frames at their simulated times), or None.
        video_ticks: (A, B): record only the ticks A <= t < B, or None.
        quality: render preset (``fast``, ``balanced``, ``high``).
        rerun: write ``recording.rrd``.
        rerun_images: log the video's frames to the recording too.
        gl: the off-screen GL backend (``egl``, ``osmesa``), or None for the first that works.
        figures: draw ``fig4_needs.png`` and ``fig5_occurrences.png`` (the episode's data is
            written either way; without them a short headless run skips matplotlib).
    """

    video: bool = True
    camera: str | None = None
    size: tuple[int, int] = (640, 480)
    fps: float = 30
    video_every: int = 1
    speed: float | None = 20.0
    video_ticks: tuple[int, int] | None = None
    quality: str = "fast"
    rerun: bool = True
    rerun_images: bool = False
    gl: str | None = None
    figures: bool = True

    def __post_init__(self) -> None:
        for key in ("video", "rerun", "rerun_images", "figures"):
            flag(getattr(self, key), f"record.{key}")
        if self.camera is not None and not isinstance(self.camera, str):
            raise ConfigError(f"record.camera must be a camera's name or null, got {self.camera!r}")
        check_one_of("record.quality", self.quality, QUALITIES)
        check_one_of("record.gl", self.gl, (*GL_BACKENDS, None))
        size = self.size
        ok = (isinstance(size, (list, tuple)) and len(size) == 2
              and all(isinstance(v, int) and not isinstance(v, bool) and v > 0 for v in size))
        if not ok or size[0] % 16 or size[1] % 16:
            raise ConfigError(
                f"record.size must be WIDTHxHEIGHT with both multiples of 16 (H.264, yuv420p), "
                f"e.g. 640x480 or 1280x720; got {list(size) if ok else size!r}")
        if not (MIN_SIZE[0] <= size[0] <= MAX_SIZE[0] and MIN_SIZE[1] <= size[1] <= MAX_SIZE[1]):
            raise ConfigError(
                f"record.size must be between {MIN_SIZE[0]}x{MIN_SIZE[1]} and {MAX_SIZE[0]}x"
                f"{MAX_SIZE[1]} (the scene's off-screen buffer); got {size[0]}x{size[1]}")
        if self.rerun_images and not self.video:
            raise ConfigError("record.rerun_images needs record.video: the images are the "
                              "video's frames (drop --no-video or --rerun-images)")
        number(self.fps, "record.fps", MIN_FPS, MAX_FPS)
        integer(self.video_every, "record.video_every", 1, MAX_VIDEO_TICKS)
        number(self.speed, "record.speed", MIN_SPEED, MAX_SPEED, allow_none=True)
        stretch = self.video_ticks
        if stretch is not None:
            ok = (isinstance(stretch, (list, tuple)) and len(stretch) == 2
                  and all(isinstance(v, int) and not isinstance(v, bool) for v in stretch)
                  and 0 <= stretch[0] < stretch[1] <= MAX_VIDEO_TICKS)
            if not ok:
                shown = list(stretch) if isinstance(stretch, tuple) else stretch
                raise ConfigError(f"record.video_ticks must be [A, B] with 0 <= A < B (the "
                                  f"ticks A <= t < B), e.g. 40:60; got {shown!r}")

    def to_dict(self) -> dict[str, Any]:
        """The JSON form (lists for the pairs)."""
        out = dataclasses.asdict(self)
        out["size"] = list(self.size)
        out["video_ticks"] = list(self.video_ticks) if self.video_ticks is not None else None
        return out

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> RecordSettings:
        """Settings from the ``record`` section; unknown fields raise ConfigError naming the
        valid ones."""
        if not isinstance(data, Mapping):
            raise ConfigError(f"config field 'record' must be an object, got {data!r}")
        known = [f.name for f in dataclasses.fields(cls)]
        unknown = sorted(set(data) - set(known))
        if unknown:
            raise ConfigError(f"unknown record fields {unknown}; valid fields: {sorted(known)}")
        values = dict(data)
        for pair in ("size", "video_ticks"):
            if isinstance(values.get(pair), list):
                values[pair] = tuple(values[pair])
        return cls(**values)
