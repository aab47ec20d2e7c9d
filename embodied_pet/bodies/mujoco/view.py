"""What draws the MuJoCo pet: camera frames through ``mujoco.Renderer`` and its room for rerun.

:class:`MujocoFrames` needs a headless GL backend chosen before mujoco was imported
(:func:`embodied_pet.gl.select`). The rerun scene is read from the body's :class:`RoomSpec` and
physics (walls, docks, obstacles, the skirting's bands and the corner coves).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from embodied_pet import gl
from embodied_pet.bodies.contract import RGB, FrameSource, Recent
from embodied_pet.bodies.mujoco.body import MujocoBody
from embodied_pet.bodies.mujoco.models import BALL_RADIUS, CORNERS, WALL_HEIGHT, WALL_THICKNESS
from embodied_pet.bodies.mujoco.skirting import SKIRTING_HEIGHT, cove_top, skirting_width
from embodied_pet.bodies.scene import Boxes, PoseSampler, Scene, floor_box, outer_walls
from embodied_pet.errors import check_one_of


@dataclass(frozen=True)
class Quality:
    """A MuJoCo rendering preset.

    Attributes:
        msaa: multisamples of the off-screen buffer (``model.vis.quality.offsamples``).
        shadow: render shadow maps (``mjRND_SHADOW``).
        reflection: render floor reflections (``mjRND_REFLECTION``, an extra scene pass).
        skybox: draw the skybox (``mjRND_SKYBOX``; black background without).
    """

    msaa: int
    shadow: bool
    reflection: bool
    skybox: bool


QUALITIES = {
    "fast": Quality(msaa=0, shadow=False, reflection=False, skybox=False),
    "balanced": Quality(msaa=0, shadow=True, reflection=True, skybox=True),
    "high": Quality(msaa=4, shadow=True, reflection=True, skybox=True),
}
"""Presets from cheapest to prettiest (llvmpipe: shadows and reflections cost most)."""


def camera_names(model: Any) -> list[str]:
    """Names of the cameras of an MjModel, in id order."""
    return [model.camera(i).name for i in range(model.ncam)]


class MujocoFrames:
    """Renders a MuJoCo physics from one of its cameras, with one `mujoco.Renderer` made once.

    Args:
        physics: a dm_control Physics (``physics.model.ptr``/``physics.data.ptr`` are used).
        size: (width, height), at most the model's off-screen buffer (offwidth x offheight).
        camera: a camera name of the model (the pet's scene: overview, chase, follow).
        quality: a key of :data:`QUALITIES`.

    Raises:
        ValueError: an unknown camera or quality, or a size larger than the off-screen buffer.
        GLBackendError: mujoco was imported without a headless backend, or the renderer fails.
    """

    def __init__(self, physics: Any, size: tuple[int, int] = (640, 480), camera: str = "overview",
                 quality: str = "fast") -> None:
        model, self._data = physics.model.ptr, physics.data.ptr
        cameras = camera_names(model)
        check_one_of("camera (one of the model's)", camera, cameras)
        check_one_of("render quality", quality, QUALITIES)
        w, h = size
        ow, oh = model.vis.global_.offwidth, model.vis.global_.offheight
        if w > ow or h > oh:
            raise ValueError(f"frame size {w}x{h} exceeds the model's off-screen buffer {ow}x{oh}; "
                             f"use at most {ow}x{oh} or raise <visual><global offwidth offheight>")
        backend = gl.imported_backend()
        if backend not in gl.BACKENDS:
            raise gl.GLBackendError(
                f"mujoco was imported with the {backend!r} GL backend, which cannot render "
                "headless; call embodied_pet.gl.select() before importing mujoco, or set "
                "MUJOCO_GL=egl (or osmesa)")
        import mujoco

        self.size, self.camera, self.quality = (w, h), camera, quality
        q = QUALITIES[quality]
        samples = model.vis.quality.offsamples
        model.vis.quality.offsamples = q.msaa  # read once, when the MjrContext is made
        try:
            self.renderer = mujoco.Renderer(model, height=h, width=w)
        except Exception as err:
            raise gl.GLBackendError(
                f"mujoco.Renderer({w}x{h}) failed with MUJOCO_GL={backend}: {err}; fix: "
                f"{gl.FIXES.get(backend or '', 'set MUJOCO_GL=egl or osmesa')}") from err
        finally:
            model.vis.quality.offsamples = samples
        flags, rnd = self.renderer.scene.flags, mujoco.mjtRndFlag
        flags[rnd.mjRND_SHADOW] = q.shadow
        flags[rnd.mjRND_REFLECTION] = q.reflection
        flags[rnd.mjRND_SKYBOX] = q.skybox
        self._camera_id = cameras.index(camera)
        self.history = 0

    def render(self, recent: Recent = (), part: float = 1.0) -> np.ndarray:
        """The camera's view of the physics as it is, a new (H, W, 3) uint8 array (``recent``
        and ``part`` do not apply: the physics is where it is)."""
        self.renderer.update_scene(self._data, self._camera_id)
        return self.renderer.render()

    def close(self) -> None:
        """Frees the GL context (idempotent)."""
        self.renderer.close()


def mujoco_scene(body: MujocoBody) -> Scene:
    """The MuJoCo room from the body's RoomSpec and physics (walls, docks, obstacle heights)."""
    spec, phys = body.spec, body.physics
    hx, hy = spec.size[0] / 2, spec.size[1] / 2
    extent = (-hx, hx, -hy, hy)
    obstacles = Boxes.of([(o.center[0], o.center[1], o.height / 2, o.half_size[0], o.half_size[1],
                           o.height / 2) for o in spec.obstacles])
    docks = np.array([(x, y, 0.002) for x, y in phys.dock_positions()], np.float32).reshape(-1, 3)
    w, h = skirting_width(), SKIRTING_HEIGHT / 2
    bands = [(0.0, hy - w / 2, h / 2, hx, w / 2, h / 2), (0.0, -hy + w / 2, h / 2, hx, w / 2, h / 2),
             (hx - w / 2, 0.0, h / 2, w / 2, hy, h / 2), (-hx + w / 2, 0.0, h / 2, w / 2, hy, h / 2)]
    for o in spec.obstacles:
        (cx, cy), (ox, oy) = o.center, o.half_size
        bands.append((cx, cy, h / 2, ox + w, oy + w, h / 2))
    coves = np.array([(sx * hx + x, sy * hy + y, z) for sx, sy in CORNERS.values()
                      for x, y, z in cove_top((sx, sy))], np.float32)
    return Scene(floor=floor_box(extent, 0.01), walls=outer_walls(extent, WALL_THICKNESS, WALL_HEIGHT),
                 obstacles=obstacles, food=Boxes.of([]), docks=docks,
                 dock_radius=float(phys.dock_radius),
                 pet_center=(0.0, 0.0, 0.01), pet_half_size=(0.1, 0.1, 0.025),
                 arrow_origin=(0.0, 0.0, 0.045), arrow_vector=(0.22, 0.0, 0.0),
                 ball_radius=BALL_RADIUS, trail_z=0.003, skirting=Boxes.of(bands),
                 coves=coves, series=("soc", "upright"))


def mujoco_sampler(body: MujocoBody) -> PoseSampler:
    """Pose of the bodies ``pet`` and ``ball``: MuJoCo's xpos and xquat (w, x, y, z)."""
    m, d = body.physics.model.ptr, body.physics.data.ptr
    pet, ball = m.body("pet").id, m.body("ball").id
    xpos, xquat = d.xpos, d.xquat

    def sample() -> list[float]:
        return xpos[pet].tolist() + xquat[pet].tolist() + xpos[ball].tolist() + xquat[ball].tolist()

    return sample


class MujocoView:
    """The MuJoCo pet's view (see :class:`~embodied_pet.bodies.contract.BodyView`)."""

    def __init__(self, body: MujocoBody) -> None:
        self.body = body

    def frames(self, size: tuple[int, int], camera: str, quality: str, top: int,
               colours: Mapping[str, RGB]) -> FrameSource:
        """A camera of the scene through ``mujoco.Renderer`` (the overlay draws over it);
        no camera: the overview."""
        return MujocoFrames(self.body.physics, size, camera or "overview", quality)

    def scene(self) -> Scene:
        return mujoco_scene(self.body)

    def sampler(self) -> PoseSampler:
        return mujoco_sampler(self.body)
