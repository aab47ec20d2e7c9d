"""The grid world: smell fields, movement around walls, the hopping toy."""

import pytest

from embodied_pet.bodies.grid.body import GridBody
from embodied_pet.bodies.grid.world import GridLayout, GridWorld, wall_layout
from embodied_pet.core.outcomes import Result


def test_smell_is_half_next_to_food_and_falls_with_distance():
    world = GridWorld(GridLayout())
    field = world.food_distance
    food = GridLayout().food[0]
    assert world.smell(field, (food[0] + 1, food[1])) == 0.5
    assert world.smell(field, (food[0] + 1, food[1] + 1)) == 0.5
    far = world.smell(field, (food[0], food[1] + 5))
    assert 0.0 < far < world.smell(field, (food[0], food[1] + 4)) < 0.5


def test_smell_follows_the_path_around_a_wall():
    lay = wall_layout()
    world = GridWorld(lay)
    # straight above a food cell, behind the wall: the path runs round the gap at x = 15
    behind = (3, 7)
    below = (3, 5)
    assert world.food_distance[behind] > world.food_distance[below] + 2
    assert world.food_distance[behind] >= abs(15 - 3) + 1


def test_every_smell_is_within_0_and_half():
    world = GridWorld(wall_layout())
    for x in range(world.layout.width):
        for y in range(world.layout.height):
            assert 0.0 <= world.smell(world.food_distance, (x, y)) <= 0.5


def test_a_diagonal_move_past_a_corner_slides_along_the_free_axis():
    lay = GridLayout(walls=((6, 5),), agent_start=(5, 5))
    body = GridBody(lay)
    body.primitives["p3"].initiate()
    body.primitives["p5"].initiate()
    body.tick()
    assert body.cell == (5, 6)
    assert body.primitives["p3"].read() == Result(0)
    assert body.primitives["p5"].read() == Result(1)


def test_a_free_diagonal_move_takes_one_tick_and_costs_one_move():
    body = GridBody(GridLayout(agent_start=(5, 5)))
    body.primitives["p4"].initiate()
    body.primitives["p6"].initiate()
    body.tick()
    assert body.cell == (4, 4)
    assert body.need("hunger") == pytest.approx(0.01)


def test_the_toy_hops_to_a_free_neighbour_when_the_agent_is_on_it():
    lay = GridLayout(toy_start=(5, 6), agent_start=(5, 5))
    body = GridBody(lay, seed=3)
    body.primitives["p5"].initiate()
    body.tick()
    assert body.activity == "playing"
    assert body.toy != (5, 6)
    assert max(abs(body.toy[0] - 5), abs(body.toy[1] - 6)) == 1
    assert body.world.passable(body.toy)


@pytest.mark.parametrize("kwargs,match", [
    ({"food": ((30, 1),)}, "outside"),
    ({"agent_start": (3, 1)}, "agent_start"),
    ({"smell_decay": 1.5}, "smell_decay"),
])
def test_bad_layouts_are_rejected_naming_the_value(kwargs, match):
    with pytest.raises(ValueError, match=match):
        GridLayout(**kwargs)
