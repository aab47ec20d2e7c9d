"""Criteria an episode must meet, per body and room: the defaults and TOML files that change them.

A criterion is a metric of ``episodes.csv`` (``play.efficiency``), a comparison and a number;
``*`` in the metric stands for every process (``*.activations``) or consummatory activity
(``*.places``) that has the metric. A criteria file::

    replace = false                 # true: drop the default criteria

    [all]                           # every episode
    "play.efficiency" = ">= 0.5"

    [mujoco]                        # every MuJoCo episode
    "hunger.max" = "<= 0.85"

    [mujoco.rooms.small]            # MuJoCo episodes in the small room
    "play.efficiency" = ">= 0.4"

A narrower scope replaces a broader one's criterion on the same metric, and a named metric
replaces a wildcard of the same or a broader scope for that metric (``"rest.efficiency" = ">= 0"`` narrows the default
``*.efficiency > 0`` for ``rest`` alone, with no ``replace``).

Step-level metrics are allowed too: ``<step>.success_rate`` (done / (done + failed)) and
``<step>.reach_rate`` (done / the attempts not preempted) of each step of the library, per episode
(``"S6.success_rate" = ">= 0.9"``); an episode whose step never finished an attempt has NaN
there, which breaks the criterion.
"""

from __future__ import annotations

import math
import operator
import re
import tomllib
from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from embodied_pet.config.checks import show
from embodied_pet.errors import ConfigError

OPERATORS: dict[str, Callable[[float, float], bool]] = {
    ">=": operator.ge, "<=": operator.le, ">": operator.gt, "<": operator.lt, "==": operator.eq}
_RULE = re.compile(r"^\s*(>=|<=|==|>|<)\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*$")


@dataclass(frozen=True)
class Criterion:
    """``metric op value`` for the episodes of a scope.

    Attributes:
        metric: a column of episodes.csv; ``*`` matches any process or activity name.
        op: one of :data:`OPERATORS`.
        value: the bound.
        body: the body it applies to (None: every body).
        room: the room it applies to (None: every room of the body).
        required: whether the metric must exist (a default criterion on a metric an episode does
            not have, such as ``hunger.max`` for another library, is skipped).
    """

    metric: str
    op: str
    value: float
    body: str | None = None
    room: str | None = None
    required: bool = True

    @property
    def text(self) -> str:
        return f"{self.metric} {self.op} {self.value:g}"

    @property
    def scope(self) -> str:
        if self.body is None:
            return "all"
        return self.body if self.room is None else f"{self.body}.{self.room}"

    def applies(self, body: str, room: str) -> bool:
        return self.body in (None, body) and self.room in (None, room)

    def check(self, row: Mapping[str, Any]) -> list[tuple[str, float]]:
        """The (metric, value) pairs of ``row`` that break this criterion (NaN breaks it)."""
        names = self.names(row)
        test = OPERATORS[self.op]
        return [(n, row[n]) for n in names
                if not (isinstance(row[n], (int, float)) and not math.isnan(row[n])
                        and test(float(row[n]), self.value))]

    def names(self, row: Mapping[str, Any]) -> list[str]:
        """The metrics of ``row`` this criterion reads."""
        if "*" not in self.metric:
            return [self.metric] if self.metric in row else []
        pattern = re.compile("^" + re.escape(self.metric).replace(r"\*", r"[^.]+") + "$")
        return [k for k in row if pattern.match(k)]


DEFAULT_CRITERIA: tuple[Criterion, ...] = (
    Criterion("*.activations", ">=", 2, required=False),  # each process cycles
    Criterion("hunger.max", "<=", 0.9, required=False),  # the pet never runs nearly empty
    Criterion("longest_idle", "<=", 100, required=False),  # no deadlock: a process always returns
    Criterion("*.efficiency", ">", 0, required=False),  # every consummatory activity happens
)
"""What the paper's pet must do in every episode: each process cycles (turns on at least twice),
hunger stays at or below 0.9, no stretch of more than 100 ticks with no process active (the
deadlock of an off-at-0 play reading), and eating and playing (each process's activity) happen."""


def parse_rule(metric: str, rule: str, where: str) -> tuple[str, float]:
    """(op, value) from ``">= 0.5"``; ConfigError naming ``where`` (the file and key) otherwise."""
    m = _RULE.match(rule) if isinstance(rule, str) else None
    if m is None:
        raise ConfigError(f"criteria file {where} = {show(rule)} must be a comparison and a "
                          f"number, e.g. \">= 0.5\" (operators: {', '.join(OPERATORS)})")
    return m.group(1), float(m.group(2))


def load_criteria(path: str | Path, bodies: Iterable[str],
                  rooms: Mapping[str, Iterable[str]]) -> tuple[Criterion, ...]:
    """The criteria of a TOML file, over the defaults unless it says ``replace = true``.

    Args:
        path: the file.
        bodies: the bodies a table may name.
        rooms: per body, the rooms its ``rooms`` table may name.

    Raises:
        ConfigError: an unreadable or malformed file, an unknown table, a key of the wrong
            shape or a bad rule; the message names the file, the key and what it must be.
    """
    p = Path(path)
    try:
        data = tomllib.loads(p.read_text())
    except FileNotFoundError:
        raise ConfigError(f"criteria file {str(p)!r} does not exist") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(f"criteria file {str(p)!r} cannot be read: {exc}") from None
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"criteria file {str(p)!r} is not valid TOML: {exc}") from None
    replace = data.pop("replace", False)
    if not isinstance(replace, bool):
        raise ConfigError(f"criteria file {str(p)!r}: replace must be true or false, "
                          f"got {show(replace)}")
    chosen: dict[tuple[str | None, str | None, str], Criterion] = {}
    if not replace:
        chosen.update({(c.body, c.room, c.metric): c for c in DEFAULT_CRITERIA})
    for body, room, where, rules in _scopes(data, repr(str(p)), list(bodies), rooms):
        for metric, rule in rules.items():
            op, value = parse_rule(metric, rule, f"{where}.{_key(metric)}")
            chosen[(body, room, metric)] = Criterion(metric, op, value, body, room)
    return tuple(chosen.values())


def _scopes(data: dict[str, Any], file: str, bodies: list[str],
            rooms: Mapping[str, Iterable[str]]
            ) -> Iterator[tuple[str | None, str | None, str, dict[str, Any]]]:
    """(body, room, key path, rules) of each table of a criteria file, its shape checked."""
    for table, rules in data.items():
        known = table == "all" or table in bodies
        if not known and not isinstance(rules, dict):
            raise ConfigError(f"criteria file {file}: {_key(table)} = {show(rules)} is in no "
                              f"table; put rules under [all] or a body's table: {bodies}")
        if not known:
            raise ConfigError(f"criteria file {file}: unknown table [{table}]; use [all] or "
                              f"a body: {bodies}")
        body = None if table == "all" else table
        rules = _table(rules, file, table, RULES.format(table))
        own = {k: v for k, v in rules.items() if k != "rooms"}
        yield body, None, f"{file}: {table}", own
        if "rooms" not in rules:
            continue
        if body is None:
            raise ConfigError(f"criteria file {file}: all.rooms: [all] has no rooms; put a "
                              "room's rules under its body's, [<body>.rooms.<room>]")
        nested = _table(rules["rooms"], file, f"{table}.rooms",
                        f"a table of rooms, each a table of rules ([{table}.rooms.<room>])")
        for room, room_rules in nested.items():
            if room not in rooms.get(table, ()):
                raise ConfigError(f"criteria file {file}: [{table}.rooms.{room}] names no "
                                  f"room of {table}; rooms: {sorted(rooms.get(table, ()))}")
            where = f"{table}.rooms.{_key(room)}"
            yield body, room, f"{file}: {where}", _table(room_rules, file, where,
                                                         RULES.format(where))


RULES = 'a table of rules ([{}] then lines such as "play.efficiency" = ">= 0.5")'
"""What a scope of a criteria file must be (``format`` it with the scope's key)."""


def _table(value: Any, file: str, where: str, what: str) -> dict[str, Any]:
    """``value`` if it is a table, else a ConfigError naming the key and what it must be."""
    if not isinstance(value, dict):
        raise ConfigError(f"criteria file {file}: {where} must be {what}, got {show(value)}")
    return value


def _key(name: str) -> str:
    """A TOML key as a file writes it: quoted unless bare (``"play.efficiency"``, ``open``)."""
    return name if re.fullmatch(r"[A-Za-z0-9_-]+", name) else '"' + name.replace('"', '\\"') + '"'


STEP_METRICS = ("success_rate", "reach_rate")
"""The per-step metrics a criterion may name as ``<step>.<metric>``."""


def step_columns(steps: Iterable[Mapping[str, Any]], names: Iterable[str]) -> dict[str, float]:
    """``<step>.success_rate`` and ``<step>.reach_rate`` of one episode from its steps.csv rows,
    for every step in ``names`` (NaN for a step the episode never entered)."""
    out = {f"{n}.{m}": math.nan for n in names for m in STEP_METRICS}
    for row in steps:
        for m in STEP_METRICS:
            out[f"{row['step']}.{m}"] = row[m]
    return out


def effective(criteria: Iterable[Criterion], body: str, room: str) -> list[Criterion]:
    """The criteria for one episode: per metric, the narrowest scope's."""
    best: dict[str, Criterion] = {}
    for c in criteria:
        if c.applies(body, room):
            old = best.get(c.metric)
            rank = (c.body is not None) + (c.room is not None)
            if old is None or rank >= (old.body is not None) + (old.room is not None):
                best[c.metric] = c
    return list(best.values())


def broken(criteria: Iterable[Criterion], body: str, room: str,
           row: Mapping[str, Any]) -> list[tuple[Criterion, str, Any]]:
    """The (criterion, metric, value) an episode of ``body`` in ``room`` breaks: each metric is
    judged by the narrowest scope's criterion; in a scope at least as narrow, a named one beats
    a wildcard."""
    chosen = effective(criteria, body, room)
    named = {c.metric: _rank(c) for c in chosen if "*" not in c.metric}
    out = []
    for c in chosen:
        for metric, value in c.check(row):
            if "*" in c.metric and named.get(metric, -1) >= _rank(c):
                continue  # narrowed by name, in a scope at least as narrow
            out.append((c, metric, value))
    return out


def _rank(c: Criterion) -> int:
    """How narrow a criterion's scope is: 0 every episode, 1 a body, 2 a body's room."""
    return (c.body is not None) + (c.room is not None)


def unknown_metrics(criteria: Iterable[Criterion], row: Mapping[str, Any]) -> list[str]:
    """Required criteria whose metric no episode row has (a typo in a criteria file)."""
    return sorted({c.metric for c in criteria if c.required and not c.names(row)})


def closest(name: str, names: Iterable[str]) -> str | None:
    """The valid metric most like a misspelt one, if any is close."""
    import difflib

    found = difflib.get_close_matches(name, list(names), n=1, cutoff=0.6)
    return found[0] if found else None
