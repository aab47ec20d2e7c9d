"""The dog's locomotion: the attachable quadruped, the trot's plan and the tick-level walker.

Tolerances come from scripts/probe_dog_gait.py (tick 1.5 s, 128 moves from 4 start headings):
a move travels 0.427 ± 0.009 m along its direction and 0.001 ± 0.008 m across it, turns
0.01 ± 0.16 degrees, and keeps the torso's z axis at >= 0.99 of vertical.
"""

from __future__ import annotations

import dataclasses
import math
import os
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco
import numpy as np
import pytest
from dm_control import mjcf
from dm_control.suite import common

import embodied_pet
from embodied_pet.bodies.dog import gait, quadruped
from embodied_pet.bodies.dog.gait import LEGS, GaitParams, plan_move
from embodied_pet.bodies.dog.walker import TICK_SECONDS, Walker

AXES = ((1, 0), (0, 1), (-1, 0), (0, -1))
TRAVEL = (0.38, 0.47)  # a free move's travel along its direction: mean 0.427, sd 0.009
ACROSS = 0.04  # |travel across|: sd 0.008


@pytest.fixture(scope="module")
def scene() -> quadruped.Scene:
    return quadruped.build_scene()


def _standing(scene: quadruped.Scene, heading: float = 0.0) -> tuple[mjcf.Physics, Walker]:
    physics = mjcf.Physics.from_mjcf_model(scene.root)
    quadruped.place_upright(physics, scene.prefix, 0.5, -0.5, heading)
    walker = Walker(physics, scene.prefix)
    walker.rest(0.5)
    return physics, walker


def _toes_in_torso(physics: mjcf.Physics, prefix: str) -> np.ndarray:
    m, d = physics.model.ptr, physics.data.ptr
    torso = m.body(prefix + "torso").id
    toes = [m.site(f"{prefix}toe_{leg}").id for leg in LEGS]
    return np.asarray((d.site_xpos[toes] - d.xpos[torso]) @ d.xmat[torso].reshape(3, 3))


# -- the model -------------------------------------------------------------------------------


def test_the_model_is_read_from_the_installed_dm_control(monkeypatch: pytest.MonkeyPatch) -> None:
    read: list[str] = []
    original = common.read_model

    def spy(name: str) -> bytes:
        read.append(name)
        return original(name)

    monkeypatch.setattr(common, "read_model", spy)
    quadruped.dog_model()
    assert read == ["quadruped.xml"]
    package = Path(embodied_pet.__file__).parent
    assert not [p for p in package.rglob("*.xml") if "quadruped" in p.read_text()]


def test_the_scene_keeps_the_robot_and_drops_the_room(scene: quadruped.Scene) -> None:
    assert scene.prefix == "quadruped/"
    m = mjcf.Physics.from_mjcf_model(scene.root).model.ptr
    suite = mujoco.MjModel.from_xml_string(common.read_model("quadruped.xml"), common.ASSETS)

    def names(model: mujoco.MjModel, kind: mujoco.mjtObj, count: int, prefix: str) -> set[str]:
        return {(mujoco.mj_id2name(model, kind, i) or "").removeprefix(prefix)
                for i in range(count)}

    sensor = mujoco.mjtObj.mjOBJ_SENSOR
    actuator = mujoco.mjtObj.mjOBJ_ACTUATOR
    assert names(m, sensor, m.nsensor, "quadruped/") == names(suite, sensor, suite.nsensor, "")
    assert names(m, actuator, m.nu, "quadruped/") == names(suite, actuator, suite.nu, "")
    assert (m.neq, m.ntendon) == (suite.neq, suite.ntendon) == (4, 12)
    assert names(m, mujoco.mjtObj.mjOBJ_CAMERA, m.ncam, "quadruped/") == {"x", "y", "egocentric"}
    geoms = names(m, mujoco.mjtObj.mjOBJ_GEOM, m.ngeom, "")
    assert "floor" in geoms and not {g for g in geoms if g.startswith("quadruped/")} & {
        "quadruped/floor", "quadruped/terrain", "quadruped/ball", "quadruped/wall_px"}
    assert m.nlight == 1 and m.nhfield == 0
    free = [j for j in range(m.njnt) if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE]
    assert len(free) == 1 and m.body(int(m.jnt_bodyid[free[0]])).name == "quadruped/"
    assert m.opt.timestep == suite.opt.timestep


def test_place_upright_stands_on_the_exact_inverse_kinematics(scene: quadruped.Scene) -> None:
    physics = mjcf.Physics.from_mjcf_model(scene.root)
    params = GaitParams()
    quadruped.place_upright(physics, scene.prefix, 1.0, -2.0, 2.5, params)
    walker = Walker(physics, scene.prefix)
    x, y, z, heading, upright = walker.pose()
    assert (x, y, z) == pytest.approx((1.0, -2.0, params.stance_height))
    assert heading == pytest.approx(2.5) and upright == pytest.approx(1.0)
    assert _toes_in_torso(physics, scene.prefix) == pytest.approx(
        gait.neutral_feet(params, walker.geometry), abs=1e-6)


def test_the_inverse_kinematics_reaches_the_planned_feet(scene: quadruped.Scene) -> None:
    physics = mjcf.Physics.from_mjcf_model(scene.root)
    quadruped.place_upright(physics, scene.prefix, 0.0, 0.0, 0.0)
    walker = Walker(physics, scene.prefix)
    plan = plan_move(walker.params, walker.geometry, TICK_SECONDS, walker.control_period,
                     (0.6, 0.8), 0.3)
    d = physics.data.ptr
    for k in (3, 11, 20, 33):  # both pairs mid-swing, both down
        angles = gait.joint_angles(plan.feet[k], walker.geometry)
        d.qpos[walker.index.hinge_qpos.ravel()] = angles.ravel()
        mujoco.mj_kinematics(physics.model.ptr, d)
        assert _toes_in_torso(physics, scene.prefix) == pytest.approx(plan.feet[k], abs=1e-6)


# -- the plan --------------------------------------------------------------------------------


@pytest.mark.parametrize("lead", [0.0, GaitParams().course_lead])
def test_a_plan_keeps_stance_feet_planted_and_ends_in_the_neutral_stance(
        scene: quadruped.Scene, lead: float) -> None:
    m = mjcf.Physics.from_mjcf_model(scene.root).model.ptr
    params, geometry = GaitParams(course_lead=lead), quadruped.leg_geometry(m, scene.prefix)
    plan = plan_move(params, geometry, TICK_SECONDS, 0.02, (0.6, -0.8), 0.2)
    # the torso's pose at the middle of each period, where the feet are planned
    xy = np.vstack([(plan.path[1:, :2] + plan.path[:-1, :2]) / 2, plan.path[-1:, :2]])
    yaw = np.append((plan.path[1:, 2] + plan.path[:-1, 2]) / 2, plan.path[-1, 2])
    c, s = np.cos(yaw)[:, None], np.sin(yaw)[:, None]
    floor_x = c * plan.feet[..., 0] - s * plan.feet[..., 1] + xy[:, :1]
    floor_y = s * plan.feet[..., 0] + c * plan.feet[..., 1] + xy[:, 1:]
    down = plan.aloft == 0
    slide = np.hypot(np.diff(floor_x, axis=0), np.diff(floor_y, axis=0)) * (down[1:] & down[:-1])
    assert slide.sum(axis=0).max() < 1e-3
    assert plan.aloft.max(axis=0).min() > 0.9  # every foot stepped
    assert plan.steps == 4 and plan.turn == pytest.approx(0.2)
    c, s = math.cos(-lead * 0.2), math.sin(-lead * 0.2)  # the course led against the turn
    end = (c * 0.6 + s * 0.8, s * 0.6 - c * 0.8)
    assert plan.path[-1] == pytest.approx([end[0] * plan.distance, end[1] * plan.distance, 0.2])
    assert plan.feet[-1] == pytest.approx(gait.neutral_feet(params, geometry))
    standing = (np.arange(len(plan.ctrl)) + 0.5) * 0.02 >= plan.walk_seconds
    assert standing.sum() >= round(params.settle / 0.02) and np.all(plan.aloft[standing] == 0)
    assert np.all(plan.ctrl[standing][1:] == plan.ctrl[-1])  # the lead's rate is 0


def test_a_plans_course_leads_against_its_turn_by_the_course_lead(scene: quadruped.Scene) -> None:
    m = mjcf.Physics.from_mjcf_model(scene.root).model.ptr
    geometry = quadruped.leg_geometry(m, scene.prefix)
    plain = plan_move(GaitParams(course_lead=0.0), geometry, TICK_SECONDS, 0.02, (0.6, -0.8), 0.2)
    for lead in (0.5, GaitParams().course_lead):
        led = plan_move(GaitParams(course_lead=lead), geometry, TICK_SECONDS, 0.02, (0.6, -0.8),
                        0.2)
        course = math.atan2(led.path[-1, 1], led.path[-1, 0]) - math.atan2(-0.8, 0.6)
        assert course == pytest.approx(-lead * 0.2)
        assert led.distance == pytest.approx(plain.distance) and led.turn == plain.turn


def test_a_plan_refuses_a_tick_too_short_or_off_the_control_period(
        scene: quadruped.Scene) -> None:
    m = mjcf.Physics.from_mjcf_model(scene.root).model.ptr
    params, geometry = GaitParams(), quadruped.leg_geometry(m, scene.prefix)
    with pytest.raises(ValueError, match="shorter than the gait's shortest move"):
        plan_move(params, geometry, 0.5, 0.02, (1.0, 0.0), 0.0)
    with pytest.raises(ValueError, match="whole number"):
        plan_move(params, geometry, 1.51, 0.02, (1.0, 0.0), 0.0)


BAD = [("period", 0.0), ("duty", 0.5), ("duty", 1.0), ("lift", -0.1), ("stance_height", 0.0),
       ("foot_radius", -1.0), ("speed", 0.0), ("ramp", 0.0), ("settle", -0.1), ("sag", -0.01),
       ("turn_rate", -1.0), ("yaw_gain", -1.0), ("lead_yaw", -0.1), ("lead_leg", -0.1),
       ("course_lead", -0.1), ("speed", math.nan), ("lift", "high")]


@pytest.mark.parametrize(("field", "value"), BAD)
def test_bad_gait_parameters_raise_a_value_error_naming_the_field(field: str, value: object) -> None:
    with pytest.raises(ValueError, match=rf"GaitParams\.{field} "):
        GaitParams(**{field: value})  # type: ignore[arg-type]


def test_every_gait_parameter_is_validated() -> None:
    assert {f.name for f in dataclasses.fields(GaitParams)} == {field for field, _ in BAD}


# -- walking ---------------------------------------------------------------------------------


def test_a_move_along_each_axis_goes_that_way_upright_and_holding_the_heading(
        scene: quadruped.Scene) -> None:
    _, walker = _standing(scene, heading=0.4)
    lowest = [1.0]
    for dx, dy in AXES:
        x0, y0, _, h0, _ = walker.pose()
        walker.move((dx, dy), TICK_SECONDS, lambda: lowest.append(walker.uprightness()))
        x1, y1, _, h1, _ = walker.pose()
        along = (x1 - x0) * dx + (y1 - y0) * dy
        across = -(x1 - x0) * dy + (y1 - y0) * dx
        assert TRAVEL[0] < along < TRAVEL[1], (dx, dy, along)
        assert abs(across) < ACROSS, (dx, dy, across)
        assert abs(math.degrees(h1 - h0)) < 1.5
    assert min(lowest) > 0.95
    assert walker.heading() == pytest.approx(0.4, abs=math.radians(1.5))


def test_a_diagonal_goes_along_the_normalised_composed_direction(scene: quadruped.Scene) -> None:
    _, walker = _standing(scene)
    x0, y0, _ = walker.position()
    walker.move((-1.0, 1.0))
    x1, y1, _ = walker.position()
    along = (-(x1 - x0) + (y1 - y0)) / math.sqrt(2)
    across = (-(x1 - x0) - (y1 - y0)) / math.sqrt(2)
    assert TRAVEL[0] < along < TRAVEL[1] and abs(across) < ACROSS


def test_a_rest_holds_the_pose(scene: quadruped.Scene) -> None:
    _, walker = _standing(scene)
    walker.move((0.0, 1.0))
    x0, y0, z0, h0, _ = walker.pose()
    walker.rest(TICK_SECONDS)
    x1, y1, z1, h1, upright = walker.pose()
    assert math.hypot(x1 - x0, y1 - y0) < 0.02 and abs(z1 - z0) < 0.02
    assert abs(h1 - h0) < math.radians(0.5) and upright > 0.99


def test_stepping_in_place_turns_towards_the_target_heading(scene: quadruped.Scene) -> None:
    _, walker = _standing(scene)
    x0, y0, _ = walker.position()
    walker.move((0.0, 0.0), heading=math.radians(30))
    x1, y1, _, heading, upright = walker.pose()
    assert math.degrees(heading) == pytest.approx(30, abs=4)
    assert math.hypot(x1 - x0, y1 - y0) < 0.03 and upright > 0.95


@pytest.mark.parametrize("lead, off", [(0.0, (8.0, 20.0)), (GaitParams().course_lead, (0.0, 4.0))])
def test_a_move_that_turns_walks_its_direction_with_the_course_lead(
        scene: quadruped.Scene, lead: float, off: tuple[float, float]) -> None:
    """Turning 45 degrees on the way bends the course about 12 degrees towards the turn
    without the lead, under 4 with it."""
    physics = mjcf.Physics.from_mjcf_model(scene.root)
    quadruped.place_upright(physics, scene.prefix, 0.5, -0.5, 0.0)
    walker = Walker(physics, scene.prefix, GaitParams(course_lead=lead))
    walker.rest(0.5)
    x0, y0, _ = walker.position()
    walker.move((0.0, -1.0), heading=math.radians(-45))
    x1, y1, _, heading, _ = walker.pose()
    assert math.degrees(heading) == pytest.approx(-45, abs=6)
    bend = -(math.degrees(math.atan2(y1 - y0, x1 - x0)) + 90)  # towards the turn: > 0
    assert off[0] <= abs(bend) < off[1] and (bend > 0 or lead)


def test_the_same_moves_from_the_same_state_give_identical_states(scene: quadruped.Scene) -> None:
    finals = []
    for _ in range(2):
        physics, walker = _standing(scene, heading=-1.0)
        for direction in ((1, 1), (0, -1)):
            walker.move(direction)
        finals.append(physics.data.qpos.copy())
    assert np.array_equal(finals[0], finals[1])


def test_place_upright_touches_only_the_dog() -> None:
    scene = quadruped.build_scene()
    box = scene.root.worldbody.add("body", name="box", pos=[3.0, 0.0, 0.2])
    joint = box.add("freejoint", name="box")
    box.add("geom", type="box", size=[0.2, 0.2, 0.2])
    physics = mjcf.Physics.from_mjcf_model(scene.root)
    before = physics.bind(joint).qpos.copy()
    quadruped.place_upright(physics, scene.prefix, -1.0, 1.0, 0.3)
    assert np.array_equal(physics.bind(joint).qpos, before)
