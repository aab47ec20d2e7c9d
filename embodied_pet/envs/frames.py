"""Frames of an env episode: the MuJoCo camera through dm_control's ``physics.render``, or the
grid room drawn with numpy (:class:`~embodied_pet.record.frames.GridFrames`)."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from embodied_pet import gl
from embodied_pet.errors import ConfigError
from embodied_pet.record.colours import activity_colours
from embodied_pet.record.frames import QUALITIES, GridFrames

_GL_CHOSEN = False


def select_gl() -> None:
    """Choose the headless GL backend once per process, before MuJoCo renders: EGL, then
    OSMesa (MUJOCO_GL honoured strictly); only checked when MuJoCo is already imported."""
    global _GL_CHOSEN
    if not _GL_CHOSEN:
        gl.select(probe=gl.imported_backend() is None)
        _GL_CHOSEN = True


def frame_source(body: Any, library: Any, size: tuple[int, int], camera: str, quality: str,
                 trail: Sequence[tuple[float, float, str]]) -> Callable[[], np.ndarray]:
    """A function that renders ``body`` now, a (height, width, 3) uint8 array.

    Args:
        body: the episode's body; a MuJoCo one renders its ``physics`` from ``camera``.
        library: the step library (the grid colours its consummatory activities).
        size: (width, height).
        camera, quality: the MuJoCo camera and render preset (``record.frames.QUALITIES``).
        trail: the grid pet's recent (x, y, activity), oldest first, read at each frame.

    Raises:
        ConfigError: the size exceeds the model's off-screen buffer.
        GLBackendError: MuJoCo cannot make a rendering context; the message says how to fix it.
    """
    w, h = size
    physics = getattr(body, "physics", None)
    if physics is None:
        frames = GridFrames(body, size, activity_colours=activity_colours(library))
        return lambda: frames.render(trail)
    select_gl()
    q, model = QUALITIES[quality], physics.model.ptr
    ow, oh = model.vis.global_.offwidth, model.vis.global_.offheight
    if w > ow or h > oh:
        raise ConfigError(f"size {w}x{h} exceeds the model's off-screen buffer {ow}x{oh}")
    model.vis.quality.offsamples = q.msaa  # read once, when the rendering context is made
    flags = {"shadow": q.shadow, "reflection": q.reflection, "skybox": q.skybox}
    try:
        physics.contexts  # noqa: B018 - make the GL context now, to report a failure here
    except Exception as err:
        backend = gl.imported_backend() or ""
        raise gl.GLBackendError(
            f"MuJoCo rendering failed with MUJOCO_GL={backend}: {err}; fix: "
            f"{gl.FIXES.get(backend, 'set MUJOCO_GL=egl or osmesa')}") from err
    return lambda: physics.render(h, w, camera_id=camera, render_flag_overrides=flags)
