"""The railexu command line end to end: results folders, and one-line errors with exit status 2."""
import csv
import json
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from railexu.defaults import default_scenario_path, harmonic_scenario_path
from railexu.export.tables import TIME_HISTORY_COLUMNS


def railexu(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "railexu", *args], cwd=cwd, capture_output=True,
                          text=True, timeout=300)


def write_scenario(tmp_path: Path, edit) -> Path:
    text = harmonic_scenario_path().read_text()
    data = tomllib.loads(text)
    edit(data)
    lines = []
    for section, table in data.items():
        lines.append(f"[{section}]")
        lines += [f"{k} = {v!r}".replace("'", '"') if isinstance(v, str) else
                  f"{k} = {str(v).lower() if isinstance(v, bool) else v!r}" for k, v in table.items()]
    path = tmp_path / "scenario.toml"
    path.write_text("\n".join(lines) + "\n")
    return path


def test_the_scenario_copies_in_models_are_the_built_in_ones():
    models = Path(__file__).parents[1] / "models"
    assert (models / "global_model.toml").read_text() == default_scenario_path().read_text()
    assert (models / "harmonic.toml").read_text() == harmonic_scenario_path().read_text()


def test_run_without_scenario_runs_the_global_model(tmp_path):
    # the paper's global model: a bogie with a flat, fitted ballasted track, receiver velocity
    done = railexu("run", "--out", "out", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert "results written to" in lines[0]
    for model in ("nonlinear", "linear"):
        assert any(line.strip().startswith(model) and "peak force" in line and "RMS rail velocity" in line
                   for line in lines)
        assert (tmp_path / "out" / model / "receiver_velocity.csv").stat().st_size > 0
        assert (tmp_path / "out" / model / "time_history_wheel2.csv").stat().st_size > 0
    assert (tmp_path / "out" / "track_fit.json").stat().st_size > 0


def test_run_of_the_single_wheel_scenario_writes_both_models(tmp_path):
    done = railexu("run", str(harmonic_scenario_path()), "--out", "out", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert "results written to" in done.stdout
    out = tmp_path / "out"
    for model in ("nonlinear", "linear"):
        with open(out / model / "time_history.csv") as f:
            header = next(csv.reader(f))
        assert header == TIME_HISTORY_COLUMNS
        summary = json.loads((out / model / "summary.json").read_text())
        assert summary["contact_model"] == model
        assert summary["max_contact_force_N"] > summary["static_contact_force_N"]
        assert summary["versions"]["exudyn"].startswith("1.")
        assert summary["scenario"]["vehicle"]["unsprung_mass"] == 907.0
        assert (out / model / "contact_force.png").stat().st_size > 0
    assert (out / "contact_force.png").stat().st_size > 0


def test_single_model_run_writes_its_files_directly(tmp_path):
    def edit(data):
        data["contact"]["model"] = "nonlinear"
        data["solver"]["duration"] = 0.01

    path = write_scenario(tmp_path, edit)
    done = railexu("run", str(path), "--out", "single", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    summary = json.loads((tmp_path / "single" / "summary.json").read_text())
    assert summary["time_out_of_contact_s"] == 0.0
    # 0.01 s at the 1e-5 s step stored at the default 20 kHz: 201 rows after the header
    assert len((tmp_path / "single" / "time_history.csv").read_text().splitlines()) == 1 + 201


@pytest.mark.parametrize("edit,expected", [
    (lambda d: d["vehicle"].update(unsprung_mass=-5.0), "[vehicle] unsprung_mass = -5.0"),
    (lambda d: d["track"].update(pad_stifness=1e8), "did you mean 'pad_stiffness'"),
    (lambda d: d["solver"].pop("step"), "[solver] step = missing"),
])
def test_bad_input_is_one_line_with_exit_status_2_and_no_results_folder(tmp_path, edit, expected):
    path = write_scenario(tmp_path, edit)
    done = railexu("run", str(path), "--out", "never", cwd=tmp_path)
    assert done.returncode == 2
    assert expected in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1 and "Traceback" not in done.stderr
    assert not (tmp_path / "never").exists()
    assert not list(tmp_path.glob(".never*"))


def test_diverging_run_stops_with_one_line_naming_the_step(tmp_path):
    def edit(data):
        data["solver"].update(scheme="runge_kutta", step=2e-3, duration=0.1)
        data["profile"]["amplitude"] = 80e-6

    done = railexu("run", str(write_scenario(tmp_path, edit)), "--out", "never", cwd=tmp_path)
    assert done.returncode == 1
    assert "time step 0.002 s" in done.stderr and "Traceback" not in done.stderr
    assert not (tmp_path / "never").exists()
