"""Stop signals at random moments of a run with video: each must end in its code and one line.

Times one ``embodied-pet run`` (MuJoCo, video, rerun recording, figures), then starts it again
``--moments`` times and sends SIGINT (to the process group, as Ctrl-C in a terminal does, so
ffmpeg gets it too), SIGTERM or SIGHUP at a seeded random moment from start-up to the end, and
checks each run:

- the exit code is 128 + the signal (130, 143, 129), or 0 when the run was done first;
- stderr is one line, with no traceback;
- the run folder is either absent or complete (then the line says so: "kept the complete
  run", or "the command had finished" for a signal while the process exits);
- nothing is left: no temporary folder or lock beside it, no process of the run's session.

Usage: python scripts/signal_suite.py [--moments 20] [--ticks 60] [--seed 0] [--between A B]
Exit status 1 if any moment fails.
"""

from __future__ import annotations

import argparse
import os
import random
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)
FILES = ("config.json", "episode.csv", "trace.jsonl", "video.mp4", "recording.rrd")


def command(ticks: int, out: Path) -> list[str]:
    return [sys.executable, "-m", "embodied_pet", "run", "--ticks", str(ticks), "--quiet",
            "--out", str(out)]


def session(sid: int) -> list[int]:
    """The live processes of session ``sid``."""
    found = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[3]) == sid:
            found.append(int(stat.parent.name))
    return found


def one(ticks: int, delay: float, sig: int, parent: Path) -> tuple[bool, str]:
    """One run stopped by ``sig`` after ``delay`` s: (passed, what happened)."""
    out = parent / "run"
    proc = subprocess.Popen(command(ticks, out), stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True, start_new_session=True)
    time.sleep(delay)
    sent = proc.poll() is None
    if sent:
        if sig == signal.SIGINT:
            os.killpg(proc.pid, sig)  # Ctrl-C: the whole foreground group, ffmpeg too
        else:
            proc.send_signal(sig)
    try:
        _, err = proc.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        return False, "still running 60 s after the signal"
    time.sleep(0.2)
    left = session(proc.pid)
    lines = err.strip().splitlines()
    code = proc.returncode
    debris = sorted(p.name for p in parent.iterdir() if p.name.startswith("."))
    complete = out.is_dir() and all((out / f).is_file() for f in FILES)
    problems = []
    if code not in (0, 128 + sig) or (sent and code == 0):
        problems.append(f"exit {code}" + (" though the signal came while it ran" if sent else ""))
    if code != 0 and (len(lines) != 1 or "Traceback" in err):
        problems.append(f"{len(lines)} lines on stderr: {err.strip()[:300]!r}")
    if out.exists() and not complete:
        problems.append("a partial run folder")
    if complete and code != 0 and not ("kept the complete run" in err
                                       or "the command had finished" in err):
        problems.append("a complete folder the line does not mention")
    if debris:
        problems.append(f"left {debris}")
    if left:
        names = []
        for pid in left:
            try:
                names.append(Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0")[0].decode())
            except OSError:
                names.append("?")
        problems.append(f"processes left: {left} {names}")
        for pid in left:
            os.kill(pid, signal.SIGKILL)
    said = lines[-1] if lines else "(done)"
    return not problems, "; ".join(problems) or (f"exit {code}: {said}" if sent else
                                                 "done before the signal")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--moments", type=int, default=20)
    ap.add_argument("--ticks", type=int, default=60)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--between", type=float, nargs=2, metavar=("A", "B"),
                    help="signal only between A and B s after the start (default: the whole run)")
    args = ap.parse_args()
    rng = random.Random(args.seed)
    with tempfile.TemporaryDirectory(prefix="signal_suite.") as tmp:
        for name in ("cold", "timed"):  # the second run is the one timed: caches are warm
            start = time.perf_counter()
            subprocess.run(command(args.ticks, Path(tmp) / name), check=True,
                           stdout=subprocess.DEVNULL)
            took = time.perf_counter() - start
        print(f"a {args.ticks}-tick run with video takes {took:.1f} s; signals at "
              f"{args.moments} moments in [0, {took:.1f}] s")
        failed = 0
        for i in range(args.moments):
            lo, hi = args.between or (0.0, took)
            delay, sig = rng.uniform(lo, hi), rng.choice(SIGNALS)
            parent = Path(tmp) / f"m{i}"
            parent.mkdir()
            ok, what = one(args.ticks, delay, sig, parent)
            failed += not ok
            print(f"{'ok  ' if ok else 'FAIL'} {signal.Signals(sig).name:7s} at {delay:5.2f} s: "
                  f"{what}", flush=True)
    print(f"{args.moments - failed} of {args.moments} moments clean")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
