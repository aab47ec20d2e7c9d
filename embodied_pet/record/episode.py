"""The episode table (one row per tick) and the run folder, whose files appear only when complete."""

from __future__ import annotations

import csv
import io
import json
import os
import shutil
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any, Self

from embodied_pet.errors import ConfigError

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
    """Rows of an episode, kept in memory and written as CSV at the end.

    Args:
        columns: the column names (see :func:`columns`).
    """

    def __init__(self, columns: Sequence[str]) -> None:
        self.columns = tuple(columns)
        self.rows: list[tuple[Any, ...]] = []

    def append(self, row: tuple[Any, ...]) -> None:
        self.rows.append(row)

    def column(self, name: str) -> list[Any]:
        """All values of one column."""
        i = self.columns.index(name)
        return [r[i] for r in self.rows]

    def to_csv(self) -> str:
        buf = io.StringIO()
        writer = csv.writer(buf, lineterminator="\n")
        writer.writerow(self.columns)
        for row in self.rows:
            writer.writerow([_cell(v) for v in row])
        return buf.getvalue()


MARKER = ".embodied-pet-run"
"""A file in every run folder: only a folder that holds it (or an empty one) may be replaced."""


class RunFolder:
    """Builds a run's files in a hidden temporary folder beside ``path``, then swaps it in.

    Use as a context manager: on an exception nothing reaches ``path`` (an earlier run there is
    left as it was) and the temporary folder is removed; on success the temporary folder is
    renamed to ``path``, replacing an earlier run's folder whole, so the folder holds exactly this
    run's files. A folder that is neither empty nor an earlier run is never replaced.

    Raises:
        ConfigError: ``path`` is a file, or a folder that does not hold a run.
    """

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path).resolve()
        self.tmp: Path | None = None

    def __enter__(self) -> Self:
        p = self.path
        if p.exists() and not p.is_dir():
            raise ConfigError(f"run folder {str(p)!r} is a file; choose another --out")
        if p.is_dir() and any(p.iterdir()) and not (p / MARKER).exists():
            raise ConfigError(f"run folder {str(p)!r} exists and does not hold an earlier run "
                              "(it would be replaced); choose an empty or new --out")
        parent = p.parent
        parent.mkdir(parents=True, exist_ok=True)
        self.tmp = Path(tempfile.mkdtemp(prefix=f".{self.path.name}.", suffix=".tmp", dir=parent))
        return self

    def file(self, name: str) -> Path:
        """Path of a file in the temporary folder (where writers put it)."""
        assert self.tmp is not None, "use RunFolder as a context manager"
        return self.tmp / name

    def write_text(self, name: str, text: str) -> Path:
        path = self.file(name)
        path.write_text(text)
        return path

    def write_json(self, name: str, data: Any) -> Path:
        return self.write_text(name, json.dumps(data, indent=2, sort_keys=True) + "\n")

    def write_jsonl(self, name: str, records: Sequence[dict[str, Any]]) -> Path:
        return self.write_text(name, "".join(json.dumps(r) + "\n" for r in records))

    def __exit__(self, exc_type: object, exc: object, tb: object) -> None:
        assert self.tmp is not None
        if exc_type is not None:
            shutil.rmtree(self.tmp, ignore_errors=True)
            return
        self.tmp.chmod(0o755)
        (self.tmp / MARKER).write_text("a run folder of embodied-pet; it is replaced whole by "
                                       "the next run written here\n")
        old = None
        try:
            if self.path.exists():
                old = Path(tempfile.mkdtemp(prefix=f".{self.path.name}.", suffix=".old",
                                            dir=self.path.parent))
                os.replace(self.path, old / self.path.name)
            os.replace(self.tmp, self.path)
        except OSError:
            if old is not None and not self.path.exists():
                os.replace(old / self.path.name, self.path)  # put the earlier run back
            shutil.rmtree(self.tmp, ignore_errors=True)
            raise
        finally:
            if old is not None:
                shutil.rmtree(old, ignore_errors=True)
