"""One-third-octave spectra against acoustic-toolbox, and the Welch PSD against the variance."""
from __future__ import annotations

import math

import numpy as np
import pytest

from railexu.bands import band_centres
from railexu.post.spectra import (fft_length, power_spectral_density, resolvable_band_range,
                                  third_octave_spectrum)

RATE = 20000.0  # Hz


def test_welch_psd_integrates_to_the_variance_of_white_noise():
    # 2**20 samples: the Hann-weighted mean square of ~1000 half-overlapping segments scatters
    # about the variance by ~sqrt(2*1.9/2**20) = 0.2 %; 1 % is five standard deviations
    rng = np.random.default_rng(12)
    x = 3.0 + 0.7 * rng.standard_normal(2**20)
    time = np.arange(x.size) / RATE
    psd = power_spectral_density(time, x, "N")
    assert psd.mean_square() == pytest.approx(np.var(x), rel=1e-2)
    assert psd.frequency_Hz[1] == pytest.approx(10.0)  # 0.1 s segments
    assert psd.segments == 1 + (x.size - 2000) // 1000


def test_welch_psd_of_a_sine_peaks_at_its_frequency():
    time = np.arange(20000) / RATE
    psd = power_spectral_density(time, np.sin(2 * math.pi * 440.0 * time), "m/s")
    assert psd.frequency_Hz[np.argmax(psd.psd)] == pytest.approx(440.0, abs=10.0)


def test_each_wheel_gets_its_own_psd():
    time = np.arange(20000) / RATE
    forces = np.vstack([np.sin(2 * math.pi * 100 * time), 2 * np.sin(2 * math.pi * 300 * time)])
    psd = power_spectral_density(time, forces, "N")
    assert psd.psd.shape == (2, psd.frequency_Hz.size)
    np.testing.assert_allclose(psd.mean_square(), [0.5, 2.0], rtol=1e-2)  # A^2/2, Hann leakage < 1 %


def test_resolvable_range_holds_two_lines_in_the_lowest_band():
    low, high = resolvable_band_range(1.0, 1 / RATE)
    # the 10 Hz band (8.9 .. 11.2 Hz) holds lines 9, 10, 11 and is 0.23*10 Hz wide
    assert low == pytest.approx(2 / (10**0.05 - 10**-0.05), rel=1e-12)
    assert high * 10**0.05 == pytest.approx(RATE / 2)


def test_one_third_octave_levels_of_sines_at_band_centres_are_their_rms_levels():
    # one sine on the periodogram line nearest to every other band centre: each band holds A^2/2
    time = np.arange(int(2 * RATE)) / RATE
    centres = band_centres(16.0, 5000.0)[::2]
    amplitudes = 1e-4 * (1.0 + np.arange(centres.size) % 3)
    x = sum(a * np.sin(2 * math.pi * round(c) * time) for a, c in zip(amplitudes, centres))
    spectrum = third_octave_spectrum(time, x, 1e-9, "m/s", 16.0, 5000.0)
    np.testing.assert_allclose(spectrum.level_dB[::2], 20 * np.log10(amplitudes / math.sqrt(2) / 1e-9),
                               atol=1e-9)
    assert spectrum.nominal_Hz[0] == 16.0 and spectrum.nominal_Hz[-1] == 5000.0


def test_one_third_octave_levels_match_acoustic_toolbox_fft_bands():
    # acoustic-toolbox integrates its own power spectrum over IEC 61260-1 base-10 bands (band
    # membership lower < f <= upper, here lower <= f < upper: no line of a 2 s record falls on an
    # irrational edge), so both agree to rounding
    acoustic_signal = pytest.importorskip("acoustic_toolbox.signal")
    rng = np.random.default_rng(3)
    x = rng.standard_normal(int(2 * RATE))
    time = np.arange(x.size) / RATE
    ours = third_octave_spectrum(time, x, 1e-6, "m/s^2", 20.0, 6300.0)
    bands, theirs = acoustic_signal.third_octaves(x, RATE, frequencies=ours.nominal_Hz, ref=1e-6)
    np.testing.assert_allclose(bands.center, ours.centre_Hz, rtol=1e-12)
    np.testing.assert_allclose(ours.level_dB, theirs, atol=1e-9)


def test_one_third_octave_levels_match_acoustic_toolbox_filter_bank_on_band_centre_sines():
    # an independent method: acoustic-toolbox's time-domain Butterworth band filters (order 8,
    # gain 1 at the centre). Sines sit two bands apart, where the neighbouring filters pass
    # 1/(1 + 4.1**8) ~ 1e-5 of the power (Butterworth prototype at (1.585 - 0.631)/0.2308 band
    # widths, 5e-5 dB), and within 0.5 % of the centres (integer Hz), where the gain is 1 to 1e-8.
    # The first 0.5 s (filter transients) are left out and 1 s of integer-Hz sines is kept; the
    # residue of the slowest (40 Hz) filter's transient is what remains: measured <= 0.002 dB, the
    # tolerance 0.01 dB.
    acoustic_signal = pytest.importorskip("acoustic_toolbox.signal")
    time = np.arange(int(2 * RATE)) / RATE
    centres = band_centres(40.0, 2500.0)[::2]
    amplitudes = 1e-4 * (1.0 + np.arange(centres.size) % 3)
    x = sum(a * np.sin(2 * math.pi * round(c) * time) for a, c in zip(amplitudes, centres))
    ours = third_octave_spectrum(time, x, 1e-9, "m/s", centres[0], centres[-1])
    _, filtered = acoustic_signal.bandpass_third_octaves(x, RATE, frequencies=ours.nominal_Hz, order=8)
    kept = (time >= 0.5) & (time < 1.5)
    theirs = 10 * np.log10(np.mean(filtered[:, kept] ** 2, axis=-1) / 1e-9**2)
    np.testing.assert_allclose(ours.level_dB[::2], theirs[::2], atol=0.01)


def test_band_analysis_cuts_the_record_to_a_fast_fft_length_and_says_so():
    # 100 003 is prime: the analysis keeps the largest length without prime factors above 13
    # and reports the interval it analysed; consecutive such lengths are within 0.6 % above 1e5
    time = np.arange(100003) * 1e-5
    spectrum = third_octave_spectrum(time, np.sin(2 * math.pi * 1000.0 * time), 1e-9, "m/s")
    used = fft_length(time.size)
    remainder = used
    for prime in (2, 3, 5, 7, 11, 13):
        while remainder % prime == 0:
            remainder //= prime
    assert remainder == 1 and 0.994 * time.size < used <= time.size
    assert (spectrum.start_s, spectrum.end_s) == (time[0], time[used - 1])


@pytest.mark.parametrize("shape, per_segment", [((3, 50001), 1000), ((40001,), 999), ((2, 3, 1234), 64)])
def test_the_welch_psd_is_scipys_welch(shape, per_segment):
    # railexu's own Welch (segments of every channel at once) against scipy.signal.welch with the
    # same settings; even and odd segment lengths (the Nyquist line), channels in several axes.
    # 1e-12: the two sum the same numbers in other orders (measured 5e-15)
    from scipy.signal import welch

    from railexu.post.spectra import welch_density

    x = np.random.default_rng(7).standard_normal(shape) * 3.0 + 100.0  # a large mean: the detrend
    frequency, psd = welch(x, 1e5, window="hann", nperseg=per_segment, noverlap=per_segment // 2,
                           detrend="constant", scaling="density")
    ours_frequency, ours = welch_density(x, 1e5, per_segment, per_segment // 2)
    np.testing.assert_array_equal(ours_frequency, frequency)
    assert ours.shape == psd.shape
    assert np.max(np.abs(ours - psd)) <= 1e-12 * np.max(psd)
