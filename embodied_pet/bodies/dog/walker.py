"""The dog's tick-level locomotion: walk a world direction for one tick, or stand.

A move tick is planned in full at its start (:func:`gait.plan_move`) and then run one control
period (``control_steps`` physics steps, one ``mj_step`` call) at a time with no other Python
work than writing the period's 12 servo inputs and calling ``on_period``. The heading is held per
tick: each move plans to correct the heading error it starts with (at most ``turn_rate`` per
walking second; standing, the dog cannot turn), and a proportional loop on the torso's heading
(``yaw_gain``) keeps it on that plan.

After ``move``/``rest`` the data is as ``mj_step`` leaves it (qpos/qvel current; positions,
sensors and contacts derived from the state one physics step before); call ``physics.forward()``
where current derived quantities are needed.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import mujoco
import numpy as np

from embodied_pet.bodies.dog.gait import (
    TICK_SECONDS,
    GaitParams,
    MovePlan,
    plan_move,
    stance_targets,
)
from embodied_pet.bodies.dog.quadruped import DogIndex, leg_geometry

TURN_QUANTUM = math.radians(0.25)
"""A move's planned heading correction is a whole number of these (so plans can be reused); the
heading feedback takes up the rest."""

PLAN_CACHE = 256
"""How many move plans a walker keeps."""


def wrap_angle(angle: float) -> float:
    """``angle`` wrapped to [-pi, pi)."""
    return (angle + math.pi) % (2 * math.pi) - math.pi


class Walker:
    """Walks the dog attached with ``prefix`` in ``physics`` (a dm_control Physics) tick by tick.

    The dog must start upright in the neutral stance (``quadruped.place_upright``).

    Args:
        physics: the dm_control Physics holding the dog.
        prefix: the dog's name prefix (``quadruped.attachment_prefix``).
        params: the gait.
        control_steps: physics steps per control period.
        heading: the heading to hold (rad); None: the torso's heading now.
    """

    def __init__(self, physics: Any, prefix: str, params: GaitParams | None = None,
                 control_steps: int = 4, heading: float | None = None) -> None:
        if control_steps < 1:
            raise ValueError(f"control_steps must be >= 1, got {control_steps}")
        self.params = params or GaitParams()
        self.prefix = prefix
        self.model, self.data = physics.model.ptr, physics.data.ptr
        self.index = DogIndex(self.model, prefix)
        self.geometry = leg_geometry(self.model, prefix)
        self.control_steps = control_steps
        self.control_period = control_steps * float(self.model.opt.timestep)
        self.stance = stance_targets(self.params, self.geometry)
        servos = self.index.servos
        contiguous = bool(np.all(np.diff(servos) == 1))
        self._servos: slice | np.ndarray = (slice(int(servos[0]), int(servos[0]) + 12)
                                            if contiguous else servos)
        self._offset = tuple(self.index.torso_offset.tolist())
        self._quat = tuple(self.index.torso_quat.tolist())
        self._turned = not np.allclose(self.index.torso_quat, [1.0, 0.0, 0.0, 0.0])
        self.heading_target = self.heading() if heading is None else float(heading)
        self.last_plan: MovePlan | None = None
        self._plans: dict[tuple[float, tuple[float, float], float], MovePlan] = {}

    # -- state the body reads --------------------------------------------------------------

    def pose(self) -> tuple[float, float, float, float, float]:
        """The torso's centre (x, y, z) in the world, its heading (rad, from +x towards +y: the
        yaw of its x axis) and its uprightness (the world z of its z axis: 1 upright, < 0
        upside down), from qpos: current after every step."""
        a = self.index.root_qpos
        px, py, pz, w, x, y, z = self.data.qpos[a:a + 7].tolist()
        ox, oy, oz = self._offset
        # the torso's centre: the jointed body's position plus its rotation of the offset
        tx = 2 * (y * oz - z * oy)
        ty = 2 * (z * ox - x * oz)
        tz = 2 * (x * oy - y * ox)
        cx = px + ox + w * tx + (y * tz - z * ty)
        cy = py + oy + w * ty + (z * tx - x * tz)
        cz = pz + oz + w * tz + (x * ty - y * tx)
        if self._turned:  # the torso's own orientation in the jointed body
            bw, bx, by, bz = self._quat
            w, x, y, z = (w * bw - x * bx - y * by - z * bz, w * bx + x * bw + y * bz - z * by,
                          w * by - x * bz + y * bw + z * bx, w * bz + x * by - y * bx + z * bw)
        heading = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
        return cx, cy, cz, heading, 1 - 2 * (x * x + y * y)

    def position(self) -> tuple[float, float, float]:
        """The torso's centre in the world."""
        x, y, z, _, _ = self.pose()
        return x, y, z

    def heading(self) -> float:
        """The torso's heading (rad, from +x towards +y)."""
        return self.pose()[3]

    def uprightness(self) -> float:
        """The world z component of the torso's z axis (1 upright, < 0 upside down)."""
        return self.pose()[4]

    # -- ticks -----------------------------------------------------------------------------

    def move(self, direction: tuple[float, float], seconds: float = TICK_SECONDS,
             on_period: Callable[[], None] | None = None, heading: float | None = None,
             stride: float = 1.0) -> None:
        """Walk the world ``direction`` for one tick of ``seconds`` simulated seconds, holding
        ``heading`` (rad; None: the last target), and end standing in the neutral stance;
        ``stride`` (0..1) shortens the move's travel to that fraction (the same steps, slower).

        ``direction`` is normalised; (0, 0) steps in place, turning towards the heading (at
        most ``turn_rate`` per walking second: 62 degrees per default tick; it overshoots by
        about a tenth). The plan's travel is ``last_plan.distance`` (0.532 m per default
        tick); a free move (flat floor, nothing in the way) at the default gait and
        ``TICK_SECONDS`` travels 0.427 ± 0.009 m along the direction, 0.002 ± 0.008 m across
        it, and turns 0.01 ± 0.11 degrees, the torso's z axis at >= 0.99 of vertical (mean ±
        sd of 128 moves along the 4 axes and 4 diagonals from 4 start headings,
        scripts/probe_dog_gait.py). Into a wall it makes no progress and stays upright: the
        body judges progress from ``pose()``. Turning while walking bends the course towards
        the turn (a 45 degree turn: about 12 degrees off) unless ``params.course_lead`` (the
        default's) plans against it: then within 4 degrees.

        Raises:
            ValueError: ``seconds`` is not a whole number of control periods or is shorter than
                ``params.shortest_move()``; ``stride`` is outside [0, 1].
        """
        if not 0.0 <= stride <= 1.0:
            raise ValueError(f"stride must be in [0, 1], got {stride!r}")
        if heading is not None:
            self.heading_target = float(heading)
        target, now = self.heading_target, self.pose()[3]
        turn = round(wrap_angle(target - now) / TURN_QUANTUM) * TURN_QUANTUM
        start = target - turn  # the plan's start frame: the heading now, to TURN_QUANTUM / 2
        length = math.hypot(direction[0], direction[1])
        along = (0.0, 0.0)
        if length > 1e-9:
            c, s = math.cos(start), math.sin(start)
            ux, uy = direction[0] / length * stride, direction[1] / length * stride
            along = (c * ux + s * uy, -s * ux + c * uy)
        plan = self._plan(seconds, along, turn)
        self.last_plan = plan
        m, d, n, ctrl, servos = self.model, self.data, self.control_steps, self.data.ctrl, \
            self._servos
        gain = self.params.yaw_gain
        for row, planned, turning in zip(plan.ctrl, plan.path[:, 2].tolist(), plan.turning):
            lag = wrap_angle(planned - wrap_angle(self.pose()[3] - start))
            ctrl[servos] = row - (gain * lag) * turning
            mujoco.mj_step(m, d, n)
            if on_period is not None:
                on_period()

    def travel(self, seconds: float = TICK_SECONDS) -> float:
        """The planned torso travel (m) of a whole-stride move tick of ``seconds``."""
        return self._plan(seconds, (1.0, 0.0), 0.0).distance

    def _plan(self, seconds: float, along: tuple[float, float], turn: float) -> MovePlan:
        """``gait.plan_move``, cached: a body holding one heading asks for few distinct plans."""
        key = (seconds, along, turn)
        plan = self._plans.get(key)
        if plan is None:
            plan = plan_move(self.params, self.geometry, seconds, self.control_period, along,
                             turn)
            if len(self._plans) >= PLAN_CACHE:
                del self._plans[next(iter(self._plans))]
            self._plans[key] = plan
        return plan

    def rest(self, seconds: float = TICK_SECONDS, on_period: Callable[[], None] | None = None,
             heading: float | None = None) -> None:
        """Stand for ``seconds`` with all four feet down in the neutral stance (the servos hold
        the pose; the dog cannot turn standing: ``heading`` only sets the target the next move
        corrects towards). Moves the torso under 2 cm after a move (tests/bodies/dog)."""
        if heading is not None:
            self.heading_target = float(heading)
        periods = round(seconds / self.control_period)
        if periods < 1 or abs(periods * self.control_period - seconds) > 1e-9:
            raise ValueError(f"a rest of {seconds} s is not a whole number of "
                             f"{self.control_period} s periods")
        self.data.ctrl[self._servos] = self.stance
        if on_period is None:
            mujoco.mj_step(self.model, self.data, periods * self.control_steps)
            return
        for _ in range(periods):
            mujoco.mj_step(self.model, self.data, self.control_steps)
            on_period()
