"""The discrete track in scenarios and runs: its [track] keys and their errors, the whole train on one
rail in one Exudyn system, the receiver from the track's own sensors, and `railexu run` end to end."""
from __future__ import annotations

import copy
import csv
import dataclasses
import json
import re
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest

from railexu.errors import ScenarioError
from railexu.scenario import parse_scenario

MODELS = Path(__file__).resolve().parents[1] / "models"
DISCRETE = MODELS / "track_discrete.toml"


def discrete_track_table() -> dict:
    with open(DISCRETE, "rb") as f:
        return tomllib.load(f)["track"]


def on_discrete(data: dict, **track) -> dict:
    """The scenario ``data`` with the discrete track of models/track_discrete.toml (keys updated)."""
    data = copy.deepcopy(data)
    data["track"] = {**discrete_track_table(), **track}
    return data


def perfect_wheel(data: dict, *, duration: float, step: float, speed_kmh: float = 100.0) -> dict:
    """One wheel, no irregularity, nonlinear Hertz."""
    data = copy.deepcopy(data)
    data["profile"] = {"kind": "none"}
    data["contact"]["model"] = "nonlinear"
    data["solver"].update(duration=duration, step=step)
    data["vehicle"]["speed_kmh"] = speed_kmh
    return data


def railexu(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "railexu", *args], cwd=cwd, capture_output=True, text=True,
                          timeout=600)


def scenario_text(**changes: str) -> str:
    """models/track_discrete.toml with ``key = value`` lines replaced (first occurrence of each key,
    a commented-out one made active)."""
    text = DISCRETE.read_text()
    for key, value in changes.items():
        text, n = re.subn(rf"^(# )?{key} = .*$", f"{key} = {value}", text, count=1, flags=re.M)
        assert n == 1, key
    return text


# ---------------------------------------------------------------------------------------------
# [track] model = "discrete": keys, sizing, errors

def test_the_discrete_track_shares_the_continuous_tracks_rail_and_support_keys(default_data):
    scenario = parse_scenario(on_discrete(default_data))
    track = scenario.discrete_track
    assert scenario.track is None and scenario.continuous_track is None
    continuous = track.continuous_equivalent()
    table = discrete_track_table()
    for key in ("rail_bending_stiffness", "pad_stiffness", "pad_loss_factor", "sleeper_mass", "sleeper_spacing",
                "ballast_stiffness", "ballast_loss_factor"):
        assert getattr(track, key) == getattr(continuous, key) == table[key]


def test_without_sleepers_or_length_the_rail_covers_the_run_with_the_end_clearance(default_data):
    data = on_discrete(default_data)
    data["solver"]["duration"] = 0.5
    track = parse_scenario(data).discrete_track
    speed = data["vehicle"]["speed_kmh"] / 3.6
    start, end = 0.0, speed * 0.5                            # the one wheel of harmonic.toml
    assert start - track.rail_start == pytest.approx(track.end_clearance)
    assert track.rail_start + track.length - end >= track.end_clearance
    assert track.rail_start + track.length - end < track.end_clearance + track.sleeper_spacing   # whole spans


def test_length_is_rounded_up_to_whole_sleeper_spans(default_data):
    track = parse_scenario(on_discrete(default_data, length=60.1)).discrete_track
    assert track.sleepers == 101 and track.length == pytest.approx(60.6)


@pytest.mark.parametrize("track, message", [
    ({"sleepers": 10}, r"^\[track\] sleepers = 10: at least \d+ sleepers"),
    ({"length": 6.0}, r"^\[track\] length = 6.0: at least \d+ sleepers"),
    ({"sleepers": 100, "length": 60.0}, r"^\[track\] sleepers/length = \[100, 60.0\]: give either"),
    ({"elements_per_span": 3}, r"^\[track\] elements_per_span = 3: an even integer >= 2"),
    ({"rail_start": 0.0}, r"^\[track\] rail_start = 0.0: a number <= -10 m"),
    ({"beam": "bernoulli"}, r'^\[track\] beam = "bernoulli": one of "euler", "timoshenko"'),
    ({"beam": "timoshenko", "rail_rotary_inertia": 0.24}, r"^\[track\] rail_shear_stiffness"),
    ({"rail_shear_stiffness": 2.49e8}, r'^\[track\] rail_shear_stiffness = 249000000.0: only with beam = '
                                       r'"timoshenko"'),
    ({"sleeper_spacing": -0.6}, r"^\[track\] sleeper_spacing = -0.6: a number > 0"),
    ({"pad_damping": 1e4}, r"^\[track\] pad_loss_factor/pad_damping = .*give either"),
])
def test_bad_discrete_track_values_name_the_key_value_and_what_is_allowed(default_data, track, message):
    with pytest.raises(ScenarioError, match=message):
        parse_scenario(on_discrete(default_data, **track))


def test_a_receiver_outside_the_given_rail_is_refused(default_data):
    data = on_discrete(default_data, sleepers=60)
    data["receiver"] = {"position": 100.0}
    with pytest.raises(ScenarioError, match=r"^\[track\] sleepers = 60: .*the receiver is at 100 m"):
        parse_scenario(data)


#: A Timoshenko UIC60 rail (recalled: kappa G A = 0.4 * 81 GPa * 76.9 cm^2, rho I = 7850 kg/m^3 * 3055 cm^4)
TIMOSHENKO = {"beam": "timoshenko", "rail_shear_stiffness": 2.49e8, "rail_rotary_inertia": 0.24}


def test_a_timoshenko_rail_gets_12_elements_per_span_an_euler_rail_4_unless_given(default_data):
    assert parse_scenario(on_discrete(default_data)).discrete_track.elements_per_span == 4
    track = parse_scenario(on_discrete(default_data, **TIMOSHENKO)).discrete_track
    assert (track.beam, track.elements_per_span) == ("timoshenko", 12)
    assert (track.rail_shear_stiffness, track.rail_rotary_inertia) == (2.49e8, 0.24)
    given = parse_scenario(on_discrete(default_data, **TIMOSHENKO, elements_per_span=8)).discrete_track
    assert given.elements_per_span == 8


def test_switching_a_timoshenko_track_from_continuous_to_discrete_keeps_its_beam_keys(default_data):
    with open(MODELS / "track_continuous.toml", "rb") as f:
        table = {**tomllib.load(f)["track"], **TIMOSHENKO}
    data = copy.deepcopy(default_data)
    data["track"] = table
    continuous = parse_scenario(copy.deepcopy(data)).continuous_track
    data["track"] = {**table, "model": "discrete"}
    discrete = parse_scenario(data).discrete_track
    for key in ("beam", "rail_shear_stiffness", "rail_rotary_inertia", "rail_bending_stiffness"):
        assert getattr(discrete, key) == getattr(continuous, key), key
    assert discrete.continuous_equivalent().beam == "timoshenko"


def test_a_bad_discrete_value_is_one_line_and_exit_status_2(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(scenario_text(elements_per_span="5"))
    done = railexu("run", str(path), "--out", str(tmp_path / "out"), cwd=tmp_path)
    assert done.returncode == 2
    assert done.stderr.strip().count("\n") == 0
    assert "[track] elements_per_span = 5: an even integer >= 2" in done.stderr
    assert not (tmp_path / "out").exists()


# ---------------------------------------------------------------------------------------------
# the whole train on one rail

def run_discrete(data: dict):
    from railexu.runner import run_scenario

    return run_scenario(parse_scenario(data))


@pytest.fixture(scope="module")
def bogie_runs():
    """A two-wheel bogie on the discrete track, no irregularity on wheel 1; wheel 2 once perfect and
    once with a flat: 40 ms at 5e-5 s."""
    from railexu.defaults import default_scenario_path

    with open(default_scenario_path(), "rb") as f:
        data = tomllib.load(f)
    data = on_discrete(data)
    data["contact"]["model"] = "nonlinear"
    data["solver"].update(duration=0.04, step=5e-5)
    data["receiver"] = {"position": 0.3}
    flat = {"kind": "flat", "shape": "rounded", "depth": 0.9e-3, "length": 0.08, "start": 0.3,
            "follow": "wheel_centre"}
    data["bogie"]["profiles"] = [{"kind": "none"}, {"kind": "none"}]
    perfect = run_discrete(data)
    data["bogie"]["profiles"] = [{"kind": "none"}, flat]
    flatted = run_discrete(data)
    return perfect, flatted


def test_the_wheels_start_at_the_static_solution_of_the_shared_rail(bogie_runs):
    perfect, _ = bogie_runs
    result = perfect.results["nonlinear"]
    for wheel in result.wheels:
        # t = 0 is the static state: the contact force is the wheel's static force (to the Newton
        # tolerance), the histories start at zero (displacements from the static state)
        assert wheel.contact_force[0] == pytest.approx(wheel.static_force, rel=1e-6)
        assert abs(wheel.wheel_displacement[0]) < 1e-12 and abs(wheel.rail_displacement[0]) < 1e-12
    # over the first sleeper span the perfect wheels stay within 3 % of their static force (the
    # sleeper-passing ripple; a wrong static start would give an impact of the order of the load)
    keep = result.time < 0.6 / result.scenario.speed
    for wheel in result.wheels:
        assert np.max(np.abs(wheel.contact_force[keep] / wheel.static_force - 1.0)) < 0.03


def test_the_wheels_interact_through_the_rail(bogie_runs):
    perfect, flatted = bogie_runs
    # on per-wheel 2-DOF tracks the leading wheel cannot feel the trailing wheel's flat; on the shared
    # rail (2.5 m behind, the impact's waves reach it) it does: a change of more than 1 % of its static force
    f_perfect = perfect.results["nonlinear"].wheels[0].contact_force
    f_flatted = flatted.results["nonlinear"].wheels[0].contact_force
    static = perfect.results["nonlinear"].wheels[0].static_force
    impact = flatted.results["nonlinear"].wheels[1].contact_force
    assert impact.max() > 2.0 * static           # the flat does hit wheel 2
    assert np.max(np.abs(f_flatted - f_perfect)) > 0.01 * static


def test_the_receiver_is_the_tracks_own_sensor(bogie_runs):
    perfect, _ = bogie_runs
    receiver = perfect.receiver["nonlinear"]
    result = perfect.results["nonlinear"]
    assert receiver.time.shape == result.time.shape          # recorded every step, no convolution
    # the rail velocity is the time derivative of the rail displacement the same sensors recorded
    # (trapezoidal rule: the generalized-alpha update is second order; 2 % of the peak)
    integrated = receiver.displacement[0] + np.concatenate(
        [[0.0], np.cumsum(0.5 * (receiver.velocity[1:] + receiver.velocity[:-1]) * np.diff(receiver.time))])
    assert np.max(np.abs(integrated - receiver.displacement)) < 0.02 * np.max(np.abs(receiver.displacement))
    # the leading wheel passes the receiver at 0.3 m at t = 0.011 s: the rail goes down under it
    # (its static deflection under 48 kN is about 0.5 mm: between 0.2 and 1 mm)
    assert -1e-3 < receiver.displacement.min() < -2e-4
    metrics = perfect.metrics("nonlinear")
    assert metrics["receiver_source"] == "discrete track sensors (no convolution)"
    assert metrics["max_abs_receiver_velocity_m_s"] == pytest.approx(np.abs(receiver.velocity).max())


def test_a_slow_wheel_on_a_timoshenko_rail_deflects_it_by_the_static_line_with_shear(default_data):
    from railexu.track.discrete import static_deflection

    # 20 km/h: quasi-static (the first bending resonance of the track, ~100 Hz, is far above the
    # wheel's passage time over a sleeper span, 0.11 s); the wheel passes the receiver at 54 ms
    data = perfect_wheel(on_discrete(default_data, **TIMOSHENKO), duration=0.06, step=1e-4, speed_kmh=20.0)
    data["receiver"] = {"position": 0.3}
    run = run_discrete(data)
    result, receiver = run.results["nonlinear"], run.receiver["nonlinear"]
    track = result.track
    assert (track.beam, track.elements_per_span) == ("timoshenko", 12)
    wheel = result.wheels[0]
    at = int(np.argmin(np.abs(wheel.position - receiver.receiver_position)))
    x_receiver = track.to_rail(receiver.receiver_position)
    expected = -static_deflection(track, [track.to_rail(wheel.position[at])], [wheel.contact_force[at]],
                                  [x_receiver])[0]
    euler = -static_deflection(dataclasses.replace(track, beam="euler"), [track.to_rail(wheel.position[at])],
                               [wheel.contact_force[at]], [x_receiver])[0]
    # the closed-form static line of the finite track on its supports (free-beam flexibility with
    # the shear term u/(2 kappa G A)): the run is within 1 % of it (inertia at 20 km/h and the
    # sleeper-passing ripple), while the Euler rail's line is more than 2 % away (shear flexibility)
    assert receiver.displacement[at] == pytest.approx(expected, rel=0.01)
    assert abs(euler / expected - 1.0) > 0.02


# ---------------------------------------------------------------------------------------------
# through `railexu run`

@pytest.mark.slow
def test_a_perfect_wheel_run_through_railexu_run_shows_the_sleeper_passing_frequency(tmp_path, default_data):
    data = perfect_wheel(on_discrete(default_data), duration=0.4, step=1e-4)
    text = []
    for section, table in data.items():
        text.append(f"[{section}]")
        text += [f"{k} = {json.dumps(v)}" for k, v in table.items()]
    path = tmp_path / "perfect.toml"
    path.write_text("\n".join(text) + "\n")
    done = railexu("run", str(path), "--out", str(tmp_path / "out"), cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    rows = np.loadtxt(tmp_path / "out" / "time_history.csv", delimiter=",", skiprows=1)
    t, force = rows[:, 0], rows[:, 1]
    keep = t > 0.1                                              # after the start-up
    f = force[keep] - force[keep].mean()
    spectrum = np.abs(np.fft.rfft(f * np.hanning(len(f))))
    freq = np.fft.rfftfreq(len(f), t[1] - t[0])
    line = 100.0 / 3.6 / 0.6                                    # V/d = 46.3 Hz
    background = np.median(spectrum[(freq > 5.0) & (freq < 400.0)])
    for harmonic in (1, 2):
        near = np.abs(freq - harmonic * line) < 4.0             # bins of 3.3 Hz
        assert spectrum[near].max() > 10.0 * background, harmonic
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["track_discrete"]["sleeper_passing_frequency_Hz"] == pytest.approx(line)
    assert summary["track_discrete"]["contact_coupling_used"] == "implicit"     # "auto" at 1e-4 s


@pytest.mark.slow
def test_the_discrete_default_scenario_runs_through_the_cli(tmp_path):
    path = tmp_path / "discrete.toml"
    # the global model on the discrete track, shortened: the flat (1.0 m rolled) hits at 36 ms
    # (at 1e-5 s: "auto" predicts the contact forces)
    path.write_text(scenario_text(duration="0.045", step="1e-5", position="0.5"))
    done = railexu("run", str(path), "--out", str(tmp_path / "out"), cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    for model in ("nonlinear", "linear"):
        folder = tmp_path / "out" / model
        with open(folder / "receiver_velocity.csv") as f:
            header = next(csv.reader(f))
        assert header == ["time_s", "rail_velocity_m_s", "rail_displacement_m", "rail_acceleration_m_s2",
                          "sleeper_velocity_m_s", "sleeper_displacement_m"]
        summary = json.loads((folder / "summary.json").read_text())
        assert summary["receiver_source"] == "discrete track sensors (no convolution)"
        assert summary["track_discrete"]["contact_coupling_used"] == "predicted"
        # the sensors sit on the beam node nearest 0.5 m: within half an element (0.15 m / 2)
        assert summary["receiver_position_m"] == pytest.approx(0.5, abs=0.075 + 1e-9)
        assert summary["max_contact_force_N"] > 2 * summary["static_contact_force_N"]     # the flat's impact
        assert (folder / "time_history_wheel2.csv").exists() and (folder / "receiver_spectrum.csv").exists()
    assert "RMS rail velocity at 0.55 m" in done.stdout      # the node nearest 0.5 m


# ---------------------------------------------------------------------------------------------
# railexu track on a discrete track

@pytest.mark.slow
def test_railexu_track_writes_the_model_periodic_and_continuous_receptances(tmp_path):
    import math

    done = railexu("track", str(DISCRETE), "--out", str(tmp_path / "track"), cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    with open(tmp_path / "track" / "receptance.csv") as f:
        header = next(csv.reader(f))
    assert header[:5] == ["frequency_Hz", "over_sleeper_magnitude_m_per_N", "over_sleeper_phase_deg",
                          "midspan_magnitude_m_per_N", "midspan_phase_deg"]
    table = np.genfromtxt(tmp_path / "track" / "receptance.csv", delimiter=",", names=True)
    frequency = table["frequency_Hz"]
    assert frequency[0] == pytest.approx(20.0) and frequency[-1] == pytest.approx(3000.0)
    # the built Exudyn model (beam elements, finite rail) against the independent periodic solution
    # (Green's function and 801 support reactions), same damping model: the issue allows 0.5 dB;
    # the model-level test measures 0.003 dB on 120 sleepers; this rail (66 sleepers, sized to the
    # run of models/track_discrete.toml) adds its free ends' reflections, 0.1 dB at most
    for where in ("over_sleeper", "midspan"):
        diff = 20 * np.log10(table[f"{where}_magnitude_m_per_N"] / table[f"periodic_{where}_magnitude_m_per_N"])
        assert np.max(np.abs(diff)) < 0.5, where
    # over a sleeper and at midspan differ most at the pinned-pinned resonance (midspan peak, sleeper dip)
    band = (frequency > 1000.0) & (frequency < 2000.0)
    peak = frequency[band][np.argmax(table["midspan_magnitude_m_per_N"][band])]
    report = json.loads((tmp_path / "track" / "track_discrete.json").read_text())
    # the free rail's wave of length 2d, closed form (Euler): (pi/d)^2 sqrt(EI/m) / (2 pi)
    expected = (math.pi / 0.6) ** 2 * math.sqrt(6.42e6 / 60.0) / (2 * math.pi)
    assert report["pinned_pinned_frequency_Hz"] == pytest.approx(expected, rel=1e-12)
    # the pads stiffen the rail at its supports: the peak sits a few per cent above the free rail's
    # frequency (10 % allowed, as in test_discrete_track)
    assert abs(peak / expected - 1.0) < 0.1
    # the continuous support of the same rail, pads and ballast: close below the pinned-pinned band
    # (within 1.5 dB below 200 Hz, where the support acts as a whole), not near it
    low = frequency < 200.0
    cont = 20 * np.log10(table["midspan_magnitude_m_per_N"] / table["continuous_magnitude_m_per_N"])
    assert np.max(np.abs(cont[low])) < 1.5
    assert np.max(np.abs(cont[band])) > 3.0
    assert (tmp_path / "track" / "receptance.png").stat().st_size > 10_000
    assert "pinned-pinned" in done.stdout


def test_a_train_of_real_vehicles_runs_on_the_discrete_track_from_its_static_state(default_data):
    data = on_discrete(default_data)
    del data["vehicle"]
    data["train"] = {"speed_kmh": 100.0, "vehicles": ["manchester_coach"]}
    data["profile"] = {"kind": "none"}
    data["contact"]["model"] = "nonlinear"
    data["solver"].update(duration=0.005, step=1e-5)
    outcome = run_discrete(data)
    result = outcome.results["nonlinear"]
    assert [w.label for w in result.wheels] == [f"vehicle 1 axle {i}" for i in (1, 2, 3, 4)]
    for wheel in result.wheels:
        # the lever rule's static load on each wheel, and the shared rail's static line under all four
        assert wheel.contact_force[0] == pytest.approx(wheel.static_force, rel=1e-6)
        assert np.max(np.abs(wheel.contact_force / wheel.static_force - 1.0)) < 0.03
    assert "vehicle 1 carbody bounce" in result.bodies


def test_a_rough_run_on_the_discrete_track_settles_by_the_modal_rule_of_its_smeared_support(default_data):
    # Roughness is under the wheel from t = 0, so the start-up transient rule applies; the discrete
    # track has no 2-DOF matrices of its own, so the rule takes the wheel on the 2-DOF fit of the
    # continuous equivalent with the discrete model's viscous dampers (a 40-60 Hz wheel-track mode,
    # tens of ms: far from both 0 and the whole run).
    from railexu.runner import run_scenario

    data = perfect_wheel(on_discrete(default_data), duration=0.02, step=1e-5)
    data["profile"] = {"kind": "harmonic", "amplitude": 10e-6, "wavelength": 0.1}
    data.pop("receiver", None)
    data.pop("bogie", None)
    outcome = run_scenario(parse_scenario(data))
    settling = outcome.analysis["nonlinear"].settling
    assert settling.rule["natural_frequency_Hz"].min() == pytest.approx(47, rel=0.2)
    assert 0.01 < settling.rule["rule_settling_time_s"] < 0.5


@pytest.mark.slow
def test_railexu_track_on_a_timoshenko_rail_uses_its_elements_and_its_periodic_solution(tmp_path):
    import math

    path = tmp_path / "timoshenko.toml"
    path.write_text(scenario_text(beam='"timoshenko"').replace(
        'beam = "timoshenko"\n', 'beam = "timoshenko"\nrail_shear_stiffness = 2.49e8\nrail_rotary_inertia = 0.24\n', 1))
    done = railexu("track", str(path), "--out", str(tmp_path / "track"), cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    table = np.genfromtxt(tmp_path / "track" / "receptance.csv", delimiter=",", names=True)
    report = json.loads((tmp_path / "track" / "track_discrete.json").read_text())
    assert report["discrete_track"]["beam"] == "timoshenko"
    assert report["discrete_track"]["elements_per_span"] == 12
    # the built Timoshenko model against the Timoshenko periodic solution: the 0.5 dB (the
    # model-level test measures 0.20 dB at 12 elements per span on 120 sleepers)
    for where in ("over_sleeper", "midspan"):
        diff = 20 * np.log10(table[f"{where}_magnitude_m_per_N"] / table[f"periodic_{where}_magnitude_m_per_N"])
        assert np.max(np.abs(diff)) < 0.5, where
    # the pinned-pinned frequency is the Timoshenko root (independent closed form here: the lower
    # root of (m R/S) w^4 - (m + k^2 (R + m EI/S)) w^2 + EI k^4 = 0 at k = pi/d), below Euler's
    ei, m, s, r, k = 6.42e6, 60.0, 2.49e8, 0.24, math.pi / 0.6
    a, b, c = m * r / s, m + k * k * (r + m * ei / s), ei * k**4
    expected = math.sqrt((b - math.sqrt(b * b - 4 * a * c)) / (2 * a)) / (2 * math.pi)
    assert report["pinned_pinned_frequency_Hz"] == pytest.approx(expected, rel=1e-9)
    assert expected < 0.95 * k * k * math.sqrt(ei / m) / (2 * math.pi)
    # and the model's midspan peak sits within 10 % of it (the pads stiffen the rail at its supports)
    frequency = table["frequency_Hz"]
    band = (frequency > 850.0) & (frequency < 2000.0)          # above the pad resonance's decline
    peak = frequency[band][np.argmax(table["midspan_magnitude_m_per_N"][band])]
    assert abs(peak / expected - 1.0) < 0.1
