"""Benchmark: wall time of a validate sweep with 1 worker and with N (aim: speed-up >= 1.8 on 2 cores).

The same sweep (MuJoCo and grid episodes, headless) runs with each worker count, interleaved over
the repeats, in one run; the machine's speed drifts, so the speed-up is the ratio of the medians.
Also checks that the sweeps' CSVs are identical. The default sweep is ``embodied-pet validate``'s
(seeds 0-7, 2000 ticks); shorter episodes show the fixed costs (starting the workers, probing
the bodies, writing the report: about 0.8 s here). Usage:
python scripts/bench_validate.py [--seeds 0-7] [--ticks 2000] [--workers 2] [--repeats 2]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from embodied_pet.validate import parse_seeds, validate


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", default="0-7")
    ap.add_argument("--ticks", type=int, default=2000)
    ap.add_argument("--bodies", default="mujoco,grid")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--repeats", type=int, default=2)
    args = ap.parse_args()
    seeds, bodies = parse_seeds(args.seeds), args.bodies.split(",")
    times: dict[int, list[float]] = {1: [], args.workers: []}
    csv: dict[int, bytes] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(args.repeats):
            for workers, took in times.items():
                out = Path(tmp) / f"w{workers}-r{r}"
                start = time.perf_counter()
                validate(bodies=bodies, seeds=seeds, ticks=args.ticks, workers=workers, out=out)
                took.append(time.perf_counter() - start)
                csv[workers] = b"".join((out / f).read_bytes() for f in
                                        ("episodes.csv", "steps.csv", "anticipations.csv"))
                print(f"repeat {r}: {workers} worker(s): {took[-1]:.1f} s")
    one, many = statistics.median(times[1]), statistics.median(times[args.workers])
    episodes = len(seeds) * len(bodies)
    print(f"{episodes} episodes of {args.ticks} ticks ({', '.join(bodies)}): 1 worker "
          f"{one:.1f} s, {args.workers} workers {many:.1f} s; speed-up {one / many:.2f} "
          f"(aim >= 1.8); identical CSVs: {csv[1] == csv[args.workers]}")


if __name__ == "__main__":
    main()
