"""Benchmark: grid ticks per second of the step hierarchy, recording off (aim: >= 30,000).

Also prints, measured in the same run, the rate with the trace on, as a ratio, so the cost of
recording is visible. Usage: python scripts/bench_grid.py [--ticks N] [--repeats R] [--record]
"""

from __future__ import annotations

import argparse
import statistics
import time
from typing import Any

import recorded

from embodied_pet import config, runner
from embodied_pet.bodies.grid.body import GridBody
from embodied_pet.core.agent import Agent
from embodied_pet.core.arbiter import Arbiter
from embodied_pet.core.trace import Trace
from embodied_pet.skills import pet

WHAT = "grid ticks/s of the step hierarchy, recording off (target ≥ 30,000)"


def agent_rate(ticks: int, trace_on: bool, seed: int) -> float:
    body = GridBody(seed=seed)
    trace = Trace(enabled=trace_on)
    agent = Agent(body, pet.LIBRARY.make_processes(), Arbiter(pet.LIBRARY.policies, trace), trace)
    for _ in range(500):  # warm the toy-distance cache, as in a long run
        agent.tick()
    start = time.perf_counter()
    for _ in range(ticks):
        agent.tick()
    return ticks / (time.perf_counter() - start)


def episode_rate(ticks: int, seed: int) -> float:
    cfg = config.validate({**config.defaults(), "body": "grid", "ticks": ticks, "seed": seed})
    ep = runner.build(cfg, record_trace=False)
    start = time.perf_counter()
    for _ in range(ticks):
        runner.step(ep)
    return ticks / (time.perf_counter() - start)


def measure(ticks: int, repeats: int) -> dict[str, Any]:
    """Interleaved repeats (the machine's speed drifts) of the agent with the trace off and on,
    and of the episode with its table; ticks per second of each repeat, and the best."""
    off, on, table = [], [], []
    for r in range(repeats):
        off.append(agent_rate(ticks, False, r))
        on.append(agent_rate(ticks, True, r))
        table.append(episode_rate(ticks, r))
    return {"ticks": ticks, "repeats": repeats, "off": off, "on": on, "table": table,
            "best_off": max(off), "median_off": statistics.median(off), "best_on": max(on),
            "best_table": max(table)}


def measured(results: dict[str, Any]) -> str:
    """The README's cell: the recording-off rates over the repeats, the trace's and table's."""
    def k(rate: float) -> str:
        return f"{round(rate, -2):,.0f}"

    off = results["off"]
    spread = f"{k(min(off))}–{k(max(off))}" if len(off) > 1 else k(off[0])
    return (f"{spread} over {len(off)} repeat{'s' if len(off) > 1 else ''} of "
            f"{results['ticks']:,} ticks, median {k(results['median_off'])} (trace on: "
            f"{k(results['best_on'])}, {results['best_off'] / results['best_on']:.1f}× slower; "
            f"with the episode table: {k(results['best_table'])})")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--ticks", type=int, default=20000)
    p.add_argument("--repeats", type=int, default=5)
    recorded.add_flag(p)
    args = p.parse_args()
    res = measure(args.ticks, args.repeats)
    best_off, best_on, best_table = res["best_off"], res["best_on"], res["best_table"]
    print(f"grid agent, recording off : {best_off:9.0f} ticks/s (best of {args.repeats}; "
          f"median {res['median_off']:.0f})")
    print(f"grid agent, trace on      : {best_on:9.0f} ticks/s  ratio off/on {best_off / best_on:.2f}")
    print(f"with the episode table    : {best_table:9.0f} ticks/s  ratio off/table "
          f"{best_off / best_table:.2f}")
    print(f"target 30,000 ticks/s     : {'met' if best_off >= 30000 else 'NOT met'}")
    if args.record:
        recorded.record("bench_grid", res)


if __name__ == "__main__":
    main()
