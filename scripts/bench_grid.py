"""Benchmark: grid ticks per second of the step hierarchy, recording off (aim: >= 30,000).

Also prints, measured in the same run, the rate with the trace on, as a ratio, so the cost of
recording is visible. Usage: python scripts/bench_grid.py [--ticks N] [--repeats R]
"""

from __future__ import annotations

import argparse
import time

from embodied_pet import config, runner
from embodied_pet.bodies.grid.body import GridBody
from embodied_pet.core.agent import Agent
from embodied_pet.core.arbiter import Arbiter
from embodied_pet.core.trace import Trace
from embodied_pet.skills import pet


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


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--ticks", type=int, default=20000)
    p.add_argument("--repeats", type=int, default=5)
    args = p.parse_args()
    off, on, table = [], [], []
    for r in range(args.repeats):  # interleaved: the machine's speed drifts
        off.append(agent_rate(args.ticks, False, r))
        on.append(agent_rate(args.ticks, True, r))
        table.append(episode_rate(args.ticks, r))
    best_off, best_on, best_table = max(off), max(on), max(table)
    print(f"grid agent, recording off : {best_off:9.0f} ticks/s (best of {args.repeats}; "
          f"median {sorted(off)[len(off) // 2]:.0f})")
    print(f"grid agent, trace on      : {best_on:9.0f} ticks/s  ratio off/on {best_off / best_on:.2f}")
    print(f"with the episode table    : {best_table:9.0f} ticks/s  ratio off/table "
          f"{best_off / best_table:.2f}")
    print(f"target 30,000 ticks/s     : {'met' if best_off >= 30000 else 'NOT met'}")


if __name__ == "__main__":
    main()
