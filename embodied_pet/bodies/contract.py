"""The body contract: what the runner, the recorders, ``validate`` and the envs use of a body.

A body is a plug-in, like a step library: any object that implements :class:`Body` runs the
step libraries through every command, registered as a :class:`~embodied_pet.bodies.registry.
BodyKind` (its maker, settings, rooms and view). Engine-free: nothing here imports an engine.

- :class:`Body`: the primitives (Table I), need signals, the clock, the pose and columns of the
  episode table, a description for ``config.json``, geometry for the figures, watchdogs.
- :class:`BodyView` (optional): what draws a body: frames for video and env rendering, the
  rerun scene and the poses it animates.

Writing one (``examples/disc`` is a worked example):

- Import no engine when the module is loaded (import it in ``make`` and ``view``): a command
  loads the plug-in before it chooses the off-screen GL backend, which MuJoCo fixes when it is
  first imported.
- The library names its primitives by symbol (the paper's pet: ``p1``..``p9``, Table I); bind
  them with :func:`embodied_pet.core.primitives.bind`.
- ``activity`` uses the words the library's processes declare (the paper's: ``eating``,
  ``playing``), else ``moving`` or ``idle``.
- Names the metrics read where a body has them: ``ball_x``, ``ball_y`` among the extra columns
  and ``size`` (width, height in m) in :meth:`Body.describe` give the share of ticks the toy
  lies in a corner.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol, TypedDict

import numpy as np

from embodied_pet.bodies.scene import PoseSampler, Scene
from embodied_pet.core.primitives import Primitive

Reporter = Callable[[str, dict[str, Any]], None]
"""Receives a body's own trace events (``watchdog``, ``fault``): the kind and its fields."""
RGB = tuple[int, int, int]
Recent = Sequence[tuple[float, float, str]]
"""Recent (x, y, activity) rows of the episode table, oldest first."""
QUALITIES = ("fast", "balanced", "high")
"""Render presets every view accepts, cheapest first (a body drawn without GL may ignore them)."""


@dataclass(frozen=True)
class Violation:
    """A failed watchdog check of a body.

    Attributes:
        check: what failed (the MuJoCo pet: ``warning``, ``non_finite``, ``speed``,
            ``left_room``, ``tipped_over``, ``battery_empty``).
        what: the body concerned (``pet``, ``ball``) or ``physics``.
        value: the measured value (a speed, the upright value, the charge...).
        message: the one-line explanation, with the tick and the simulated time.
        fatal: the run cannot go on, whatever the policy.
        stops: it stops the run under the ``stop`` policy.
        ends_episode: a state the episode ends in rather than an error (the pet fell over): an
            environment terminates the episode there (its other stopping violations raise).
    """

    check: str
    what: str
    value: float
    message: str
    fatal: bool = False
    stops: bool = True
    ends_episode: bool = False


class FigureGeometry(TypedDict):
    """A room for the figures: food positions, extent (x0, x1, y0, y1), the cell size of the
    occurrence map and wall rectangles (x, y, width, height), in the body's units."""

    food: list[tuple[float, float]]
    extent: tuple[float, float, float, float]
    cell: float
    walls: list[tuple[float, float, float, float]]


class Folder(Protocol):
    """Where a body writes its own files of a run (the run folder's staging area)."""

    def file(self, name: str) -> Path: ...
    def write_text(self, name: str, text: str) -> Path: ...


class Body(Protocol):
    """A body the agent drives: Table I's primitives bound to its sensors and motors.

    Attributes:
        primitives: the primitives the step libraries name, by symbol.
        need_names: the need signals the body keeps.
        extra_columns: its own columns of the episode table (values from :meth:`extras`).
        activity: what the body did in the last tick (``eating``, ``playing``, ``moving``,
            ``idle``): what the library's processes' activities are matched against.
        report: set by the runner: receives the body's own trace events, or None.
    """

    report: Reporter | None

    @property
    def primitives(self) -> Mapping[str, Primitive]: ...

    @property
    def need_names(self) -> tuple[str, ...]: ...

    @property
    def extra_columns(self) -> tuple[str, ...]: ...

    @property
    def activity(self) -> str: ...

    @property
    def time(self) -> float:
        """Simulated time, in the body's seconds."""
        ...

    @property
    def tick_seconds(self) -> float:
        """Simulated seconds per tick."""
        ...

    @property
    def physics(self) -> Any:
        """The engine's physics (a dm_control ``Physics``) for interfaces that expose it
        (dm_env's ``env.physics``), or None."""
        ...

    @property
    def violations(self) -> Sequence[Violation]:
        """The watchdog checks failing after the last tick (empty when all is well)."""
        ...

    def need(self, name: str) -> float:
        """Current value of a need signal, in [0, 1]."""
        ...

    def tick(self) -> None:
        """Advance one tick: execute initiated movement, update needs and the sensory memory.

        Raises:
            SimulationError: the simulation failed (it diverged, the body left its room...).
        """
        ...

    def pose(self) -> tuple[float, float, float, float]:
        """(x, y, heading_x, heading_y) of the body."""
        ...

    def extras(self) -> tuple[Any, ...]:
        """The values of :attr:`extra_columns` now."""
        ...

    def describe(self) -> dict[str, Any]:
        """The room and the body's parameters, for ``config.json`` (JSON-able)."""
        ...

    def figure_geometry(self) -> FigureGeometry:
        """The room for the figures and the occurrence map."""
        ...

    def watch_periods(self, watcher: Callable[[], None] | None) -> bool:
        """Call ``watcher`` at every control period inside a tick (video frames at their true
        simulated times); None stops. Returns False when the body has no such periods (then
        frames follow the ticks, the body drawn part of the way along its move)."""
        ...

    def write_artifacts(self, folder: Folder) -> None:
        """Write the body's own files of a successful run (the MuJoCo pet: ``model.xml``)."""
        ...

    def close(self) -> None:
        """Free what the body holds outside Python (GL contexts); idempotent."""
        ...


class FrameSource(Protocol):
    """Draws a body's frames: (height, width, 3) uint8 RGB arrays."""

    history: int
    """How many recent episode rows :meth:`render` wants (0: none)."""

    def render(self, recent: Recent = (), part: float = 1.0) -> np.ndarray:
        """The body now, a new array.

        Args:
            recent: the last :attr:`history` (x, y, activity) rows, oldest first.
            part: how far into the last tick the frame lies, in [0, 1] (a body that moves a
                whole cell a tick draws itself that far along; a physics shows what it is).
        """
        ...

    def close(self) -> None:
        """Free the renderer (idempotent)."""
        ...


class BodyView(Protocol):
    """What draws a body: video and env frames, and the rerun scene it animates."""

    def frames(self, size: tuple[int, int], camera: str, quality: str, top: int,
               colours: Mapping[str, RGB]) -> FrameSource:
        """A frame source of ``size`` (width, height).

        Args:
            camera: one of the kind's cameras, or empty for its first (ignored by a body
                without cameras).
            quality: a render preset (``fast``, ``balanced``, ``high``).
            top: pixel rows at the top the overlay's strip covers.
            colours: the colour of each consummatory activity (the step library's).

        Raises:
            ValueError: a size, camera or quality the body cannot draw.
            GLBackendError: the renderer cannot start.
        """
        ...

    def scene(self) -> Scene:
        """The static geometry of the room, the body and the toy, in m."""
        ...

    def sampler(self) -> PoseSampler:
        """A function giving the poses of the body and the toy now."""
        ...
