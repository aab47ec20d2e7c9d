"""Stability at the model's timestep (0.01 s): long random drives and hard kicks stay warning-free.

MuJoCo resets a diverged state silently unless told not to, and a very bouncy contact can fling
the ball away with no warning at all: these tests check warnings, finiteness, the pet's tilt and
that the ball stays in the room, over a minute of random driving into walls, corners, obstacles
and the ball.
"""

from __future__ import annotations

import math
import os

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco
import numpy as np
import pytest

from embodied_pet.bodies.arena.models import room_variant
from embodied_pet.bodies.mujoco.physics import PetPhysics


def test_the_scene_steps_at_a_hundredth_of_a_second_with_sleeping_enabled() -> None:
    m = PetPhysics.from_room().model.ptr
    assert m.opt.timestep == pytest.approx(0.01)
    assert m.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    assert m.opt.enableflags & mujoco.mjtEnableBit.mjENBL_SLEEP


@pytest.mark.parametrize(("room", "start"), [
    ("default", (1.75, 1.75, math.pi / 4)),  # facing the north-east corner
    ("default", (1.8, 0.0, 0.0)),  # facing the east wall
    ("blocked", (-1.3, -0.4, -math.pi / 2)),  # facing the obstacle
    ("small", (1.2, -1.2, -math.pi / 4)),  # facing the small room's south-east corner
])
def test_a_minute_of_random_driving_is_warning_free_upright_and_keeps_the_ball_in(
        room: str, start: tuple[float, float, float]) -> None:
    spec = room_variant(room)
    physics = PetPhysics.from_room(spec)
    physics.place_pet(*start)
    x, y, heading = start
    physics.place_ball(x - 0.35 * math.cos(heading), y - 0.35 * math.sin(heading))  # behind it
    rng = np.random.default_rng(7)
    (_, f_hi), (t_lo, t_hi) = physics.drive_speed_limits()
    per_command = round(0.2 / physics.model.opt.timestep)
    lowest, bumped, fastest = 1.0, 0.0, 0.0
    for _ in range(300):  # 60 s, driving forward more than back, so it meets walls and the ball
        physics.set_drive(rng.uniform(-0.3 * f_hi, f_hi), rng.uniform(t_lo, t_hi))
        for _ in range(per_command):
            physics.step()
            lowest = min(lowest, physics.upright())
            bumped = max(bumped, physics.bumper_force())
            fastest = max(fastest, physics.ball_speed())
    assert physics.warnings() == []
    assert np.all(np.isfinite(physics.data.qpos)) and np.all(np.isfinite(physics.data.qvel))
    assert lowest > 0.9
    assert bumped > 0.0, "the pet never touched anything"
    bx, by = physics.ball_position()
    assert abs(bx) < spec.size[0] / 2 and abs(by) < spec.size[1] / 2
    assert fastest < 2.0


@pytest.mark.parametrize("speed", [1.0, 3.0])
def test_a_ball_kicked_into_a_corner_stays_in_the_room_without_warnings(speed: float) -> None:
    physics = PetPhysics.from_room()
    physics.place_pet(-1.5, -1.5, 0.0)
    physics.place_ball(1.0, 1.0)
    v = speed / math.sqrt(2.0)
    physics.named.data.qvel["ball_root"] = [v, v, 0.0, -v / 0.08, v / 0.08, 0.0]  # rolling
    for _ in range(round(5.0 / physics.model.opt.timestep)):
        physics.step()
        bx, by = physics.ball_position()
        assert abs(bx) < 2.0 and abs(by) < 2.0
    assert physics.warnings() == []
    assert physics.ball_speed() < 0.05
