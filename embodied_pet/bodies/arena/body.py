"""What every body in the arena does the same way: the needs (hunger from the battery), the
primitives' binding, the odor field round the room's obstacles, the state the runner reads, the
watchdogs and the trace events. A body (the wheeled pet, the dog) adds how it moves and senses.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any

import mujoco

from embodied_pet.bodies.arena import odor, watchdog
from embodied_pet.bodies.arena.battery import Battery, BatteryConfig
from embodied_pet.bodies.arena.rooms import RoomSpec
from embodied_pet.bodies.contract import FigureGeometry, Folder, Reporter
from embodied_pet.bodies.movement import Movement
from embodied_pet.core.needs import Need
from embodied_pet.core.outcomes import Result
from embodied_pet.core.primitives import Primitive, bind
from embodied_pet.skills.movement import PRIMITIVE_AXES as AXES
from embodied_pet.skills.pet import PRIMITIVES

RESULTS = (Result(0), Result(1))


class ArenaBody:
    """The shared part of a body in the arena; a subclass sets ``spec``, ``settings``,
    ``physics``, ``mjcf_model``, ``rng``, ``_m`` and ``_d``, and senses ``_p1`` ... ``_p9``.

    Attributes:
        cell: the length of one move (m), the figures' grid.
    """

    extra_columns = ("ball_x", "ball_y", "soc", "upright")
    need_names = ("hunger", "play")
    cell = 0.25

    spec: RoomSpec
    settings: Any
    physics: Any
    mjcf_model: Any
    rng: Any
    _m: Any
    _d: Any
    odor_noise: float
    _p1: Any
    _p2: Any
    _p7: Any
    _p8: Any
    _p9: Any

    def _start(self, battery: BatteryConfig, own_start: bool, initial_play: float) -> None:
        """The needs, the movement and the trace hook at the start of an episode."""
        self.battery = Battery(battery)
        if own_start and self.spec.start_hunger is not None:  # a scenario's start state wins
            self.battery.soc = 1.0 - self.spec.start_hunger
        self.start_soc = self.battery.soc
        self.needs = {"play": Need("play", initial_play)}
        self.tick_count = 0
        self.activity = "idle"
        self._movement = Movement()
        self._results = {sym: RESULTS[1] for sym in AXES}
        self.report: Reporter | None = None  # trace events
        self.violations: list[watchdog.Violation] = []  # the watchdogs failing after this tick

    def _odor_field(self, margin: float | None, ball_margin: float | None,
                    exits: str = "nearest") -> None:
        """The docks' odor sources, with the routes round the room's obstacles (``margin`` m
        off them; None: odor passes over them), and the obstacles the ball's odor flows round
        (``ball_margin`` m off them); ``exits``: how a path leaves a margin
        (:class:`~embodied_pet.bodies.arena.odor.Obstacles`)."""
        self._docks = [tuple(p) for p in self.physics.dock_positions().tolist()]
        self._obstacles = self._flow(margin, exits)
        self._ball_obstacles = (self._obstacles if ball_margin == margin
                                else self._flow(ball_margin, exits))
        self._dock_routes = ([self._obstacles.routes(d) for d in self._docks]
                             if self._obstacles is not None else [])

    def _flow(self, margin: float | None, exits: str) -> odor.Obstacles | None:
        """What odor flows round at ``margin``: the room's obstacles (None: there are none, or
        odor passes over them)."""
        spec = self.spec
        if not spec.obstacles or margin is None:
            return None
        return odor.Obstacles(
            [(o.center[0] - o.half_size[0], o.center[1] - o.half_size[1],
              o.center[0] + o.half_size[0], o.center[1] + o.half_size[1])
             for o in spec.obstacles], (spec.size[0] / 2, spec.size[1] / 2), margin=margin,
            exits=exits)

    def _bind(self) -> None:
        """Table I's primitives read the senses and the movements' Results; the motor ones
        initiate a world-axis component of the next tick's movement."""
        functions: dict[str, Callable[[], object]] = {
            "p1": lambda: self._p1, "p2": lambda: self._p2, "p7": lambda: self._p7,
            "p8": lambda: self._p8, "p9": lambda: self._p9}
        for sym in AXES:
            functions[sym] = functools.partial(self._results.__getitem__, sym)
        self.primitives: dict[str, Primitive] = bind(PRIMITIVES, functions,
                                                     self._movement.initiators(AXES))

    def _movement_now(self) -> tuple[int, int]:
        """The movement initiated for this tick; none, each axis Result 0, on an empty battery."""
        cx, cy = self._movement.take()
        if self.battery.soc <= 0.0:  # an empty battery moves nothing
            for sym, (ax, ay) in AXES.items():
                if (ax and ax == cx) or (ay and ay == cy):
                    self._results[sym] = RESULTS[0]
            return 0, 0
        return cx, cy

    # -- the Body protocol ------------------------------------------------------------------
    def need(self, name: str) -> float:
        """hunger = 1 - state of charge; the other needs are kept here."""
        return self.battery.hunger if name == "hunger" else self.needs[name].value

    @property
    def time(self) -> float:
        return float(self._d.time)

    # -- state for the runner ---------------------------------------------------------------
    def describe(self) -> dict[str, Any]:
        sp = self.spec
        return {"variant": self.settings.room, "size": list(sp.size),
                "docks": [list(p) for p in sp.docks], "dock_radius": self.physics.dock_radius,
                "obstacles": [{"center": list(o.center), "half_size": list(o.half_size)}
                              for o in sp.obstacles],
                "pet_start": list(sp.pet_start), "ball_start": list(sp.ball),
                "start_soc": self.start_soc,
                "timestep": float(self._m.opt.timestep), "mujoco": mujoco.__version__,
                "settings": self.settings.to_dict()}

    def figure_geometry(self) -> FigureGeometry:
        hx, hy = self.spec.size[0] / 2, self.spec.size[1] / 2
        walls = [(o.center[0] - o.half_size[0], o.center[1] - o.half_size[1],
                  2 * o.half_size[0], 2 * o.half_size[1]) for o in self.spec.obstacles]
        return {"food": [(p[0], p[1]) for p in self.spec.docks], "extent": (-hx, hx, -hy, hy),
                "cell": self.cell, "walls": walls}

    def write_artifacts(self, folder: Folder) -> None:
        """model.xml: the exact MJCF this run simulated."""
        folder.write_text("model.xml", self.mjcf_model.to_xml_string())

    def close(self) -> None:
        """Free the GL contexts of the physics (made by a caller's ``physics.render()``)."""
        self.physics.free()

    # -- internals --------------------------------------------------------------------------
    def _sample(self, noses: list[list[float]], sources: list[tuple[float, float]],
                reach: float, routes: list[list[float]],
                obstacles: odor.Obstacles | None) -> tuple[list[float], list[float]]:
        """(readings, concentrations) at the nose sites, with the sensor noise now (see
        :func:`odor.sample`); ``routes``: each source's routes round ``obstacles``."""
        return odor.sample(noses, sources, reach, self.settings.odor_length, self.odor_noise,
                           self.rng, obstacles, routes)

    def _ball_routes(self, ball: tuple[float, float]) -> list[list[float]]:
        """The routes round the obstacles to the ball where it is now (none without them)."""
        obstacles = self._ball_obstacles
        return [obstacles.routes(ball)] if obstacles is not None else []

    def _report(self, kind: str, fields: dict[str, Any]) -> None:
        if self.report is not None:
            self.report(kind, fields)

    def _watch(self) -> None:
        watchdog.watch(self, self.settings.watchdog)
