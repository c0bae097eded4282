"""How many worker processes railexu may start: one rule for a train's vehicles
(:mod:`railexu.vehicles_apart`) and for a run's large tables (:mod:`railexu.export.parallel_tables`).

- ``RAILEXU_JOBS`` (a whole number >= 1), when set, is the number asked for; else the caller's own
  default (the processors this process may use when the work is large enough to be worth a
  process, else 1);
- inside a pool's worker (e.g. one case of a parallel sweep: a daemonic process, which may not
  have children) and where there is no ``fork`` start method (Windows) it is always 1.
"""
from __future__ import annotations

import multiprocessing
import os
from typing import Any, Callable, Sequence

from railexu.errors import ScenarioError

#: The environment variable that sets the number of worker processes.
JOBS_VARIABLE = "RAILEXU_JOBS"
#: From this many wheel-samples (wheels x samples: a train's passage) a run's per-wheel
#: post-processing (the receiver convolution, the force spectra) is shared among processes.
PARALLEL_MIN_WHEEL_SAMPLES = 4_000_000


def processors() -> int:
    """The processors this process may use."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)


def may_start_processes() -> bool:
    """False inside a daemonic process (a pool's worker) or without the ``fork`` start method."""
    return not multiprocessing.current_process().daemon and "fork" in multiprocessing.get_all_start_methods()


def worker_count(jobs: int | None, large: bool, most: int) -> int:
    """The number of worker processes for a piece of work.

    Parameters
    ----------
    jobs : int, optional
        Asked for by the caller; default ``RAILEXU_JOBS``, else :func:`processors` when ``large``,
        else 1.
    large : bool
        Whether the work is worth more than one process by default.
    most : int
        Never more than this (the vehicles, the tables).

    Raises
    ------
    ScenarioError
        ``RAILEXU_JOBS`` (or ``jobs``) is not a whole number >= 1.
    """
    if jobs is None:
        text = os.environ.get(JOBS_VARIABLE, "").strip()
        if text:
            try:
                jobs = int(text)
            except ValueError:
                jobs = text  # refused below, as written
        else:
            jobs = processors() if large else 1
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise ScenarioError(f"environment variable {JOBS_VARIABLE}", jobs, "a whole number >= 1 (worker processes)")
    if not may_start_processes():
        return 1
    return max(1, min(jobs, most))


_work: dict[str, Any] = {}  # what forked workers of :func:`map_forked` inherit


def map_forked(function: Callable[[Any], Any], items: Sequence[Any], jobs: int) -> list[Any]:
    """``[function(item) for item in items]``, the items shared among ``jobs`` processes: this one
    and ``jobs - 1`` forked workers (which inherit ``function`` and ``items``; only the results
    travel, pickled). Interrupts as for a train's vehicles (:mod:`railexu.interrupts`): the handlers
    are installed before the fork, an interrupt or an error terminates the workers and waits for
    them before it goes on."""
    from railexu import interrupts

    if jobs <= 1 or len(items) <= 1:
        return [function(item) for item in items]
    context = multiprocessing.get_context("fork")
    _work.update(function=function, items=list(items))
    try:
        with interrupts.handled():
            pool = context.Pool(jobs - 1)
            try:
                pending = pool.map_async(_call_in_worker, range(1, len(items)), chunksize=1)
                first = function(items[0])
                results = [first, *pending.get()]
                pool.close()
            except BaseException:
                pool.terminate()
                raise
            finally:
                pool.join()
    finally:
        _work.clear()
    return results


def _call_in_worker(index: int) -> Any:
    """One item of :func:`map_forked` in a worker: a SIGTERM from the master makes it leave quietly."""
    from railexu import interrupts

    try:
        return _work["function"](_work["items"][index])
    except interrupts.Interrupted as exc:
        raise SystemExit(exc.exit_status) from None


__all__ = ["JOBS_VARIABLE", "PARALLEL_MIN_WHEEL_SAMPLES", "map_forked", "may_start_processes", "processors", "worker_count"]
