"""Runs the jobs of a sweep: a local process pool (the default) or Ray (one machine or a cluster).

Both return one result per job, ordered by job index, whatever the number of workers or the order
in which episodes finish, so the sweep's files are identical for any worker count. A job that
raises is a failed result (:func:`~embodied_pet.validate.jobs.run_job` catches it); a worker
process that dies is found and its job becomes a failed result too; Ctrl-C stops every worker.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import sys
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any

from embodied_pet.errors import ConfigError
from embodied_pet.validate.jobs import Job, run_job

BACKENDS = ("process", "ray")
Result = dict[str, Any]
Progress = Callable[[Result], None]


def default_workers() -> int:
    """The cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def run_jobs(jobs: Sequence[Job], backend: str = "process", workers: int | None = None,
             ray_address: str | None = None, progress: Progress | None = None) -> list[Result]:
    """Run every job; one result per job, in job order.

    Args:
        jobs: the sweep.
        backend: ``process`` (a pool of ``workers`` local processes) or ``ray``.
        workers: parallel episodes (default: the cores); for Ray, the CPUs of the local cluster
            it starts, or the cap on episodes in flight on a cluster at ``ray_address``.
        ray_address: a Ray cluster to connect to; None starts a local one (Ray only).
        progress: called with each result as it arrives.
    """
    workers = workers or default_workers()
    note = progress or (lambda _r: None)
    if backend == "process":
        results = _run_pool(list(jobs), workers, note)
    elif backend == "ray":
        results = _run_ray(list(jobs), workers, ray_address, note)
    else:
        raise ConfigError(f"--backend must be one of {list(BACKENDS)}, got {backend!r}")
    return [results[j.index] for j in jobs]


def _crashed(job: Job, why: str) -> Result:
    return {"index": job.index, "error": f"the worker process crashed running {job.name} ({why})",
            "wall_s": 0.0}


def _run_pool(jobs: list[Job], workers: int, note: Progress) -> dict[int, Result]:
    """A spawned process pool; after a worker dies, the jobs that were in its queue are re-run
    one at a time in a fresh process, so only the job that kills its process fails."""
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
        lost = _pool_round(todo, workers, results, note)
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
                note: Progress) -> list[Job]:
    """Run ``jobs`` in one pool; return the jobs whose worker died (none if the pool held)."""
    with spawnable_main():
        return _pool(jobs, workers, results, note)


def _pool(jobs: list[Job], workers: int, results: dict[int, Result],
          note: Progress) -> list[Job]:
    pool = ProcessPoolExecutor(max_workers=min(workers, len(jobs)),
                               mp_context=multiprocessing.get_context("spawn"))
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
    try:
        import ray
        from ray.exceptions import RayError
    except ImportError:
        raise ConfigError("--backend ray needs Ray: pip install -e '.[ray]' (or pip install "
                          "'embodied-pet[ray]')") from None
    started = not ray.is_initialized()
    if started:
        if address:
            ray.init(address=address, log_to_driver=False)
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
