"""Ctrl-C and SIGTERM while a train's vehicles are solved in two worker processes: the same one line,
exit status 130 / 143, no folder and no process left, as for a run in one process."""
from __future__ import annotations

import signal
import time
import tomllib

import pytest

from railexu.defaults import harmonic_scenario_path
from tests.conftest import toml_text
from tests.test_train_condensed import shared_folders
from tests.test_safety_interrupts import (EXIT, assert_no_process_left, imported, railexu_command, railexu_lines,
                                          start, stop, temporaries, wait_for)


def two_coach_scenario(folder, duration: float):
    """Two Manchester coaches on the harmonic scenario's track and rail wave, ``duration`` s."""
    with open(harmonic_scenario_path(), "rb") as f:
        data = tomllib.load(f)
    del data["vehicle"]
    data["train"] = {"speed_kmh": 100.0, "vehicles": ["manchester_coach", "manchester_coach"]}
    data["solver"]["duration"] = duration
    data["contact"]["model"] = "nonlinear"
    path = folder / "train.toml"
    path.write_text(toml_text(data))
    return path


@pytest.mark.parametrize("signum, group", [(signal.SIGINT, True), (signal.SIGTERM, False)])
def test_a_signal_while_two_processes_solve_a_train_stops_it_with_one_line_and_no_folder(tmp_path, signum,
                                                                                         group):
    # Ctrl-C reaches the whole process group (master and workers), a kill only the master
    path = two_coach_scenario(tmp_path, 4.0)  # 4e5 steps a coach: far longer than the wait below
    shared = shared_folders()
    process = start(railexu_command("run", str(path), "--out", "results"), tmp_path, env={"RAILEXU_JOBS": "2"})
    wait_for(lambda: imported(tmp_path), process)
    time.sleep(3.0)  # the profiles, the condensed systems, the fork: well into the solvers
    status, seconds = stop(process, signum, group=group)
    assert status == EXIT[signum], (tmp_path / "stderr.txt").read_text()
    assert seconds < 10.0  # each solver stops after its current step
    assert railexu_lines(tmp_path) == ["railexu: interrupted"]
    assert "diverged" not in (tmp_path / "stderr.txt").read_text()
    assert not (tmp_path / "results").exists() and temporaries(tmp_path) == []
    assert shared_folders() == shared  # the workers' shared result files are gone too
    assert_no_process_left(process)
