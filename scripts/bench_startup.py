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

With ``--baseline DIR`` (a checkout of another commit, ``git worktree add DIR REV``) the 10-tick
run and the 1-episode validate of that code run too, interleaved, so the change shows as a ratio
measured side by side (this machine's speed drifts by half between runs). Every command runs in a
scratch folder with ``PYTHONPATH`` naming the code it runs, whose bytecode is compiled first (as
pip leaves an installed package).

Printed: the medians and each figure's target. Usage:
python scripts/bench_startup.py [--repeats 7] [--seed 0] [--baseline DIR] [--record]
"""

from __future__ import annotations

import argparse
import compileall
import os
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
    base = ""
    if "base_run10_s" in results:
        base = (f"; the code before, in the same run: {results['base_run10_s']:.2f} s and "
                f"{results['base_validate1_s']:.2f} s")
    return (f"10-tick run {results['run10_s']:.2f} s; 1-episode validate "
            f"{results['validate1_s']:.2f} s; 2000-tick run {results['run2000_s']:.1f} s against "
            f"{results['raw_s']:.1f} s of raw physics + {results['run10_s']:.2f} s: "
            f"**{results['long_ratio']:.2f}** (medians of {results['repeats']}{base})")


ROOT = Path(__file__).resolve().parents[1]


def timed(args: list[str], ok: tuple[int, ...] = (0,), code: Path = ROOT) -> float:
    """Wall seconds of ``embodied-pet ARGS`` in a fresh process running the package in
    ``code``; exits if its status is not one of ``ok``."""
    env = {**os.environ, "PYTHONPATH": str(code)}
    start = time.perf_counter()
    with tempfile.TemporaryDirectory() as scratch:  # not the checkout: -m puts the cwd first
        res = subprocess.run([sys.executable, "-m", "embodied_pet", *args], capture_output=True,
                             text=True, check=False, cwd=scratch, env=env)
    took = time.perf_counter() - start
    if res.returncode not in ok:
        raise SystemExit(f"bench_startup: embodied-pet {' '.join(args)} failed "
                         f"({res.returncode}): {res.stderr.strip()[-500:]}")
    return took


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--baseline", type=Path,
                    help="a checkout of other code whose 10-tick run and validate run alongside")
    recorded.add_flag(ap)
    args = ap.parse_args()
    seed = str(args.seed)
    for code in (ROOT, *([args.baseline] if args.baseline else [])):  # as pip leaves a package:
        compileall.compile_dir(code / "embodied_pet", quiet=1)  # no run compiles its modules
    m, start, calls = record_controls(LONG_TICKS, args.seed)
    times: dict[str, list[float]] = {"run10": [], "validate1": [], "run2000": [], "raw": []}
    if args.baseline is not None:
        times.update(base_run10=[], base_validate1=[])
    headless = ["--body", "mujoco", "--seed", seed, "--no-video", "--no-rerun", "--quiet"]
    short = {"run10": ["run", *headless, "--ticks", "10"],
             "validate1": ["validate", "--bodies", "mujoco", "--seeds", seed, "--ticks", "10",
                           "--quiet"]}
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(args.repeats):
            out = Path(tmp) / f"r{r}"
            codes = [("", ROOT)] + ([("base_", args.baseline)] if args.baseline else [])
            for prefix, code in codes if r % 2 == 0 else codes[::-1]:
                for name, cmd in short.items():  # validate: 1, 10 ticks fail the criteria
                    ok = (0, 1) if name == "validate1" else (0,)
                    times[prefix + name].append(timed([*cmd, "--out", f"{out}-{prefix}{name}"],
                                                      ok=ok, code=code))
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
    if args.baseline is not None:
        print(f"baseline ({args.baseline}): 10-tick run {med['base_run10']:.2f} s (this code "
              f"{med['run10'] / med['base_run10']:.2f} of it), validate {med['base_validate1']:.2f}"
              f" s ({med['validate1'] / med['base_validate1']:.2f} of it)")
    if args.record:
        recorded.record("bench_startup", {
            "repeats": args.repeats, "seed": args.seed, "run10_s": med["run10"],
            "validate1_s": med["validate1"], "run2000_s": med["run2000"], "raw_s": med["raw"],
            "long_ratio": ratio, "samples": times,
            **({"baseline": str(args.baseline), "base_run10_s": med["base_run10"],
                "base_validate1_s": med["base_validate1"]} if args.baseline else {})})


if __name__ == "__main__":
    main()
