"""Running a study on Exudyn's ``ParameterVariation``: one case (:func:`run_case`), the study
(:func:`run_study`), the sweep folder (marker, resume, ``fresh``), interrupts of every worker."""
from __future__ import annotations

import difflib
import json
import os
import re
import sys
import time
import traceback
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable

from railexu import interrupts
from railexu.defaults import limits
from railexu.errors import ScenarioError
from railexu.export.folder import (check_target, make_folder, read_marker, remove_railexu_folder,
                                   write_marker)
from railexu.study import Study, split_metric
from railexu.sweep.figure import metrics_figure
from railexu.sweep.results import (CASES, FIGURE, JOURNAL, RESULTS_CSV, STUDY_JSON, write_atomic,
                                   write_results_csv)


@dataclass(frozen=True)
class _Job:
    """What :func:`run_case` needs besides the case index (ParameterVariation's ``functionData``)."""

    study: Study
    out_dir: str
    keep_cases: bool
    master_pid: int
    mpi: bool
    limits: dict


@dataclass(kw_only=True)
class SweepOutcome:
    """What a sweep did.

    Attributes
    ----------
    out_dir : Path
        The output folder.
    cases : int
        Number of cases in the study.
    reused : int
        Cases already done before this run (resume), not run again.
    ran : int
        Cases run now.
    failed : int
        Cases recorded as failed (of all cases).
    workers : int
        Worker processes used (pool size or MPI worker ranks; 1: in this process).
    figure : Path or None
        metrics.png, unless no case succeeded.
    """

    out_dir: Path
    cases: int
    reused: int
    ran: int
    failed: int
    workers: int
    figure: Path | None

    @property
    def results_csv(self) -> Path:
        """Path of results.csv."""
        return self.out_dir / RESULTS_CSV


# --------------------------------------------------------------------------------------------------
# One case
# --------------------------------------------------------------------------------------------------


def case_name(study: Study, index: int) -> str:
    """``case-0007``: the name of case ``index``'s journal record and folder."""
    return f"case-{index:0{max(4, len(str(len(study.cases) - 1)))}d}"


def case_metrics(outcome: Any) -> dict[str, float]:
    """Every number of each model's summary.json, flattened to dotted names.

    Each model's numbers are prefixed by its name (``nonlinear.max_contact_force_N``); when the case
    ran a single model they are also given without the prefix (``max_contact_force_N``).

    Parameters
    ----------
    outcome : railexu.runner.RunOutcome
        The case's run (:func:`railexu.runner.run_scenario`).
    """
    from railexu.export.run import summary

    numbers: dict[str, float] = {}
    for model in outcome.results:
        flat = dict(_numbers({k: v for k, v in summary(outcome, model).items() if k != "spectra"}))
        numbers.update({f"{model}.{k}": v for k, v in flat.items()})
        if len(outcome.results) == 1:
            numbers.update(flat)
    return numbers


def _numbers(data: Any, prefix: str = "") -> Iterable[tuple[str, float]]:
    if hasattr(data, "__dataclass_fields__"):
        data = data.__dict__
    if isinstance(data, dict):
        for key, value in data.items():
            yield from _numbers(value, f"{prefix}{key}.")
    elif isinstance(data, (list, tuple)):
        for i, value in enumerate(data):
            yield from _numbers(value, f"{prefix}{i}.")
    elif isinstance(data, (int, float)) and not isinstance(data, bool):
        yield prefix[:-1], float(data)
    elif hasattr(data, "item") and getattr(data, "ndim", None) == 0:  # numpy scalar
        yield prefix[:-1], float(data.item())


def _pending_record(index: int) -> dict[str, Any]:
    return {"case": index, "status": "pending", "error": "", "traceback": "", "metrics": {}}


def run_case(parameter_set: dict[str, Any]) -> dict[str, Any]:
    """Run one case: the parameter function given to ParameterVariation.

    Parameters
    ----------
    parameter_set : dict
        ``{"case": index, "functionData": {"job": _Job}}``, as ParameterVariation passes it.

    Returns
    -------
    dict
        The case's record (also written to ``DIR/journal/``): ``case``, ``fingerprint``,
        ``parameters``, ``status`` (``"ok"`` or ``"failed"``), ``error`` (one line), ``traceback``,
        ``wall_time_s`` (s), ``metrics`` (see :func:`case_metrics`). Exceptions are caught and
        recorded, so one failing case never stops the study. An interruption (Ctrl-C, SIGTERM) is
        never recorded: the case stays pending. In this process it propagates; a worker process
        leaves once the case's clean-up is done (a pool's worker, terminated by its master) or
        returns a ``"pending"`` record, not journaled, and runs no further case (an MPI rank).
    """
    from railexu.export.run import write_run
    from railexu.runner import run_scenario

    index = int(parameter_set["case"])
    job: _Job = parameter_set["functionData"]["job"]
    worker = os.getpid() != job.master_pid
    if worker:
        interrupts.mark_worker()
        limits.update(job.limits)  # an MPI rank did not inherit the master's limits
    if interrupts.stopping():
        return _pending_record(index)
    study, out = job.study, Path(job.out_dir)
    folder = out / CASES / case_name(study, index)
    start = time.perf_counter()
    record: dict[str, Any] = {"case": index, "fingerprint": study.fingerprint(index),
                              "parameters": study.cases[index], "status": "ok", "error": "",
                              "traceback": "", "metrics": {}}
    try:
        with interrupts.handled(), interrupts.case():
            try:
                outcome = run_scenario(study.case_scenario(index))
                record["metrics"] = case_metrics(outcome)
                if job.keep_cases:
                    write_run(outcome, folder, overwrite=True)
            except Exception as exc:  # any failure of this case is its result, not the study's
                message = str(exc).strip().splitlines()
                record.update(status="failed",
                              error=f"{type(exc).__name__}: {message[0] if message else ''}",
                              traceback=traceback.format_exc(), metrics={})
            record["wall_time_s"] = time.perf_counter() - start
            with interrupts.deferred():
                if (not job.keep_cases or record["status"] == "failed") and read_marker(folder):
                    remove_railexu_folder(folder)  # never leave a folder of an earlier, other run
                write_atomic(out / JOURNAL / f"{case_name(study, index)}.json", json.dumps(record, indent=1))
    except interrupts.Interrupted as exc:
        if not worker:
            raise
        if not job.mpi:
            raise SystemExit(exc.exit_status) from None  # Pool.terminate(): clean-up done, leave
        return _pending_record(index)  # not journaled; the master is stopping (it was signalled too)
    return record


# --------------------------------------------------------------------------------------------------
# The sweep folder
# --------------------------------------------------------------------------------------------------

_TEMPORARY_FILE = re.compile(r"^\..+\.[0-9]+\.[0-9a-f]{32}\.tmp(\.png)?$")
_CASE_RECORD = re.compile(r"^case-[0-9]+\.json$")
_CASE_FOLDER = re.compile(r"^case-[0-9]+$")


def open_sweep_folder(out_dir: str | Path, fresh: bool = False) -> Path:
    """The sweep folder at ``out_dir``: created (with railexu's marker), or an earlier sweep's folder
    to resume. ``fresh`` removes what railexu wrote there (records, case folders, results, figure),
    and nothing else. Any other existing path is refused (:func:`railexu.export.folder.check_target`).
    """
    out = check_target(out_dir, "sweep")
    if not out.exists():
        make_folder(out, out_dir)
        write_marker(out, "sweep")
        return out
    if fresh:
        with interrupts.deferred():
            _forget(out)
    return out


def _forget(out: Path) -> None:
    """Remove what a sweep wrote in ``out``: journal records, marked case folders, results.csv,
    metrics.png, study.json and its temporary files; a file of the user's there stays."""
    for name in (RESULTS_CSV, FIGURE, STUDY_JSON):
        (out / name).unlink(missing_ok=True)
    for folder, pattern in ((out / JOURNAL, _CASE_RECORD), (out / CASES, _CASE_FOLDER), (out, None)):
        if not folder.is_dir():
            continue
        for entry in folder.iterdir():
            if _TEMPORARY_FILE.match(entry.name) and entry.is_file():
                entry.unlink()
            elif pattern is _CASE_RECORD and pattern.match(entry.name) and entry.is_file():
                entry.unlink()
            elif pattern is _CASE_FOLDER and pattern.match(entry.name) and read_marker(entry):
                remove_railexu_folder(entry)
        if folder != out and not any(folder.iterdir()):
            folder.rmdir()


# --------------------------------------------------------------------------------------------------
# The study
# --------------------------------------------------------------------------------------------------


def run_study(study: Study, out_dir: str | Path, *, workers: int = 1, mpi: bool = False,
              keep_cases: bool = False, fresh: bool = False, progress: bool = True) -> SweepOutcome:
    """Run every case of ``study`` not yet done in ``out_dir``, then write results.csv and the figure.

    Parameters
    ----------
    study : Study
        From :func:`railexu.study.load_study`.
    out_dir : str or Path
        Output folder: created, or an earlier sweep's folder, whose records are reused (see
        :func:`open_sweep_folder`).
    workers : int
        Worker processes of ParameterVariation's multiprocessing pool; 1 runs the cases in this
        process. Ignored with ``mpi``.
    mpi : bool
        Run the cases on the MPI worker ranks (ParameterVariation's ``useMPI``); needs the launch
        ``mpiexec -n N python -m mpi4py.futures ...`` with N >= 2.
    keep_cases : bool
        Also write each case's results folder to ``out_dir/cases/``.
    fresh : bool
        Forget earlier runs in ``out_dir`` (what railexu wrote there) and run every case.
    progress : bool
        Show a progress bar (tqdm, on stderr) and one line on what is run.

    Returns
    -------
    SweepOutcome

    Raises
    ------
    ScenarioError
        ``workers`` < 1; an ``out_dir`` railexu may not write; ``mpi`` without mpi4py or without the
        mpi4py.futures launch; a metric that no successful case produced (raised after results.csv
        is written).
    railexu.interrupts.Interrupted
        On Ctrl-C or SIGTERM, after results.csv is written with every case recorded so far (the
        others pending: the next run resumes from there).
    """
    from exudyn.processing import ParameterVariation

    import railexu.export.run  # noqa: F401  imported before the pool forks: not once per worker
    import railexu.runner  # noqa: F401

    if workers < 1:
        raise ScenarioError("--workers", workers, "an integer >= 1")
    pool_size = _mpi_workers() if mpi else workers
    out = open_sweep_folder(out_dir, fresh)
    write_atomic(out / STUDY_JSON, json.dumps(_study_info(study), indent=1))

    done = _done_cases(study, out, keep_cases)
    pending = [i for i in range(len(study.cases)) if i not in done]
    pool_size = min(pool_size, max(1, len(pending))) if not mpi else pool_size
    if progress:
        where = (f"on {pool_size} MPI worker rank(s)" if mpi else
                 f"on {pool_size} worker processes" if pool_size > 1 else "in this process")
        print(f"railexu sweep: {len(study.cases)} cases, {len(done)} done already, {len(pending)} to run "
              f"{where}", file=sys.stderr, flush=True)
    job = {"job": _Job(study=study, out_dir=str(out), keep_cases=keep_cases, master_pid=os.getpid(),
                       mpi=mpi, limits=dict(limits))}
    try:
        with interrupts.handled():
            if pending:
                # ParameterVariation is given one parameter, the case index, rather than the study's
                # own parameters: only the cases not yet done are run (resume), zipped studies are not
                # a grid, and values such as contact.model = "linear" are strings that its
                # (start, end, n) tuples and float/int casting cannot carry. Each case is looked up
                # by its index in run_case. Interrupted, the pool is terminated (ParameterVariation's
                # `with Pool()`), and MPI ranks are stopped by the abort of `python -m mpi4py.futures`.
                serial = pool_size == 1 and not mpi
                function = _with_progress_bar(len(pending)) if serial and progress else run_case
                _, returned = ParameterVariation(
                    function, {"case": pending}, parameterFunctionData=job,
                    useMultiProcessing=not serial, numberOfThreads=pool_size, useMPI=mpi,
                    showProgress=progress and not serial)
                for record in returned:
                    # each case wrote its record as it ended (what a resume after an interruption
                    # reads); written again from the master, for ranks that do not share the folder
                    if record["status"] != "pending":
                        write_atomic(out / JOURNAL / f"{case_name(study, record['case'])}.json",
                                     json.dumps(record, indent=1))
                if any(r["status"] == "pending" for r in returned):  # a worker rank was interrupted
                    raise interrupts.Interrupted()
    finally:
        # after an interruption too: results.csv holds every case recorded so far
        with interrupts.deferred():
            records = _records(study, out)
            write_results_csv(out / RESULTS_CSV, study, records)
    figure = metrics_figure(study, records, out / FIGURE)
    outcome = SweepOutcome(out_dir=out, cases=len(study.cases), reused=len(done), ran=len(pending),
                           failed=sum(r["status"] == "failed" for r in records.values()),
                           workers=pool_size, figure=figure)
    _check_metrics_produced(study, records)
    return outcome


def _with_progress_bar(total: int):
    """run_case with a tqdm bar, for the serial path (ParameterVariation shows none there)."""
    from tqdm import tqdm

    bar = tqdm(total=total, unit="case")

    def function(parameter_set: dict[str, Any]) -> dict[str, Any]:
        try:
            record = run_case(parameter_set)
        except BaseException:
            bar.close()
            raise
        bar.update()
        if bar.n == total:
            bar.close()
        return record

    return function


def _mpi_workers() -> int:
    """Number of MPI worker ranks; a clear error unless launched under ``python -m mpi4py.futures``."""
    try:
        from mpi4py import MPI
        from mpi4py.futures import _core
    except (ImportError, RuntimeError) as exc:
        raise ScenarioError("--mpi", None, f"needs mpi4py and an MPI library (pip install "
                                           f"'railexu[mpi]'): {exc}") from None
    size = MPI.COMM_WORLD.Get_size()
    # SharedPool is set on rank 0 by `python -m mpi4py.futures`, which keeps ranks 1..N-1 as the
    # static pool MPIPoolExecutor uses; without it every rank would run the whole study
    if size < 2 or getattr(_core, "SharedPool", None) is None:
        found = ("1 MPI process" if size < 2 else
                 f"{size} MPI processes, not started by python -m mpi4py.futures")
        raise ScenarioError("--mpi", found,
                            "needs the launch mpiexec -n N python -m mpi4py.futures -m railexu sweep "
                            "STUDY --out DIR --mpi, N >= 2 (rank 0 runs the study, ranks 1..N-1 the cases)")
    return size - 1


def _study_info(study: Study) -> dict[str, Any]:
    import exudyn as exu

    import railexu

    return {"study": str(study.source) if study.source else None, "base": str(study.base_path),
            "combine": study.combine, "parameters": {p.path: list(p.values) for p in study.parameters},
            "metrics": list(study.metrics), "cases": len(study.cases),
            "versions": {"railexu": railexu.__version__, "exudyn": exu.config.Version()}}


def _records(study: Study, out: Path) -> dict[int, dict[str, Any]]:
    """The journal's records of this study's cases (a record of another scenario is not this case's)."""
    records = {}
    for index in range(len(study.cases)):
        path = out / JOURNAL / f"{case_name(study, index)}.json"
        try:
            record = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            continue
        if record.get("fingerprint") == study.fingerprint(index) and record.get("status") in ("ok", "failed"):
            records[index] = record
    return records


def _done_cases(study: Study, out: Path, keep_cases: bool) -> set[int]:
    """Cases recorded as ok (with their folder, if ``keep_cases``); failed cases are run again."""
    return {i for i, r in _records(study, out).items() if r["status"] == "ok"
            and (not keep_cases or (out / CASES / case_name(study, i) / "summary.json").is_file())}


def _check_metrics_produced(study: Study, records: dict[int, dict[str, Any]]) -> None:
    """Every metric of the study must be produced by at least one successful case (if any succeeded)."""
    ok = [r for r in records.values() if r["status"] == "ok"]
    if not ok:
        return
    produced = set().union(*(r["metrics"] for r in ok))
    for name in study.metrics:
        if name not in produced:
            close = difflib.get_close_matches(name, sorted(produced), n=3)
            hint = (f" (close: {', '.join(close)})" if close else
                    " (its contact-model prefix names a model no case ran)" if split_metric(name)[0] else "")
            raise ScenarioError("[study] metrics", name,
                                f"not produced by any successful case{hint}; results.csv is written "
                                f"without it, and every number is kept in {JOURNAL}/: fix the name and "
                                f"run again, nothing is recomputed")
