"""Benchmarks the rerun recorder: the same episode recorded and unrecorded, interleaved, per body.

Times the episode loop (ticks plus the recorder's start, on_tick and finish; building the body is
not timed) without and with a :class:`RerunRecorder` (images off) and prints, per body:

- wall and process CPU time (all threads, so rerun's background encoder and writer count) of each,
  and their ratios: the median over interleaved pairs. CPU time barely moves when other programs
  load the machine, wall time does (this kind of machine drifts by 30-40%);
- the time spent inside the recorder: its start once, then per tick (on_tick and finish);
- the size of recording.rrd.

On the grid an unrecorded tick is ~100x cheaper than on MuJoCo, so there the per-tick cost is the
measure, not the ratio.

Usage: python scripts/bench_rerun.py [--ticks 2000] [--repeats 3] [--bodies mujoco grid] [--record]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path
from typing import Any

import recorded

from embodied_pet import config, runner
from embodied_pet.bodies import registry
from embodied_pet.record.rerun_log import RerunRecorder
from embodied_pet.runner.folder import RunFolder

WHAT = "a 2000-tick episode with the rerun recorder vs. unrecorded (target ≤ 1.15)"


def episode(cfg: dict[str, Any], record: bool, out: Path) -> dict[str, float]:
    """One episode loop: wall and CPU s, s in the recorder's start and in the rest, rrd bytes."""
    ep = runner.build(cfg)
    rec = RerunRecorder() if record else None
    start = inside = 0.0
    size = 0
    clock = time.perf_counter
    try:
        with RunFolder(out) as folder:
            t0, c0 = clock(), time.process_time()
            if rec is not None:
                rec.start(ep, folder)
                start = clock() - t0
            for _ in range(cfg["ticks"]):
                runner.step(ep)
                if rec is not None:
                    t1 = clock()
                    rec.on_tick(ep)
                    inside += clock() - t1
            ep.agent.close()
            if rec is not None:
                t1 = clock()
                rec.finish(ep)
                inside += clock() - t1
                size = folder.file("recording.rrd").stat().st_size
            wall, cpu = clock() - t0, time.process_time() - c0
    finally:
        close = getattr(ep.body, "close", None)
        if close is not None:
            close()
    return {"wall": wall, "cpu": cpu, "start": start, "inside": inside, "size": size}


def bench(body: str, ticks: int, repeats: int, tmp: Path) -> dict[str, float]:
    """Interleaved repeats of the unrecorded and recorded episode; medians."""
    cfg = config.validate({**config.defaults(), "body": body, "ticks": ticks})
    episode(cfg, True, tmp / "warmup")  # imports, first-use costs
    plain: list[dict[str, float]] = []
    recorded: list[dict[str, float]] = []
    for i in range(repeats):
        for record in ((False, True) if i % 2 == 0 else (True, False)):
            (recorded if record else plain).append(
                episode(cfg, record, tmp / f"{body}_{i}_{record}"))
    med = statistics.median

    def ratio(key: str) -> float:
        return med(r[key] / p[key] for p, r in zip(plain, recorded, strict=True))

    size = recorded[-1]["size"]
    return {"wall": med(p["wall"] for p in plain), "wall_rec": med(r["wall"] for r in recorded),
            "cpu": med(p["cpu"] for p in plain), "cpu_rec": med(r["cpu"] for r in recorded),
            "wall_ratio": ratio("wall"), "cpu_ratio": ratio("cpu"),
            "start_ms": med(r["start"] for r in recorded) * 1e3,
            "tick_us": med(r["inside"] for r in recorded) / ticks * 1e6,
            "rrd_kib": size / 1024, "kib_per_1000": size / 1024 / ticks * 1000}


def measured(results: dict[str, Any]) -> str:
    """The README's cell: the wall-time ratio on MuJoCo, the recorder's time per tick."""
    parts = []
    for body, r in results["bodies"].items():
        if body == "mujoco":
            parts.append(f"MuJoCo {r['wall_ratio']:.2f} ({r['tick_us']:.0f} µs per tick; CPU "
                         f"time {r['cpu_ratio']:.2f})")
        else:
            parts.append(f"{body} {r['tick_us']:.0f} µs per tick")
    return "; ".join(parts)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ticks", type=int, default=2000)
    ap.add_argument("--repeats", type=int, default=3, help="pairs on mujoco; grid runs 3x as many")
    ap.add_argument("--bodies", nargs="+", default=["mujoco", "grid"], choices=registry.names())
    recorded.add_flag(ap)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        results = {b: bench(b, args.ticks, args.repeats * (3 if b == "grid" else 1), Path(tmp))
                   for b in args.bodies}
    print(f"{args.ticks} ticks, medians of interleaved pairs ({args.repeats}, grid "
          f"{3 * args.repeats}), images off; times in s")
    print(f"{'body':7} {'wall':>7} {'wall rec':>8} {'ratio':>6} {'cpu':>7} {'cpu rec':>8} "
          f"{'ratio':>6} | {'start ms':>8} {'us/tick':>8} | {'rrd KiB':>7} {'KiB/1000 ticks':>14}")
    for body, r in results.items():
        print(f"{body:7} {r['wall']:7.3f} {r['wall_rec']:8.3f} {r['wall_ratio']:6.3f} "
              f"{r['cpu']:7.3f} {r['cpu_rec']:8.3f} {r['cpu_ratio']:6.3f} | "
              f"{r['start_ms']:8.1f} {r['tick_us']:8.1f} | {r['rrd_kib']:7.0f} "
              f"{r['kib_per_1000']:14.0f}")
    print("target: ratio <= 1.15 on mujoco; us/tick: time inside the recorder after its start")
    if args.record:
        recorded.record("bench_rerun", {"ticks": args.ticks, "repeats": args.repeats,
                                        "bodies": results})


if __name__ == "__main__":
    main()
