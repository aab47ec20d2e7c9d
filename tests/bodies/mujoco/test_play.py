"""Specification of the MuJoCo pet's play: the skirting, p9 at the toy, the reflex that knows the
toy, the playing decision, the stall rule, and the safety nets."""

from __future__ import annotations

import math
import os

os.environ.setdefault("MUJOCO_GL", "egl")

import pytest

from embodied_pet.bodies.arena import odor
from embodied_pet.bodies.arena.models import BALL_RADIUS
from embodied_pet.bodies.arena.rooms import room_variant
from embodied_pet.bodies.arena.skirting import SKIRTING
from embodied_pet.bodies.mujoco.body import MujocoBody
from embodied_pet.bodies.mujoco.physics import PetPhysics
from embodied_pet.core.outcomes import Vector
from embodied_pet.errors import SimulationError

from helpers import pet_body

HALF = 2.0  # m: half the default room's side
CONTACT = 0.117 + BALL_RADIUS + 0.002  # m from the pet's frame to a ball resting on the bumper


def _body() -> MujocoBody:
    """The default room without noise, the pet's frame at the centre."""
    return pet_body(odor_noise=0.0, drive_noise=0.0)


@pytest.fixture(scope="module")
def body() -> MujocoBody:
    return _body()


def _place(body: MujocoBody, pet: tuple[float, float, float], ball: tuple[float, float]) -> None:
    body.physics.place_pet(*pet)
    body.physics.place_ball(*ball)
    body._sense()  # the sensory memory now describes this placement


def _tick(body: MujocoBody, *symbols: str) -> None:
    for symbol in symbols:
        body.primitives[symbol].initiate()
    body.tick()


def _wall_distance(x: float, y: float) -> float:
    """Distance of (x, y) from the nearest wall of the default room."""
    return min(HALF - abs(x), HALF - abs(y))


# -- the skirting ----------------------------------------------------------------------------

@pytest.mark.parametrize("x, y", [(1, 1), (-1, 1), (-1, -1), (1, -1), (1, 0.3), (-0.5, -1)])
def test_a_ball_left_against_a_wall_or_in_a_corner_rolls_off_the_skirting(x: float,
                                                                         y: float) -> None:
    physics = PetPhysics.from_room()
    physics.place_pet(0.0, 0.0, 0.0)
    against = HALF - BALL_RADIUS - 0.005  # touching the wall (both walls in a corner)
    physics.place_ball(x * against if abs(x) == 1 else x, y * against if abs(y) == 1 else y)
    physics.step(round(6.0 / physics.model.opt.timestep))
    assert _wall_distance(*physics.ball_position()) > SKIRTING.width  # on the flat floor
    assert physics.ball_speed() < 0.02  # and at rest there


CORNER_SQUARE = 0.4  # m: a ball this close to two walls lies in their corner


@pytest.mark.parametrize("corner", [(1, 1), (-1, 1), (-1, -1), (1, -1)])
@pytest.mark.parametrize("dx, dy", [(0.35, 0.35), (0.3, 0.2), (0.15, 0.38), (0.39, 0.1)])
def test_a_ball_left_anywhere_in_a_corners_square_rolls_out_of_it(corner: tuple[int, int],
                                                                  dx: float, dy: float) -> None:
    """On the walls' skirting alone a ball came to rest 0.3-0.4 m from both walls; the cove
    rolls it out along the diagonal."""
    physics = PetPhysics.from_room()
    physics.place_pet(0.0, 0.0, 0.0)
    sx, sy = corner
    physics.place_ball(sx * (HALF - dx), sy * (HALF - dy))
    physics.step(round(8.0 / physics.model.opt.timestep))
    x, y = physics.ball_position()
    assert HALF - abs(x) > CORNER_SQUARE or HALF - abs(y) > CORNER_SQUARE
    assert physics.ball_speed() < 0.02


def test_a_ball_the_pet_pushes_into_a_corner_comes_back_out() -> None:
    body = _body()
    _place(body, (1.2, 1.2, math.pi / 4), (1.45, 1.45))
    closest = HALF
    for _ in range(8):
        _tick(body, "p3", "p5")  # push it right into the north-east corner
        closest = min(closest, _wall_distance(*body.physics.ball_position()))
    assert closest < 0.1  # up the skirting, touching both walls
    for _ in range(4):
        _tick(body, "p4", "p6")  # turn round and drive away
    for _ in range(8):
        _tick(body)
    assert _wall_distance(*body.physics.ball_position()) > SKIRTING.width
    assert body.physics.ball_speed() < 0.02


def test_the_skirting_runs_along_every_wall_and_round_every_obstacle() -> None:
    m = PetPhysics.from_room(room_variant("blocked")).model.ptr
    names = {m.geom(i).name for i in range(m.ngeom)}
    assert {f"skirting_{side}" for side in ("north", "south", "east", "west")} <= names
    assert {f"cove_{c}" for c in ("north_east", "north_west", "south_west", "south_east")} <= names
    assert "obstacle_0_skirting" in names


# -- sensing at the toy ----------------------------------------------------------------------

@pytest.mark.parametrize("bearing_deg", [-40.0, -20.0, 0.0, 15.0, 35.0])
def test_p9_points_at_the_ball_while_the_pet_touches_it(body: MujocoBody, bearing_deg: float) -> None:
    b = math.radians(bearing_deg)
    reach = 0.1 + BALL_RADIUS + 0.003 if abs(bearing_deg) > 30 else CONTACT
    ball = (reach * math.cos(b), reach * math.sin(b))
    _place(body, (0.0, 0.0, 0.0), ball)
    noses = body.physics.nose_positions()
    cx, cy = noses[:, 0].mean(), noses[:, 1].mean()
    truth = Vector(ball[0] - cx, ball[1] - cy)
    assert math.degrees(body.primitives["p9"].read().angle_to(truth)) < 10.0


def test_the_balls_odor_saturates_the_nose_at_the_ball_and_not_half_a_metre_away(
        body: MujocoBody) -> None:
    _place(body, (0.0, 0.0, 0.0), (CONTACT, 0.0))
    assert body._toy == odor.MAX_ODOR
    _place(body, (0.0, 0.0, 0.0), (0.7, 0.0))
    assert body._toy < odor.MAX_ODOR


# -- the reflex knows the toy ----------------------------------------------------------------

def test_the_bumper_reflex_backs_away_from_a_wall_but_not_from_the_ball() -> None:
    wall = _body()
    _place(wall, (HALF - 0.118, 0.0, 0.0), (0.0, 1.8))  # the bumper on the east wall
    _tick(wall, "p5")  # turn north
    assert wall.physics.pet_pose()[0] < HALF - 0.118 - 0.01  # it reversed first
    ball = _body()
    _place(ball, (0.0, 0.0, 0.0), (CONTACT, 0.0))  # the bumper on the ball
    _tick(ball, "p5")
    assert ball.physics.pet_pose()[0] > -0.005  # no back-off: it turns with the ball


# -- the playing decision --------------------------------------------------------------------

def test_playing_is_the_balls_odor_at_the_nose_on_a_tick_the_pet_drives(body: MujocoBody) -> None:
    _place(body, (0.0, 0.0, 0.0), (CONTACT, 0.0))
    play = body.need("play")
    _tick(body, "p3")
    assert body.activity == "playing"
    assert body.need("play") == pytest.approx(max(0.0, play - 0.1))


def test_a_tick_without_a_movement_is_not_playing_even_at_the_ball(body: MujocoBody) -> None:
    _place(body, (0.0, 0.0, 0.0), (CONTACT, 0.0))
    body.needs["play"].value = 0.5
    _tick(body)
    assert body.activity != "playing"
    assert body.need("play") == pytest.approx(0.55)


def test_a_docked_pet_resting_beside_the_ball_eats_but_does_not_play(body: MujocoBody) -> None:
    dx, dy = body.spec.docks[0]
    _place(body, (dx - 0.1, dy, 0.0), (dx - 0.1 + CONTACT, dy))
    body.needs["play"].value = 0.0
    for _ in range(3):
        _tick(body)
        assert body.activity == "eating"
    assert body.need("play") == pytest.approx(0.15)  # the play need grows: no deadlock at 0


def test_dribbling_the_ball_across_a_dock_is_playing_not_eating(body: MujocoBody) -> None:
    """One consummatory activity a tick: a playing tick charges nothing."""
    dx, dy = body.spec.docks[0]
    _place(body, (dx - 0.1, dy, 0.0), (dx - 0.1 + CONTACT, dy))
    body.battery.soc = 0.5
    _tick(body, "p3")
    assert body.activity == "playing" and body.battery.soc < 0.5


def test_driving_far_from_the_ball_is_not_playing(body: MujocoBody) -> None:
    _place(body, (0.0, 0.0, 0.0), (0.0, 1.5))
    _tick(body, "p3")
    assert body.activity == "moving"


def test_playing_is_decided_by_the_odor_at_the_nose_not_by_the_balls_coordinates(
        monkeypatch: pytest.MonkeyPatch) -> None:
    body = _body()
    _place(body, (0.0, 0.0, 0.0), (0.0, 1.5))  # far away
    monkeypatch.setattr(odor, "concentration", lambda points, *_: [0.6 for _ in points])
    _tick(body, "p3")
    assert body.activity == "playing"


# -- blocked moves ---------------------------------------------------------------------------

def test_a_move_that_runs_into_a_wall_halfway_is_blocked(body: MujocoBody) -> None:
    # 5 cm to go, then the wall: a third of the predicted progress, yet it ends stalled there
    _place(body, (HALF - 0.118 - 0.05, -0.5, 0.0), (0.0, 1.8))
    _tick(body, "p3")
    assert body.primitives["p3"].read().value == 0


# -- safety nets -----------------------------------------------------------------------------

def test_a_ball_outside_the_room_is_an_error_naming_the_tick_and_the_time() -> None:
    body = _body()
    _tick(body)
    body.physics.named.data.qpos["ball_root"][:3] = [HALF + 1.0, 0.0, BALL_RADIUS]
    with pytest.raises(SimulationError, match=r"the ball left the room.*tick 1 \(sim time 1\.000 s\)"):
        _tick(body)


def test_a_ball_moving_absurdly_fast_is_an_error_naming_the_tick() -> None:
    body = _body()
    body.physics.named.data.qvel["ball_root"][:3] = [0.0, 0.0, 30.0]
    with pytest.raises(SimulationError, match=r"the ball moves at .* m/s .* at tick 0 \(sim time"):
        _tick(body)
