"""The MuJoCo pet's watchdogs: after every tick, is the physics still sound and the pet still a pet?

Each check that fails is a :class:`Violation`: a MuJoCo warning or a non-finite state (fatal: the
run cannot go on), a body moving faster than ``max_speed`` or outside the room, the pet tipped over
(``upright`` below :data:`UPRIGHT_MIN`), the battery empty. The body reports each violation as it
begins (a ``watchdog`` trace event) and, by default (``mujoco.watchdog: stop``), stops the run
with a :class:`~embodied_pet.errors.SimulationError` naming the tick and the simulated time;
``report`` only reports. An empty battery is never a failure: the motors stop, as a real pet's.
"""

from __future__ import annotations

import math
from typing import Any

from embodied_pet.bodies.contract import Violation
from embodied_pet.errors import SimulationError

UPRIGHT_MIN = 0.5
"""The chassis axis's world z below which the pet has tipped over (1: upright, 0: on its side)."""
ROOM_SLACK = 0.02
"""m a body may sink into a wall or the floor before it counts as gone through."""
ROOM_TOP = 1.0
"""m above the floor: nothing in the room jumps higher."""
WATCHDOGS = ("stop", "report")


def inspect(body: Any) -> list[Violation]:
    """The checks that fail for ``body`` (a MujocoBody) now."""
    d, s, spec = body._d, body.settings, body.spec
    if any(body._warning_numbers.tolist()):
        return [Violation("warning", "physics", float(body._warning_numbers.sum()),
                          f"MuJoCo warning {', '.join(body.physics.warnings())} {_at(body)}; "
                          "the run stops rather than reset the state", fatal=True)]
    qpos, qvel = d.qpos.tolist(), d.qvel.tolist()
    if not math.isfinite(sum(qpos) + sum(qvel)):
        return [Violation("non_finite", "physics", math.nan,
                          f"non-finite physics state {_at(body)}", fatal=True)]
    out = []
    hx, hy = spec.size[0] / 2 + ROOM_SLACK, spec.size[1] / 2 + ROOM_SLACK
    for what, q, v in (("ball", body._ball_q, body._ball_v), ("pet", body._pet_q, body._pet_v)):
        speed = math.sqrt(qvel[v] ** 2 + qvel[v + 1] ** 2 + qvel[v + 2] ** 2)
        if speed > s.max_speed:
            out.append(Violation("speed", what, speed,
                                 f"the {what} moves at {speed:.2f} m/s (above max_speed "
                                 f"{s.max_speed:g} m/s) {_at(body)}"))
        x, y, z = qpos[q:q + 3]
        if not (abs(x) <= hx and abs(y) <= hy and -ROOM_SLACK <= z <= ROOM_TOP):
            out.append(Violation("left_room", what, max(abs(x), abs(y)),
                                 f"the {what} left the room: at ({x:.3f}, {y:.3f}, {z:.3f}) m "
                                 f"{_at(body)}; the room is {spec.size[0]:g} x {spec.size[1]:g} m"))
    upright = body.physics.upright()
    if upright < UPRIGHT_MIN:
        out.append(Violation("tipped_over", "pet", upright,
                             f"the pet tipped over (upright {upright:.2f}, below "
                             f"{UPRIGHT_MIN}) {_at(body)}", ends_episode=True))
    if body.battery.soc <= 0.0:
        out.append(Violation("battery_empty", "pet", 0.0,
                             f"the pet's battery is empty {_at(body)}: its motors stop",
                             stops=False))
    return out


def _at(body: Any) -> str:
    """When, for a violation's message (formatted only for a failing check)."""
    return f"at tick {body.tick_count} (sim time {body.time:.3f} s)"


def watch(body: Any, policy: str) -> None:
    """The watchdogs after a tick's physics: report each failure as it begins (a ``watchdog``
    event through ``body._report``); stop the run on a fatal one, or on any that stops under
    the ``stop`` policy. ``body.violations`` holds the failures after this tick."""
    failing = inspect(body)
    before = {(v.check, v.what) for v in body.violations}
    body.violations = failing
    for v in failing:
        if (v.check, v.what) not in before:
            body._report("watchdog", {"check": v.check, "what": v.what,
                                      "value": round(v.value, 6), "message": v.message})
        if v.fatal or (v.stops and policy == "stop"):
            raise SimulationError(v.message)
