"""The dog: binds Table I's primitives to dm_control's suite quadruped in a room scaled to it.

- p1/p7 (p9): the food (ball) odor sampled at three nose sites on the head end of the torso
  (the wheeled pet's odor field, :mod:`~embodied_pet.bodies.arena.odor`); p2: the change of p1
  over the last tick; p8: the direction its legs last carried it (proprioception: the torso
  frame's odometry over the last walking tick; at the start, the torso's heading). The dog
  walks any direction without turning first, so its motion, not its facing, is its heading.
- p3..p6 initiate a world-axis component of the movement; at the tick the dog walks the composed
  direction for one move of the gait (:class:`~embodied_pet.bodies.dog.walker.Walker`: a trot
  of 1.5 s ending in a four-feet stance; a free move travels 0.54 m, the dog's grid cell),
  holding its heading; its rangefinders shorten a move that would bring its feet to a wall, and
  a diagonal cut to under ``block_fraction`` of a stride walks its freer axis alone (it slides
  along the wall). An axis's Result is 0 when the dog made less than ``block_fraction`` of a
  free move's progress along it (a wall, an obstacle, a dock's edge).
- Eating and playing as the wheeled pet's: every nose site in a dock's charging zone, or the
  ball's odor saturated at the nose on a tick the dog walks; the nose in a dock eats even with
  the ball within reach (the dog's reach spans its front legs).
- hunger = 1 - state of charge: the servos' positive mechanical work plus an idle drain, a
  docked tick charging 0.1 (:mod:`~embodied_pet.bodies.arena.battery`).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from typing import Any

import mujoco
import numpy as np
from dm_control import mjcf

from embodied_pet.bodies.arena import odor
from embodied_pet.bodies.arena.body import RESULTS, ArenaBody
from embodied_pet.bodies.arena.compiled import CompiledScenes
from embodied_pet.bodies.arena.faults import Faults
from embodied_pet.bodies.arena.models import RoomSpec, model_dir, room_scene, scaled
from embodied_pet.bodies.arena.rooms import random_start, room_variant
from embodied_pet.bodies.arena.skirting import Skirting
from embodied_pet.bodies.dog.gait import GaitParams, neutral_feet
from embodied_pet.bodies.dog.quadruped import LEGS, attachment_prefix, dog_model, place_upright
from embodied_pet.bodies.dog.ranging import BALL_GROUP, DOG_GROUP, Rangefinder
from embodied_pet.bodies.dog.settings import ROOM_SCALE, DogSettings
from embodied_pet.bodies.dog.walker import TICK_SECONDS, Walker, wrap_angle
from embodied_pet.core.outcomes import Amplitude, Vector, change_of
from embodied_pet.skills.movement import PRIMITIVE_AXES as AXES

GAIT = GaitParams(speed=0.7)
"""The dog's trot: the probe's gait (scripts/probe_dog_gait.py) at 0.7 m/s, so that a room's
trips take fewer moves of the paper's cost."""
FREE_MOVE = 0.542
"""m a free move of :data:`GAIT` travels along its direction (0.542 ± 0.004 over 8 straight
moves from two starts; the default gait's 0.5 m/s: 0.427 ± 0.009)."""
NOSES = {"nose_tip": (0.42, 0.0, 0.05), "nose_left": (0.3, 0.15, 0.05),
         "nose_right": (0.3, -0.15, 0.05)}
"""The nose sites on the torso's head end (its frame: +x ahead), a triangle for the gradient."""
TOE_RADIUS = 0.08
"""m: the suite quadruped's toe spheres."""
FOOTPRINT = (GAIT.foot_radius + TOE_RADIUS, GAIT.foot_radius / math.sqrt(2) + TOE_RADIUS + 0.04)
"""m: the half-length and half-width of the floor the feet cover about the torso's centre,
along and across the way it walks: ahead, the neutral foot radius and the toe (a front foot
swings at most that far forward); aside, the neutral feet's lateral place, the toe and 4 cm."""
ODOR_MARGIN = math.hypot(*FOOTPRINT)
"""m: how far the docks' odor keeps off an obstacle on its way round: the footprint's corner, so
that the dog's feet clear the obstacle whichever way it faces with its centre on the path (the
grid's smell follows the cells its pet can stand on). With no margin the path grazed the
blocked room's wall end; the dog, 0.7 m wide each side, read blocked beside the end and detoured
the wrong way (7 of 8 episodes went hungrier than 0.9); at the half-width, 0.7 m, its strides,
in 8 directions, still strayed inside. The ball's odor keeps no margin: a ball within it is
within the dog's reach, and with it the ball seemed to lie at the margin's edge (the dog stood
astride it there, 3 of 8 blocked-room episodes)."""
SKIRTING = Skirting.of_width(1.25 / ROOM_SCALE, cove_reach=1.2)
"""The dog's room's skirting (in the wheeled pet's lengths, before :data:`ROOM_SCALE`): the
wheeled pet's 6 degree slope 1.25 m wide (13 cm high at the wall), coves 2.4 m along the walls
(as far as the docks allow: their feet pass through the corner docks' centres). Its trot keeps
the dog's torso 0.9 m off a wall and its nose cannot reach a ball resting within about a metre
of one, as the wheeled pet's skirting leaves it (0.54 m out, measured): its S3 detours along the
wall, the wrong way as often as not. The ball must also roll out past the docks' charging zones
(1.6 m from the south wall): on a 0.9 m slope it rolled out to 1.5 m and settled in a zone,
where the dog playing with it charged, and a process turned on 2-3 times in 2000 ticks. On this
skirting a ball left against a wall rolls out to 2.1 m, one in a corner to 2.6 m from both
walls. Round an obstacle the skirting stays the wheeled pet's (scaled: 4 cm): a 9.5 cm hump along
the blocked room's wall tripped the dog's first trip round its end in 8 of 8 episodes (the
battery ran out)."""
START_MARGIN = SKIRTING.width + FOOTPRINT[0] / ROOM_SCALE
"""A random start's distance off the walls (before :data:`ROOM_SCALE`): its toes (0.9 m from
the torso's centre at most, whatever its heading) and the ball clear of the skirting's slope
(the dog is stood upright on the flat floor)."""
WALL_HEIGHT = 1.0
"""m: the dog's room has walls taller than its back (0.8 m): its trot kicks the ball up to 0.9
m high, over the scaled room's 0.5 m walls."""
STRIDES = 4
"""A move shortened for a wall is a whole number of quarter strides (so plans can be reused)."""
TIMESTEP = 0.005
"""The suite quadruped's own timestep, which the gait was measured at."""


class DogPhysics(mjcf.Physics):
    """The room with the dog in it, with the accessors the watchdogs and faults read."""

    def bind_dog(self, prefix: str) -> None:
        m = self.model.ptr
        self.walker = Walker(self, prefix, GAIT)
        self._torso = m.body(prefix + "torso").id
        self._noses = [m.site(prefix + n).id for n in NOSES]
        self._docks = np.array([self.named.data.site_xpos[f"dock_{i}_zone"][:2]
                                for i in range(_count(m, "dock_{}_zone"))]).reshape(-1, 2)
        self.dock_radius = float(m.site_size[m.site("dock_0_zone").id, 0])
        self._warning_numbers = self.data.ptr.warning.number

    def pet_pose(self) -> tuple[float, float, float]:
        """(x, y, heading) of the torso."""
        x, y, _, heading, _ = self.walker.pose()
        return x, y, heading

    def upright(self) -> float:
        return self.walker.uprightness()

    def nose_positions(self) -> np.ndarray:
        return self.data.ptr.site_xpos[self._noses, :2]

    def dock_positions(self) -> np.ndarray:
        return self._docks.copy()

    def warnings(self) -> list[str]:
        return [mujoco.mjtWarning(i).name for i in np.flatnonzero(self._warning_numbers)]


def _count(m: Any, pattern: str) -> int:
    n = 0
    while mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, pattern.format(n)) >= 0:
        n += 1
    return n


def build_model(spec: RoomSpec) -> tuple[mjcf.RootElement, str]:
    """The room for ``spec`` with the dog attached (a free joint on its frame, nose sites on its
    torso); the dog's name prefix."""
    root = room_scene(spec, TIMESTEP)
    for side in ("north", "south", "east", "west"):
        wall = root.find("geom", f"wall_{side}")
        wall.pos = [wall.pos[0], wall.pos[1], WALL_HEIGHT / 2]
        wall.size = [wall.size[0], wall.size[1], WALL_HEIGHT / 2]
    dog = dog_model()
    for sensor in list(dog.sensor.all_children()):  # rays drawn over the video; unused
        if sensor.tag == "rangefinder":
            sensor.remove()
    torso = dog.find("body", "torso")
    torso.pos = [0.0, 0.0, 0.0]  # the free joint's position is the torso's (the watchdogs read it)
    for name, pos in NOSES.items():
        torso.add("site", name=name, pos=list(pos), size=[0.02], rgba=[0.2, 0.2, 0.2, 1])
    for geom in dog.find_all("geom"):  # the rangefinders see neither the dog nor the ball
        geom.group = DOG_GROUP
    root.find("geom", "ball").group = BALL_GROUP
    frame = root.worldbody.attach(dog)
    frame.add("freejoint")
    return root, attachment_prefix(dog)


def _compile(spec: RoomSpec) -> tuple[tuple[mjcf.RootElement, str], DogPhysics]:
    root, prefix = build_model(spec)
    return (root, prefix), DogPhysics.from_mjcf_model(root)


SCENES = CompiledScenes(_compile, model_dir)
"""The dog's compiled scenes in this process (see :mod:`~embodied_pet.bodies.arena.compiled`)."""


class DogBody(ArenaBody):
    """The dog in its room.

    Args:
        settings: every parameter of the body (see :class:`DogSettings`).
        seed: fixes the start pose, the ball position and the sensor noise.
    """

    cell = FREE_MOVE

    def __init__(self, settings: DogSettings | None = None, seed: int = 0) -> None:
        self.settings = s = settings or DogSettings()
        self.rng = np.random.default_rng(seed)
        spec = scaled(dataclasses.replace(room_variant(s.room), skirting=SKIRTING), ROOM_SCALE)
        own_start = s.start == "room" or (s.start == "auto" and bool(spec.obstacles))
        if not own_start:
            spec = random_start(spec, self.rng, START_MARGIN)
        self.spec = spec
        (self.mjcf_model, self.prefix), self.physics = SCENES.get(spec)
        m = self._m = self.physics.model.ptr
        d = self._d = self.physics.data.ptr
        x, y, heading = spec.pet_start
        place_upright(self.physics, self.prefix, x, y, heading, GAIT)
        ball = m.joint("ball_root")
        self._ball_q, self._ball_v = int(m.jnt_qposadr[ball.id]), int(m.jnt_dofadr[ball.id])
        d.qpos[self._ball_q:self._ball_q + 2] = spec.ball
        mujoco.mj_forward(m, d)
        self.physics.bind_dog(self.prefix)
        self.walker = self.physics.walker
        self._pet_q, self._pet_v = self.walker.index.root_qpos, self.walker.index.root_qvel
        self._warning_numbers = d.warning.number
        servos = self.walker.index.servos
        self._servos = servos
        self._travel = self.walker.travel(TICK_SECONDS)
        self._ranging = Rangefinder(m, d, *FOOTPRINT, reach=self._travel)
        self._odor_field(ODOR_MARGIN, ball_margin=0.0, exits="shortest")
        self._start(s.battery, own_start, s.initial_play)
        self.work_joules = 0.0  # the servos' positive work so far (for calibration)
        self.odor_noise = s.odor_noise
        self._watcher: Callable[[], None] | None = None
        self._faults = Faults(self, s.faults, slip="foot_slip",
                              slip_geoms=[f"{self.prefix}toe_{leg}" for leg in LEGS],
                              flip_height=0.4)
        self._motion: tuple[float, float] | None = None  # the last tick's walking direction
        self._sense()
        self._p2 = change_of(0.0)
        self._bind()

    @classmethod
    def from_config(cls, cfg: dict[str, Any]) -> DogBody:
        return cls(DogSettings.from_dict(cfg["dog"]), seed=cfg["seed"])

    # -- the Body protocol ------------------------------------------------------------------
    @property
    def tick_seconds(self) -> float:
        return TICK_SECONDS

    def watch_periods(self, watcher: Callable[[], None] | None) -> bool:
        """Call ``watcher`` after every control period of the gait (frames inside the tick)."""
        self._watcher = watcher
        return True

    def tick(self) -> None:
        """Walk (or stand) for one tick, then charge, play, update needs and the senses."""
        s = self.settings
        for fault in self._faults.before(self.tick_count):
            self._report("fault", fault)
        cx, cy = self._movement_now()
        x0, y0, _ = self.physics.pet_pose()
        self._work = 0.0
        moving = bool(cx or cy)
        if moving:  # the head leads: it turns towards the direction it walks, as a dog does
            wx, wy, stride = self._walkable(x0, y0, cx, cy)
            self.walker.move((wx, wy) if stride else (0.0, 0.0), TICK_SECONDS, self._period,
                             heading=self._heading(x0, y0, math.atan2(wy, wx)),
                             stride=stride or 1.0)
        else:
            self.walker.rest(TICK_SECONDS, self._period)
        mujoco.mj_forward(self._m, self._d)  # the noses' positions at the tick's end
        self._watch()
        x1, y1, _ = self.physics.pet_pose()
        expected = FREE_MOVE / (math.sqrt(2.0) if cx and cy else 1.0)
        for sym, (ax, ay) in AXES.items():
            if (ax and ax == cx) or (ay and ay == cy):
                progress = (x1 - x0) * ax + (y1 - y0) * ay
                self._results[sym] = RESULTS[progress >= max(s.block_fraction * expected,
                                                              s.min_expected_progress / 4)]
        step = math.hypot(x1 - x0, y1 - y0)
        if step > 0.05:  # proprioception: which way the legs carried it (the torso's odometry)
            self._motion = ((x1 - x0) / step, (y1 - y0) / step)
        previous = self._p1.value
        self._sense()
        # the nose in a dock eats, even with the ball within reach: the dog's reach spans its
        # front legs (1 m), so a ball beside a dock would otherwise keep it from eating for good
        docked = self._p1.value >= odor.MAX_ODOR
        playing = moving and not docked and self._toy >= odor.MAX_ODOR
        self.work_joules += self._work
        self.battery.tick(self._work, 0.0, TICK_SECONDS, docked)
        self.needs["play"].change(s.play_per_playing_tick if playing else s.play_per_idle_tick)
        self._p2 = change_of(self._p1.value - previous, s.change_dead_band)
        moved = math.hypot(x1 - x0, y1 - y0) > 0.05
        self.activity = ("playing" if playing else "eating" if docked
                         else "moving" if moved else "idle")
        self.tick_count += 1

    def _walkable(self, x: float, y: float, cx: int, cy: int) -> tuple[float, float, float]:
        """The direction to walk for the composed movement (cx, cy) and the stride (a whole
        number of quarters, 0..1) that keeps the footprint clear. A diagonal cut so short that
        both its axes would read blocked slides along what stops it instead: it walks its freer
        axis alone (as a wheeled pet pushing into a wall at a slant slides along it), so that
        the axis into the obstacle is the blocked one."""
        norm = math.hypot(cx, cy)
        stride = self._stride(x, y, (cx / norm, cy / norm))
        if cx and cy and stride < self.settings.block_fraction:
            along_x = self._stride(x, y, (float(cx), 0.0))
            along_y = self._stride(x, y, (0.0, float(cy)))
            if max(along_x, along_y) > stride:
                return (cx, 0.0, along_x) if along_x >= along_y else (0.0, cy, along_y)
        return cx, cy, stride

    def _heading(self, x: float, y: float, towards: float) -> float:
        """The heading to hold on a move ``towards`` a direction: that direction, unless the
        tick's turn (at most ``turn_rate`` times its walking time) would swing the footprint
        into a wall or an obstacle; then the heading it has, walking sideways or backwards (a
        dog turning beside a wall swung its rear into it, made no progress and read blocked)."""
        now, params = self.walker.heading(), self.walker.params
        reach = params.turn_rate * params.walking_seconds(TICK_SECONDS)
        turned = now + max(-reach, min(reach, wrap_angle(towards - now)))
        return now if self._ranging.overlaps(x, y, turned) else towards

    def _stride(self, x: float, y: float, direction: tuple[float, float]) -> float:
        """The longest whole number of quarter strides along ``direction`` the rangefinders
        allow, as a fraction of a whole-stride move."""
        free = self._ranging.free_travel(x, y, direction)
        return min(STRIDES, math.floor(free / self._travel * STRIDES)) / STRIDES

    def _period(self) -> None:
        """After each control period: the servos' positive work, then the video's watcher."""
        d, a = self._d, self._servos
        power = np.maximum(d.actuator_force[a] * d.actuator_velocity[a], 0.0).sum()
        self._work += float(power) * self.walker.control_period
        if self._watcher is not None:
            self._watcher()

    # -- state for the runner ---------------------------------------------------------------
    def pose(self) -> tuple[float, float, float, float]:
        x, y, yaw = self.physics.pet_pose()
        return x, y, math.cos(yaw), math.sin(yaw)

    def extras(self) -> tuple[float, float, float, float]:
        b = self._ball_q
        return (float(self._d.qpos[b]), float(self._d.qpos[b + 1]), self.battery.soc,
                self.physics.upright())

    def describe(self) -> dict[str, Any]:
        """The arena's description, its scale and the dog's length (front toes to back toes in
        the neutral stance: a ball within it of two walls is in a corner)."""
        feet = neutral_feet(GAIT, self.walker.geometry)[:, 0]
        length = float(feet.max() - feet.min()) + 2 * TOE_RADIUS
        return {**super().describe(), "scale": self.spec.scale, "body_length": round(length, 3)}

    # -- internals --------------------------------------------------------------------------
    def _sense(self) -> None:
        noses = self.physics.nose_positions().tolist()
        _, _, yaw = self.physics.pet_pose()
        heading = (math.cos(yaw), math.sin(yaw))
        food, food_c = self._sample(noses, self._docks, self.physics.dock_radius,
                                    self._dock_routes, self._obstacles)
        b = self._ball_q
        ball_xy = (float(self._d.qpos[b]), float(self._d.qpos[b + 1]))
        ball, ball_c = self._sample(noses, [ball_xy], self.settings.ball_reach,
                                    self._ball_routes(ball_xy), self._ball_obstacles)
        self._p1 = Amplitude(sum(food) / len(food))
        self._toy = sum(ball) / len(ball)
        self._p7 = Vector(*odor.direction(noses, food_c, heading))
        self._p9 = Vector(*odor.direction(noses, ball_c, heading))
        self._p8 = Vector(*(self._motion or heading))
