"""Benchmark: wall time of validate sweeps with 1 worker and with N (aims on 2 cores: speed-up >= 1.9 for validate's default sweep, >= 1.7 for a small one).

Each sweep (headless episodes) runs with each worker count, interleaved over the repeats, in one
run; the machine's speed drifts, so the speed-up is the ratio of the medians. Also checks that
the CSVs are identical for any worker count. The main sweep is ``embodied-pet validate``'s
default (16 episodes: seeds 0-7 on the MuJoCo pet and the grid, 2000 ticks); the small one
(``--small``, default ``mujoco:0-3:800``: 4 MuJoCo episodes of 800 ticks; ``none``: skip it),
interleaved with it, shows the fixed costs (starting the workers, probing the bodies, writing the
report): the time N workers take beyond an even split of the 1-worker time. Usage:
python scripts/bench_validate.py [--seeds 0-7] [--ticks 2000] [--bodies mujoco,grid]
       [--small BODIES:SEEDS:TICKS|none] [--workers 2] [--repeats 2] [--record]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path
from typing import Any

import recorded

from embodied_pet.validate import parse_seeds, validate

WHAT = ("wall time of validate sweeps with 1 and 2 workers, and that the CSVs are identical: "
        "validate's default (16 episodes: seeds 0–7 on both bodies, 2000 ticks; target speed-up "
        "≥ 1.9) and a small one (4 MuJoCo episodes of 800 ticks; target ≥ 1.7)")

AIMS = {"main": 1.9, "small": 1.7}
"""The speed-up each sweep aims at with 2 workers on 2 cores."""


def measured(results: dict[str, Any]) -> str:
    """The README's cell: each sweep's times, speed-up and CSV check, and the time the workers
    take beyond an even split."""
    n = results["workers"]
    cells = []
    for name, r in results["sweeps"].items():
        speedup = f"**{r['speedup']:.2f}**" if name == "main" else f"{r['speedup']:.2f}"
        cells.append(f"{r['episodes']} episodes of {r['ticks']} ticks: {r['one_s']:.1f} s vs "
                     f"{r['many_s']:.1f} s, {speedup}, "
                     f"{'identical' if r['identical'] else 'DIFFERENT'} CSVs, "
                     f"{r['many_s'] - r['one_s'] / n:.1f} s beyond an even split")
    return "; ".join(cells) + (f" ({n} workers; beyond the split: starting the workers, probing "
                               "the bodies, writing the report)")


def parse_small(text: str) -> tuple[list[str], list[int], int] | None:
    """``BODIES:SEEDS:TICKS`` (``mujoco,grid:0-3:800``) as (bodies, seeds, ticks); ``none``."""
    if text == "none":
        return None
    try:
        bodies, seeds, ticks = text.split(":")
        return bodies.split(","), parse_seeds(seeds), int(ticks)
    except ValueError as exc:
        raise SystemExit(f"bench_validate: --small must be BODIES:SEEDS:TICKS (e.g. "
                         f"mujoco:0-3:800) or none; got {text!r} ({exc})") from None


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", default="0-7")
    ap.add_argument("--ticks", type=int, default=2000)
    ap.add_argument("--bodies", default="mujoco,grid")
    ap.add_argument("--small", default="mujoco:0-3:800",
                    help="the small sweep, BODIES:SEEDS:TICKS, or none")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--repeats", type=int, default=2)
    recorded.add_flag(ap)
    args = ap.parse_args()
    plans = {"main": (args.bodies.split(","), parse_seeds(args.seeds), args.ticks)}
    small = parse_small(args.small)
    if small is not None:
        plans["small"] = small
    counts = (1, args.workers)
    times: dict[str, dict[int, list[float]]] = {p: {w: [] for w in counts} for p in plans}
    csv: dict[str, dict[int, bytes]] = {p: {} for p in plans}
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(args.repeats):
            for name, (bodies, seeds, ticks) in plans.items():
                for workers in counts:
                    out = Path(tmp) / f"{name}-w{workers}-r{r}"
                    start = time.perf_counter()
                    validate(bodies=bodies, seeds=seeds, ticks=ticks, workers=workers, out=out)
                    times[name][workers].append(time.perf_counter() - start)
                    csv[name][workers] = b"".join((out / f).read_bytes() for f in
                                                  ("episodes.csv", "steps.csv",
                                                   "anticipations.csv"))
                    print(f"repeat {r}: {name} sweep, {workers} worker(s): "
                          f"{times[name][workers][-1]:.1f} s", flush=True)
    sweeps = {}
    for name, (bodies, seeds, ticks) in plans.items():
        one = statistics.median(times[name][1])
        many = statistics.median(times[name][args.workers])
        same = csv[name][1] == csv[name][args.workers]
        episodes = len(seeds) * len(bodies)
        print(f"{name}: {episodes} episodes of {ticks} ticks ({', '.join(bodies)}): 1 worker "
              f"{one:.1f} s, {args.workers} workers {many:.1f} s; speed-up {one / many:.2f} "
              f"(aim >= {AIMS[name]}); identical CSVs: {same}; {args.workers} workers take "
              f"{many - one / args.workers:.1f} s beyond an even split")
        sweeps[name] = {"bodies": bodies, "seeds": seeds, "ticks": ticks, "episodes": episodes,
                        "one_s": one, "many_s": many, "speedup": one / many, "identical": same,
                        "times": {str(w): t for w, t in times[name].items()}}
    if args.record:
        recorded.record("bench_validate", {"workers": args.workers, "repeats": args.repeats,
                                           "sweeps": sweeps})


if __name__ == "__main__":
    main()
