"""Rooms for the MuJoCo pet: what a room holds (size, docks, obstacles, ball, start) and the named
variants. Plain data with no engine import, so a configuration can be checked before MuJoCo loads;
``models.build_scene`` turns a RoomSpec into MJCF.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from embodied_pet.bodies.arena.skirting import SKIRTING, Skirting

DOCK_RADIUS = 0.3
"""Radius of a dock's charging zone in m (the `dock_N_zone` site in room.xml)."""

WALL_HEIGHT = 0.25
WALL_THICKNESS = 0.05
BALL_RADIUS = 0.08
MIN_PASSAGE = 0.35
"""The narrowest gap between an obstacle and a wall (or another obstacle), m: the pet (0.245 m
wide) passes with room to turn. A narrower gap would let the ball in but not the pet, a trap;
obstacles either leave this much or meet the wall."""
PET_REST_HEIGHT = 0.04
"""Height of the pet's body frame (the axle centre) above the floor when resting, in m."""


def _check_inside(what: str, xy: tuple[float, float], half: tuple[float, float],
                  margin: float, size: tuple[float, float]) -> None:
    lim_x, lim_y = half[0] - margin, half[1] - margin
    if not (abs(xy[0]) <= lim_x and abs(xy[1]) <= lim_y):
        raise ValueError(
            f"{what} at ({xy[0]:g}, {xy[1]:g}) is outside the {size[0]:g} x {size[1]:g} m room: "
            f"x must lie in [{-lim_x:g}, {lim_x:g}] and y in [{-lim_y:g}, {lim_y:g}]"
            + (f" ({margin:g} m from the walls)" if margin else ""))


@dataclass(frozen=True)
class Obstacle:
    """A box standing on the floor inside the room.

    Attributes:
        center: (x, y) of the box centre in m.
        half_size: (hx, hy) half extents along x and y in m, both > 0.
        height: full height in m, > 0.
    """

    center: tuple[float, float]
    half_size: tuple[float, float]
    height: float = 0.25

    def __post_init__(self) -> None:
        if min(self.half_size) <= 0:
            raise ValueError(f"obstacle half_size {self.half_size} must be > 0 along x and y")
        if self.height <= 0:
            raise ValueError(f"obstacle height {self.height:g} must be > 0")


def _check_passages(obstacles: tuple[Obstacle, ...], half: tuple[float, float],
                    least: float = MIN_PASSAGE) -> None:
    """Every gap an obstacle leaves to a wall or another obstacle is 0 or at least ``least``."""
    def trap(gap: float) -> bool:
        return 1e-9 < gap < least

    for i, o in enumerate(obstacles):
        (cx, cy), (ox, oy) = o.center, o.half_size
        gaps = {"west": cx - ox + half[0], "east": half[0] - cx - ox,
                "south": cy - oy + half[1], "north": half[1] - cy - oy}
        for wall, gap in gaps.items():
            if trap(gap):
                raise ValueError(
                    f"obstacle {i} leaves a {gap:.2f} m gap to the {wall} wall: too narrow for "
                    f"the pet to pass, wide enough to trap the ball; make it meet the wall (gap "
                    f"0) or leave at least {least:g} m")
        for j in range(i):
            (dx_, dy_), (px, py) = obstacles[j].center, obstacles[j].half_size
            gx, gy = abs(cx - dx_) - ox - px, abs(cy - dy_) - oy - py
            gap = math.hypot(gx, gy) if gx > 0 and gy > 0 else max(gx, gy)
            if trap(gap):
                raise ValueError(
                    f"obstacles {j} and {i} leave a {gap:.2f} m gap between them: too narrow "
                    f"for the pet to pass; make them meet or leave at least {least:g} m")


@dataclass(frozen=True)
class RoomSpec:
    """What a room looks like: its size, docks, obstacles, ball and where the pet starts.

    Attributes:
        size: (width along x, depth along y) in m, both > 0.
        docks: (x, y) of each food dock; at least one, each charging zone inside the room.
        obstacles: interior boxes.
        ball: (x, y) of the ball at the start.
        pet_start: (x, y, heading) of the pet at the start; heading in rad, 0 faces +x.
        start_hunger: the hunger the pet starts with in this room's own start state (a scenario
            such as the blocked path starts hungry); None: the battery's configured charge.
        scale: the room's lengths against the wheeled pet's (a larger body's room is the same
            room scaled up: walls, docks, ball and skirting alike).
        skirting: the profile of the skirting and the corner coves, before ``scale``.
    """

    size: tuple[float, float] = (4.0, 4.0)
    docks: tuple[tuple[float, float], ...] = ((-1.3, -1.5), (1.3, -1.5))
    obstacles: tuple[Obstacle, ...] = ()
    ball: tuple[float, float] = (0.0, 1.0)
    pet_start: tuple[float, float, float] = field(default=(0.0, 0.0, 0.0))
    start_hunger: float | None = None
    scale: float = 1.0
    skirting: Skirting = SKIRTING

    def __post_init__(self) -> None:
        if len(self.size) != 2 or min(self.size) <= 0:
            raise ValueError(f"room size {self.size} must be two lengths > 0 (m)")
        if not self.docks:
            raise ValueError("a room needs at least one dock; got docks=()")
        if not self.scale > 0:
            raise ValueError(f"room scale {self.scale} must be > 0")
        half, k = (self.size[0] / 2, self.size[1] / 2), self.scale
        for i, dock in enumerate(self.docks):
            _check_inside(f"dock {i}", dock, half, DOCK_RADIUS * k, self.size)
        for i, obstacle in enumerate(self.obstacles):
            _check_inside(f"obstacle {i}", obstacle.center, half, 0.0, self.size)
        _check_passages(self.obstacles, half, MIN_PASSAGE * k)
        _check_inside("ball", self.ball, half, BALL_RADIUS * k, self.size)
        _check_inside("pet start", self.pet_start[:2], half, 0.12 * k, self.size)


ROOM_VARIANTS: dict[str, RoomSpec] = {
    "default": RoomSpec(),
    # A wall-like obstacle across the straight line from the start to the nearest dock (dock 0),
    # from the west wall to x = -0.7: the way around is east of it.
    "blocked": RoomSpec(
        obstacles=(Obstacle(center=(-1.35, -0.6), half_size=(0.65, 0.05)),),
        pet_start=(-1.3, 0.3, -math.pi / 2),
        start_hunger=0.75,
    ),
    "three_docks": RoomSpec(docks=((-1.3, -1.5), (1.3, -1.5), (1.4, 1.3))),
    "small": RoomSpec(size=(3.0, 3.0), docks=((-0.9, -0.9), (0.9, -0.9)), ball=(0.0, 0.7)),
}


def room_variant(name: str) -> RoomSpec:
    """Returns the named room variant.

    Raises:
        ValueError: for an unknown name; the message lists the valid names.
    """
    try:
        return ROOM_VARIANTS[name]
    except KeyError:
        raise ValueError(
            f"unknown room variant {name!r}; valid: {', '.join(sorted(ROOM_VARIANTS))}") from None


def random_start(spec: RoomSpec, rng: np.random.Generator,
                 wall_margin: float = 0.35) -> RoomSpec:
    """The room with a seeded random start pose for the body and the ball, clear of the docks
    and ``wall_margin`` off the walls (distances before the room's scale: the wheeled pet's 0.35
    m clears its skirting and its half-length)."""
    k = spec.scale
    hx, hy = spec.size[0] / 2 - wall_margin * k, spec.size[1] / 2 - wall_margin * k
    docks = np.array(spec.docks)
    for _ in range(1000):
        x, y = rng.uniform(-hx, hx), rng.uniform(-hy, hy)
        bx, by = rng.uniform(-hx, hx), rng.uniform(0.0, hy)
        clear = (np.hypot(*(docks - (x, y)).T).min() > 0.7 * k
                 and math.hypot(bx - x, by - y) > 0.6 * k)
        if clear and np.hypot(*(docks - (bx, by)).T).min() > 0.6 * k:
            return dataclasses.replace(spec, ball=(float(bx), float(by)), pet_start=(
                float(x), float(y), float(rng.uniform(-math.pi, math.pi))))
    return spec
