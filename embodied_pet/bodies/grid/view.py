"""What draws the grid pet: its room as video frames (numpy, no GL) and as a flat rerun scene.

:class:`GridFrames` draws the figures' visual language: grey walls, food cells with a black
cross, the toy in the play colour, the pet coloured by what it does (purple eating, red
playing) with a white nose along its heading, and its recent trail fading with age. The rerun
scene makes each cell ``figure_geometry()['cell']`` metres wide.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

from embodied_pet.bodies.contract import RGB, FrameSource, Recent
from embodied_pet.bodies.grid.body import GridBody
from embodied_pet.bodies.scene import Boxes, PoseSampler, Scene, floor_box, outer_walls
from embodied_pet.colours import need_colour

FLOOR = np.array((250, 250, 250), np.uint8)
GRID_LINE = (228, 228, 228)
WALL = (153, 153, 153)  # the figures' "0.6" grey
FOOD_CELL = (236, 226, 246)
OUTSIDE = (32, 32, 32)
TRANSIT = (110, 110, 110)
PLAY = need_colour("play")
ACTIVITY_COLOURS = {"eating": need_colour("hunger"), "playing": PLAY}


class GridFrames:
    """Draws a grid body's room and pet from its state, with numpy (no GL).

    Args:
        body: the grid pet (``layout``, ``cell``, ``toy``, ``heading``, ``activity`` are read).
        size: (width, height) of the frames.
        top: rows at the top left free for the HUD strip.
        trail: how many recent positions :meth:`render`'s trail draws at most.
        activity_colours: the colour of each consummatory activity (the step library's; the
            paper's pet: eating purple, playing red).
    """

    def __init__(self, body: GridBody, size: tuple[int, int] = (640, 480), top: int = 0,
                 trail: int = 40, activity_colours: Mapping[str, RGB] | None = None) -> None:
        self.body, self.size, self.trail = body, size, trail
        self.history = trail + 1  # the trail and the cell the pet came from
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

    def render(self, recent: Recent = (), part: float = 1.0) -> np.ndarray:
        """The room now: a new (H, W, 3) uint8 array.

        Args:
            recent: recent (x, y, activity) rows, oldest first (episode table rows); the last
                ``self.trail`` are drawn, fading with age, and the one before the last is the
                cell the pet moved from in the last tick.
            part: how far into the last tick, in [0, 1]: with ``part`` < 1 the pet is drawn
                that far along its move (a frame inside the tick).
        """
        frame = self._background.copy()
        body = self.body
        rows = list(recent)
        came_from = (rows[-2][0], rows[-2][1]) if len(rows) > 1 else None
        recent = rows[-self.trail:]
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
        self._paint(frame, at, self._nose(body.heading), (255, 255, 255))
        return frame

    def close(self) -> None:
        """Nothing to free (numpy draws it)."""


def grid_scene(body: GridBody) -> Scene:
    """The grid room: cells become ``cell``-metre squares; walls are half a cell high."""
    geo = body.figure_geometry()
    u = float(geo["cell"])
    x0, x1, y0, y1 = (v * u for v in geo["extent"])
    extent = (x0, x1, y0, y1)
    walls = Boxes.of([((x + w / 2) * u, (y + h / 2) * u, 0.25 * u, w / 2 * u, h / 2 * u, 0.25 * u)
                      for x, y, w, h in geo["walls"]])
    food = Boxes.of([(x * u, y * u, 0.01 * u, 0.45 * u, 0.45 * u, 0.01 * u)
                     for x, y in geo["food"]])
    return Scene(floor=floor_box(extent, 0.02 * u), walls=outer_walls(extent, 0.3 * u, 0.5 * u),
                 obstacles=walls, food=food, docks=np.zeros((0, 3), np.float32), dock_radius=0.0,
                 pet_center=(0.0, 0.0, 0.2 * u), pet_half_size=(0.35 * u, 0.25 * u, 0.2 * u),
                 arrow_origin=(0.0, 0.0, 0.45 * u), arrow_vector=(0.6 * u, 0.0, 0.0),
                 ball_radius=0.25 * u, trail_z=0.05 * u)


def grid_sampler(body: GridBody) -> PoseSampler:
    """Pose of the grid pet (its cell and heading, a turn about z) and of the toy, in m."""
    u = float(body.figure_geometry()["cell"])
    toy_z = 0.25 * u

    def sample() -> list[float]:
        (x, y), (hx, hy), (tx, ty) = body.cell, body.heading, body.toy
        half = 0.5 * math.atan2(hy, hx)
        return [x * u, y * u, 0.0, math.cos(half), 0.0, 0.0, math.sin(half),
                tx * u, ty * u, toy_z, 1.0, 0.0, 0.0, 0.0]

    return sample


class GridView:
    """The grid pet's view (see :class:`~embodied_pet.bodies.contract.BodyView`)."""

    def __init__(self, body: GridBody) -> None:
        self.body = body

    def frames(self, size: tuple[int, int], camera: str, quality: str, top: int,
               colours: Mapping[str, RGB]) -> FrameSource:
        """The room drawn with numpy (the camera and the quality do not apply)."""
        return GridFrames(self.body, size, top=top, activity_colours=colours)

    def scene(self) -> Scene:
        return grid_scene(self.body)

    def sampler(self) -> PoseSampler:
        return grid_sampler(self.body)
