"""Benchmark: a MuJoCo episode's speed against the raw physics it steps, and against raw physics
on the model as it was before issue #7 (aim: the episode simulates >= 2x the seconds per wall
second that raw ``mj_step`` did on the old model).

Per repeat, interleaved because the machine's speed drifts:

- *episode*: ``runner.build(cfg, record_trace=False)`` then ``runner.step`` for every tick (no
  video, no rerun, no trace), timed;
- *raw*: the same compiled model stepped with ``mujoco.mj_step`` for ticks x steps-per-tick
  steps, replaying the controls the episode sent (so the physics, contacts included, is the same
  trajectory), in chunks of ``control_substeps`` as the body steps it;
- *old raw*: the frozen model of before issue #7 (``scripts/fixtures/scene_v1.xml``: dt 0.002,
  no skirting, no sleeping) from the same start, stepped with ``mj_step`` over the same simulated
  time with the same controls (each new step's control held for the old steps it spans);
- *split* (a separate, instrumented run): time in ``mj_step`` (the body's ``drive.step``: physics),
  the rest of the body's tick (sensing: the drive controller's loop, odor, battery, health), the agent's tick outside the
  body (steps: arbiter, executor, primitives) and ``runner.step`` outside the agent (recording:
  the episode table row). The instrumentation wraps functions from outside; the package's hot
  path carries no timing code.

Printed: wall times and simulated seconds per wall second of each, the episode's overhead over
its own raw physics (episode / raw) and its speed-up over the old raw physics (old raw / episode).

Usage: python scripts/bench_mujoco.py [--ticks N] [--repeats R] [--seed S] [--record]
"""

from __future__ import annotations

import argparse
import copy
import os
import statistics
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

os.environ.setdefault("MUJOCO_GL", "egl")  # before mujoco is imported: headless

import mujoco
import recorded

from embodied_pet import config, runner
from embodied_pet.bodies.mujoco.body import MujocoBody

OLD_MODEL = Path(__file__).resolve().parent / "fixtures" / "scene_v1.xml"
WHAT = ("2000-tick MuJoCo episode (no video, no recording): simulated seconds per wall second vs. "
        "raw `mj_step` on the pre-#7 model (`scripts/fixtures/scene_v1.xml`, target ≥ 2×), and vs. "
        "the same raw `mj_step` calls on its own model (was ≤ 1.15), with the split physics / "
        "sensing / steps / recording")


def _pet(ep: runner.Episode) -> MujocoBody:
    assert isinstance(ep.body, MujocoBody)
    return ep.body


def _config(ticks: int, seed: int) -> dict[str, Any]:
    return config.validate({**config.defaults(), "ticks": ticks, "seed": seed})


def record_controls(ticks: int, seed: int) -> tuple[mujoco.MjModel, mujoco.MjData, list]:
    """The model, its start state and the episode's (ctrl, nstep) sequence."""
    ep = runner.build(_config(ticks, seed), record_trace=False)
    body = _pet(ep)
    m, d = body._m, body._d
    start = copy.copy(d)
    calls: list[tuple[list[float], int]] = []

    def recording_step(m: mujoco.MjModel, d: mujoco.MjData, nstep: int = 1) -> None:
        calls.append((d.ctrl.tolist(), nstep))
        mujoco.mj_step(m, d, nstep)

    body.drive.step = recording_step
    for _ in range(ticks):
        runner.step(ep)
    return m, start, calls


def time_episode(ticks: int, seed: int) -> float:
    ep = runner.build(_config(ticks, seed), record_trace=False)
    start = time.perf_counter()
    for _ in range(ticks):
        runner.step(ep)
    return time.perf_counter() - start


def old_model(start: mujoco.MjData, m: mujoco.MjModel) -> tuple[mujoco.MjModel, mujoco.MjData, int]:
    """The frozen old model, its state at the episode's start pose, and old steps per new step."""
    old = mujoco.MjModel.from_xml_path(str(OLD_MODEL))
    d = mujoco.MjData(old)
    for name in ("pet_root", "ball_root", "left_wheel", "right_wheel"):
        d.joint(name).qpos = start.joint(name).qpos
    mujoco.mj_forward(old, d)
    return old, d, round(m.opt.timestep / old.opt.timestep)


def time_raw(m: mujoco.MjModel, start: mujoco.MjData, calls: list, scale: int = 1) -> float:
    d = copy.copy(start)
    ctrl, step = d.ctrl, mujoco.mj_step
    t0 = time.perf_counter()
    for values, nstep in calls:
        ctrl[:] = values
        step(m, d, nstep * scale)
    return time.perf_counter() - t0


def timed(fn: Callable[..., Any], bucket: list[float]) -> Callable[..., Any]:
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

    body = _pet(ep)
    body.drive.step = timed(mujoco.mj_step, physics)
    body.tick = timed(body.tick, body_tick)  # type: ignore[method-assign]
    ep.agent.tick = timed(ep.agent.tick, agent_tick)  # type: ignore[method-assign]
    t0 = time.perf_counter()
    for _ in range(ticks):
        runner.step(ep)
    total = time.perf_counter() - t0
    return {"physics": physics[0], "sensing": body_tick[0] - physics[0],
            "steps": agent_tick[0] - body_tick[0], "recording": total - agent_tick[0],
            "total": total}


def measured(results: dict[str, Any]) -> str:
    """The README's cell: the speed-up over the old raw physics, the overhead over its own, the
    split."""
    seconds, best = results["simulated_s"], results["best"]
    episode, old_raw = seconds / best["episode"], seconds / best["old raw"]
    overhead, cheaper = results["overhead_best"], best["old raw"] / best["raw"]
    than_old = (f"above the old 1.15: the physics got {cheaper:.1f}× cheaper, the Python of a "
                "tick (the controller's loop most of it) less so" if overhead > 1.15 else
                f"within the old 1.15; the physics got {cheaper:.1f}× cheaper")
    total = sum(results["split"].values())
    parts = ", ".join(f"{k} {100 * results['split'][k] / total:.0f}%"
                      for k in ("physics", "sensing", "steps"))
    return (f"{results['speedup_best']:.1f}× the old raw physics ({episode:,.0f} vs {old_raw:,.0f} "
            f"simulated s per wall s); {overhead:.2f} over its own physics ({than_old}); "
            f"{parts}")


def print_times(seconds: float, times: dict[str, list[float]], note: str = "best") -> None:
    """One line per timed thing: its best and median wall time and ``seconds`` simulated per
    wall second at its best (``note`` after it, in parentheses)."""
    for name, values in times.items():
        print(f"{name:8s} best {min(values):.3f} s  median {statistics.median(values):.3f} s  "
              f"{seconds / min(values):,.0f} simulated s per wall s ({note})")


def print_split(parts: dict[str, float]) -> float:
    """Prints the instrumented run's split and returns its total, which ``parts`` loses (the
    shares' base)."""
    total = parts.pop("total")
    print("split (instrumented run): " + ", ".join(
        f"{k} {v:.3f} s ({100 * v / total:.1f}%)" for k, v in parts.items()))
    return total


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--ticks", type=int, default=2000)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--seed", type=int, default=0)
    recorded.add_flag(p)
    args = p.parse_args()
    m, start, calls = record_controls(args.ticks, args.seed)
    old, old_start, scale = old_model(start, m)
    steps = sum(n for _, n in calls)
    seconds = steps * m.opt.timestep
    episode, raw, old_raw = [], [], []
    for _ in range(args.repeats):  # interleaved: the machine's speed drifts
        episode.append(time_episode(args.ticks, args.seed))
        raw.append(time_raw(m, start, calls))
        old_raw.append(time_raw(old, old_start, calls, scale))
    print(f"{args.ticks} ticks = {seconds:.0f} s simulated; {steps} mj_step steps of "
          f"{m.opt.timestep:g} s in {len(calls)} calls ({steps / args.ticks:.0f} per tick); "
          f"old model: {steps * scale} steps of {old.opt.timestep:g} s; mujoco {mujoco.__version__}")
    print_times(seconds, {"episode": episode, "raw": raw, "old raw": old_raw})
    overhead = [e / r for e, r in zip(episode, raw)]
    speedup = [o / e for o, e in zip(old_raw, episode)]
    print(f"episode / raw (overhead over its own physics): best {min(episode) / min(raw):.3f}  "
          f"median {statistics.median(overhead):.3f}")
    print(f"speed-up of the episode over the old raw physics: best "
          f"{min(old_raw) / min(episode):.2f}x  median {statistics.median(speedup):.2f}x  "
          f"(target >= 2)")
    parts = split(args.ticks, args.seed)
    total = print_split(parts)
    per_tick = {k: 1e6 * v / args.ticks for k, v in parts.items()}
    print("per tick: " + ", ".join(f"{k} {v:.0f} us" for k, v in per_tick.items()))
    if args.record:
        recorded.record("bench_mujoco", {
            "ticks": args.ticks, "repeats": args.repeats, "seed": args.seed,
            "mujoco": mujoco.__version__, "simulated_s": seconds, "steps": steps,
            "old_steps": steps * scale,
            "times": {"episode": episode, "raw": raw, "old raw": old_raw},
            "best": {"episode": min(episode), "raw": min(raw), "old raw": min(old_raw)},
            "overhead_best": min(episode) / min(raw),
            "overhead_median": statistics.median(overhead),
            "speedup_best": min(old_raw) / min(episode),
            "speedup_median": statistics.median(speedup),
            "split": parts, "split_total": total})


if __name__ == "__main__":
    main()
