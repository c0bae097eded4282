"""railexu sweep: study files, the same results serially, on 2 workers and over MPI, failing cases,
resume, and one-line errors with exit status 2 for bad study files."""
from __future__ import annotations

import copy
import csv
import importlib.util
import json
import os
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from railexu.cli import main
from railexu.defaults import harmonic_scenario_path
from railexu.errors import ScenarioError
from railexu.post.rounding import round_significant
from railexu.study import METRICS, load_study, parse_study
from railexu.sweep import JOURNAL, run_study
from tests.conftest import toml_text

METRIC_NAMES = ["max_contact_force_N", "min_contact_force_N", "time_out_of_contact_s",
                "rms_dynamic_force_N", "profile.rms_m"]


def write_base(folder: Path, profile: dict | None = None, **sections) -> Path:
    """The default scenario over 20 ms, nonlinear contact, with some sections' keys updated and
    ``profile`` (if given) replacing its [profile]."""
    with open(harmonic_scenario_path(), "rb") as f:
        data = tomllib.load(f)
    data["solver"]["duration"] = 0.02
    data["contact"]["model"] = "nonlinear"
    for section, values in sections.items():
        data[section].update(values)
    if profile is not None:
        data["profile"] = profile
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "base.toml"
    path.write_text(toml_text(data))
    return path


def write_study(folder: Path, parameters: str, metrics: list[str] = METRIC_NAMES, combine: str = "grid",
                base: str = "base.toml") -> Path:
    path = folder / "study.toml"
    path.write_text(f'[study]\nbase = "{base}"\ncombine = "{combine}"\nmetrics = {json.dumps(metrics)}\n'
                    f"\n[parameters]\n{parameters}\n")
    return path


FOUR_CASES = '"vehicle.speed_kmh" = [60.0, 120.0]\n"profile.amplitude" = [10e-6, 80e-6]'


def read_csv(path: Path) -> list[dict[str, str]]:
    with open(path) as f:
        return list(csv.DictReader(f))


def without_wall_time(path: Path) -> list[dict[str, str]]:
    return [{k: v for k, v in row.items() if k != "case_wall_time_s"} for row in read_csv(path)]


@pytest.fixture(scope="module")
def four(tmp_path_factory) -> Path:
    """The 4-case study (2 speeds x 2 amplitudes), its folder."""
    folder = tmp_path_factory.mktemp("four")
    write_base(folder)
    write_study(folder, FOUR_CASES)
    return folder


@pytest.fixture(scope="module")
def serial(four) -> Path:
    """The 4-case study run in this process: its results.csv."""
    outcome = run_study(load_study(four / "study.toml"), four / "serial", progress=False)
    assert (outcome.cases, outcome.ran, outcome.reused, outcome.failed, outcome.workers) == (4, 4, 0, 0, 1)
    return outcome.results_csv


# --------------------------------------------------------------------------------------------------
# study files
# --------------------------------------------------------------------------------------------------


def test_ranges_give_their_values(tmp_path):
    base = write_base(tmp_path)

    def values(spec: dict) -> tuple:
        study = parse_study({"study": {"base": str(base), "metrics": ["max_contact_force_N"]},
                             "parameters": {"vehicle.speed_kmh": spec}})
        return study.parameters[0].values

    assert values({"start": 20.0, "stop": 200.0, "num": 4}) == (20.0, 80.0, 140.0, 200.0)
    assert values({"start": 20, "stop": 200, "step": 60}) == (20, 80, 140, 200)
    assert all(isinstance(v, int) for v in values({"start": 20, "stop": 200, "step": 60}))
    assert values({"start": 0.1, "stop": 0.3, "step": 0.1}) == (0.1, 0.2, 0.3)  # stop kept, decimals
    assert values({"start": 200.0, "stop": 100.0, "step": -50.0}) == (200.0, 150.0, 100.0)
    assert values({"start": 50.0, "stop": 50.0, "num": 1}) == (50.0,)


def test_grid_is_in_parameter_variations_order_and_zip_pairs_values(tmp_path):
    from exudyn.processing import ParameterVariation

    base = write_base(tmp_path)
    grid = {"vehicle.speed_kmh": [60.0, 90.0, 120.0], "profile.amplitude": [1e-5, 2e-5]}
    study = parse_study({"study": {"base": str(base), "metrics": ["max_contact_force_N"]},
                         "parameters": grid})
    names = {"vehicle.speed_kmh": "v", "profile.amplitude": "a"}
    order, _ = ParameterVariation(lambda p: 0, {names[k]: v for k, v in grid.items()},
                                  showProgress=False)
    assert [tuple(c.values()) for c in study.cases] == list(zip(order["v"], order["a"]))
    zipped = parse_study({"study": {"base": str(base), "metrics": ["max_contact_force_N"],
                                    "combine": "zip"}, "parameters": grid | {"profile.amplitude": [1e-5, 2e-5, 3e-5]}})
    assert [tuple(c.values()) for c in zipped.cases] == [(60.0, 1e-5), (90.0, 2e-5), (120.0, 3e-5)]


def test_each_case_is_the_base_scenario_with_its_values_in_relative_files_from_the_base(tmp_path):
    data = tmp_path / "scenarios"
    data.mkdir()
    (data / "wheel.csv").write_text("position_m,radius_reduction_m\n0.0,0.0\n1.0,2e-5\n2.0,0.0\n")
    write_base(data, profile={"kind": "sampled", "file": "wheel.csv"})
    write_study(tmp_path, '"vehicle.speed_kmh" = [50.0, 70.0]', base="scenarios/base.toml")
    study = load_study(tmp_path / "study.toml")
    scenario = study.case_scenario(1)
    assert scenario.vehicle.speed == pytest.approx(70.0 / 3.6, rel=1e-12)
    assert scenario.profile.components[0].file == (data / "wheel.csv").resolve()
    assert study.base_data["vehicle"]["speed_kmh"] == 100.0  # the base itself is left as it was


def test_known_metric_names_are_what_runs_produce(short_data):
    from railexu.defaults import default_scenario_path
    from railexu.export.run import summary
    from railexu.runner import run_scenario
    from railexu.scenario import parse_scenario

    slab = copy.deepcopy(short_data)
    for key in ("ballast_stiffness", "ballast_damping"):
        del slab["track"][key]
    slab["track"]["support"] = "slab"
    slab["slab"] = {"damping": 6e5}
    with open(default_scenario_path(), "rb") as f:
        receiver = tomllib.load(f)  # the continuous track with a [receiver]
    produced = set()
    for data, base in ((short_data, "."), (slab, "."), (receiver, default_scenario_path().parent)):
        data["solver"]["duration"] = 0.005
        outcome = run_scenario(parse_scenario(data, base=base))
        for model in outcome.results:
            top = {k for k, v in summary(outcome, model).items()
                   if isinstance(v, (int, float)) and not isinstance(v, bool)}
            assert top <= set(METRICS), f"add {top - set(METRICS)} to railexu.study.METRICS"
            produced |= top
    assert produced == set(METRICS)


# --------------------------------------------------------------------------------------------------
# running
# --------------------------------------------------------------------------------------------------


def test_results_csv_has_one_row_per_case_with_parameters_metrics_status_and_wall_time(serial, four):
    from railexu.scenario import load_scenario
    from railexu.runner import run_scenario

    rows = read_csv(serial)
    assert list(rows[0]) == ["case", "vehicle.speed_kmh", "profile.amplitude", *METRIC_NAMES,
                             "status", "error", "case_wall_time_s"]
    assert [(r["vehicle.speed_kmh"], r["profile.amplitude"]) for r in rows] == [
        ("60.0", "1e-05"), ("60.0", "8e-05"), ("120.0", "1e-05"), ("120.0", "8e-05")]
    assert all(r["status"] == "ok" and r["error"] == "" and float(r["case_wall_time_s"]) > 0 for r in rows)
    # the numbers are the case's own run, exactly
    scenario = load_scenario(four / "base.toml")
    scenario.vehicle.speed = 120.0 / 3.6
    scenario.profile.components[0].amplitude = 80e-6
    metrics = run_scenario(scenario).metrics("nonlinear")  # over the settled run, as summary.json
    assert float(rows[3]["max_contact_force_N"]) == metrics["max_contact_force_N"]
    assert float(rows[3]["time_out_of_contact_s"]) == metrics["time_out_of_contact_s"] > 0.0
    assert float(rows[0]["profile.rms_m"]) == pytest.approx(10e-6 / 2**0.5, rel=2e-2)
    assert (serial.parent / "metrics.png").stat().st_size > 0
    assert json.loads((serial.parent / "study.json").read_text())["cases"] == 4


def test_two_workers_give_the_same_results_csv(serial, four):
    outcome = run_study(load_study(four / "study.toml"), four / "pool", workers=2, progress=False)
    assert outcome.workers == 2 and outcome.ran == 4
    assert without_wall_time(outcome.results_csv) == without_wall_time(serial)


def mpiexec_command(ranks: int) -> list[str]:
    """mpiexec for ``ranks`` processes: the one beside this Python (PyPI's mpich), else on PATH.
    Open MPI refuses root and more ranks than cores without its flags; MPICH's hydra needs none."""
    if importlib.util.find_spec("mpi4py") is None:
        pytest.skip("mpi4py is not installed (pip install 'railexu[mpi]')")
    local = Path(sys.executable).parent / "mpiexec"
    found = str(local) if local.is_file() else shutil.which("mpiexec")
    if found is None:
        pytest.skip("no mpiexec (pip install 'railexu[mpi]' brings MPICH's)")
    version = subprocess.run([found, "--version"], capture_output=True, text=True, timeout=30).stdout
    extra = []
    if "Open MPI" in version or "OpenRTE" in version:
        extra.append("--oversubscribe")
        if os.geteuid() == 0:
            extra.append("--allow-run-as-root")
    return [found, "-n", str(ranks), *extra]


def test_mpi_with_3_ranks_gives_the_same_results_csv(serial, four):
    command = mpiexec_command(3) + [sys.executable, "-m", "mpi4py.futures", "-m", "railexu", "sweep",
                                    "study.toml", "--out", "mpi", "--mpi"]
    done = subprocess.run(command, cwd=four, capture_output=True, text=True, timeout=180)
    # mpi4py.futures workers import the main module (railexu/__main__.py): it must guard its
    # sys.exit(main()) with `if __name__ == "__main__":`, or every worker runs the command line
    assert "invalid choice: 'railexu'" not in done.stderr, "railexu/__main__.py lacks its __name__ guard"
    assert done.returncode == 0, done.stderr
    assert "on 2 MPI worker rank(s)" in done.stderr
    assert without_wall_time(four / "mpi" / "results.csv") == without_wall_time(serial)


def test_a_failing_case_is_recorded_and_the_study_completes(tmp_path):
    write_base(tmp_path, solver={"scheme": "runge_kutta", "duration": 0.04},
               profile={"kind": "harmonic", "amplitude": 80e-6, "wavelength": 0.05})
    write_study(tmp_path, '"vehicle.speed_kmh" = [60.0, 80.0, 100.0, 120.0]\n'
                          '"solver.step" = [1e-5, 1e-5, 2e-3, 1e-5]', combine="zip")
    assert main(["sweep", str(tmp_path / "study.toml"), "--out", str(tmp_path / "out")]) == 0
    rows = read_csv(tmp_path / "out" / "results.csv")
    assert [r["status"] for r in rows] == ["ok", "ok", "failed", "ok"]
    assert rows[2]["error"].startswith("SimulationError: the nonlinear run diverged at time step 0.002 s")
    assert rows[2]["max_contact_force_N"] == "" and float(rows[2]["case_wall_time_s"]) > 0
    assert all(float(rows[i]["max_contact_force_N"]) > 48e3 for i in (0, 1, 3))
    record = json.loads((tmp_path / "out" / JOURNAL / "case-0002.json").read_text())
    assert "Traceback" in record["traceback"] and record["metrics"] == {}
    assert (tmp_path / "out" / "metrics.png").is_file()
    # run again: the failed case is tried again, the others are done
    outcome = run_study(load_study(tmp_path / "study.toml"), tmp_path / "out", progress=False)
    assert (outcome.ran, outcome.reused, outcome.failed) == (1, 3, 1)


def test_a_later_invalid_value_fails_its_case_only(tmp_path):
    write_base(tmp_path)
    write_study(tmp_path, '"vehicle.speed_kmh" = [60.0, -5.0]')
    outcome = run_study(load_study(tmp_path / "study.toml"), tmp_path / "out", progress=False)
    rows = read_csv(outcome.results_csv)
    assert [r["status"] for r in rows] == ["ok", "failed"]
    assert rows[1]["error"] == "ScenarioError: [vehicle] speed_kmh = -5.0: a number > 0 (km/h)"


def test_resume_after_an_interruption_runs_only_the_cases_not_done(four, serial, tmp_path, monkeypatch):
    import railexu.runner

    for name in ("base.toml", "study.toml"):
        shutil.copy(four / name, tmp_path / name)
    study = load_study(tmp_path / "study.toml")
    out = tmp_path / "resume"
    real = railexu.runner.run_scenario
    calls = []

    def interrupted_at_the_third_case(scenario):
        calls.append(scenario)
        if len(calls) == 3:
            raise KeyboardInterrupt
        return real(scenario)

    monkeypatch.setattr(railexu.runner, "run_scenario", interrupted_at_the_third_case)
    with pytest.raises(KeyboardInterrupt):
        run_study(study, out, progress=False)
    monkeypatch.setattr(railexu.runner, "run_scenario", real)
    # results.csv after the interruption: complete, with the two cases done and two pending
    assert [r["status"] for r in read_csv(out / "results.csv")] == ["ok", "ok", "pending", "pending"]
    done_before = {p.name: p.stat().st_mtime_ns for p in (out / JOURNAL).iterdir()}
    assert sorted(done_before) == ["case-0000.json", "case-0001.json"]

    outcome = run_study(study, out, progress=False)
    assert (outcome.reused, outcome.ran, outcome.failed) == (2, 2, 0)
    assert all((out / JOURNAL / name).stat().st_mtime_ns == t for name, t in done_before.items())
    assert without_wall_time(out / "results.csv") == without_wall_time(serial)
    assert run_study(study, out, progress=False).ran == 0
    assert run_study(study, out, fresh=True, progress=False).ran == 4
    # a changed base scenario is another study: its cases are not the recorded ones
    base = tmp_path / "base.toml"
    base.write_text(base.read_text().replace("duration = 0.02", "duration = 0.01"))
    assert run_study(load_study(tmp_path / "study.toml"), out, progress=False).ran == 4


def test_keep_cases_both_models_and_string_values(tmp_path):
    write_base(tmp_path, contact={"model": "both"})
    write_study(tmp_path, '"vehicle.speed_kmh" = [80.0]\n"contact.model" = ["both", "nonlinear"]',
                metrics=["nonlinear.max_contact_force_N", "linear.time_in_tension_s",
                         "time_out_of_contact_s"])
    out = tmp_path / "out"
    assert main(["sweep", str(tmp_path / "study.toml"), "--out", str(out), "--keep-cases"]) == 0
    both, nonlinear = read_csv(out / "results.csv")
    summary = json.loads((out / "cases" / "case-0000" / "summary.json").read_text())
    # summary.json holds the same numbers rounded to six significant digits (post.rounding)
    assert round_significant(float(both["nonlinear.max_contact_force_N"])) == summary["nonlinear"]["max_contact_force_N"]
    assert round_significant(float(both["linear.time_in_tension_s"])) == summary["linear"]["time_in_tension_s"]
    assert both["time_out_of_contact_s"] == ""  # two models: only the prefixed names
    assert nonlinear["linear.time_in_tension_s"] == "" and nonlinear["time_out_of_contact_s"] == "0.0"
    assert (out / "cases" / "case-0001" / "time_history.csv").is_file()
    # a case whose folder is gone is not done when the folders are kept
    shutil.rmtree(out / "cases" / "case-0001")
    outcome = run_study(load_study(tmp_path / "study.toml"), out, keep_cases=True, progress=False)
    assert (outcome.reused, outcome.ran) == (1, 1) and (out / "cases" / "case-0001").is_dir()


# --------------------------------------------------------------------------------------------------
# bad study files: one line, exit status 2, nothing written
# --------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("parameters,metrics,combine,expected", [
    ('"vehicle.speeed" = [60.0]', ["max_contact_force_N"], "grid",
     "[parameters] \"vehicle.speeed\" = 60.0: unknown key; did you mean 'speed'?"),
    ('"profile.depth" = [1e-4]', ["max_contact_force_N"], "grid", '[parameters] "profile.depth" = 0.0001: unknown key'),
    ('"vehicle.speed_kmh" = []', ["max_contact_force_N"], "grid",
     '[parameters] "vehicle.speed_kmh" = []: a non-empty list of values'),
    ('"vehicle.speed_kmh" = {start = 20.0, stop = 200.0, num = 0}', ["max_contact_force_N"], "grid",
     '[parameters."vehicle.speed_kmh"] num = 0: a range with no values'),
    ('"vehicle.speed_kmh" = {start = 200.0, stop = 20.0, step = 10.0}', ["max_contact_force_N"], "grid",
     '[parameters."vehicle.speed_kmh"] step = 10.0: a range with no values'),
    ('"vehicle.speed_kmh" = [60.0, 80.0]\n"profile.amplitude" = [1e-5]', ["max_contact_force_N"], "zip",
     '[parameters] "profile.amplitude" = [1e-05]: a list of 2 values'),
    ('"vehicle.speed_kmh" = [60.0]', ["max_contact_forse_N"], "grid",
     "[study] metrics = \"max_contact_forse_N\": unknown metric; did you mean 'max_contact_force_N'?"),
    ('"vehicle.speed_kmh" = [60.0]', ["max_contact_force_N"], "mesh", '[study] combine = "mesh"'),
])
def test_bad_study_file_is_one_line_with_exit_status_2(tmp_path, capsys, parameters, metrics, combine,
                                                       expected):
    write_base(tmp_path)
    write_study(tmp_path, parameters, metrics=metrics, combine=combine)
    assert main(["sweep", str(tmp_path / "study.toml"), "--out", str(tmp_path / "never")]) == 2
    err = capsys.readouterr().err
    assert expected in err and len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "never").exists()


def test_missing_base_scenario_and_study_file_are_reported(tmp_path, capsys):
    write_study(tmp_path, '"vehicle.speed_kmh" = [60.0]', base="nowhere.toml")
    assert main(["sweep", str(tmp_path / "study.toml")]) == 2
    assert "[study] base = \"nowhere.toml\": an existing scenario file" in capsys.readouterr().err
    assert main(["sweep", str(tmp_path / "absent.toml")]) == 2
    assert "absent.toml" in capsys.readouterr().err


def test_a_summary_number_no_case_produced_is_an_error_after_results_are_written(tmp_path, capsys):
    write_base(tmp_path)
    write_study(tmp_path, '"vehicle.speed_kmh" = [60.0]', metrics=["max_contact_force_N", "profile.rms_mm"])
    assert main(["sweep", str(tmp_path / "study.toml"), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "[study] metrics = \"profile.rms_mm\": not produced by any successful case (close: profile.rms_m" in err
    assert read_csv(tmp_path / "out" / "results.csv")[0]["status"] == "ok"
    with pytest.raises(ScenarioError):  # the API says the same
        run_study(load_study(tmp_path / "study.toml"), tmp_path / "out", progress=False)


def test_command_line_error_is_one_line_without_traceback(tmp_path):
    write_base(tmp_path)
    write_study(tmp_path, '"vehicle.speed_kmh" = {start = 20.0, stop = 200.0, num = 0}')
    done = subprocess.run([sys.executable, "-m", "railexu", "sweep", "study.toml", "--workers", "2"],
                          cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert done.returncode == 2
    assert done.stderr.strip().splitlines() == [
        'railexu: error: [parameters."vehicle.speed_kmh"] num = 0: a range with no values: an integer >= 1']
