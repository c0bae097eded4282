"""The receiver velocity of whole runs on the continuous track (contact forces from the sensors)."""
import csv
import math
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np

from railexu.runner import run_scenario
from railexu.scenario import load_scenario
from railexu.track import static_support_stiffness

MODELS = Path(__file__).parents[1] / "models"


def continuous(profile=None, duration=0.4, receiver=5.0, model="nonlinear", **bogie):
    scenario = load_scenario(MODELS / "track_continuous.toml")
    scenario = replace(scenario, solver=replace(scenario.solver, duration=duration),
                       contact=replace(scenario.contact, model=model),
                       receiver=replace(scenario.receiver, position=receiver))
    if bogie:
        scenario = replace(scenario, bogie=replace(scenario.bogie, **bogie))
    if profile is not None:
        scenario = replace(scenario, profile=profile)
    return scenario


def test_a_run_without_irregularity_gives_the_moving_load_line_at_the_receiver():
    # Fryba: the static deflection line of a Winkler-supported Euler beam moving with the loads,
    # w(s) = P lam/(2k) exp(-lam|s|)(cos lam s + sin lam|s|); at 100 km/h (far below the critical
    # speed, ~ 500 m/s) the continuous model's quasi-static response is within 2 % of its peak.
    # The closed form is lossless: the track's loss factors are made small (with the ballast's
    # eta = 1 the response at the ~6 Hz passage frequency lags the load, which is physics, not error)
    from railexu.scenario import Profile

    from railexu.post.receiver import receiver_response, track_kernel
    from railexu.simulation import simulate

    scenario = continuous(profile=Profile())
    result = simulate(scenario, "nonlinear")  # constant force, from the Exudyn sensors
    lossless = replace(scenario.continuous_track, rail_loss_factor=0.0, pad_loss_factor=1e-3,
                       ballast_loss_factor=1e-3)
    scenario = replace(scenario, continuous_track=lossless)
    velocity = receiver_response(result, scenario.receiver.position, track_kernel(lossless))
    track = scenario.continuous_track
    k = static_support_stiffness(track)  # N/m^2
    lam = (k / (4.0 * track.rail_bending_stiffness)) ** 0.25
    force = result.statics.contact_force

    def uplift(s):  # upward rail displacement under a downward load P at distance s
        a = lam * np.abs(s)
        return -force * lam / (2 * k) * np.exp(-a) * (np.cos(a) + np.sin(a))

    t = velocity.time
    x0, v = scenario.receiver.position, scenario.vehicle.speed
    starts = [scenario.bogie.start - i * scenario.bogie.wheelbase for i in range(scenario.bogie.wheelsets)]
    dt = 1e-6
    expected = sum((uplift(x0 - (p + v * (t + dt))) - uplift(x0 - (p + v * (t - dt)))) / (2 * dt)
                   for p in starts)
    peak = np.abs(expected).max()
    assert np.abs(velocity.velocity - expected).max() < 0.02 * peak


def test_two_wheels_at_the_same_place_double_the_receiver_velocity():
    # linear superposition: a second wheel coinciding with the first (wheelbase 0) doubles v
    one = run_scenario(continuous(wheelsets=1, duration=0.3)).receiver["nonlinear"]
    two = run_scenario(continuous(wheelsets=2, wheelbase=0.0, duration=0.3)).receiver["nonlinear"]
    np.testing.assert_allclose(two.velocity, 2 * one.velocity, rtol=0, atol=1e-9 * np.abs(one.velocity).max())


def test_the_shares_of_the_wheels_add_up_to_the_receiver_velocity():
    velocity = run_scenario(continuous(duration=0.3)).receiver["nonlinear"]
    np.testing.assert_allclose(velocity.shares.sum(axis=0), velocity.velocity, atol=1e-15)


def test_run_on_the_continuous_track_writes_fit_receiver_and_spectrum(tmp_path):
    path = tmp_path / "s.toml"
    text = (MODELS / "track_continuous.toml").read_text().replace("duration = 1.0", "duration = 0.3")
    path.write_text(text.replace("position = 10.0", "position = 4.0"))
    done = subprocess.run([sys.executable, "-m", "railexu", "run", str(path), "--out", str(tmp_path / "o")],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    out = tmp_path / "o"
    for name in ("receptance.csv", "receptance.png", "track_fit.json", "receiver_velocity.png",
                 "receiver_spectrum.png"):
        assert (out / name).stat().st_size > 0
    with open(out / "nonlinear" / "receiver_velocity.csv") as f:
        assert next(csv.reader(f)) == ["time_s", "rail_velocity_m_s", "wheel1_m_s", "wheel2_m_s"]
    with open(out / "linear" / "receiver_spectrum.csv") as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["band_centre_Hz", "nominal_centre_Hz", "level_dB_re_1e-9_m_s",
                       "acceleration_level_dB_re_1e-6_m_s2"]
    with open(out / "linear" / "contact_force_spectrum.csv") as f:
        assert next(csv.reader(f)) == ["band_centre_Hz", "nominal_centre_Hz", "vehicle1_axle1_level_dB_re_1_N",
                                       "vehicle2_axle1_level_dB_re_1_N"]
    centres = [float(r[0]) for r in rows[1:]]
    # IEC 61260-1 base-10 band centres: 1000 * 10^(n/10)
    n = [10 * math.log10(c / 1000.0) for c in centres]
    assert max(abs(x - round(x)) for x in n) < 1e-7  # centres written with 10 digits


def test_track_command_writes_the_fit(tmp_path):
    done = subprocess.run([sys.executable, "-m", "railexu", "track", str(MODELS / "track_continuous.toml"),
                           "--out", str(tmp_path / "t")], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert "natural frequencies" in done.stdout
    assert (tmp_path / "t" / "receptance.csv").stat().st_size > 0


def test_track_command_on_a_two_dof_track_is_a_user_error(tmp_path):
    done = subprocess.run([sys.executable, "-m", "railexu", "track", str(MODELS / "harmonic.toml"),
                           "--out", str(tmp_path / "t")], capture_output=True, text=True, timeout=60)
    assert done.returncode == 2 and "[track] model" in done.stderr


def test_the_wheels_convolved_in_two_processes_give_the_serial_receiver_velocity():
    # a train's wheels are convolved in groups in parallel processes: every share and the sum as
    # in one process (1e-12 of the peak: a group's hysteretic part may be extended to its own
    # slowest wheel, an FFT of another length; measured 0 here)
    from railexu.post.receiver import receiver_response, track_kernel
    from railexu.simulation import simulate

    scenario = continuous(duration=0.3, wheelsets=4, wheelbase=2.5)
    result = simulate(scenario, "nonlinear")
    kernel = track_kernel(scenario.continuous_track)
    serial = receiver_response(result, scenario.receiver.position, kernel, jobs=1)
    parallel = receiver_response(result, scenario.receiver.position, kernel, jobs=2)
    peak = np.abs(serial.velocity).max()
    assert parallel.shares.shape == serial.shares.shape == (4, serial.time.size)
    np.testing.assert_array_equal(parallel.time, serial.time)
    assert np.abs(parallel.shares - serial.shares).max() <= 1e-12 * peak
    assert np.abs(parallel.velocity - serial.velocity).max() <= 1e-12 * peak
