"""Benchmark: the dog's episode against the raw physics it steps (aim: at least 60 simulated
seconds per wall second headless, and episode / raw at most 1.5).

Per repeat, interleaved because the machine's speed drifts:

- *episode*: ``runner.build(cfg, record_trace=False)`` for ``--body dog``, then ``runner.step``
  for every tick (no video, no rerun, no trace), timed;
- *raw*: the same compiled model stepped with ``mujoco.mj_step`` from the same start, replaying
  the servo inputs the gait sent, in the same chunks (one control period per call), so the
  physics, contacts included, is the same trajectory;
- *split* (a separate, instrumented run): time in ``mj_step`` (physics), the rest of the body's
  tick (the gait's control loop, rangefinders, odor, battery, watchdogs), the agent's tick
  outside the body (steps) and ``runner.step`` outside the agent (recording). The
  instrumentation wraps from outside; the package's hot path carries no timing code.

Usage: python scripts/bench_dog.py [--ticks N] [--repeats R] [--seed S] [--record]
"""

from __future__ import annotations

import argparse
import copy
import os
import statistics
import time
from collections.abc import Callable
from types import SimpleNamespace
from typing import Any

os.environ.setdefault("MUJOCO_GL", "egl")  # before mujoco is imported: headless

import mujoco
import recorded
from bench_mujoco import print_split, print_times, time_raw, timed

from embodied_pet import config, runner
from embodied_pet.bodies.dog import walker
from embodied_pet.bodies.dog.body import DogBody

WHAT = ("600-tick dog episode (no video, no recording): simulated seconds per wall second "
        "(target ≥ 60) and episode / raw `mj_step` replaying its servo inputs on the same model "
        "(target ≤ 1.5), with the split physics / gait and sensing / steps / recording")


def _config(ticks: int, seed: int) -> dict[str, Any]:
    return config.validate(config.for_body({**config.defaults(), "ticks": ticks, "seed": seed},
                                           "dog"))


def _dog(ep: runner.Episode) -> DogBody:
    assert isinstance(ep.body, DogBody)
    return ep.body


def _stepping(step: Callable[..., None]) -> None:
    """The walker's ``mujoco`` with ``mj_step`` replaced by ``step`` (the rest unchanged)."""
    names = {k: getattr(mujoco, k) for k in dir(mujoco) if not k.startswith("__")}
    walker.mujoco = SimpleNamespace(**{**names, "mj_step": step})


def record_controls(ticks: int, seed: int) -> tuple[mujoco.MjModel, mujoco.MjData, list]:
    """The model, its start state and the episode's (ctrl, nstep) sequence."""
    ep = runner.build(_config(ticks, seed), record_trace=False)
    body = _dog(ep)
    m, d = body._m, body._d
    start = copy.copy(d)
    calls: list[tuple[list[float], int]] = []

    def recording_step(m: mujoco.MjModel, d: mujoco.MjData, nstep: int = 1) -> None:
        calls.append((d.ctrl.tolist(), nstep))
        mujoco.mj_step(m, d, nstep)

    _stepping(recording_step)
    try:
        for _ in range(ticks):
            runner.step(ep)
    finally:
        walker.mujoco = mujoco
    return m, start, calls


def time_episode(ticks: int, seed: int) -> float:
    ep = runner.build(_config(ticks, seed), record_trace=False)
    start = time.perf_counter()
    for _ in range(ticks):
        runner.step(ep)
    return time.perf_counter() - start


def split(ticks: int, seed: int) -> dict[str, float]:
    """Seconds in physics, the gait and sensing, steps and recording over one instrumented run."""
    ep = runner.build(_config(ticks, seed), record_trace=False)
    physics, body_tick, agent_tick = [0.0], [0.0], [0.0]
    body = _dog(ep)
    _stepping(timed(mujoco.mj_step, physics))
    body.tick = timed(body.tick, body_tick)  # type: ignore[method-assign]
    ep.agent.tick = timed(ep.agent.tick, agent_tick)  # type: ignore[method-assign]
    try:
        t0 = time.perf_counter()
        for _ in range(ticks):
            runner.step(ep)
        total = time.perf_counter() - t0
    finally:
        walker.mujoco = mujoco
    return {"physics": physics[0], "gait and sensing": body_tick[0] - physics[0],
            "steps": agent_tick[0] - body_tick[0], "recording": total - agent_tick[0],
            "total": total}


def measured(results: dict[str, Any]) -> str:
    """The README's cell: the episode's speed, its overhead over its own physics, the split."""
    seconds, best = results["simulated_s"], results["best"]
    total = sum(results["split"].values())
    parts = ", ".join(f"{k} {100 * v / total:.0f}%" for k, v in results["split"].items())
    return (f"{seconds / best['episode']:,.0f} simulated s per wall s (raw physics "
            f"{seconds / best['raw']:,.0f}); episode / raw {results['overhead_median']:.2f} "
            f"(median); {parts}")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--ticks", type=int, default=600)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--seed", type=int, default=0)
    recorded.add_flag(p)
    args = p.parse_args()
    m, start, calls = record_controls(args.ticks, args.seed)
    steps = sum(n for _, n in calls)
    seconds = steps * m.opt.timestep
    episode, raw = [], []
    for _ in range(args.repeats):  # interleaved: the machine's speed drifts
        episode.append(time_episode(args.ticks, args.seed))
        raw.append(time_raw(m, start, calls))
    print(f"{args.ticks} dog ticks = {seconds:.0f} s simulated; {steps} mj_step steps of "
          f"{m.opt.timestep:g} s in {len(calls)} calls; mujoco {mujoco.__version__}")
    print_times(seconds, {"episode": episode, "raw": raw}, "best; target >= 60")
    overhead = [e / r for e, r in zip(episode, raw, strict=True)]
    print(f"episode / raw: best {min(episode) / min(raw):.3f}  median "
          f"{statistics.median(overhead):.3f}  (target <= 1.5)")
    parts = split(args.ticks, args.seed)
    total = print_split(parts)
    if args.record:
        recorded.record("bench_dog", {
            "ticks": args.ticks, "repeats": args.repeats, "seed": args.seed,
            "mujoco": mujoco.__version__, "simulated_s": seconds, "steps": steps,
            "times": {"episode": episode, "raw": raw},
            "best": {"episode": min(episode), "raw": min(raw)},
            "overhead_best": min(episode) / min(raw),
            "overhead_median": statistics.median(overhead),
            "split": parts, "split_total": total})


if __name__ == "__main__":
    main()
