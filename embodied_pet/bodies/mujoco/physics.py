"""The pet's MuJoCo physics: a dm_control Physics with named, cheap accessors for the pet's world.

Every name is resolved to an index once, when the physics is built or reloaded; the per-tick
accessors are plain numpy slices of `data.sensordata`, `data.qpos` and friends (by-name reads cost
three to four times as much). Position sensors are current after `step()` (dm_control finishes each
step with `mj_step1`) and after `forward()`; `bumper_force` and the IMU accelerometer are from the
last full step.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import mujoco
import numpy as np
from dm_control import mjcf

from embodied_pet.bodies.arena.models import BALL_RADIUS, PET_REST_HEIGHT, RoomSpec, build_scene


class DriveLimits(NamedTuple):
    """Control ranges of the two drive actuators.

    Attributes:
        forward: (min, max) forward speed command in m/s.
        turn: (min, max) yaw rate command in rad/s (positive turns left).
    """

    forward: tuple[float, float]
    turn: tuple[float, float]


class PetPhysics(mjcf.Physics):
    """Physics of the pet in a room, with the accessors the pet's body reads each tick.

    Build it with `PetPhysics.from_room(spec)` or `PetPhysics.from_mjcf_model(build_scene(spec))`.
    """

    @classmethod
    def from_room(cls, spec: RoomSpec | None = None) -> PetPhysics:
        """Builds the scene for `spec` (the default room when None) and compiles it."""
        return cls.from_mjcf_model(build_scene(spec))

    def _reload_from_data(self, data) -> None:  # type: ignore[no-untyped-def]
        super()._reload_from_data(data)
        self._resolve()

    def _resolve(self) -> None:
        """Resolves every name the accessors use to indices and caches views of the buffers."""
        m, d = self.model.ptr, self.data.ptr

        def sensor(name: str) -> slice:
            i = m.sensor(name).id
            adr = int(m.sensor_adr[i])
            return slice(adr, adr + int(m.sensor_dim[i]))

        self._sensordata = d.sensordata
        self._qpos, self._qvel, self._ctrl = d.qpos, d.qvel, d.ctrl
        self._xmat = d.xmat
        self._act_force, self._act_vel = d.actuator_force, d.actuator_velocity
        self._warning_numbers = d.warning.number

        self._s_pos = sensor("pet_pos")
        self._s_quat = sensor("pet_quat")
        self._s_touch = sensor("bumper_touch")
        self._s_gyro = sensor("imu_gyro")
        self._s_noses = np.r_[sensor("nose_left_pos"), sensor("nose_right_pos"),
                              sensor("nose_tip_pos")].reshape(3, 3)[:, :2]

        self._pet_body = m.body("pet").id
        root = m.joint("pet_root")
        self._pet_qpos = int(m.jnt_qposadr[root.id])
        self._pet_qvel = int(m.jnt_dofadr[root.id])
        self._wheel_qvel = [int(m.jnt_dofadr[m.joint(n).id]) for n in ("left_wheel", "right_wheel")]
        ball = m.joint("ball_root")
        self._ball_qpos = int(m.jnt_qposadr[ball.id])
        self._ball_qvel = int(m.jnt_dofadr[ball.id])
        self._ball_geom = m.geom("ball").id

        pet_bodies = {self._pet_body, m.body("left_wheel").id, m.body("right_wheel").id}
        self._pet_geoms = frozenset(
            int(g) for g in np.flatnonzero(np.isin(m.geom_bodyid, list(pet_bodies))))

        self._act = np.array([m.actuator("forward").id, m.actuator("turn").id])
        self._ctrl_lo = m.actuator_ctrlrange[self._act, 0].copy()
        self._ctrl_hi = m.actuator_ctrlrange[self._act, 1].copy()

        docks, i = [], 0
        while mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, f"dock_{i}_zone") >= 0:
            site = m.site(f"dock_{i}_zone")
            body = int(m.site_bodyid[site.id])
            docks.append(m.body_pos[body, :2] + m.site_pos[site.id, :2])
            i += 1
        self._docks = np.array(docks).reshape(-1, 2)
        self._dock_radius = float(m.site_size[m.site("dock_0_zone").id, 0]) if docks else 0.0

    # --- pet ---------------------------------------------------------------------------------

    def pet_pose(self) -> tuple[float, float, float]:
        """Returns (x, y, heading) of the pet's body frame: m, m, rad in (-pi, pi], 0 faces +x.

        From the `pet_pos` and `pet_quat` sensors (site `origin` sits at the body frame).
        """
        s = self._sensordata
        x, y = s[self._s_pos][:2]
        w, qx, qy, qz = s[self._s_quat]
        heading = math.atan2(2.0 * (w * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz))
        return float(x), float(y), heading

    def pet_velocity(self) -> tuple[float, float]:
        """Returns the pet body frame's velocity (vx, vy) in the world frame, m/s."""
        v = self._qvel[self._pet_qvel:self._pet_qvel + 2]
        return float(v[0]), float(v[1])

    def yaw_rate(self) -> float:
        """Returns the pet's yaw rate in rad/s (IMU gyro about the chassis z axis)."""
        return float(self._sensordata[self._s_gyro][2])

    def upright(self) -> float:
        """Returns the world z component of the chassis z axis: 1 upright, 0 on its side."""
        return float(self._xmat[self._pet_body, 8])

    def nose_positions(self) -> np.ndarray:
        """Returns the world xy of the sites nose_left, nose_right, nose_tip as a (3, 2) array."""
        return self._sensordata[self._s_noses]

    def bumper_force(self) -> float:
        """Returns the normal force on the front bumper in N (the `bumper_touch` sensor)."""
        return float(self._sensordata[self._s_touch][0])

    # --- ball and docks ----------------------------------------------------------------------

    def ball_position(self) -> tuple[float, float]:
        """Returns the ball centre's world (x, y) in m."""
        p = self._qpos[self._ball_qpos:self._ball_qpos + 2]
        return float(p[0]), float(p[1])

    def ball_speed(self) -> float:
        """Returns the ball centre's linear speed in m/s."""
        v = self._qvel[self._ball_qvel:self._ball_qvel + 3]
        return float(math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]))

    def pet_ball_contact(self) -> bool:
        """Returns True when any geom of the pet touches the ball geom."""
        ball, pet = self._ball_geom, self._pet_geoms
        for a, b in self.data.ptr.contact.geom.tolist():  # a plain loop beats numpy at ~5 contacts
            if (a == ball and b in pet) or (b == ball and a in pet):
                return True
        return False

    def dock_positions(self) -> np.ndarray:
        """Returns the world xy of each dock's charging-zone centre, an (n, 2) array (a copy)."""
        return self._docks.copy()

    @property
    def dock_radius(self) -> float:
        """Radius of a dock's charging zone in m."""
        return self._dock_radius

    # --- commands and placement --------------------------------------------------------------

    def drive_speed_limits(self) -> DriveLimits:
        """Returns the control ranges of the `forward` (m/s) and `turn` (rad/s) actuators."""
        return DriveLimits(forward=(float(self._ctrl_lo[0]), float(self._ctrl_hi[0])),
                           turn=(float(self._ctrl_lo[1]), float(self._ctrl_hi[1])))

    def set_drive(self, forward: float, turn: float) -> None:
        """Commands forward speed (m/s) and yaw rate (rad/s, + is left), clipped to ctrlrange.

        Raises:
            ValueError: if a command is not finite.
        """
        if not (math.isfinite(forward) and math.isfinite(turn)):
            raise ValueError(f"drive commands must be finite; got forward={forward}, turn={turn}")
        a = self._act
        self._ctrl[a[0]] = min(max(forward, self._ctrl_lo[0]), self._ctrl_hi[0])
        self._ctrl[a[1]] = min(max(turn, self._ctrl_lo[1]), self._ctrl_hi[1])

    def place_pet(self, x: float, y: float, heading: float) -> None:
        """Puts the pet at rest at (x, y) on the floor facing `heading` (rad), then mj_forward."""
        q = self._pet_qpos
        self._qpos[q:q + 7] = (x, y, PET_REST_HEIGHT,
                               math.cos(heading / 2), 0.0, 0.0, math.sin(heading / 2))
        v = self._pet_qvel
        self._qvel[v:v + 6] = 0.0
        self._qvel[self._wheel_qvel] = 0.0
        self.forward()

    def place_ball(self, x: float, y: float) -> None:
        """Puts the ball at rest on the floor at (x, y), then mj_forward."""
        q, v = self._ball_qpos, self._ball_qvel
        self._qpos[q:q + 7] = (x, y, BALL_RADIUS, 1.0, 0.0, 0.0, 0.0)
        self._qvel[v:v + 6] = 0.0
        self.forward()

    # --- health ------------------------------------------------------------------------------

    def warnings(self) -> list[str]:
        """Returns the names of the MuJoCo warnings (mujoco.mjtWarning) whose counters are > 0."""
        return [mujoco.mjtWarning(i).name for i in np.flatnonzero(self._warning_numbers)]

    @property
    def sim_time(self) -> float:
        """Simulated time in s."""
        return float(self.data.ptr.time)
