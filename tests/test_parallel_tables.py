"""Large tables written by forked workers: the serial bytes, a worker's error raised in the master,
and Ctrl-C / SIGTERM leaving no half-written folder and no process behind."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from railexu.export.parallel_tables import table_jobs, write_tables
from railexu.export.tables import write_csv
from tests.test_safety_interrupts import assert_no_process_left


def tables_in(folder: Path, count: int = 5, rows: int = 3000) -> list:
    rng = np.random.default_rng(4)
    return [(folder / f"table{i}.csv", ["time_s", "force_N", "displacement_m"],
             [np.arange(rows) * 5e-5, 6e4 + rng.normal(size=rows), rng.normal(size=rows) * 1e-4])
            for i in range(count)]


def test_two_processes_write_the_bytes_one_writes(tmp_path):
    (tmp_path / "serial").mkdir()
    (tmp_path / "parallel").mkdir()
    for path, columns, data in tables_in(tmp_path / "serial"):
        write_csv(path, columns, data)
    drawn = write_tables(tables_in(tmp_path / "parallel"), alongside=lambda: "figures", jobs=2)
    assert drawn == "figures"  # what the master did meanwhile comes back
    for i in range(5):
        name = f"table{i}.csv"
        assert (tmp_path / "parallel" / name).read_bytes() == (tmp_path / "serial" / name).read_bytes()


def test_a_workers_error_is_raised_in_the_master(tmp_path):
    tables = tables_in(tmp_path)
    # the largest table (taken first, by the worker: the master first runs its ``alongside``)
    # goes to a folder that does not exist
    tables[0] = (tmp_path / "missing folder" / "table0.csv", tables[0][1], [np.arange(30000) * 5e-5] * 3)
    with pytest.raises(FileNotFoundError, match="missing folder"):
        write_tables(tables, alongside=lambda: time.sleep(0.5), jobs=2)


def test_small_tables_stay_in_this_process_and_the_jobs_variable_is_checked(tmp_path, monkeypatch):
    monkeypatch.delenv("RAILEXU_JOBS", raising=False)
    assert table_jobs(tables_in(tmp_path)) == 1  # 45,000 numbers: forking would cost more
    monkeypatch.setenv("RAILEXU_JOBS", "2")
    assert table_jobs(tables_in(tmp_path)) == 2
    monkeypatch.setenv("RAILEXU_JOBS", "two")
    from railexu.errors import ScenarioError

    with pytest.raises(ScenarioError, match="RAILEXU_JOBS.*two"):
        table_jobs(tables_in(tmp_path))


def test_a_one_wheel_runs_two_figures_are_drawn_beside_its_history_but_the_history_alone_is_not(monkeypatch):
    # 1 s of one wheel stored at 20 kHz: time_history.csv of some 200,000 numbers, and its contact
    # force and force spectrum figures (0.15-0.2 s each: two processes take 0.35 s off 0.48 s)
    from railexu import processes
    from railexu.export.parallel_tables import FIGURE_WEIGHT, _jobs_for

    monkeypatch.delenv("RAILEXU_JOBS", raising=False)
    monkeypatch.setattr(processes, "processors", lambda: 2)
    assert _jobs_for([200_000, FIGURE_WEIGHT, FIGURE_WEIGHT], None) == 2
    assert _jobs_for([200_000], None) == 1  # [output] figures = false: forking would cost more


def _jobs_asked_for_two(folder):
    os.environ["RAILEXU_JOBS"] = "2"
    return table_jobs(tables_in(Path(folder)))


def test_a_pool_worker_writes_its_tables_itself(tmp_path):
    # a sweep's case runs in a daemonic pool worker, which may not start processes of its own
    import multiprocessing

    with multiprocessing.get_context("fork").Pool(1) as pool:
        assert pool.apply(_jobs_asked_for_two, (str(tmp_path),)) == 1


WRITER = """
import sys
import numpy as np
from railexu import interrupts
from railexu.export.folder import atomic_folder
from railexu.export.parallel_tables import write_tables

data = [list(np.random.default_rng(i).normal(size=(3, 600000))) for i in range(8)]
try:
    with interrupts.handled(), atomic_folder(sys.argv[1], "run") as work:
        print("writing", flush=True)
        write_tables([(work / f"t{i}.csv", ["a_m", "b_m", "c_m"], d) for i, d in enumerate(data)], jobs=2)
except interrupts.Interrupted as exc:
    print("railexu: interrupted", file=sys.stderr)
    sys.exit(exc.exit_status)
"""


@pytest.mark.parametrize("signum,group", [(signal.SIGTERM, False), (signal.SIGINT, True)])
def test_a_signal_while_workers_write_leaves_no_folder_and_no_process(tmp_path, signum, group):
    # SIGTERM to the master alone (a scheduler), SIGINT to the whole group (a terminal's Ctrl-C):
    # 8 tables of 1.8 million numbers take seconds; the signal comes half a second in
    process = subprocess.Popen([sys.executable, "-c", WRITER, str(tmp_path / "out")], cwd=tmp_path,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        assert process.stdout.readline().strip() == "writing"
        time.sleep(0.5)
        (os.killpg if group else os.kill)(process.pid, signum)
        status = process.wait(timeout=60)
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
    assert status == 128 + signum, process.stderr.read()
    assert process.stderr.read().strip().splitlines() == ["railexu: interrupted"]
    assert list(tmp_path.iterdir()) == []  # no results folder, no temporary one
    assert_no_process_left(process)  # no worker outlives the master
