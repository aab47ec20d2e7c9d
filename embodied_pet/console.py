"""The ``embodied-pet`` console script: the stop-signal handler comes first, then the imports,
so that a signal at any moment, start-up and exit included, ends in one line and its code."""

from __future__ import annotations

import atexit
import contextlib
import os
import signal
import sys
from typing import NoReturn


def main() -> NoReturn:
    """Install the handler, import the command line (seconds on a cold start), run it, exit.

    The process exits here (``os._exit``) after running the exit hooks with stop signals
    held: Python's own shutdown would reset the handlers first, and a signal in it would kill
    the process without a word, or be lost.
    """
    from embodied_pet import interrupts

    interrupts.install()
    try:
        from embodied_pet import cli

        code = cli.main()
    except SystemExit as exc:  # --help, --version, a usage error
        code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 2)
        if isinstance(exc.code, str):
            print(exc.code, file=sys.stderr)
    except BaseException:  # a signal during the imports: one line, not a traceback
        signum = interrupts.received()
        if not signum:
            raise
        print(f"embodied-pet: interrupted ({signal.Signals(signum).name}); nothing was written",
              file=sys.stderr)
        code = 128 + signum
    _exit(code)


def _exit(code: int) -> NoReturn:
    from embodied_pet import interrupts

    with interrupts.held() as got:
        atexit._run_exitfuncs()
        for stream in (sys.stdout, sys.stderr):
            with contextlib.suppress(OSError, ValueError):
                stream.flush()
    if got:
        with contextlib.suppress(OSError, ValueError):
            print(f"embodied-pet: interrupted ({signal.Signals(got[0]).name}) while exiting; the "
                  f"command had finished with exit code {code}", file=sys.stderr, flush=True)
        code = 128 + got[0]
    os._exit(code)
