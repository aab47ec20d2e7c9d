"""When a video's frames fall: at true simulated times (a playback speed), or once every few ticks.

With a ``speed`` (simulated seconds per video second; 1 is real time) frame ``k`` shows the
simulated time ``T0 + k * speed / fps``, ``T0`` the start of the first tick recorded: a MuJoCo
body renders it at the first control period that reaches that time (inside the tick), the grid
body draws its pet that far along its move. Without one, a frame follows every ``every``-th
tick (a time-lapse of ``fps * every`` ticks a video second). ``ticks`` (A, B) records only the
ticks A <= t < B.
"""

from __future__ import annotations

import math


class FrameClock:
    """Says which frames are due, as the simulation advances.

    Args:
        fps: video frames per second.
        every: without a speed, a frame after every ``every``-th tick.
        speed: simulated seconds per video second, or None.
        ticks: (A, B): only ticks A <= t < B are recorded; None: all.

    Raises:
        ValueError: a speed or fps that is not a number > 0, a stretch that is empty.
    """

    def __init__(self, fps: float, every: int = 1, speed: float | None = None,
                 ticks: tuple[int, int] | None = None) -> None:
        if not (isinstance(fps, (int, float)) and fps > 0):
            raise ValueError(f"video fps must be a number > 0, got {fps!r}")
        if speed is not None and not (isinstance(speed, (int, float)) and math.isfinite(speed)
                                      and speed > 0):
            raise ValueError(f"video speed must be a number > 0 (simulated s per video s), "
                             f"got {speed!r}")
        if ticks is not None and not (0 <= ticks[0] < ticks[1]):
            raise ValueError(f"video ticks {ticks[0]}:{ticks[1]} is empty; give A:B with A < B")
        self.fps, self.every, self.speed, self.ticks = fps, every, speed, ticks
        self.step = speed / fps if speed is not None else 0.0  # simulated s between frames
        self._start: float | None = None  # T0
        self._next = 0  # index of the next frame

    def records(self, tick: int) -> bool:
        """Whether ``tick`` lies in the recorded stretch."""
        return self.ticks is None or self.ticks[0] <= tick < self.ticks[1]

    def due(self, tick: int, start: float, now: float, length: float) -> list[float]:
        """The frames due by simulated time ``now`` inside ``tick`` (which began at ``start``
        and lasts ``length`` s), each as how far into the tick it lies, in [0, 1]; call as the
        tick advances (without a speed: once, at its end) and each frame is given once."""
        if not self.records(tick):
            return []
        if self.speed is None:
            first = self.ticks[0] if self.ticks is not None else 0
            return [1.0] if (tick - first) % self.every == 0 else []  # called at the tick's end
        if self._start is None:
            self._start = start
        end = start + length
        out: list[float] = []
        while True:
            t = self._start + self._next * self.step
            if t > now + 1e-9 or t >= end - 1e-9:  # the frame at the tick's end is the next's
                return out
            out.append(min(1.0, max(0.0, (t - start) / length)))
            self._next += 1

    def frames(self, ticks: int, length: float) -> int:
        """How many frames an episode of ``ticks`` ticks of ``length`` s gives."""
        a, b = self.ticks if self.ticks is not None else (0, ticks)
        n = max(0, min(b, ticks) - a)
        if self.speed is None:
            return -(-n // self.every)
        return round(n * length / self.step)

    def ticks_per_video_second(self, length: float) -> float:
        """Ticks one second of video spans (for how long the overlay holds an explanation)."""
        return self.speed / length if self.speed is not None else self.fps * self.every
