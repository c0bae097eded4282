"""Decimation of stored time histories: pass band, stop band, zero phase, refused ratios."""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.signal import freqz

from railexu.errors import ScenarioError
from railexu.post.decimate import anti_alias_filter, decimate, decimation_ratio

SOLVER_STEP = 1e-5  # s, 100 kHz
OUTPUT_RATE = 20000.0  # Hz
TIME = np.arange(50000) * SOLVER_STEP  # 0.5 s


def amplitude_in_the_middle(time: np.ndarray, x: np.ndarray, frequency_Hz: float) -> float:
    """Least-squares amplitude of a sine of known frequency, away from the padded ends."""
    keep = (time > 0.05) & (time < 0.45)
    basis = np.column_stack([np.sin(2 * math.pi * frequency_Hz * time[keep]),
                             np.cos(2 * math.pi * frequency_Hz * time[keep])])
    coefficients, *_ = np.linalg.lstsq(basis, x[keep], rcond=None)
    return float(np.hypot(*coefficients))


def test_filter_response_is_flat_to_0_1_dB_up_to_0_4_f_out_and_80_dB_down_from_0_5_f_out():
    h = anti_alias_filter(5)
    f_pass = np.linspace(0.0, 0.4 * OUTPUT_RATE, 2000)
    f_stop = np.linspace(0.5 * OUTPUT_RATE, 0.5 / SOLVER_STEP, 20000)
    _, h_pass = freqz(h, worN=f_pass, fs=1 / SOLVER_STEP)
    _, h_stop = freqz(h, worN=f_stop, fs=1 / SOLVER_STEP)
    assert np.max(np.abs(20 * np.log10(np.abs(h_pass)))) < 0.1
    assert np.max(20 * np.log10(np.abs(h_stop))) < -80.0


@pytest.mark.parametrize("frequency_Hz", [50.0, 2000.0, 8000.0])
def test_sines_in_the_pass_band_keep_their_amplitude_within_0_1_dB(frequency_Hz):
    time_out, x_out = decimate(TIME, np.sin(2 * math.pi * frequency_Hz * TIME), OUTPUT_RATE)
    gain_dB = 20 * math.log10(amplitude_in_the_middle(time_out, x_out, frequency_Hz))
    assert abs(gain_dB) < 0.1


@pytest.mark.parametrize("frequency_Hz", [10500.0, 19000.0, 31000.0])
def test_sines_in_the_stop_band_are_attenuated_by_80_dB(frequency_Hz):
    # 10.5 kHz would fold to 9.5 kHz, 19 kHz to 1 kHz, 31 kHz to 9 kHz; look for the alias
    time_out, x_out = decimate(TIME, np.sin(2 * math.pi * frequency_Hz * TIME), OUTPUT_RATE)
    alias = abs(frequency_Hz - OUTPUT_RATE * round(frequency_Hz / OUTPUT_RATE))
    assert amplitude_in_the_middle(time_out, x_out, alias) < 1e-4


def test_decimation_has_no_delay():
    # the FIR is centred on each kept sample: a 100 Hz sine stays on the solver's time grid
    time_out, x_out = decimate(TIME, np.sin(2 * math.pi * 100.0 * TIME), OUTPUT_RATE)
    np.testing.assert_array_equal(time_out, TIME[::5])
    inner = slice(100, -100)
    np.testing.assert_allclose(x_out[inner], np.sin(2 * math.pi * 100.0 * time_out[inner]), atol=2e-4)


def test_a_static_load_or_a_ramp_does_not_ring_at_the_ends():
    # odd reflection continues a straight line exactly, and the filter (symmetric, unit gain at
    # 0 Hz) passes it unchanged: to rounding, also within the filter's half-length of the ends
    force = 60e3 + 2e4 * TIME
    _, out = decimate(TIME, np.vstack([np.full(TIME.size, 60e3), force]), OUTPUT_RATE)
    np.testing.assert_allclose(out, np.vstack([np.full(TIME.size, 60e3)[::5], force[::5]]), rtol=1e-9)


def test_a_rate_that_does_not_divide_the_solver_rate_is_refused():
    with pytest.raises(ScenarioError, match=r"\[output\] sample_rate = 30000.0: .* 100000 Hz by an integer"):
        decimation_ratio(SOLVER_STEP, 30000.0)
    with pytest.raises(ScenarioError):
        decimation_ratio(SOLVER_STEP, 200000.0)
    assert decimation_ratio(SOLVER_STEP, 20000.0) == 5


@pytest.mark.parametrize("q, samples", [(5, 40001), (5, 300), (50, 100003)])
def test_the_block_convolution_is_the_direct_convolution_of_the_padded_record(q, samples):
    # an independent computation: np.convolve in the time domain of the same odd-reflected record,
    # every q-th sample; over several 16384-sample FFT blocks (40001 samples at q = 5: 3 blocks),
    # one block (300 samples), and q = 50 (1275 taps); equal to rounding (1e-12 of the largest value,
    # where a sample off by one block or one position would be off by the signal itself)
    rng = np.random.default_rng(q + samples)
    time = np.arange(samples) * SOLVER_STEP
    x = np.vstack([rng.normal(size=samples).cumsum(), 6e4 + 1e3 * rng.normal(size=samples)])
    h = anti_alias_filter(q)
    half = (h.size - 1) // 2
    expected = []
    for row in x:
        padded = np.concatenate([2 * row[0] - row[half:0:-1], row, 2 * row[-1] - row[-2:-half - 2:-1]])
        expected.append(np.convolve(padded, h, "valid")[::q])
    time_out, out = decimate(time, x, 1.0 / (SOLVER_STEP * q))
    np.testing.assert_array_equal(time_out, time[::q])
    np.testing.assert_allclose(out, np.array(expected), rtol=0, atol=1e-12 * np.max(np.abs(x)))
