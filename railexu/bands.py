"""One-third-octave bands (IEC 61260-1, base 10) and band levels of sampled signals.

The exact band centres are ``1000 * 10**(n/10)`` for integer band numbers n, the band edges are
``centre * 10**(+-1/20)``; the nominal labels (31.5, 1000, ...) round them. The same series serves
frequencies (Hz) of a time signal and wavenumbers 1/lambda (1/m) of a profile; the wavelengths
1/centre of the wavenumber bands are members of the same series (e.g. 31.62 mm, nominal 31.5 mm).

Band levels come from the periodogram of the whole signal (one rectangular window, no averaging):
each periodogram line carries its share of the signal's mean square, and a band's mean square is the
sum of the lines whose frequency lies in ``[lower edge, upper edge)``. The sum over bands that cover
every line equals the mean square of the signal about its mean (Parseval); the mean itself (the line
at zero) belongs to no band.
"""
from __future__ import annotations

import math

import numpy as np
from scipy import fft as sp_fft

#: Relative tolerance, in band numbers, by which a value may miss an exact centre and still name it:
#: nominal labels differ from the exact centres by at most 0.041 band (1.6 vs 1.585).
NOMINAL_TOLERANCE = 0.05

_NOMINAL_MANTISSAS = (1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0)


def band_number(value: float | np.ndarray) -> np.ndarray:
    """Band number n of the band whose exact centre is nearest to ``value`` (log scale).

    Parameters
    ----------
    value : float or ndarray
        Frequencies (Hz), wavenumbers (1/m) or wavelengths (m): any positive value of the series.

    Returns
    -------
    ndarray of int
        ``round(10*log10(value/1000))``.
    """
    return np.rint(10.0 * np.log10(np.asarray(value, dtype=float) / 1000.0)).astype(int)


def band_centre(number: int | np.ndarray) -> np.ndarray:
    """Exact centre ``1000*10**(n/10)`` of band number(s) n, in the unit of the series."""
    return 1000.0 * 10.0 ** (np.asarray(number, dtype=float) / 10.0)


def band_numbers(low: float, high: float) -> np.ndarray:
    """Band numbers whose exact centres lie within ``[low, high]``.

    A centre counts as inside when it misses the interval by less than :data:`NOMINAL_TOLERANCE`
    band, so nominal limits select the bands they name (``high = 0.5`` m includes the 501.2 mm band).

    Parameters
    ----------
    low, high : float
        Limits, > 0, in the unit of the series (Hz, 1/m or m).

    Returns
    -------
    ndarray of int
        Consecutive band numbers, ascending; empty when no centre lies inside.
    """
    if not (low > 0.0 and high >= low):
        raise ValueError(f"band limits need 0 < low <= high, got {low!r}, {high!r}")
    first = math.ceil(10.0 * math.log10(low / 1000.0) - NOMINAL_TOLERANCE)
    last = math.floor(10.0 * math.log10(high / 1000.0) + NOMINAL_TOLERANCE)
    return np.arange(first, last + 1, dtype=int)


def band_centres(low: float, high: float) -> np.ndarray:
    """Exact one-third-octave centres within ``[low, high]`` (see :func:`band_numbers`), ascending."""
    return band_centre(band_numbers(low, high))


def band_edges(centres: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper band edges ``centre*10**(-1/20)`` and ``centre*10**(1/20)``."""
    centres = np.asarray(centres, dtype=float)
    return centres * 10.0 ** -0.05, centres * 10.0**0.05


def assign_bands(frequency: np.ndarray, centres: np.ndarray) -> np.ndarray:
    """Index of the band holding each frequency: ``lower edge <= f < upper edge``, else -1.

    Parameters
    ----------
    frequency : ndarray
        Frequencies (or wavenumbers), in the unit of ``centres``.
    centres : ndarray
        Exact centres of consecutive bands, ascending.
    """
    if centres.size == 0:
        return np.full(np.shape(frequency), -1, dtype=int)
    lower, upper = band_edges(centres)
    band = np.searchsorted(np.append(lower, upper[-1]), frequency, side="right") - 1
    return np.where(band < centres.size, band, -1)


def nominal_centre(value: float) -> float:
    """Nominal label of the band nearest to ``value`` (IEC 61260-1 Annex E): 31.62 -> 31.5.

    Works for any member of the base-10 series, also for wavelengths (0.03162 m -> 0.0315 m).
    """
    number = int(band_number(value))
    decade, index = divmod(number, 10)
    return float(f"{_NOMINAL_MANTISSAS[index] * 10.0 ** (decade + 3):.6g}")


def band_mean_squares(signal: np.ndarray, sample_spacing: float, low: float,
                      high: float) -> tuple[np.ndarray, np.ndarray]:
    """Mean square of a sampled signal in each one-third-octave band, from its periodogram.

    Parameters
    ----------
    signal : ndarray
        Samples, uniformly spaced (any unit u).
    sample_spacing : float
        Spacing of the samples: s for a time signal, m for a profile.
    low, high : float
        Range of band centres, in 1/(unit of ``sample_spacing``) (Hz or 1/m).

    Returns
    -------
    centres : ndarray
        Exact band centres, ascending.
    mean_square : ndarray
        Mean square in each band, u^2; NaN for a band that holds no periodogram line (too narrow
        for the signal's length, or above the Nyquist frequency).
    """
    x = np.asarray(signal, dtype=float)
    n = x.size
    if n < 2:
        raise ValueError("band analysis needs at least two samples")
    spectrum = sp_fft.rfft(x - x.mean())  # scipy's pocketfft: 2.5x numpy's on a passage's 815,616 samples
    line_ms = np.abs(spectrum) ** 2 / n**2
    line_ms[1:] *= 2.0
    if n % 2 == 0:
        line_ms[-1] /= 2.0  # the Nyquist line has no mirror image
    frequency = np.arange(line_ms.size) / (n * sample_spacing)
    centres = band_centres(low, high)
    band = assign_bands(frequency, centres)
    inside = band >= 0
    mean_square = np.bincount(band[inside], weights=line_ms[inside], minlength=centres.size)
    lines = np.bincount(band[inside], minlength=centres.size)
    return centres, np.where(lines > 0, mean_square, np.nan)


def band_levels(signal: np.ndarray, sample_spacing: float, low: float, high: float,
                reference: float) -> tuple[np.ndarray, np.ndarray]:
    """One-third-octave band levels of a sampled signal, dB re ``reference``.

    Parameters
    ----------
    signal : ndarray
        Samples, uniformly spaced (any unit u).
    sample_spacing : float
        Spacing of the samples: s for a time signal, m for a profile.
    low, high : float
        Range of band centres, in 1/(unit of ``sample_spacing``) (Hz or 1/m).
    reference : float
        Reference RMS value, u (1e-9 m/s for velocity, 1e-6 m for roughness).

    Returns
    -------
    centres : ndarray
        Exact band centres, ascending.
    level : ndarray
        ``10*log10(mean_square/reference**2)``; NaN for a band without periodogram lines, -inf for
        a band of zero content.
    """
    centres, mean_square = band_mean_squares(signal, sample_spacing, low, high)
    with np.errstate(divide="ignore"):
        return centres, 10.0 * np.log10(mean_square / reference**2)


def wavelength_spectrum(position: np.ndarray, eps: np.ndarray, min_wavelength: float,
                        max_wavelength: float) -> tuple[np.ndarray, np.ndarray]:
    """One-third-octave wavelength spectrum of a profile, dB re 1 um.

    The bands are bands of wavenumber 1/lambda (1/m, base-10 centres); they are reported by their
    centre wavelengths. For a profile that covers exactly one period (a wheel), the periodogram
    lines are the harmonics of the period and the analysis is exact.

    Parameters
    ----------
    position : ndarray
        Uniformly spaced positions, m.
    eps : ndarray
        Profile (radius reduction) at those positions, m.
    min_wavelength, max_wavelength : float
        Range of band centre wavelengths, m.

    Returns
    -------
    wavelength : ndarray
        Centre wavelengths 1/centre, m, descending (ascending wavenumber).
    level : ndarray
        Band levels, dB re 1 um (NaN where the profile cannot resolve the band).
    """
    position = np.asarray(position, dtype=float)
    spacing = float(position[1] - position[0])
    centres, level = band_levels(eps, spacing, 1.0 / max_wavelength, 1.0 / min_wavelength, 1e-6)
    return 1.0 / centres, level
