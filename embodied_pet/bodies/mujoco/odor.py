"""The odor field of the embodied pet: a scalar per source kind in [0, 0.5], sampled at the nose.

A source (a dock, the ball) smells 0.5 within its ``reach`` and falls off exponentially with
length scale ``length`` outside it; a kind's field is its strongest source. The pet learns a
direction only from the samples at its nose sites (a least-squares plane through them), never
from the source's coordinates.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

MAX_ODOR = 0.5


def odor(points: np.ndarray, sources: np.ndarray, reach: float, length: float) -> np.ndarray:
    """Field values at ``points`` (n, 2) for ``sources`` (k, 2): 0.5 within ``reach``, then decaying."""
    d = np.sqrt(((points[:, None, :] - sources[None, :, :]) ** 2).sum(axis=2)).min(axis=1)
    return MAX_ODOR * np.exp(-np.maximum(d - reach, 0.0) / length)


def gradient(points: np.ndarray, values: np.ndarray) -> tuple[float, float]:
    """The field's gradient in the plane from samples at >= 3 non-collinear points (least squares)."""
    centre = points.mean(axis=0)
    a = points - centre
    b = values - values.mean()
    g, *_ = np.linalg.lstsq(a, b, rcond=None)
    return float(g[0]), float(g[1])


def direction(points: np.ndarray, values: np.ndarray, fallback: Sequence[float]) -> tuple[float, float]:
    """Unit vector up the gradient; ``fallback`` where the field is flat (saturated or far)."""
    gx, gy = gradient(points, values)
    n = math.hypot(gx, gy)
    if n < 1e-9:
        return float(fallback[0]), float(fallback[1])
    return gx / n, gy / n
