"""Frames of an env episode, from the body's view: the MuJoCo pet's camera, the grid room drawn
with numpy, or a plug-in body's own frames."""

from __future__ import annotations

from embodied_pet import gl
from embodied_pet.bodies.contract import Body, FrameSource
from embodied_pet.bodies.kind import BodyKind
from embodied_pet.colours import activity_colours
from embodied_pet.core.library import StepLibrary
from embodied_pet.errors import ConfigError

_GL_CHOSEN = False


def select_gl() -> None:
    """Choose the headless GL backend once per process, before MuJoCo renders: EGL, then
    OSMesa (MUJOCO_GL honoured strictly); only checked when MuJoCo is already imported."""
    global _GL_CHOSEN
    if not _GL_CHOSEN:
        gl.select(probe=gl.imported_backend() is None)
        _GL_CHOSEN = True


def frame_source(kind: BodyKind, body: Body, library: StepLibrary, size: tuple[int, int],
                 camera: str, quality: str) -> FrameSource:
    """The frame source of ``body`` (its kind's view).

    Args:
        library: the step library (the grid colours its consummatory activities).
        size: (width, height).
        camera, quality: the body's camera and render preset.

    Raises:
        ConfigError: the body has no view, or cannot draw frames of ``size``.
        GLBackendError: the renderer cannot make a GL context; the message says how to fix it.
    """
    if kind.view is None:
        raise ConfigError(f"the {kind.name} body has no view: it cannot render frames")
    if kind.gl:
        select_gl()
    try:
        return kind.view(body).frames(size, camera, quality, 0, activity_colours(library))
    except gl.GLBackendError:
        raise
    except ValueError as exc:
        raise ConfigError(str(exc)) from None
