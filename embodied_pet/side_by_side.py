"""Independent pieces of work (figures, say) done at the same time in forked helpers.

:func:`side_by_side` runs the first piece here and forks a helper for each other one; the
helpers share what this process has imported (matplotlib already loaded costs them nothing) and
send their results back through a pipe. A failure comes back as it would have here: an
``OSError`` as itself (a full disk still names its file), anything else as
:class:`PieceFailed` carrying the helper's traceback. If this process is stopped meanwhile
(Ctrl-C), the helpers are killed and waited for: none is left behind.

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
from typing import Any

from embodied_pet.interrupts import STOP_SIGNALS


class PieceFailed(RuntimeError):
    """A piece raised in its helper; the message is the helper's traceback."""


def can_fork() -> bool:
    """Whether a helper can be forked safely now: ``fork`` exists and no other thread runs."""
    return "fork" in multiprocessing.get_all_start_methods() and threading.active_count() == 1


def side_by_side(pieces: Sequence[Callable[[], Any]]) -> list[Any]:
    """Each piece's result, in order; the pieces after the first run in forked helpers.

    Raises the first piece's failure, in the pieces' order (see the module's docstring).
    """
    if len(pieces) < 2 or not can_fork():
        return [piece() for piece in pieces]
    ctx = multiprocessing.get_context("fork")
    helpers: list[tuple[int, Any, Any]] = []
    done = False
    try:
        answers: list[tuple[Any, ...] | None] = [None]
        for piece in pieces[1:]:
            helper = _fork(ctx, piece)
            if helper is None:  # no process to be had: this one does it
                answers.append(outcome(piece))
            else:
                answers.append(None)
                helpers.append((len(answers) - 1, *helper))
        answers[0] = outcome(pieces[0])
        for index, proc, conn in helpers:
            try:
                answers[index] = conn.recv()
            except EOFError:
                proc.join()
                answers[index] = ("error", f"a helper ended with exit code {proc.exitcode}")
        done = True
    finally:  # stopped meanwhile (Ctrl-C, SIGTERM): the helpers are killed; always waited for
        for _, proc, conn in helpers:
            conn.close()
            if not done and proc.is_alive():
                proc.kill()
            proc.join()
    return [result(a) for a in answers if a is not None]


def _fork(ctx: Any, piece: Callable[[], Any]) -> tuple[Any, Any] | None:
    """A started helper running ``piece`` and the end of the pipe its answer comes on."""
    ours, theirs = ctx.Pipe(duplex=False)
    proc = forked(_helper, (piece, theirs))
    theirs.close()
    if proc is None:
        ours.close()
        return None
    return proc, ours


def forked(target: Callable[..., None], args: tuple[Any, ...], name: str | None = None,
           daemon: bool = True) -> Any | None:
    """A started process forked from this one, running ``target(*args)``; None when no
    process can be had (a limit on processes). Standard output and error are flushed first
    (the child would write a copy of what they buffer), and stop signals are blocked across
    the fork: the child takes them over with :func:`own_signals` before any can reach it."""
    for stream in (sys.stdout, sys.stderr):
        with contextlib.suppress(OSError, ValueError):
            stream.flush()
    ctx = multiprocessing.get_context("fork")
    blocked = signal.pthread_sigmask(signal.SIG_BLOCK, STOP_SIGNALS)
    try:
        proc = ctx.Process(target=target, args=args, name=name, daemon=daemon)
        proc.start()
    except OSError:
        return None
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, blocked)
    return proc


def own_signals(handlers: Mapping[int, Callable[[int, Any], None]] | None = None) -> None:
    """In a process :func:`forked` started: the stop signals ignored (their parent handles
    them and ends this process), but those ``handlers`` names; then unblocked."""
    for s in STOP_SIGNALS:
        signal.signal(s, signal.SIG_IGN)
    for signum, handler in (handlers or {}).items():
        signal.signal(signum, handler)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, STOP_SIGNALS)


def _helper(piece: Callable[[], Any], conn: Any) -> None:
    """A helper: stop signals are its parent's to handle (it kills the helper); run, answer."""
    own_signals()
    with contextlib.suppress(OSError):
        conn.send(outcome(piece))


def outcome(piece: Callable[[], Any]) -> tuple[Any, ...]:
    """("ok", result), ("oserror", errno, strerror, filename) or ("error", traceback) of
    running ``piece``; a stop signal (``KeyboardInterrupt``, ``SystemExit``) propagates."""
    try:
        return ("ok", piece())
    except PieceFailed as exc:
        return ("error", str(exc))
    except OSError as exc:
        return ("oserror", exc.errno, exc.strerror or str(exc), exc.filename)
    except Exception:  # noqa: BLE001 - raised in the caller by result; a stop signal is not
        return ("error", traceback.format_exc())  # caught: it stops the caller (helpers ignore it)


def result(answer: tuple[Any, ...]) -> Any:
    """The piece's result, or its failure raised."""
    kind, *detail = answer
    if kind == "oserror":
        raise OSError(*detail)
    if kind == "error":
        raise PieceFailed(detail[0])
    return detail[0]
