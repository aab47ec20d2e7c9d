"""The grid's toy: it hops the way a body moves, so the pet can always follow it, and play never
livelocks (grid seed 4 used to oscillate beside a food bowl for 1400 ticks without playing)."""

import pytest

from embodied_pet import config, runner
from embodied_pet.bodies.grid.body import GridBody
from embodied_pet.bodies.grid.world import NEIGHBOURS, GridLayout, GridWorld


def test_the_toy_never_hops_past_a_corner_a_body_cannot_cut():
    # food east of the toy: the diagonals (6, 6) and (6, 4) would cut the food cell's corner
    lay = GridLayout(food=((6, 5),), toy_start=(5, 5), agent_start=(5, 4))
    landed = set()
    for seed in range(40):
        body = GridBody(lay, seed=seed)
        body.primitives["p5"].initiate()
        body.tick()
        assert body.activity == "playing"
        landed.add(body.toy)
    assert landed.isdisjoint({(6, 6), (6, 4), (6, 5)})
    assert {(4, 6), (4, 4), (5, 6)} <= landed  # the other neighbours stay possible


def test_after_a_hop_the_pet_can_always_step_onto_the_toy():
    world = GridWorld(GridLayout())
    for cell, targets in world.steps_from.items():
        for target in targets:
            offset = (target[0] - cell[0], target[1] - cell[1])
            assert offset in NEIGHBOURS and world.can_step(cell, offset)


def _play_figures(seed: int) -> tuple[float, int]:
    """(playing ticks / play-active ticks, longest stretch of play active without playing)."""
    cfg = config.validate({**config.defaults(), "body": "grid", "seed": seed,
                           "trace": "summary"})
    ep = runner.build(cfg)
    for _ in range(cfg["ticks"]):
        runner.step(ep)
    active = ep.table.column("play_active")
    playing = [a == "playing" for a in ep.table.column("activity")]
    dry = longest = 0
    for on, play in zip(active, playing):
        dry = dry + 1 if on and not play else 0
        longest = max(longest, dry)
    return sum(a and p for a, p in zip(active, playing)) / sum(active), longest


@pytest.mark.parametrize("seed", [4, 10, 21])
def test_play_does_not_livelock_beside_food(seed):
    efficiency, dry = _play_figures(seed)
    assert dry < 300, f"seed {seed}: {dry} ticks of play without playing"
    assert efficiency >= 0.5
