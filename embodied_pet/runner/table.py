"""The episode table: one row per tick, streamed to ``episode.csv`` as the run goes."""

from __future__ import annotations

import csv
import io
from collections.abc import Sequence
from typing import IO, Any

POSE_COLUMNS = ("x", "y", "heading_x", "heading_y", "activity", "step")
"""The columns after the needs and process states: the pose, the activity and the step path."""


def columns(needs: Sequence[str], processes: Sequence[str],
            extra: Sequence[str] = ()) -> tuple[str, ...]:
    """``tick, time``, each need, ``<process>_active`` for each process, the pose columns, then
    the body's own (the paper's pet: ``tick, time, hunger, play, hunger_active, play_active,
    x, y, ...``)."""
    return ("tick", "time", *needs, *(f"{p}_active" for p in processes), *POSE_COLUMNS, *extra)


def _cell(value: Any) -> str:
    if isinstance(value, bool):
        return "1" if value else "0"
    if isinstance(value, float):
        return f"{value:.6f}"
    return str(value)


class EpisodeTable:
    """Rows of an episode.

    Without a sink every row is kept in memory (:meth:`to_csv` writes them all). With a sink,
    each row is written to it as CSV as it comes (the sink's buffer is the only buffer) and only
    the last ``keep`` rows stay in memory, for the recorders, so memory does not grow with the
    episode. Either way the CSV text is the same.

    Args:
        columns: the column names (see :func:`columns`).
        sink: a text file to stream the CSV to (the header is written at once).
        keep: with a sink, how many recent rows :attr:`rows` holds (at least this many).
    """

    def __init__(self, columns: Sequence[str], sink: IO[str] | None = None,
                 keep: int = 1000) -> None:
        self.columns = tuple(columns)
        self.rows: list[tuple[Any, ...]] = []
        self.count = 0
        self._sink = sink
        self._keep = keep
        self._writer = csv.writer(sink, lineterminator="\n") if sink is not None else None
        if self._writer is not None:
            self._writer.writerow(self.columns)

    def append(self, row: tuple[Any, ...]) -> None:
        self.rows.append(row)
        self.count += 1
        if self._writer is not None:
            self._writer.writerow([_cell(v) for v in row])
            if len(self.rows) >= 2 * self._keep:
                del self.rows[:-self._keep]

    def column(self, name: str) -> list[Any]:
        """The values of one column in the rows kept."""
        i = self.columns.index(name)
        return [r[i] for r in self.rows]

    def to_csv(self) -> str:
        """The whole table as CSV text (only a table without a sink keeps every row)."""
        if self._sink is not None:
            raise RuntimeError("a streamed table keeps only its recent rows; read its file")
        buf = io.StringIO()
        writer = csv.writer(buf, lineterminator="\n")
        writer.writerow(self.columns)
        for row in self.rows:
            writer.writerow([_cell(v) for v in row])
        return buf.getvalue()
