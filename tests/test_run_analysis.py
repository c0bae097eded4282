"""The analysis of a run: the settling time every metric excludes, the receiver's passage window,
and the numbers, files and warnings that say which window each number covers."""
from __future__ import annotations

import copy
import csv
import json
import math
import subprocess
import sys
import tomllib

import numpy as np
import pytest

from railexu.defaults import default_scenario_path, defaults
from railexu.errors import ScenarioError
from railexu.runner import run_scenario
from railexu.scenario import parse_scenario

from tests.conftest import toml_text

#: harmonic.toml's settling rule (tests/test_settling.py derives it): the 46.84 Hz mode at
#: zeta = 0.1087 decays to 1 % in ln(100)/(zeta*2*pi*f) = 0.14396 s
HARMONIC_SETTLING_S = math.log(100.0) / (0.10870306 * 2 * math.pi * 46.8378537)


def _nonlinear(data: dict, **solver) -> dict:
    data = copy.deepcopy(data)
    data["contact"]["model"] = "nonlinear"
    data["solver"].update(solver)
    return data


def _global_model(duration: float | None = None) -> dict:
    with open(default_scenario_path(), "rb") as f:
        data = tomllib.load(f)
    if duration is not None:
        data["solver"]["duration"] = duration
    return data


# --- [analysis] keys ------------------------------------------------------------------------------

def test_the_default_settling_time_is_auto(default_data):
    assert parse_scenario(default_data).analysis.settling_time_s == "auto"


@pytest.mark.parametrize("value, allowed", [("autox", '"auto" or a time >= 0'), (-0.01, '"auto" or a time >= 0'),
                                            (0.2, "< [solver] duration (0.2 s)"), (True, '"auto"')])
def test_a_bad_settling_time_is_refused_naming_the_key(default_data, value, allowed):
    default_data["analysis"] = {"settling_time_s": value}
    with pytest.raises(ScenarioError, match=r"\[analysis\] settling_time_s") as exc:
        parse_scenario(default_data)
    assert allowed in str(exc.value)


def test_passage_distances_without_a_receiver_are_refused_not_ignored(default_data):
    default_data["analysis"] = {"passage_distance_before_m": 5.0}
    with pytest.raises(ScenarioError, match=r"\[analysis\] passage_distance_before_m = 5.0: only with a \[receiver\]"):
        parse_scenario(default_data)


def test_a_negative_passage_distance_is_refused():
    data = _global_model()
    data["analysis"]["passage_distance_after_m"] = -1.0
    with pytest.raises(ScenarioError, match=r"\[analysis\] passage_distance_after_m = -1.0"):
        parse_scenario(data, base=default_scenario_path().parent)


# --- settling --------------------------------------------------------------------------------------

def test_a_harmonic_run_excludes_the_modal_settling_time(default_data):
    outcome = run_scenario(parse_scenario(_nonlinear(default_data)))
    analysis = outcome.analysis["nonlinear"]
    assert analysis.settling.how == "modal rule"
    assert analysis.settling.time_s == pytest.approx(HARMONIC_SETTLING_S, rel=1e-6)
    window = outcome.metrics("nonlinear")["metrics_window"]
    # the first sample at or after the settling time, to half a step
    assert window["start_s"] == pytest.approx(HARMONIC_SETTLING_S, abs=0.5e-5)
    assert window["end_s"] == pytest.approx(0.2)


def test_the_harmonic_peak_with_the_default_settling_is_the_steady_state_peak(default_data):
    # harmonic.toml as shipped (0.2 s) against a 0.6 s run whose first half is discarded: 0.3 s is
    # 2.1 settling times, so its transient is below 1 % of 1 % of the start-up one. Tolerance 1e-3:
    # at the default settling time the transient has decayed to 1 % of its initial amplitude, and
    # the initial excess of the peak over the steady state is 60.07 - 54.8 = 5.3 kN, so at most
    # 53 N = 1e-3 of the peak is left; the sampling is the same in both (1.8 ms = 180 steps).
    shipped = run_scenario(parse_scenario(_nonlinear(default_data)))
    peak = shipped.metrics("nonlinear")["max_contact_force_N"]
    long = run_scenario(parse_scenario(_nonlinear(default_data, duration=0.6)))
    result = long.results["nonlinear"]
    steady = float(result.contact_force[result.time >= 0.3].max())
    assert peak == pytest.approx(steady, rel=1e-3)
    # ... and not the start-up transient, which the whole run still holds
    whole_run = shipped.results["nonlinear"].metrics()["max_contact_force_N"]
    assert whole_run == pytest.approx(60070.45, rel=1e-5)
    assert peak < 0.95 * whole_run


def test_a_run_shorter_than_the_rule_is_capped_and_warns(default_data):
    outcome = run_scenario(parse_scenario(_nonlinear(default_data, duration=0.05)))
    metrics = outcome.metrics("nonlinear")
    cap = defaults["analysis.max_settling_fraction"] * 0.05
    assert outcome.analysis["nonlinear"].settling.time_s == pytest.approx(cap)
    assert metrics["metrics_window"]["start_s"] == pytest.approx(cap, abs=0.5e-5)
    # the transient left at the cap: exp(-zeta*omega*t) = 100**(-t/t_rule)
    left = 100.0 ** (-cap / HARMONIC_SETTLING_S)
    assert f"{100 * left:.2g} % of the start-up transient is left" in metrics["settling_warning"]
    settling = metrics["analysis"]["settling"]
    assert settling["transient_left_at_cap"] == pytest.approx(left, rel=1e-5)
    assert settling["settling_time_s"] == pytest.approx(cap)
    assert settling["rule_settling_time_s"] == pytest.approx(HARMONIC_SETTLING_S, rel=1e-5)


def test_a_flat_run_starts_at_rest_so_nothing_is_excluded(default_data):
    # the flat reaches the wheel 36 ms after the start: before it the wheel rolls at rest on a
    # smooth surface, its steady state, and the first impact is the result
    default_data["profile"] = {"kind": "flat", "depth": 0.9e-3, "length": 0.08, "start": 1.0}
    outcome = run_scenario(parse_scenario(_nonlinear(default_data, duration=0.06)))
    metrics = outcome.metrics("nonlinear")
    assert outcome.analysis["nonlinear"].settling.time_s == 0.0
    assert "at rest" in outcome.analysis["nonlinear"].settling.reason
    assert metrics["max_contact_force_N"] == outcome.results["nonlinear"].metrics()["max_contact_force_N"]


def test_a_given_settling_time_is_used_and_stated_even_zero(default_data):
    default_data["analysis"] = {"settling_time_s": 0.0}
    outcome = run_scenario(parse_scenario(_nonlinear(default_data, duration=0.02)))
    settling = outcome.analysis["nonlinear"].settling
    assert (settling.time_s, settling.how) == (0.0, "given")
    summary = outcome.metrics("nonlinear")["analysis"]["settling"]
    assert summary["settling_time_s"] == 0.0 and "settling_time_s = 0" in summary["reason"]
    assert outcome.metrics("nonlinear")["max_contact_force_N"] == pytest.approx(60070.45, rel=1e-5)


# --- the passage window ------------------------------------------------------------------------------

def test_the_receiver_numbers_cover_the_passage_window_of_the_bogie():
    # leading wheel at 0 m, trailing at -2.5 m, receiver at 8 m, 5 m before/after, 100 km/h:
    # (8 - 5 - 0)/v .. (8 + 5 + 2.5)/v
    outcome = run_scenario(parse_scenario(_global_model(), base=default_scenario_path().parent))
    v = 100.0 / 3.6
    for model in ("nonlinear", "linear"):
        metrics = outcome.metrics(model)
        window = metrics["receiver_window"]
        assert window["requested_start_s"] == pytest.approx(3.0 / v, rel=1e-12)
        assert window["requested_end_s"] == pytest.approx(15.5 / v, rel=1e-12)
        assert window["covers_requested"] and "window_warning" not in metrics
        velocity = outcome.receiver[model]
        inside = (velocity.time >= window["start_s"]) & (velocity.time <= window["end_s"])
        assert metrics["rms_receiver_velocity_m_s"] == pytest.approx(
            float(np.sqrt(np.mean(velocity.velocity[inside] ** 2))), rel=1e-12)
        passage = metrics["analysis"]["receiver"]["passage_window"]
        assert passage["axle_pass_by_time_s"] == pytest.approx(2.5 / v)


def test_a_run_ending_inside_the_passage_window_warns():
    outcome = run_scenario(parse_scenario(_global_model(duration=0.4), base=default_scenario_path().parent))
    warning = outcome.metrics("nonlinear")["window_warning"]
    assert "the passage window ends at 0.558 s, after the run (0.4 s)" in warning
    assert outcome.metrics("nonlinear")["receiver_window"]["end_s"] == pytest.approx(0.4, abs=1e-4)


# --- files and terminal -------------------------------------------------------------------------------

def test_run_prints_the_windows_and_the_settling_warning(tmp_path, default_data):
    path = tmp_path / "short.toml"
    path.write_text(toml_text(_nonlinear(default_data, duration=0.05)))
    done = subprocess.run([sys.executable, "-m", "railexu", "run", str(path), "--out", str(tmp_path / "o")],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert "settling 37.5 ms excluded" in done.stdout and "contact force metrics cover 0.0375 .. 0.05 s" in done.stdout
    assert "warning: the settling rule asks for 144 ms" in done.stdout
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert summary["settling_warning"].startswith("warning: the settling rule asks for 144 ms")
    assert summary["metrics_window"]["settling_time_s"] == pytest.approx(0.0375)
    with open(tmp_path / "o" / "contact_force_spectrum.csv") as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["band_centre_Hz", "nominal_centre_Hz", "vehicle1_axle1_level_dB_re_1_N"]
    # the spectrum in summary.json is the file's, over the same window
    third = summary["spectra"]["contact_force"]["third_octave"][0]
    assert third["wheel"] == "vehicle 1 axle 1" and third["start_s"] == pytest.approx(0.0375, abs=1e-5)
    # (summary.json keeps 6 significant digits: 1e-4 dB on levels of 10-100 dB)
    assert [float(r[2]) for r in rows[1:]] == pytest.approx(third["level_dB"], abs=1e-4)


# --- trains and figures ---------------------------------------------------------------------------

def test_a_train_gets_per_wheel_force_spectra_labelled_by_vehicle_and_axle(default_data, tmp_path):
    from railexu.export.run import write_run

    data = _nonlinear(default_data, duration=0.05)
    del data["vehicle"]
    data["train"] = {"speed_kmh": 100.0, "vehicles": ["manchester_coach"]}
    outcome = run_scenario(parse_scenario(data))
    analysis = outcome.analysis["nonlinear"]
    assert analysis.forces.labels == [f"vehicle 1 axle {a}" for a in (1, 2, 3, 4)]
    # the harmonic rings the wheel-track modes of each wheel: the modal rule, capped at 3/4 of 50 ms
    assert analysis.settling.how == "modal rule, capped"
    out = write_run(outcome, tmp_path / "o")
    with open(out / "contact_force_psd.csv") as f:
        header = next(csv.reader(f))
    assert header == ["frequency_Hz", *(f"vehicle1_axle{a}_psd_N2_Hz" for a in (1, 2, 3, 4))]
    summary = json.loads((out / "summary.json").read_text())
    assert [w["wheel"] for w in summary["analysis"]["contact_force"]["wheels"]] == analysis.forces.labels


def test_the_study_figure_names_quantities_and_units():
    from railexu.sweep.figure import metric_label, parameter_label

    assert metric_label("nonlinear.max_contact_force_N") == ("peak contact force (kN), nonlinear Hertz", 1e-3)
    assert metric_label("linear.time_in_tension_s") == ("time in tension (ms), linearised Hertz", 1e3)
    assert metric_label("rms_receiver_velocity_m_s") == ("RMS rail velocity at the receiver (mm/s)", 1e3)
    assert parameter_label("vehicle.speed_kmh") == "vehicle speed (km/h)"
    assert parameter_label("profile.length") == "profile length (m)"
    assert parameter_label("track.pad_stiffness") == "track pad stiffness (N/m)"


def test_the_passage_window_takes_its_own_distance_before_and_after():
    from railexu.post.windows import passage_window

    # axles at 0 and -2.5 m, 25 m/s, receiver at 30 m: (30 - 4 - 0)/25 .. (30 + 6 + 2.5)/25
    window = passage_window([0.0, -2.5], 25.0, 30.0, 4.0, 6.0)
    assert (window.start_s, window.end_s) == pytest.approx((26.0 / 25.0, 38.5 / 25.0), rel=1e-15)
    assert window.axle_pass_times_s == pytest.approx((30.0 / 25.0, 32.5 / 25.0), rel=1e-15)
    assert window.to_dict()["distance_before_m"] == 4.0 and window.to_dict()["distance_after_m"] == 6.0


def test_the_slab_energy_covers_the_settled_run(default_data):
    for key in ("ballast_stiffness", "ballast_damping"):
        del default_data["track"][key]
    default_data["track"]["support"] = "slab"
    default_data["slab"] = {"damping": 6e5}
    outcome = run_scenario(parse_scenario(_nonlinear(default_data, duration=0.05)))
    result, metrics = outcome.results["nonlinear"], outcome.metrics("nonlinear")
    start = metrics["metrics_window"]["start_s"]
    assert start > 0.0
    inside = result.time >= start - 0.5e-5
    power = result.wheels[0].slab_power[inside]
    expected = float(np.trapezoid(power, result.time[inside]))  # numpy's own rule, independently
    assert metrics["slab_energy_J"] == pytest.approx(expected, rel=1e-12)
    assert metrics["slab_mean_power_W"] == pytest.approx(expected / (0.05 - result.time[inside][0]), rel=1e-9)
