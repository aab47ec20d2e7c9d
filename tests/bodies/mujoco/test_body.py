"""Specification of the MuJoCo pet's body: battery, odor, primitives, movement, health, seeds."""

from __future__ import annotations

import math
import os

os.environ.setdefault("MUJOCO_GL", "egl")

import itertools

import numpy as np
import pytest

from embodied_pet import config, runner
from embodied_pet.bodies.arena import odor
from embodied_pet.bodies.mujoco.body import MujocoBody
from embodied_pet.bodies.mujoco.controller import ControllerConfig, drive_command
from embodied_pet.core.outcomes import Result, Vector
from embodied_pet.errors import SimulationError

from helpers import pet_body

CELL = 0.25  # m: one grid cell, the paper's movement step


@pytest.fixture(scope="module")
def body() -> MujocoBody:
    """One body shared by the tests that place the pet before they look."""
    return pet_body()


def _move(body: MujocoBody, symbols: tuple[str, ...], ticks: int = 1) -> list[dict[str, int]]:
    results = []
    for _ in range(ticks):
        for symbol in symbols:
            body.primitives[symbol].initiate()
        body.tick()
        results.append({s: body.primitives[s].read().value for s in symbols})
    return results


def _place(body: MujocoBody, x: float, y: float, heading: float) -> None:
    body.physics.place_pet(x, y, heading)
    body.physics.place_ball(0.0, 1.8)
    body.tick()  # at rest: the sensory memory now describes this pose


def _angle(a: Vector, bx: float, by: float) -> float:
    return math.degrees(a.angle_to(Vector(bx, by)))


# -- battery ---------------------------------------------------------------------------------

def test_driving_straight_one_cell_costs_about_a_hundredth(body: MujocoBody) -> None:
    _place(body, -1.6, 0.0, 0.0)
    _move(body, ("p3",), 2)  # from rest up to cruise speed
    soc, x = body.battery.soc, body.physics.pet_pose()[0]
    _move(body, ("p3",), 4)
    cells = (body.physics.pet_pose()[0] - x) / CELL
    assert cells > 3.5
    assert (soc - body.battery.soc) / cells == pytest.approx(0.01, rel=0.3)


def test_a_tick_docked_restores_a_tenth(body: MujocoBody) -> None:
    dock = body.spec.docks[0]
    _place(body, dock[0] - 0.1, dock[1], 0.0)
    body.battery.soc = 0.5
    body.tick()
    assert body.activity == "eating"
    assert body.battery.soc == pytest.approx(0.6, abs=1e-3)
    assert body.need("hunger") == pytest.approx(0.4, abs=1e-3)


def test_a_tick_away_from_the_docks_restores_nothing(body: MujocoBody) -> None:
    _place(body, 0.0, 0.0, 0.0)
    soc = body.battery.soc
    body.tick()
    assert 0.0 <= soc - body.battery.soc < 1e-3


# -- odor and the sensory primitives ---------------------------------------------------------

def test_odor_stays_in_zero_to_half_and_is_half_within_a_docks_zone() -> None:
    docks = [(-1.3, -1.5), (1.3, -1.5)]
    xs = np.linspace(-2.0, 2.0, 41)
    points = [(x, y) for x in xs for y in xs]
    values = odor.odor(points, docks, 0.3, 1.0)
    assert min(values) >= 0.0 and max(values) <= odor.MAX_ODOR
    inside = odor.odor([(-1.3, -1.5), (-1.1, -1.4), (1.3, -1.25)], docks, 0.3, 1.0)
    assert inside == [odor.MAX_ODOR] * 3
    assert odor.odor([(0.0, 1.5)], docks, 0.3, 1.0)[0] < 0.1


def test_p1_is_half_in_a_dock_zone_and_less_outside(body: MujocoBody) -> None:
    dock = body.spec.docks[1]
    _place(body, dock[0] - 0.1, dock[1], 0.0)
    assert body.primitives["p1"].read().value == odor.MAX_ODOR
    _place(body, 0.0, 0.5, 0.0)
    assert 0.0 < body.primitives["p1"].read().value < odor.MAX_ODOR


@pytest.mark.parametrize("x, y, heading", [(0.5, 0.5, 0.0), (-0.6, 1.2, 2.0), (1.6, 0.2, -2.5),
                                            (-1.6, -0.6, 1.0), (0.3, -1.2, 3.0), (-0.2, 1.7, -1.0)])
def test_p7_points_towards_the_nearest_dock(body: MujocoBody, x: float, y: float,
                                            heading: float) -> None:
    _place(body, x, y, heading)
    px, py, _ = body.physics.pet_pose()
    dx, dy = min(((d[0] - px, d[1] - py) for d in body.spec.docks), key=lambda v: math.hypot(*v))
    assert _angle(body.primitives["p7"].read(), dx, dy) < 30.0


def test_p7_comes_from_the_sampled_field_not_from_the_docks(
        body: MujocoBody, monkeypatch: pytest.MonkeyPatch) -> None:
    def northward(points, sources, reach, length, *_around):
        return [0.25 + 0.1 * float(p[1]) for p in points]

    monkeypatch.setattr(odor, "concentration", northward)
    _place(body, 0.5, -1.0, 0.7)  # the docks lie south, the field rises to the north
    assert _angle(body.primitives["p7"].read(), 0.0, 1.0) < 5.0


@pytest.mark.parametrize("heading", [0.0, 1.0, 2.5, -2.0, -0.5])
def test_p8_follows_the_chassis_heading(body: MujocoBody, heading: float) -> None:
    _place(body, 0.0, 0.0, heading)
    p8 = body.primitives["p8"].read()
    assert p8.x == pytest.approx(math.cos(heading), abs=2e-3)
    assert p8.y == pytest.approx(math.sin(heading), abs=2e-3)


# -- motor primitives and the drive ----------------------------------------------------------

def test_a_motor_primitive_returns_0_driving_into_a_wall(body: MujocoBody) -> None:
    _place(body, 1.55, -0.5, 0.0)  # the east wall 0.45 m ahead
    results = [r["p3"] for r in _move(body, ("p3",), 4)]
    assert results[0] == 1 and 0 in results
    assert body.physics.pet_pose()[0] < 2.0 - 0.1


def test_a_motor_primitive_returns_1_when_free(body: MujocoBody) -> None:
    _place(body, -1.0, 0.5, 0.0)
    assert [r["p3"] for r in _move(body, ("p3",), 4)] == [1, 1, 1, 1]


def test_turning_towards_a_new_direction_is_not_blocked(body: MujocoBody) -> None:
    _place(body, 0.0, 0.0, math.pi)  # facing west, told to go east
    assert [r["p3"] for r in _move(body, ("p3",), 3)] == [1, 1, 1]
    assert body.primitives["p8"].read().x > 0.95


def test_a_diagonal_command_moves_in_one_straight_45_degree_line(body: MujocoBody) -> None:
    _place(body, -1.5, -0.9, math.pi / 4)
    start = np.array(body.physics.pet_pose()[:2])
    points = []
    for _ in range(6):
        assert _move(body, ("p3", "p5")) == [{"p3": 1, "p5": 1}]
        points.append(np.array(body.physics.pet_pose()[:2]) - start)
    ux = np.array([1.0, 1.0]) / math.sqrt(2.0)
    lateral = [abs(p[0] * ux[1] - p[1] * ux[0]) for p in points]
    along = [float(p @ ux) for p in points]
    assert along[-1] > 5 * CELL  # about one cell per tick
    assert max(lateral) < 0.03  # a zig-zag of axis moves would stray by about half a cell
    assert all(b > a for a, b in itertools.pairwise(along)), along


def test_the_bumper_reflex_backs_off_while_turning_away() -> None:
    cfg = ControllerConfig()
    forward, turn = drive_command(cfg, 0.0, math.pi / 2, touching=True)
    assert forward < 0 and turn > 0
    forward, _ = drive_command(cfg, 0.0, 0.0, touching=True)  # aligned: keeps pushing
    assert forward == pytest.approx(cfg.cruise_speed)
    assert drive_command(cfg, 0.3, None) == (0.0, 0.0)


def test_a_pet_that_bumped_a_wall_turns_away_and_drives_along_it() -> None:
    body = pet_body()
    _place(body, 0.0, -1.55, -math.pi / 2)  # the south wall ahead
    results = [r["p6"] for r in _move(body, ("p6",), 3)]
    assert results[-1] == 0
    x = body.physics.pet_pose()[0]
    east = [r["p3"] for r in _move(body, ("p3",), 6)]
    assert east == [1] * 6
    assert body.physics.pet_pose()[0] - x > 2 * CELL


# -- health ----------------------------------------------------------------------------------

def test_a_non_finite_state_raises_simulation_error_naming_the_tick() -> None:
    body = pet_body()
    _move(body, ("p3",), 3)
    body._d.qvel[0] = float("nan")
    with pytest.raises(SimulationError, match="tick 3"):
        _move(body, ("p3",))


def test_a_mujoco_warning_raises_simulation_error_naming_it() -> None:
    import mujoco

    body = pet_body()
    body._d.warning[mujoco.mjtWarning.mjWARN_BADQACC].number = 1
    with pytest.raises(SimulationError, match="mjWARN_BADQACC at tick 0"):
        body.tick()


# -- seeds -----------------------------------------------------------------------------------

def _table(seed: int, ticks: int = 40) -> str:
    cfg = config.validate({**config.defaults(), "ticks": ticks, "seed": seed})
    ep = runner.build(cfg, record_trace=False)
    for _ in range(ticks):
        runner.step(ep)
    return ep.table.to_csv()


def test_one_seed_gives_an_identical_episode_and_another_seed_another() -> None:
    first = _table(1)
    assert _table(1) == first
    assert _table(2) != first


def test_results_are_results() -> None:
    body = pet_body()
    _move(body, ("p4",))
    assert isinstance(body.primitives["p4"].read(), Result)
