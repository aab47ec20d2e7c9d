"""Recorded measurements: ``docs/figures.json``, from which the README's measured figures are made.

Every benchmark script stores the figures it printed with ``--record``, under its own name (the
file's stem); ``scripts/readme_figures.py`` stores its own measurements the same way and writes
the README from them. The file is ``docs/figures.json``, or the file the environment variable
``EMBODIED_PET_FIGURES`` names (the tests point it at a temporary copy).
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import tempfile
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
DEFAULT = ROOT / "docs" / "figures.json"
ENV = "EMBODIED_PET_FIGURES"
HELP = "store these figures in docs/figures.json; the README's table is made from them"


def path() -> Path:
    """The figures file: ``$EMBODIED_PET_FIGURES`` if set, else ``docs/figures.json``."""
    return Path(os.environ.get(ENV) or DEFAULT)


def read() -> dict[str, Any]:
    """Every recorded measurement, by name (empty when the file does not exist)."""
    file = path()
    return json.loads(file.read_text()) if file.exists() else {}


def dumps(data: dict[str, Any]) -> str:
    """The file's one format: the names sorted, each entry's keys in the order its script gave
    them (a table's rows in the order they ran), two-space indents, a final newline."""
    return json.dumps(dict(sorted(data.items())), indent=2) + "\n"


def write_atomic(file: Path, text: str) -> None:
    """Writes ``text`` to a temporary name in ``file``'s folder, then renames it over ``file``:
    a reader sees the old file or the new one, never half of one."""
    fd, tmp = tempfile.mkstemp(dir=file.parent, prefix=f".{file.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as out:
            out.write(text)
        os.chmod(tmp, file.stat().st_mode & 0o777 if file.exists() else 0o644)
        os.replace(tmp, file)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def record(name: str, results: dict[str, Any]) -> dict[str, Any]:
    """Stores ``results`` under ``name`` with the date, the CPU count and the load average
    (1, 5, 15 minutes) at the time of recording; the file's other entries are kept as they are.
    Returns the stored entry."""
    entry = {**results, "measured_on": datetime.date.today().isoformat(),
             "cpus": os.cpu_count(), "load_average": [round(v, 2) for v in os.getloadavg()]}
    data = read()
    data[name] = json.loads(json.dumps(entry))  # as load() will give it back (tuples -> lists)
    write_atomic(path(), dumps(data))
    print(f"recorded {name!r} in {path()}")
    return data[name]  # type: ignore[no-any-return]


def how(name: str) -> str:
    """The command that records ``name``."""
    if (ROOT / "scripts" / f"{name}.py").exists():
        return f"python scripts/{name}.py --record"
    return f"python scripts/readme_figures.py --measure {name}"


def load(name: str) -> dict[str, Any]:
    """The recorded ``name``; a one-line error naming the command to run when it is missing."""
    data = read()
    if name not in data:
        raise SystemExit(f"{path()} has no {name!r} figures: run {how(name)}")
    return data[name]  # type: ignore[no-any-return]


def add_flag(parser: argparse.ArgumentParser) -> None:
    """Adds ``--record`` to a benchmark's parser."""
    parser.add_argument("--record", action="store_true", help=HELP)
