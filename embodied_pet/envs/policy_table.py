"""A table of policies on the forage task: the structural agent, a random policy, any
Gymnasium-compatible policy, each on the same seeds of the same Gymnasium env (``embodied-pet
compare`` is something else: one library on two bodies, side by side in a video).

A policy is named ``structural``, ``random`` or ``module:attr``; ``attr`` is a factory called
with the env (a class, a function) that returns the policy: a callable ``obs -> action``, or an
object with Stable-Baselines3's ``predict(obs) -> (action, state)``. A policy with a
``reset()`` has it called at the start of every episode. Per episode: the return (undiscounted),
the mean drive, the share of ticks each need spent above its on-threshold, and how often each
consummatory activity began per 1000 ticks (``eating``: dock visits), all from the episode
table (:mod:`embodied_pet.metrics`).
"""

from __future__ import annotations

import importlib
import statistics
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import gymnasium

from embodied_pet import config as config_mod
from embodied_pet import metrics
from embodied_pet.envs import ENV_ID
from embodied_pet.envs.episode import play
from embodied_pet.envs.gym import task_of
from embodied_pet.envs.policy import StructuralPolicy
from embodied_pet.errors import ConfigError

Policy = Callable[[Mapping[str, Any]], Any]
BUILT_IN = ("structural", "random")


def policy_factory(name: str) -> Callable[[gymnasium.Env], Any]:
    """The factory a policy name stands for (see the module docstring).

    Raises:
        ConfigError: the module or attribute cannot be found, naming what was asked for.
    """
    if name == "structural":
        return lambda env: StructuralPolicy(config=task_of(env).config)
    if name == "random":
        return lambda env: (lambda obs: env.action_space.sample())
    module, _, attr = name.partition(":")
    if not attr:
        raise ConfigError(f"policy {name!r} must be one of {list(BUILT_IN)} or 'module:attr'")
    try:
        factory = getattr(importlib.import_module(module), attr)
    except (ImportError, AttributeError) as exc:
        raise ConfigError(f"policy {name!r} cannot be loaded: {exc}") from None
    return factory


def as_policy(made: Any) -> Policy:
    """A callable ``obs -> action`` from what a factory returned (itself, when callable)."""
    if callable(made):
        return made  # type: ignore[no-any-return]
    predict = getattr(made, "predict", None)
    if predict is not None:
        return lambda obs: predict(obs, deterministic=True)[0]
    raise ConfigError(f"a policy factory returned {made!r}: neither callable nor with "
                      "predict(obs)")


@dataclass
class PolicyEpisode:
    """What one policy achieved in one episode."""

    policy: str
    seed: int
    ticks: int
    ended: str
    ret: float
    mean_drive: float
    above: dict[str, float]  # need -> share of ticks above its on-threshold
    visits: dict[str, float]  # activity -> starts per 1000 ticks


def on_thresholds(cfg: Mapping[str, Any]) -> dict[str, float]:
    """Each need's on-threshold: where its process triggers (the arbiter's, as configured)."""
    return {p.need: p.on_above for p in config_mod.typed(cfg).policies}


def play_policies(policies: Sequence[str], body: str, seeds: Sequence[int], ticks: int,
                  room: str | None = None, config: Mapping[str, Any] | str | Path | None = None,
                  ) -> list[PolicyEpisode]:
    """Every policy on every seed, on one env; episodes in policy, then seed order."""
    env = gymnasium.make(ENV_ID, body=body, room=room, ticks=ticks, config=config)
    task = task_of(env)
    on = on_thresholds(task.config)
    activities = [p.activity for p in task.library.processes if p.activity]
    out = []
    for name in policies:
        policy = as_policy(policy_factory(name)(env))
        for seed in seeds:
            played = play(env, policy, seed)
            rows = metrics.read_rows(played.table.to_csv())
            out.append(PolicyEpisode(
                name, seed, len(rows), played.ended, played.ret, played.mean_drive,
                {n: metrics.share_above(rows, n, level) for n, level in on.items()},
                {a: metrics.visits_per_1000(rows, a) for a in activities}))
    env.close()
    return out


def table(episodes: Sequence[PolicyEpisode], thresholds: Mapping[str, float]) -> str:
    """The episodes as a text table, then each policy's mean over its seeds."""
    needs = list(thresholds)
    activities = list(episodes[0].visits) if episodes else []
    heads = ["policy", "seed", "ticks", "ended", "return", "mean drive",
             *(f"{n}>{thresholds[n]:g}" for n in needs),
             *("dock visits/1000" if a == "eating" else f"{a}/1000" for a in activities)]

    def cells(e: PolicyEpisode | None, rows: Sequence[PolicyEpisode]) -> list[str]:
        mean = statistics.fmean
        return [rows[0].policy, "mean" if e is None else str(e.seed),
                f"{mean(r.ticks for r in rows):.0f}", "" if e is None else e.ended,
                f"{mean(r.ret for r in rows):+.3f}",
                f"{mean(r.mean_drive for r in rows):.3f}",
                *(f"{100 * mean(r.above[n] for r in rows):.1f}%" for n in needs),
                *(f"{mean(r.visits[a] for r in rows):.1f}" for a in activities)]

    lines = [cells(e, [e]) for e in episodes]
    for name in dict.fromkeys(e.policy for e in episodes):
        lines.append(cells(None, [e for e in episodes if e.policy == name]))
    widths = [max(len(h), *(len(r[i]) for r in lines)) for i, h in enumerate(heads)]
    fmt = "  ".join(f"{{:<{w}}}" if i == 0 else f"{{:>{w}}}" for i, w in enumerate(widths))
    return "\n".join(fmt.format(*r) for r in (heads, *lines))
