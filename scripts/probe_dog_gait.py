"""Probe: how repeatable one move tick of the dog (dm_control's quadruped) is, per tick length, and
how fast a walking episode runs against the raw physics it steps.

Repeatability, per tick length (side by side in one run): from each start heading the dog is put
upright in the standalone scene (``quadruped.build_scene``), stands 1 s, then makes ``--moves``
moves in a seeded random order of the 4 axis directions and the 4 diagonals, holding the start
heading. Per move: the torso's displacement along the commanded direction and across it, the
heading change, and the lowest uprightness (the torso z axis's world z) over its control periods.
Printed per group (axes, diagonals, each direction): mean ± sd.

Speed (default gait, ``TICK_SECONDS``): ``--speed-moves`` moves in random directions with no
callback, timed (a new walker each time: no plan cached at the start); then the same model from the same state stepped with ``mujoco.mj_step`` in the
same control periods with the same servo inputs replayed (the same trajectory: the final qpos is
checked identical), and raw ``mj_step`` in one call over the same simulated time. Interleaved,
``--repeats`` times, best of each.

Usage: python scripts/probe_dog_gait.py [--ticks 0.5 1.0 1.5] [--set NAME=VALUE ...]
       [--moves N] [--headings H ...] [--speed-moves N] [--repeats R] [--seed S]
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import os
import statistics
import time
from typing import Any

os.environ.setdefault("MUJOCO_GL", "egl")  # before mujoco is imported: headless

import mujoco
import numpy as np
from dm_control import mjcf

from embodied_pet.bodies.dog import quadruped
from embodied_pet.bodies.dog.gait import GaitParams
from embodied_pet.bodies.dog.walker import TICK_SECONDS, Walker

DIRECTIONS = ((1, 0), (0, 1), (-1, 0), (0, -1), (1, 1), (-1, 1), (-1, -1), (1, -1))
SHORT_PERIOD = 0.42
"""The gait period used for ticks too short for the default gait (it needs 0.765 s)."""


@dataclasses.dataclass
class Move:
    direction: tuple[int, int]
    along: float
    across: float
    turn: float  # heading change, rad
    lowest: float  # lowest uprightness


def _fresh(params: GaitParams, heading: float) -> tuple[Any, Walker]:
    scene = quadruped.build_scene()
    physics = mjcf.Physics.from_mjcf_model(scene.root)
    quadruped.place_upright(physics, scene.prefix, 0.0, 0.0, heading, params)
    walker = Walker(physics, scene.prefix, params)
    walker.rest(1.0)
    return physics, walker


def measure(params: GaitParams, seconds: float, headings: list[float], moves: int,
            seed: int) -> list[Move]:
    """Moves in random directions from each start heading (see the module)."""
    out: list[Move] = []
    rng = np.random.default_rng(seed)
    for heading in headings:
        _, walker = _fresh(params, heading)
        order = [DIRECTIONS[i % 8] for i in range(moves)]
        rng.shuffle(order)  # type: ignore[arg-type]
        for dx, dy in order:
            x0, y0, _ = walker.position()
            h0 = walker.heading()
            lowest = [walker.uprightness()]

            def sample(w: Walker = walker, low: list[float] = lowest) -> None:
                low.append(w.uprightness())

            walker.move((dx, dy), seconds, sample)
            x1, y1, _ = walker.position()
            norm = math.hypot(dx, dy)
            ux, uy = dx / norm, dy / norm
            ex, ey = x1 - x0, y1 - y0
            turn = (walker.heading() - h0 + math.pi) % (2 * math.pi) - math.pi
            out.append(Move((dx, dy), ex * ux + ey * uy, -ex * uy + ey * ux, turn, min(lowest)))
    return out


def _stat(values: list[float], scale: float = 1.0, digits: int = 3) -> str:
    mean = statistics.fmean(values) * scale
    sd = statistics.pstdev(values) * scale
    return f"{mean:+.{digits}f} ± {sd:.{digits}f}"


def report(label: str, results: list[Move]) -> None:
    groups: list[tuple[str, list[Move]]] = [
        ("axes", [m for m in results if 0 in m.direction]),
        ("diagonals", [m for m in results if 0 not in m.direction]),
        ("all", results)]
    groups += [(f"({d[0]:+d},{d[1]:+d})", [m for m in results if m.direction == d])
               for d in DIRECTIONS]
    print(f"\n{label}")
    print(f"  {'moves':<10} {'n':>3}  {'along (m)':>15}  {'across (m)':>15}  "
          f"{'turn (deg)':>13}  {'min upright':>11}")
    for name, group in groups:
        if not group:
            continue
        print(f"  {name:<10} {len(group):>3}  {_stat([m.along for m in group]):>15}  "
              f"{_stat([m.across for m in group]):>15}  "
              f"{_stat([m.turn for m in group], math.degrees(1), 2):>13}  "
              f"{min(m.lowest for m in group):>11.3f}")


def speed(moves: int, repeats: int, seed: int) -> None:
    """Walking episode against raw ``mj_step`` with the same servo inputs (see the module)."""
    params = GaitParams()
    physics, walker = _fresh(params, 0.0)
    m, d = physics.model.ptr, physics.data.ptr
    start = mujoco.MjData(m)
    mujoco.mj_copyData(start, m, d)
    rng = np.random.default_rng(seed)
    directions = [DIRECTIONS[i] for i in rng.integers(0, 8, moves)]
    servos, n = walker.index.servos, walker.control_steps
    recorded: list[np.ndarray] = []
    for direction in directions:  # record the inputs once (the run is deterministic)
        walker.move(direction, on_period=lambda: recorded.append(d.ctrl[servos].copy()))
    walked = d.qpos.copy()
    inputs = np.array(recorded)
    simulated = len(inputs) * walker.control_period
    best = {"walking": math.inf, "replay": math.inf, "raw": math.inf}
    for _ in range(repeats):
        mujoco.mj_copyData(d, m, start)
        walker = Walker(physics, walker.prefix, params, heading=walker.heading_target)  # cold cache
        t0 = time.perf_counter()
        for direction in directions:
            walker.move(direction)
        best["walking"] = min(best["walking"], time.perf_counter() - t0)
        assert np.array_equal(d.qpos, walked), "the walking episode is not deterministic"
        mujoco.mj_copyData(d, m, start)
        t0 = time.perf_counter()
        for row in inputs:
            d.ctrl[servos] = row
            mujoco.mj_step(m, d, n)
        best["replay"] = min(best["replay"], time.perf_counter() - t0)
        same = np.array_equal(d.qpos, walked)
        mujoco.mj_copyData(d, m, start)
        t0 = time.perf_counter()
        mujoco.mj_step(m, d, len(inputs) * n)
        best["raw"] = min(best["raw"], time.perf_counter() - t0)
    print(f"\nspeed: {moves} moves of {TICK_SECONDS} s in random directions = {simulated:.0f} "
          f"simulated s, best of {repeats}")
    for name, wall in best.items():
        print(f"  {name:<8} {wall:6.2f} s wall  {simulated / wall:6.1f} sim-s/wall-s")
    print(f"  walking / replay {best['walking'] / best['replay']:.3f}; walking / one-call raw "
          f"{best['walking'] / best['raw']:.3f}; replay reproduces the walk exactly: {same}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0] if __doc__ else None)
    parser.add_argument("--ticks", type=float, nargs="*", default=[0.5, 1.0, 1.5, 2.0])
    parser.add_argument("--set", nargs="*", default=[], metavar="NAME=VALUE",
                        help="GaitParams overrides")
    parser.add_argument("--moves", type=int, default=32, help="moves per start heading")
    parser.add_argument("--headings", type=float, nargs="+", default=[0.0, 0.7, 2.0, -2.6],
                        help="start headings, rad")
    parser.add_argument("--speed-moves", type=int, default=200)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    overrides = {k: float(v) for k, v in (item.split("=", 1) for item in args.set)}
    base = GaitParams(**overrides)  # type: ignore[arg-type]
    print(f"gait: {base}")
    for seconds in args.ticks:
        params = base
        if seconds < params.shortest_move():
            params = dataclasses.replace(base, period=SHORT_PERIOD)
        label = (f"tick {seconds} s: {params.steps_in(seconds)} steps, gait period "
                 f"{params.period} s, standing from "
                 f"{(params.steps_in(seconds) - 1) * params.period / 2 + params.swing:.3f} s")
        try:
            results = measure(params, seconds, args.headings, args.moves, args.seed)
        except ValueError as error:
            print(f"\ntick {seconds} s: {error}")
            continue
        report(label, results)
    if args.speed_moves:
        speed(args.speed_moves, args.repeats, args.seed)


if __name__ == "__main__":
    main()
