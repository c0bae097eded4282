"""summary.json: how it was made (versions, command line, time, scenario hash), numbers rounded to
what the model resolves, and every number's unit in its key or beside it."""
from __future__ import annotations

import copy
import hashlib
import json
import re
from datetime import datetime, timezone
from decimal import Decimal
from importlib import metadata

import pytest

from railexu.defaults import harmonic_scenario_path
from railexu.export.run import write_run
from railexu.export.units import has_unit_suffix
from railexu.runner import run_scenario
from railexu.scenario import load_scenario, parse_scenario


def numbers_without_unit(value, path: str = "") -> list[str]:
    """Paths of numbers (or lists of numbers) whose key has no unit and whose table names none."""
    found = []
    if isinstance(value, dict):
        units = value.get("units", {})
        for key, item in value.items():
            numeric = (isinstance(item, (int, float)) and not isinstance(item, bool)) or (
                isinstance(item, list) and item and all(isinstance(v, (int, float)) and not isinstance(v, bool)
                                                        for v in item))
            if key != "units" and numeric and not has_unit_suffix(key) and key not in units:
                found.append(f"{path}.{key}")
            elif key != "units":
                found += numbers_without_unit(item, f"{path}.{key}")
    elif isinstance(value, list):
        for i, item in enumerate(value):
            found += numbers_without_unit(item, f"{path}[{i}]")
    return found


@pytest.fixture(scope="module")
def harmonic_summaries(tmp_path_factory):
    out = tmp_path_factory.mktemp("run") / "out"
    scenario = load_scenario(harmonic_scenario_path())
    scenario.solver.duration = 0.01
    write_run(run_scenario(scenario), out)
    return {m: json.loads((out / m / "summary.json").read_text()) for m in ("nonlinear", "linear")}, out


def test_the_summary_says_which_versions_command_time_and_scenario_made_it(harmonic_summaries):
    summaries, out = harmonic_summaries
    summary = summaries["nonlinear"]
    for package in ("numpy", "scipy", "matplotlib", "exudyn", "railexu"):
        assert summary["versions"][package] == metadata.version(package)
    assert re.fullmatch(r"\d+\.\d+\.\d+\w*", summary["versions"]["python"])
    made = datetime.strptime(summary["metadata"]["time_utc"], "%Y-%m-%dT%H:%M:%SZ").replace(tzinfo=timezone.utc)
    assert abs((datetime.now(timezone.utc) - made).total_seconds()) < 600
    assert summary["metadata"]["scenario_sha256"] == hashlib.sha256(harmonic_scenario_path().read_bytes()).hexdigest()
    assert summary["metadata"]["command_line"]
    top = json.loads((out / "summary.json").read_text())
    assert top["metadata"]["scenario_sha256"] == summary["metadata"]["scenario_sha256"]


def test_numbers_are_rounded_to_six_significant_digits(harmonic_summaries):
    summaries, out = harmonic_summaries
    text = (out / "nonlinear" / "summary.json").read_text()
    floats = re.findall(r"(?<![\w.\"-])-?\d+\.\d+(?:e[-+]?\d+)?(?![\w\"])", text)
    assert floats  # the check below looks at something
    for number in floats:
        assert len(Decimal(number).normalize().as_tuple().digits) <= 6, number
    # the speed of 100 km/h is 27.7777... m/s in the model; the summary says what it resolves
    assert summaries["nonlinear"]["scenario"]["vehicle"]["speed"] == 27.7778


def test_every_number_has_its_unit_in_its_key_or_beside_it(harmonic_summaries):
    summaries, _ = harmonic_summaries
    for summary in summaries.values():
        assert numbers_without_unit(summary) == []
    assert summaries["nonlinear"]["track_two_dof"]["units"]["pad_stiffness"] == "N/m"
    assert summaries["nonlinear"]["scenario"]["solver"]["units"]["step"] == "s"


def test_a_trains_summary_has_every_unit_too(default_data, tmp_path):
    data = copy.deepcopy(default_data)
    del data["vehicle"]
    data["train"] = {"speed_kmh": 100.0, "vehicles": ["manchester_coach"],
                     "wheel": [{"vehicle": 1, "axle": 2, "profile": {"kind": "flat", "depth": 1e-3, "length": 0.05}}]}
    data["solver"]["duration"] = 0.005
    data["contact"]["model"] = "nonlinear"
    write_run(run_scenario(parse_scenario(data)), tmp_path / "out")
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert numbers_without_unit(summary) == []
    assert summary["scenario"]["train"]["vehicles"][0]["carbody"]["units"]["pitch_inertia"] == "kg m^2"


def test_the_unit_finder_finds_a_number_without_unit():
    assert numbers_without_unit({"a": {"rail_mass": 60.0, "rms_m": 1.0}}) == [".a.rail_mass"]
    assert numbers_without_unit({"a": {"rail_mass": 60.0, "units": {"rail_mass": "kg"}}}) == []
