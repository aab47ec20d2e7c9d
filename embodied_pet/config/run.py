"""The run configuration as a typed tree: the run's fields, the arbiter's levels (from the step
library's policies), one section per body (its settings type) and the record section.

:class:`RunConfig` is built and validated in one place (:meth:`RunConfig.from_dict`) from the
JSON form a configuration travels in (config files, ``config.json``, a sweep's jobs); the
defaults are the paper's values (:data:`DEFAULTS`).
"""

from __future__ import annotations

import copy
import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from embodied_pet.bodies import registry
from embodied_pet.bodies.kind import CONFIG_FIELDS, BodyKind, Settings
from embodied_pet.config.checks import integer, number
from embodied_pet.config.record import RecordSettings
from embodied_pet.core.arbiter import TriggerPolicy
from embodied_pet.core.library import StepLibrary
from embodied_pet.errors import ConfigError, check_one_of
from embodied_pet.libraries import DEFAULT_LIBRARY, load_library

TRACE_MODES = ("full", "summary", "off")
"""full: every event; summary: without the anticipation and step_entered events; off: none."""
MAX_TICKS = 10_000_000
"""The longest episode (about 58 days of simulated time at 0.5 s a tick)."""
MAX_SEED = 2**32 - 1
RUN_FIELDS = CONFIG_FIELDS

DEFAULTS: dict[str, Any] = {
    "body": registry.DEFAULT_BODY,
    "ticks": 2000,
    "seed": 0,
    "library": DEFAULT_LIBRARY,
    "arbiter": {},  # the library's policies (the paper's), below
    "heading_tolerance_deg": 30.0,
    "trace": "full",
    "record": RecordSettings().to_dict(),
    # then a section per built-in body: its settings' defaults, below
}


def arbiter_fields(policies: tuple[TriggerPolicy, ...]) -> dict[str, float | None]:
    """The ``arbiter`` config section for ``policies``: ``<process>_on``, ``<process>_off``,
    ``<process>_yields_below`` (where a policy yields) and ``<process>_requires_<need>_below``."""
    out: dict[str, float | None] = {}
    for p in policies:
        out[f"{p.process}_on"] = p.on_above
        out[f"{p.process}_off"] = p.off_at
        if p.yields_below is not None:
            out[f"{p.process}_yields_below"] = p.yields_below
        for need, level in p.requires_below.items():
            out[f"{p.process}_requires_{need}_below"] = level
    return out


def defaults(lib: StepLibrary | None = None,
             bodies: tuple[BodyKind, ...] = ()) -> dict[str, Any]:
    """A fresh copy of the default configuration; with ``lib``, its policies as the arbiter's;
    with ``bodies`` (plug-ins), their sections too."""
    cfg = copy.deepcopy(DEFAULTS)
    if lib is not None:
        cfg["arbiter"] = arbiter_fields(lib.policies)
    for kind in bodies:
        cfg.setdefault(kind.name, kind.defaults())
    return cfg


@dataclass(frozen=True)
class RunConfig:
    """A validated run configuration.

    Attributes:
        body: the body, a registered name or a plug-in (``module:attr``, a file path).
        ticks, seed: the episode's length and seed.
        library: the step library (``module:attr`` or a file path).
        arbiter: the levels of the library's policies (see :func:`arbiter_fields`).
        heading_tolerance_deg: how far a heading may be off and still match.
        trace: what ``trace.jsonl`` records (:data:`TRACE_MODES`).
        sections: each body section the configuration holds, typed by its body's settings.
        record: what the run records.
    """

    body: str
    ticks: int
    seed: int
    library: str
    arbiter: Mapping[str, float | None]
    heading_tolerance_deg: float
    trace: str
    sections: Mapping[str, Settings]
    record: RecordSettings

    @property
    def kind(self) -> BodyKind:
        """The body's kind (from the registry)."""
        return registry.get(self.body)

    @property
    def settings(self) -> Settings:
        """The run's body's settings."""
        return self.sections[self.kind.name]

    @property
    def step_library(self) -> StepLibrary:
        return load_library(self.library)

    @property
    def camera(self) -> str:
        """The video camera: ``record.camera``, else the body's first (empty: it has none)."""
        if not self.kind.cameras:
            return ""
        return self.record.camera if self.record.camera is not None else self.kind.cameras[0]

    @property
    def policies(self) -> tuple[TriggerPolicy, ...]:
        """The arbiter's policies (the library's, with the configured levels) by priority."""
        return _policies(self.arbiter, self.step_library)

    @classmethod
    def from_dict(cls, cfg: Mapping[str, Any]) -> RunConfig:
        """Check every field of a configuration's JSON form and build the tree.

        Raises:
            ConfigError: a missing, unknown or bad field, naming it and the allowed values.
        """
        missing = [k for k in RUN_FIELDS if k not in cfg]
        if missing:
            raise ConfigError(f"the configuration lacks the fields {missing} (start from "
                              "config.defaults() or config.resolve())")
        kind = registry.get(cfg["body"])
        integer(cfg["ticks"], "ticks", 1, MAX_TICKS)
        integer(cfg["seed"], "seed", 0, MAX_SEED)
        lib = load_library(cfg["library"])
        arbiter = _arbiter(cfg["arbiter"], lib)
        number(cfg["heading_tolerance_deg"], "heading_tolerance_deg", 1.0, 89.0)
        check_one_of("trace", cfg["trace"], TRACE_MODES)
        sections: dict[str, Settings] = {}
        for other in (*registry.loaded(), kind):  # every section a file may set
            if other.name in cfg:
                sections[other.name] = other.parse(cfg[other.name])
        unknown = sorted(set(cfg) - set(RUN_FIELDS) - set(sections))
        if unknown:
            raise ConfigError(f"unknown config fields {unknown}; valid fields: "
                              f"{sorted({*RUN_FIELDS, *registry.names(), kind.name})}")
        if kind.name not in sections:
            raise ConfigError(f"the configuration has no {kind.name!r} section for its body "
                              f"{cfg['body']!r}")
        if kind.check is not None:
            kind.check(sections[kind.name], cfg["ticks"])
        record = RecordSettings.from_dict(cfg["record"])
        _check_record(record, kind, cfg["ticks"])
        return cls(body=cfg["body"], ticks=cfg["ticks"], seed=cfg["seed"],
                   library=cfg["library"], arbiter=arbiter,
                   heading_tolerance_deg=cfg["heading_tolerance_deg"], trace=cfg["trace"],
                   sections=sections, record=record)


def _arbiter(arb: Any, lib: StepLibrary) -> dict[str, float | None]:
    if not isinstance(arb, Mapping):
        raise ConfigError(f"config field 'arbiter' must be an object, got {arb!r}")
    expected = arbiter_fields(lib.policies)
    unknown = sorted(set(arb) - set(expected))
    if unknown:
        raise ConfigError(f"unknown arbiter fields {unknown} for library {lib.name!r}; valid "
                          f"fields: {sorted(expected)}")
    for key, default in expected.items():
        if key not in arb:
            raise ConfigError(f"arbiter.{key} is missing (library {lib.name!r}); the default is "
                              f"{default!r}")
        number(arb[key], f"arbiter.{key}", 0.0, 1.0, allow_none=key.endswith("_off"))
    for p in lib.policies:
        on, off = f"{p.process}_on", f"{p.process}_off"
        if arb[off] is not None and arb[on] < arb[off]:
            raise ConfigError(
                f"arbiter.{on} ({arb[on]}) must not be below arbiter.{off} ({arb[off]}): "
                f"the process would switch off before it switches on"
            )
    return dict(arb)


def _check_record(record: RecordSettings, kind: BodyKind, ticks: int) -> None:
    """What the record section asks of this body and run."""
    if record.camera is not None and kind.cameras:  # a body without cameras draws itself
        check_one_of(f"record.camera (a camera of the {kind.name} body)", record.camera,
                     kind.cameras)
    stretch = record.video_ticks
    if record.video and stretch is not None and stretch[1] > ticks:
        raise ConfigError(f"record.video_ticks {stretch[0]}:{stretch[1]} ends after the run "
                          f"({ticks} ticks, the last is {ticks - 1}): give A < B <= {ticks}, "
                          "or more --ticks")


def for_body(cfg: Mapping[str, Any], spec: str) -> dict[str, Any]:
    """A copy of ``cfg`` for the body ``spec`` names: its section added (its defaults) where
    ``cfg`` has none, the sections of other plug-in bodies left out, so that the configuration
    stands on its own (a sweep's worker loads only the plug-in it runs)."""
    kind = registry.get(spec)
    out = copy.deepcopy(dict(cfg))
    out["body"] = spec
    out.setdefault(kind.name, kind.defaults())
    for other in registry.loaded():
        if other.name != kind.name and other.name not in registry.BUILTIN:
            out.pop(other.name, None)
    return out


def typed(cfg: Mapping[str, Any]) -> RunConfig:
    """The typed tree of a configuration (see :meth:`RunConfig.from_dict`)."""
    return RunConfig.from_dict(cfg)


def validate(cfg: dict[str, Any]) -> dict[str, Any]:
    """Check every field; return ``cfg`` unchanged or raise ConfigError."""
    RunConfig.from_dict(cfg)
    return cfg


def body_kind(cfg: Mapping[str, Any]) -> BodyKind:
    """The kind of body a configuration names (``body``: a registered name or a plug-in)."""
    return registry.get(cfg["body"])


def library(cfg: Mapping[str, Any]) -> StepLibrary:
    """The step library a configuration names (``library``: ``module:attr`` or a file path)."""
    return load_library(cfg.get("library", DEFAULT_LIBRARY))


def _policies(arb: Mapping[str, Any], lib: StepLibrary) -> tuple[TriggerPolicy, ...]:
    return tuple(
        dataclasses.replace(
            p, on_above=arb[f"{p.process}_on"], off_at=arb[f"{p.process}_off"],
            yields_below=arb.get(f"{p.process}_yields_below"),
            requires_below={n: arb[f"{p.process}_requires_{n}_below"] for n in p.requires_below})
        for p in lib.policies)


def _fill_defaults() -> None:
    """Fill DEFAULTS from the one place each default lives (the paper's values): the default
    library's policies and each built-in body's settings."""
    DEFAULTS["arbiter"] = arbiter_fields(load_library(DEFAULT_LIBRARY).policies)
    for kind in registry.kinds():
        DEFAULTS[kind.name] = kind.defaults()


_fill_defaults()
