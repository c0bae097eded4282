"""Decimation of stored time histories to an output sample rate, with an anti-alias filter.

Only what is *stored* is decimated: metrics always use the full-rate signals.

Filter
------
A linear-phase low-pass FIR (a windowed sinc, Kaiser window sized by Kaiser's formulas: what
:func:`scipy.signal.firwin` and :func:`scipy.signal.kaiserord` compute, written here with numpy so
that storing a run's histories does not import scipy.signal, seconds on a loaded machine; the tests
check the response with :func:`scipy.signal.freqz`), applied centred on each sample (zero phase) by
FFT convolution in overlap-save blocks of a fixed FFT size (:data:`BLOCK_FFT_SIZE`; groups of
blocks of every channel in one :func:`scipy.fft.rfft` call), of which every q-th sample is kept
(``time[::q]``). The blocks give the same filtered samples as one FFT of the whole record
(the same linear convolution, only its rounding differs: ~1e-15 of the signal's largest
value), and cost a fifth of it for a train's 815,000-sample histories. With ``f_out = f_in/q``:

* pass band 0 .. 0.4 f_out, flat within the Kaiser ripple ~``10**(-A/20)`` (A = 80 dB:
  1e-4, i.e. 0.001 dB, well inside the required 0.1 dB);
* stop band from 0.5 f_out (the output's Nyquist frequency) up, attenuated by at least
  A = ``defaults["output.stopband_attenuation"]`` = 80 dB: nothing folds back into the output band;
* cut-off (-6 dB) at 0.45 f_out, transition 0.4 .. 0.5 f_out (0.1 f_out wide); Kaiser's
  length estimate is raised until the designed response meets the attenuation + 0.1 dB (checked
  on 16384 stop band frequencies): for q = 5 (100 kHz -> 20 kHz) 255 taps, -80.25 dB at worst
  (on 400 000 frequencies), 0.0008 dB pass band ripple.

The ends are padded by odd reflection about the end samples (``2*x[0] - x[k]``, value and
slope continuous), so a signal that starts at a static load (the contact force) does not ring
against zero; the first and last ``taps//2`` samples still see the padding.
Only integer ratios ``q = f_in/f_out`` are accepted (checked to 1e-9): any other rate would need
a rational resampler whose output times are not solver times.
"""
from __future__ import annotations

from functools import lru_cache

import math

import numpy as np
from scipy import fft as sp_fft

from railexu.defaults import defaults
from railexu.errors import ScenarioError

#: Pass band edge and stop band edge, fractions of the output sample rate.
PASS_BAND = 0.4
STOP_BAND = 0.5


def kaiser_order(attenuation_dB: float, width: float) -> tuple[int, float]:
    """Kaiser's estimate of the FIR length and window parameter beta (as :func:`scipy.signal.kaiserord`).

    Parameters
    ----------
    attenuation_dB : float
        Stop band attenuation, dB (> 21).
    width : float
        Transition width, fraction of the Nyquist frequency.

    Returns
    -------
    taps : int
        Number of taps.
    beta : float
        Kaiser window parameter.
    """
    a = abs(attenuation_dB)
    if a > 50.0:
        beta = 0.1102 * (a - 8.7)
    elif a > 21.0:
        beta = 0.5842 * (a - 21.0) ** 0.4 + 0.07886 * (a - 21.0)
    else:
        beta = 0.0
    return int(math.ceil((a - 7.95) / 2.285 / (math.pi * width) + 1.0)), beta


def windowed_sinc(taps: int, cutoff: float, beta: float) -> np.ndarray:
    """Low-pass FIR: ideal impulse response of cut-off ``cutoff`` (fraction of the Nyquist frequency)
    times a Kaiser window, scaled to unit gain at 0 Hz (as :func:`scipy.signal.firwin`).

    Parameters
    ----------
    taps : int
        Number of taps (odd: a whole-sample delay).
    cutoff : float
        Cut-off, fraction of the Nyquist frequency.
    beta : float
        Kaiser window parameter.

    Returns
    -------
    ndarray
        Coefficients.
    """
    m = np.arange(taps) - 0.5 * (taps - 1)
    h = cutoff * np.sinc(cutoff * m) * np.kaiser(taps, beta)
    return h / h.sum()


def symmetric_fir_gain(h: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """|H(e^{i omega})| of a symmetric odd-length FIR (a cosine sum about its centre tap).

    Parameters
    ----------
    h : ndarray
        Coefficients, odd length, symmetric.
    omega : ndarray
        Angular frequencies, rad per sample.

    Returns
    -------
    ndarray
        Gain at each frequency.
    """
    centre = (h.size - 1) // 2
    k = np.arange(1, centre + 1)
    return np.abs(h[centre] + 2.0 * np.cos(np.outer(omega, k)) @ h[centre + 1:])


@lru_cache(maxsize=16)
def anti_alias_filter(ratio: int, attenuation_dB: float = defaults["output.stopband_attenuation"]) -> np.ndarray:
    """FIR coefficients (odd length, unit gain at 0 Hz) of the decimation by ``ratio``.

    Parameters
    ----------
    ratio : int
        Decimation factor q >= 2.
    attenuation_dB : float
        Stop band attenuation from 0.5 f_out, dB (also sets the pass band ripple 10**(-A/20)).

    Returns
    -------
    ndarray
        Coefficients at the input rate.
    """
    # frequencies in units of the input Nyquist frequency (f_in/2): f_out/2 = 1/q
    width = (STOP_BAND - PASS_BAND) * 2.0 / ratio
    cutoff = 0.5 * (PASS_BAND + STOP_BAND) * 2.0 / ratio
    # Kaiser's formulas are approximate (79.3 dB for 80 dB asked at q = 5): raise the design
    # attenuation until the response meets the spec, checked on the 2^16 + 1 frequencies of a
    # zero-padded FFT (a grid step of pi/65536 rad per sample: some 20 points per stop-band lobe
    # at q = 100, and a few ms a design where a cosine sum on 16384 points took up to seconds)
    grid = 1 << 17
    stop = np.arange(grid // 2 + 1) * (2.0 * np.pi / grid) >= STOP_BAND * 2.0 / ratio * np.pi
    for margin_dB in np.arange(0.0, 20.0, 0.5):
        taps, beta = kaiser_order(attenuation_dB + margin_dB, width)
        taps += 1 - taps % 2  # odd: a whole-sample delay, so it centres on a sample exactly
        h = windowed_sinc(taps, cutoff, beta)
        if np.max(np.abs(np.fft.rfft(h, grid))[stop]) <= 10.0 ** (-(attenuation_dB + 0.1) / 20.0):
            return h
    raise ValueError(f"no Kaiser FIR met {attenuation_dB} dB for a decimation by {ratio}")


def decimation_ratio(sample_step_s: float, output_rate_Hz: float,
                     key: str = "[output] sample_rate") -> int:
    """Integer ratio ``q = (1/sample_step_s)/output_rate_Hz``, or a ScenarioError naming ``key``.

    A rate above the input rate, or one that does not divide it, is refused; the message lists
    rates that would do.
    """
    input_rate = 1.0 / sample_step_s
    ratio = input_rate / output_rate_Hz if output_rate_Hz > 0.0 else 0.0
    q = round(ratio)
    if q < 1 or abs(ratio - q) > 1e-9 * ratio:
        options = ", ".join(f"{input_rate / d:g}" for d in (1, 2, 4, 5, 10, 20))
        raise ScenarioError(key, output_rate_Hz, f"a rate (Hz) that divides the solver rate "
                            f"{input_rate:g} Hz by an integer, e.g. {options}")
    return int(q)


def decimate(time_s: np.ndarray, values: np.ndarray, output_rate_Hz: float,
             attenuation_dB: float = defaults["output.stopband_attenuation"]
             ) -> tuple[np.ndarray, np.ndarray]:
    """Low-pass filter and keep every q-th sample (see the module docstring).

    Parameters
    ----------
    time_s : ndarray
        Uniform sample times, s.
    values : ndarray
        Samples, time along the last axis (several channels allowed: [channels, samples]).
    output_rate_Hz : float
        Output sample rate, Hz; must divide ``1/step`` by an integer.
    attenuation_dB : float
        Stop band attenuation, dB.

    Returns
    -------
    time_out_s : ndarray
        ``time_s[::q]``.
    values_out : ndarray
        Filtered samples at those times, same unit.
    """
    t = np.asarray(time_s, dtype=float)
    step = (t[-1] - t[0]) / (t.size - 1)
    q = decimation_ratio(step, output_rate_Hz)
    rows = [np.asarray(row, dtype=float) for row in values] if isinstance(values, (list, tuple)) else None
    x = None if rows is not None else np.asarray(values, dtype=float)
    if q == 1:
        return t.copy(), (np.array(rows) if rows is not None else x.copy())
    if rows is None:
        out = filter_rows(list(x.reshape(-1, x.shape[-1])), anti_alias_filter(q, attenuation_dB), q)
        return t[::q], out.reshape(*x.shape[:-1], out.shape[-1])
    return t[::q], filter_rows(rows, anti_alias_filter(q, attenuation_dB), q)


#: FFT size of the overlap-save blocks of :func:`filter_rows` (2^14: a block keeps 98 % of its
#: samples for the 255 taps of q = 5; measured against 2^12 .. 2^16 on a train's histories, the
#: fastest, by some 15 %).
BLOCK_FFT_SIZE = 1 << 14
#: Bytes of one group of blocks transformed at a time (all channels): the spectra stay in the
#: processor's caches, and no array of the whole record is made but the padded input and the output.
BLOCK_GROUP_BYTES = 1 << 22


def filter_rows(rows: list[np.ndarray], h: np.ndarray, q: int) -> np.ndarray:
    """Every q-th sample of each row filtered by ``h`` centred on each sample (zero phase), the
    ends continued by odd reflection (see the module docstring): with ``half = (h.size - 1) // 2``,
    ``np.convolve(padded_row, h, "valid")[::q]`` of each row padded by ``half`` reflected samples at
    each end, computed by overlap-save FFT blocks.

    Parameters
    ----------
    rows : list of ndarray
        Channels of equal length n > half.
    h : ndarray
        FIR coefficients (odd length).
    q : int
        Keep every q-th output sample, from the first.

    Returns
    -------
    ndarray
        [channels, ceil(n / q)] samples.
    """
    taps = h.size
    half = (taps - 1) // 2
    n = rows[0].size if rows else 0
    if n <= half:
        raise ValueError(f"{n} samples are too few to decimate by {q} ({taps}-tap filter)")
    size = max(BLOCK_FFT_SIZE, sp_fft.next_fast_len(4 * taps, real=True))
    hop = (size - taps + 1) // q * q  # outputs per block, a multiple of q: each keeps its i = 0, q, 2q, ...
    if hop >= n:  # a short record: one block
        size = sp_fft.next_fast_len(n + taps - 1, real=True)
        hop = n + (-n) % q
    blocks = -(-n // hop)
    response = sp_fft.rfft(h, size)
    out = np.empty((len(rows), blocks * (hop // q)))
    # a few channels at a time: their padded input (at most PADDED_BYTES) is reused from the heap
    # from one group to the next, where one buffer of every channel would be fresh pages each call
    together = max(1, PADDED_BYTES // (8 * (blocks * hop + taps - 1)))
    for first in range(0, len(rows), together):
        _filter_group(rows[first:first + together], out[first:first + together], h, q, size, hop, response)
    return out[:, :-(-n // q)]


#: Bytes of padded input filtered at a time (below glibc's largest mmap threshold, 32 MiB).
PADDED_BYTES = 16 << 20


def _filter_group(rows: list[np.ndarray], out: np.ndarray, h: np.ndarray, q: int, size: int, hop: int,
                  response: np.ndarray) -> None:
    """:func:`filter_rows` of a few rows into ``out`` (see there), with its block layout."""
    taps = h.size
    half = (taps - 1) // 2
    n = rows[0].size
    channels, length = out.shape
    blocks = length // (hop // q)
    # the padded input, written once: odd reflection about the end samples, zeros past the end
    padded = np.zeros((channels, blocks * hop + taps - 1))
    for row, target in zip(rows, padded):
        target[half:half + n] = row
        target[:half] = 2.0 * row[0] - row[half:0:-1]
        target[half + n:half + n + half] = 2.0 * row[-1] - row[-2:-half - 2:-1]
    # block b holds the padded samples b*hop .. b*hop + hop + taps - 2 (a view; rfft zero-pads it to size)
    windows = np.lib.stride_tricks.sliding_window_view(padded, hop + taps - 1, axis=-1)[:, ::hop, :][:, :blocks, :]
    per_block = hop // q
    group = max(1, BLOCK_GROUP_BYTES // (16 * (size // 2 + 1) * channels))
    for first in range(0, blocks, group):
        spectra = sp_fft.rfft(windows[:, first:first + group], size, axis=-1, workers=-1)
        spectra *= response
        # a circular convolution of size >= hop + taps - 1: its samples taps-1 .. taps-2+hop are the linear one's
        part = sp_fft.irfft(spectra, size, axis=-1, workers=-1)[..., taps - 1:taps - 1 + hop:q]
        out[:, first * per_block:first * per_block + part.shape[1] * per_block] = part.reshape(channels, -1)
