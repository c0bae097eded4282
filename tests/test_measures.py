"""Receiver and contact force measures over stated windows, on signals with known answers."""
from __future__ import annotations

import json
import math

import numpy as np
import pytest

from railexu.post.measures import force_measures, receiver_measures
from railexu.post.windows import passage_window, settling_time

STEP = 5e-5  # s, the receiver's 20 kHz


def test_receiver_measures_of_a_steady_sine_are_its_closed_forms():
    # v = A cos(omega t), 3 s; passage window 1 .. 2.5 s: exactly 120 periods of 80 Hz
    time = np.arange(round(3.0 / STEP)) * STEP
    omega, amplitude = 2 * math.pi * 80.0, 1e-3
    window = passage_window([0.0], 20.0, 35.0, distance_m=15.0)  # (35-15)/20 = 1 s .. (35+15)/20 = 2.5 s
    m = receiver_measures(time, amplitude * np.cos(omega * time), 0.1, window)
    n = m.numbers
    # a window of N+1 samples over an integer number of periods: the sample mean of cos^2 is 1/2
    # to 1/(2(N+1)) = 2e-5 (the end sample counted twice)
    assert n["rms_velocity"].value == pytest.approx(amplitude / math.sqrt(2), rel=5e-5)
    assert n["rms_acceleration"].value == pytest.approx(amplitude * omega / math.sqrt(2), rel=5e-5)
    assert n["rms_displacement"].value == pytest.approx(amplitude / omega / math.sqrt(2), rel=5e-5)
    assert n["velocity_equivalent_level"].value == pytest.approx(
        20 * math.log10(amplitude / math.sqrt(2) / 1e-9), abs=1e-3)
    assert n["mtvv_velocity_1s_linear"].value == pytest.approx(amplitude / math.sqrt(2), rel=1e-4)
    assert m.analysed.complete and not m.warnings


def test_receiver_summary_names_its_window_and_units():
    time = np.arange(round(1.0 / STEP)) * STEP
    window = passage_window([0.0, -2.5], 30.0, 20.0)  # 0.333 .. 1.083 s: the run ends at 1 s
    m = receiver_measures(time, 1e-3 * np.sin(2 * math.pi * 50 * time), 0.05, window)
    summary = json.loads(json.dumps(m.summary()))
    assert summary["window"]["name"] == "passage"
    assert summary["window"]["covers_requested"] is False
    assert summary["window"]["requested_end_s"] == pytest.approx(1.08333)
    assert "velocity_equivalent_level_dB_re_1e-9_m_s" in summary
    assert "mtvv_acceleration_125ms_fast_m_s2" in summary
    assert any("ends at 1.083 s" in w for w in m.warnings)
    assert any("shorter than the 1 s running RMS" in w for w in m.warnings)


def test_peak_force_after_the_default_settling_is_the_steady_state_peak():
    # a start-up transient B exp(-zeta omega t) sin(omega_d t) (60 Hz, 20 %) on a steady force
    # F0 + A sin(2 pi 35 t): after the rule's settling time the transient is below 1 % of B, so the
    # maximum is F0 + A to within 0.01*B
    time = np.arange(round(0.5 / 1e-5)) * 1e-5
    f_n, zeta, big = 60.0, 0.2, 6e3
    omega = 2 * math.pi * f_n
    transient = big * np.exp(-zeta * omega * time) * np.sin(omega * math.sqrt(1 - zeta**2) * time)
    steady = 55e3 + 1e3 * np.sin(2 * math.pi * 35.0 * time)
    settle = settling_time(f_n, zeta)
    m = force_measures(time, steady + transient, settle)
    assert np.max(steady + transient) > 58e3  # the start-up peak a plain maximum would report
    assert m.per_wheel[0]["max_contact_force"].value == pytest.approx(56e3, abs=0.01 * big)
    assert m.analysed.window.start_s == pytest.approx(settle, abs=1e-5)


def test_force_measures_summary_lists_every_wheel():
    time = np.arange(20000) * 1e-5
    forces = np.vstack([60e3 + 500 * np.sin(2 * math.pi * 100 * time), np.full(time.size, 61e3)])
    m = force_measures(time, forces, 0.02, labels=["vehicle 1 axle 1", "vehicle 1 axle 2"])
    summary = m.summary()
    assert [w["wheel"] for w in summary["wheels"]] == ["vehicle 1 axle 1", "vehicle 1 axle 2"]
    assert summary["wheels"][0]["dynamic_rms_contact_force_N"] == pytest.approx(500 / math.sqrt(2), rel=1e-3)
    assert summary["wheels"][1]["max_contact_force_N"] == 61000.0
    assert m.psd.psd.shape[0] == 2 and len(m.spectra) == 2


def test_given_displacement_and_acceleration_are_used_as_they_are():
    time = np.arange(round(1.0 / STEP)) * STEP
    velocity = 1e-3 * np.sin(2 * math.pi * 50 * time)
    m = receiver_measures(time, velocity, 0.05, displacement_m=np.full(time.size, 2e-6),
                          acceleration_m_s2=np.full(time.size, 3.0))
    assert m.numbers["rms_displacement"].value == pytest.approx(2e-6, rel=1e-12)
    assert m.numbers["max_abs_acceleration"].value == 3.0


def test_a_trains_force_measures_in_two_processes_equal_those_of_one(monkeypatch):
    # from PARALLEL_MIN_WHEEL_SAMPLES wheel-samples the wheels are measured in groups in parallel
    # processes: every number, spectrum and PSD line as in one process, bit for bit (each is its
    # wheel's own computation)
    from railexu.processes import PARALLEL_MIN_WHEEL_SAMPLES, worker_count

    rng = np.random.default_rng(3)
    wheels, n = 6, PARALLEL_MIN_WHEEL_SAMPLES // 6 + 1
    time = np.arange(n) * 1e-5
    forces = 5e4 + 2e3 * rng.standard_normal((wheels, n))
    monkeypatch.setenv("RAILEXU_JOBS", "2")
    assert worker_count(None, True, wheels) == 2
    parallel = force_measures(time, forces, 0.01)
    monkeypatch.setenv("RAILEXU_JOBS", "1")
    serial = force_measures(time, forces, 0.01)
    assert parallel.per_wheel == serial.per_wheel
    for a, b in zip(parallel.spectra, serial.spectra, strict=True):
        np.testing.assert_array_equal(a.level_dB, b.level_dB)
    np.testing.assert_array_equal(parallel.psd.psd, serial.psd.psd)
    assert parallel.psd.psd.shape == (wheels, serial.psd.frequency_Hz.size)
