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

The functions work on short sequences of (x, y) pairs (three nose sites, a few sources) in plain
Python: at this size that is several times cheaper than numpy, and they run every tick.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

MAX_ODOR = 0.5

Point = Sequence[float]


def concentration(points: Iterable[Point], sources: Sequence[Point], reach: float,
                  length: float) -> list[float]:
    """Concentrations at ``points``: 0.5 at ``reach`` from the nearest source, e-fold per ``length``."""
    out = []
    for px, py in points:
        d = min(math.hypot(px - sx, py - sy) for sx, sy in sources)
        out.append(MAX_ODOR * math.exp((reach - d) / length))
    return out


def odor(points: Iterable[Point], sources: Sequence[Point], reach: float,
         length: float) -> list[float]:
    """Readings at ``points`` for ``sources``: the concentration saturated at 0.5 (within ``reach``)."""
    return [min(MAX_ODOR, c) for c in concentration(points, sources, reach, length)]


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
