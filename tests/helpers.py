"""Helpers the tests share (fixtures live in conftest.py): the command line in a subprocess,
its one-line error, a movement-like step for the core's semantics, the MuJoCo pet in a room."""

from __future__ import annotations

import os
import subprocess
import sys
from typing import Any

from embodied_pet.core.conditions import ASSIGNED, Condition
from embodied_pet.core.outcomes import Result
from embodied_pet.core.steps import Step

OK = Result(1)


def cli(*args: str, env: dict[str, str] | None = None, **kw: Any) -> subprocess.CompletedProcess:
    """``embodied-pet ARGS`` in a subprocess (``env`` added to this one's), output captured."""
    return subprocess.run([sys.executable, "-m", "embodied_pet", *args], capture_output=True,
                          text=True, check=False, env={**os.environ, **(env or {})}, **kw)


def one_line(res: subprocess.CompletedProcess) -> str:
    """The one line a failed command printed on stderr (fails the test for more, or a
    traceback)."""
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in res.stderr, res.stderr
    return lines[0]


def mover(max_conflicts: int = 0) -> Step:
    """A movement-like step on the scripted body: emerging goal on s_dir, one motor primitive."""
    return Step("M", goal=Condition("s_dir", ASSIGNED), anticipations=(Condition("m_a", OK),),
                max_conflicts=max_conflicts)


def turn_towards_target(body: Any, moved: tuple[str, ...]) -> None:
    """A scripted body's ``on_tick``: a successful m_a turns its heading s_dir to the target
    s_vec."""
    if "m_a" in moved and body.last_result["m_a"] == OK:
        body.values["s_dir"] = body.values["s_vec"]


def pet_body(**settings: Any) -> Any:
    """The MuJoCo pet in the default room with its own start state (the pet at the centre, the
    ball at (0, 1)), seed 0; ``settings`` override MujocoSettings' fields."""
    from embodied_pet.bodies.mujoco.body import MujocoBody
    from embodied_pet.bodies.mujoco.settings import MujocoSettings

    return MujocoBody(MujocoSettings(start="room", **settings), seed=0)
