"""The episode table of an env episode, row for row what ``embodied-pet run`` writes to episode.csv.

The task knows the body's columns (time, needs, pose, activity, the body's extras); the policy
that chose the actions knows the agent's (which process the arbiter chose, the step path). A
:class:`StructuralPolicy <embodied_pet.envs.policy.StructuralPolicy>` has both; any other
policy leaves every process inactive and the step path empty.
"""

from __future__ import annotations

import statistics
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import gymnasium

from embodied_pet.envs.gym import task_of
from embodied_pet.envs.task import PetTask
from embodied_pet.runner import episode_row
from embodied_pet.runner.table import EpisodeTable, columns


class EpisodeLog:
    """Builds one episode's table: call :meth:`record` after every env step (a log the caller
    keeps, not a run's recorder: it writes no file).

    Args:
        task: the environment's task (``env.unwrapped.task``, ``environment.task``), reset.
        policy: the policy that acts; its ``active_process`` and ``path`` are read if it has
            them.
    """

    def __init__(self, task: PetTask, policy: Any = None) -> None:
        if task.body is None:
            raise RuntimeError("EpisodeLog: reset the environment first")
        lib = task.library
        self.task, self.policy = task, policy
        self.needs = lib.needs
        self.processes = tuple(p.name for p in lib.processes)
        self.table = EpisodeTable(columns(self.needs, self.processes, task.body.extra_columns))

    def record(self) -> None:
        """Append the row of the tick that just passed (runner.step's row)."""
        task = self.task
        assert task.body is not None, "reset the environment first"
        agent = getattr(self.policy, "agent", None)  # the structural policy's: its process's
        served = (agent.served(task.body.activity, task.body.primitives, task.need)
                  if agent is not None else "")
        self.table.append(episode_row(
            task.tick - 1, task.body, task.need, self.needs,
            getattr(self.policy, "active_process", None), self.processes,
            served or task.activity, getattr(self.policy, "path", "")))

    def to_csv(self) -> str:
        """The table as episode.csv holds it."""
        return self.table.to_csv()


@dataclass(frozen=True)
class Played:
    """One episode of a pet env under a policy.

    Attributes:
        table: the episode table (episode.csv's rows).
        ret: the return, the undiscounted sum of the rewards.
        mean_drive: the drive averaged over the ticks.
        ended: why it ended (tick limit, battery empty, tipped over).
    """

    table: EpisodeTable
    ret: float
    mean_drive: float
    ended: str


def play(env: gymnasium.Env[Any, Any], policy: Callable[[Mapping[str, Any]], Any],
         seed: int) -> Played:
    """Run one episode of a Gymnasium pet env from ``reset(seed=seed)`` until it ends.

    ``policy`` maps an observation to an action; its ``reset()`` and ``close()`` are called
    before and after the episode when it has them (a StructuralPolicy does). The action space
    is seeded with ``seed`` too, so a policy that samples it is reproducible.
    """
    reset = getattr(policy, "reset", None)
    if reset is not None:
        reset()
    env.action_space.seed(seed)
    obs, _ = env.reset(seed=seed)
    recorder = EpisodeLog(task_of(env), policy)
    ret, drives, done = 0.0, [], False
    info: dict[str, Any] = {}
    while not done:
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        recorder.record()
        ret += float(reward)
        drives.append(info["drive"])
        done = terminated or truncated
    close = getattr(policy, "close", None)
    if close is not None:
        close()
    return Played(recorder.table, ret, statistics.fmean(drives), str(info.get("ended", "")))
