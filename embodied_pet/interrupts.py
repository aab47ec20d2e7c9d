"""Stop signals (SIGINT, SIGTERM, SIGHUP) as :class:`Interrupted`, at any moment of a command.

:func:`handled` installs the handler for a command: a signal raises :class:`Interrupted` in the
main thread (like Ctrl-C), so the run's clean-up stops ffmpeg and the workers and removes the
temporary folder. Inside :func:`critical` (freeing a GL context, say, where an exception between
two C calls would free it twice) the signal waits until the section ends; inside :func:`held`
it is only noted. :func:`received`
says whether a signal came at all, so that an error it caused inside a library (a C extension
turning the interrupt into an ``ImportError``) still ends as the signal's exit code.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator

from embodied_pet.errors import Interrupted

STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)

_state: dict[str, int] = {"depth": 0, "pending": 0, "received": 0}


def _stop(signum: int, _frame: object) -> None:
    _state["received"] = _state["received"] or signum
    if _state["depth"]:
        _state["pending"] = _state["pending"] or signum
        return
    raise Interrupted(signum)


def install() -> None:
    """Install the handler for good (the console script's first act, before any import that
    takes time); a no-op outside the main thread."""
    if threading.current_thread() is threading.main_thread():
        for s in STOP_SIGNALS:
            signal.signal(s, _stop)


@contextlib.contextmanager
def handled() -> Iterator[None]:
    """The handler for the duration of a command, then the previous handlers again."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {s: signal.signal(s, _stop) for s in STOP_SIGNALS}
    _state.update(received=0, pending=0)
    try:
        yield
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)


@contextlib.contextmanager
def critical() -> Iterator[None]:
    """A section that a stop signal does not cut in two: it is raised when the section ends."""
    _state["depth"] += 1
    try:
        yield
    finally:
        _state["depth"] -= 1
        pending = _state["pending"]
        if pending and not _state["depth"]:
            _state["pending"] = 0
            raise Interrupted(pending)


@contextlib.contextmanager
def held() -> Iterator[list[int]]:
    """A section in which stop signals are held and never raised (reporting a failure, the
    interpreter's exit); the yielded list then holds the first one that came, if any."""
    _state["depth"] += 1
    got: list[int] = []
    try:
        yield got
    finally:
        _state["depth"] -= 1
        if _state["pending"] and not _state["depth"]:
            got.append(_state["pending"])
            _state["pending"] = 0


def received() -> int:
    """The first stop signal received since :func:`handled` began (0: none)."""
    return _state["received"]
