"""Battery calibration: joules per metre of the MuJoCo pet's drive, and the hunger of a cell.

Prints (1) the drive's energy per metre driving straight at cruise speed (after the start), (2)
the energy per metre and the state of charge per grid cell (0.25 m) of the pet's displacement in
default episodes, over all ticks and over the ticks of movement only, and (3) the
``soc_per_joule`` that makes one cell cost 0.01, from each figure. The
battery model and its constants are documented in ``embodied_pet/bodies/arena/battery.py``.
Usage: python scripts/calibrate_battery.py [--ticks N] [--seeds 0 1 2] [--record]
"""

from __future__ import annotations

import argparse
import math
from typing import Any

import recorded

from embodied_pet import config, runner
from embodied_pet.bodies.mujoco.body import MujocoBody
from embodied_pet.bodies.mujoco.settings import MujocoSettings

CELL = 0.25  # m, one grid cell: the paper's movement step
WHAT = "the battery's cost per grid-cell length: straight, and as moved in episodes"


def straight_joules_per_metre(ticks: int = 12, warmup: int = 2) -> tuple[float, float]:
    """(J/m, m per tick) driving +x at cruise from (-1.6, 0) in the default room."""
    body = MujocoBody(MujocoSettings(start="room", drive_noise=0.0, odor_noise=0.0))
    body.physics.place_pet(-1.6, 0.0, 0.0)
    body.physics.place_ball(0.0, 1.8)
    east = body.primitives["p3"].initiate
    assert east is not None  # p3 is a motor primitive
    for _ in range(warmup):  # accelerate from rest
        east()
        body.tick()
    x0, e0 = body.physics.pet_pose()[0], body.drive_joules
    for _ in range(ticks):
        east()
        body.tick()
    metres = body.physics.pet_pose()[0] - x0
    return (body.drive_joules - e0) / metres, metres / ticks


def episode_joules_per_metre(ticks: int, seed: int) -> dict[str, tuple[float, float]]:
    """(J, metres) over a default episode: over all ticks, and over the ticks of movement
    (activity ``moving``: neither eating nor pushing the ball, and displaced by > 2 cm)."""
    cfg = config.validate({**config.defaults(), "ticks": ticks, "seed": seed})
    ep = runner.build(cfg, record_trace=False)
    body = ep.body
    assert isinstance(body, MujocoBody)
    out = {"all": [0.0, 0.0], "moving": [0.0, 0.0]}
    x, y, _, _ = body.pose()
    for _ in range(ticks):
        joules = body.drive_joules
        runner.step(ep)
        x1, y1, _, _ = body.pose()
        step = (body.drive_joules - joules, math.hypot(x1 - x, y1 - y))
        for key in ("all", "moving") if body.activity == "moving" else ("all",):
            out[key][0] += step[0]
            out[key][1] += step[1]
        x, y = x1, y1
    return {k: (j, m) for k, (j, m) in out.items()}


def measured(results: dict[str, Any]) -> str:
    """The README's cell: the state of charge per cell, straight and over the episodes."""
    eps = results["episodes"]
    return (f"{results['straight']['soc_per_cell']:.3g} straight, "
            f"{eps['all']['soc_per_cell']:.3g} over all ticks of default episodes "
            f"({eps['moving']['soc_per_cell']:.3g} on the ticks of plain movement)")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--ticks", type=int, default=2000)
    p.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    recorded.add_flag(p)
    args = p.parse_args()
    battery = MujocoSettings().battery
    k = battery.soc_per_joule
    jpm, speed = straight_joules_per_metre()
    print(f"battery: soc_per_joule {k:g}, drive_loss_per_metre {battery.drive_loss_per_metre:g} J/m")
    print(f"straight at cruise ({speed:.3f} m per tick): {jpm:.3f} J/m, "
          f"soc per cell {k * jpm * CELL:.4f}, soc_per_joule for 0.01/cell {0.01 / (jpm * CELL):.5f}")
    results: dict[str, Any] = {
        "ticks": args.ticks, "seeds": args.seeds, "soc_per_joule": k,
        "straight": {"joules_per_metre": jpm, "metres_per_tick": speed,
                     "soc_per_cell": k * jpm * CELL, "soc_per_joule_for_001": 0.01 / (jpm * CELL)},
        "episodes": {}}
    totals = {"all": [0.0, 0.0], "moving": [0.0, 0.0]}
    for seed in args.seeds:
        parts = episode_joules_per_metre(args.ticks, seed)
        text = []
        for key, (joules, metres) in parts.items():
            totals[key][0] += joules
            totals[key][1] += metres
            text.append(f"{key} ticks {metres:.0f} m, {joules / metres:.2f} J/m, "
                        f"soc per cell {k * joules / metres * CELL:.4f}")
        print(f"default episode seed {seed} ({args.ticks} ticks): " + "; ".join(text))
    for key, (joules, metres) in totals.items():
        ejpm = joules / metres
        print(f"default episodes, {key} ticks: {ejpm:.3f} J/m, soc per cell {k * ejpm * CELL:.4f},"
              f" soc_per_joule for 0.01/cell {0.01 / (ejpm * CELL):.5f}; "
              f"/ straight {ejpm / jpm:.2f}")
        results["episodes"][key] = {"joules": joules, "metres": metres, "joules_per_metre": ejpm,
                                    "soc_per_cell": k * ejpm * CELL,
                                    "soc_per_joule_for_001": 0.01 / (ejpm * CELL),
                                    "over_straight": ejpm / jpm}
    if args.record:
        recorded.record("calibrate_battery", results)


if __name__ == "__main__":
    main()
