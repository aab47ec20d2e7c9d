"""Benchmark: peak memory of a run does not grow with its length (aim: 100k-tick peak <= 1.2x 10k).

Runs ``embodied-pet run`` (no video, no recording; the trace on, streamed like the episode
table) as a child process per length and reads the child's peak RSS from the kernel
(``os.wait4``). Grid at 10k and 100k ticks, MuJoCo at 1k and 10k, side by side in one run.
Usage: python scripts/bench_memory.py [--grid 10000,100000] [--mujoco 1000,10000] [--record]
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import recorded

WHAT = ("peak RSS of a run (trace on, streamed) at 10k and 100k grid ticks, 1k and 10k MuJoCo "
        "ticks (target ≤ 1.2)")


def peak_rss_mb(body: str, ticks: int, out: Path) -> tuple[float, float]:
    """(peak RSS in MB, wall seconds) of one run."""
    start = time.perf_counter()
    proc = subprocess.Popen([sys.executable, "-m", "embodied_pet.cli", "run", "--body", body,
                             "--ticks", str(ticks), "--out", str(out), "--no-video",
                             "--no-rerun", "--quiet"], stdout=subprocess.DEVNULL)
    _, status, usage = os.wait4(proc.pid, 0)
    proc.returncode = os.waitstatus_to_exitcode(status)
    if proc.returncode:
        raise SystemExit(f"{body} run of {ticks} ticks failed with exit code {proc.returncode}")
    return usage.ru_maxrss / 1024.0, time.perf_counter() - start


def measured(results: dict[str, Any]) -> str:
    """The README's cell: per body, the peak RSS at the shortest and longest run and their ratio."""
    parts = []
    for body, runs in results["bodies"].items():
        if runs:
            first, last = runs[0], runs[-1]
            name = "MuJoCo" if body == "mujoco" else body
            parts.append(f"{name} {first['peak_mb']:.0f} → {last['peak_mb']:.0f} MB "
                         f"({last['peak_mb'] / first['peak_mb']:.2f})")
    return "; ".join(parts)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grid", default="10000,100000")
    ap.add_argument("--mujoco", default="1000,10000")
    recorded.add_flag(ap)
    args = ap.parse_args()
    results: dict[str, Any] = {"grid": args.grid, "mujoco": args.mujoco, "bodies": {}}
    with tempfile.TemporaryDirectory() as tmp:
        for body, lengths in (("grid", args.grid), ("mujoco", args.mujoco)):
            ticks = [int(t) for t in lengths.split(",") if t]
            peaks = []
            runs = results["bodies"][body] = []
            for n in ticks:
                mb, wall = peak_rss_mb(body, n, Path(tmp) / f"{body}-{n}")
                peaks.append(mb)
                runs.append({"ticks": n, "peak_mb": mb, "wall_s": wall})
                print(f"{body:6s} {n:>7,} ticks: peak RSS {mb:6.1f} MB ({wall:.1f} s)")
            if len(peaks) > 1:
                print(f"{body:6s} peak at {ticks[-1]:,} / peak at {ticks[0]:,} ticks: "
                      f"{peaks[-1] / peaks[0]:.3f} (aim <= 1.2)")
    if args.record:
        recorded.record("bench_memory", results)


if __name__ == "__main__":
    main()
