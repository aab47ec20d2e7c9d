"""The structural agent as a policy: observations in, the movement its motor primitives initiate out.

:class:`StructuralPolicy` runs an unchanged :class:`~embodied_pet.core.agent.Agent` (the step
library's processes, the arbiter, the executor) over an :class:`ObservedBody`, a body whose
sensor primitives return the latest observation's outcomes, whose motor primitives record the
movement, and whose tick does nothing: the environment ticks the real body. One call is one
agent tick, in the runner's order: the arbiter reads the needs observed after the previous
tick, the steps read the primitives' outcomes observed then (a motor primitive's Result is read
on the call after the tick that executed its movement), and the movement they initiate is the
action. Derived needs are the environment's (they are in the observation), so the same
``episode.csv`` comes out as from ``embodied-pet run`` for the same body, room and seed.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from embodied_pet import config as config_mod
from embodied_pet import runner
from embodied_pet.core.agent import Agent
from embodied_pet.core.library import StepLibrary
from embodied_pet.core.outcomes import Outcome
from embodied_pet.core.primitives import Primitive, PrimitiveSpec
from embodied_pet.core.trace import Trace
from embodied_pet.envs.interface import ACTION_OF, decode, decode_level
from embodied_pet.envs.task import task_config
from embodied_pet.skills.movement import PRIMITIVE_AXES


class ObservedBody:
    """A body that an environment embodies: the agent reads observations and writes actions.

    Args:
        specs: the step library's primitives (motor ones must be movement axes, p3..p6).

    Raises:
        ValueError: a motor primitive that is no movement of the action space.
    """

    def __init__(self, specs: Mapping[str, PrimitiveSpec]) -> None:
        odd = sorted(s for s, spec in specs.items() if spec.motor and s not in PRIMITIVE_AXES)
        if odd:
            raise ValueError(f"motor primitives {odd} are not movements of the action space "
                             f"(motor primitives: {sorted(PRIMITIVE_AXES)})")
        self.specs = dict(specs)
        self.outcomes: dict[str, Outcome] = {}
        self.levels: dict[str, float] = {}
        self.movement = [0, 0]
        self.initiated: list[str] = []
        self.primitives: Mapping[str, Primitive] = {
            s: Primitive(spec, functools.partial(self.outcomes.__getitem__, s),
                         functools.partial(self._initiate, s) if spec.motor else None)
            for s, spec in specs.items()}

    def observe(self, observation: Mapping[str, Any], needs: tuple[str, ...]) -> None:
        """Take the outcomes and need levels of an observation as the sensory memory.

        Raises:
            KeyError: the observation lacks a primitive or a need the agent uses.
        """
        try:
            for s, spec in self.specs.items():
                self.outcomes[s] = decode(spec.outcome, observation[s])
            for n in needs:
                self.levels[n] = decode_level(observation[n])
        except KeyError as err:
            raise KeyError(f"the observation has no {err.args[0]!r}; it has {sorted(observation)}"
                           " (give the policy the environment's step library)") from None
        self.movement = [0, 0]
        self.initiated.clear()

    def action(self) -> int:
        """The action index of the movement initiated since the last observation."""
        return ACTION_OF[(self.movement[0], self.movement[1])]

    # -- the Body protocol ------------------------------------------------------------------
    def need(self, name: str) -> float:
        return self.levels[name]

    def tick(self) -> None:
        """Nothing: the environment ticks the real body."""

    def _initiate(self, symbol: str) -> None:
        ax, ay = PRIMITIVE_AXES[symbol]
        for i, sign in ((0, ax), (1, ay)):
            if sign and self.movement[i] == -sign:
                raise ValueError(f"{symbol} and {self.initiated} initiated in one tick: opposite "
                                 "movements are no action of the action space")
            if sign:
                self.movement[i] = sign
        self.initiated.append(symbol)


class StructuralPolicy:
    """The paper's agent (a step library's processes under the arbiter) as a policy.

    Call it with each observation; it returns the action (an int in 0..8). Call :meth:`reset`
    when a new episode starts (the first call does it) and :meth:`close` when the last one ends
    (it ends the running steps in the trace, as a run does).

    Args:
        library: the step library (``module:attr`` or a file path); default: the config's, else
            the paper's pet.
        config: the run configuration's fields (a mapping or a JSON file's path): the arbiter's
            thresholds, the heading tolerance, ``trace``; give the environment's.
        trace: record the trace events (:attr:`trace`), as ``embodied-pet run`` does.
    """

    def __init__(self, library: str | None = None,
                 config: Mapping[str, Any] | str | Path | None = None, *, trace: bool = True) -> None:
        self.config = task_config(config, library=library)
        self.library: StepLibrary = config_mod.library(self.config)
        self.record_trace = trace
        self.agent: Agent | None = None
        self.body: ObservedBody | None = None
        self.trace = Trace(enabled=False)
        self._open = False  # an episode is running: the agent has not been closed

    def reset(self) -> None:
        """Start a new episode: a fresh agent (the previous one is closed)."""
        self.close()
        cfg = self.config
        self.body = ObservedBody(self.library.primitives)
        self.trace = runner.make_trace(cfg, self.record_trace)
        self.agent = runner.make_agent(cfg, self.library, self.body, self.trace, derived=False)
        self._open = True

    def __call__(self, observation: Mapping[str, Any]) -> int:
        """One agent tick on ``observation``; returns the movement it initiated."""
        if not self._open:
            self.reset()
        agent, body = self.agent, self.body
        assert agent is not None and body is not None
        body.observe(observation, self.library.needs)
        agent.tick()
        return body.action()

    def close(self) -> None:
        """End the episode: the running steps end as ``episode_end`` (idempotent); the next
        call starts a new one."""
        if self._open and self.agent is not None:
            self.agent.close()
        self._open = False

    @property
    def active_process(self) -> str | None:
        """The process the arbiter chose in the last tick, or None."""
        return self.agent.arbiter.active_process if self.agent is not None else None

    @property
    def path(self) -> str:
        """The step path that acted in the last tick (``hunger/S0/S1/S2/S3:p3+p5``)."""
        return self.agent.path if self.agent is not None else ""
