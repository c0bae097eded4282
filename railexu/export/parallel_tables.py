"""A run's large CSV tables written by forked worker processes while this process draws the figures.

A train's stored histories are hundreds of megabytes of text (an 8-coach passage: 35 files,
815 MB); formatting them is the largest part of writing its results. :func:`write_tables` shares
the tables among ``jobs`` processes: ``jobs - 1`` forked workers (each inherits the arrays, nothing
is sent to them) and this process, which first does its other work (``alongside``: the figures and
the small files), then takes tables too. A table is taken by one process from a shared counter,
largest first, and written by :func:`railexu.export.tables.write_csv`: the same bytes as a serial
write.

``jobs`` defaults to ``RAILEXU_JOBS`` (as for a train's vehicles), else the processors this
process may use when the tables hold at least :data:`PARALLEL_MIN_NUMBERS` numbers, else 1
(everything in this process: forking would cost more than it saves); always 1 in a pool's worker
process (a sweep's case), which multiprocessing does not let start processes of its own, and
where processes cannot be forked (Windows).

Failures and interrupts: a worker's exception (a full disk) comes back to this process and is
raised there, as the serial write would raise it; the other processes take no further table.
Ctrl-C reaches the whole process group: the workers ignore it (:mod:`railexu.interrupts`) and this
process raises :class:`~railexu.interrupts.Interrupted`; a SIGTERM reaches this process alone.
Either way it terminates the workers (SIGTERM: each leaves at once, a file it was writing left
half-written in the temporary folder) and waits for them to end before the exception goes on, so
:func:`railexu.export.folder.atomic_folder` removes the temporary folder with every file in it
after the last worker has stopped writing: never a half-written results folder.
"""
from __future__ import annotations

import multiprocessing
import pickle
from functools import partial
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np

from railexu import interrupts
from railexu.processes import worker_count
from railexu.export.tables import write_csv

#: Below this much work, in numbers (about 0.17 s of formatting, or a figure and a half), the tables
#: and tasks are written by this process alone: a forked worker costs some 20-35 ms to start and to
#: end, so from two figures on (a one-wheel run's contact force and its spectrum) sharing them pays.
PARALLEL_MIN_NUMBERS = 500_000

#: A table to write: its path, column names and equal-length columns.
Table = tuple[Path, Sequence[str], Sequence[np.ndarray]]
#: Any other file to write: its weight (numbers, comparable with a table's) and what writes it.
Task = tuple[int, Callable[[], Any]]
#: The weight of a figure among the tables: about the cost of formatting 300,000 numbers (0.1 s).
FIGURE_WEIGHT = 300_000

_shared: dict[str, Any] = {}  # what the forked workers inherit: the tables and the shared counter


def table_numbers(table: Table) -> int:
    """How many numbers ``table`` holds."""
    _, _, data = table
    return sum(int(np.size(column)) for column in data)


def table_jobs(tables: Sequence[Table], jobs: int | None = None) -> int:
    """The number of processes for ``tables`` (see the module docstring), at most one per table.

    Raises
    ------
    ScenarioError
        ``RAILEXU_JOBS`` (or ``jobs``) is not a whole number >= 1.
    """
    return _jobs_for([table_numbers(t) for t in tables], jobs)


def _jobs_for(weights: Sequence[int], jobs: int | None) -> int:
    """The processes for pieces of work of these weights (numbers): several from
    :data:`PARALLEL_MIN_NUMBERS` in all, at most one a piece."""
    return worker_count(jobs, sum(weights) >= PARALLEL_MIN_NUMBERS, len(weights))


def write_tables(tables: Sequence[Table], alongside: Callable[[], Any] | None = None,
                 jobs: int | None = None, tasks: Sequence[Task] = ()) -> Any:
    """Write every table with :func:`railexu.export.tables.write_csv`, and run every task (a
    figure, an HDF5 file: any other file of the run), in ``jobs`` processes.

    Parameters
    ----------
    tables : sequence of (path, columns, data)
        The tables (their folders must exist).
    alongside : callable, optional
        Run by this process while the workers write (then it writes tables too).
    jobs : int, optional
        Processes, this one included (see :func:`table_jobs`; the tasks' weights count as numbers).
    tasks : sequence of (weight, callable)
        Further files to write, taken as the tables are, heaviest first.

    Returns
    -------
    Any
        What ``alongside`` returned (None without it).
    """
    work = [(table_numbers(t), partial(write_csv, *t)) for t in tables] + list(tasks)
    order = [run for _, run in sorted(work, key=lambda w: w[0], reverse=True)]  # largest first: all end together
    jobs = _jobs_for([w for w, _ in work], jobs)
    if jobs == 1:
        done = alongside() if alongside is not None else None
        for run in order:
            run()
        return done
    context = multiprocessing.get_context("fork")
    _shared.update(tables=order, counter=context.Value("i", 0))
    try:
        with interrupts.handled():  # installed before the fork: the workers inherit railexu's handlers
            pool = context.Pool(jobs - 1)
            try:
                pending = [pool.apply_async(_write_in_worker) for _ in range(jobs - 1)]
                done = alongside() if alongside is not None else None
                _write_claimed()
                for result in pending:
                    result.get()
                pool.close()
            except BaseException:
                pool.terminate()  # SIGTERM to every worker; join() below waits until each has ended
                raise
            finally:
                pool.join()
    finally:
        _shared.clear()
    return done


def _write_claimed() -> None:
    """Take the next table from the shared counter and write it, until none is left."""
    tables, counter = _shared["tables"], _shared["counter"]
    try:
        while True:
            with counter.get_lock():
                index = counter.value
                counter.value = index + 1
            if index >= len(tables):
                return
            tables[index]()
    except Exception:
        with counter.get_lock():  # the others take no further table
            counter.value = len(tables)
        raise


def _write_in_worker() -> None:
    """:func:`_write_claimed` in a pool's worker: a SIGTERM (the master terminating the pool)
    makes it leave at once; an exception goes back to the master (as a plain one if it cannot be
    pickled, which would hang the pool)."""
    try:
        _write_claimed()
    except interrupts.Interrupted as exc:
        raise SystemExit(exc.exit_status) from None
    except Exception as exc:
        try:
            pickle.loads(pickle.dumps(exc))
        except Exception:
            raise RuntimeError(f"{type(exc).__name__}: {exc}") from None
        raise
