"""A run's figures drawn in a forked process that imports matplotlib while the episode runs.

Importing matplotlib and drawing Fig. 4 and Fig. 5 take about 0.9 s, more than a short headless
episode itself. ``embodied-pet run`` starts a :class:`FigureProcess` before it builds the
episode: the child imports the plotting on the other core while the parent compiles the model
and steps it, then draws the figures it is sent and answers with the outcome. The parent waits
for the answer before the run folder is renamed into place, so the folder holds its figures
whole or the run fails as it would have with the figures drawn in-process (a full disk is an
``OSError`` naming the file, a bug in the drawing is an error that carries its traceback).

The child ignores the terminal's stop signals (the parent handles them). When the run ends early
the parent sends it SIGTERM: it kills the helpers it forked, waits for them (no orphan, no
zombie) and exits. It ends by itself when the parent does (its end of the pipe closes). Where
``fork`` is not available, or another thread already runs (a fork copies only the calling
thread), the figures are drawn in-process.
"""

from __future__ import annotations

import contextlib
import functools
import multiprocessing
import signal
from collections.abc import Callable, Sequence
from multiprocessing.connection import Connection
from multiprocessing.process import BaseProcess
from pathlib import Path
from types import TracebackType
from typing import NamedTuple, Self

from embodied_pet.side_by_side import can_fork, forked, outcome, own_signals, result, side_by_side


class FigureJob(NamedTuple):
    """What Fig. 4 and Fig. 5 of one episode are drawn from: plain data a pipe carries.

    Attributes:
        episode: the run's ``episode.csv``.
        processes: (process, need, consummatory activity) of each process, in the table's order.
        cell: the grid of Fig. 5's places, the body's cell size.
        thresholds: each need's hysteresis thresholds (Fig. 4's dashed lines).
        food, extent, walls: Fig. 5's docks, (xmin, xmax, ymin, ymax) and obstacle rectangles.
        fig4, fig5: the figures' files.
        body, seed: the body's name and the run's seed (in the titles).
    """

    episode: Path
    processes: Sequence[tuple[str, str, str]]
    cell: float
    thresholds: dict[str, list[float]]
    food: Sequence[tuple[float, float]]
    extent: tuple[float, float, float, float]
    walls: Sequence[tuple[float, float, float, float]]
    fig4: Path
    fig5: Path
    body: str
    seed: int


def draw(job: FigureJob) -> None:
    """Draw both figures here, in this process."""
    for piece in pieces(job):
        piece()


def pieces(job: FigureJob) -> list[Callable[[], None]]:
    """The figures to draw, each on its own, from ``job``'s episode read once (the figure
    process draws them side by side: :func:`~embodied_pet.side_by_side.side_by_side`, whose
    forked helpers share the series read here and matplotlib already imported)."""
    from embodied_pet.runner.figures import fig4_needs, fig5_occurrences, fig5_title, read_episode

    series, counts = read_episode(job.episode, job.processes, job.cell)
    title = f"Needs and process triggers ({job.body} pet, seed {job.seed})"
    return [functools.partial(fig4_needs, series, job.thresholds, job.fig4, title=title,
                              processes=job.processes),
            functools.partial(fig5_occurrences, counts, job.food, job.extent, job.fig5,
                              walls=job.walls, title=fig5_title(job.processes, job.body),
                              processes=job.processes)]


END_SECONDS = 2.0
"""How long ``close`` waits for the figure process to end its helpers before it kills it."""


class FigureProcess:
    """Draws figures in a child forked now, importing matplotlib at once (a context manager:
    leaving it ends the child). :meth:`draw` sends a job and waits for its outcome.

    Args:
        start: fork the child (False: a run that draws no figures; ``draw`` then draws here).
    """

    def __init__(self, start: bool = True) -> None:
        self._proc: BaseProcess | None = None
        self._conn: Connection | None = None
        if not (start and can_fork()):
            return
        ours, theirs = multiprocessing.get_context("fork").Pipe()
        self._conn = ours
        try:
            forked(_serve, (theirs, ours), name="embodied-pet-figures", daemon=False,
                   started=self._started)
        except BaseException:  # a stop signal as the fork ends: the child ends too
            self.close()
            raise
        finally:
            theirs.close()
        if self._proc is None:  # no process to be had: draw in-process
            self.close()

    def _started(self, proc: BaseProcess) -> None:
        self._proc = proc

    def draw(self, job: FigureJob) -> None:
        """Draw ``job``'s figures in the child (here without one, or if it died: killed for
        memory, say); raise what drawing raised: an ``OSError`` as itself, anything else as a
        :class:`~embodied_pet.side_by_side.PieceFailed` with the child's traceback."""
        if self._conn is None or self._proc is None:
            draw(job)
            return
        try:
            self._conn.send(job)
            answer = self._conn.recv()
        except (EOFError, OSError):  # the child is gone: its figures are drawn here
            self.close()
            draw(job)
            return
        self._proc.join(END_SECONDS)  # it is ending: not a SIGTERM in its exit
        self.close()
        result(answer)

    def close(self) -> None:
        """End the child (at once if it is still drawing) and free the pipe."""
        if self._conn is not None:
            self._conn.close()
            self._conn = None
        if self._proc is not None:
            if self._proc.is_alive():  # SIGTERM: it kills its helpers, waits for them, exits
                self._proc.terminate()
                self._proc.join(END_SECONDS)
                if self._proc.is_alive():
                    self._proc.kill()
            self._proc.join()
            self._proc.close()
            self._proc = None

    def __enter__(self) -> Self:
        return self

    def __exit__(self, kind: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()


def _serve(conn: Connection, parents: Connection) -> None:
    """The child: stop signals ignored but the parent's SIGTERM, matplotlib imported, one job
    drawn (its figures side by side) and answered."""
    own_signals({signal.SIGTERM: _terminated})
    parents.close()  # the parent's end: when the parent ends, recv sees the end of the pipe
    # The parent's SIGTERM waits for the import: one that cuts a compiled module's start short
    # comes back as an ImportError (pybind11 turns any error there into one), and matplotlib
    # would warn of it on the terminal ("Unable to import Axes3D"); after the import it ends
    # this process at once.
    signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGTERM})
    try:
        with contextlib.suppress(Exception):  # a failing import is reported by draw's own
            import embodied_pet.runner.figures  # noqa: F401
    finally:
        signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGTERM})
    try:
        job = conn.recv()
    except (EOFError, OSError):
        return
    answer = outcome(lambda: side_by_side(pieces(job)))
    with contextlib.suppress(OSError):
        conn.send(answer)


def _terminated(signum: int, _frame: object) -> None:
    """The parent's ``close`` while drawing: unwinding kills and waits for the helpers."""
    raise SystemExit(128 + signum)
