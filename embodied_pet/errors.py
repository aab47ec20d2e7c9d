"""The errors a user can meet, each with its exit code (the README's table lists them).

=====  ==================================================================================
code   meaning
=====  ==================================================================================
0      done (``validate``: every criterion holds)
1      ``validate``: a criterion failed; any command: an unexpected error (a bug: a short
       traceback and a request to report it)
2      bad input: arguments, config, step library, models, environment variables, a run
       folder that cannot be written (a file in the way, read-only, full disk)
3      the simulation failed: it diverged, the pet tipped over or left the room
4      the user's code failed: a step library's step or a plug-in body raised (or called
       ``sys.exit``) while the episode ran; the line names the plug-in, the step, the
       exception and its file:line
129    interrupted by SIGHUP (the terminal closed)
130    interrupted by Ctrl-C (SIGINT)
143    interrupted by SIGTERM (``docker stop``, systemd, CI cancellation)
=====  ==================================================================================
"""

from __future__ import annotations

import signal
from collections.abc import Iterable

EXIT_UNEXPECTED = 1
EXIT_BAD_INPUT = 2
EXIT_SIMULATION = 3
EXIT_USER_CODE = 4


class ConfigError(ValueError):
    """A configuration value is invalid; the message names the field and the allowed values."""


class SimulationError(RuntimeError):
    """The simulation failed: the physics diverged, MuJoCo raised a warning, a body left the
    room or moved absurdly fast, a watchdog fired; the message names the tick and the simulated
    time. The run stops instead of going on with (or resetting) a broken state."""


class Interrupted(KeyboardInterrupt):
    """A signal that stops the run like Ctrl-C: SIGINT, SIGTERM or SIGHUP.

    Attributes:
        signum: the signal.
    """

    def __init__(self, signum: int) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = signum

    @property
    def exit_code(self) -> int:
        return 128 + self.signum


def check_one_of(field: str, value: object, allowed: Iterable[object]) -> None:
    """Raise ConfigError naming ``field``, the bad ``value`` and the ``allowed`` values."""
    options = list(allowed)
    if value not in options:
        raise ConfigError(f"{field} must be one of {options}, got {value!r}")
