"""Importing a module ahead of its use, in a thread, while the caller does other work."""

from __future__ import annotations

import contextlib
import importlib
import threading


def preload(module: str) -> None:
    """Start importing ``module`` in a daemon thread and return at once. A failure is left to
    the import that uses the module, which reports it; that import waits for this one."""
    threading.Thread(target=_import_quietly, args=(module,), name=f"preload-{module}",
                     daemon=True).start()


def _import_quietly(module: str) -> None:
    with contextlib.suppress(Exception):
        importlib.import_module(module)
