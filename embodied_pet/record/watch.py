"""What a recorder watches: the episode as it runs, and the folder its files go to.

The runner's ``Episode`` is one :class:`Watched`; a recorder (video, rerun) is a
:class:`Recorder`, writing into a run folder's staging area (a ``Folder``). Protocols, so that
recorders know the episode only by what they read.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Protocol

from embodied_pet.bodies.contract import Body, BodyView, Folder
from embodied_pet.core.agent import Agent
from embodied_pet.core.library import StepLibrary
from embodied_pet.core.trace import Trace


class Rows(Protocol):
    """The episode table as the recorders read it: its columns and its recent rows."""

    @property
    def columns(self) -> tuple[str, ...]: ...
    @property
    def rows(self) -> Sequence[tuple[Any, ...]]: ...


class Watched(Protocol):
    """An episode as it runs: its configuration, library, body, agent, trace and table."""

    @property
    def config(self) -> dict[str, Any]: ...
    @property
    def library(self) -> StepLibrary: ...
    @property
    def body(self) -> Body: ...
    @property
    def agent(self) -> Agent: ...
    @property
    def trace(self) -> Trace: ...
    @property
    def table(self) -> Rows: ...
    @property
    def body_name(self) -> str:
        """The body's name (its kind's)."""
        ...
    @property
    def needs(self) -> tuple[str, ...]: ...
    @property
    def thresholds(self) -> dict[str, Sequence[float]]: ...

    def view(self) -> BodyView:
        """What draws the body.

        Raises:
            ConfigError: the body has no view (it cannot be filmed or recorded).
        """
        ...


class Recorder(Protocol):
    """Something that watches an episode: video, rerun. Files go into the run folder."""

    def start(self, episode: Watched, folder: Folder) -> None: ...
    def on_tick(self, episode: Watched) -> None: ...
    def finish(self, episode: Watched) -> None: ...
    def abort(self) -> None: ...
