"""Independent pieces of work (figures, say) done at the same time in forked helpers.

:func:`side_by_side` runs the first piece here and forks a helper for each other one; the
helpers share what this process has imported (matplotlib already loaded costs them nothing) and
send their results back through a pipe. A failure comes back as it would have here: an
``OSError`` as itself (a full disk still names its file), anything else as
:class:`PieceFailed`, whose message is the exception's line and which carries the helper's
traceback. If this process is stopped meanwhile (Ctrl-C), the helpers are killed and waited
for: none is left behind.

A fork copies only the calling thread, and a lock another thread held stays held in the copy;
so where another thread runs, or ``fork`` is not available, the pieces run here one after
another, with the same results.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import signal
import sys
import threading
import traceback
from collections.abc import Callable, Mapping, Sequence
from multiprocessing.connection import Connection
from multiprocessing.process import BaseProcess
from typing import Any

from embodied_pet.interrupts import STOP_SIGNALS


class PieceFailed(RuntimeError):
    """A piece raised in its helper: the message is the exception's own line
    (``KeyError: 'thirst'``), the helper's traceback is :attr:`remote_traceback` (and a note)."""

    def __init__(self, line: str, remote_traceback: str = "") -> None:
        super().__init__(line)
        self.remote_traceback = remote_traceback
        if remote_traceback:
            self.add_note(f"in the helper process:\n{remote_traceback}")


def can_fork() -> bool:
    """Whether a helper can be forked safely now: ``fork`` exists and no other thread runs."""
    return "fork" in multiprocessing.get_all_start_methods() and threading.active_count() == 1


def side_by_side(pieces: Sequence[Callable[[], Any]]) -> list[Any]:
    """Each piece's result, in order; the first runs here, each other one in a forked helper.

    Raises the first failure in the pieces' order: the first piece's as it is, a helper's as
    the module's docstring says.
    """
    if len(pieces) < 2 or not can_fork():
        return [piece() for piece in pieces]
    ctx = multiprocessing.get_context("fork")
    helpers: list[tuple[int, BaseProcess, Connection]] = []
    answers: list[tuple[Any, ...]] = [("ok", None)] * len(pieces)
    done = False
    try:
        for index, piece in enumerate(pieces[1:], 1):
            helper = _fork(ctx, piece, helpers, index)
            if helper is None:  # no process to be had: this one does it
                answers[index] = outcome(piece)
        first = pieces[0]()
        for index, proc, conn in helpers:
            try:
                answers[index] = conn.recv()
            except EOFError:
                proc.join()
                answers[index] = ("error", f"a helper ended with exit code {proc.exitcode}", "")
        done = True
    finally:  # stopped meanwhile (Ctrl-C, SIGTERM): the helpers are killed; always waited for
        for _, proc, conn in helpers:
            conn.close()
            if not done and proc.is_alive():
                proc.kill()
            proc.join()
    return [first, *(result(a) for a in answers[1:])]


def _fork(ctx: Any, piece: Callable[[], Any], helpers: list[tuple[int, BaseProcess, Connection]],
          index: int) -> BaseProcess | None:
    """A started helper running ``piece``, added to ``helpers`` with the end of the pipe its
    answer comes on (before a stop signal can cut in); None when none can be had."""
    ours, theirs = ctx.Pipe(duplex=False)
    try:
        proc = forked(_helper, (piece, theirs),
                      started=lambda p: helpers.append((index, p, ours)))
    finally:
        theirs.close()
    if proc is None:
        ours.close()
    return proc


def forked(target: Callable[..., None], args: tuple[Any, ...], name: str | None = None,
           daemon: bool = True,
           started: Callable[[BaseProcess], None] | None = None) -> BaseProcess | None:
    """A started process forked from this one, running ``target(*args)``; None when no
    process can be had (a limit on processes).

    Standard output and error are flushed first (the child would write a copy of what they
    buffer), and stop signals are blocked across the fork: the child takes them over with
    :func:`own_signals` before any can reach it. ``started`` is called with the process while
    they are still blocked, so a caller keeps hold of it even when a signal that came meanwhile
    is raised as they are unblocked (if that fails, the process is killed and waited for).
    """
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(OSError, ValueError):
            stream.flush()
    ctx = multiprocessing.get_context("fork")
    blocked = signal.pthread_sigmask(signal.SIG_BLOCK, STOP_SIGNALS)
    proc: BaseProcess | None = None
    try:
        proc = ctx.Process(target=target, args=args, name=name, daemon=daemon)
        proc.start()
        if started is not None:
            started(proc)
    except OSError:
        proc = None
    except BaseException:
        if proc is not None and proc.pid is not None:
            proc.kill()
            proc.join()
        raise
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, blocked)  # a signal meanwhile: raised here
    return proc


def own_signals(handlers: Mapping[int, Callable[[int, Any], None]] | None = None) -> None:
    """In a process :func:`forked` started: the stop signals ignored (their parent handles
    them and ends this process), but those ``handlers`` names; then unblocked."""
    for s in STOP_SIGNALS:
        signal.signal(s, signal.SIG_IGN)
    for signum, handler in (handlers or {}).items():
        signal.signal(signum, handler)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, STOP_SIGNALS)


def _helper(piece: Callable[[], Any], conn: Connection) -> None:
    """A helper: stop signals are its parent's to handle (it kills the helper); run, answer."""
    own_signals()
    with contextlib.suppress(OSError):
        conn.send(outcome(piece))


def outcome(piece: Callable[[], Any]) -> tuple[Any, ...]:
    """What running ``piece`` gave, as a pipe carries it: ("ok", result), ("oserror", errno,
    strerror, filename, filename2) or ("error", the exception's line, its traceback); a stop
    signal (``KeyboardInterrupt``, ``SystemExit``) propagates."""
    try:
        return ("ok", piece())
    except PieceFailed as exc:
        return ("error", str(exc), exc.remote_traceback)
    except OSError as exc:
        return ("oserror", exc.errno, exc.strerror or str(exc), exc.filename, exc.filename2)
    except Exception as exc:  # noqa: BLE001 - raised in the caller by result; a stop signal is
        line = traceback.format_exception_only(exc)[-1].strip()  # not caught: it stops the
        return ("error", line, traceback.format_exc())  # caller (the helpers ignore it)


def result(answer: tuple[Any, ...]) -> Any:
    """The piece's result, or its failure raised (see :func:`outcome`)."""
    kind, *detail = answer
    if kind == "oserror":
        errno, strerror, filename, filename2 = detail
        if errno is None:
            raise OSError(strerror)
        raise OSError(errno, strerror, filename, None, filename2)
    if kind == "error":
        raise PieceFailed(*detail)
    return detail[0]
