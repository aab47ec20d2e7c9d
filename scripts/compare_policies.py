"""Compare policies on the pet's forage task: the structural agent, a random policy and any
Gymnasium-compatible policy by import path, on the same seeds.

Prints, per policy and seed and as each policy's mean: the return (the undiscounted sum of the
env's default reward, ``comfort``: 1 - drive / sqrt(number of needs) per tick), the mean drive,
the share of ticks each need spent above its on-threshold, and dock visits (and play bouts) per
1000 ticks.

Usage: python scripts/compare_policies.py [--body grid|mujoco] [--seeds 0-4] [--ticks 2000]
           [--room NAME] [--config FILE] [--policy module:attr ...]

``--policy module:attr`` names a factory called with the Gymnasium env that returns a callable
``obs -> action`` or an object with ``predict(obs)`` (Stable-Baselines3); repeat it to add more.
"""

from __future__ import annotations

import argparse
import os
import sys
import time

os.environ.setdefault("MUJOCO_GL", "egl")  # before mujoco is imported: headless

from embodied_pet.config import body_kind as config_body_kind
from embodied_pet.envs.policy_table import on_thresholds, play_policies, table
from embodied_pet.envs.task import task_config
from embodied_pet.errors import ConfigError
from embodied_pet.validate import parse_seeds


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--body", default="grid")
    p.add_argument("--seeds", default="0-2")
    p.add_argument("--ticks", type=int, default=2000)
    p.add_argument("--room")
    p.add_argument("--config")
    p.add_argument("--policy", action="append", default=[],
                   help="module:attr of a policy factory (repeatable)")
    args = p.parse_args()
    try:
        seeds = parse_seeds(args.seeds)
        cfg = task_config(args.config, body=args.body, room=args.room, ticks=args.ticks)
        start = time.perf_counter()
        episodes = play_policies(["structural", "random", *args.policy], args.body, seeds, args.ticks,
                           room=args.room, config=args.config)
    except ConfigError as exc:
        print(f"compare_policies: error: {exc}", file=sys.stderr)
        return 2
    thresholds = on_thresholds(cfg)
    kind = config_body_kind(cfg)
    room = cfg[kind.name][kind.room_field]
    print(f"{kind.name} pet, room {room}, seeds {args.seeds}, up to {args.ticks} ticks "
          f"({time.perf_counter() - start:.0f} s)")
    print(table(episodes, thresholds))
    return 0


if __name__ == "__main__":
    sys.exit(main())
