"""Run configuration: every threshold, rate and option, the paper's values as defaults, validated.

A configuration travels as plain data (JSON-able: config files, a run's ``config.json``, a
sweep's jobs): the run's fields, the arbiter's levels (from the step library's policies), one
section per body (its settings type's fields, named by the body) and the ``record`` section.
Its typed form is :class:`RunConfig` (a tree of dataclasses: each body's settings,
:class:`RecordSettings`), built and validated in one place, :meth:`RunConfig.from_dict`.

- :func:`resolve` builds a configuration from the defaults of its library and body and a config
  file's fields; :func:`validate` checks every field; :func:`typed` gives the tree.
- :func:`run_config` / :func:`pair_config` build it from command-line :class:`Options`.

A bad value raises :class:`ConfigError` naming the field and the allowed values.
"""

from embodied_pet.bodies.contract import QUALITIES
from embodied_pet.config.files import load, merge, read, refuse_empty, resolve
from embodied_pet.config.options import Options, pair_config, run_config
from embodied_pet.config.record import (
    GL_BACKENDS,
    MAX_FPS,
    MAX_SIZE,
    MAX_SPEED,
    MIN_FPS,
    MIN_SIZE,
    MIN_SPEED,
    RecordSettings,
)
from embodied_pet.config.run import (
    DEFAULTS,
    MAX_SEED,
    MAX_TICKS,
    TRACE_MODES,
    RunConfig,
    arbiter_fields,
    body_kind,
    defaults,
    for_body,
    library,
    typed,
    validate,
)
from embodied_pet.errors import ConfigError
from embodied_pet.libraries import DEFAULT_LIBRARY, load_library

__all__ = [
    "DEFAULTS", "DEFAULT_LIBRARY", "GL_BACKENDS", "MAX_FPS", "MAX_SEED", "MAX_SIZE", "MAX_SPEED",
    "MAX_TICKS", "MIN_FPS", "MIN_SIZE", "MIN_SPEED", "QUALITIES", "TRACE_MODES", "ConfigError",
    "Options", "RecordSettings", "RunConfig", "arbiter_fields", "body_kind", "defaults",
    "for_body", "library", "load", "load_library", "merge", "pair_config", "read",
    "refuse_empty", "resolve",
    "run_config", "typed", "validate",
]
