"""disc.xml placed in a room: its walls, skirting, coves, docks and cameras moved to the room's
size, and the seeded start positions."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from embodied_pet.bodies.arena.skirting import corner_cove, room_ramps

from .settings import ROOMS, Room

MODEL = Path(__file__).resolve().with_name("disc.xml")
"""The disc and its default room (the other rooms move its walls, docks and cameras)."""
CAMERAS = ("overview", "top")
"""The cameras of disc.xml; the first is the video's default."""
WALL_THICKNESS = 0.05
WALL_HEIGHT = 0.25
BALL_RADIUS = 0.08
DISC_RADIUS = 0.15
ROOM_SLACK = 0.05
"""m a body may sink into a wall before the watchdog says it left the room."""
CORNERS = {"north_east": (1, 1), "north_west": (-1, 1), "south_west": (-1, -1),
           "south_east": (1, -1)}
"""The room's corners, each with its cove (disc.xml), by their direction from the centre."""


def build_model(room: Room) -> Any:
    """disc.xml as an ``mjcf.RootElement``, with its walls, docks, floor and cameras moved to
    ``room``."""
    from dm_control import mjcf

    model = mjcf.from_path(str(MODEL))
    h, t = room.size / 2, WALL_THICKNESS / 2
    z = WALL_HEIGHT / 2
    walls = {"north": ((0, h + t), (h + 2 * t, t)), "south": ((0, -h - t), (h + 2 * t, t)),
             "east": ((h + t, 0), (t, h + 2 * t)), "west": ((-h - t, 0), (t, h + 2 * t))}
    for name, ((x, y), (sx, sy)) in walls.items():
        wall = model.find("geom", f"wall_{name}")
        wall.pos, wall.size = [x, y, z], [sx, sy, z]
    model.find("geom", "floor").size = [h + 0.5, h + 0.5, 0.05]
    for name, ramp in room_ramps((h, h)).items():
        geom = model.find("geom", f"skirting_{name}")
        geom.pos, geom.size, geom.zaxis = list(ramp.pos), list(ramp.size), list(ramp.zaxis)
    for name, (sx, sy) in CORNERS.items():
        model.find("mesh", f"cove_{name}").vertex = corner_cove((sx, sy))
        model.find("geom", f"cove_{name}").pos = [sx * h, sy * h, 0.0]
    for i, (x, y) in enumerate(room.docks):
        model.find("body", f"dock_{i}").pos = [x, y, 0.0]
    scale = room.size / ROOMS["default"].size
    model.find("camera", "overview").pos = [0.0, -3.45 * scale, 4.1 * scale]
    # straight down, a little north of the centre: the room clears the video's overlay strip
    model.find("camera", "top").pos = [0.0, 0.3 * scale, 4.7 * scale]
    return model


def start_positions(room: Room, rng: np.random.Generator) -> tuple[tuple[float, float], tuple[float, float]]:
    """Seeded start positions of the disc and the ball, clear of the docks and of each other."""
    lim = room.size / 2 - 0.3
    docks = np.array(room.docks)
    for _ in range(1000):
        disc = rng.uniform(-lim, lim, 2)
        ball = rng.uniform(-lim, lim, 2)
        if (np.hypot(*(docks - disc).T).min() > 0.6 and np.hypot(*(docks - ball).T).min() > 0.5
                and math.hypot(*(ball - disc)) > 0.5):
            return (float(disc[0]), float(disc[1])), (float(ball[0]), float(ball[1]))
    return room.disc, room.ball
