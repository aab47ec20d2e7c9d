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
import threading
import traceback
from collections.abc import Callable, Sequence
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
    blocked = signal.pthread_sigmask(signal.SIG_BLOCK, STOP_SIGNALS)  # none before _helper's
    try:
        proc = ctx.Process(target=_helper, args=(piece, theirs), daemon=True)
        proc.start()
    except OSError:
        ours.close()
        return None
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, blocked)
        theirs.close()
    return proc, ours


def _helper(piece: Callable[[], Any], conn: Any) -> None:
    """A helper: stop signals are its parent's to handle (it kills the helper); run, answer."""
    for s in STOP_SIGNALS:
        signal.signal(s, signal.SIG_IGN)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, STOP_SIGNALS)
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
