"""One-third-octave and narrow-band (Welch) spectra of the receiver and of the contact forces.

One-third-octave band levels come from :func:`railexu.bands.band_levels` (IEC 61260-1 base-10
bands, periodogram of the whole window); this module picks the bands a record resolves and
carries the reference and unit with the levels.

Narrow band: Welch's method as :func:`scipy.signal.welch` computes it (:func:`welch_density`,
written here with :mod:`scipy.fft` on the segments of each channel at once: a train's 32 forces of
815,617 samples took 2 s through scipy.signal's short-time FFT; the tests check it against
:func:`scipy.signal.welch`), one-sided power spectral density (``scaling="density"``, u^2/Hz), Hann window, segments of ``defaults["analysis.psd_segment_duration"]`` = 0.1 s (10 Hz
line spacing; a record shorter than one segment is one segment), 50 % overlap, the mean of each
segment removed (``detrend="constant"``). With this scaling the integral of the PSD over
frequency (the sum times the line spacing) equals the Hann-weighted mean square of the segments
about their means, i.e. the variance of a stationary signal. Levels of a PSD are
``10*log10(PSD/x_0^2)`` dB re x_0^2/Hz (e.g. dB re (1e-9 m/s)^2/Hz, dB re 1 N^2/Hz).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view
from scipy import fft as sp_fft

from railexu.bands import band_levels, band_numbers, nominal_centre
from railexu.defaults import defaults

#: Fewest periodogram lines a one-third-octave band must hold to be reported.
MIN_LINES_PER_BAND = 2


def _is_smooth(n: int) -> bool:
    """True when ``n`` has no prime factor above 13 (a length the FFT does fast)."""
    for prime in (2, 3, 5, 7, 11, 13):
        while n % prime == 0:
            n //= prime
    return n == 1


def fft_length(samples: int) -> int:
    """Largest 13-smooth number (no prime factor above 13) <= ``samples``: the record length a
    one-third-octave analysis uses.

    An FFT of a length with a large prime factor is ~100 times slower (100 001 = 11 x 9091:
    ~120 ms against ~1.8 ms for 100 000 or 100 100 = 2^2 5^2 7 11 13); consecutive 13-smooth
    numbers lie within 2 % of each other above 1000 samples, 1 % above 10 000 and 0.6 % above
    100 000, so at most that fraction of the window is left off, at its end.
    """
    n = int(samples)
    while n > 1 and not _is_smooth(n):
        n -= 1
    return max(n, 1)


def resolvable_band_range(duration_s: float, sample_step_s: float,
                          max_frequency_Hz: float | None = None) -> tuple[float, float]:
    """Range of band centres, Hz, a record of ``duration_s`` sampled every ``sample_step_s`` resolves.

    A band of width ``(10**0.05 - 10**-0.05)*f = 0.2308*f`` holds :data:`MIN_LINES_PER_BAND`
    periodogram lines (spacing 1/duration) from ``f = 2/(0.2308*duration) = 8.67/duration``; the
    highest band's upper edge ``1.122*f`` must stay below the Nyquist frequency and below
    ``max_frequency_Hz`` (e.g. 0.8 of the track kernel's maximum frequency) if given.
    """
    width = 10.0**0.05 - 10.0**-0.05
    low = MIN_LINES_PER_BAND / (width * duration_s)
    high = 0.5 / sample_step_s / 10.0**0.05
    if max_frequency_Hz is not None:
        high = min(high, max_frequency_Hz)
    return low, high


@dataclass
class ThirdOctaveSpectrum:
    """One-third-octave band levels of a signal.

    Attributes
    ----------
    centre_Hz : ndarray
        Exact band centres, Hz (IEC 61260-1 base 10).
    nominal_Hz : ndarray
        Nominal labels of the bands (31.5, 1000, ...), Hz.
    level_dB : ndarray
        Band levels, dB re ``reference`` (NaN for a band without periodogram lines).
    reference : float
        Reference RMS value, in ``unit``.
    unit : str
        Unit of the signal and the reference (``"m/s"``, ``"m/s^2"``, ``"N"``).
    start_s, end_s : float
        First and last sample analysed, s (the record cut to :func:`fft_length` samples).
    """

    centre_Hz: np.ndarray
    nominal_Hz: np.ndarray
    level_dB: np.ndarray
    reference: float
    unit: str
    start_s: float
    end_s: float

    def to_dict(self) -> dict[str, object]:
        """Columns, reference (``"1e-09 m/s"``) and analysed interval for JSON."""
        return {"centre_Hz": self.centre_Hz, "nominal_Hz": self.nominal_Hz, "level_dB": self.level_dB,
                "reference": f"{self.reference:g} {self.unit}", "start_s": self.start_s,
                "end_s": self.end_s}


def third_octave_spectrum(time_s: np.ndarray, values: np.ndarray, reference: float, unit: str,
                          low_Hz: float | None = None, high_Hz: float | None = None) -> ThirdOctaveSpectrum:
    """One-third-octave band levels of a uniformly sampled signal, dB re ``reference``.

    The record is cut at its end to :func:`fft_length` samples (at most 2 % of it above 1000
    samples; the spectrum's ``start_s``/``end_s`` say what it covers).

    Parameters
    ----------
    time_s : ndarray
        Uniform sample times, s (the window analysed: settled, or the passage).
    values : ndarray
        Samples, unit ``unit``; the mean belongs to no band.
    reference : float
        Reference RMS value (:func:`railexu.post.levels.reference_value`).
    unit : str
        Unit of ``values`` and ``reference``.
    low_Hz, high_Hz : float, optional
        Range of band centres; default :func:`resolvable_band_range` (``high_Hz`` given is still
        capped below the Nyquist frequency).

    Returns
    -------
    ThirdOctaveSpectrum
        With no band (empty arrays) when the record is too short for any band in the range
        (a band needs :data:`MIN_LINES_PER_BAND` periodogram lines: 8.67/duration Hz and up).
    """
    t = np.asarray(time_s, dtype=float)
    step = (t[-1] - t[0]) / (t.size - 1)
    used = fft_length(t.size)
    t, x = t[:used], np.asarray(values, dtype=float)[:used]
    default_low, default_high = resolvable_band_range(t.size * step, step, high_Hz)
    low = default_low if low_Hz is None else low_Hz
    if not low <= default_high or band_numbers(low, default_high).size == 0:
        # a record too short for the lowest band the range allows: no band, stated by empty arrays
        empty = np.array([], dtype=float)
        return ThirdOctaveSpectrum(centre_Hz=empty, nominal_Hz=empty, level_dB=empty, reference=float(reference),
                                   unit=unit, start_s=float(t[0]), end_s=float(t[-1]))
    centres, level = band_levels(x, step, low, default_high, reference)
    nominal = np.array([nominal_centre(c) for c in centres])
    return ThirdOctaveSpectrum(centre_Hz=centres, nominal_Hz=nominal, level_dB=level,
                               reference=float(reference), unit=unit, start_s=float(t[0]),
                               end_s=float(t[-1]))


@dataclass
class PowerSpectralDensity:
    """One-sided power spectral density (Welch).

    Attributes
    ----------
    frequency_Hz : ndarray
        Line frequencies, Hz (spacing 1/segment duration).
    psd : ndarray
        PSD, unit^2/Hz (last axis frequency).
    unit : str
        Unit of the signal: the PSD is in unit^2/Hz.
    segment_duration_s : float
        Segment length used, s.
    segments : int
        Number of (50 % overlapping) segments averaged.
    """

    frequency_Hz: np.ndarray
    psd: np.ndarray
    unit: str
    segment_duration_s: float
    segments: int

    def level_dB(self, reference: float) -> np.ndarray:
        """``10*log10(psd/reference**2)``, dB re reference^2/Hz (-inf for zero lines)."""
        with np.errstate(divide="ignore"):
            return 10.0 * np.log10(self.psd / reference**2)

    def mean_square(self) -> np.ndarray:
        """Integral of the PSD over frequency, unit^2 (the variance, see the module docstring)."""
        return np.sum(self.psd, axis=-1) * (self.frequency_Hz[1] - self.frequency_Hz[0])


def power_spectral_density(time_s: np.ndarray, values: np.ndarray, unit: str,
                           segment_duration_s: float = defaults["analysis.psd_segment_duration"]
                           ) -> PowerSpectralDensity:
    """Narrow-band PSD by Welch's method (Hann, 50 % overlap, mean removed per segment).

    Parameters
    ----------
    time_s : ndarray
        Uniform sample times, s.
    values : ndarray
        Samples, time along the last axis (several channels allowed, e.g. one force per wheel).
    unit : str
        Unit of ``values``.
    segment_duration_s : float
        Segment length, s (capped at the record's length).

    Returns
    -------
    PowerSpectralDensity
    """
    t = np.asarray(time_s, dtype=float)
    x = np.asarray(values, dtype=float)
    step = (t[-1] - t[0]) / (t.size - 1)
    n = x.shape[-1]
    per_segment = int(min(n, max(8, round(segment_duration_s / step))))
    overlap = per_segment // 2
    frequency, psd = welch_density(x, 1.0 / step, per_segment, overlap)
    segments = 1 + (n - per_segment) // (per_segment - overlap)
    return PowerSpectralDensity(frequency_Hz=frequency, psd=psd, unit=unit,
                                segment_duration_s=per_segment * step, segments=int(segments))


def welch_density(values: np.ndarray, sample_rate_Hz: float, per_segment: int,
                  overlap: int) -> tuple[np.ndarray, np.ndarray]:
    """One-sided PSD by Welch's method: what ``scipy.signal.welch(values, sample_rate_Hz,
    window="hann", nperseg=per_segment, noverlap=overlap, detrend="constant", scaling="density")``
    returns, computed channel by channel on a strided view of the segments.

    Parameters
    ----------
    values : ndarray
        Samples, time along the last axis (any leading channel axes).
    sample_rate_Hz : float
        Hz.
    per_segment, overlap : int
        Segment length and overlap, samples (``overlap < per_segment <= values.shape[-1]``).

    Returns
    -------
    frequency_Hz : ndarray
        The ``per_segment // 2 + 1`` line frequencies, Hz.
    psd : ndarray
        unit^2/Hz, shape ``values.shape[:-1] + (per_segment // 2 + 1,)``.
    """
    x = np.asarray(values, dtype=float)
    window = 0.5 - 0.5 * np.cos(2.0 * np.pi * np.arange(per_segment) / per_segment)  # periodic Hann
    scale = 1.0 / (sample_rate_Hz * np.sum(window**2))
    lines = per_segment // 2 + 1
    flat = x.reshape(-1, x.shape[-1])
    psd = np.empty((flat.shape[0], lines))
    for row, channel in zip(psd, flat):  # one channel at a time: a segment copy of its size only
        segments = sliding_window_view(channel, per_segment)[::per_segment - overlap]
        spectrum = sp_fft.rfft((segments - segments.mean(axis=1, keepdims=True)) * window, axis=1, workers=-1)
        row[:] = np.mean(spectrum.real**2 + spectrum.imag**2, axis=0) * scale
    psd[:, 1:lines - 1 if per_segment % 2 == 0 else lines] *= 2.0  # one-sided: not DC, not Nyquist
    return sp_fft.rfftfreq(per_segment, 1.0 / sample_rate_Hz), psd.reshape(x.shape[:-1] + (lines,))
