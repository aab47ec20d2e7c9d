"""Play metrics of headless episodes: how well each body plays, per episode and in summary.

For every (body, room, seed) it runs an episode through ``runner.build`` / ``runner.step`` (no
video, no recording) and prints:

- ``eff``: play efficiency, ticks with activity ``playing`` / ticks with the play process active;
- ``corner``: share of ticks the ball's centre lies within 0.4 m of two walls (MuJoCo);
- ``cells``: distinct 0.5 m cells of the pet's position on playing ticks, and ``top`` the largest
  cell's share of the playing ticks (grid: 2 x 2 cells, the same 0.5 m);
- ``on``: process activations (``process_on`` trace events), hunger/play;
- ``hmax``: the largest hunger; ``idle``: the longest stretch with neither process active;
  ``dry``: the longest stretch with play active and no playing;
- ``travel``: metres the ball's centre travelled (MuJoCo); ``detours``: S3 ``recompose``
  adaptations while play was active.

Usage: python scripts/play_metrics.py [--body mujoco|grid] [--rooms default small ...]
       [--seeds 0 1 ...] [--ticks 2000] [--out results.jsonl]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import sys
import time
from collections import Counter
from typing import Any

os.environ.setdefault("MUJOCO_GL", "egl")

from embodied_pet import config, runner

CORNER = 0.4  # m from two walls
CELL = 0.5  # m


def episode(body: str, room: str, seed: int, ticks: int) -> runner.Episode:
    cfg = config.defaults()
    cfg.update(body=body, ticks=ticks, seed=seed, trace_detail=False)
    if body == "mujoco":
        cfg["mujoco"]["room"] = room
    ep = runner.build(config.validate(cfg))
    for _ in range(ticks):
        runner.step(ep)
    return ep


def _longest(flags: list[bool]) -> int:
    run = best = 0
    for f in flags:
        run = run + 1 if f else 0
        best = max(best, run)
    return best


def metrics(ep: runner.Episode) -> dict[str, Any]:
    """The figures above for one finished episode."""
    t = ep.table
    cols = {c: t.column(c) for c in t.columns}
    act, play_on, hunger_on = cols["activity"], cols["play_active"], cols["hunger_active"]
    playing = [a == "playing" for a in act]
    active = sum(play_on)
    mujoco = "ball_x" in cols
    cell = CELL if mujoco else 2.0
    cells = Counter((math.floor(x / cell), math.floor(y / cell))
                    for x, y, p in zip(cols["x"], cols["y"], playing) if p)
    n_play = sum(playing)
    ons = Counter(e["process"] for e in ep.trace.of_kind("process_on"))
    out: dict[str, Any] = {
        "eff": sum(p and a for p, a in zip(playing, play_on)) / active if active else float("nan"),
        "playing": n_play, "play_active": active,
        "cells": len(cells), "top": max(cells.values()) / n_play if n_play else 1.0,
        "on_hunger": ons["hunger"], "on_play": ons["play"], "hmax": max(cols["hunger"]),
        "idle": _longest([not (h or p) for h, p in zip(hunger_on, play_on)]),
        "dry": _longest([a and not p for a, p in zip(play_on, playing)]),
        "detours": sum(1 for e in ep.trace.of_kind("adaptation")
                       if e.get("process") == "play" and e["action"] == "recompose"),
    }
    if mujoco:
        sx, sy = (s / 2 for s in ep.body.spec.size)
        bx, by = cols["ball_x"], cols["ball_y"]
        out["corner"] = sum(sx - abs(x) < CORNER and sy - abs(y) < CORNER
                            for x, y in zip(bx, by)) / len(bx)
        out["travel"] = sum(math.hypot(x1 - x0, y1 - y0)
                            for x0, y0, x1, y1 in zip(bx, by, bx[1:], by[1:]))
    return out


def line(tag: str, m: dict[str, Any]) -> str:
    text = (f"{tag:<24} eff {m['eff']:.2f} cells {m['cells']:2d} top {m['top']:.2f} "
            f"on {m['on_hunger']:2d}/{m['on_play']:2d} hmax {m['hmax']:.2f} idle {m['idle']:3d} "
            f"dry {m['dry']:4d} detours {m['detours']:3d}")
    if "corner" in m:
        text += f" corner {m['corner']:.2f} travel {m['travel']:5.1f} m"
    return text


def summary(tag: str, rows: list[dict[str, Any]]) -> str:
    eff = [r["eff"] for r in rows]
    text = (f"{tag:<24} eff median {statistics.median(eff):.2f} min {min(eff):.2f} | "
            f"cells min {min(r['cells'] for r in rows)} top max {max(r['top'] for r in rows):.2f}"
            f" | on min {min(r['on_hunger'] for r in rows)}/{min(r['on_play'] for r in rows)}"
            f" | hmax {max(r['hmax'] for r in rows):.2f} | idle max {max(r['idle'] for r in rows)}"
            f" | dry max {max(r['dry'] for r in rows)}")
    if "corner" in rows[0]:
        text += (f" | corner max {max(r['corner'] for r in rows):.2f} median "
                 f"{statistics.median(r['corner'] for r in rows):.2f}"
                 f" | travel median {statistics.median(r['travel'] for r in rows):.1f} m")
    return text


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--body", default="mujoco", choices=("mujoco", "grid"))
    p.add_argument("--rooms", nargs="+", default=["default"])
    p.add_argument("--seeds", type=int, nargs="+", default=list(range(8)))
    p.add_argument("--ticks", type=int, default=2000)
    p.add_argument("--out", help="append one JSON line per episode to this file")
    args = p.parse_args()
    rooms = args.rooms if args.body == "mujoco" else ["grid"]
    for room in rooms:
        rows = []
        for seed in args.seeds:
            t0 = time.perf_counter()
            try:
                m = metrics(episode(args.body, room, seed, args.ticks))
            except Exception as exc:  # a SimulationError is a result too
                print(f"{room} seed {seed}: {type(exc).__name__}: {exc}", flush=True)
                continue
            m.update(room=room, seed=seed, wall=time.perf_counter() - t0)
            rows.append(m)
            print(line(f"{room} seed {seed}", m), flush=True)
            if args.out:
                with open(args.out, "a") as f:
                    f.write(json.dumps(m) + "\n")
        if rows:
            print(summary(f"{room} {len(rows)} seeds", rows), flush=True)
    sys.stdout.flush()


if __name__ == "__main__":
    main()
