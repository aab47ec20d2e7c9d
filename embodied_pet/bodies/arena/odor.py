"""The odor field of the embodied pet: a scalar per source kind, sampled at the nose.

A source (a dock, the ball) is a point source: its concentration falls exponentially with the
distance, by 1/e per ``length``, and is 0.5 at ``reach`` from the source (:func:`concentration`;
a kind's field is its nearest source). A nose site's *reading* saturates at 0.5, the paper's
Amplitude range (:func:`odor`): it is 0.5 anywhere within ``reach``. The pet learns a direction
only from the concentrations at its nose sites (a least-squares plane through them), never from
the source's coordinates: the sites are compared with each other (as two nostrils are), which
does not saturate, so the direction stays informative at the source. With saturated readings it
would be flat within ``reach``: at the ball (reach 0.2 m, the nose 7-12 cm from its centre at
contact) half the directions fell back to the pet's heading and the rest were off by ~44 deg.

Odor flows around obstacles, not through them (:class:`Obstacles`): the distance that sets the
concentration is the shortest path from the source round the room's interior obstacles, as the
grid's smell follows the path distance round its walls (DESIGN.md section 5). Behind an obstacle
the gradient therefore points round its nearest free end, not into it.

The functions work on short sequences of (x, y) pairs (three nose sites, a few sources) in plain
Python: at this size that is several times cheaper than numpy, and they run every tick.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Iterable, Sequence
from typing import Any

MAX_ODOR = 0.5

Point = Sequence[float]
Box = tuple[float, float, float, float]
"""An axis-aligned obstacle's footprint: (x0, y0, x1, y1), m."""

_CLEAR = 1e-6  # m a path's corner points stand off an obstacle's outline
EXITS = ("nearest", "shortest")
"""How a path leaves an obstacle's margin (:meth:`Obstacles.ports`)."""
_INSIDE = 3.0
"""What a metre of path within an obstacle's margin counts for, against one outside it: a path
leaves the margin by a port near the face it is closest to instead of cutting across the
margin past the obstacle (at 1 the field inside pulled a nose along the obstacle, towards it)."""
_SLABS = ((1.0, 0.0), (0.0, 1.0), (1.0, 1.0), (1.0, -1.0))
"""The normals of a grown obstacle's outline: its faces and the 45-degree chamfers at its
corners (an octagon round a box)."""


class Obstacles:
    """What odor flows around: the room's interior obstacles, with a margin round each.

    Distances are shortest paths over the room's floor round the obstacles grown by ``margin``:
    straight where the segment misses them, else round their corners (a visibility graph), so
    a path rounds a corner at that distance instead of grazing it. An obstacle is grown to an
    octagon: its faces moved out by ``margin`` and its corners cut at 45 degrees, ``margin``
    from the corner, as the skirting rounds them (a square outline reached 1.41 margins out
    along the diagonal: a pet coming down past an obstacle's end, as its 8 directions of
    movement bring it, found its nose inside that square and was sent sideways before it could
    turn the corner). A path from a point within the margin (on an obstacle's skirting) first
    goes out of it (:meth:`ports`), so the field is continuous at its edge and leads off the
    obstacle. A corner outside the room (an obstacle that meets a wall) is not a way round.

    Args:
        boxes: the obstacles' footprints.
        half: the room's half extents (x, y), m.
        margin: how far a path keeps from an obstacle, m.
        exits: how a path leaves the margin: ``"nearest"``, straight out by the nearest face
            (the wheeled pet's: its margin, the skirting, is narrower than its nose sites are
            apart); ``"shortest"``, by the face that makes the path shortest, so that the field
            has no jump inside the margin either (a margin as wide as a body: the dog's).
    """

    def __init__(self, boxes: Sequence[Box], half: tuple[float, float],
                 margin: float = 0.0, exits: str = "nearest") -> None:
        if exits not in EXITS:
            raise ValueError(f"odor exits {exits!r} must be one of {', '.join(EXITS)}")
        self.exits = exits
        self.boxes = tuple(boxes)
        m, r2 = margin, margin * math.sqrt(2.0)
        # per obstacle, the (lo, hi) bounds of a . p over its octagon, for each normal a of _SLABS
        self.grown = tuple(((x0 - m, x1 + m), (y0 - m, y1 + m), (x0 + y0 - r2, x1 + y1 + r2),
                            (x0 - y1 - r2, x1 - y0 + r2)) for x0, y0, x1, y1 in self.boxes)
        self._half = half
        e, k = _CLEAR, m * (math.sqrt(2.0) - 1.0)  # k: a vertex's offset along the other axis
        hx, hy = half
        vertices = [(cx + sx * (m + e), cy + sy * (k + e)) if first else
                    (cx + sx * (k + e), cy + sy * (m + e))
                    for x0, y0, x1, y1 in self.boxes
                    for cx, sx in ((x0, -1), (x1, 1)) for cy, sy in ((y0, -1), (y1, 1))
                    for first in (True, False)]
        self.corners = [(x, y) for x, y in dict.fromkeys(vertices) if abs(x) < hx and abs(y) < hy]
        self._faces = tuple(_octagon(box, m) for box in self.boxes)
        self._cores = tuple(((x0, x1), (y0, y1), (x0 + y0, x1 + y1), (x0 - y1, x1 - y0))
                            for x0, y0, x1, y1 in self.boxes)  # the obstacles themselves
        self._edges = [[math.hypot(a[0] - b[0], a[1] - b[1]) if i != j and self.visible(a, b)
                        else math.inf for j, b in enumerate(self.corners)]
                       for i, a in enumerate(self.corners)]

    def visible(self, p: Point, q: Point) -> bool:
        """Whether the segment from ``p`` to ``q`` misses every grown obstacle's interior."""
        for bounds in self.grown:  # a loop, not all(...): this runs per nose and corner a tick
            if _inside(bounds, p, q) > 1e-12:
                return False
        return True

    def out(self, p: Point) -> tuple[tuple[float, float], float]:
        """``p`` moved straight out to the edge of the grown obstacle it lies in (the nearest
        edge that is not a wall), and how far it moved; ``p`` itself, 0, outside them."""
        x, y, moved = float(p[0]), float(p[1]), 0.0
        hx, hy = self._half
        for bounds in self.grown:
            levels = [(ax * x + ay * y, lo, hi)
                      for (ax, ay), (lo, hi) in zip(_SLABS, bounds, strict=True)]
            if not all(lo < v < hi for v, lo, hi in levels):
                continue
            exits = []  # straight out through each face: (distance, where to)
            for (ax, ay), (v, lo, hi) in zip(_SLABS, levels, strict=True):
                norm = math.hypot(ax, ay)
                for gap, sign in ((v - lo, -1.0), (hi - v, 1.0)):
                    d = gap / norm
                    step = (d + _CLEAR) * sign / norm
                    exits.append((d, (x + ax * step, y + ay * step)))
            d, (x, y) = min((d, q) for d, q in exits if abs(q[0]) < hx and abs(q[1]) < hy)
            moved += d
        return (x, y), moved

    def ports(self, p: Point) -> list[tuple[tuple[float, float], float]]:
        """Where a path from ``p`` enters the free floor, each with its length to there: ``p``
        itself, 0, outside the grown obstacles. From within one, with ``exits="nearest"``,
        :meth:`out`; with ``"shortest"``, the nearest point of each face of its octagon that
        lies in the room, the way to it counted :data:`_INSIDE` times and going round the
        obstacle itself, not through it (:func:`_round`): a path leaves by whichever port makes
        it shortest, so the field is continuous inside the margin and leads round the obstacle
        (sent out by the nearest face alone, three nose sites either side of the line where the
        nearest face changes went out by different faces, and their gradient pointed anywhere)."""
        if self.exits == "nearest":
            return [self.out(p)]
        x, y = float(p[0]), float(p[1])
        hx, hy = self._half
        for bounds, core, faces in zip(self.grown, self._cores, self._faces, strict=True):
            if not all(lo < ax * x + ay * y < hi
                       for (ax, ay), (lo, hi) in zip(_SLABS, bounds, strict=True)):
                continue
            ports = []
            for ax, ay, dx, dy, nx, ny in faces:
                t = min(1.0, max(0.0, ((x - ax) * dx + (y - ay) * dy) / (dx * dx + dy * dy)))
                qx, qy = ax + t * dx + nx * _CLEAR, ay + t * dy + ny * _CLEAR
                if abs(qx) < hx and abs(qy) < hy:
                    ports.append(((qx, qy), _INSIDE * _round(core, (x, y), (qx, qy))))
            return ports
        return [((x, y), 0.0)]

    def routes(self, source: Point) -> list[float]:
        """The shortest path from each corner to ``source`` (inf where none), for
        :meth:`distance`; compute it once per source position."""
        n = len(self.corners)
        ports = self.ports(source)
        if len(ports) == 1:  # outside the margins, or leaving by the nearest face
            (q, extra), = ports
            best = [math.hypot(c[0] - q[0], c[1] - q[1]) + extra if self.visible(c, q)
                    else math.inf for c in self.corners]
        else:
            best = [min((math.hypot(c[0] - q[0], c[1] - q[1]) + extra for q, extra in ports
                         if self.visible(c, q)), default=math.inf) for c in self.corners]
        heap = [(d, i) for i, d in enumerate(best) if d < math.inf]
        heapq.heapify(heap)
        done = [False] * n
        while heap:
            d, i = heapq.heappop(heap)
            if done[i]:
                continue
            done[i] = True
            for j, w in enumerate(self._edges[i]):
                if d + w < best[j]:
                    best[j] = d + w
                    heapq.heappush(heap, (best[j], j))
        return best

    def distance(self, point: Point, source: Point, routes: Sequence[float]) -> float:
        """The shortest path from ``point`` to ``source`` round the obstacles (``routes``:
        :meth:`routes` of the source); inf if the point is walled in."""
        sources = self.ports(source)
        best = math.inf
        for (px, py), extra in self.ports(point):
            seen = False
            for (sx, sy), at_source in sources:
                if self.visible((px, py), (sx, sy)):
                    best = min(best, math.hypot(px - sx, py - sy) + extra + at_source)
                    seen = True
            if seen and len(sources) == 1:  # no way round a corner is shorter than straight
                continue
            best = min(best, extra + min((math.hypot(px - c[0], py - c[1]) + r
                                          for c, r in zip(self.corners, routes, strict=True)
                                          if r < math.inf and self.visible((px, py), c)),
                                         default=math.inf))
        return best


def _inside(bounds: tuple[tuple[float, float], ...], p: Point, q: Point) -> float:
    """The fraction (0..1) of the segment from ``p`` to ``q`` that lies within the octagon
    whose (lo, hi) bounds of a . p are ``bounds``, for each normal a of :data:`_SLABS`."""
    px, py = p[0], p[1]
    dx, dy = q[0] - px, q[1] - py
    t0, t1 = 0.0, 1.0  # Liang-Barsky over the slabs
    for (ax, ay), (lo, hi) in zip(_SLABS, bounds, strict=True):
        d, start = ax * dx + ay * dy, ax * px + ay * py
        if d == 0.0:
            if not lo < start < hi:
                return 0.0
            continue
        a, b = (lo - start) / d, (hi - start) / d
        if a > b:
            a, b = b, a
        t0, t1 = max(t0, a), min(t1, b)
        if t0 >= t1:
            return 0.0
    return t1 - t0


def _round(bounds: tuple[tuple[float, float], ...], p: Point, q: Point) -> float:
    """The shortest way from ``p`` to ``q`` round the box whose slab bounds are ``bounds``:
    straight where it misses the box, else by one or two of its corners (a way that starts to
    graze a corner is as long as the one round it, so the length has no jump); straight from a
    point inside the box."""
    if _inside(bounds, p, q) <= 1e-12:
        return math.dist(p, q)
    (x0, x1), (y0, y1) = bounds[0], bounds[1]
    e = _CLEAR
    ring = [(x1 + e, y0 - e), (x1 + e, y1 + e), (x0 - e, y1 + e), (x0 - e, y0 - e)]
    free = [_inside(bounds, p, c) <= 1e-12 for c in ring]
    if not any(free):
        return math.dist(p, q)
    best = math.inf
    for i, c in enumerate(ring):
        if not free[i]:
            continue
        for path in ((c,), (c, ring[(i + 1) % 4]), (c, ring[i - 1])):
            if _inside(bounds, path[-1], q) <= 1e-12:
                best = min(best, math.dist(p, c) + math.dist(path[0], path[-1])
                           + math.dist(path[-1], q))
    return best


def _octagon(box: Box, m: float) -> tuple[tuple[float, float, float, float, float, float], ...]:
    """The faces of ``box`` grown by ``m`` to an octagon, anticlockwise from its east face:
    (start x, start y, along x, along y, outward normal x, outward normal y)."""
    x0, y0, x1, y1 = box
    k = m * (math.sqrt(2.0) - 1.0)
    ring = [(x1 + m, y0 - k), (x1 + m, y1 + k), (x1 + k, y1 + m), (x0 - k, y1 + m),
            (x0 - m, y1 + k), (x0 - m, y0 - k), (x0 - k, y0 - m), (x1 + k, y0 - m)]
    faces = []
    for (ax, ay), (bx, by) in zip(ring, ring[1:] + ring[:1]):
        dx, dy = bx - ax, by - ay
        norm = math.hypot(dx, dy)
        if norm > 0.0:  # a margin of 0 has no chamfers
            faces.append((ax, ay, dx, dy, dy / norm, -dx / norm))
    return tuple(faces)


def concentration(points: Iterable[Point], sources: Sequence[Point], reach: float,
                  length: float, obstacles: Obstacles | None = None,
                  routes: Sequence[Sequence[float]] = ()) -> list[float]:
    """Concentrations at ``points``: 0.5 at ``reach`` from the nearest source, e-fold per
    ``length`` of the distance (round ``obstacles``, with each source's ``routes``); 0 without a
    source."""
    if not sources:
        return [0.0 for _ in points]
    out = []
    for px, py in points:
        if obstacles is None:
            d = min(math.hypot(px - sx, py - sy) for sx, sy in sources)
        else:
            d = min(obstacles.distance((px, py), s, r)
                    for s, r in zip(sources, routes, strict=True))
        out.append(MAX_ODOR * math.exp((reach - d) / length))
    return out


def odor(points: Iterable[Point], sources: Sequence[Point], reach: float,
         length: float, obstacles: Obstacles | None = None,
         routes: Sequence[Sequence[float]] = ()) -> list[float]:
    """Readings at ``points`` for ``sources``: the concentration saturated at 0.5 (within ``reach``)."""
    return [min(MAX_ODOR, c)
            for c in concentration(points, sources, reach, length, obstacles, routes)]


def sample(points: Sequence[Point], sources: Sequence[Point], reach: float, length: float,
           noise: float, rng: Any, obstacles: Obstacles | None = None,
           routes: Sequence[Sequence[float]] = ()) -> tuple[list[float], list[float]]:
    """(readings, concentrations) at a nose's ``points``, both with the sensor noise.

    The noise (standard deviation ``noise``, drawn from the numpy Generator ``rng``, one draw
    per point) is on the concentrations, which the direction comes from; a reading of a
    concentration at or above saturation stays saturated.
    """
    values = concentration(points, sources, reach, length, obstacles, routes)
    top = MAX_ODOR
    if not noise:
        return [min(top, v) for v in values], values
    jitter = (noise * rng.standard_normal(len(values))).tolist()
    sensed = [max(0.0, v + e) for v, e in zip(values, jitter, strict=True)]
    return [top if v >= top else min(top, n) for v, n in zip(values, sensed, strict=True)], sensed


def gradient(points: Sequence[Point], values: Sequence[float]) -> tuple[float, float]:
    """The field's gradient in the plane from samples at >= 3 non-collinear points (least squares).

    Raises:
        ValueError: if the points are collinear (the plane is not determined).
    """
    n = len(points)
    mx = sum(p[0] for p in points) / n
    my = sum(p[1] for p in points) / n
    mv = sum(values) / n
    sxx = sxy = syy = sxv = syv = 0.0
    for (px, py), v in zip(points, values):
        dx, dy, dv = px - mx, py - my, v - mv
        sxx += dx * dx
        sxy += dx * dy
        syy += dy * dy
        sxv += dx * dv
        syv += dy * dv
    det = sxx * syy - sxy * sxy
    if det <= 1e-12 * (sxx + syy) ** 2:
        raise ValueError(f"odor.gradient: the sample points {list(points)} are collinear")
    return (syy * sxv - sxy * syv) / det, (sxx * syv - sxy * sxv) / det


def direction(points: Sequence[Point], values: Sequence[float],
              fallback: Point) -> tuple[float, float]:
    """Unit vector up the gradient; ``fallback`` where the field is flat."""
    gx, gy = gradient(points, values)
    n = math.hypot(gx, gy)
    if n < 1e-9:
        return float(fallback[0]), float(fallback[1])
    return gx / n, gy / n
