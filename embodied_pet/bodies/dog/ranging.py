"""The dog's rangefinders: how far it may walk a direction before its legs meet a wall.

The trot's feet reach about 0.9 m ahead of the torso's centre (a neutral foot, half a stride,
the toe) and 0.66 m to its sides; a move that would bring them into a wall or an obstacle jams
the legs against it (the feet land on the wall's face, the torso cannot turn or back away, and
the dog is stuck for good). Before a move the dog casts a fan of horizontal rays at shin height
from its torso's centre (``mj_ray``, as the suite quadruped's own rangefinders do) and walks only
as far as keeps its footprint clear of what they hit; the ball and the dog itself are not seen
(their geoms are in groups the rays skip), the docks are flat pads below the rays.
"""

from __future__ import annotations

import math
from typing import Any

import mujoco
import numpy as np

FAN = np.radians(np.arange(-90.0, 91.0, 15.0))
"""The rays' angles about the walking direction: every 15 degrees to either side (at 25 degree
spacing out to 75, a thin wall's end beside the dog fell between the rays and caught its legs)."""
RAY_HEIGHT = 0.3
"""m above the floor: under the walls' and obstacles' tops, over the skirting and the docks."""
DOG_GROUP, BALL_GROUP = 1, 2
"""The geom groups of the dog's and the ball's geoms (visible groups, skipped by the rays)."""
AROUND = np.radians(np.arange(0.0, 360.0, 15.0))
"""The rays' angles for the footprint's own place: all round it."""
SEEN = np.array([1, 0, 0, 0, 0, 0], dtype=np.uint8)
"""The geom groups the rays see: the room's (group 0)."""


class Rangefinder:
    """Free travel along a direction for the dog's footprint: a rectangle about the torso's
    centre, ``length`` m ahead (the swinging front feet) and ``width`` m to either side (the
    stance's feet and toes) of the walking direction.

    Args:
        model, data: the MuJoCo model and data of the room with the dog in it.
        length, width: the footprint's half-length and half-width, m.
        reach: the most travel asked about, m (the rays reach ``reach + length``).
    """

    def __init__(self, model: Any, data: Any, length: float, width: float,
                 reach: float) -> None:
        self.model, self.data = model, data
        self.length, self.width, self.reach = length, width, reach
        self._geom = np.zeros(1, dtype=np.int32)

    def free_travel(self, x: float, y: float, direction: tuple[float, float]) -> float:
        """How far (m, >= 0, at most ``reach``) the footprint centred at (x, y) may move along
        the unit ``direction`` before it touches a wall or an obstacle a ray sees."""
        free = self.reach
        base = math.atan2(direction[1], direction[0])
        point = np.array([x, y, RAY_HEIGHT])
        for angle in FAN.tolist():
            ray = np.array([math.cos(base + angle), math.sin(base + angle), 0.0])
            dist = mujoco.mj_ray(self.model, self.data, point, ray, SEEN, 1, -1, self._geom)
            if dist < 0:
                continue
            ahead, side = dist * math.cos(angle), dist * math.sin(angle)
            if abs(side) < self.width:  # in the footprint's way
                free = min(free, ahead - self.length)
        return max(free, 0.0)

    def overlaps(self, x: float, y: float, heading: float) -> bool:
        """Whether the footprint centred at (x, y) and facing ``heading`` (rad) overlaps a
        wall or an obstacle a ray sees: turning to that heading would swing the legs into it."""
        point = np.array([x, y, RAY_HEIGHT])
        for angle in AROUND.tolist():
            ray = np.array([math.cos(heading + angle), math.sin(heading + angle), 0.0])
            dist = mujoco.mj_ray(self.model, self.data, point, ray, SEEN, 1, -1, self._geom)
            if 0 <= dist and abs(dist * math.cos(angle)) < self.length \
                    and abs(dist * math.sin(angle)) < self.width:
                return True
        return False
