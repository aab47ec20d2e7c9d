"""Where the pet's MJCF models live, and room variants composed from them with dm_control.mjcf.

The XML files (`pet.xml`, `room.xml`, `scene.xml`) ship as package data in `embodied_pet/bodies/arena/models`.
`build_scene` loads `scene.xml` and adapts the room to a `RoomSpec`: room size (floor and walls),
food docks, interior obstacles, the ball, the pet's start pose and the overview camera.
"""

from __future__ import annotations

import copy
import dataclasses
import functools
import importlib.resources
import math
import os
from pathlib import Path
from typing import Any

import numpy as np
from dm_control import mjcf

from embodied_pet.bodies.arena.compiled import models_digest
from embodied_pet.bodies.arena.rooms import (  # noqa: F401  (re-exported: the room API)
    BALL_RADIUS,
    DOCK_RADIUS,
    PET_REST_HEIGHT,
    ROOM_VARIANTS,
    WALL_HEIGHT,
    WALL_THICKNESS,
    Obstacle,
    RoomSpec,
    room_variant,
)
from embodied_pet.bodies.arena.skirting import (
    Ramp,
    Skirting,
    corner_cove,
    obstacle_hull,
    room_ramps,
)

MODELS_ENV = "EMBODIED_PET_MODELS"
"""Environment variable that, when set, names a folder to use instead of the packaged models."""


OVERVIEW_ELEVATION = math.radians(55.0)
"""Angle below the horizon at which the overview camera looks at the room centre."""


def model_dir() -> Path:
    """Returns the folder that holds pet.xml, room.xml and scene.xml.

    Looks in `$EMBODIED_PET_MODELS` (if set), then in this package's `models` folder (the
    checkout's top-level ``models`` links to it).

    Raises:
        FileNotFoundError: if no candidate folder holds scene.xml; the message names every path
            tried.
    """
    candidates: list[Path] = []
    if os.environ.get(MODELS_ENV):
        chosen = Path(os.environ[MODELS_ENV])
        if not (chosen / "scene.xml").is_file():
            raise FileNotFoundError(f"${MODELS_ENV} is {str(chosen)!r}, which holds no scene.xml; "
                                    f"point it at a folder with pet.xml, room.xml, scene.xml or unset it")
        return chosen
    try:
        candidates.append(Path(str(importlib.resources.files("embodied_pet.bodies.arena")
                                   / "models")))
    except (ModuleNotFoundError, TypeError):  # pragma: no cover - only for broken installs
        pass
    candidates.append(Path(__file__).resolve().parent / "models")
    for folder in candidates:
        if (folder / "scene.xml").is_file():
            return folder
    tried = ", ".join(str(c / "scene.xml") for c in candidates)
    raise FileNotFoundError(f"MJCF models not found; tried: {tried}")


def _add_dock(root: mjcf.RootElement, template: mjcf.Element, index: int) -> mjcf.Element:
    """Adds dock `index` with the same structure as `template` (dock_0)."""
    old, new = template.name, f"dock_{index}"
    body = root.worldbody.add("body", name=new, childclass=template.childclass)
    for child in template.all_children():
        attrs = child.get_attributes()
        if "name" in attrs:
            attrs["name"] = attrs["name"].replace(old, new, 1)
        if "dclass" in attrs and not isinstance(attrs["dclass"], str):
            attrs["dclass"] = attrs["dclass"].dclass
        body.add(child.tag, **attrs)
    return body


def _overview_pose(size: tuple[float, float], fovy_deg: float, aspect: float = 4 / 3,
                   scale: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Position and xyaxes of a camera south of the room that sees all of it.

    The camera looks at the room centre from `OVERVIEW_ELEVATION` below the horizon; its distance
    is the smallest at which every wall corner fits in the view at `aspect` (width / height).
    """
    e = OVERVIEW_ELEVATION
    look = np.array([0.0, math.cos(e), -math.sin(e)])
    x_axis = np.array([1.0, 0.0, 0.0])
    y_axis = np.array([0.0, math.sin(e), math.cos(e)])
    hx, hy = size[0] / 2 + WALL_THICKNESS * scale, size[1] / 2 + WALL_THICKNESS * scale
    corners = np.array([(sx * hx, sy * hy, z) for sx in (-1, 1) for sy in (-1, 1)
                        for z in (0.0, WALL_HEIGHT * scale)])
    tan_v = math.tan(math.radians(fovy_deg) / 2) * 0.95
    tan_h = tan_v * aspect

    def fits(dist: float) -> bool:
        rel = corners - (-dist * look)
        depth = rel @ look
        return bool(np.all(depth > 0) and np.all(np.abs(rel @ x_axis) <= tan_h * depth)
                    and np.all(np.abs(rel @ y_axis) <= tan_v * depth))

    lo, hi = 0.1, 100.0
    for _ in range(50):
        mid = (lo + hi) / 2
        lo, hi = (lo, mid) if fits(mid) else (mid, hi)
    return -hi * look, np.concatenate([x_axis, y_axis])


CORNERS = {"north_east": (1, 1), "north_west": (-1, 1), "south_west": (-1, -1),
           "south_east": (1, -1)}
"""A room's corners by name: their direction from its centre."""


def _required(root: mjcf.RootElement, kind: str, name: str) -> Any:
    """The scene's element ``name`` of ``kind``; ValueError naming it if the scene has none."""
    element = root.find(kind, name)
    if element is None:
        raise ValueError(f"the scene has no {kind} named {name!r}")
    return element


def _place_cove(root: mjcf.RootElement, name: str, signs: tuple[int, int],
                corner: tuple[float, float], skirting: Skirting) -> None:
    """Poses the cove geom and mesh ``name`` at ``corner``, adding them when the XML has none."""
    mesh = root.find("mesh", name)
    if mesh is None:
        mesh = root.asset.add("mesh", name=name)
        root.worldbody.add("geom", name=name, dclass="skirting", type="mesh", mesh=name)
    mesh.vertex = corner_cove(signs, skirting)
    root.find("geom", name).pos = [corner[0], corner[1], 0.0]


def _place_ramp(root: mjcf.RootElement, name: str, ramp: Ramp) -> None:
    """Poses the skirting geom ``name`` (class ``skirting``), adding it when the XML has none."""
    geom = root.find("geom", name)
    if geom is None:
        geom = root.worldbody.add("geom", name=name, dclass="skirting")
    geom.pos, geom.size, geom.zaxis = list(ramp.pos), list(ramp.size), list(ramp.zaxis)


def shape_room(root: mjcf.RootElement, spec: RoomSpec) -> None:
    """Adapts the room in ``root`` (room.xml's elements) to ``spec``: resizes the floor and
    moves the walls, skirting and coves to ``spec.size``, places the docks (adding ones shaped
    like dock_0 or removing extras), adds obstacles as geoms ``obstacle_0``, ... (class
    ``wall``) with their skirting, and places the ball."""
    hx, hy = spec.size[0] / 2, spec.size[1] / 2
    t, h = WALL_THICKNESS / 2, WALL_HEIGHT / 2

    _required(root, "geom", "floor").size = [hx + 1.0, hy + 1.0, 0.05]
    walls = {
        "wall_north": ((0.0, hy + t, h), (hx + 2 * t, t, h)),
        "wall_south": ((0.0, -hy - t, h), (hx + 2 * t, t, h)),
        "wall_east": ((hx + t, 0.0, h), (t, hy + 2 * t, h)),
        "wall_west": ((-hx - t, 0.0, h), (t, hy + 2 * t, h)),
    }
    for name, (pos, size) in walls.items():
        wall = _required(root, "geom", name)
        wall.pos, wall.size = list(pos), list(size)
    for side, ramp in room_ramps((hx, hy), spec.skirting).items():
        _place_ramp(root, f"skirting_{side}", ramp)
    for corner, (sx, sy) in CORNERS.items():
        _place_cove(root, f"cove_{corner}", (sx, sy), (sx * hx, sy * hy), spec.skirting)

    template = _required(root, "body", "dock_0")
    index = 0
    while (body := root.find("body", f"dock_{index}")) is not None:
        if index >= len(spec.docks):
            body.remove()
        index += 1
    for i, (x, y) in enumerate(spec.docks):
        body = root.find("body", f"dock_{i}")
        if body is None:
            body = _add_dock(root, template, i)
        body.pos = [x, y, 0.0]

    for i, obstacle in enumerate(spec.obstacles):
        (cx, cy), (ox, oy) = obstacle.center, obstacle.half_size
        root.worldbody.add(
            "geom", name=f"obstacle_{i}", dclass="wall", type="box",
            pos=[cx, cy, obstacle.height / 2], size=[ox, oy, obstacle.height / 2],
            rgba=[0.45, 0.4, 0.55, 1.0])
        root.asset.add("mesh", name=f"obstacle_{i}_skirting",
                       vertex=obstacle_hull(obstacle.half_size, skirting=spec.skirting))
        root.worldbody.add("geom", name=f"obstacle_{i}_skirting", dclass="skirting", type="mesh",
                           mesh=f"obstacle_{i}_skirting", pos=[cx, cy, 0.0])

    _required(root, "body", "ball").pos = [spec.ball[0], spec.ball[1], BALL_RADIUS]


def parsed(path: Path) -> mjcf.RootElement:
    """``mjcf.from_path(path)``, a fresh copy to shape: the parse (most of a body's build: some
    0.1 s for scene.xml and its included pet.xml) is done once per process and content of the
    folder's models, and later builds deep-copy it (about half that)."""
    return copy.deepcopy(_parse(str(path), models_digest(path.parent)))


@functools.lru_cache(maxsize=8)
def _parse(path: str, content: str) -> mjcf.RootElement:
    """The parsed file; ``content`` (a digest of its folder's models) is part of the key."""
    return mjcf.from_path(path)


def build_scene(spec: RoomSpec | None = None) -> mjcf.RootElement:
    """Loads scene.xml (the wheeled pet in its room) and adapts it to `spec`.

    The room as :func:`shape_room` makes it, the pet at its start pose, and the overview camera
    aimed at the whole room.

    Args:
        spec: the room; the default room when None.

    Returns:
        The MJCF root, ready for `PetPhysics.from_mjcf_model` or `to_xml_string`.
    """
    spec = spec or RoomSpec()
    root = parsed(model_dir() / "scene.xml")
    shape_room(root, spec)
    x, y, heading = spec.pet_start
    pet = _required(root, "body", "pet")
    pet.pos = [x, y, PET_REST_HEIGHT]
    pet.quat = [math.cos(heading / 2), 0.0, 0.0, math.sin(heading / 2)]
    for tracking in pet.find_all("camera"):
        if tracking.mode in ("track", "trackcom"):
            _hold_in_world_axes(tracking, heading)

    camera = _required(root, "camera", "overview")
    camera.pos, camera.xyaxes = _overview_pose(spec.size, camera.fovy or 45.0)
    return root


def _hold_in_world_axes(camera: Any, heading: float) -> None:
    """A tracking camera of the pet keeps the world-frame offset and orientation its MJCF gives
    (written for the pet facing +x): MuJoCo fixes a tracking camera's pose relative to the body
    as the model is compiled, so the start heading baked into the body would turn it."""
    if camera.xyaxes is None or any(getattr(camera, a) is not None
                                    for a in ("quat", "euler", "axisangle", "zaxis")):
        raise ValueError(f"the pet's tracking camera {camera.name!r} must give its orientation as "
                         "xyaxes (in world axes, for the pet facing +x)")
    c, s = math.cos(heading), math.sin(heading)

    def unturned(v: Any) -> list[float]:
        x, y, z = (float(a) for a in v)
        return [c * x + s * y, -s * x + c * y, z]

    pos = camera.pos if camera.pos is not None else (0.0, 0.0, 0.0)
    camera.pos = unturned(pos)
    camera.xyaxes = unturned(camera.xyaxes[:3]) + unturned(camera.xyaxes[3:])


def scaled(spec: RoomSpec, scale: float) -> RoomSpec:
    """``spec`` with every length multiplied by ``scale`` (the room of a larger body)."""
    def xy(p: tuple[float, ...]) -> tuple[float, float]:
        return (p[0] * scale, p[1] * scale)

    return dataclasses.replace(
        spec, size=xy(spec.size), docks=tuple(xy(d) for d in spec.docks),
        obstacles=tuple(Obstacle(xy(o.center), xy(o.half_size), o.height * scale)
                        for o in spec.obstacles),
        ball=xy(spec.ball), pet_start=(*xy(spec.pet_start), spec.pet_start[2]), scale=scale)


def room_scene(spec: RoomSpec, timestep: float) -> mjcf.RootElement:
    """The room alone (room.xml: no pet), shaped for ``spec`` at its ``scale`` (every length of
    the wheeled pet's room multiplied, the ball's mass by the cube), with the scene's lights,
    sky, off-screen buffer and an overview camera: a larger body is attached into it."""
    k = spec.scale
    unit = scaled(spec, 1.0 / k) if k != 1.0 else spec
    root = parsed(model_dir() / "room.xml")
    shape_room(root, unit)
    if k != 1.0:
        _scale_lengths(root, k)
    root.option.timestep = timestep
    root.option.flag.autoreset = "disable"
    g = root.visual.get_children("global")
    g.offwidth, g.offheight = 1920, 1080
    root.visual.get_children("quality").shadowsize = 2048
    light = root.visual.get_children("headlight")
    light.active, light.ambient, light.diffuse, light.specular = 1, [0.3] * 3, [0.4] * 3, [0] * 3
    root.asset.add("texture", name="sky", type="skybox", builtin="gradient",
                   rgb1=[0.4, 0.6, 0.8], rgb2=[0, 0, 0], width=32, height=192)
    hx, hy = spec.size[0] / 2, spec.size[1] / 2
    root.worldbody.add("light", name="sun", pos=[0, 0, 2.5 * max(hx, hy)], dir=[0, 0, -1],
                       cutoff=60, exponent=1, diffuse=[0.7] * 3, castshadow=True)
    root.worldbody.add("light", name="fill", pos=[0, -hy * 1.5, hy * 1.5], dir=[0, 1, -1],
                       diffuse=[0.2] * 3, castshadow=False)
    pos, xyaxes = _overview_pose(spec.size, 45.0, scale=k)
    root.worldbody.add("camera", name="overview", pos=pos, xyaxes=xyaxes, fovy=45)
    return root


def _scale_lengths(root: mjcf.RootElement, k: float) -> None:
    """Every length in the room ``root`` multiplied by ``k``: positions, sizes, mesh vertices,
    the torsional and rolling friction (lengths in MuJoCo: the same coefficient of rolling
    resistance for a larger ball); an explicit mass by ``k`` cubed (the same material)."""
    for element in root.find_all("default") + root.worldbody.find_all("geom"):
        geom = element.geom if element.tag == "default" else element
        if geom is not None and geom.friction is not None and len(geom.friction) == 3:
            slide, torsion, rolling = geom.friction
            geom.friction = [slide, torsion * k, rolling * k]
    for mesh in root.asset.find_all("mesh"):
        if mesh.vertex is not None:
            mesh.vertex = [v * k for v in mesh.vertex]
    for element in root.worldbody.find_all("body") + root.worldbody.find_all("geom") \
            + root.worldbody.find_all("site"):
        if element.pos is not None:
            element.pos = [v * k for v in element.pos]
        if element.tag != "body" and element.size is not None:
            element.size = [v * k for v in element.size]
        if element.tag == "geom" and element.mass is not None:
            element.mass = element.mass * k ** 3


def scene_xml(spec: RoomSpec | None = None) -> str:
    """Returns the complete MJCF of the scene for `spec`, loadable by `MjModel.from_xml_string`.

    All textures are builtin, so the string needs no asset files.
    """
    return build_scene(spec).to_xml_string()
