"""The skirting: a gentle slope along the foot of every wall and obstacle that rolls the ball back.

In a plain box room a corner traps the ball for good: every push into a corner's quadrant drives
it deeper, and the pet (0.27 m wide) cannot get behind a ball 8 cm from two walls. A real room's
coved skirting fixes that physically: along the foot of each wall the floor rises by a
:class:`Skirting`'s height over its width (2 cm over 0.19 m in the wheeled pet's
room), so a ball that comes to rest against a wall or in a corner does not rest at all: it rolls
back into the room.

The numbers follow from the ball and the pet (``models/README.md`` has the derivation):

- The slope must beat the ball's rolling resistance or the ball would rest on it: a ball of
  radius r with rolling friction mu_r starts to roll down a slope steeper than atan(mu_r / r)
  (4.3 deg for the ball in ``room.xml``). ``SKIRTING_SLOPE`` = 6 deg rolls it from anywhere.
- The height must stay under the pet's ground clearance (its shell's lower edge is 2.5 cm above
  the floor), so the pet's shell passes over the skirting and meets the wall itself; only a wheel
  running along a wall rides on the slope (a tilt of ~3 deg).
- The gentler the slope at a fixed height, the higher a ball against the wall sits on it (its
  contact lies r(1 - sin slope) from the wall) and the faster it rolls back: at 6 deg and 2 cm a
  ball at rest against a wall rolls back out at ~0.4 m/s.

Where two walls meet, a wider **cove** (:func:`corner_cove`) fills the corner: a ball the walls'
skirting rolls out would still settle in the corner, 0.3-0.4 m from both walls, where every push
drives it back in; on the cove it rolls out along the diagonal.

A body that cannot reach a ball as close to a wall needs the ball to roll out further: its room
passes a wider :class:`Skirting` of the same slope (the dog's spans its footprint,
``bodies/dog/body.py``).

Pure geometry, no engine: ``models.build_scene`` turns each ramp into a box geom (class
``skirting``) whose top face is the slope, and each cove into a mesh geom; the rest of each solid
lies inside the wall or under the floor, where nothing can touch it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

SKIRTING_HEIGHT = 0.02
"""Height of the wheeled pet's room's slope at the wall, m."""
SKIRTING_SLOPE = math.radians(6.0)
"""Angle of the slope, rad."""
SKIRTING_THICKNESS = 0.02
"""Thickness of the box that carries the slope, m (it only needs to be a solid)."""
COVE_REACH = 0.8
"""m from the wheeled pet's room's corner along each wall to the foot of its cove (see
:func:`corner_cove`): twice the 0.4 m a ball rolls out to from a wall's skirting, so it cannot
settle in the corner."""
_INSIDE = 0.02  # m the slope continues into the wall, so no seam is left at its foot


@dataclass(frozen=True)
class Skirting:
    """The profile of a room's skirting and coves, in the wheeled pet's room's lengths (a scaled
    room scales them with everything else).

    Attributes:
        height: the slope's height at the walls, m; its width follows from the slope.
        cove_reach: m from a corner along each wall to the foot of its cove.
        obstacle_height: the slope's height round an interior obstacle, m.
        slope: the angle of the skirting and the coves, rad.
    """

    height: float = SKIRTING_HEIGHT
    cove_reach: float = COVE_REACH
    obstacle_height: float = SKIRTING_HEIGHT
    slope: float = SKIRTING_SLOPE

    def __post_init__(self) -> None:
        lengths = (self.height, self.cove_reach, self.obstacle_height)
        if not (all(math.isfinite(v) and v > 0 for v in lengths)
                and 0 < self.slope < math.pi / 2):
            raise ValueError(f"a skirting needs height, cove_reach and obstacle_height > 0 and "
                             f"a slope in (0, pi/2); got {self}")

    @classmethod
    def of_width(cls, width: float, cove_reach: float = COVE_REACH) -> Skirting:
        """The skirting whose slope along the walls (at :data:`SKIRTING_SLOPE`) is ``width`` m
        wide; round obstacles, the wheeled pet's."""
        return cls(height=width * math.tan(SKIRTING_SLOPE), cove_reach=cove_reach)

    @property
    def width(self) -> float:
        """Horizontal width of the slope from the wall to its foot, m."""
        return self.height / math.tan(self.slope)

    @property
    def obstacle_width(self) -> float:
        """Horizontal width of the slope round an obstacle, m."""
        return self.obstacle_height / math.tan(self.slope)

    @property
    def cove_height(self) -> float:
        """Height of a corner's cove in the corner, m: its slope is the skirting's."""
        return self.cove_reach * math.tan(self.slope) / math.sqrt(2.0)


SKIRTING = Skirting()
"""The wheeled pet's room's skirting: 2 cm over 0.19 m, coves 0.8 m along the walls."""


class Ramp(NamedTuple):
    """A box geom whose top face is a stretch of skirting.

    Attributes:
        pos: centre of the box, m.
        size: half extents (MJCF ``size``), m.
        zaxis: the box's z axis, the slope's upward normal.
    """

    pos: tuple[float, float, float]
    size: tuple[float, float, float]
    zaxis: tuple[float, float, float]


def ramp(foot: tuple[float, float], normal: tuple[int, int], length: float,
         skirting: Skirting = SKIRTING) -> Ramp:
    """The skirting along a straight, axis-aligned wall face.

    Args:
        foot: the middle of the face's bottom edge (x, y), m.
        normal: the face's outward normal, a unit world axis such as (0, -1).
        length: the length of the face, m.
        skirting: the profile.
    """
    nx, ny = normal
    slope, height, t = skirting.slope, skirting.height, SKIRTING_THICKNESS / 2
    width = skirting.width
    s, c = math.sin(slope), math.cos(slope)
    along = (width - _INSIDE) / 2  # the middle of the slope from u = -inside to u = width
    rise = (height + _INSIDE * math.tan(slope)) / 2
    pos = (foot[0] + nx * along - t * nx * s, foot[1] + ny * along - t * ny * s, rise - t * c)
    half_slant = (width + _INSIDE) / (2 * c)
    size = (length / 2, half_slant, t) if ny else (half_slant, length / 2, t)
    return Ramp(pos, size, (nx * s, ny * s, c))


def room_ramps(half: tuple[float, float], skirting: Skirting = SKIRTING) -> dict[str, Ramp]:
    """The skirting of the four walls of a room with half extents ``half``, by wall name."""
    hx, hy = half
    faces = {"north": ((0.0, hy), (0, -1), 2 * hx), "south": ((0.0, -hy), (0, 1), 2 * hx),
             "east": ((hx, 0.0), (-1, 0), 2 * hy), "west": ((-hx, 0.0), (1, 0), 2 * hy)}
    return {side: ramp(foot, normal, length, skirting)
            for side, (foot, normal, length) in faces.items()}


def corner_cove(signs: tuple[int, int], skirting: Skirting = SKIRTING) -> list[float]:
    """Vertices (flat x, y, z list, relative to the corner) of the cove filling a room's corner.

    In the wheeled pet's room the wall skirting rolls a ball out to 0.3-0.4 m from a wall; in a
    corner it rolls out from both walls and settles 0.3-0.4 m from each, still in the corner,
    where the pet drives it back in. The cove is a plane sloping down the corner's diagonal at
    ``skirting.slope``, from ``skirting.cove_height`` (5.9 cm in the wheeled pet's room) in the
    corner to the floor along the line that meets each wall ``skirting.cove_reach`` from the
    corner: a ball anywhere in the corner's square (0.4 m there) rolls out along the diagonal.
    It is a triangular prism whose top face is the slope, its edges inside the walls (MuJoCo
    collides the mesh as its convex hull, which it is); the pet drives up it on its
    wheels (6 deg, as the skirting) until its bumper meets the walls.

    Args:
        signs: the corner's direction from the room's centre, e.g. (1, -1) for south-east.
        skirting: the profile.
    """
    out: list[float] = []
    for x, y, z in cove_top(signs, skirting):
        out += [x, y, z, x, y, -SKIRTING_THICKNESS]
    return out


def cove_top(signs: tuple[int, int],
             skirting: Skirting = SKIRTING) -> list[tuple[float, float, float]]:
    """The three corners (relative to the room's corner) of a cove's sloped top face,
    counter-clockwise seen from above (its normal points up)."""
    sx, sy = signs
    reach, inside = skirting.cove_reach, _INSIDE
    top = skirting.cove_height * (1 + 2 * inside / reach)  # the plane continued to -inside
    feet = [(-sx * (reach + inside), sy * inside, 0.0), (sx * inside, -sy * (reach + inside), 0.0)]
    return [(sx * inside, sy * inside, top), *(feet if sx * sy > 0 else feet[::-1])]


def obstacle_hull(half: tuple[float, float], arc_points: int = 5,
                  skirting: Skirting = SKIRTING) -> list[float]:
    """Vertices (flat x, y, z list, in the obstacle's frame) of the skirting round an obstacle box.

    Round a convex box the skirting is convex too: the slope is ``height - tan(slope) * distance``
    from the box, a concave function whose region below is convex. So it is one convex mesh,
    the hull of the box's footprint raised to the skirting's height and the footprint's outline
    offset by the slope's width at floor level (quarter circles round the corners, where the
    slope turns as a cone); MuJoCo collides a mesh as its convex hull, which is this shape.
    Boxes along each face would leave a step of the skirting's height at every corner, where the
    pet's caster caught and the pet could no longer turn.

    Args:
        half: the box's half extents (x, y), m.
        arc_points: points on each corner's quarter circle.
        skirting: the profile.
    """
    ox, oy = half
    width, depth = skirting.obstacle_width, SKIRTING_THICKNESS
    out: list[float] = []
    for sx, sy in ((1, 1), (-1, 1), (-1, -1), (1, -1)):
        cx, cy = sx * ox, sy * oy
        out += [cx, cy, skirting.obstacle_height, cx, cy, -depth]
        start = math.atan2(sy, sx) - math.pi / 4
        for k in range(arc_points):
            a = start + (math.pi / 2) * k / (arc_points - 1)
            out += [cx + width * math.cos(a), cy + width * math.sin(a), 0.0]
    return out
