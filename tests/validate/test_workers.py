"""A sweep's worker processes die with it: ``kill -9`` of ``validate`` leaves no worker, nor
multiprocessing's resource tracker, behind (Linux's parent-death signal, and a thread that
watches the parent elsewhere)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"),
                                reason="reads /proc to find the processes")


def _cmdline(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/cmdline").read_text().replace("\0", " ")
    except OSError:
        return ""


def _wait_for(test, timeout: float) -> bool:
    deadline = time.monotonic() + timeout
    while not test():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.1)
    return True


def test_killing_validate_with_sigkill_ends_its_workers_and_the_resource_tracker(
        tmp_path, session_processes):
    proc = subprocess.Popen([sys.executable, "-m", "embodied_pet.cli", "validate", "--bodies",
                             "grid", "--seeds", "0-39", "--ticks", "3000", "--workers", "2",
                             "--out", str(tmp_path / "v"), "--quiet"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    try:
        def workers() -> list[int]:
            return [p for p in session_processes(proc.pid, zombies=False)
                    if "spawn_main" in _cmdline(p)]

        assert _wait_for(lambda: len(workers()) == 2, 60), "the sweep's two workers never started"
        time.sleep(0.5)  # mid-episode
        helpers = [p for p in session_processes(proc.pid, zombies=False) if p != proc.pid]
        assert any("resource_tracker" in _cmdline(p) for p in helpers), helpers
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=10)
        assert _wait_for(lambda: not session_processes(proc.pid, zombies=False), 10), [
            _cmdline(p) for p in session_processes(proc.pid, zombies=False)]
    finally:
        for pid in session_processes(proc.pid, zombies=False):
            os.kill(pid, signal.SIGKILL)


def test_a_worker_whose_parent_dies_exits_without_the_parent_death_signal(session_processes):
    """The fallback: the thread that watches the parent, where prctl is not to be had."""
    child = textwrap.dedent("""
        import os, sys, time
        from embodied_pet.validate import backends
        backends._set_parent_death_signal = lambda: False  # as on a system without prctl
        backends.die_with_parent(int(sys.argv[1]))
        print("ready", flush=True)
        time.sleep(60)
    """)
    parent = textwrap.dedent(f"""
        import os, subprocess, sys, time
        child = subprocess.Popen([sys.executable, "-c", {child!r}, str(os.getpid())])
        print(child.pid, flush=True)
        time.sleep(60)
    """)
    proc = subprocess.Popen([sys.executable, "-c", parent], stdout=subprocess.PIPE, text=True,
                            start_new_session=True)
    try:
        assert proc.stdout is not None
        child_pid = int(proc.stdout.readline())
        assert proc.stdout.readline().strip() == "ready"  # the child watches its parent
        assert child_pid in session_processes(proc.pid, zombies=False)
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=10)
        assert _wait_for(lambda: child_pid not in session_processes(proc.pid, zombies=False), 10)
    finally:
        for pid in session_processes(proc.pid, zombies=False):
            os.kill(pid, signal.SIGKILL)
