"""The dog as a body: the paper's primitives walk it, its senses and battery, its room, the
watchdogs, determinism. Short episodes (long ones belong in validate)."""

from __future__ import annotations

import math

import pytest

from embodied_pet import config, runner
from embodied_pet.bodies.arena import odor
from embodied_pet.bodies.arena.models import BALL_RADIUS
from embodied_pet.bodies.dog.body import FOOTPRINT, FREE_MOVE, SKIRTING, DogBody
from embodied_pet.bodies.dog.quadruped import LEGS, place_upright
from embodied_pet.bodies.dog.settings import ROOM_SCALE, DogSettings
from embodied_pet.errors import ConfigError


@pytest.fixture(scope="module")
def dog() -> DogBody:
    return DogBody(DogSettings(start="room"), seed=0)


def _walk(body: DogBody, axis: tuple[int, int], ticks: int) -> list[tuple[float, float]]:
    out = []
    for _ in range(ticks):
        body._movement.initiate(axis)
        body.tick()
        out.append(body.physics.pet_pose()[:2])
    return out


def test_the_room_is_the_wheeled_pets_scaled_to_the_dog(dog):
    assert dog.spec.size == (4.0 * ROOM_SCALE, 4.0 * ROOM_SCALE)
    assert dog.physics.dock_radius == pytest.approx(0.3 * ROOM_SCALE)
    assert dog.physics.upright() > 0.99 and dog.describe()["scale"] == ROOM_SCALE


def test_a_motor_primitive_walks_the_dog_one_cell_along_its_axis():
    body = DogBody(DogSettings(start="room"), seed=1)
    x0, y0, _ = body.physics.pet_pose()
    _, (x2, y2) = _walk(body, (1, 0), 2)
    assert body._results["p3"].value == 1
    assert x2 - x0 == pytest.approx(2 * FREE_MOVE, abs=0.12) and abs(y2 - y0) < 0.1
    assert body.activity == "moving" and body.physics.upright() > 0.9
    ((_, y3),) = _walk(body, (0, -1), 1)
    assert -FREE_MOVE - 0.1 < y3 - y2 < -0.25  # turning its head round as it goes costs a little
    p8 = body.primitives["p8"].read()
    assert p8.y < -0.9 and abs(p8.x) < 0.35  # the way its legs carried it (bent by the turn)


def test_walking_into_a_wall_is_result_0_the_legs_stay_clear_and_it_walks_away():
    body = DogBody(DogSettings(start="room"), seed=2)
    half = body.spec.size[0] / 2
    positions = _walk(body, (1, 0), 16)
    assert body._results["p3"].value == 0  # the wall stops it
    # its rangefinders stop it before its feet meet the wall (a jammed dog never got away)
    assert max(x for x, _ in positions) < half - FOOTPRINT[0] and body.physics.upright() > 0.8
    x0 = positions[-1][0]
    away = _walk(body, (-1, 0), 3)
    assert body._results["p4"].value == 1 and x0 - away[-1][0] > 2 * FREE_MOVE


def test_a_diagonal_into_a_wall_slides_along_it_the_axis_into_the_wall_blocked():
    body = DogBody(DogSettings(start="room"), seed=2)
    positions = _walk(body, (1, 0), 12)  # up to the east wall
    assert body._results["p3"].value == 0
    x0, y0 = positions[-1]
    _, (x2, y2) = _walk(body, (1, 1), 2)
    assert body._results["p3"].value == 0 and body._results["p5"].value == 1
    assert y2 - y0 > 1.5 * FREE_MOVE and abs(x2 - x0) < 0.15 and body.physics.upright() > 0.9


def test_the_rangefinder_sees_walls_not_the_ball_nor_the_dog():
    body = DogBody(DogSettings(start="room"), seed=0)
    half = body.spec.size[0] / 2
    x, y, _ = body.physics.pet_pose()
    free = body._ranging
    ahead, aside = FOOTPRINT
    assert free.free_travel(half - ahead - 0.3, 0.0, (1.0, 0.0)) == pytest.approx(0.3, abs=1e-6)
    assert free.free_travel(half - ahead + 0.1, 0.0, (1.0, 0.0)) == 0.0
    assert free.free_travel(half - ahead - 0.3, 0.0, (-1.0, 0.0)) == free.reach
    # along a wall: the wall beside it does not stop it, one in the footprint's way does
    assert free.free_travel(0.0, half - aside - 0.05, (1.0, 0.0)) == free.reach
    assert free.free_travel(0.0, half - aside + 0.05, (1.0, 0.0)) == 0.0
    b = body._ball_q  # the ball right ahead of the dog does not stop it: it plays with it
    body._d.qpos[b:b + 2] = (x + 0.8 * math.cos(0.3), y + 0.8 * math.sin(0.3))
    body.physics.forward()
    assert free.free_travel(x, y, (math.cos(0.3), math.sin(0.3))) == free.reach


def test_the_docks_odor_keeps_the_footprint_off_an_obstacle_the_balls_does_not():
    """Round the blocked room's wall the docks' odor takes the way the dog can walk (its
    footprint's corner off the wall); the ball's comes straight from the ball: a ball 0.7 m
    below the wall is within the dog's reach, and a nose beside it smells it saturated."""
    body = DogBody(DogSettings(room="blocked"), seed=0)
    assert body._obstacles.grown[0][1][0] == pytest.approx(-1.3 - math.hypot(*FOOTPRINT))
    ball, nose = (-2.5, -2.0), (-2.5, -2.15)
    reach, length = body.settings.ball_reach, body.settings.odor_length
    near = odor.odor([nose], [ball], reach, length, body._ball_obstacles, body._ball_routes(ball))
    assert near == [odor.MAX_ODOR]
    docks_way = odor.odor([nose], [ball], reach, length, body._obstacles,
                          [body._obstacles.routes(ball)])
    assert docks_way[0] < 0.8 * odor.MAX_ODOR  # inside the docks' margin it would seem far


def test_the_footprint_overlaps_a_wall_it_would_turn_into():
    body = DogBody(DogSettings(start="room"), seed=0)
    x = body.spec.size[0] / 2 - 0.8  # 0.8 m off the east wall: clear aside, not ahead
    assert FOOTPRINT[1] < 0.8 < FOOTPRINT[0]
    assert not body._ranging.overlaps(x, 0.0, math.pi / 2)  # side on
    assert body._ranging.overlaps(x, 0.0, 0.0)  # facing it
    assert body._ranging.overlaps(x, 0.0, math.pi)  # its back to it
    assert body._ranging.overlaps(x, 0.0, math.pi / 4)  # a corner of the footprint in it
    assert not body._ranging.overlaps(0.0, 0.0, math.pi / 4)  # in the open


def test_a_turn_that_would_swing_its_legs_into_a_wall_keeps_the_heading():
    """Side on to a wall 0.95 m off, a tick's turn towards the west (62 degrees of it) would
    swing its rear into the wall: it walks that way holding its heading (sideways); a small
    turn it makes, and in the open it turns as it walks."""
    body = DogBody(DogSettings(start="room"), seed=0)
    x = body.spec.size[0] / 2 - 0.95
    place_upright(body.physics, body.prefix, x, 0.0, math.pi / 2)
    now = body.walker.heading()
    assert now == pytest.approx(math.pi / 2, abs=1e-6)
    assert body._heading(x, 0.0, math.pi) == now  # to the west: its rear would meet the wall
    assert body._heading(x, 0.0, 0.0) == now  # to the east: its front would
    assert body._heading(x, 0.0, now + 0.2) == now + 0.2
    place_upright(body.physics, body.prefix, 0.0, 0.0, math.pi / 2)
    assert body._heading(0.0, 0.0, math.pi) == math.pi


@pytest.mark.parametrize("x, y", [(0.3, -1), (1, -1), (-1, 1), (-1, 0.5)])
def test_a_ball_left_against_a_wall_or_in_a_corner_rolls_out_of_the_dogs_footprint(x, y):
    """The dog's trot keeps its torso a footprint (0.9 m) off a wall, and its nose cannot reach
    a ball resting closer: its skirting rolls the ball out beyond that and beyond the docks'
    charging zones (where its play would charge it), on the flat floor."""
    body = DogBody(DogSettings(start="room"), seed=0)
    half, r = body.spec.size[0] / 2, BALL_RADIUS * ROOM_SCALE
    against = half - r - 0.01
    b, v = body._ball_q, body._ball_v
    body._d.qpos[b:b + 2] = [c * against if abs(c) == 1 else c * half for c in (x, y)]
    body._d.qpos[b + 2] = r + SKIRTING.cove_height * ROOM_SCALE + 0.01  # dropped onto the slope
    body.physics.forward()
    body.walker.rest(8.0)
    bx, by = body._d.qpos[b:b + 2]
    (_, dock_y), *_ = body.spec.docks
    zones = half - abs(dock_y) + body.physics.dock_radius  # the zones' far edge off the wall
    assert min(half - abs(bx), half - abs(by)) > max(zones + r, FOOTPRINT[0])
    assert math.hypot(*body._d.qvel[v:v + 2]) < 0.02  # at rest


@pytest.mark.parametrize("room", ["default", "small"])
def test_a_random_start_keeps_the_dogs_toes_and_the_ball_off_the_skirting(room):
    for seed in range(4):
        body = DogBody(DogSettings(room=room), seed=seed)
        clear = body.spec.size[0] / 2 - SKIRTING.width * ROOM_SCALE
        toes = [body._d.site_xpos[body._m.site(f"{body.prefix}toe_{leg}").id] for leg in LEGS]
        assert max(max(abs(x), abs(y)) for x, y, _ in toes) < clear
        assert max(abs(c) for c in body.spec.ball) < clear


def test_a_move_costs_the_papers_hunger_and_standing_next_to_nothing():
    body = DogBody(DogSettings(start="room"), seed=3)
    before = body.need("hunger")
    _walk(body, (1, 0), 3)  # along its heading: no turn
    per_move = (body.need("hunger") - before) / 3
    assert per_move == pytest.approx(0.01, abs=0.002)
    rest = body.need("hunger")
    body.tick()
    assert body.need("hunger") - rest < 0.001


def test_the_nose_in_a_dock_eats():
    body = DogBody(DogSettings(start="room"), seed=4)
    dx, dy = body.spec.docks[0]
    # walk along x then y towards the dock, then a step further: the nose leads into it
    for _ in range(40):
        nose = body.physics.nose_positions().mean(axis=0).tolist()
        if math.dist(nose, (dx, dy)) < 0.3:
            break
        ax = int(math.copysign(1, dx - nose[0])) if abs(dx - nose[0]) > 0.3 else 0
        ay = int(math.copysign(1, dy - nose[1])) if ax == 0 else 0
        _walk(body, (ax, ay), 1)
    body.tick()
    assert body.activity == "eating" and body._p1.value == pytest.approx(0.5)


def test_one_seed_gives_the_same_episode_twice(tmp_path):
    cfg = config.validate({**config.defaults(), "body": "dog", "ticks": 25, "seed": 5})
    first, second = runner.simulate(cfg), runner.simulate(cfg)
    assert first.table.to_csv() == second.table.to_csv()
    rows = first.table.rows
    assert min(r[first.table.columns.index("upright")] for r in rows) > 0.8


@pytest.mark.parametrize("field,value,says", [
    ("ball_reach", 1e6, "dog.ball_reach must be a number in (0, 5]"),
    ("room", "attic", "dog.room must be one of"),
    ("faults", [["wheel_slip", 3]], "foot_slip"),
])
def test_bad_settings_name_the_field(field, value, says):
    with pytest.raises(ConfigError, match=says.replace("(", r"\(").replace("]", r"\]")):
        DogSettings.from_dict({field: value})
