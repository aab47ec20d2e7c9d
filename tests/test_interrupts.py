"""Stop signals: raised as Interrupted, held inside critical sections, never cutting a GL
context's release in two."""

from __future__ import annotations

import os
import signal
import subprocess
import sys

import pytest

from embodied_pet import interrupts
from embodied_pet.errors import Interrupted


def _signal(sig: int = signal.SIGTERM) -> None:
    os.kill(os.getpid(), sig)


def test_a_signal_raises_interrupted_with_its_exit_code():
    with pytest.raises(Interrupted) as info, interrupts.handled():
        _signal(signal.SIGHUP)
    assert info.value.exit_code == 129 and interrupts.received() == signal.SIGHUP


def test_a_critical_section_finishes_before_the_signal_is_raised():
    done = []
    with pytest.raises(Interrupted), interrupts.handled():
        with interrupts.critical():
            _signal()
            done.append("rest of the section")
        done.append("never")
    assert done == ["rest of the section"]


def test_a_held_section_notes_the_signal_and_raises_nothing():
    with interrupts.handled():
        with interrupts.held() as got:
            _signal(signal.SIGINT)
        assert got == [signal.SIGINT]
        with interrupts.held() as later:
            pass
        assert later == []


FREED_ONCE = """
import os, signal
from embodied_pet import gl, interrupts
gl.select(None)
from embodied_pet.bodies.mujoco.body import MujocoBody
from embodied_pet.bodies.rendering import MujocoFrames
from embodied_pet.errors import Interrupted
frames = MujocoFrames(MujocoBody().physics, (64, 48))
real, calls = frames.renderer.close, []
def close():
    calls.append(1)
    real()
    os.kill(os.getpid(), signal.SIGTERM)  # between freeing the context and forgetting it
frames.renderer.close = close
try:
    with interrupts.handled():
        frames.close()
except Interrupted:
    frames.close()  # the clean-up after the signal closes again
    print("interrupted after", len(calls), "close")
"""


def test_a_signal_while_the_renderer_is_freed_frees_it_once():
    """In a fresh interpreter: the headless GL backend is chosen before mujoco is imported."""
    done = subprocess.run([sys.executable, "-c", FREED_ONCE], capture_output=True, text=True,
                          check=False, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "interrupted after 1 close"
