"""Process-path discovery: from a step pool and its needs alone, build each need's process path.

Two moves, as the paper describes the process path as a learnt skill:

1. **Chain backwards through the causal links.** A pool step whose goal source is another step's
   anticipation source becomes that step's child (the executor then realises the anticipation by
   running the child: ``S1``'s ``p2 is 1`` runs ``S2``, whose goal is ``p2 is 1``); a link that
   would close a cycle is left out. These are the *structural* links; the exploration's own
   traces then say how consistently each held (:func:`link_evidence`).
2. **Explore where memory knows no step that produces the need's goal.** No pool step has a goal
   on a need, so each need's process step is a candidate to try (:func:`candidates`): *via* a
   linked pool step (the need's goal, anticipating that step's goal: ``hunger is 0`` via ``S1``,
   ``p1 is 0.5``) or *following* a direction sensor through the step with the emerging goal on
   the heading (``p9 is ANYTHING``, ``p8 is matches(p9)`` through ``S3``). Each exploration
   round runs one episode per candidate on every body, the needs' candidates rotated so that over
   as many rounds as candidates every pair meets once, all on the round's seed; the need's change
   is recorded as its process's efficiency (the share of its active time spent eating, playing).
   A need keeps the candidate whose worst body's mean efficiency is highest: what works
   consistently, on every body.

The budget is stated up front: ``rounds`` x candidates episodes per body. The learned library is
a module (``learned.py``) that ``--library`` loads and ``explain`` prints; it rebuilds the same
step objects from the recorded choices (:func:`build_library`), so it re-runs to the very
episodes the exploration ran.
"""

from __future__ import annotations

import json
import math
import shutil
import statistics
import tempfile
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, NamedTuple

from embodied_pet import config, plugins
from embodied_pet.bodies import registry
from embodied_pet.core.conditions import ANYTHING, ASSIGNED, Condition, Matches
from embodied_pet.core.library import ProcessSpec, StepLibrary
from embodied_pet.core.pool import StepPool
from embodied_pet.core.steps import Step
from embodied_pet.errors import ConfigError
from embodied_pet.validate.backends import run_jobs
from embodied_pet.validate.jobs import Job, job_config

EXPLORATION_SEED = 1000
"""The first exploration seed (round r runs seed + r): far from the seeds a user validates on."""
MAX_EPISODES_PER_BODY = 50
"""The most exploration episodes a discovery may spend on one body."""


class Candidate(NamedTuple):
    """A need's process step to try.

    Attributes:
        kind: ``step`` (a pool step whose goal is on the need: itself), ``via`` (anticipate a
            pool step's goal, realised by that step) or ``follow`` (a direction sensor, through
            the pool step with the emerging goal on the heading).
        target: the pool step (``step``, ``via``) or the sensor (``follow``).
        through: ``follow``'s movement step; empty for ``via``.
    """

    kind: str
    target: str
    through: str = ""

    def describe(self) -> str:
        if self.kind == "step":
            return f"{self.target} itself"
        return (f"via {self.target}" if self.kind == "via"
                else f"follow {self.target} through {self.through}")


def load_pool(name: str) -> StepPool:
    """The :class:`StepPool` that ``name`` (``module:attr``, ``file.py:attr``) points to."""
    return plugins.load(name, "pool", StepPool, "POOL")


def closure(starts: Iterable[str], edges: Mapping[str, Iterable[str]]) -> set[str]:
    """``starts`` and every name reachable from them along ``edges``."""
    todo, seen = list(starts), set()
    while todo:
        name = todo.pop()
        if name not in seen:
            seen.add(name)
            todo.extend(edges.get(name, ()))
    return seen


def realises(child: Step, anticipation: Condition) -> bool:
    """The executor can run ``child`` for ``anticipation``: the same source, and the child's
    goal is assigned from it or is the very value it expects (S2's p2 is 1 cannot realise an
    anticipation that the smell falls)."""
    goal = child.goal
    return goal.source == anticipation.source and (
        goal.expected is ASSIGNED or goal.expected == anticipation.expected)


def links(pool: StepPool) -> dict[str, tuple[str, ...]]:
    """Parent step -> its children, by goal source (in pool order; a cycle's closing link out)."""
    goal_of = {s.name: s.goal.source for s in pool.steps}
    out: dict[str, list[str]] = {s.name: [] for s in pool.steps}

    def reaches(start: str, target: str) -> bool:
        return target in closure([start], out)

    for step in pool.steps:
        for anticipation in step.anticipations:
            for other in pool.steps:
                if (other is not step and realises(other, anticipation)
                        and other.name not in out[step.name]
                        and not any(goal_of[c] == anticipation.source for c in out[step.name])
                        and not reaches(other.name, step.name)):
                    out[step.name].append(other.name)
    return {k: tuple(v) for k, v in out.items()}


def linked_steps(pool: StepPool) -> dict[str, Step]:
    """The pool's steps rebuilt with their children (a step without children is the pool's own
    object, so a custom step such as the movement step S3 keeps its class)."""
    children = links(pool)
    by_name = {s.name: s for s in pool.steps}
    built: dict[str, Step] = {}

    def build(name: str) -> Step:
        if name not in built:
            step, kids = by_name[name], [build(c) for c in children[name]]
            try:
                built[name] = step.with_children(kids) if kids else step
            except TypeError as exc:
                raise ConfigError(f"pool {pool.name}: {exc}; discovery cannot link it") from None
        return built[name]

    return {s.name: build(s.name) for s in pool.steps}


def candidates(pool: StepPool, need: str) -> list[Candidate]:
    """Every process step to try for ``need``: a pool step whose goal is on the need itself
    (``step``), then via each pool step with a definite goal on a primitive, then following
    each direction sensor through each step whose goal on a Vector is assigned."""
    needs = {g.need for g in pool.needs}
    out = [Candidate("step", s.name) for s in pool.steps if s.goal.source == need]
    out += [Candidate("via", s.name) for s in pool.steps
            if s.goal.expected is not ASSIGNED and s.goal.source not in needs]
    for mover in pool.steps:
        heading = pool.primitives.get(mover.goal.source)
        if mover.goal.expected is not ASSIGNED or heading is None or heading.outcome != "Vector":
            continue
        out += [Candidate("follow", symbol, mover.name)
                for symbol, spec in pool.primitives.items()
                if spec.outcome == "Vector" and not spec.motor and symbol != mover.goal.source]
    return out


def root_step(pool: StepPool, need: str, candidate: Candidate, name: str,
              steps: Mapping[str, Step]) -> Step:
    """The need's process step for ``candidate``."""
    goal = Condition(need, 0.0)
    if candidate.kind == "step":
        return steps[candidate.target]
    if candidate.kind == "via":
        child = steps[candidate.target]
        return Step(name, goal, (child.goal,), children=(child,),
                    max_conflicts=pool.root_max_conflicts,
                    description=f"learned: bring {need} to 0 via {child.name} "
                                f"({child.goal.describe()})")
    mover = steps[candidate.through]
    sensor = pool.primitives[candidate.target]
    return Step(name, goal, (Condition(candidate.target, ANYTHING),
                             Condition(mover.goal.source, Matches(candidate.target))),
                children=(mover,), max_conflicts=pool.root_max_conflicts,
                description=f"learned: bring {need} to 0 following {candidate.target} "
                            f"({sensor.experience}) through {mover.name}")


def build_library(pool_name: str, chosen: Mapping[str, Sequence[str]],
                  name: str = "learned", description: str = "") -> StepLibrary:
    """The library of a pool and a candidate per need (``{"hunger": ("via", "S1")}``): what a
    learned module calls, and each exploration episode's library."""
    pool = load_pool(pool_name)
    steps = linked_steps(pool)
    processes = []
    for i, goal in enumerate(pool.needs):
        options = candidates(pool, goal.need)
        if goal.need not in chosen:
            raise ConfigError(f"learned library {name}: no process step for need {goal.need!r}")
        try:
            candidate = Candidate(*chosen[goal.need])
        except TypeError:
            candidate = None
        if candidate not in options:
            raise ConfigError(f"learned library {name}: {chosen[goal.need]!r} for {goal.need} is "
                              f"not a candidate of pool {pool.name}; one of "
                              f"{[tuple(c) for c in options]}")
        root = root_step(pool, goal.need, candidate, f"L{i}", steps)  # type: ignore[arg-type]
        processes.append(ProcessSpec(goal.process_name, goal.need, (root,), goal.activity,
                                     goal.served_by))
    return StepLibrary(name=name, primitives=pool.primitives, processes=tuple(processes),
                       policies=pool.policies, derived_needs=pool.derived_needs,
                       description=description or f"learned from {pool.name}")


@dataclass
class Trial:
    """One exploration episode: its stage, body, seed, the candidate per need, what came of it.

    ``efficiency`` holds, per need, its process's efficiency, or None where the process never
    ran (another need's candidate kept it from triggering: no evidence either way).
    """

    stage: str
    body: str
    seed: int
    chosen: dict[str, Candidate]
    efficiency: dict[str, float | None] = field(default_factory=dict)
    anticipations: list[dict[str, Any]] = field(default_factory=list)
    error: str = ""


@dataclass
class Discovery:
    """What an exploration found.

    Attributes:
        pool: the pool's name; bodies: the bodies explored on; ticks: per episode.
        candidates: the candidates tried, per need.
        links: parent -> children.
        trials: every exploration episode, in order.
        chosen: the candidate kept per need.
        scores: per need and candidate, per body, the mean efficiency of the deciding stage
            (None: no evidence).
        events: the choices with their evidence (``discovery.jsonl``).
    """

    pool: str
    bodies: list[str]
    ticks: int
    candidates: dict[str, list[Candidate]]
    links: dict[str, tuple[str, ...]]
    trials: list[Trial]
    chosen: dict[str, Candidate]
    scores: dict[str, dict[Candidate, dict[str, float | None]]]
    events: list[dict[str, Any]]

    def episodes_per_body(self) -> int:
        return len(self.trials) // max(1, len(self.bodies))

    def library(self) -> StepLibrary:
        return build_library(self.pool, {n: tuple(c) for n, c in self.chosen.items()})


def options_of(pool: StepPool) -> dict[str, list[Candidate]]:
    """Each need's candidates (:func:`candidates`)."""
    return {g.need: candidates(pool, g.need) for g in pool.needs}


def budget(pool: StepPool, rounds: int, confirm: int) -> int:
    """The most exploration episodes per body: ``rounds`` rotation rounds (each as many
    episodes as the need with the most candidates has), then up to every candidate of every
    need on ``confirm`` seeds."""
    counts = [len(c) for c in options_of(pool).values()]
    return rounds * max(counts) + sum(counts) * confirm


def check_budget(pool: StepPool, rounds: int, confirm: int) -> None:
    """Raises ConfigError for a need without candidates, or a stated budget that is empty or
    above :data:`MAX_EPISODES_PER_BODY`."""
    for need, options in options_of(pool).items():
        if not options:
            raise ConfigError(f"pool {pool.name}: no candidate process step for {need} (no step "
                              f"with a goal on {need}, none with a definite goal on a primitive, "
                              "and no movement step with an assigned heading goal)")
    if rounds < 1:
        raise ConfigError(f"--rounds must be at least 1 (each round runs every candidate once), "
                          f"got {rounds}")
    if confirm < 0:
        raise ConfigError(f"--confirm must be 0 or more seeds, got {confirm}")
    most = budget(pool, rounds, confirm)
    if most > MAX_EPISODES_PER_BODY:
        counts = [len(c) for c in options_of(pool).values()]
        n = max(counts)
        fits = (MAX_EPISODES_PER_BODY - min(rounds, n) * n) // sum(counts)
        hint = (f"e.g. --rounds {min(rounds, n)} --confirm {fits}" if fits >= 0 else
                f"a round of the pool's {n} candidates is {n} episodes: give it fewer steps")
        raise ConfigError(
            f"--rounds {rounds} and --confirm {confirm} give up to {most} exploration episodes "
            f"per body ({n} a round, {sum(counts)} candidates of {len(counts)} needs), above "
            f"the {MAX_EPISODES_PER_BODY} allowed; {hint}")


def rotation(pool: StepPool, bodies: Sequence[str], rounds: int, seed: int) -> list[Trial]:
    """The first stage, bodies outermost: episode i of round r gives need k its candidate
    i + r*k (mod its count), on seed ``seed + r``. With two needs of n candidates each, over n
    rounds each candidate of one meets each of the other's once."""
    options = options_of(pool)
    n = max(len(c) for c in options.values())
    return [Trial("rotation", body, seed + r,
                  {g.need: options[g.need][(i + r * k) % len(options[g.need])]
                   for k, g in enumerate(pool.needs)})
            for body in bodies for r in range(rounds) for i in range(n)]


def explore(pool_name: str, bodies: Sequence[str], rounds: int = 4, confirm: int = 3,
            ticks: int = 2000, seed: int = EXPLORATION_SEED, workers: int | None = None,
            progress: Callable[[int, int], None] | None = None) -> Discovery:
    """Run the exploration and choose each need's process step (deterministic per seed).

    First the rotation (:func:`rotation`): which candidates serve each need at all, and each
    need's best. A need's process runs only when the others let it (a play step that keeps the
    pet at the food keeps hunger from ever rising), so an episode whose process never ran is no
    evidence, and a need served by several candidates has them compared again: each on
    ``confirm`` fresh seeds with every other need at its best so far. A need with one
    candidate that served it keeps that one.

    Args:
        pool_name: the pool (``module:attr`` or ``file.py:attr``).
        bodies: the bodies to explore on (registered names or plug-ins).
        rounds: rotation rounds; each runs one episode per candidate on every body.
        confirm: seeds per contender in the second stage.
        ticks: ticks per episode.
        seed: the rotation's round r runs seed + r; the second stage the seeds after.
        workers: parallel episodes (default: the cores).
        progress: ``progress(done, total)`` after each episode (total: the stated budget).
    """
    pool = load_pool(pool_name)
    check_budget(pool, rounds, confirm)
    bodies = list(dict.fromkeys(bodies))  # a body named twice is explored once
    options = options_of(pool)
    total = [budget(pool, rounds, confirm) * len(bodies)]  # exact once the rotation is done
    done = [0]

    def note(_result: dict[str, Any]) -> None:
        done[0] += 1
        if progress is not None:
            progress(done[0], total[0])

    trials = _run(pool_name, pool, rotation(pool, bodies, rounds, seed), ticks, workers, note)
    events: list[dict[str, Any]] = []
    first = {g.need: _scores(trials, g.need, options[g.need], bodies) for g in pool.needs}
    best = {need: _best(table, options[need]) for need, table in first.items()}
    scores: dict[str, dict[Candidate, dict[str, float | None]]] = dict(first)
    confirming: list[Trial] = []
    seeds = [seed + rounds + j for j in range(confirm)]
    compared = {g.need: [c for c in options[g.need] if _served(first[g.need][c])]
                for g in pool.needs}
    compared = {n: cs for n, cs in compared.items() if len(cs) > 1 and seeds}
    total[0] = len(trials) + sum(len(cs) for cs in compared.values()) * len(seeds) * len(bodies)
    ran: dict[tuple[str, int, str], Trial] = {}  # a confirming episode is run once
    for goal in pool.needs:
        contenders = compared.get(goal.need, [])
        if not contenders:
            continue
        plan = [Trial("confirm", body, s, {**best, goal.need: c})
                for body in bodies for c in contenders for s in seeds]
        fresh = [t for t in plan if _key(t) not in ran]
        for t in _run(pool_name, pool, fresh, ticks, workers, note):
            ran[_key(t)] = t
        confirming += fresh
        scores[goal.need] = _scores([ran[_key(t)] for t in plan], goal.need, contenders, bodies)
        best[goal.need] = _best(scores[goal.need], contenders)
    if progress is not None:
        progress(done[0], done[0])  # episodes a second need reused are not run again
    for goal in pool.needs:
        worst = _worst(scores[goal.need][best[goal.need]])
        if worst <= 0:
            raise ConfigError(
                f"learn: no candidate served {goal.need} on every body ({', '.join(bodies)}) in "
                f"{len(trials) // len(bodies)} rotation episodes per body (the best, "
                f"{best[goal.need].describe()}: {_show(scores[goal.need][best[goal.need]])}); "
                f"give pool {pool.name} a step whose goal leads to {goal.need}'s activity, or "
                "explore longer episodes (--ticks)")
    for goal in pool.needs:
        events += _choice_events(goal.need, scores[goal.need], best[goal.need], first[goal.need],
                                 trials + confirming)
    trials += confirming
    children = links(pool)
    link_events = [{"kind": "link", "parent": parent, "child": kid,
                    **link_evidence(pool, parent, kid, trials)}
                   for parent, kids in children.items() for kid in kids]
    return Discovery(pool_name, list(bodies), ticks, options, children, trials, best, scores,
                     link_events + events)


def _run(pool_name: str, pool: StepPool, trials: list[Trial], ticks: int,
         workers: int | None, note: Callable[[dict[str, Any]], None]) -> list[Trial]:
    """Run the trials' episodes (their libraries written to a scratch module the workers
    import) and fill in what came of each."""
    scratch = Path(tempfile.mkdtemp(prefix="embodied-pet-explore-"))
    try:
        module = scratch / "candidates.py"
        module.write_text(_candidates_module(pool_name, trials))
        results = run_jobs(_jobs(trials, module, ticks), workers=workers, progress=note)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    for trial, result in zip(trials, results, strict=True):
        if "error" in result:
            trial.error = result["error"]
            continue
        row = result["episode"]  # its metrics are named by process
        trial.efficiency = {g.need: _number(row.get(f"{g.process_name}.efficiency"))
                            for g in pool.needs}
        trial.anticipations = result["anticipations"]
    return trials


def _candidates_module(pool_name: str, trials: list[Trial]) -> str:
    lines = ["# The exploration's libraries, one per combination of candidates; written and",
             "# removed by embodied_pet.learning.discovery.explore.",
             "from embodied_pet.learning.discovery import build_library", ""]
    for attr, t in {_attr(t): t for t in trials}.items():
        chosen = {n: tuple(c) for n, c in t.chosen.items()}
        lines.append(f"{attr} = build_library({pool_name!r}, {chosen!r}, name={attr!r})")
    return "\n".join(lines) + "\n"


def _attr(trial: Trial) -> str:
    return "C_" + "_".join(f"{c.kind}_{c.target}{c.through}" for c in trial.chosen.values())


def _jobs(trials: list[Trial], module: Path, ticks: int) -> list[Job]:
    kinds = dict(registry.get_all([registry.canonical(b) for b in dict.fromkeys(
        t.body for t in trials)]))
    jobs: list[Job] = []
    for trial in trials:
        base = config.resolve(None, f"{module}:{_attr(trial)}")  # its policies' arbiter levels
        spec = registry.canonical(trial.body)
        kind = kinds[spec]
        room = kind.resolve_room("default") or "default"
        jobs.append(Job(len(jobs), kind.name, room, trial.seed,
                        job_config(base, kind, spec, room, trial.seed, ticks)))
    return jobs


def _key(trial: Trial) -> tuple[str, int, str]:
    return trial.body, trial.seed, _attr(trial)


def _number(value: Any) -> float | None:
    """An efficiency; None where the episode never ran the process (NaN, or none)."""
    ok = isinstance(value, (int, float)) and not math.isnan(value)
    return float(value) if ok else None


def _scores(trials: list[Trial], need: str, options: list[Candidate],
            bodies: Sequence[str]) -> dict[Candidate, dict[str, float | None]]:
    """Per candidate and body, the mean efficiency of the need over the trials that ran its
    process (None: none did)."""
    table: dict[Candidate, dict[str, float | None]] = {}
    for c in options:
        table[c] = {}
        for body in bodies:
            got = [e for t in trials if t.body == body and t.chosen[need] == c and not t.error
                   for e in [t.efficiency.get(need)] if e is not None]
            table[c][body] = statistics.fmean(got) if got else None
    return table


def _served(per_body: dict[str, float | None]) -> bool:
    """The candidate served the need on every body (ran it, with some of its activity)."""
    return all(v is not None and v > 0 for v in per_body.values())


def _worst(per_body: dict[str, float | None]) -> float:
    return min(-1.0 if v is None else v for v in per_body.values())


def _best(table: dict[Candidate, dict[str, float | None]], options: list[Candidate]) -> Candidate:
    """The candidate whose worst body does best (the first of equals)."""
    return max(options, key=lambda c: _worst(table[c]))


def _show(per_body: dict[str, float | None]) -> str:
    return ", ".join(f"{b} {'-' if v is None else f'{v:.2f}'}" for b, v in per_body.items())


def _choice_events(need: str, table: dict[Candidate, dict[str, float | None]],
                   best: Candidate, first: dict[Candidate, dict[str, float | None]],
                   trials: list[Trial]) -> list[dict[str, Any]]:
    events = []
    for c, per in first.items():
        events.append({"kind": "candidate", "need": need, "candidate": c.describe(),
                       "rotation": {b: None if v is None else round(v, 4)
                                    for b, v in per.items()},
                       "compared": ({b: None if v is None else round(v, 4)
                                     for b, v in table[c].items()}
                                    if c in table and table is not first else None),
                       "episodes": sum(t.chosen[need] == c for t in trials
                                       if t.body == trials[0].body),  # per body
                       "ran": sum(t.chosen[need] == c and t.efficiency.get(need) is not None
                                  for t in trials if t.body == trials[0].body),
                       "chosen": c == best})
    others = "; ".join(f"{c.describe()}: {_show(per)}" for c, per in table.items() if c != best)
    how = ("the only one that served it in the rotation" if len(table) == len(first)
           and sum(_served(p) for p in first.values()) == 1 else "its worst body best")
    events.append({"kind": "chosen", "need": need, "candidate": best.describe(),
                   "evidence": f"{best.describe()} chosen for {need} ({how}): mean {need} "
                               f"efficiency {_show(table[best])}"
                               + (f"; the others {others}" if others else "")})
    return events


def link_evidence(pool: StepPool, parent: str, child: str,
                  trials: list[Trial]) -> dict[str, Any]:
    """How consistently the parent's anticipation that the child realises held in the
    exploration (its checks are the child's runs: done or failed)."""
    by_name = {s.name: s for s in pool.steps}
    source = by_name[child].goal.source
    condition = next(a.describe() for a in by_name[parent].anticipations if a.source == source)
    checked = held = 0
    for t in trials:
        for row in t.anticipations:
            if row["step"] == parent and row["anticipation"] == condition:
                checked += int(row["checked"])
                held += int(row["matched"])
    text = (f"{child} chosen under {parent}: {child}'s goal {by_name[child].goal.describe()} is "
            f"{parent}'s anticipation {condition}")
    text += (f"; it held in {held} of {checked} checks in the exploration" if checked
             else "; no exploration episode ran it")
    return {"anticipation": condition, "checked": checked, "held": held, "evidence": text}


def write(discovery: Discovery, folder: Any) -> list[Path]:
    """``learned.py`` (the library), ``discovery.jsonl`` (every choice with its evidence) and
    ``discovery.md`` into ``folder`` (a RunFolder)."""
    return [folder.write_text("learned.py", learned_module(discovery)),
            folder.write_text("discovery.jsonl",
                              "".join(json.dumps(e) + "\n" for e in discovery.events)),
            folder.write_text("discovery.md", markdown(discovery))]


def learned_module(d: Discovery) -> str:
    """The learned library as a module that ``--library`` loads."""
    chosen = {n: tuple(c) for n, c in d.chosen.items()}
    evidence = [e["evidence"] for e in d.events if "evidence" in e]
    head = (f"The process paths learned from the pool {d.pool} by 'embodied-pet learn'\n"
            f"({d.episodes_per_body()} exploration episodes of {d.ticks} ticks per body: "
            f"{', '.join(d.bodies)}).")
    doc = "\n".join([head, "", *evidence])
    return (f'"""{doc}\n"""\n\nfrom embodied_pet.learning.discovery import build_library\n\n'
            f"LIBRARY = build_library({d.pool!r}, {chosen!r}, name='learned')\n")


def markdown(d: Discovery) -> str:
    """``discovery.md``: the links, each candidate's efficiency per body in each stage, the
    choices."""
    seeds = sorted({t.seed for t in d.trials})
    budget_line = (f"{d.episodes_per_body()} exploration episodes of {d.ticks} ticks per body "
                   f"({', '.join(d.bodies)}), seeds {seeds[0]} to {seeds[-1]}.")
    out = [f"# Process paths learned from {d.pool}", "", budget_line, "", "## Links", ""]
    out += [f"- {e['evidence']}" for e in d.events if e["kind"] == "link"]
    for goal in d.chosen:
        out += ["", f"## {goal}", "",
                "| candidate | episodes (its process ran) | rotation | compared | chosen |",
                "|---|---|---|---|---|"]
        for e in d.events:
            if e["kind"] == "candidate" and e["need"] == goal:
                out.append(f"| {e['candidate']} | {e['episodes']} ({e['ran']}) | "
                           f"{_show(e['rotation'])} | "
                           f"{_show(e['compared']) if e['compared'] else '-'} | "
                           f"{'yes' if e['chosen'] else ''} |")
        out += ["", next(e["evidence"] for e in d.events
                         if e["kind"] == "chosen" and e["need"] == goal)]
    failed = [t for t in d.trials if t.error]
    if failed:
        out += ["", "## Failed episodes", ""] + [f"- {t.body} seed {t.seed}: {t.error}"
                                                  for t in failed]
    return "\n".join(out) + "\n"
