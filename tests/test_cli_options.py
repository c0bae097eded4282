"""--version, --set section.key=value, and a command line that starts without the heavy libraries."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from importlib import metadata

import pytest

from railexu.cli import main
from railexu.defaults import harmonic_scenario_path
from railexu.errors import ScenarioError
from railexu.scenario.overrides import apply_settings, load_scenario_with, parse_setting


def one_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    return lines[0]


def test_version_names_railexu_and_exudyn_and_exits_0(capsys):
    assert main(["--version"]) == 0
    out = capsys.readouterr().out.strip()
    assert out.startswith(f"railexu {metadata.version('railexu')} (exudyn {metadata.version('exudyn')}, Python ")


def test_the_command_line_imports_no_plotting_solver_or_scipy():
    # what `railexu --help` pays for: the parser and the scenario, not matplotlib, Exudyn or SciPy
    code = ("import sys, railexu.cli; heavy = [m for m in ('matplotlib', 'exudyn', 'scipy', 'h5py') "
            "if m in sys.modules]; print(heavy)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "[]"


@pytest.mark.parametrize("text,expected", [
    ("solver.duration=1.0", ("solver.duration", 1.0)),
    ("solver.duration = 1", ("solver.duration", 1)),
    ('contact.model="linear"', ("contact.model", "linear")),
    ("contact.model=linear", ("contact.model", "linear")),  # a bare word is the string it spells
    ("output.channels=[\"contact_force\"]", ("output.channels", ["contact_force"])),
    ("bogie.profiles.0.kind=none", ("bogie.profiles.0.kind", "none")),
    ("train.wheel.0.profile={ kind = \"none\" }", ("train.wheel.0.profile", {"kind": "none"})),
])
def test_a_setting_is_a_key_path_and_a_toml_value(text, expected):
    assert parse_setting(text) == expected


@pytest.mark.parametrize("text,key", [("duration=1", "--set"), ("solver.duration", "--set"),
                                      ("solver.duration=[1", "--set solver.duration"),
                                      ("solver.duration=1 s", "--set solver.duration")])
def test_a_malformed_setting_is_refused_naming_it(text, key):
    with pytest.raises(ScenarioError) as exc:
        parse_setting(text)
    assert exc.value.key == key


def test_settings_go_into_the_tables_the_file_gave(default_data):
    data = apply_settings(default_data, {"solver.duration": 0.3, "output.format": "hdf5"})
    assert data["solver"]["duration"] == 0.3 and data["output"] == {"format": "hdf5"}
    assert default_data["solver"]["duration"] == 0.2  # the original is not touched


def test_a_setting_through_a_value_is_refused(default_data):
    with pytest.raises(ScenarioError, match=r"--set solver.duration.x = 1: a key path .*'solver.duration' is a value"):
        apply_settings(default_data, {"solver.duration.x": 1})


def test_set_values_are_validated_like_the_file_and_recorded(tmp_path, capsys):
    argv = ["run", str(harmonic_scenario_path()), "--out", str(tmp_path / "out"),
            "--set", "solver.duration=0.01", "--set", "contact.model=nonlinear"]
    assert main(argv) == 0
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["scenario"]["solver"]["duration"] == 0.01
    assert summary["metadata"]["overrides"] == {"solver.duration": 0.01, "contact.model": "nonlinear"}
    assert "--set solver.duration=0.01" in summary["metadata"]["command_line"]


@pytest.mark.parametrize("command", ["run", "profile"])
@pytest.mark.parametrize("setting,message", [
    ("solver.duration=-1", "railexu: error: [solver] duration = -1.0: a number > 0 (s)"),
    ("vehicle.unsprung_mas=900", "railexu: error: [vehicle] unsprung_mas = 900: unknown key; did you mean 'unsprung_mass'?"),
    ("output.format=parquet", 'railexu: error: [output] format = "parquet": one of "csv", "hdf5"'),
])
def test_a_bad_set_value_is_the_files_one_line_error_with_exit_status_2(tmp_path, capsys, command, setting,
                                                                       message):
    argv = [command, str(harmonic_scenario_path()), "--out", str(tmp_path / "out"), "--set", setting]
    assert main(argv) == 2
    assert one_line(capsys.readouterr().err) == message
    assert not (tmp_path / "out").exists()


def test_track_takes_settings_too(tmp_path, capsys):
    from pathlib import Path

    scenario = Path(__file__).resolve().parents[1] / "models" / "track_continuous.toml"
    assert main(["track", str(scenario), "--out", str(tmp_path / "t"), "--set", "track.pad_stiffness=-3"]) == 2
    assert one_line(capsys.readouterr().err).startswith("railexu: error: [track] pad_stiffness = -3.0")


def test_the_scenario_file_is_hashed_into_the_summary(tmp_path):
    import hashlib

    scenario = load_scenario_with(harmonic_scenario_path(), ["solver.duration=0.01"])
    from railexu.export.metadata import run_metadata

    meta = run_metadata(scenario)
    assert meta["scenario_sha256"] == hashlib.sha256(harmonic_scenario_path().read_bytes()).hexdigest()
    assert meta["time_utc"].endswith("Z") and meta["overrides"] == {"solver.duration": 0.01}


def test_storing_histories_does_not_import_scipy_signal():
    # the decimation is numpy and scipy.fft: a run without a receiver never pays scipy.signal's import
    code = ("import sys, railexu.post.decimate, railexu.post.rounding, railexu.export.histories; "
            "print('scipy.signal' in sys.modules)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "False"


def test_a_run_without_a_receiver_or_a_track_fit_does_not_import_scipy_signal(tmp_path):
    # scipy.signal (with scipy.stats, which it imports) takes some 0.7 s to import, more than the
    # solve of 1 s of one wheel: only the receiver (its differentiator, running RMS and resampling)
    # and the 2-DOF fit use it, and they import it where they do
    argv = ["run", str(harmonic_scenario_path()), "--set", "solver.duration=0.01", "--out", str(tmp_path / "out")]
    code = (f"import sys\nfrom railexu.cli import main\nstatus = main({argv!r})\n"
            "print(status, 'scipy.signal' in sys.modules, 'scipy.stats' in sys.modules)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300,
                          env={**os.environ, "MPLBACKEND": "Agg"})
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip().splitlines()[-1] == "0 False False"
