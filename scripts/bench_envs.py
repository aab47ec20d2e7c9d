"""Benchmark: ticks/s of the env driven by the structural policy vs `embodied-pet run` (aim >= 0.9).

Per repeat, interleaved because the machine's speed drifts, on the same body, seed and ticks:

- *run*: the configuration ``embodied-pet run --body B --seed S --ticks N --no-video
  --no-rerun`` resolves to (the CLI's own parser), ``runner.build`` then ``runner.step`` for
  every tick and ``agent.close()``: the run's episode, trace and episode table included (writing
  the run folder is not);
- *env*: ``envs.episode.play`` on ``gymnasium.make("embodied_pet/Pet-v0", ...)`` (made once):
  ``reset(seed=S)`` builds the body, then for every tick ``StructuralPolicy`` on the
  observation, ``env.step`` through Gymnasium's wrappers and an ``EpisodeRecorder`` row, then
  ``policy.close()``: the same work plus the interface.

Both must give the same episode.csv; the script says so and prints ticks/s and env/run.

Usage: python scripts/bench_envs.py [--body mujoco|grid] [--ticks N] [--repeats R] [--seed S]
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

os.environ.setdefault("MUJOCO_GL", "egl")  # before mujoco is imported: headless

import gymnasium

from embodied_pet import cli, runner
from embodied_pet.envs import ENV_ID, StructuralPolicy
from embodied_pet.envs.episode import play


def time_run(cfg: dict) -> tuple[float, str]:
    start = time.perf_counter()
    ep = runner.build(cfg)
    for _ in range(cfg["ticks"]):
        runner.step(ep)
    ep.agent.close()
    return time.perf_counter() - start, ep.table.to_csv()


def time_env(env: gymnasium.Env, seed: int) -> tuple[float, str]:
    policy = StructuralPolicy()
    start = time.perf_counter()
    played = play(env, policy, seed)
    return time.perf_counter() - start, played.table.to_csv()


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--body", default="mujoco")
    p.add_argument("--ticks", type=int, default=2000)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args()
    argv = ["run", "--body", args.body, "--seed", str(args.seed), "--ticks", str(args.ticks),
            "--no-video", "--no-rerun"]
    cfg = cli.resolve_config(cli.parser().parse_args(argv))
    env = gymnasium.make(ENV_ID, body=args.body, seed=args.seed, ticks=args.ticks)
    run_s, env_s, same = [], [], True
    for _ in range(args.repeats):  # interleaved: the machine's speed drifts
        t, run_csv = time_run(cfg)
        run_s.append(t)
        t, env_csv = time_env(env, args.seed)
        env_s.append(t)
        same = same and env_csv == run_csv
    env.close()
    n = args.ticks
    ratios = [r / e for r, e in zip(run_s, env_s)]  # ticks/s env over ticks/s run
    print(f"{args.body} pet, seed {args.seed}, {n} ticks, {args.repeats} interleaved repeats; "
          f"same episode.csv: {'yes' if same else 'NO'}")
    print(f"embodied-pet run --no-video --no-rerun  best {n / min(run_s):8.0f} ticks/s  "
          f"median {n / statistics.median(run_s):8.0f} ticks/s")
    print(f"env + StructuralPolicy                  best {n / min(env_s):8.0f} ticks/s  "
          f"median {n / statistics.median(env_s):8.0f} ticks/s")
    print(f"env / run                               best {min(run_s) / min(env_s):8.3f}         "
          f"median {statistics.median(ratios):8.3f}  (aim >= 0.9)")


if __name__ == "__main__":
    main()
