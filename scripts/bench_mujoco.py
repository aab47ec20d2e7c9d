"""Benchmark: a MuJoCo episode's wall time against the raw physics it steps (aim: ratio <= 1.15).

Per repeat, interleaved because the machine's speed drifts:

- *episode*: ``runner.build(cfg, record_trace=False)`` then ``runner.step`` for every tick (no
  video, no rerun, no trace), timed;
- *raw*: the same compiled model stepped with ``mujoco.mj_step`` for ticks x steps-per-tick
  steps, replaying the controls the episode sent (so the physics, contacts included, is the same
  trajectory), in chunks of ``control_substeps`` as the body steps it;
- *split* (a separate, instrumented run): time in ``mj_step`` (the body's ``drive.step``: physics),
  the rest of the body's tick (sensing: the drive controller's loop, odor, battery, health), the agent's tick outside the
  body (steps: arbiter, executor, primitives) and ``runner.step`` outside the agent (recording:
  the episode table row). The instrumentation wraps functions from outside; the package's hot
  path carries no timing code.

Usage: python scripts/bench_mujoco.py [--ticks N] [--repeats R] [--seed S]
"""

from __future__ import annotations

import argparse
import copy
import os
import statistics
import time
from collections.abc import Callable
from typing import Any

os.environ.setdefault("MUJOCO_GL", "egl")  # before mujoco is imported: headless

import mujoco

from embodied_pet import config, runner


def _config(ticks: int, seed: int) -> dict[str, Any]:
    return config.validate({**config.defaults(), "ticks": ticks, "seed": seed})


def record_controls(ticks: int, seed: int) -> tuple[mujoco.MjModel, mujoco.MjData, list]:
    """The model, its start state and the episode's (ctrl, nstep) sequence."""
    ep = runner.build(_config(ticks, seed), record_trace=False)
    m, d = ep.body._m, ep.body._d
    start = copy.copy(d)
    calls: list[tuple[list[float], int]] = []

    def recording_step(m: mujoco.MjModel, d: mujoco.MjData, nstep: int = 1) -> None:
        calls.append((d.ctrl.tolist(), nstep))
        mujoco.mj_step(m, d, nstep)

    ep.body.drive.step = recording_step
    for _ in range(ticks):
        runner.step(ep)
    return m, start, calls


def time_episode(ticks: int, seed: int) -> float:
    ep = runner.build(_config(ticks, seed), record_trace=False)
    start = time.perf_counter()
    for _ in range(ticks):
        runner.step(ep)
    return time.perf_counter() - start


def time_raw(m: mujoco.MjModel, start: mujoco.MjData, calls: list) -> float:
    d = copy.copy(start)
    ctrl, step = d.ctrl, mujoco.mj_step
    t0 = time.perf_counter()
    for values, nstep in calls:
        ctrl[:] = values
        step(m, d, nstep)
    return time.perf_counter() - t0


def _timed(fn: Callable[..., Any], bucket: list[float]) -> Callable[..., Any]:
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        t0 = time.perf_counter()
        try:
            return fn(*args, **kwargs)
        finally:
            bucket[0] += time.perf_counter() - t0
    return wrapper


def split(ticks: int, seed: int) -> dict[str, float]:
    """Seconds in physics, sensing, steps and recording over one instrumented episode."""
    ep = runner.build(_config(ticks, seed), record_trace=False)
    physics, body_tick, agent_tick = [0.0], [0.0], [0.0]

    ep.body.drive.step = _timed(mujoco.mj_step, physics)
    ep.body.tick = _timed(ep.body.tick, body_tick)  # type: ignore[method-assign]
    ep.agent.tick = _timed(ep.agent.tick, agent_tick)  # type: ignore[method-assign]
    t0 = time.perf_counter()
    for _ in range(ticks):
        runner.step(ep)
    total = time.perf_counter() - t0
    return {"physics": physics[0], "sensing": body_tick[0] - physics[0],
            "steps": agent_tick[0] - body_tick[0], "recording": total - agent_tick[0],
            "total": total}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--ticks", type=int, default=2000)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args()
    m, start, calls = record_controls(args.ticks, args.seed)
    steps = sum(n for _, n in calls)
    episode, raw = [], []
    for _ in range(args.repeats):  # interleaved: the machine's speed drifts
        episode.append(time_episode(args.ticks, args.seed))
        raw.append(time_raw(m, start, calls))
    ratios = [e / r for e, r in zip(episode, raw)]
    print(f"{args.ticks} ticks, {steps} mj_step steps in {len(calls)} calls "
          f"({steps / args.ticks:.0f} per tick), mujoco {mujoco.__version__}")
    print(f"episode  best {min(episode):.3f} s  median {statistics.median(episode):.3f} s")
    print(f"raw      best {min(raw):.3f} s  median {statistics.median(raw):.3f} s "
          f"({steps / min(raw):,.0f} steps/s)")
    print(f"ratio    best {min(episode) / min(raw):.3f}  median {statistics.median(ratios):.3f}"
          f"  (target <= 1.15)")
    parts = split(args.ticks, args.seed)
    total = parts.pop("total")
    print("split (instrumented run): " + ", ".join(
        f"{k} {v:.3f} s ({100 * v / total:.1f}%)" for k, v in parts.items()))
    per_tick = {k: 1e6 * v / args.ticks for k, v in parts.items()}
    print("per tick: " + ", ".join(f"{k} {v:.0f} us" for k, v in per_tick.items()))


if __name__ == "__main__":
    main()
