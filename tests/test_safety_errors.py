"""Errors at the command line (issue 9, class 3, the command line's part): every error a user can
cause is one line and exit status 2, a bug one line and exit status 1 with the hint to rerun with
RAILEXU_DEBUG=1, which shows the traceback; no traceback otherwise."""
from __future__ import annotations

import errno
import json
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from railexu.cli import main
from railexu.defaults import harmonic_scenario_path


def scenario(folder: Path) -> Path:
    with open(harmonic_scenario_path(), "rb") as f:
        data = tomllib.load(f)
    data["solver"]["duration"] = 0.005
    data["contact"]["model"] = "nonlinear"
    path = folder / "scenario.toml"
    path.write_text("".join(f"[{s}]\n" + "".join(f"{k} = {json.dumps(v)}\n" for k, v in t.items())
                            for s, t in data.items()))
    return path


def one_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    return lines[0]


def a_bug(*args, **kwargs):
    return {}["no such key"]


def test_a_bug_is_one_line_with_exit_status_1_and_the_debug_hint(tmp_path, capsys, monkeypatch):
    monkeypatch.delenv("RAILEXU_DEBUG", raising=False)
    monkeypatch.setattr("railexu.runner.run_scenario", a_bug)
    assert main(["run", str(scenario(tmp_path)), "--out", str(tmp_path / "never")]) == 1
    line = one_line(capsys.readouterr().err)
    assert line == ("railexu: internal error: KeyError: 'no such key' "
                    "(rerun with RAILEXU_DEBUG=1 for the traceback)")
    assert not (tmp_path / "never").exists()


def test_railexu_debug_shows_the_traceback(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("RAILEXU_DEBUG", "1")
    monkeypatch.setattr("railexu.runner.run_scenario", a_bug)
    assert main(["run", str(scenario(tmp_path)), "--out", str(tmp_path / "never")]) == 1
    err = capsys.readouterr().err
    assert "Traceback (most recent call last)" in err and "in a_bug" in err
    assert err.strip().splitlines()[-1].startswith("railexu: internal error: KeyError")


def test_a_full_disk_while_writing_is_one_line_naming_the_file_and_leaves_nothing(tmp_path, capsys,
                                                                                 monkeypatch):
    import railexu.export.parallel_tables

    def disk_full(path, *args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device", str(path))

    # the writer of a run's large tables (time histories; in worker processes for a train)
    monkeypatch.setattr(railexu.export.parallel_tables, "write_csv", disk_full)
    assert main(["run", str(scenario(tmp_path)), "--out", str(tmp_path / "results")]) == 2
    line = one_line(capsys.readouterr().err)
    assert line.startswith("railexu: error: ") and "time_history.csv: No space left on device" in line
    assert sorted(p.name for p in tmp_path.iterdir()) == ["scenario.toml"]  # no folder, no temporary


@pytest.mark.parametrize("argv,expected", [
    (["run", "--bogus"], "unrecognized arguments: --bogus"),
    (["sweep"], "the following arguments are required: study"),
    (["frobnicate"], "invalid choice: 'frobnicate'"),
    (["sweep", "study.toml", "--workers", "two"], "argument --workers: invalid int value: 'two'"),
])
def test_a_usage_error_is_one_line_with_exit_status_2(capsys, argv, expected):
    assert main(argv) == 2
    line = one_line(capsys.readouterr().err)
    assert line.startswith("railexu: error: ") and expected in line and "--help" in line, line


def test_a_folder_given_as_scenario_is_one_line(tmp_path, capsys):
    assert main(["run", str(tmp_path), "--out", str(tmp_path / "never")]) == 2
    assert str(tmp_path) in one_line(capsys.readouterr().err)


def test_errors_from_the_real_command_line_carry_no_traceback(tmp_path):
    done = subprocess.run([sys.executable, "-m", "railexu", "run", "missing.toml", "--out", "x"],
                          cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and "missing.toml" in one_line(done.stderr)


def test_a_scenario_error_survives_the_trip_from_a_worker_process():
    # an error found in a worker (a track fit computed beside the kernel, a vehicle's build) is
    # pickled back to the master: it must come back the same, for the same one-line message
    import pickle

    from railexu.errors import ScenarioError

    error = ScenarioError("[track] pad_loss_factor", 0.5, "a number in (0, 1)")
    back = pickle.loads(pickle.dumps(error))
    assert type(back) is ScenarioError and str(back) == str(error)
    assert (back.key, back.value, back.allowed) == (error.key, error.value, error.allowed)
