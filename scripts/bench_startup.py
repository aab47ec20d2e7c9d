"""Benchmark: the headless command line's fixed costs (start-up, figures, report), timed as a user meets them.

Per repeat, interleaved because the machine's speed drifts, each a fresh ``embodied-pet``
process timed from start to exit:

- *run 10*: ``run --body mujoco --ticks 10 --no-video --no-rerun`` (target <= 1.0 s): start-up,
  model compile, 10 ticks, the trace, both figures;
- *validate 1*: ``validate --bodies mujoco --seeds 0 --ticks 10`` (target <= 1.5 s): one
  episode in a worker, the report and its figures (its exit status 1: 10 ticks fail the
  criteria);
- *run 2000*: the same run with 2000 ticks, against the raw physics of the same ticks
  (``mujoco.mj_step`` replaying the episode's controls, as ``bench_mujoco.py`` does) plus the
  10-tick run's time (target <= 1.3).

Printed: the medians and each figure's target. Usage:
python scripts/bench_startup.py [--repeats 7] [--seed 0] [--record]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import recorded
from bench_mujoco import record_controls, time_raw

WHAT = ("the headless command line as a user meets it, each a fresh process: a 10-tick "
        "`run --body mujoco --no-video --no-rerun` (target ≤ 1.0 s), a 1-episode 10-tick "
        "`validate` (target ≤ 1.5 s), and a 2000-tick run against the raw physics of its ticks "
        "plus the 10-tick run (target ≤ 1.3)")

LONG_TICKS = 2000


def measured(results: dict[str, Any]) -> str:
    """The README's cell."""
    return (f"10-tick run {results['run10_s']:.2f} s; 1-episode validate "
            f"{results['validate1_s']:.2f} s; 2000-tick run {results['run2000_s']:.1f} s against "
            f"{results['raw_s']:.1f} s of raw physics + {results['run10_s']:.2f} s: "
            f"**{results['long_ratio']:.2f}** (medians of {results['repeats']})")


def timed(args: list[str], ok: tuple[int, ...] = (0,)) -> float:
    """Wall seconds of ``embodied-pet ARGS`` in a fresh process; exits if its status is not one
    of ``ok``."""
    start = time.perf_counter()
    res = subprocess.run([sys.executable, "-m", "embodied_pet", *args], capture_output=True,
                         text=True, check=False)
    took = time.perf_counter() - start
    if res.returncode not in ok:
        raise SystemExit(f"bench_startup: embodied-pet {' '.join(args)} failed "
                         f"({res.returncode}): {res.stderr.strip()[-500:]}")
    return took


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--seed", type=int, default=0)
    recorded.add_flag(ap)
    args = ap.parse_args()
    seed = str(args.seed)
    m, start, calls = record_controls(LONG_TICKS, args.seed)
    times: dict[str, list[float]] = {"run10": [], "validate1": [], "run2000": [], "raw": []}
    headless = ["--body", "mujoco", "--seed", seed, "--no-video", "--no-rerun", "--quiet"]
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(args.repeats):
            out = Path(tmp) / f"r{r}"
            times["run10"].append(timed(["run", *headless, "--ticks", "10", "--out", f"{out}-10"]))
            times["validate1"].append(timed(["validate", "--bodies", "mujoco", "--seeds", seed,
                                             "--ticks", "10", "--quiet", "--out", f"{out}-v"],
                                            ok=(0, 1)))  # 1: 10 ticks fail the criteria
            times["run2000"].append(timed(["run", *headless, "--ticks", str(LONG_TICKS),
                                           "--out", f"{out}-2000"]))
            times["raw"].append(time_raw(m, start, calls))
            print(f"repeat {r}: " + ", ".join(f"{k} {v[-1]:.2f} s" for k, v in times.items()),
                  flush=True)
    med = {k: statistics.median(v) for k, v in times.items()}
    ratio = med["run2000"] / (med["raw"] + med["run10"])
    print(f"10-tick run: median {med['run10']:.2f} s (target <= 1.0 s)")
    print(f"1-episode 10-tick validate: median {med['validate1']:.2f} s (target <= 1.5 s)")
    print(f"{LONG_TICKS}-tick run: median {med['run2000']:.2f} s; raw physics {med['raw']:.2f} s "
          f"+ the 10-tick run: ratio {ratio:.2f} (target <= 1.3)")
    if args.record:
        recorded.record("bench_startup", {
            "repeats": args.repeats, "seed": args.seed, "run10_s": med["run10"],
            "validate1_s": med["validate1"], "run2000_s": med["run2000"], "raw_s": med["raw"],
            "long_ratio": ratio, "samples": times})


if __name__ == "__main__":
    main()
