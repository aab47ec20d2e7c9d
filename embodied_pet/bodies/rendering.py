"""Frames of a MuJoCo physics from one of its cameras, for any body simulated in MuJoCo (the
wheeled pet, a plug-in body in its own MJCF): one ``mujoco.Renderer``, made once, with a
quality preset.

It needs a headless GL backend chosen before mujoco was imported (:func:`embodied_pet.gl.
select`); mujoco itself is imported only when a renderer is made.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from embodied_pet import gl, interrupts
from embodied_pet.bodies.contract import Recent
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
            with interrupts.critical():  # a signal never leaves half a GL context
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
        self._closed = False

    def render(self, recent: Recent = (), part: float = 1.0) -> np.ndarray:
        """The camera's view of the physics as it is, a new (H, W, 3) uint8 array (``recent``
        and ``part`` do not apply: the physics is where it is)."""
        self.renderer.update_scene(self._data, self._camera_id)
        return self.renderer.render()

    def close(self) -> None:
        """Frees the GL context (idempotent; a stop signal waits until it is freed, which a
        signal between freeing it and forgetting it would otherwise do twice)."""
        with interrupts.critical():
            if not self._closed:
                self._closed = True
                self.renderer.close()
