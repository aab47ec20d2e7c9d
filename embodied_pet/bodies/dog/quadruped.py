"""dm_control's suite quadruped as an attachable ``dm_control.mjcf`` model, and its poses.

The model is read from the installed dm_control (``suite/quadruped.xml`` with ``common.ASSETS``),
never copied. What a room provides is dropped: the floor, walls, terrain, target, ball, the global
camera, the skybox, the torso's tracking light and the global visual settings. The robot keeps its
sensors (IMU, velocimeter, toe force/torque, centre of mass, rangefinders), actuators, tendons,
equality constraints and the torso's cameras (``x``, ``y``, ``egocentric``). The torso's free
joint is removed: attach the model and give the attachment frame the free joint::

    dog = dog_model()
    frame = room.worldbody.attach(dog)
    frame.add("freejoint")
    prefix = attachment_prefix(dog)  # "quadruped/"

The toes get ``priority="1"`` and ``condim="3"``: a toe's contact with anything then has the
toe's parameters (friction 1.5, the suite's ``solref=".01 1" solimp=".9 .99 .003"``), which the
gait was measured with; with a default floor's softer contact (solref .02) the trot slips and a
move's travel varies three times as much. (In the suite the floor shares those defaults; there the
toes' condim 1 is lifted to the floor's 3.)

The model's ``<option timestep=".005">`` travels with it (mjcf merges it into the room's).
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import mujoco
import numpy as np
from dm_control import mjcf
from dm_control.suite import common

from embodied_pet.bodies.dog.gait import (
    LEGS,
    GaitParams,
    LegGeometry,
    joint_angles,
    neutral_feet,
    servo_targets,
)

MODEL_FILE = "quadruped.xml"
"""The suite's file, read from the installed dm_control."""

_ROOM_GEOMS = ("floor", "wall_px", "wall_py", "wall_nx", "wall_ny", "terrain")
_ROOM_ASSETS = (("hfield", "terrain"), ("texture", "skybox"), ("texture", "grid"),
                ("material", "grid"), ("texture", "ball"), ("material", "ball"),
                ("material", "decoration"), ("material", "target"),
                ("material", "target_default"), ("material", "target_highlight"))
_HINGES = ("yaw", "pitch", "knee", "ankle")
_SERVOS = ("yaw", "lift", "extend")


def dog_model() -> mjcf.RootElement:
    """The quadruped, read from the installed dm_control, ready to attach (see the module)."""
    dog = mjcf.from_xml_string(common.read_model(MODEL_FILE), assets=common.ASSETS)
    for name in _ROOM_GEOMS:
        dog.find("geom", name).remove()
    dog.find("site", "target").remove()
    dog.find("body", "ball").remove()
    dog.find("camera", "global").remove()
    dog.find("light", "light").remove()
    for kind, name in _ROOM_ASSETS:
        dog.find(kind, name).remove()
    dog.find("joint", "root").remove()
    for leg in LEGS:  # the toes' own contact, whatever the room's floor is (see the module)
        toe = dog.find("geom", f"toe_{leg}")
        toe.priority, toe.condim = 1, 3
    for child in dog.visual.all_children():  # the room's renderer settings, not the robot's
        for attribute in child.get_attributes():
            delattr(child, attribute)
    return dog


def attachment_prefix(dog: mjcf.RootElement) -> str:
    """The prefix the attachment gave the dog's names (``"quadruped/"`` when attached to a
    room's worldbody); ``""`` while it is not attached."""
    full = dog.find("body", "torso").full_identifier
    return str(full)[: -len("torso")]


class Scene(NamedTuple):
    """A standalone scene: ``root`` (floor, light, the attached dog), ``dog`` and its prefix."""

    root: mjcf.RootElement
    dog: mjcf.RootElement
    prefix: str


def build_scene(floor_size: float = 20.0) -> Scene:
    """A plane floor of ``floor_size`` m square, a light and the attached dog (for tests and
    probes; a room attaches ``dog_model()`` the same way)."""
    root = mjcf.RootElement(model="dog_scene")
    root.asset.add("texture", name="floor", type="2d", builtin="checker", width=256, height=256,
                   rgb1=[0.25, 0.3, 0.35], rgb2=[0.35, 0.4, 0.45])
    root.asset.add("material", name="floor", texture="floor", texrepeat=[floor_size] * 2)
    half = floor_size / 2
    root.worldbody.add("geom", name="floor", type="plane", size=[half, half, 0.1],
                       material="floor")
    root.worldbody.add("light", name="sun", pos=[0, 0, 6], dir=[0, 0, -1], directional=True)
    dog = dog_model()
    frame = root.worldbody.attach(dog)
    frame.add("freejoint")
    return Scene(root, dog, attachment_prefix(dog))


def _free_joint_of(model: Any, body: int) -> int:
    """The free joint that moves ``body``: its own or its nearest ancestor's."""
    while body > 0:
        for j in range(int(model.body_jntadr[body]),
                       int(model.body_jntadr[body]) + int(model.body_jntnum[body])):
            if model.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE:
                return j
        body = int(model.body_parentid[body])
    raise ValueError("the dog has no free joint: attach it and add one on the attachment frame "
                     "(frame = room.worldbody.attach(dog); frame.add('freejoint'))")


class DogIndex:
    """Indices of the dog's state in a compiled model, resolved once by name.

    Attributes:
        root_qpos, root_qvel: addresses of the free joint's 7 qpos and 6 qvel.
        torso_offset, torso_quat: the torso's pose in the free-jointed body's frame.
        hinge_qpos: (4, 4) qpos addresses, per leg yaw, pitch, knee, ankle.
        hinge_qvel: (16,) their qvel addresses.
        servos: (12,) actuator ids, per leg yaw, lift, extend (the gait's order).
        servo_act: (12,) their filter-state (``act``) addresses.
    """

    def __init__(self, model: Any, prefix: str) -> None:
        m = model
        torso = m.body(prefix + "torso").id
        joint = _free_joint_of(m, torso)
        self.root_qpos, self.root_qvel = int(m.jnt_qposadr[joint]), int(m.jnt_dofadr[joint])
        moved = int(m.jnt_bodyid[joint])
        self.torso_offset = np.zeros(3)
        self.torso_quat = np.array([1.0, 0.0, 0.0, 0.0])
        body = torso
        while body != moved:  # compose the fixed offsets up to the jointed body
            self.torso_offset = m.body_pos[body] + _quat_rotate(m.body_quat[body],
                                                                self.torso_offset)
            self.torso_quat = _quat_mul(m.body_quat[body], self.torso_quat)
            body = int(m.body_parentid[body])
        hinges = [[m.joint(f"{prefix}{h}_{leg}").id for h in _HINGES] for leg in LEGS]
        self.hinge_qpos = np.array([[m.jnt_qposadr[j] for j in row] for row in hinges])
        self.hinge_qvel = np.array([m.jnt_dofadr[j] for row in hinges for j in row])
        self.servos = np.array([m.actuator(f"{prefix}{s}_{leg}").id
                                for leg in LEGS for s in _SERVOS])
        self.servo_act = np.array([m.actuator_actadr[a] for a in self.servos])


def _quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    out = np.zeros(4)
    mujoco.mju_mulQuat(out, np.asarray(a, dtype=float), np.asarray(b, dtype=float))
    return out


def _quat_rotate(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    out = np.zeros(3)
    mujoco.mju_rotVecQuat(out, np.asarray(v, dtype=float), np.asarray(q, dtype=float))
    return out


def leg_geometry(model: Any, prefix: str) -> LegGeometry:
    """The legs' kinematics (``gait.LegGeometry``) read from the compiled model."""
    m = model
    torso = m.body(prefix + "torso").id
    hips = [m.body(f"{prefix}hip_{leg}").id for leg in LEGS]
    if any(int(m.body_parentid[h]) != torso for h in hips):
        raise ValueError("the hips are not children of the torso")
    hip_xyz = np.array([m.body_pos[h] for h in hips])
    hip_yaw = np.array([2 * math.atan2(m.body_quat[h][3], m.body_quat[h][0]) for h in hips])

    def planar(name: str) -> tuple[float, float]:
        x, _, z = m.body_pos[m.body(f"{prefix}{name}_front_left").id]
        return float(x), float(z)

    def coefficients(tendon: str) -> tuple[float, float, float]:
        t = m.tendon(f"{prefix}{tendon}_front_left").id
        adr, num = int(m.tendon_adr[t]), int(m.tendon_num[t])
        by_joint = {int(m.wrap_objid[w]): float(m.wrap_prm[w]) for w in range(adr, adr + num)}
        joints = [m.joint(f"{prefix}{h}_front_left").id for h in _HINGES[1:]]
        return tuple(by_joint.get(j, 0.0) for j in joints)  # type: ignore[return-value]

    toe = m.geom(prefix + "toe_front_left").id
    return LegGeometry(hip_xyz=hip_xyz, hip_yaw=hip_yaw, thigh=planar("knee"),
                       shin=planar("ankle"), foot=planar("toe"),
                       toe_radius=float(m.geom_size[toe][0]),
                       lift_coef=coefficients("lift"), extend_coef=coefficients("extend"))


def place_upright(physics: Any, prefix: str, x: float, y: float, heading: float,
                  params: GaitParams | None = None, floor_z: float = 0.0) -> None:
    """Puts the dog upright at rest in the neutral stance: the torso's centre at (x, y) and
    ``params.stance_height`` above ``floor_z``, facing ``heading`` (rad, from +x towards +y),
    the legs' hinges, servo inputs and servo filter states at the stance, velocities zero.
    Touches only the dog's state; then runs ``mj_forward``."""
    params = params or GaitParams()
    m, d = physics.model.ptr, physics.data.ptr
    index = DogIndex(m, prefix)
    geom = leg_geometry(m, prefix)
    torso_quat = np.array([math.cos(heading / 2), 0.0, 0.0, math.sin(heading / 2)])
    inverse = np.zeros(4)
    mujoco.mju_negQuat(inverse, index.torso_quat)
    root_quat = _quat_mul(torso_quat, inverse)
    torso_pos = np.array([x, y, floor_z + params.stance_height])
    d.qpos[index.root_qpos:index.root_qpos + 3] = torso_pos - _quat_rotate(root_quat,
                                                                          index.torso_offset)
    d.qpos[index.root_qpos + 3:index.root_qpos + 7] = root_quat
    d.qvel[index.root_qvel:index.root_qvel + 6] = 0.0
    angles = joint_angles(neutral_feet(params, geom), geom)
    d.qpos[index.hinge_qpos.ravel()] = angles.ravel()
    d.qvel[index.hinge_qvel] = 0.0
    stance = servo_targets(angles, geom)
    d.ctrl[index.servos] = stance
    d.act[index.servo_act] = stance
    mujoco.mj_forward(m, d)
