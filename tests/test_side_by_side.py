"""side_by_side: pieces in forked helpers, results in order, failures raised as they were, no
helper left behind when the caller is stopped; with another thread running, all run here."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import threading

from embodied_pet.side_by_side import side_by_side

_SCRIPT = r"""
import errno, json, multiprocessing, os, signal, threading, time
from embodied_pet import interrupts
from embodied_pet.errors import Interrupted
from embodied_pet.side_by_side import PieceFailed, side_by_side

def pid(n):
    return lambda: (n, os.getpid())

def full():
    raise OSError(errno.ENOSPC, "No space left on device", "fig.png")

def bug():
    raise KeyError("no such column: thirst")

def slow():
    time.sleep(30)

out = {"me": os.getpid(), "pids": side_by_side([pid(0), pid(1), pid(2)])}
for name, pieces in (("full", [pid(0), full, bug]), ("bug", [pid(0), pid(1), bug]),
                     ("first", [bug, pid(1)])):
    try:
        side_by_side(pieces)
    except OSError as exc:
        out[name] = ["OSError", exc.errno, exc.filename]
    except PieceFailed as exc:
        out[name] = ["PieceFailed", str(exc), exc.remote_traceback]
    except KeyError as exc:
        out[name] = ["KeyError", str(exc)]
out["children_after_failures"] = len(multiprocessing.active_children())
interrupts.install()
threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT)).start()
time.sleep(0.1)  # the timer thread waits: forking now would be unsafe, so all would run here
try:
    out["threads_ran_here"] = side_by_side([pid(0), pid(1)])
    time.sleep(1.0)
except Interrupted:
    pass
start = time.monotonic()
def ctrl_c(*_):
    out["helpers_when_stopped"] = len(multiprocessing.active_children())
    os.kill(os.getpid(), signal.SIGINT)
signal.signal(signal.SIGALRM, ctrl_c)
signal.setitimer(signal.ITIMER_REAL, 0.5)
try:
    side_by_side([slow, slow])
except Interrupted:
    out["stopped_after_s"] = time.monotonic() - start
out["children"] = len(multiprocessing.active_children())
print(json.dumps(out))
"""


def test_pieces_run_in_helpers_in_order_and_fail_as_they_would_here():
    res = subprocess.run([sys.executable, "-c", _SCRIPT], capture_output=True, text=True,
                         check=False, timeout=120)
    assert res.returncode == 0, res.stderr
    out = json.loads(res.stdout)
    me = out["me"]
    (n0, p0), (n1, p1), (n2, p2) = out["pids"]
    assert (n0, n1, n2) == (0, 1, 2) and p0 == me and len({me, p1, p2}) == 3, out
    assert out["full"] == ["OSError", 28, "fig.png"]  # the first failure, in the pieces' order
    kind, line, remote = out["bug"]  # the exception's own line; the helper's traceback apart
    assert kind == "PieceFailed" and line == "KeyError: 'no such column: thirst'", line
    assert "Traceback" in remote and "in bug" in remote, remote
    assert out["first"] == ["KeyError", "'no such column: thirst'"]  # this one's: as it is
    assert out["children_after_failures"] == 0
    assert [p for _, p in out["threads_ran_here"]] == [me, me]
    assert out["helpers_when_stopped"] == 1  # the second piece sleeps in its helper
    assert out["stopped_after_s"] < 5.0  # Ctrl-C: the sleeping helper killed, not waited out
    assert out["children"] == 0


def test_with_another_thread_running_every_piece_runs_here():
    stop = threading.Event()
    other = threading.Thread(target=stop.wait)
    other.start()
    try:
        pids = side_by_side([os.getpid, os.getpid, os.getpid])
    finally:
        stop.set()
        other.join()
    assert pids == [os.getpid()] * 3
