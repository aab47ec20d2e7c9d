"""Specification of the pet's MJCF models, the room variants and the PetPhysics accessors."""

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

from embodied_pet.bodies.arena import models
from embodied_pet.bodies.arena.models import (
    CORNERS,
    ROOM_VARIANTS,
    Obstacle,
    RoomSpec,
    build_scene,
    model_dir,
    room_variant,
    scene_xml,
)
from embodied_pet.bodies.arena.skirting import SKIRTING, Skirting
from embodied_pet.bodies.mujoco.physics import PetPhysics

DECORATIVE_GEOMS: tuple[str, ...] = ()
"""Geoms allowed to stay unnamed; every geom in the models is named, so none."""

SCENE = Path(__file__).resolve().parents[3] / "models" / "scene.xml"


def _names(model: mujoco.MjModel, obj: mujoco.mjtObj, count: int) -> list[str]:
    return [mujoco.mj_id2name(model, obj, i) or "" for i in range(count)]


def _steps(seconds: float, physics: PetPhysics) -> int:
    return round(seconds / physics.model.opt.timestep)


# --- the XML -------------------------------------------------------------------------------


def test_scene_loads_with_mujoco_from_the_checkout_path() -> None:
    model = mujoco.MjModel.from_xml_path(str(SCENE))
    assert model.nu == 2 and model.ntendon == 2


def test_scene_loads_with_dm_control_mjcf() -> None:
    physics = mjcf.Physics.from_mjcf_model(mjcf.from_path(str(SCENE)))
    assert physics.model.nbody == 7  # world, pet, 2 wheels, 2 docks, ball


def test_model_dir_holds_all_three_models() -> None:
    for name in ("pet.xml", "room.xml", "scene.xml"):
        assert (model_dir() / name).is_file()


def test_model_dir_names_every_path_tried(monkeypatch: pytest.MonkeyPatch,
                                          tmp_path: Path) -> None:
    monkeypatch.delenv(models.MODELS_ENV, raising=False)
    monkeypatch.setattr(models.importlib.resources, "files", lambda _: tmp_path / "pkg")
    monkeypatch.setattr(models, "__file__", str(tmp_path / "a" / "models.py"))
    with pytest.raises(FileNotFoundError) as error:
        model_dir()
    assert str(tmp_path / "pkg" / "models" / "scene.xml") in str(error.value)
    assert str(tmp_path / "a" / "models" / "scene.xml") in str(error.value)


def test_a_build_is_the_fresh_parses_and_leaves_the_next_build_untouched() -> None:
    small = room_variant("small")
    shaped = build_scene(small).to_xml_string()  # parsed once, then copied
    fresh = mjcf.from_path(str(model_dir() / "scene.xml"))
    models.shape_room(fresh, small)
    pet = fresh.find("body", "pet")
    x, y, heading = small.pet_start
    pet.pos, pet.quat = [x, y, models.PET_REST_HEIGHT], [math.cos(heading / 2), 0, 0,
                                                        math.sin(heading / 2)]
    for camera in pet.find_all("camera"):
        if camera.mode == "trackcom":
            models._hold_in_world_axes(camera, heading)
    fresh.find("camera", "overview").pos, fresh.find("camera", "overview").xyaxes = \
        models._overview_pose(small.size, 45.0)
    assert shaped == fresh.to_xml_string()
    assert build_scene().to_xml_string() != shaped  # the small room's walls stayed in its copy
    assert build_scene(small).to_xml_string() == shaped


def test_an_edited_model_file_is_parsed_again(monkeypatch: pytest.MonkeyPatch,
                                              tmp_path: Path) -> None:
    folder = tmp_path / "models"
    folder.mkdir()
    for name in ("pet.xml", "room.xml", "scene.xml"):
        (folder / name).write_text((model_dir() / name).read_text())
    monkeypatch.setenv(models.MODELS_ENV, str(folder))
    assert build_scene().find("camera", "chase").fovy == 60
    pet = folder / "pet.xml"  # an included file: the scene's key names it too
    pet.write_text(pet.read_text().replace('fovy="60"', 'fovy="70"'))
    assert build_scene().find("camera", "chase").fovy == 70


def test_a_models_variable_naming_a_folder_without_models_is_an_error(
        monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    monkeypatch.setenv(models.MODELS_ENV, str(tmp_path))
    with pytest.raises(FileNotFoundError, match=str(tmp_path)):
        model_dir()


def test_every_element_that_matters_is_named() -> None:
    m = mujoco.MjModel.from_xml_path(str(SCENE))
    kinds = {
        "body": (mujoco.mjtObj.mjOBJ_BODY, m.nbody),
        "joint": (mujoco.mjtObj.mjOBJ_JOINT, m.njnt),
        "actuator": (mujoco.mjtObj.mjOBJ_ACTUATOR, m.nu),
        "sensor": (mujoco.mjtObj.mjOBJ_SENSOR, m.nsensor),
        "tendon": (mujoco.mjtObj.mjOBJ_TENDON, m.ntendon),
        "camera": (mujoco.mjtObj.mjOBJ_CAMERA, m.ncam),
        "site": (mujoco.mjtObj.mjOBJ_SITE, m.nsite),
        "light": (mujoco.mjtObj.mjOBJ_LIGHT, m.nlight),
    }
    for kind, (obj, count) in kinds.items():
        names = _names(m, obj, count)
        unnamed = [i for i, n in enumerate(names) if not n and not (kind == "body" and i == 0)]
        assert not unnamed, f"unnamed {kind}s: ids {unnamed}"
    geoms = _names(m, mujoco.mjtObj.mjOBJ_GEOM, m.ngeom)
    unnamed_geoms = [i for i, n in enumerate(geoms) if not n]
    assert len(unnamed_geoms) == len(DECORATIVE_GEOMS), f"unnamed geoms: ids {unnamed_geoms}"


def test_sensors_have_the_documented_names() -> None:
    m = mujoco.MjModel.from_xml_path(str(SCENE))
    assert set(_names(m, mujoco.mjtObj.mjOBJ_SENSOR, m.nsensor)) == {
        "pet_pos", "pet_quat", "imu_gyro", "imu_accel", "left_wheel_vel", "right_wheel_vel",
        "nose_left_pos", "nose_right_pos", "nose_tip_pos", "bumper_touch"}


def test_overview_and_chase_cameras_exist() -> None:
    m = mujoco.MjModel.from_xml_path(str(SCENE))
    assert {"overview", "chase"} <= set(_names(m, mujoco.mjtObj.mjOBJ_CAMERA, m.ncam))


@pytest.mark.parametrize("heading", [0.0, 1.0, -2.5])
def test_the_tracking_cameras_hold_their_world_view_whatever_the_start_heading(
        heading: float) -> None:
    """As written in pet.xml (world axes, the pet facing +x): ``track`` 2.5 m south of the pet,
    looking north 50 degrees down; ``follow`` from the south-west. Without build_scene's turn
    the start heading baked into the pet body would turn both."""
    spec = dataclasses.replace(RoomSpec(), pet_start=(0.5, -0.3, heading))
    physics = PetPhysics.from_mjcf_model(build_scene(spec))
    m, d = physics.model.ptr, physics.data.ptr
    physics.place_pet(-1.0, 1.2, heading + 2.0)  # wherever it is now, facing anywhere
    mujoco.mj_forward(m, d)
    com = d.subtree_com[m.body("pet").id]
    track, follow = m.camera("track").id, m.camera("follow").id
    np.testing.assert_allclose(d.cam_xpos[track] - com, [0.0, -1.607, 1.915], atol=0.05)
    look = -d.cam_xmat[track].reshape(3, 3)[:, 2]  # a camera looks along its -z
    np.testing.assert_allclose(look, [0.0, math.cos(math.radians(50)),
                                      -math.sin(math.radians(50))], atol=2e-3)
    np.testing.assert_allclose(d.cam_xpos[follow] - com, [-0.8, -0.8, 0.7], atol=0.05)


def test_a_tracking_camera_oriented_otherwise_than_by_xyaxes_is_refused() -> None:
    root = mjcf.from_path(str(model_dir() / "scene.xml"))
    camera = root.find("camera", "track")
    camera.xyaxes, camera.zaxis = None, [0.0, 1.0, 1.0]
    with pytest.raises(ValueError, match="'track' must give its orientation as xyaxes"):
        models._hold_in_world_axes(camera, 1.0)


def test_offscreen_buffer_fits_720p_video() -> None:
    m = mujoco.MjModel.from_xml_path(str(SCENE))
    assert m.vis.global_.offwidth >= 1280 and m.vis.global_.offheight >= 720


def test_autoreset_is_disabled() -> None:
    m = mujoco.MjModel.from_xml_path(str(SCENE))
    assert m.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_AUTORESET


def test_nose_sites_are_not_collinear() -> None:
    noses = PetPhysics.from_room().nose_positions()
    a, b = noses[1] - noses[0], noses[2] - noses[0]
    assert abs(a[0] * b[1] - a[1] * b[0]) > 1e-3


# --- room variants -------------------------------------------------------------------------


@pytest.mark.parametrize("name", sorted(ROOM_VARIANTS))
def test_variant_round_trips_through_its_xml(name: str) -> None:
    spec = room_variant(name)
    xml = scene_xml(spec)
    assert 'file="' not in xml  # builtin textures only: nothing external to ship
    model = mujoco.MjModel.from_xml_string(xml)
    physics = PetPhysics.from_room(spec)
    assert model.ngeom == physics.model.ngeom
    np.testing.assert_allclose(physics.dock_positions(), np.array(spec.docks))
    assert physics.pet_pose() == pytest.approx(spec.pet_start, abs=1e-9)
    assert physics.ball_position() == pytest.approx(spec.ball)
    for i in range(len(spec.obstacles)):
        assert model.geom(f"obstacle_{i}").contype == 1


def test_the_xmls_skirting_is_the_one_the_code_builds_for_the_default_room() -> None:
    xml = mujoco.MjModel.from_xml_path(str(SCENE))
    built = PetPhysics.from_room().model.ptr
    for side in ("north", "south", "east", "west"):
        a, b = xml.geom(f"skirting_{side}"), built.geom(f"skirting_{side}")
        np.testing.assert_allclose(a.pos, b.pos, atol=1e-5)  # the XML has 6 digits
        np.testing.assert_allclose(a.size, b.size, atol=1e-5)
        np.testing.assert_allclose(a.quat, b.quat, atol=1e-5)
    for corner in CORNERS:  # a mesh's frame is its principal axes: compare where it lies
        verts = []
        for m in (xml, built):
            d = mujoco.MjData(m)
            mujoco.mj_kinematics(m, d)
            g, i = m.geom(f"cove_{corner}").id, m.mesh(f"cove_{corner}").id
            start, n = m.mesh_vertadr[i], m.mesh_vertnum[i]
            world = m.mesh_vert[start:start + n] @ d.geom_xmat[g].reshape(3, 3).T + d.geom_xpos[g]
            verts.append(world[np.lexsort(world.round(4).T)])  # whole vertices, in one order
        np.testing.assert_allclose(*verts, atol=1e-5)


def test_home_keyframe_rests_the_pet_at_the_origin() -> None:
    m = mujoco.MjModel.from_xml_path(str(SCENE))
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, m.key("home").id)
    mujoco.mj_step(m, d, 100)
    assert abs(d.qvel).max() < 1e-3  # at rest on its wheels and caster
    assert d.xpos[m.body("pet").id] == pytest.approx([0.0, 0.0, models.PET_REST_HEIGHT], abs=2e-3)


def test_small_room_moves_its_walls() -> None:
    root = build_scene(room_variant("small"))
    assert root.find("geom", "wall_east").pos[0] == pytest.approx(1.5 + models.WALL_THICKNESS / 2)


def test_dock_outside_the_room_is_refused_naming_it() -> None:
    with pytest.raises(ValueError, match=r"dock 1 at \(2\.5, 0\).*\[-1\.7, 1\.7\]"):
        RoomSpec(docks=((0.0, -1.0), (2.5, 0.0)))


def test_room_without_docks_is_refused() -> None:
    with pytest.raises(ValueError, match="at least one dock"):
        RoomSpec(docks=())


def test_non_positive_room_size_is_refused() -> None:
    with pytest.raises(ValueError, match=r"\(0\.0, 4\.0\)"):
        RoomSpec(size=(0.0, 4.0))


def test_flat_obstacle_is_refused() -> None:
    with pytest.raises(ValueError, match="half_size"):
        Obstacle(center=(0.0, 0.0), half_size=(0.0, 0.5))


def test_unknown_variant_lists_the_valid_names() -> None:
    with pytest.raises(ValueError, match=r"'attic'.*blocked, default, small, three_docks"):
        room_variant("attic")


def test_one_dock_room_removes_dock_1() -> None:
    physics = PetPhysics.from_room(RoomSpec(docks=((0.5, -1.0),)))
    assert physics.dock_positions().shape == (1, 2)
    assert physics.dock_radius == pytest.approx(models.DOCK_RADIUS)


# --- the pet in motion ---------------------------------------------------------------------


def test_full_forward_command_drives_straight_at_the_commanded_speed() -> None:
    physics = PetPhysics.from_room()
    top = physics.drive_speed_limits().forward[1]
    physics.set_drive(top, 0.0)
    physics.step(_steps(2.0, physics))
    x, y, heading = physics.pet_pose()
    assert 0.9 < x < 2 * top
    assert abs(y) < 0.02 and abs(heading) < 0.02
    assert physics.pet_velocity()[0] == pytest.approx(top, rel=0.05)
    assert physics.upright() > 0.99


def test_full_turn_command_rotates_in_place() -> None:
    physics = PetPhysics.from_room()
    top = physics.drive_speed_limits().turn[1]
    physics.set_drive(0.0, top)
    physics.step(_steps(1.0, physics))
    x, y, _ = physics.pet_pose()
    assert math.hypot(x, y) < 0.05
    assert physics.yaw_rate() == pytest.approx(top, rel=0.05)


def test_driving_into_a_wall_is_calm_and_felt_by_the_bumper() -> None:
    physics = PetPhysics.from_room()
    physics.place_pet(1.6, 0.0, 0.0)
    physics.set_drive(physics.drive_speed_limits().forward[1], 0.0)
    physics.step(_steps(2.0, physics))
    assert physics.bumper_force() > 0.2  # the skirting's slope under the wheels takes the rest
    assert abs(physics.pet_velocity()[0]) < 0.02
    assert physics.upright() > 0.98
    assert physics.warnings() == []


def test_pushed_ball_rolls_away_then_comes_to_rest() -> None:
    physics = PetPhysics.from_room()
    physics.place_pet(0.0, 0.0, 0.0)
    physics.place_ball(0.35, 0.0)
    physics.set_drive(0.5, 0.0)
    touched = False
    for _ in range(_steps(1.5, physics)):
        physics.step()
        touched = touched or physics.pet_ball_contact()
    assert touched
    assert physics.ball_position()[0] > 0.6
    physics.set_drive(-0.3, 0.0)
    physics.step(_steps(3.0, physics))
    assert physics.ball_speed() < 0.01
    assert not physics.pet_ball_contact()


def test_place_pet_sets_pose_and_stops_it() -> None:
    physics = PetPhysics.from_room()
    physics.set_drive(0.6, 2.0)
    physics.step(100)
    physics.place_pet(0.5, -0.25, 2.0)
    assert physics.pet_pose() == pytest.approx((0.5, -0.25, 2.0))
    assert physics.pet_velocity() == (0.0, 0.0)


def test_set_drive_clips_to_the_control_range() -> None:
    physics = PetPhysics.from_room()
    physics.set_drive(10.0, -10.0)
    limits = physics.drive_speed_limits()
    assert physics.named.data.ctrl["forward"] == limits.forward[1]
    assert physics.named.data.ctrl["turn"] == limits.turn[0]


def test_blocked_room_stops_a_pet_driving_straight_to_its_nearest_dock() -> None:
    spec = room_variant("blocked")
    physics = PetPhysics.from_room(spec)
    docks = physics.dock_positions()
    start = np.array(spec.pet_start[:2])
    nearest = docks[np.argmin(np.linalg.norm(docks - start, axis=1))]
    heading = spec.pet_start[2]
    assert np.allclose(
        (nearest - start) / np.linalg.norm(nearest - start), (math.cos(heading), math.sin(heading)))
    physics.set_drive(physics.drive_speed_limits().forward[1], 0.0)
    physics.step(_steps(4.0, physics))
    _, y, _ = physics.pet_pose()
    assert physics.bumper_force() > 0.2
    assert y > spec.obstacles[0].center[1]  # still on the start side of the obstacle


def test_set_drive_refuses_a_non_finite_command() -> None:
    with pytest.raises(ValueError, match="forward=nan"):
        PetPhysics.from_room().set_drive(float("nan"), 0.0)


def test_a_wider_skirting_keeps_its_slope_and_widens_the_ramps_coves_and_obstacle_hulls() -> None:
    wide = Skirting.of_width(0.45, cove_reach=1.2)
    assert wide.width == pytest.approx(0.45) and wide.slope == SKIRTING.slope
    for skirting in (wide, SKIRTING):
        root = build_scene(dataclasses.replace(room_variant("blocked"), skirting=skirting))
        m = mujoco.MjModel.from_xml_string(root.to_xml_string())
        # the ramp's slanted half-width spans the slope (and the bit inside the wall)
        slant = 2 * m.geom("skirting_south").size[1] * math.cos(skirting.slope)
        assert slant == pytest.approx(skirting.width + 0.02, abs=1e-6)
        cove = np.reshape(root.find("mesh", "cove_south_west").vertex, (-1, 3))
        assert skirting.cove_height < cove[:, 2].max() < 1.1 * skirting.cove_height
        assert np.abs(cove[:, :2]).max() == pytest.approx(skirting.cove_reach + 0.02)
        hull = np.reshape(root.find("mesh", "obstacle_0_skirting").vertex, (-1, 3))
        assert hull[:, 2].max() == pytest.approx(skirting.obstacle_height)
        half = room_variant("blocked").obstacles[0].half_size
        assert hull[:, 0].max() == pytest.approx(half[0] + skirting.obstacle_width)
    # round an obstacle, a skirting of its own: the wheeled pet's unless asked
    assert wide.obstacle_height == SKIRTING.height
    high = Skirting(obstacle_height=0.05)
    hull = np.reshape(build_scene(dataclasses.replace(room_variant("blocked"), skirting=high))
                      .find("mesh", "obstacle_0_skirting").vertex, (-1, 3))
    assert hull[:, 2].max() == pytest.approx(0.05)


@pytest.mark.parametrize("fields", [{"height": 0.0}, {"cove_reach": -1.0}, {"slope": 2.0},
                                    {"obstacle_height": 0.0}, {"cove_reach": math.nan},
                                    {"obstacle_height": math.nan}, {"height": math.inf}])
def test_a_skirting_without_a_slope_is_refused(fields: dict[str, float]) -> None:
    with pytest.raises(ValueError, match="skirting needs"):
        Skirting(**fields)
