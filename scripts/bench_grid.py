"""Benchmark: grid ticks per second of the step hierarchy, recording off (aim: >= 30,000).

Also prints, measured in the same run, the rate with the trace on, as a ratio, so the cost of
recording is visible. ``--vs-py-trees`` also ticks, interleaved with the agent's repeats, a
py_trees 2.6 tree of the same shape and size as the paper's library (a Selector over the
processes, per process a Sequence of its trigger and its path, per step a Sequence of its goal,
its anticipations and its child steps; every condition a leaf that reads one value), and prints
the agent's rate against it (issue 20's aim: >= 3x). The agent's tick includes the grid body's;
the tree's leaves do no work at all. py_trees is in the ``bench`` extra.

Usage: python scripts/bench_grid.py [--ticks N] [--repeats R] [--vs-py-trees] [--record]
"""

from __future__ import annotations

import argparse
import importlib.util
import statistics
import time
from typing import Any

import recorded

from embodied_pet import config, runner
from embodied_pet.bodies.grid.body import GridBody
from embodied_pet.core.agent import Agent
from embodied_pet.core.arbiter import Arbiter
from embodied_pet.core.library import StepLibrary
from embodied_pet.core.steps import Step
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


def library_tree(library: StepLibrary) -> tuple[tuple[str, list[Any]], int]:
    """The library's hierarchy as nested (kind, children) pairs, py_trees' shape: a Selector
    over the processes, per process a Sequence of its trigger and its path's steps, per step a
    Sequence of its goal, its anticipations and its child steps; and the number of nodes."""
    def step(s: Step) -> tuple[str, list[Any]]:
        conditions: list[Any] = [("leaf", []) for _ in (s.goal, *s.anticipations)]
        return ("sequence", conditions + [step(c) for c in s.children])

    processes = [("sequence", [("leaf", []), *(step(s) for s in p.path)])
                 for p in library.processes]

    def count(node: tuple[str, list[Any]]) -> int:
        return 1 + sum(count(c) for c in node[1])

    root = ("selector", processes)
    return root, count(root)


def py_trees_rate(ticks: int, library: StepLibrary) -> tuple[float, int]:
    """Ticks per second of py_trees ticking the library's shape (``root.tick_once()``), and its
    node count. The trigger leaves alternate between the processes each tick; every other
    leaf succeeds, so each tick walks a process's whole branch."""
    import py_trees

    state = {"tick": 0}
    success, failure = py_trees.common.Status.SUCCESS, py_trees.common.Status.FAILURE

    class Leaf(py_trees.behaviour.Behaviour):
        def __init__(self, name: str, trigger: int | None) -> None:
            super().__init__(name)
            self.trigger = trigger

        def update(self) -> py_trees.common.Status:
            if self.trigger is None:
                return success
            return success if state["tick"] % 2 == self.trigger else failure

    names = iter(range(10**6))

    def build(node: tuple[str, list[Any]], trigger: int | None = None) -> Any:
        kind, children = node
        if kind == "leaf":
            return Leaf(f"c{next(names)}", trigger)
        made = [build(c, i if kind == "selector" else None) for i, c in enumerate(children)]
        if kind == "sequence" and trigger is not None:  # a process: its first leaf triggers it
            made[0] = Leaf(f"t{next(names)}", trigger)
        cls = py_trees.composites.Selector if kind == "selector" else py_trees.composites.Sequence
        return cls(f"n{next(names)}", memory=False, children=made)

    root_shape, nodes = library_tree(library)
    root = build(root_shape)
    for _ in range(500):
        root.tick_once()
        state["tick"] += 1
    start = time.perf_counter()
    for _ in range(ticks):
        root.tick_once()
        state["tick"] += 1
    return ticks / (time.perf_counter() - start), nodes


def measure(ticks: int, repeats: int, vs_py_trees: bool = False) -> dict[str, Any]:
    """Interleaved repeats (the machine's speed drifts) of the agent with the trace off and on,
    of the episode with its table and, asked, of py_trees; ticks per second of each repeat,
    and the best."""
    off, on, table, trees = [], [], [], []
    nodes = 0
    for r in range(repeats):
        off.append(agent_rate(ticks, False, r))
        on.append(agent_rate(ticks, True, r))
        table.append(episode_rate(ticks, r))
        if vs_py_trees:
            rate, nodes = py_trees_rate(ticks, pet.LIBRARY)
            trees.append(rate)
    res = {"ticks": ticks, "repeats": repeats, "off": off, "on": on, "table": table,
           "best_off": max(off), "median_off": statistics.median(off), "best_on": max(on),
           "best_table": max(table)}
    if vs_py_trees:
        res.update(py_trees=trees, py_trees_nodes=nodes, best_py_trees=max(trees),
                   vs_py_trees=statistics.median(o / t for o, t in zip(off, trees, strict=True)))
    return res


def measured(results: dict[str, Any]) -> str:
    """The README's cell: the recording-off rates over the repeats, the trace's and table's."""
    def k(rate: float) -> str:
        return f"{round(rate, -2):,.0f}"

    off = results["off"]
    spread = f"{k(min(off))}–{k(max(off))}" if len(off) > 1 else k(off[0])
    versus = (f"; py_trees 2.6 on a {results['py_trees_nodes']}-node tree of the library's "
              f"shape: {k(results['best_py_trees'])}, the agent {results['vs_py_trees']:.2f}× "
              f"its rate (target ≥ 3×)") if "vs_py_trees" in results else ""
    return (f"{spread} over {len(off)} repeat{'s' if len(off) > 1 else ''} of "
            f"{results['ticks']:,} ticks, median {k(results['median_off'])} (trace on: "
            f"{k(results['best_on'])}, {results['best_off'] / results['best_on']:.1f}× slower; "
            f"with the episode table: {k(results['best_table'])}{versus})")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--ticks", type=int, default=20000)
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--vs-py-trees", action="store_true",
                   help="also tick py_trees 2.6 on a tree of the library's shape (the bench extra)")
    recorded.add_flag(p)
    args = p.parse_args()
    if args.vs_py_trees and importlib.util.find_spec("py_trees") is None:
        raise SystemExit("--vs-py-trees needs py_trees: pip install -e '.[bench]'")
    res = measure(args.ticks, args.repeats, args.vs_py_trees)
    best_off, best_on, best_table = res["best_off"], res["best_on"], res["best_table"]
    print(f"grid agent, recording off : {best_off:9.0f} ticks/s (best of {args.repeats}; "
          f"median {res['median_off']:.0f})")
    print(f"grid agent, trace on      : {best_on:9.0f} ticks/s  ratio off/on {best_off / best_on:.2f}")
    print(f"with the episode table    : {best_table:9.0f} ticks/s  ratio off/table "
          f"{best_off / best_table:.2f}")
    print(f"target 30,000 ticks/s     : {'met' if best_off >= 30000 else 'NOT met'}")
    if args.vs_py_trees:
        ratio = res["vs_py_trees"]
        print(f"py_trees, {res['py_trees_nodes']} nodes       : {res['best_py_trees']:9.0f} ticks/s  "
              f"agent / py_trees {ratio:.2f} (median of the repeats' ratios; target >= 3: "
              f"{'met' if ratio >= 3 else 'NOT met'})")
    if args.record:
        recorded.record("bench_grid", res)


if __name__ == "__main__":
    main()
