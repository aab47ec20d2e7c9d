"""The disc in its room: Table I's primitives bound to a holonomic disc in MuJoCo (see the
package's docstring for what each one is)."""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from typing import Any

import numpy as np

from embodied_pet.bodies.arena import odor
from embodied_pet.bodies.contract import FigureGeometry, Folder, Reporter, Violation
from embodied_pet.bodies.movement import Movement
from embodied_pet.core.needs import Need
from embodied_pet.core.outcomes import Amplitude, Result, Vector, change_of
from embodied_pet.core.primitives import Primitive, bind
from embodied_pet.errors import ConfigError, SimulationError
from embodied_pet.skills.movement import PRIMITIVE_AXES
from embodied_pet.skills.pet import PRIMITIVES

from .model import BALL_RADIUS, ROOM_SLACK, build_model, start_positions
from .settings import ROOMS, DiscSettings

MOVED = 0.02
"""m the disc must move in a tick for it to count as moving (and to set its heading)."""
_RESULTS = (Result(0), Result(1))


class DiscBody:
    """The disc in its room (see the module docstring).

    Args:
        settings: the body's parameters.
        seed: fixes the start positions and the odor noise.

    Raises:
        ConfigError: a tick that is no whole number of control periods.
    """

    need_names = ("hunger", "play")
    extra_columns = ("ball_x", "ball_y", "soc")

    def __init__(self, settings: DiscSettings | None = None, seed: int = 0) -> None:
        import mujoco
        from dm_control import mjcf

        self._mujoco = mujoco
        self.settings = s = settings or DiscSettings()
        self.rng = np.random.default_rng(seed)
        self.room = room = ROOMS[s.room]
        self.disc_start, self.ball_start = (room.disc, room.ball) if s.start == "room" \
            else start_positions(room, self.rng)
        self.mjcf_model = build_model(room)
        self.physics = mjcf.Physics.from_mjcf_model(self.mjcf_model)
        m, d = self._m, self._d = self.physics.model.ptr, self.physics.data.ptr
        dt = float(m.opt.timestep)
        steps = round(s.tick_seconds / dt)
        if steps < s.control_substeps or steps % s.control_substeps \
                or abs(steps * dt - s.tick_seconds) > 1e-9:
            raise ConfigError(f"disc.tick_seconds ({s.tick_seconds}) must be a multiple of "
                              f"control_substeps ({s.control_substeps}) physics steps of {dt} s")
        self._periods = steps // s.control_substeps
        self._qx = int(m.jnt_qposadr[m.joint("x").id])
        self._qy = int(m.jnt_qposadr[m.joint("y").id])
        self._qb = int(m.jnt_qposadr[m.joint("ball").id])
        self._vb = int(m.jnt_dofadr[m.joint("ball").id])
        self._vx = int(m.jnt_dofadr[m.joint("x").id])
        self._vy = int(m.jnt_dofadr[m.joint("y").id])
        self._ax, self._ay = m.actuator("vx").id, m.actuator("vy").id
        self._disc_body, self._ball_body = m.body("disc").id, m.body("ball").id
        self._noses = [m.site_pos[m.site(f"nose_{i}").id, :2].tolist() for i in range(4)]
        d.qpos[self._qx], d.qpos[self._qy] = self.disc_start
        d.qpos[self._qb:self._qb + 7] = [*self.ball_start, BALL_RADIUS, 1.0, 0.0, 0.0, 0.0]
        mujoco.mj_forward(m, d)
        self.docks = [tuple(d.site_xpos[m.site(f"dock_{i}").id, :2].tolist())
                      for i in range(len(room.docks))]
        self.dock_radius = float(m.site_size[m.site("dock_0").id, 0])

        self.soc = s.initial_soc
        self.needs = {"play": Need("play", s.initial_play)}
        self.tick_count = 0
        self.activity = "idle"
        self.heading = (1.0, 0.0)
        self.report: Reporter | None = None
        self.violations: list[Violation] = []
        self._watcher: Callable[[], None] | None = None
        self._movement = Movement()
        self._results = {sym: _RESULTS[1] for sym in PRIMITIVE_AXES}
        self._sense()
        self._p2 = change_of(0.0)
        functions: dict[str, Callable[[], object]] = {
            "p1": lambda: self._p1, "p2": lambda: self._p2, "p7": lambda: self._p7,
            "p8": lambda: Vector(*self.heading), "p9": lambda: self._p9}
        for sym in PRIMITIVE_AXES:
            functions[sym] = functools.partial(self._results.__getitem__, sym)  # set in place
        initiators = self._movement.initiators(PRIMITIVE_AXES)
        self.primitives: dict[str, Primitive] = bind(PRIMITIVES, functions, initiators)

    # -- the Body protocol ------------------------------------------------------------------
    def need(self, name: str) -> float:
        """hunger = 1 - state of charge; play is kept here."""
        return 1.0 - self.soc if name == "hunger" else self.needs[name].value

    @property
    def time(self) -> float:
        return float(self._d.time)

    @property
    def tick_seconds(self) -> float:
        return self.settings.tick_seconds

    def tick(self) -> None:
        """Drive the initiated direction for a tick, then charge, play, sense."""
        s, d = self.settings, self._d
        cx, cy = self._movement.take()
        if self.soc <= 0.0:  # an empty battery drives nothing: every initiated axis is blocked
            for sym, (ax, ay) in PRIMITIVE_AXES.items():
                if (ax and ax == cx) or (ay and ay == cy):
                    self._results[sym] = _RESULTS[0]
            cx = cy = 0
        driving = bool(cx or cy)
        norm = math.hypot(cx, cy) or 1.0
        vx, vy = s.speed * cx / norm, s.speed * cy / norm
        d.ctrl[self._ax], d.ctrl[self._ay] = vx, vy
        x0, y0 = self._xy()
        px, py, path, touched = x0, y0, 0.0, False
        step, m, substeps = self._mujoco.mj_step, self._m, s.control_substeps
        for _ in range(self._periods):
            step(m, d, substeps)
            x, y = self._xy()
            path += math.hypot(x - px, y - py)
            px, py = x, y
            if driving and not touched:
                touched = self._touching()
            if self._watcher is not None:
                self._watcher()
        self._watch()
        dx, dy = px - x0, py - y0
        for sym, (ax, ay) in PRIMITIVE_AXES.items():
            if (ax and ax == cx) or (ay and ay == cy):
                commanded = (abs(vx) if ax else abs(vy)) * s.tick_seconds
                progress = dx * ax + dy * ay
                self._results[sym] = _RESULTS[progress >= s.block_fraction * commanded]
        moved = math.hypot(dx, dy) > MOVED
        if moved:
            n = math.hypot(dx, dy)
            self.heading = (dx / n, dy / n)
        previous = self._p1.value
        self._sense()
        playing = driving and touched
        docked = not playing and self._p1.value >= odor.MAX_ODOR
        soc = self.soc - s.soc_per_metre * path - s.idle_drain_per_s * s.tick_seconds
        if docked:
            soc += s.charge_per_tick
        self.soc = min(1.0, max(0.0, soc))
        self.needs["play"].change(s.play_per_playing_tick if playing else s.play_per_idle_tick)
        self._p2 = change_of(self._p1.value - previous, s.change_dead_band)
        self.activity = ("playing" if playing else "eating" if docked
                         else "moving" if moved else "idle")
        self.tick_count += 1

    def pose(self) -> tuple[float, float, float, float]:
        x, y = self._xy()
        return x, y, self.heading[0], self.heading[1]

    def extras(self) -> tuple[float, float, float]:
        bx, by = self._ball_xy()
        return bx, by, self.soc

    def describe(self) -> dict[str, Any]:
        return {"room": self.settings.room, "size": [self.room.size, self.room.size],
                "docks": [list(p) for p in self.docks], "dock_radius": self.dock_radius,
                "disc_start": list(self.disc_start), "ball_start": list(self.ball_start),
                "timestep": float(self._m.opt.timestep), "mujoco": self._mujoco.__version__,
                "settings": self.settings.to_dict()}

    def figure_geometry(self) -> FigureGeometry:
        h = self.room.size / 2
        return {"food": [(p[0], p[1]) for p in self.docks], "extent": (-h, h, -h, h),
                "cell": 0.25, "walls": []}

    def watch_periods(self, watcher: Callable[[], None] | None) -> bool:
        """Call ``watcher`` after every control period inside a tick."""
        self._watcher = watcher
        return True

    def write_artifacts(self, folder: Folder) -> None:
        """model.xml: the MJCF this run simulated (the room's walls and docks in place)."""
        folder.write_text("model.xml", self.mjcf_model.to_xml_string())

    def close(self) -> None:
        """Free the physics' GL contexts (a caller's ``physics.render()``)."""
        self.physics.free()

    # -- internals --------------------------------------------------------------------------

    def _xy(self) -> tuple[float, float]:
        q = self._d.qpos
        return float(q[self._qx]), float(q[self._qy])

    def _ball_xy(self) -> tuple[float, float]:
        q = self._d.qpos
        return float(q[self._qb]), float(q[self._qb + 1])

    def _nose_points(self) -> list[list[float]]:
        x, y = self._xy()
        return [[x + ox, y + oy] for ox, oy in self._noses]

    def _touching(self) -> bool:
        """Whether the ball's odor saturates every nose site now."""
        return min(odor.odor(self._nose_points(), [self._ball_xy()], self.settings.ball_reach,
                             self.settings.odor_length)) >= odor.MAX_ODOR

    def _sample(self, noses: list[list[float]], sources: list[tuple[float, float]],
                reach: float) -> tuple[list[float], list[float]]:
        """(readings, concentrations) at the nose sites, with the sensor noise (the package's
        :func:`odor.sample`: a reading of a saturated concentration stays saturated)."""
        return odor.sample(noses, sources, reach, self.settings.odor_length,
                           self.settings.odor_noise, self.rng)

    def _sense(self) -> None:
        noses = self._nose_points()
        food, food_c = self._sample(noses, self.docks, self.dock_radius)
        _, ball_c = self._sample(noses, [self._ball_xy()], self.settings.ball_reach)
        self._p1 = Amplitude(sum(food) / len(food))
        self._p7 = Vector(*odor.direction(noses, food_c, self.heading))
        self._p9 = Vector(*odor.direction(noses, ball_c, self.heading))

    def _watch(self) -> None:
        """The watchdogs after the tick's physics: report each failure as it begins; raise on
        a fatal one, or on any under the ``stop`` policy."""
        failing = self._inspect()
        before = {(v.check, v.what) for v in self.violations}
        self.violations = failing
        for v in failing:
            if (v.check, v.what) not in before and self.report is not None:
                self.report("watchdog", {"check": v.check, "what": v.what,
                                         "value": round(v.value, 6), "message": v.message})
            if v.fatal or (v.stops and self.settings.watchdog == "stop"):
                raise SimulationError(v.message)

    def _inspect(self) -> list[Violation]:
        d, at = self._d, f"at tick {self.tick_count} (sim time {self.time:.3f} s)"
        warnings = int(d.warning.number.sum())
        if warnings:
            return [Violation("warning", "physics", float(warnings),
                              f"MuJoCo raised {warnings} warning(s) {at}", fatal=True)]
        if not (np.isfinite(d.qpos).all() and np.isfinite(d.qvel).all()):
            return [Violation("non_finite", "physics", math.nan, f"non-finite state {at}",
                              fatal=True)]
        out = []
        h = self.room.size / 2 + ROOM_SLACK
        for what, (x, y), speed in (
                ("disc", self._xy(), math.hypot(d.qvel[self._vx], d.qvel[self._vy])),
                ("ball", self._ball_xy(), float(np.linalg.norm(d.qvel[self._vb:self._vb + 3])))):
            if abs(x) > h or abs(y) > h:
                out.append(Violation("left_room", what, max(abs(x), abs(y)),
                                     f"the {what} left the room: at ({x:.3f}, {y:.3f}) m {at}"))
            if speed > self.settings.max_speed:
                out.append(Violation("speed", what, speed,
                                     f"the {what} moves at {speed:.2f} m/s {at}"))
        if self.soc <= 0.0:
            out.append(Violation("battery_empty", "disc", 0.0,
                                 f"the disc's battery is empty {at}", stops=False))
        return out
