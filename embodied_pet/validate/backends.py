"""Runs the jobs of a sweep: a local process pool (the default) or Ray (one machine or a cluster).

Both return one result per job, ordered by job index, whatever the number of workers or the order
in which episodes finish, so the sweep's files are identical for any worker count. A job that
raises is a failed result (:func:`~embodied_pet.validate.jobs.run_job` catches it); a worker
process that dies is found and its job becomes a failed result too; Ctrl-C stops every worker,
and a worker whose parent dies (``kill -9``) exits too. A Ray cluster that does not answer is a
ConfigError within :data:`RAY_CONNECT_TIMEOUT_S`, not a hang.
"""

from __future__ import annotations

import contextlib
import ctypes
import multiprocessing
import os
import signal
import socket
import sys
import threading
import time
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from types import TracebackType
from typing import Any, Self

from embodied_pet.errors import ConfigError
from embodied_pet.validate.jobs import Job, probe_job, run_job

BACKENDS = ("process", "ray")
Result = dict[str, Any]
Progress = Callable[[Result], None]

PARENT_POLL_S = 0.5
"""How often a pool worker checks that its parent is alive (where the kernel cannot tell it)."""
RAY_CONNECT_TIMEOUT_S = 5.0
"""How long a Ray cluster's address may take to accept a connection."""
RAY_PORTS = {"": 6379, "ray://": 10001}
"""The default port of a Ray address: the GCS of ``host``, the client server of ``ray://host``."""
_PR_SET_PDEATHSIG = 1  # linux/prctl.h


def default_workers() -> int:
    """The cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


class Workers:
    """A sweep's process pool, started before anything else of the sweep runs: each worker
    starts once (a fresh interpreter importing the package, the engine and the library: most of
    a short episode's cost) and probes a (body, room) of the sweep while the parent goes on,
    then runs the sweep's episodes (:func:`run_jobs` with ``pool``). A context manager: leaving
    it stops the workers if the sweep did not take them.

    Args:
        size: the workers (the sweep's worker count, at most its episodes).
        probes: the jobs to probe, one per (body, room); each worker is given one (cycling
            through them), so every worker starts at once and has imported a body's code.
    """

    def __init__(self, size: int, probes: Sequence[Job]) -> None:
        self.size = size
        self.probes = list(probes)
        self._pool: ProcessPoolExecutor | None = _new_pool(size)
        try:
            with spawnable_main():  # a spawned worker starts at its first submit
                self._futures = [self._pool.submit(probe_job, self.probes[i % len(self.probes)])
                                 for i in range(max(size, len(self.probes)))]
        except BaseException:  # Ctrl-C while the workers start
            self.close(at_once=True)
            raise

    def probed(self) -> list[Result | None]:
        """Each probe's first-tick metrics, in ``probes``' order; None where a plug-in's code
        raised or killed its worker. Raises what a probe raised (bad input, a bug).

        A worker that dies breaks the pool and with it every probe not yet done: those are
        probed again, each alone in a fresh worker, so only a probe that kills its own process
        stays None (and the sweep starts a fresh pool)."""
        out: list[Result | None] = []
        lost: list[int] = []
        for i, future in enumerate(self._futures[:len(self.probes)]):
            try:
                out.append(future.result())
            except BrokenProcessPool:
                out.append(None)
                lost.append(i)
            except BaseException as exc:
                self._failed(exc)
                raise
        wait(self._futures)
        if lost or any(isinstance(f.exception(), BrokenProcessPool) for f in self._futures):
            self.close(at_once=True)
        for i in lost:
            out[i] = _probe_alone(self.probes[i])
        return out

    def _failed(self, exc: BaseException) -> None:
        """Ctrl-C or a stop signal: stop the workers at once. Bad input (exit 2) or a bug: the
        probes under way finish first, so the pool ends cleanly (a terminated one leaves
        multiprocessing's warnings about its semaphores on stderr)."""
        self.close(at_once=isinstance(exc, KeyboardInterrupt))

    def take(self) -> ProcessPoolExecutor | None:
        """The pool, handed to the sweep once (None if it broke)."""
        pool, self._pool = self._pool, None
        return pool

    def close(self, at_once: bool = False) -> None:
        """End the workers, unless the sweep took them: after the tasks under way (``at_once``:
        now, as Ctrl-C does)."""
        if self._pool is not None:
            if at_once:
                _stop(self._pool)
            else:
                self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None

    def __enter__(self) -> Self:
        return self

    def __exit__(self, kind: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close(at_once=kind is not None and issubclass(kind, KeyboardInterrupt))


def _probe_alone(job: Job) -> Result | None:
    """``probe_job(job)`` in a fresh worker of its own; None if it kills that worker."""
    pool = _new_pool(1)
    try:
        with spawnable_main():
            future = pool.submit(probe_job, job)
        return future.result()
    except BrokenProcessPool:
        return None
    except KeyboardInterrupt:
        _stop(pool)
        raise
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def run_jobs(jobs: Sequence[Job], backend: str = "process", workers: int | None = None,
             ray_address: str | None = None, progress: Progress | None = None,
             pool: Workers | None = None) -> list[Result]:
    """Run every job; one result per job, in job order.

    Args:
        jobs: the sweep.
        backend: ``process`` (a pool of ``workers`` local processes) or ``ray``.
        workers: parallel episodes (default: the cores); for Ray, the CPUs of the local cluster
            it starts, or the cap on episodes in flight on a cluster at ``ray_address``.
        ray_address: a Ray cluster to connect to; None starts a local one (Ray only).
        progress: called with each result as it arrives.
        pool: the started workers (``process`` only; see :class:`Workers`).
    """
    workers = workers or default_workers()
    note = progress or (lambda _r: None)
    if backend == "process":
        results = _run_pool(list(jobs), workers, note, None if pool is None else pool.take())
    elif backend == "ray":
        results = _run_ray(list(jobs), workers, ray_address, note)
    else:
        raise ConfigError(f"--backend must be one of {list(BACKENDS)}, got {backend!r}")
    return [results[j.index] for j in jobs]


def _crashed(job: Job, why: str) -> Result:
    return {"index": job.index, "error": f"the worker process crashed running {job.name} ({why})",
            "wall_s": 0.0}


def _run_pool(jobs: list[Job], workers: int, note: Progress,
              started: ProcessPoolExecutor | None = None) -> dict[int, Result]:
    """A spawned process pool (``started``, else a new one); after a worker dies, the jobs that
    were in its queue are re-run one at a time in a fresh process, so only the job that kills
    its process fails."""
    results: dict[int, Result] = {}
    todo, suspects = jobs, list[Job]()
    while todo or suspects:
        if suspects:  # isolate each job that was in flight when a worker died
            job = suspects.pop(0)
            lost = _pool_round([job], 1, results, note)
            for j in lost:
                results[j.index] = _crashed(j, "it died again when run alone")
                note(results[j.index])
            continue
        lost = _pool_round(todo, workers, results, note, started)
        started = None
        # the pool hands jobs out in order, at most workers + 1 ahead: those are the suspects
        suspects, todo = lost[:workers + 1], lost[workers + 1:]
    return results


@contextlib.contextmanager
def spawnable_main() -> Iterator[None]:
    """A spawned worker runs the parent's ``__main__`` file first; a script read from standard
    input (``python - <<EOF``) or given with ``-c`` has none (its ``__file__`` is ``<stdin>``),
    and every worker would die on it. Hide such a ``__file__`` while workers start."""
    main = sys.modules.get("__main__")
    path = getattr(main, "__file__", None)
    if main is None or path is None or os.path.isfile(path):
        yield
        return
    del main.__file__
    try:
        yield
    finally:
        main.__file__ = path


def _pool_round(jobs: list[Job], workers: int, results: dict[int, Result],
                note: Progress, started: ProcessPoolExecutor | None = None) -> list[Job]:
    """Run ``jobs`` in one pool; return the jobs whose worker died (none if the pool held)."""
    with spawnable_main():
        return _pool(jobs, started or _new_pool(min(workers, len(jobs))), results, note)


def _new_pool(workers: int) -> ProcessPoolExecutor:
    """A pool of spawned workers, each started by :func:`worker_init`."""
    return ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"),
                               initializer=worker_init, initargs=(os.getpid(),))


def _pool(jobs: list[Job], pool: ProcessPoolExecutor, results: dict[int, Result],
          note: Progress) -> list[Job]:
    lost: list[Job] = []
    try:
        futures: dict[Future[Result], Job] = {pool.submit(run_job, job): job for job in jobs}
        waiting = set(futures)
        while waiting:
            done, waiting = wait(waiting, return_when=FIRST_COMPLETED)
            for future in done:
                job = futures[future]
                try:
                    result = future.result()
                except BrokenProcessPool:
                    lost.append(job)
                    continue
                results[job.index] = result
                note(result)
    except BaseException:
        _stop(pool)
        raise
    pool.shutdown(wait=True)
    return sorted(lost, key=lambda j: j.index)


def worker_init(parent: int) -> None:
    """A pool worker's start: Ctrl-C is the parent's to handle (it stops the pool), and the
    worker dies with ``parent``, so a killed sweep leaves no worker (nor, once they are gone,
    multiprocessing's resource tracker) behind."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    die_with_parent(parent)


def die_with_parent(parent: int) -> None:
    """Exit this process when ``parent`` does: Linux's parent-death signal, and a thread that
    watches the parent for other systems (and for a parent gone before the signal was set)."""
    _set_parent_death_signal()
    if os.getppid() != parent:  # it died before the signal was set
        os._exit(1)
    threading.Thread(target=_watch_parent, args=(parent,), name="watch-parent",
                     daemon=True).start()


def _set_parent_death_signal() -> bool:
    """``prctl(PR_SET_PDEATHSIG, SIGKILL)``: the kernel kills this process when its parent dies
    (Linux only; False elsewhere or when it fails)."""
    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        return bool(libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0) == 0)
    except (OSError, AttributeError):  # no libc, or no prctl in it
        return False


def _watch_parent(parent: int) -> None:
    """Exit the process once ``parent`` is gone (this process is then another's child)."""
    while os.getppid() == parent:
        time.sleep(PARENT_POLL_S)
    os._exit(1)


def _stop(pool: ProcessPoolExecutor) -> None:
    """Cancel what has not started and terminate the workers (Ctrl-C, or an error of ours)."""
    processes = list(getattr(pool, "_processes", {}).values())  # no public handle on them
    pool.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        if process.is_alive():
            process.terminate()
    for process in processes:
        process.join(timeout=5)


def _run_ray(jobs: list[Job], workers: int, address: str | None,
             note: Progress) -> dict[int, Result]:
    """Ray tasks, at most ``2 * workers`` in flight; a task that raises or whose worker dies is
    a failed result."""
    ray = _import_ray()
    from ray.exceptions import RayError

    started = not ray.is_initialized()
    if started:
        if address:
            _connect(ray, address)
        else:
            ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False)
    remote = ray.remote(max_retries=0, num_cpus=1)(run_job)
    results: dict[int, Result] = {}
    queue = list(jobs)
    in_flight: dict[Any, Job] = {}
    try:
        while queue or in_flight:
            while queue and len(in_flight) < 2 * workers:
                job = queue.pop(0)
                in_flight[remote.remote(job)] = job
            ready, _ = ray.wait(list(in_flight), num_returns=1)
            for ref in ready:
                job = in_flight.pop(ref)
                try:
                    result = ray.get(ref)
                except RayError as err:
                    text = str(err).strip().splitlines()
                    result = {"index": job.index, "wall_s": 0.0,
                              "error": f"Ray: {type(err).__name__}: {text[-1] if text else ''}"}
                results[job.index] = result
                note(result)
    except BaseException:
        for ref in in_flight:
            ray.cancel(ref, force=True)
        raise
    finally:
        if started:
            ray.shutdown()
    return results


def check_backend(backend: str, ray_address: str | None = None) -> None:
    """Check a backend before a sweep starts.

    Raises:
        ConfigError: an unknown backend; for ``ray``: Ray not installed, or a cluster address
            that is malformed or does not answer (see :func:`check_ray_address`).
    """
    if backend not in BACKENDS:
        raise ConfigError(f"--backend must be one of {list(BACKENDS)}, got {backend!r}")
    if backend == "ray":
        _import_ray()
        if ray_address:
            check_ray_address(ray_address)


def _import_ray() -> Any:
    try:
        import ray
    except ImportError:
        raise ConfigError("--backend ray needs Ray: pip install -e '.[ray]' (or pip install "
                          "'embodied-pet[ray]')") from None
    return ray


def _connect(ray: Any, address: str) -> None:
    """``ray.init`` on the cluster at ``address`` once it answers (:func:`check_ray_address`);
    a failure is a ConfigError naming it."""
    check_ray_address(address)
    try:
        ray.init(address=address, log_to_driver=False)
    except (ConnectionError, TimeoutError, RuntimeError, ValueError) as exc:
        text = " ".join(str(exc).split())
        raise ConfigError(f"--ray-address {address!r}: Ray cannot connect to it: "
                          f"{type(exc).__name__}: {text}") from None


def check_ray_address(address: str, timeout: float = RAY_CONNECT_TIMEOUT_S) -> None:
    """Check that a Ray cluster's address accepts a connection within ``timeout`` seconds
    (``ray.init`` would wait for it for minutes).

    Args:
        address: ``host:port`` (the GCS), ``ray://host:port`` (the client server) or ``auto``
            (the cluster ``RAY_ADDRESS`` or the last ``ray start`` names).

    Raises:
        ConfigError: a malformed address, no cluster for ``auto``, or none answering.
    """
    endpoint = ray_endpoint(address)
    if endpoint is None:
        return
    host, port = endpoint
    try:
        socket.create_connection((host, port), timeout=timeout).close()
    except OSError as exc:
        why = (f"no answer within {timeout:g} s" if isinstance(exc, TimeoutError)
               else exc.strerror or str(exc))
        raise ConfigError(f"--ray-address {address!r}: no Ray cluster answers at {host}:{port} "
                          f"({why}); start one (ray start --head) or give a running cluster's "
                          "host:port or ray://host:port") from None


def ray_endpoint(address: str) -> tuple[str, int] | None:
    """The (host, port) ``ray.init(address=...)`` connects to first; None for ``local`` (a new
    cluster) or an ``auto`` that Ray resolves itself.

    Raises:
        ConfigError: a malformed address, or ``auto`` with no cluster to find.
    """
    if address == "local":
        return None
    if address == "auto":
        found = _auto_address()
        if found is None:
            return None
        address = found
    scheme = "ray://" if address.startswith("ray://") else ""
    rest = address[len(scheme):]
    if rest.startswith("["):  # [IPv6]:port
        host, _, tail = rest[1:].partition("]")
        port = tail[1:] if tail.startswith(":") else (None if not tail else "")
    elif rest.count(":") == 1:
        host, _, port = rest.partition(":")
    else:  # a bare host (or IPv6 address): the default port
        host, port = rest, None
    if not host or port == "" or (port is not None and not (port.isdigit()
                                                             and 0 < int(port) < 65536)):
        raise ConfigError(f"--ray-address {address!r} must be host:port, ray://host:port or auto "
                          "(e.g. 127.0.0.1:6379)")
    return host, RAY_PORTS[scheme] if port is None else int(port)


def _auto_address() -> str | None:
    """The cluster ``auto`` names (``RAY_ADDRESS``, else the last ``ray start``); None if this
    Ray cannot tell (its private helper moved), ConfigError if there is none."""
    try:
        from ray._private.services import canonicalize_bootstrap_address
    except ImportError:
        return None
    try:
        found = canonicalize_bootstrap_address("auto")
    except ConnectionError:
        raise ConfigError("--ray-address auto: no running Ray cluster found; start one (ray "
                          "start --head), set RAY_ADDRESS or give host:port") from None
    except ValueError as exc:
        raise ConfigError(f"--ray-address auto: {exc}") from None
    return str(found) if found else None
