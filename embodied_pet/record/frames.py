"""Frame sources for video: MuJoCo camera images (mujoco.Renderer) and grid rooms drawn with numpy.

Both give (H, W, 3) uint8 RGB frames from the body's current state. :class:`MujocoFrames` needs a
headless GL backend chosen before mujoco was imported (:func:`embodied_pet.gl.select`);
:class:`GridFrames` needs no GL and draws the figures' visual language: grey walls, food cells
with a black cross, the toy in the play colour, the pet coloured by what it does (purple eating,
red playing) with a white nose along its heading, and its recent trail fading with age.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from embodied_pet import gl
from embodied_pet.errors import check_one_of
from embodied_pet.record.colours import RGB, need_colour

EAT, PLAY = need_colour("hunger"), need_colour("play")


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

    def render(self) -> np.ndarray:
        """The camera's view of the current state, a new (H, W, 3) uint8 array."""
        self.renderer.update_scene(self._data, self._camera_id)
        return self.renderer.render()

    def close(self) -> None:
        """Frees the GL context (idempotent)."""
        self.renderer.close()


FLOOR = np.array((250, 250, 250), np.uint8)
GRID_LINE = (228, 228, 228)
WALL = (153, 153, 153)  # the figures' "0.6" grey
FOOD_CELL = (236, 226, 246)
OUTSIDE = (32, 32, 32)
TRANSIT = (110, 110, 110)
ACTIVITY_COLOURS = {"eating": EAT, "playing": PLAY}


class GridFrames:
    """Draws a grid body's room and pet from its state, with numpy (no GL).

    Args:
        body: a GridBody (``layout``, ``cell``, ``toy``, ``heading``, ``activity`` are read).
        size: (width, height) of the frames.
        top: rows at the top left free for the HUD strip.
        trail: how many recent positions :meth:`render`'s trail draws at most.
        activity_colours: the colour of each consummatory activity (the step library's; the
            paper's pet: eating purple, playing red).
    """

    def __init__(self, body: Any, size: tuple[int, int] = (640, 480), top: int = 0,
                 trail: int = 40, activity_colours: dict[str, RGB] | None = None) -> None:
        self.body, self.size, self.trail = body, size, trail
        self.activity_colours = ACTIVITY_COLOURS if activity_colours is None else activity_colours
        lay = body.layout
        w, h = size
        margin = max(2, w // 80)
        c = min((w - 2 * margin) // (lay.width + 2), (h - top - margin) // (lay.height + 2))
        if c < 3:
            raise ValueError(f"frame size {w}x{h} is too small for a {lay.width}x{lay.height} "
                             "grid (cells under 3 pixels); use 320x240 or larger")
        self.cell_px = c
        self._ox = (w - c * (lay.width + 2)) // 2
        self._oy = top + (h - top - c * (lay.height + 2)) // 2
        yy, xx = np.mgrid[0:c, 0:c] + 0.5 - c / 2
        self._xx, self._yy = xx, -yy  # y up, as in the room
        self._disks: dict[float, np.ndarray] = {}
        self._pets: dict[tuple[int, int], np.ndarray] = {}
        self._background = self._draw_background()

    def cell_origin(self, x: float, y: float) -> tuple[int, int]:
        """Top-left pixel (column, row) of the cell (x, y); the outer wall is the ring of cells
        at x = -1, x = width, y = -1 and y = height. A cell spans ``cell_px`` pixels."""
        c, height = self.cell_px, self.body.layout.height
        return self._ox + round((x + 1) * c), self._oy + round((height - y) * c)

    def _disk(self, radius: float) -> np.ndarray:
        """A boolean cell-sized mask of a centred disk, radius in cells."""
        mask = self._disks.get(radius)
        if mask is None:
            r = radius * self.cell_px
            mask = self._disks[radius] = self._xx ** 2 + self._yy ** 2 <= r * r
        return mask

    def _nose(self, heading: tuple[int, int]) -> np.ndarray:
        """Mask of the pet's nose: a bar from the centre towards ``heading``."""
        mask = self._pets.get(heading)
        if mask is None:
            hx, hy = heading
            norm = float(np.hypot(hx, hy)) or 1.0
            along = (self._xx * hx + self._yy * hy) / norm
            across = np.abs(self._xx * hy - self._yy * hx) / norm
            c = self.cell_px
            mask = (along >= 0) & (along <= 0.46 * c) & (across <= max(0.6, 0.07 * c))
            if not (hx or hy):
                mask = self._disk(0.1)
            self._pets[heading] = mask
        return mask

    def _paint(self, frame: np.ndarray, cell: tuple[float, float], mask: np.ndarray,
               colour: Sequence[int] | np.ndarray) -> None:
        x0, y0 = self.cell_origin(*cell)
        c = self.cell_px
        frame[y0:y0 + c, x0:x0 + c][mask] = colour

    def _draw_background(self) -> np.ndarray:
        lay, c = self.body.layout, self.cell_px
        w, h = self.size
        img = np.empty((h, w, 3), np.uint8)
        img[:] = OUTSIDE
        x0, y0 = self.cell_origin(-1, lay.height)
        x1, y1 = x0 + c * (lay.width + 2), y0 + c * (lay.height + 2)
        img[y0:y1, x0:x1] = WALL
        fx0, fy0 = self.cell_origin(0, lay.height - 1)
        img[fy0:fy0 + c * lay.height, fx0:fx0 + c * lay.width] = FLOOR
        for i in range(lay.width + 1):
            img[fy0:fy0 + c * lay.height, fx0 + i * c] = GRID_LINE
        for j in range(lay.height + 1):
            img[fy0 + j * c, fx0:fx0 + c * lay.width] = GRID_LINE
        full = np.ones((c, c), bool)
        for cell in lay.walls:
            self._paint(img, cell, full, WALL)
        t = max(0.6, 0.06 * c)
        cross = ((np.abs(self._xx - self._yy) <= t * 1.4) | (np.abs(self._xx + self._yy) <= t * 1.4)) \
            & (np.abs(self._xx) <= 0.32 * c) & (np.abs(self._yy) <= 0.32 * c)
        for cell in lay.food:
            self._paint(img, cell, full, FOOD_CELL)
            self._paint(img, cell, cross, (0, 0, 0))
        return img

    def render(self, trail: Sequence[tuple[float, float, str]] = (),
               came_from: tuple[float, float] | None = None, part: float = 1.0) -> np.ndarray:
        """The room now: a new (H, W, 3) uint8 array.

        Args:
            trail: recent (x, y, activity) positions, oldest first (episode table rows); the
                last ``self.trail`` are drawn, fading with age.
            came_from: the cell the pet moved from in the last tick; with ``part`` < 1 the pet
                is drawn that far along its move (a frame inside the tick).
            part: how far into the last tick, in [0, 1].
        """
        frame = self._background.copy()
        body = self.body
        recent = list(trail)[-self.trail:]
        dot = self._disk(0.16)
        for i, (x, y, activity) in enumerate(recent):
            colour = np.array(self.activity_colours.get(activity, TRANSIT), float)
            fade = 0.2 + 0.8 * (i + 1) / len(recent)
            self._paint(frame, (x, y), dot, (FLOOR + (colour - FLOOR) * fade).astype(np.uint8))
        self._paint(frame, body.toy, self._disk(0.3), PLAY)
        self._paint(frame, body.toy, self._disk(0.12), (255, 255, 255))
        activity = recent[-1][2] if recent else body.activity  # the agent's, as the table has it
        pet_colour = self.activity_colours.get(activity, (40, 40, 40))
        at: tuple[float, float] = body.cell
        if came_from is not None and part < 1.0:
            at = (came_from[0] + part * (body.cell[0] - came_from[0]),
                  came_from[1] + part * (body.cell[1] - came_from[1]))
        self._paint(frame, at, self._disk(0.42), pet_colour)
        self._paint(frame, at, self._nose(tuple(body.heading)), (255, 255, 255))
        return frame

    def close(self) -> None:
        """Nothing to free (for symmetry with :class:`MujocoFrames`)."""
