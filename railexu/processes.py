"""How many worker processes railexu may start: one rule for a train's vehicles
(:mod:`railexu.vehicles_apart`) and for a run's large tables (:mod:`railexu.export.parallel_tables`).

- ``RAILEXU_JOBS`` (a whole number >= 1), when set, is the number asked for; else the caller's own
  default (the processors this process may use when the work is large enough to be worth a
  process, else 1);
- inside a pool's worker (e.g. one case of a parallel sweep: a daemonic process, which may not
  have children) and where there is no ``fork`` start method (Windows) it is always 1.
"""
from __future__ import annotations

import mmap
import multiprocessing
import os
import pickle
import shutil
import tempfile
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


#: The name start of the folders workers hand large results back through (:func:`to_shared_file`).
SHARED_PREFIX = "railexu-shared-"
#: Byte alignment of each array in a shared file (a cache line: aligned numpy arrays).
_ALIGN = 64

_work: dict[str, Any] = {}  # what forked workers of :func:`map_forked` inherit


def shared_root() -> str:
    """Where workers' result files go: ``/dev/shm`` (memory) where there is one, else the
    temporary folder of :mod:`tempfile`."""
    return "/dev/shm" if os.path.isdir("/dev/shm") else tempfile.gettempdir()


def to_shared_file(value: Any, path: str) -> tuple[bytes, str, list[tuple[int, int]]]:
    """Hand ``value`` back from a worker without sending its arrays through a pipe: pickled with
    its contiguous arrays out of band (pickle protocol 5), the arrays written to ``path`` (a file in
    :func:`shared_root`); what :func:`from_shared_file` rebuilds it from: (pickle, path,
    [(offset, bytes)] per array). (A coach's passage is 340 MB of histories: through the pool's pipe
    that was a pickle, a transfer and an unpickle on the cores the other workers were solving on.)"""
    buffers: list[pickle.PickleBuffer] = []
    data = pickle.dumps(value, protocol=5, buffer_callback=buffers.append)
    spans = []
    with open(path, "wb") as f:
        for buffer in buffers:
            raw = buffer.raw()
            offset = -(-f.tell() // _ALIGN) * _ALIGN
            f.seek(offset)
            f.write(raw)
            spans.append((offset, raw.nbytes))
    return data, path, spans


def from_shared_file(data: bytes, path: str, spans: list[tuple[int, int]]) -> Any:
    """The value :func:`to_shared_file` wrote: its arrays are the file's pages, mapped
    copy-on-write (writable; a page is copied only if written, never otherwise); the file is
    unlinked once mapped."""
    try:
        with open(path, "rb") as f:
            size = os.fstat(f.fileno()).st_size
            mapped = mmap.mmap(f.fileno(), size, access=mmap.ACCESS_COPY) if size else bytearray()
    finally:
        os.unlink(path)
    view = memoryview(mapped)
    return pickle.loads(data, buffers=[view[offset:offset + nbytes] for offset, nbytes in spans])


def map_forked(function: Callable[[Any], Any], items: Sequence[Any], jobs: int, *, shared: bool = False) -> list[Any]:
    """``[function(item) for item in items]``, the items shared among ``jobs`` forked worker
    processes, one at a time in order as each frees up, while this one waits (the workers inherit
    ``function`` and ``items``; only the results travel: pickled through the pool, or with
    ``shared`` through files of :func:`to_shared_file`, for results of large arrays). Interrupts as
    for a train's vehicles (:mod:`railexu.interrupts`): the handlers are installed before the fork,
    an interrupt or an error terminates the workers and waits for them before it goes on; the
    shared folder, railexu's own, is removed in every case."""
    from railexu import interrupts

    if jobs <= 1 or len(items) <= 1:
        return [function(item) for item in items]
    context = multiprocessing.get_context("fork")
    folder = tempfile.mkdtemp(prefix=SHARED_PREFIX, dir=shared_root()) if shared else None
    _work.update(function=function, items=list(items), folder=folder)
    try:
        with interrupts.handled():
            pool = context.Pool(jobs)
            try:
                results = pool.map(_call_in_worker, range(len(items)), chunksize=1)
                if shared:
                    results = [from_shared_file(*r) for r in results]
                pool.close()
            except BaseException:
                pool.terminate()
                raise
            finally:
                pool.join()
    finally:
        _work.clear()
        if folder is not None:
            shutil.rmtree(folder, ignore_errors=True)
    return results


def _call_in_worker(index: int) -> Any:
    """One item of :func:`map_forked` in a worker: a SIGTERM from the master makes it leave quietly."""
    from railexu import interrupts

    try:
        value = _work["function"](_work["items"][index])
        if _work["folder"] is None:
            return value
        return to_shared_file(value, os.path.join(_work["folder"], f"item{index}.bin"))
    except interrupts.Interrupted as exc:
        raise SystemExit(exc.exit_status) from None
    except Exception as exc:
        try:  # the pool sends it back pickled; one that cannot be rebuilt would hang the pool
            pickle.loads(pickle.dumps(exc))
        except Exception:
            raise RuntimeError(f"{type(exc).__name__}: {exc}") from None
        raise


__all__ = ["JOBS_VARIABLE", "PARALLEL_MIN_WHEEL_SAMPLES", "SHARED_PREFIX", "from_shared_file", "map_forked",
           "may_start_processes", "processors", "shared_root", "to_shared_file", "worker_count"]
