"""Benchmark: ticks/s of the env driven by the structural policy vs `embodied-pet run` (aim >= 0.9).

The two run the same episode (body, seed, ticks) side by side, **tick by tick**: each tick of
the run is followed (on odd ticks: preceded) by the same tick of the env, and each side's
ticks are timed apart. The machine's speed drifts by tens of percent over seconds; lock-step
puts both sides under the same drift, so their ratio holds where episode-by-episode timings
do not.

- *run*: the configuration ``embodied-pet run --body B --seed S --ticks N --no-video
  --no-rerun`` resolves to (the CLI's own parser), ``runner.build`` then ``runner.step`` for
  every tick and ``agent.close()``: the run's episode, trace and episode table included (writing
  the run folder is not);
- *env*: ``gymnasium.make("embodied_pet/Pet-v0", ...)`` (made once), ``reset(seed=S)`` (builds
  the body), then for every tick ``StructuralPolicy`` on the observation, ``env.step`` through
  Gymnasium's wrappers and an ``EpisodeLog`` row, then ``policy.close()``: the same work
  plus the interface.

Both must write the same episode.csv; the script says so and prints ticks/s and env/run per
repeat and their median, per body (both by default, one after the other).

Usage: python scripts/bench_envs.py [--bodies mujoco grid] [--ticks N] [--repeats R] [--seed S]
       [--record]
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from typing import Any

os.environ.setdefault("MUJOCO_GL", "egl")  # before mujoco is imported: headless

import gymnasium
import recorded

from embodied_pet import cli, runner
from embodied_pet.envs import ENV_ID, EpisodeLog, StructuralPolicy
from embodied_pet.envs.gym import task_of

WHAT = ("ticks/s of the Gymnasium env driven by `StructuralPolicy` (with the episode rows) vs. "
        "`embodied-pet run --no-video --no-rerun`'s episode, same body, seed and ticks, run in "
        "lock-step tick by tick, and the same episode.csv (aim ≥ 0.9)")


def lockstep(cfg: dict, env: gymnasium.Env, seed: int) -> tuple[float, float, bool]:
    """(run seconds, env seconds, same episode.csv) of one episode run side by side."""
    clock = time.perf_counter
    t0 = clock()
    ep = runner.build(cfg)
    t1 = clock()
    policy = StructuralPolicy()
    obs, _ = env.reset(seed=seed)
    recorder = EpisodeLog(task_of(env), policy)
    t2 = clock()
    run_s, env_s = t1 - t0, t2 - t1
    for i in range(cfg["ticks"]):
        if i % 2:  # alternate which side goes first
            a = clock()
            obs, *_ = env.step(policy(obs))
            recorder.record()
            b = clock()
            runner.step(ep)
            c = clock()
            env_s, run_s = env_s + b - a, run_s + c - b
        else:
            a = clock()
            runner.step(ep)
            b = clock()
            obs, *_ = env.step(policy(obs))
            recorder.record()
            c = clock()
            run_s, env_s = run_s + b - a, env_s + c - b
    t0 = clock()
    ep.agent.close()
    t1 = clock()
    policy.close()
    t2 = clock()
    run_s, env_s = run_s + t1 - t0, env_s + t2 - t1
    return run_s, env_s, recorder.to_csv() == ep.table.to_csv()


def bench(body: str, ticks: int, repeats: int, seed: int) -> dict[str, Any]:
    """The lock-stepped repeats on one body: prints each, returns their figures."""
    argv = ["run", "--body", body, "--seed", str(seed), "--ticks", str(ticks),
            "--no-video", "--no-rerun"]
    cfg = cli.resolve_config(cli.parser().parse_args(argv))
    env = gymnasium.make(ENV_ID, body=body, seed=seed, ticks=ticks)
    n, ratios, same = ticks, [], True
    runs, envs = [], []
    load = [os.getloadavg()[0]]
    print(f"{body} pet, seed {seed}, {n} ticks, run and env in lock-step")
    print("repeat  embodied-pet run --no-video --no-rerun  env + StructuralPolicy  env/run")
    for r in range(repeats):
        run_s, env_s, equal = lockstep(cfg, env, seed)
        same = same and equal
        runs.append(run_s)
        envs.append(env_s)
        ratios.append(run_s / env_s)  # ticks/s of the env over ticks/s of the run
        print(f"{r + 1:>6}  {n / run_s:>30.0f} ticks/s  {n / env_s:>14.0f} ticks/s  "
              f"{ratios[-1]:>7.3f}")
    env.close()
    load.append(os.getloadavg()[0])
    print(f"median env/run {statistics.median(ratios):.3f} (aim >= 0.9); same episode.csv: "
          f"{'yes' if same else 'NO'}")
    return {"ratios": ratios, "median": statistics.median(ratios), "same_csv": same,
            "run_s": runs, "env_s": envs,
            "run_tick_ms": 1e3 * statistics.median(runs) / n,
            "interface_ms": 1e3 * statistics.median(e - r for r, e in zip(runs, envs)) / n,
            "load": load}


def measured(results: dict[str, Any]) -> str:
    """The README's cell: env/run per body (per repeat, median), the interface's cost per tick."""
    parts = []
    for body, r in results["bodies"].items():
        name = "MuJoCo" if body == "mujoco" else body
        interface, tick = r["interface_ms"], f"{r['run_tick_ms']:.2f} ms"
        size = abs(interface)
        cost = f"{size:.2f} ms" if size >= 0.1 else f"{1e3 * size:.0f} µs"
        costs = (f"the interface costs {cost} of a {tick} tick" if interface >= 0 else
                 f"the env's tick took {cost} less than the run's {tick}")
        ratios = (f"{min(r['ratios']):.2f}–{max(r['ratios']):.2f}, median {r['median']:.2f}"
                  if len(r["ratios"]) > 1 else f"{r['median']:.2f}")
        low, high = f"{min(r['load']):.1f}", f"{max(r['load']):.1f}"
        parts.append(f"{name} {ratios} (load {low if low == high else f'{low}–{high}'} on the "
                     f"{results['cpus']} cores; {costs}"
                     f"{'' if r['same_csv'] else '; episode.csv DIFFERS'})")
    return "; ".join(parts)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--bodies", "--body", nargs="+", default=["mujoco", "grid"])
    p.add_argument("--ticks", type=int, default=2000)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--seed", type=int, default=0)
    recorded.add_flag(p)
    args = p.parse_args()
    results = {body: bench(body, args.ticks, args.repeats, args.seed) for body in args.bodies}
    if args.record:
        recorded.record("bench_envs", {"ticks": args.ticks, "repeats": args.repeats,
                                       "seed": args.seed, "bodies": results})


if __name__ == "__main__":
    main()
