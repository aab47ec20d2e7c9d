"""Benchmark: wall time of a validate sweep with 1 worker and with N (aim: speed-up >= 1.8 on 2 cores).

The same sweep (MuJoCo and grid episodes, headless) runs with each worker count, interleaved over
the repeats, in one run; the machine's speed drifts, so the speed-up is the ratio of the medians.
Also checks that the sweeps' CSVs are identical. The default sweep is ``embodied-pet validate``'s
(seeds 0-7, 2000 ticks); the same sweep of shorter episodes (``--short-ticks``, 600; 0: none),
interleaved with it, shows the fixed costs (starting the workers, probing the bodies, writing the
report): the time N workers take beyond an even split of the 1-worker time. Usage:
python scripts/bench_validate.py [--seeds 0-7] [--ticks 2000] [--short-ticks 600] [--workers 2]
       [--repeats 2] [--record]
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

WHAT = ("wall time of a validate sweep (16 episodes: seeds 0–7 on both bodies, 2000 ticks, "
        "validate's defaults) with 1 and 2 workers, and that the CSVs are identical (target "
        "speed-up ≥ 1.8 on 2 cores)")


def measured(results: dict[str, Any]) -> str:
    """The README's cell: both sweeps' times, speed-ups and CSV check, and the time the workers
    take beyond an even split."""
    n = results["workers"]

    def sweep(r: dict[str, Any], bold: bool) -> str:
        speedup = f"**{r['speedup']:.2f}**" if bold else f"{r['speedup']:.2f}"
        return (f"{r['one_s']:.1f} s vs {r['many_s']:.1f} s: {speedup}, "
                f"{'identical' if r['identical'] else 'DIFFERENT'} CSVs")

    def beyond(r: dict[str, Any]) -> str:
        return f"{r['many_s'] - r['one_s'] / n:.1f} s"

    sweeps = results["sweeps"]
    main, short = sweeps[str(results["ticks"])], sweeps.get(str(results["short_ticks"]))
    cell = sweep(main, True)
    if short is None:
        return cell
    return (f"{cell}; with {results['short_ticks']}-tick episodes {sweep(short, False)} ({n} "
            f"workers take {beyond(main)} and {beyond(short)} beyond an even split: starting the "
            "workers, probing the bodies, writing the report)")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", default="0-7")
    ap.add_argument("--ticks", type=int, default=2000)
    ap.add_argument("--short-ticks", type=int, default=600,
                    help="also the sweep of episodes this long, interleaved (0: none)")
    ap.add_argument("--bodies", default="mujoco,grid")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--repeats", type=int, default=2)
    recorded.add_flag(ap)
    args = ap.parse_args()
    seeds, bodies = parse_seeds(args.seeds), args.bodies.split(",")
    lengths = [args.ticks] + ([args.short_ticks] if args.short_ticks else [])
    times: dict[int, dict[int, list[float]]] = {t: {1: [], args.workers: []} for t in lengths}
    csv: dict[int, dict[int, bytes]] = {t: {} for t in lengths}
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(args.repeats):
            for ticks in lengths:
                for workers, took in times[ticks].items():
                    out = Path(tmp) / f"t{ticks}-w{workers}-r{r}"
                    start = time.perf_counter()
                    validate(bodies=bodies, seeds=seeds, ticks=ticks, workers=workers, out=out)
                    took.append(time.perf_counter() - start)
                    csv[ticks][workers] = b"".join((out / f).read_bytes() for f in
                                                   ("episodes.csv", "steps.csv",
                                                    "anticipations.csv"))
                    print(f"repeat {r}: {ticks} ticks, {workers} worker(s): {took[-1]:.1f} s")
    episodes = len(seeds) * len(bodies)
    sweeps = {}
    for ticks in lengths:
        one = statistics.median(times[ticks][1])
        many = statistics.median(times[ticks][args.workers])
        same = csv[ticks][1] == csv[ticks][args.workers]
        print(f"{episodes} episodes of {ticks} ticks ({', '.join(bodies)}): 1 worker "
              f"{one:.1f} s, {args.workers} workers {many:.1f} s; speed-up {one / many:.2f} "
              f"(aim >= 1.8); identical CSVs: {same}; {args.workers} workers take "
              f"{many - one / args.workers:.1f} s beyond an even split")
        sweeps[str(ticks)] = {"one_s": one, "many_s": many, "speedup": one / many,
                              "identical": same, "times": {str(w): t for w, t in
                                                           times[ticks].items()}}
    if args.record:
        recorded.record("bench_validate", {
            "seeds": args.seeds, "ticks": args.ticks, "short_ticks": args.short_ticks,
            "bodies": bodies, "workers": args.workers, "repeats": args.repeats,
            "episodes": episodes, "sweeps": sweeps})


if __name__ == "__main__":
    main()
