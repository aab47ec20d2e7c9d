"""Named faults injected into a MuJoCo episode at a tick (``--fault NAME@TICK``), each a trace event.

=============  ===================================================================================
fault          what happens (at the start of the tick)
=============  ===================================================================================
``push``       a strong shove: the pet is thrown sideways at 1.5 m/s, spinning at 6 rad/s
``flip``       the pet is tipped onto its side (the watchdog stops the run: exit 3)
``nan``        a NaN in the pet's velocity (the watchdog stops the run: exit 3)
``dock_off``   the dock nearest the pet stops charging and its beacon (its odor) goes dark, for good
``ball_stuck`` the ball is pinned where it lies (its joint's damping makes it immovable), for good
``odor_noise`` a burst of sensor noise: every odor sample jitters by 0.05 (at least) for 20 ticks
``wheel_slip`` the wheels' friction drops to a twentieth for 40 ticks (on the contacts too); a
               legged body's ``foot_slip``: its feet's
=============  ===================================================================================
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from embodied_pet.errors import ConfigError

FAULTS = ("push", "flip", "nan", "dock_off", "ball_stuck", "odor_noise", "wheel_slip")
PUSH_SPEED, PUSH_SPIN = 1.5, 6.0  # m/s, rad/s
NOISE, NOISE_TICKS = 0.05, 20
SLIP, SLIP_TICKS = 0.05, 40
PIN = 1e3  # N s/m (N m s/rad): the stuck ball's joint damping (the pet pushes with <= 2 N)


def check_within(faults: Sequence[tuple[str, int]], ticks: int) -> None:
    """A fault must come within the run (a body kind's ``check``)."""
    late = [f"{name}@{tick}" for name, tick in faults if tick >= ticks]
    if late:
        raise ConfigError(f"fault {late[0]} comes after the run's last tick ({ticks - 1}): "
                          "give a tick below ticks")


class Faults:
    """The faults of an episode, applied to a MujocoBody at their ticks.

    Args:
        body: the body (its physics, docks, odor noise are changed).
        faults: (name, tick) pairs.
        slip, slip_geoms: the slip fault's name and the geoms whose friction drops.
        flip_height: where ``flip`` lays the body on its side (its frame's height, m).
    """

    def __init__(self, body: Any, faults: Sequence[tuple[str, int]], slip: str = "wheel_slip",
                 slip_geoms: Sequence[str] = ("left_wheel", "right_wheel"),
                 flip_height: float = 0.15) -> None:
        self.body = body
        self.slip, self.flip_height = slip, flip_height
        self.at: dict[int, list[str]] = {}
        for name, tick in faults:
            self.at.setdefault(int(tick), []).append("slip" if name == slip else name)
        m = body._m
        self._wheels = [m.geom(n).id for n in slip_geoms]
        # what a lasting fault changes, as it was before any fault: restored when the last ends
        self._original: dict[str, Any] = {
            "odor_noise": body.odor_noise,
            "slip": (m.geom_friction[self._wheels].copy(), m.geom_priority[self._wheels].copy())}
        self._until: dict[str, int] = {}  # lasting fault -> the tick it ends at

    def before(self, tick: int) -> list[dict[str, Any]]:
        """Apply the faults of ``tick`` (and end those whose time is up); their trace details.

        A lasting fault applied while it is on extends it; when it ends, what it changed is
        restored to its value before the first one."""
        for name, end in list(self._until.items()):
            if tick >= end:
                del self._until[name]
                getattr(self, f"_end_{name}")()
        return [{"fault": self.slip if name == "slip" else name,
                 "detail": getattr(self, f"_{name}")(tick)} for name in self.at.get(tick, [])]

    def _last(self, name: str, tick: int, ticks: int) -> None:
        self._until[name] = max(self._until.get(name, 0), tick + ticks)

    # -- the faults ---------------------------------------------------------------------------
    def _push(self, tick: int) -> str:
        b = self.body
        v = b._pet_v
        heading = b.physics.pet_pose()[2]
        qvel = b._d.qvel
        qvel[v] += -math.sin(heading) * PUSH_SPEED
        qvel[v + 1] += math.cos(heading) * PUSH_SPEED
        qvel[v + 5] += PUSH_SPIN
        return f"shoved sideways at {PUSH_SPEED} m/s, spinning at {PUSH_SPIN} rad/s"

    def _flip(self, tick: int) -> str:
        b = self.body
        x, y, heading = b.physics.pet_pose()
        q = b._pet_q
        half = heading / 2  # the heading, then 90 degrees about the pet's forward axis
        c, s, r = math.cos(half), math.sin(half), math.sqrt(0.5)
        b._d.qpos[q:q + 7] = (x, y, self.flip_height, c * r, c * r, s * r, s * r)
        b._d.qvel[b._pet_v:b._pet_v + 6] = 0.0
        return "tipped onto its side"

    def _nan(self, tick: int) -> str:
        self.body._d.qvel[self.body._pet_v] = math.nan
        return "a NaN in the pet's x velocity"

    def _dock_off(self, tick: int) -> str:
        b = self.body
        x, y, _ = b.physics.pet_pose()
        if not b._docks:
            return "no dock left to turn off"
        i = min(range(len(b._docks)), key=lambda k: math.dist(b._docks[k], (x, y)))
        dock = b._docks.pop(i)
        if b._dock_routes:
            b._dock_routes.pop(i)
        return f"the dock at ({dock[0]:g}, {dock[1]:g}) stops charging and its odor goes dark"

    def _ball_stuck(self, tick: int) -> str:
        b = self.body
        v = b._ball_v
        b._m.dof_damping[v:v + 6] = PIN  # integrated implicitly (implicitfast): stable
        b._d.qvel[v:v + 6] = 0.0
        return "the ball is pinned where it lies"

    def _odor_noise(self, tick: int) -> str:
        noise = max(self._original["odor_noise"], NOISE)
        self.body.odor_noise = noise
        self._last("odor_noise", tick, NOISE_TICKS)
        return f"odor samples jitter by {noise:g} for {NOISE_TICKS} ticks"

    def _end_odor_noise(self) -> None:
        self.body.odor_noise = self._original["odor_noise"]

    def _slip(self, tick: int) -> str:
        m, wheels = self.body._m, self._wheels
        m.geom_friction[wheels] = self._original["slip"][0] * SLIP
        # a contact takes the larger friction of two geoms of equal priority (the floor's):
        # the slipping geoms outrank the floor while they slip, so their own friction holds
        m.geom_priority[wheels] = int(m.geom_priority.max()) + 1
        self._last("slip", tick, SLIP_TICKS)
        what = "wheels'" if self.slip == "wheel_slip" else "feet's"
        return f"the {what} friction drops to {SLIP:g} of itself for {SLIP_TICKS} ticks"

    def _end_slip(self) -> None:
        m, (friction, priority) = self.body._m, self._original["slip"]
        m.geom_friction[self._wheels] = friction
        m.geom_priority[self._wheels] = priority
