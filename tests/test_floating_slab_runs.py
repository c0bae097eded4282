"""The floating slab in scenarios and runs: [track] support = "slab" with [track.slab], the run's
ground force per metre under the receiver, its spectrum and the insertion loss against the
ballasted track, in summary.json and the CSV files."""
from __future__ import annotations

import copy
import csv
import json
import math
import tomllib
from pathlib import Path

import numpy as np
import pytest

from railexu.errors import ScenarioError
from railexu.scenario import parse_scenario

MODELS = Path(__file__).resolve().parents[1] / "models"
SLAB_MODEL = MODELS / "track_floating_slab.toml"


def slab_track_table() -> dict:
    with open(SLAB_MODEL, "rb") as f:
        return tomllib.load(f)["track"]


def on_slab(data: dict, **slab) -> dict:
    """``data`` with the floating slab track of models/track_floating_slab.toml ([track.slab] keys updated)."""
    data = copy.deepcopy(data)
    data["track"] = slab_track_table()
    data["track"]["slab"].update(slab)
    return data


def test_the_slab_keys_parse_into_the_discrete_tracks_floating_slab(default_data):
    track = parse_scenario(on_slab(default_data)).discrete_track
    table = slab_track_table()["slab"]
    assert track.support == "slab"
    for key, value in table.items():
        assert getattr(track.slab, key) == value, key
    assert track.slab.slab_length is None and track.slab.loss_reference_frequency is None


def test_slab_segments_make_the_rail_a_whole_number_of_segments(default_data):
    track = parse_scenario(on_slab(default_data, slab_length=6.0)).discrete_track
    assert track.sleepers % 10 == 0


@pytest.mark.parametrize("change, message", [
    ({"bearing_stiffness": -5e6}, r"^\[track.slab\] bearing_stiffness = -5000000.0: a number > 0"),
    ({"bearing_damping": 1e4}, r"^\[track.slab\] bearing_loss_factor/bearing_damping = .*give either"),
    ({"elements_per_span": 3}, r"^\[track.slab\] elements_per_span = 3: an even integer >= 2"),
    ({"slab_length": 1.0}, r"^\[track.slab\] slab_length = 1.0: a whole number of sleeper spacings"),
    ({"slab_mass": 1300.0}, r"^\[track.slab\] slab_mass = 1300.0: unknown key; did you mean 'slab_mass_per_length'"),
])
def test_bad_slab_values_name_the_key_value_and_what_is_allowed(default_data, change, message):
    with pytest.raises(ScenarioError, match=message):
        parse_scenario(on_slab(default_data, **change))


def test_a_slab_table_without_support_slab_or_the_reverse_is_refused(default_data):
    data = on_slab(default_data)
    data["track"]["support"] = "ballast"
    with pytest.raises(ScenarioError, match=r'^\[track.slab\] .*: only with \[track\] support = "slab"'):
        parse_scenario(data)
    data = on_slab(default_data)
    del data["track"]["slab"]
    with pytest.raises(ScenarioError, match=r'^\[track.slab\] = missing: required with'):
        parse_scenario(data)
    data = on_slab(default_data)
    data["slab"] = {"damping": 1e6}
    with pytest.raises(ScenarioError, match=r'^\[slab\] .*not with \[track\] model = "discrete"'):
        parse_scenario(data)


@pytest.fixture(scope="module")
def slow_slab_run(tmp_path_factory):
    """One perfect wheel at 5 km/h over the floating slab, from 0.45 m to the receiver (on a pad, at
    0.5 m: the rail starts at -20.2 m, the pads 0.3 m on) at 36 ms: 40 ms at 1e-4 s, written to a
    results folder."""
    from railexu.defaults import harmonic_scenario_path
    from railexu.export.run import write_run
    from railexu.runner import run_scenario

    with open(harmonic_scenario_path(), "rb") as f:
        data = on_slab(tomllib.load(f))
    data["profile"] = {"kind": "none"}
    data["contact"]["model"] = "nonlinear"
    data["vehicle"]["speed_kmh"] = 5.0
    data["solver"].update(duration=0.04, step=1e-4)
    data["bogie"] = {**data.get("bogie", {}), "start": 0.45}
    # 70 sleepers from -20.2 m: the slab's ends 21 m from the receiver, eight decay lengths (at 10 m
    # their reflection shows: 1.8 % on the ground force)
    data["track"].update(rail_start=-20.2, sleepers=70)
    data["receiver"] = {"position": 0.5}
    outcome = run_scenario(parse_scenario(data))
    out = tmp_path_factory.mktemp("slab") / "out"
    write_run(outcome, out)
    return outcome, out


def test_a_slow_wheel_puts_the_static_ground_force_of_the_infinite_slab_track_under_the_receiver(slow_slab_run):
    from railexu.track.slab import slab_periodic_response

    outcome, _ = slow_slab_run
    result, receiver = outcome.results["nonlinear"], outcome.receiver["nonlinear"]
    track = result.track
    wheel = result.wheels[0]
    # the receiver is on a pad (sleeper position) and on a rail node
    offset = np.min(np.abs(track.sleeper_positions() - track.to_rail(receiver.receiver_position)))
    assert offset < 1e-9
    at = int(np.argmin(np.abs(wheel.position - receiver.receiver_position)))
    assert abs(wheel.position[at] - receiver.receiver_position) < 1e-3
    # independent: the infinite floating slab track's Green's-function (periodic) solution at 0.05 Hz
    # (quasi-static), the force over a pad, the ground force per metre under it, per newton
    static = slab_periodic_response(track, track.slab, [0.05], 0.0, [0.0]).ground_force_per_length[0, 0]
    expected = wheel.contact_force[at] * abs(static)
    # 5 km/h: the load's passage over the slab's deflection basin (its length (EI/k)^0.25 = 2.5 m)
    # takes 1.8 s, far below the slab's 9.8 Hz resonance (dynamic amplification ~0.3 %); the finite
    # model (free ends 21 m away, slab elements) adds 1e-4 at most: 0.2 % allowed (5e-5 measured)
    assert receiver.ground_force_per_length[at] == pytest.approx(expected, rel=2e-3)
    # the force per metre under a pad is far below the wheel load over one sleeper spacing (a
    # ballasted track's), since the slab spreads it over metres
    assert expected < 0.5 * wheel.contact_force[at] / track.sleeper_spacing


def test_the_slab_run_writes_the_ground_force_its_spectrum_and_the_insertion_loss(slow_slab_run):
    outcome, out = slow_slab_run
    with open(out / "receiver_velocity.csv") as f:
        header = next(csv.reader(f))
    assert header == ["time_s", "rail_velocity_m_s", "rail_displacement_m", "rail_acceleration_m_s2",
                      "slab_velocity_m_s", "slab_displacement_m", "ground_force_per_length_N_m"]
    rows = np.loadtxt(out / "receiver_velocity.csv", delimiter=",", skiprows=1)
    receiver = outcome.receiver["nonlinear"]
    assert np.allclose(rows[:, 6], receiver.ground_force_per_length, rtol=1e-6, atol=1e-6)
    summary = json.loads((out / "summary.json").read_text())
    # summary.json rounds to six significant digits: 1e-5 relative
    assert summary["max_ground_force_per_length_N_m"] == pytest.approx(receiver.ground_force_per_length.max(), rel=1e-5)
    assert summary["receiver_source"] == "floating slab track sensors (no convolution)"
    # the spectrum is that of the ground force history (railexu.post.spectra), dB re 1 N/m
    from railexu.post.spectra import third_octave_spectrum

    spectrum = third_octave_spectrum(receiver.time, receiver.ground_force_per_length, 1.0, "N/m")
    table = np.genfromtxt(out / "ground_force_spectrum.csv", delimiter=",", names=True)
    assert np.allclose(table["level_dB_re_1_N_m"], spectrum.level_dB, atol=1e-6)
    assert summary["ground_force_spectrum"]["level_dB_re_1_N_m"] == pytest.approx(list(spectrum.level_dB), rel=1e-5)
    loss = np.genfromtxt(out / "insertion_loss.csv", delimiter=",", names=True)
    assert summary["insertion_loss"]["insertion_loss_total_force_dB"] == pytest.approx(
        list(loss["insertion_loss_total_force_dB"]), rel=1e-5, abs=1e-6)


def test_the_whole_force_insertion_loss_below_the_slab_resonance_is_the_mass_spring_transmissibility(slow_slab_run):
    outcome, _ = slow_slab_run
    track = outcome.results["nonlinear"].track
    slab = track.slab
    loss = outcome.insertion_loss
    # independent closed form: far below the rail-on-pad and sleeper-on-ballast resonances (> 80 Hz)
    # the ballasted track passes the whole force on (transmissibility 1), the slab with the rail on
    # it is one mass m_s + m_r on the bearing k_b + i omega c_b (c_b from the loss factor at f0):
    # T = (k_b + i w c_b) / (k_b - (m_s + m_r) w^2 + i w c_b); bands energy-averaged as the run does
    k, m = slab.bearing_stiffness, slab.slab_mass_per_length + track.rail_mass_per_length
    c = slab.bearing_loss_factor * k / (2 * math.pi * math.sqrt(k / slab.slab_mass_per_length) / (2 * math.pi))
    for centre, value in zip(loss["band_centre_Hz"], loss["insertion_loss_total_force_dB"]):
        if centre > 13.0:
            break
        f = np.geomspace(centre * 10 ** -0.05, centre * 10 ** 0.05, 200)
        w = 2 * math.pi * f
        t = (k + 1j * w * c) / (k - m * w**2 + 1j * w * c)
        expected = -10 * math.log10(np.mean(np.abs(t) ** 2))
        # the rail's and sleepers' own inertia and the slab's bending below 13 Hz: 0.4 dB (measured
        # 0.04-0.29 dB, the most in the 12.5 Hz band)
        assert value == pytest.approx(expected, abs=0.4), centre
    # the slab isolates above about sqrt(2) f0: 20 dB or more at 50-100 Hz
    bands = np.asarray(loss["band_centre_Hz"])
    high = (bands > 45.0) & (bands < 110.0)
    assert np.min(np.asarray(loss["insertion_loss_total_force_dB"])[high]) > 20.0


@pytest.mark.slow
def test_railexu_track_on_a_floating_slab_writes_model_periodic_and_insertion_loss(tmp_path):
    import subprocess
    import sys

    done = subprocess.run([sys.executable, "-m", "railexu", "track", str(SLAB_MODEL), "--out", str(tmp_path / "t")],
                          cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert "larger than 1000" not in done.stdout + done.stderr          # the sparse solver's linearisation
    table = np.genfromtxt(tmp_path / "t" / "receptance.csv", delimiter=",", names=True)
    # the built model (66 pads, finite slab with free ends) against the infinite periodic solution:
    # the 0.5 dB for the rail over a pad and at midspan, and for the ground force per metre
    for model, periodic in (("over_sleeper_magnitude_m_per_N", "periodic_over_sleeper_magnitude_m_per_N"),
                            ("midspan_magnitude_m_per_N", "periodic_midspan_magnitude_m_per_N"),
                            ("ground_force_per_length_magnitude_1_per_m",
                             "periodic_ground_force_per_length_magnitude_1_per_m")):
        assert np.max(np.abs(20 * np.log10(table[model] / table[periodic]))) < 0.5, model
    bands = np.genfromtxt(tmp_path / "t" / "insertion_loss.csv", delimiter=",", names=True)
    # the whole force at 2 Hz: the mass-spring transmissibility of slab and rail on the bearing,
    # 1/|1 - (f/f0)^2 + i eta f/f0| with f0 = 9.6 Hz: -0.4 dB (closed form; 0 dB at 0 Hz)
    k, m, eta = 5.0e6, 1312.5 + 60.0, 0.5
    w = 2 * math.pi * 2.0
    c = eta * k / (2 * math.pi * math.sqrt(k / 1312.5) / (2 * math.pi))
    expected = -20 * math.log10(abs((k + 1j * w * c) / (k - m * w * w + 1j * w * c)))
    assert bands["insertion_loss_total_force_dB"][0] == pytest.approx(expected, abs=0.1)
    report = json.loads((tmp_path / "t" / "track_slab.json").read_text())
    assert report["slab_resonance_frequency_Hz"] == pytest.approx(math.sqrt(k / 1312.5) / (2 * math.pi))
    assert (tmp_path / "t" / "receptance.png").stat().st_size > 10_000


@pytest.mark.slow
def test_predicted_contacts_on_the_slab_give_the_implicit_flat_impact():
    from railexu.runner import run_scenario

    with open(SLAB_MODEL, "rb") as f:
        data = tomllib.load(f)
    data["solver"].update(duration=0.015, step=1e-5)
    data["receiver"]["position"] = 0.5
    data["contact"]["model"] = "nonlinear"
    data["bogie"]["profiles"][0]["start"] = 0.3          # the flat hits at 11 ms
    runs = {}
    for coupling in ("implicit", "predicted"):
        data["track"]["contact_coupling"] = coupling
        runs[coupling] = run_scenario(parse_scenario(copy.deepcopy(data)))
    implicit, predicted = (runs[c].results["nonlinear"].wheels[0].contact_force for c in ("implicit", "predicted"))
    assert implicit.max() > 2.5 * implicit[0]                 # the impact
    # the predicted (once-a-step) loads at 1e-5 s against the Newton-coupled contact: as on the
    # ballasted track (5e-5 of the peak there), 4e-5 measured; 1e-3 allowed
    assert np.max(np.abs(predicted - implicit)) < 1e-3 * implicit.max()
