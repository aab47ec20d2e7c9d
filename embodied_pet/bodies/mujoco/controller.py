"""The low-level drive controller: steers the pet along a commanded world direction.

:class:`Drive` runs it inside the tick, every ``control_substeps`` physics steps (the wheel-speed servo itself is
MuJoCo's velocity actuator, at the physics rate): yaw rate proportional to the heading error,
forward speed falling with the error's cosine to zero at ``turn_in_place`` (turn in place beyond).

Bumper reflex (``Drive`` holds its state across the control periods of a tick): the round
chassis turns freely on the spot, but the bumper's corners and the wheels reach further out. A
pet that drove its bumper against a wall can therefore not turn away without scraping along the
wall (it turns slowly, if at all, and stalls when it drives on). When the bumper touches something
while the heading error exceeds ``backoff_error`` (a turn away from what was hit), the pet first
reverses straight for ``backoff_time`` at ``backoff_speed``, then keeps backing off as it turns
until the turn is done, as a bump-and-turn robot does. Aligned with the commanded direction it
keeps pushing, so a blocked movement is still seen as blocked. The reflex knows the toy: a touch
while the ball's odor saturates the nose is the ball, which yields, so the pet turns with it
instead of backing away from what it plays with.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, NamedTuple, cast


@dataclass(frozen=True)
class ControllerConfig:
    """Drive controller gains and limits.

    Attributes:
        cruise_speed: forward speed when aligned, m/s.
        max_turn_rate: largest yaw-rate command, rad/s.
        heading_gain: yaw rate per radian of heading error, 1/s.
        turn_in_place: heading error (rad) beyond which the pet turns without driving.
        backoff_speed: reverse speed (m/s) while the bumper touches during a turn.
        backoff_error: heading error (rad) beyond which a touching bumper makes the pet back off.
        backoff_time: seconds the pet reverses straight when the reflex triggers, before turning.
        play_speed: forward speed when aligned on a tick that starts with the toy at the nose,
            m/s: the pet nudges the ball along instead of kicking it away.
    """

    cruise_speed: float = 0.5
    max_turn_rate: float = 3.0
    heading_gain: float = 4.0
    turn_in_place: float = math.radians(60.0)
    backoff_speed: float = 0.1
    backoff_error: float = math.radians(10.0)
    backoff_time: float = 0.3
    play_speed: float = 0.25

    def __post_init__(self) -> None:
        if min(self.cruise_speed, self.play_speed, self.max_turn_rate, self.heading_gain) <= 0:
            raise ValueError(
                f"mujoco.controller: cruise_speed ({self.cruise_speed}), play_speed "
                f"({self.play_speed}), max_turn_rate ({self.max_turn_rate}) and heading_gain "
                f"({self.heading_gain}) must be > 0")
        if not 0 < self.turn_in_place <= math.pi:
            raise ValueError(
                f"mujoco.controller.turn_in_place must be in (0, pi] rad, got {self.turn_in_place}")
        if self.backoff_speed < 0 or self.backoff_time < 0 or not 0 < self.backoff_error <= math.pi:
            raise ValueError(
                f"mujoco.controller: backoff_speed ({self.backoff_speed}) and backoff_time "
                f"({self.backoff_time}) must be >= 0 and "
                f"backoff_error ({self.backoff_error}) in (0, pi] rad")


_HALF_PI = math.pi / 2


def wrap(angle: float) -> float:
    """Angle wrapped to (-pi, pi]."""
    return math.atan2(math.sin(angle), math.cos(angle))


def drive_command(cfg: ControllerConfig, heading: float, target: float | None,
                  touching: bool = False, cruise: float | None = None) -> tuple[float, float]:
    """(forward speed, yaw rate) that turn ``heading`` towards ``target`` (None: stop).

    Args:
        cfg: gains and limits.
        heading: the chassis heading, rad.
        target: the commanded world direction, rad; None stops the drive.
        touching: whether the bumper touches something (the back-off reflex).
        cruise: the forward speed when aligned; ``cfg.cruise_speed`` when None.
    """
    if target is None:
        return 0.0, 0.0
    error = target - heading
    if error > math.pi:
        error -= 2.0 * math.pi
    elif error < -math.pi:
        error += 2.0 * math.pi
    turn = cfg.heading_gain * error
    limit = cfg.max_turn_rate
    turn = limit if turn > limit else max(turn, -limit)
    off = abs(error)
    if touching and off > cfg.backoff_error:
        return -cfg.backoff_speed, turn
    if off >= cfg.turn_in_place:
        return 0.0, turn
    speed = cfg.cruise_speed if cruise is None else cruise
    return speed * math.cos(off * _HALF_PI / cfg.turn_in_place), turn


class DriveResult(NamedTuple):
    """What one tick of driving did.

    Attributes:
        work: the motors' positive mechanical work, J.
        travel: the distance the wheel rims rolled (mean of both wheels), m.
        expected: (x, y) progress, m, the drive model predicts while aligned with the target.
        actual: (x, y) progress, m, the pet made over the same control periods.
        pressed: when the tick ends aligned with the bumper touching something, the (x, y)
            velocity the drive model predicts and the pet's actual (x, y) velocity, m/s: a pet
            that drove into a wall in the middle of the tick ends it stalled there; None
            otherwise.
    """

    work: float
    travel: float
    expected: tuple[float, float]
    actual: tuple[float, float]
    pressed: tuple[float, float, float, float] | None = None


class Drive:
    """Runs the controller on a MuJoCo model for one tick at a time, with the bumper reflex.

    It reads the state as plain floats from index ranges resolved by name once (the pet's free
    joint, the wheel joints, the ``forward`` and ``turn`` actuators, the ``bumper_touch`` sensor),
    and takes the physics step function from the caller, so this module imports no engine.

    The progress the drive should make is modelled as the commanded forward speed, reached at the
    drive's largest acceleration (traction force limit / mass) from the speed the tick starts
    with, along the heading. Expected and actual progress are summed over the control periods that
    start aligned with the target (within ``aligned`` rad): turning and backing off expect none.

    Args:
        cfg: gains and limits.
        model, data: the compiled MuJoCo model and its data.
        step: ``mujoco.mj_step``.
        substeps: physics steps per control period.
        periods: control periods per tick.
        aligned: heading error (rad) within which progress is expected.
        toy_at_nose: returns whether the toy's odor saturates the nose now (asked on a bump).
    """

    def __init__(self, cfg: ControllerConfig, model: Any, data: Any,
                 step: Callable[[Any, Any, int], None], substeps: int, periods: int,
                 aligned: float, toy_at_nose: Callable[[], bool]) -> None:
        m = model
        self.cfg, self.model, self.data, self.step = cfg, model, data, step
        self.substeps, self.periods, self.toy_at_nose = substeps, periods, toy_at_nose
        self.on_period: Callable[[], None] | None = None  # called after every control period
        self.dt = substeps * float(m.opt.timestep)
        root = m.joint("pet_root")
        self._q, self._v = int(m.jnt_qposadr[root.id]), int(m.jnt_dofadr[root.id])
        self._wheels = [int(m.jnt_dofadr[m.joint(n).id]) for n in ("left_wheel", "right_wheel")]
        self._rim = float(m.geom_size[m.geom("left_wheel").id][0]) / 2.0
        self._act = [int(m.actuator(n).id) for n in ("forward", "turn")]
        self._accel = float(m.actuator_forcerange[self._act[0], 1]
                            / m.body_subtreemass[m.body("pet").id])
        self._touch = int(m.sensor_adr[m.sensor("bumper_touch").id])
        self._cos_aligned = math.cos(aligned)
        self._cos_backoff = math.cos(cfg.backoff_error)
        self._reverse_periods = round(cfg.backoff_time / self.dt)
        # the state as memoryviews of doubles, made once as the indices are: an item is a
        # Python float, at a fraction of the cost of numpy's item access or tolist
        d = data
        self._views = (_doubles(d.qpos), _doubles(d.qvel), _doubles(d.ctrl),
                       _doubles(d.actuator_force), _doubles(d.actuator_velocity),
                       _doubles(d.sensordata))
        self.backing, self.reverse = False, 0

    def coast(self) -> None:
        """A tick without movement: the drive stopped, the physics stepped period by period
        (so a watcher sees every control period, and Ctrl-C answers within one)."""
        self.stop()
        for _ in range(self.periods):
            self.step(self.model, self.data, self.substeps)
            if self.on_period is not None:
                self.on_period()

    def stop(self) -> None:
        """Command zero speed and forget the reflex (a tick without movement follows)."""
        self.backing, self.reverse = False, 0
        ctrl = self.data.ctrl
        ctrl[self._act[0]] = ctrl[self._act[1]] = 0.0

    def run(self, target: float, gain: float = 1.0, playing: bool = False) -> DriveResult:
        """Drive towards the world direction ``target`` (rad) for one tick.

        Args:
            target: the commanded direction.
            gain: a factor on the forward speed (the drive noise).
            playing: the toy is at the nose: drive at ``play_speed``.
        """
        cfg, d, m, step, n = self.cfg, self.data, self.model, self.step, self.substeps
        qpos, qvel, ctrl, force, velocity, sensordata = self._views
        watcher = self.on_period
        q, touch, (wl, wr), (af, at) = self._q, self._touch, self._wheels, self._act
        aligned, backoff_cos = self._cos_aligned, self._cos_backoff
        ux, uy = math.cos(target), math.sin(target)
        cruise = cfg.play_speed if playing else cfg.cruise_speed
        backing, reverse = self.backing, self.reverse
        vx, vy = qvel[self._v], qvel[self._v + 1]
        yaw = heading_of(qpos[q + 3], qpos[q + 4], qpos[q + 5], qpos[q + 6])
        speed = vx * math.cos(yaw) + vy * math.sin(yaw)  # the drive model's forward speed
        dv = self._accel * self.dt
        work = rolled = ex = ey = mx = my = lx = ly = 0.0
        was_aligned = False
        for _ in range(self.periods):
            px, py = qpos[q], qpos[q + 1]
            if was_aligned:
                mx += px - lx
                my += py - ly
            yaw = heading_of(qpos[q + 3], qpos[q + 4], qpos[q + 5], qpos[q + 6])
            cos_yaw, sin_yaw = math.cos(yaw), math.sin(yaw)
            c = cos_yaw * ux + sin_yaw * uy
            if reverse:  # the reflex's first part: straight back, clear of what was hit
                reverse -= 1
                forward, turn = -cfg.backoff_speed, 0.0
            else:  # then back off while turning, until the turn is done
                bumped = c < backoff_cos and sensordata[touch] > 0.0 and not self.toy_at_nose()
                if bumped and not backing:
                    reverse = self._reverse_periods
                backing = c < backoff_cos and (backing or bumped)
                forward, turn = drive_command(cfg, yaw, target, backing, cruise)
            forward *= gain
            ctrl[af] = forward
            ctrl[at] = turn
            change = forward - speed
            speed += dv if change > dv else max(change, -dv)
            step(m, d, n)
            if watcher is not None:
                watcher()
            p0, p1 = force[af] * velocity[af], force[at] * velocity[at]  # the motors' power
            work += max(0.0, p0) + max(0.0, p1)
            rolled += abs(qvel[wl]) + abs(qvel[wr])
            was_aligned = c > aligned
            if was_aligned:
                ex += speed * cos_yaw
                ey += speed * sin_yaw
                lx, ly = px, py
        pressed = None
        if was_aligned:
            mx += qpos[q] - lx
            my += qpos[q + 1] - ly
            if sensordata[touch] > 0.0:
                vx, vy = qvel[self._v], qvel[self._v + 1]
                pressed = (speed * cos_yaw, speed * sin_yaw, vx, vy)
        self.backing, self.reverse = backing, reverse
        dt = self.dt
        return DriveResult(work * dt, rolled * self._rim * dt, (ex * dt, ey * dt), (mx, my),
                           pressed)


def _doubles(array: Any) -> memoryview[float]:
    """A float64 array's items as Python floats (read and written in place)."""
    view = memoryview(array)
    if view.format != "d" or view.ndim != 1:
        raise TypeError(f"controller: expected a 1-D float64 array of MjData, got format "
                        f"{view.format!r} with {view.ndim} dimensions")
    return cast("memoryview[float]", view)


def heading_of(w: float, x: float, y: float, z: float) -> float:
    """Heading (rad) of a unit quaternion's x axis projected on the floor."""
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
