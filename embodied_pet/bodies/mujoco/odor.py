"""The odor field of the embodied pet: a scalar per source kind in [0, 0.5], sampled at the nose.

A source (a dock, the ball) smells 0.5 within its ``reach`` and falls off exponentially with
length scale ``length`` outside it; a kind's field is its strongest source. The pet learns a
direction only from the samples at its nose sites (a least-squares plane through them), never
from the source's coordinates.

The functions work on short sequences of (x, y) pairs (three nose sites, a few sources) in plain
Python: at this size that is several times cheaper than numpy, and they run every tick.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

MAX_ODOR = 0.5

Point = Sequence[float]


def odor(points: Iterable[Point], sources: Sequence[Point], reach: float,
         length: float) -> list[float]:
    """Field values at ``points`` for ``sources``: 0.5 within ``reach``, then decaying."""
    out = []
    for px, py in points:
        d = min(math.hypot(px - sx, py - sy) for sx, sy in sources)
        out.append(MAX_ODOR if d <= reach else MAX_ODOR * math.exp((reach - d) / length))
    return out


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
    """Unit vector up the gradient; ``fallback`` where the field is flat (saturated or far)."""
    gx, gy = gradient(points, values)
    n = math.hypot(gx, gy)
    if n < 1e-9:
        return float(fallback[0]), float(fallback[1])
    return gx / n, gy / n
