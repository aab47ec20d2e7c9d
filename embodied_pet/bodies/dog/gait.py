"""A trot for the dm_control quadruped, planned one tick at a time (plain numpy, no engine).

A move tick is planned in full before it runs: the torso's path in the frame it starts in (a
straight line at the commanded speed, with raised-cosine speed ramps, plus a heading change spread
along it), the diagonal pairs' swings on a phase clock that restarts at every tick (front-left and
back-right first), each foot's touchdown point on the floor, and from those every foot's position
in the torso frame at every control period. Stance feet stay where they touched down (so, in the
torso frame, they sweep at the torso's velocity and yaw rate); swing feet follow a cosine arc.
A foot's touchdown is centred on the stance that follows, except each foot's last one, which
lands where the foot will be at its neutral place once the torso stops: the tick ends with all
four feet down in the neutral stance, so every tick starts from the same stance.

Exact inverse kinematics turns foot positions into the 12 servo targets (per leg: yaw, lift,
extend), and a lead term (target + tau * rate) makes up for the servos' input filter. While feet
are aloft the stance feet are pushed down to make up for the servos' sag under the larger load.

The defaults are tuned for repeatable ticks (scripts/probe_dog_gait.py), not top speed: smaller
leads than the continuous trot's best (0.10 s yaw, 0.25 s lift/extend, which walks 0.56 m/s)
travel less per tick but vary a third as much.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

TICK_SECONDS = 1.5
"""The move tick the gait is measured and tuned at (scripts/probe_dog_gait.py): a move walks 4
steps (each diagonal pair twice), the last foot lands at 1.365 s and the dog stands still for the
rest. A free move travels 0.427 ± 0.009 m (1.0 s ticks: 0.141 ± 0.008 m; 0.5 s ticks, with a
0.42 s gait period: 0.078 ± 0.012 m)."""


LEGS = ("front_left", "front_right", "back_right", "back_left")
"""Leg order of every per-leg array: the order of the legs in dm_control's quadruped.xml."""

FIRST_PAIR = np.array([0, 2])
"""The diagonal pair (front-left, back-right) that swings first in every tick."""

SECOND_PAIR = np.array([1, 3])

_XY, _Z = np.array([0, 1]), np.array([2])


@dataclass(frozen=True)
class GaitParams:
    """The trot's parameters; every bad value raises one ValueError that names the field.

    Attributes:
        period: seconds of one trot cycle (each diagonal pair swings once).
        duty: fraction of the cycle a foot is down, in (0.5, 1): both pairs are down at once
            for ``(duty - 0.5) * period`` twice per cycle.
        lift: swing height of a foot, m.
        stance_height: height of the torso's centre above the floor, m.
        foot_radius: horizontal distance of a neutral foot from the torso's centre, m (along the
            hip's diagonal).
        speed: walking speed of a move, m/s.
        ramp: seconds of each raised-cosine speed ramp (start and stop of a move).
        settle: seconds, at least, of standing in the neutral stance at the end of a move tick.
        turn_rate: largest heading change per second of walking, rad/s.
        sag: load compensation, m: while feet are aloft, every stance foot's target is lowered
            by ``sag * (4 / feet down - 1)``, the extra sinking of its larger share of the load
            (standing on four, a leg's servos let the torso sink about 6 cm).
        yaw_gain: feedback on the torso's lag behind the planned heading: every foot turns about
            the torso's centre by this times the lag, the other way (so the torso turns on).
        lead_yaw: lead term of the yaw servos, s.
        lead_leg: lead term of the lift and extend servos, s.
        course_lead: a move that turns walks its direction turned the other way by this
            fraction of the turn: the servos' lag bends the torso's course towards the turn by
            about a quarter of it (a median 16 degrees for turns of 60-75 degrees over 753 moves
            of two episodes; 0.2 degrees with this lead).
    """

    period: float = 0.7
    duty: float = 0.55
    lift: float = 0.20
    stance_height: float = 0.60
    foot_radius: float = 0.82
    speed: float = 0.5
    ramp: float = 0.3
    settle: float = 0.1
    turn_rate: float = 0.8
    sag: float = 0.07
    yaw_gain: float = 3.0
    lead_yaw: float = 0.14
    lead_leg: float = 0.12
    course_lead: float = 0.25

    def __post_init__(self) -> None:
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            if not isinstance(value, (int, float)) or isinstance(value, bool) \
                    or not math.isfinite(value):
                raise ValueError(f"GaitParams.{field.name} must be a finite number, got {value!r}")
        positive = ("period", "lift", "stance_height", "foot_radius", "speed", "ramp")
        for name in positive:
            if getattr(self, name) <= 0:
                raise ValueError(f"GaitParams.{name} must be > 0, got {getattr(self, name)!r}")
        for name in ("settle", "sag", "turn_rate", "yaw_gain", "lead_yaw", "lead_leg",
                     "course_lead"):
            if getattr(self, name) < 0:
                raise ValueError(f"GaitParams.{name} must be >= 0, got {getattr(self, name)!r}")
        if not 0.5 < self.duty < 1.0:
            raise ValueError(f"GaitParams.duty must be in (0.5, 1), got {self.duty!r}")

    @property
    def swing(self) -> float:
        """Seconds a foot is in the air per step."""
        return (1.0 - self.duty) * self.period

    def steps_in(self, seconds: float) -> int:
        """The number of pair swings (steps) a move tick of ``seconds`` holds."""
        half = self.period / 2
        return math.floor((seconds - self.settle - self.swing) / half + 1e-9) + 1

    def walking_seconds(self, seconds: float) -> float:
        """The walking part of a move tick of ``seconds``: to its last touchdown."""
        return (self.steps_in(seconds) - 1) * self.period / 2 + self.swing

    def shortest_move(self) -> float:
        """The shortest move tick, s: two steps (one per pair) and the settle."""
        return self.period / 2 + self.swing + self.settle


@dataclass(frozen=True)
class LegGeometry:
    """The legs' kinematics in the torso frame, read from the model (``quadruped.leg_geometry``).

    Every leg has a hip (yaw then pitch hinge) at ``hip_xyz`` turned by ``hip_yaw`` about z; in
    the plane the yaw hinge sets, the thigh runs from the hip to the knee (``thigh``, (x, z)),
    the shin from the knee to the ankle (``shin``), and the foot, kept vertical by the equality
    constraint (pitch + knee + ankle = 0), from the ankle to the toe's centre (``foot``). The
    servos drive the yaw hinge and two fixed tendons, lift and extend, whose coefficients on
    (pitch, knee, ankle) are ``lift_coef`` and ``extend_coef``.
    """

    hip_xyz: np.ndarray  # (4, 3)
    hip_yaw: np.ndarray  # (4,)
    thigh: tuple[float, float]
    shin: tuple[float, float]
    foot: tuple[float, float]
    toe_radius: float
    lift_coef: tuple[float, float, float]
    extend_coef: tuple[float, float, float]


def neutral_feet(params: GaitParams, geom: LegGeometry) -> np.ndarray:
    """The neutral stance: (4, 3) toe centres in the torso frame, on the floor."""
    direction = geom.hip_xyz[:, :2] / np.linalg.norm(geom.hip_xyz[:, :2], axis=1, keepdims=True)
    z = np.full((4, 1), geom.toe_radius - params.stance_height)
    return np.hstack([direction * params.foot_radius, z])


def joint_angles(feet: np.ndarray, geom: LegGeometry) -> np.ndarray:
    """Exact inverse kinematics: toe centres (..., 4, 3) in the torso frame to the hinge angles
    (..., 4, 4): yaw, pitch, knee, ankle (ankle = -pitch - knee keeps the foot vertical).

    Out-of-reach targets are pulled onto the reachable shell (no NaN).
    """
    rel = feet - geom.hip_xyz
    cos_h, sin_h = np.cos(geom.hip_yaw), np.sin(geom.hip_yaw)
    lx = cos_h * rel[..., 0] + sin_h * rel[..., 1]
    ly = -sin_h * rel[..., 0] + cos_h * rel[..., 1]
    yaw = np.arctan2(ly, lx)
    ax = np.hypot(lx, ly) - geom.foot[0]  # the ankle in the leg's plane
    az = rel[..., 2] - geom.foot[1]
    l1, l2 = math.hypot(*geom.thigh), math.hypot(*geom.shin)
    reach = np.clip(np.hypot(ax, az), abs(l1 - l2) + 1e-6, l1 + l2 - 1e-6)
    down = np.arctan2(-az, ax)  # depression of the hip-to-ankle line
    # Angles are depressions below the leg's x axis: a pitch of p turns a segment's by +p.
    thigh_down = down - np.arccos((l1 * l1 + reach * reach - l2 * l2) / (2 * l1 * reach))
    kx, kz = l1 * np.cos(thigh_down), -l1 * np.sin(thigh_down)
    ux, uz = np.cos(down) * reach, -np.sin(down) * reach
    shin_down = np.arctan2(-(uz - kz), ux - kx)
    pitch = thigh_down - math.atan2(-geom.thigh[1], geom.thigh[0])
    knee = shin_down - math.atan2(-geom.shin[1], geom.shin[0]) - pitch
    return np.stack([yaw, pitch, knee, -pitch - knee], axis=-1)


def servo_targets(angles: np.ndarray, geom: LegGeometry) -> np.ndarray:
    """Hinge angles (..., 4, 4) to servo targets (..., 12): per leg yaw, lift, extend."""
    chain = angles[..., 1:]
    lift = chain @ np.asarray(geom.lift_coef)
    extend = chain @ np.asarray(geom.extend_coef)
    return np.stack([angles[..., 0], lift, extend], axis=-1).reshape(*angles.shape[:-2], 12)


def stance_targets(params: GaitParams, geom: LegGeometry) -> np.ndarray:
    """The 12 servo targets of the neutral stance (no lead: nothing moves)."""
    return servo_targets(joint_angles(neutral_feet(params, geom), geom), geom)


def lead_times(params: GaitParams) -> np.ndarray:
    """The lead term per servo (12,): ``lead_yaw`` for yaw, ``lead_leg`` for lift and extend."""
    return np.tile([params.lead_yaw, params.lead_leg, params.lead_leg], 4)


def _rotate(angle: np.ndarray | float, xy: np.ndarray) -> np.ndarray:
    """Rotates points ``xy`` (..., 2) by ``angle`` (broadcast against xy's leading axes)."""
    c, s = np.cos(angle), np.sin(angle)
    return np.stack([c * xy[..., 0] - s * xy[..., 1], s * xy[..., 0] + c * xy[..., 1]], axis=-1)


def _travel(t: np.ndarray, stop: float, ramp: float) -> np.ndarray:
    """Distance covered by time ``t`` at unit speed with raised-cosine ramps of ``ramp`` s at
    the start and before ``stop`` (shortened to ``stop / 2`` each when the walk is short)."""
    r = min(ramp, stop / 2)
    t = np.clip(t, 0.0, stop)

    def up(x: np.ndarray) -> np.ndarray:
        x = np.clip(x, 0.0, r)
        return 0.5 * (x - r / math.pi * np.sin(math.pi * x / r))

    return np.asarray(up(t) + np.clip(t - r, 0.0, stop - 2 * r) + (r / 2 - up(stop - t)))


@dataclass(frozen=True)
class MovePlan:
    """One move tick, planned.

    Attributes:
        ctrl: (periods, 12) servo inputs, one row per control period.
        feet: (periods, 4, 3) the toe centres' targets in the torso frame at the middle of
            every control period.
        aloft: (periods, 4) how far each foot is through its swing's lift (0: down).
        path: (periods, 3) the planned torso pose (x, y, yaw) in the start frame at the start of
            every control period.
        turning: (periods, 12) the servo targets' change per radian that every foot turns
            about the torso's centre: the walker's heading feedback turns the feet by it.
        steps: pair swings in the tick.
        walk_seconds: when the last foot touches down (all four down, torso stopped, after it).
        distance: the planned torso travel in the floor plane, m.
        turn: the planned heading change, rad.
    """

    ctrl: np.ndarray
    feet: np.ndarray
    aloft: np.ndarray
    path: np.ndarray
    turning: np.ndarray
    steps: int
    walk_seconds: float
    distance: float
    turn: float


def plan_move(params: GaitParams, geom: LegGeometry, seconds: float, period: float,
              direction: tuple[float, float], turn: float) -> MovePlan:
    """Plans a move tick of ``seconds`` at control ``period``: walk along ``direction`` (a unit or
    zero vector in the torso frame at the tick's start) and turn by ``turn`` rad on the way
    (clipped to ``turn_rate`` times the walking time), then stand in the neutral stance. The
    planned course is ``direction`` turned by ``-course_lead`` times the turn, so that the
    course the torso walks is ``direction``.

    Raises:
        ValueError: if ``seconds`` is shorter than ``params.shortest_move()`` or not a whole
            number of control periods.
    """
    periods = round(seconds / period)
    if periods < 1 or abs(periods * period - seconds) > 1e-9:
        raise ValueError(f"a move of {seconds} s is not a whole number of {period} s periods")
    if seconds < params.shortest_move() - 1e-9:
        raise ValueError(f"a move of {seconds} s is shorter than the gait's shortest move "
                         f"({params.shortest_move():.3f} s: two steps and the settle)")
    half, swing = params.period / 2, params.swing
    steps = params.steps_in(seconds)
    stop = params.walking_seconds(seconds)  # the last touchdown
    total = _travel(np.array(stop), stop, params.ramp).item()
    turn = float(np.clip(turn, -params.turn_rate * stop, params.turn_rate * stop))
    along = _rotate(-params.course_lead * turn, np.asarray(direction, dtype=float))

    def pose(at: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The planned torso (xy (..., 2), yaw (...)) in the start frame at times ``at``."""
        s = _travel(at, stop, params.ramp)
        return (params.speed * s)[..., None] * along, turn * s / total

    t = (np.arange(periods) + 0.5) * period
    xy, yaw = pose(t)
    neutral = neutral_feet(params, geom)
    feet = np.repeat(neutral[None], periods, axis=0)
    aloft = np.zeros((periods, 4))  # how far each foot is through its swing's lift, 0..1

    def in_torso(floor_xy: np.ndarray, mask: np.ndarray) -> np.ndarray:
        """Planted points (k, 2) seen from the torso at the masked times: (n, k, 2)."""
        return _rotate(-yaw[mask, None], floor_xy[None] - xy[mask, None])

    for pair, legs in enumerate((FIRST_PAIR, SECOND_PAIR)):
        planted = neutral[legs, :2].copy()  # on the floor, start frame
        down_since = 0.0
        for step in range(pair, steps, 2):
            lift_off, touch = step * half, step * half + swing
            stance = (t >= down_since) & (t < lift_off)
            feet[np.ix_(stance, legs, _XY)] = in_torso(planted, stance)
            if step + 2 < steps:  # centred on the next stance
                a, b = pose(np.array([touch, (step + 2) * half]))
                ahead = a.mean(axis=0) + _rotate(b.mean(), neutral[legs, :2])
            else:  # the neutral place once the torso has stopped
                a, b = pose(np.array(stop))
                ahead = a + _rotate(b, neutral[legs, :2])
            (xy0, xy1), (yaw0, yaw1) = pose(np.array([lift_off, touch]))
            start = _rotate(-yaw0, planted - xy0)
            end = _rotate(-yaw1, ahead - xy1)
            air = (t >= lift_off) & (t < touch)
            u = (t[air] - lift_off) / swing
            blend = (0.5 - 0.5 * np.cos(math.pi * u))[:, None, None]
            feet[np.ix_(air, legs, _XY)] = start + (end - start) * blend
            arc = 0.5 * (1 - np.cos(2 * math.pi * u))
            aloft[np.ix_(air, legs)] = arc[:, None]
            feet[np.ix_(air, legs, _Z)] += (params.lift * arc)[:, None, None]
            planted, down_since = ahead, touch
        stance = t >= down_since
        feet[np.ix_(stance, legs, _XY)] = in_torso(planted, stance)

    # the stance legs carry the lifted legs' share: push them down by the extra sag it causes
    extra = 4.0 / (4.0 - aloft.sum(axis=1)) - 1.0
    feet[..., 2] -= params.sag * extra[:, None] * (aloft == 0)
    small = 1e-3
    turned = feet.copy()
    turned[..., :2] = _rotate(small, feet[..., :2])
    targets, ahead = servo_targets(joint_angles(np.stack([feet, turned]), geom), geom)
    turning = (ahead - targets) / small
    rate = np.gradient(targets, period, axis=0) if periods > 1 else np.zeros_like(targets)
    ctrl = targets + lead_times(params) * rate
    start_xy, start_yaw = pose(t - period / 2)
    path = np.column_stack([start_xy, start_yaw])
    distance = params.speed * total * float(np.linalg.norm(along))
    return MovePlan(ctrl, feet, aloft, path, turning, steps, stop, distance, turn)
