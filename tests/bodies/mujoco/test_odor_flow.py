"""Odor flows round obstacles (as the grid's smell follows the path round its walls), keeping a
margin, and no room leaves a gap that lets the ball in but not the pet."""

import itertools
import math

import pytest

from embodied_pet.bodies.arena import odor
from embodied_pet.bodies.arena.odor import Obstacles, concentration, direction
from embodied_pet.bodies.arena.rooms import MIN_PASSAGE, Obstacle, RoomSpec

HALF = (2.0, 2.0)
M = 0.19  # the margin
K = M * (math.sqrt(2) - 1)  # a chamfered corner's vertex lies M out from one face, K along it
WALL = (-2.0, -0.65, -0.7, -0.55)  # from the west wall to x = -0.7 (the blocked room's)
DOCK = (-1.3, -1.5)


def test_without_an_obstacle_in_the_way_the_distance_is_the_straight_line():
    obstacles = Obstacles([WALL], HALF, margin=0.19)
    routes = obstacles.routes(DOCK)
    assert obstacles.distance((1.0, -1.0), DOCK, routes) == pytest.approx(math.hypot(2.3, 0.5))


def test_behind_an_obstacle_the_distance_goes_round_its_free_end_at_the_margin():
    """Round the free end's two corners, each cut at 45 degrees M from the corner."""
    obstacles = Obstacles([WALL], HALF, margin=M)
    routes = obstacles.routes(DOCK)
    pet = (-1.3, 0.3)
    path = [pet, (-0.7 + K, -0.55 + M), (-0.7 + M, -0.55 + K), (-0.7 + M, -0.65 - K),
            (-0.7 + K, -0.65 - M), DOCK]
    expected = sum(math.dist(a, b) for a, b in itertools.pairwise(path))
    assert obstacles.distance(pet, DOCK, routes) == pytest.approx(expected, abs=1e-5)


def test_a_nose_past_the_corner_of_an_obstacle_is_led_round_it_not_sideways():
    """Coming down 0.08 m past the obstacle's end, the nose is M from the corner along the
    diagonal and the field leads round the corner (south-east), not east."""
    obstacles = Obstacles([WALL], HALF, margin=M)
    routes = [obstacles.routes(DOCK)]
    noses = [(-0.66, -0.34), (-0.58, -0.34), (-0.62, -0.37)]  # facing -y at (-0.62, -0.245)
    values = concentration(noses, [DOCK], 0.3, 1.0, obstacles, routes)
    dx, dy = direction(noses, values, (0.0, -1.0))
    assert -80 < math.degrees(math.atan2(dy, dx)) < -10  # between east and south


def test_the_gradient_behind_an_obstacle_points_round_its_free_end_not_into_it():
    obstacles = Obstacles([WALL], HALF, margin=0.19)
    routes = [obstacles.routes(DOCK)]
    noses = [(-1.21, 0.25), (-1.21, 0.35), (-1.17, 0.3)]  # facing +x at (-1.3, 0.3)
    values = concentration(noses, [DOCK], 0.3, 1.0, obstacles, routes)
    dx, dy = direction(noses, values, (1.0, 0.0))
    east_corner = math.atan2(-0.55 + M - 0.3, -0.7 + K + 1.3)
    assert abs(math.atan2(dy, dx) - east_corner) < math.radians(10)


def test_a_corner_at_a_wall_is_no_way_round():
    """The obstacle meets the west wall: odor cannot pass between them."""
    obstacles = Obstacles([WALL], HALF, margin=0.19)
    assert all(abs(x) < 2.0 for x, _ in obstacles.corners) and len(obstacles.corners) == 4


def test_the_field_is_continuous_at_the_edge_of_the_margin():
    obstacles = Obstacles([WALL], HALF, margin=0.19)
    routes = obstacles.routes(DOCK)
    edge = -0.55 + 0.19
    inside = obstacles.distance((-1.3, edge - 1e-4), DOCK, routes)
    outside = obstacles.distance((-1.3, edge + 1e-4), DOCK, routes)
    assert abs(inside - outside) < 1e-3
    assert math.isfinite(obstacles.distance((-1.3, -0.5), DOCK, routes))  # on the skirting


def test_a_gap_the_pet_cannot_pass_is_refused_naming_the_obstacle_and_the_wall():
    with pytest.raises(ValueError, match=r"obstacle 0 leaves a 0.10 m gap to the west wall.*"
                                         rf"at least {MIN_PASSAGE} m"):
        RoomSpec(obstacles=(Obstacle(center=(-1.3, -0.6), half_size=(0.6, 0.05)),))
    RoomSpec(obstacles=(Obstacle(center=(-1.35, -0.6), half_size=(0.65, 0.05)),))  # meets it
    RoomSpec(obstacles=(Obstacle(center=(-1.05, -0.6), half_size=(0.6, 0.05)),))  # 0.35 m


def test_a_gap_between_two_obstacles_is_checked_too():
    with pytest.raises(ValueError, match=r"obstacles 0 and 1 leave a 0.20 m gap"):
        RoomSpec(obstacles=(Obstacle((-1.0, 0.0), (0.3, 0.05)), Obstacle((-0.2, 0.0), (0.3, 0.05))))


@pytest.mark.parametrize(("wall", "dock", "margin", "half"), [
    (WALL, DOCK, M, 2.0),  # the wheeled pet's blocked room
    ((-4.0, -1.3, -1.4, -1.1), (-2.6, -3.0), 1.14, 4.0),  # the dog's: a margin of 5 walls' widths
])
def test_within_the_margin_the_field_has_no_jump_where_the_nearest_face_changes(
        wall, dock, margin, half):
    """Inside the margin round the obstacle's free end a path leaves by the port that makes it
    shortest, round the obstacle itself: the distance's slope stays bounded on a grid 20 times
    finer than the margin, also where the nearest face changes from the end's face to a side's
    (a nose either side of that line was sent out by another face, its path 0.2 m longer) and
    where a way out starts to graze the obstacle's corner."""
    obstacles = Obstacles([wall], (half, half), margin=margin, exits="shortest")
    routes = obstacles.routes(dock)
    step = margin / 20
    xs = [wall[2] - 2 * margin + i * step for i in range(60)]
    ys = [wall[1] - 1.5 * margin + i * step for i in range(60 + round((wall[3] - wall[1]) / step))]
    field = [[obstacles.distance((x, y), dock, routes) for x in xs] for y in ys]
    in_wall = [[wall[0] <= x <= wall[2] and wall[1] <= y <= wall[3] for x in xs] for y in ys]
    inside = sum(not obstacles.visible((x - 1e-3, y), (x + 1e-3, y)) for x in xs for y in ys)
    assert inside > 1000  # the grid covers the margin round the end
    slope = 2 * odor._INSIDE  # a port's way, and the port itself, move with the point
    for rows in ((field, in_wall), ([*zip(*field)], [*zip(*in_wall)])):  # along x, then y
        for row, walled in zip(*rows, strict=True):
            assert all(abs(row[i + 1] - row[i]) <= slope * step
                       for i in range(len(row) - 1) if not (walled[i] or walled[i + 1]))


@pytest.mark.parametrize("exits", odor.EXITS)
def test_a_path_from_within_the_margin_never_passes_through_the_obstacle(exits):
    """Just inside the margin's edge on the side away from the dock, the shortest way is out
    and round the free end, not through the wall to the margin's far face."""
    obstacles = Obstacles([WALL], HALF, margin=M, exits=exits)
    routes = obstacles.routes(DOCK)
    inside = obstacles.distance((-1.5, -0.55 + M - 0.01), DOCK, routes)
    outside = obstacles.distance((-1.5, -0.55 + M + 0.01), DOCK, routes)
    assert inside == pytest.approx(outside, abs=0.05)
    assert inside > math.dist((-1.5, -0.36), DOCK) + 0.5  # round the end, not straight down


def test_the_nearest_face_rule_jumps_where_the_nearest_face_changes():
    """Why the dog's field leaves by the shortest way: by the nearest face, two points 2 mm
    apart either side of the line where the side's face and the corner's chamfer are equally
    near differ by the length of the way round the corner."""
    xs = [-0.69 + i * 0.001 for i in range(31)]  # across it, above the free end, in the margin
    for exits, most in (("nearest", None), ("shortest", 6 * 0.001 + 1e-9)):
        obstacles = Obstacles([WALL], HALF, margin=M, exits=exits)
        routes = obstacles.routes(DOCK)
        field = [obstacles.distance((x, -0.5), DOCK, routes) for x in xs]
        step = max(abs(b - a) for a, b in itertools.pairwise(field))
        assert step > 0.1 if most is None else step <= most


def test_an_unknown_exit_rule_is_refused_naming_the_choices():
    with pytest.raises(ValueError, match="'widest' must be one of nearest, shortest"):
        Obstacles([WALL], HALF, margin=M, exits="widest")
