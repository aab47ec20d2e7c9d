"""Odor flows round obstacles (as the grid's smell follows the path round its walls), keeping a
margin, and no room leaves a gap that lets the ball in but not the pet."""

import itertools
import math

import pytest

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
