"""Rail velocity at a fixed receiver by convolution with a variable (moving-source) kernel.

The receiver at ``x0`` sees each wheel ``w`` through the cross impulse response of the track
evaluated at the distance the wheel had when it applied the force::

    v(x0, t) = - sum_w  integral h(x0 - x_w(tau), t - tau) F_w(tau) dtau

Sign convention
---------------
``y`` is upward. ``F_w`` is the *compressive* contact force of wheel ``w`` (static + dynamic,
positive when the wheel presses on the rail) and acts *downward* on the rail. The kernel
:class:`railexu.track.kernel.CrossImpulseResponse` is the velocity in the direction of the force,
so the upward velocity carries the minus sign above. A passing static load therefore makes the
receiver move down (``v < 0``) while it approaches and up (``v > 0``) once it has passed.

Steps
-----
1. The forces are resampled onto the kernel's time step with an anti-alias filter
   (:func:`scipy.signal.resample_poly`, linear end padding, zero phase); positions are
   interpolated linearly (they are smooth).
2. Before the first sample every wheel is taken to have run at its initial speed with its
   initial force for as long as the kernel remembers, and after the last sample to run on at its
   final speed with its final force (the kernel keeps a short non-causal precursor, which reads a
   little ahead). The rail is thus in its steady state at the first sample: no start-up transient
   (a wheel at rest is simply held in place).
3. Each band of the kernel is convolved on its own time step (the low band on the coarse step,
   with the forces decimated to it), the low band is interpolated back, and the sum is
   resampled to ``output_step``.
4. A textbook hysteretic track (``loss_transition_frequency = 0``, or a transition too low for
   the kernel's frequency step) adds the kernel's :class:`~railexu.track.kernel.HystereticLine`:
   its impulse response ``-B(xi)/(pi t^2)`` is separable, so its share is ``d/dt H[g]`` with
   ``g(t) = B(x0 - x_w(t)) F_w(t)`` and ``H`` the Hilbert transform: ``|omega|`` (times
   ``tanh(f/f_t)`` for a transition) times the spectral weight on the FFT of ``g`` on the low band's
   step, over the record extended (end speeds and forces) until the wheels are beyond the
   kernel's length, zero padded to twice that (:func:`_hilbert_share`). Cost O(n log n), a few ms.

Cost model
----------
Per band: (output samples on the band's step) x (kernel lags of the band) x (wheels) x (stencil
points: 4 for the cubic distance interpolation) multiply-adds, i.e. for 1 s, 2 wheels and the
default 5 kHz kernel: 10 000 x ~460 x 2 x 4 (fine band, 0.1 ms) + ~770 x 1 540 x 2 x 4 (low band,
1.3 ms), about 4e7 -- plus the resampling, O(n) polyphase filters. The loop runs over lags; each
lag is one vectorised gather over all wheels, stencil points and output samples. Measured
(``validation/bench_convolution.py``): ~0.1 s on 2 cores.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import numpy as np
from scipy.sparse import csr_matrix

from railexu.track.kernel import CrossImpulseResponse, HystereticLine, interpolation_stencil

# Largest numerator/denominator accepted for the ratio of two time steps.
_MAX_RATIO_TERM = 1000
# Longest history (and future) added to the record for the Hilbert part of a textbook hysteretic
# track, samples of its step: the time a wheel takes to come from beyond the kernel's length.
_MAX_HILBERT_EXTENSION = 2**18


@dataclass
class ReceiverVelocity:
    """Vertical rail velocity at the receiver.

    Attributes
    ----------
    time : ndarray
        Output times, s (uniform, ``output_step`` apart, from the first input time).
    velocity : ndarray
        Total upward rail velocity at the receiver, m/s.
    shares : ndarray
        [n_wheels, n_out]: each wheel's contribution, m/s (they add up to ``velocity``).
    receiver_position : float
        Receiver position x0 along the rail, m.
    info : dict
        Time steps used and the band split.
    """

    time: np.ndarray
    velocity: np.ndarray
    shares: np.ndarray
    receiver_position: float
    info: dict[str, Any] = field(default_factory=dict)


def _ratio(step_in: float, step_out: float) -> Fraction:
    """step_in / step_out as a fraction of small integers (ValueError if it is not one)."""
    ratio = Fraction(step_in / step_out).limit_denominator(_MAX_RATIO_TERM)
    if abs(float(ratio) - step_in / step_out) > 1e-9 * step_in / step_out or ratio.numerator > _MAX_RATIO_TERM:
        raise ValueError(f"time steps {step_in:g} s and {step_out:g} s are not in a ratio p/q with p, q <= "
                         f"{_MAX_RATIO_TERM}; choose output_step as kernel.time_step * p / q")
    return ratio


def resample(signal: np.ndarray, step_in: float, step_out: float, n_out: int) -> np.ndarray:
    """Resample along the last axis from ``step_in`` to ``step_out`` (anti-aliased, zero phase).

    Parameters
    ----------
    signal : ndarray
        Uniformly sampled signal, first sample at t0.
    step_in, step_out : float
        Time steps, s; their ratio must be a fraction p/q of small integers.
    n_out : int
        Number of output samples (from t0), padded with the last value if the filter gives fewer.

    Returns
    -------
    ndarray
        The resampled signal, ``signal.shape[:-1] + (n_out,)``.
    """
    from scipy.signal import resample_poly  # here, not at the top: scipy.signal takes 0.7 s to import

    ratio = _ratio(step_in, step_out)
    up, down = ratio.numerator, ratio.denominator
    out = signal if up == down else resample_poly(signal, up, down, axis=-1, padtype="line")
    if out.shape[-1] < n_out:
        out = np.concatenate([out, np.repeat(out[..., -1:], n_out - out.shape[-1], axis=-1)], axis=-1)
    return out[..., :n_out]


def _extend_linearly(x: np.ndarray, before: int, after: int) -> np.ndarray:
    """[n, m] extended along the last axis by ``before``/``after`` samples at the end slopes."""
    if x.shape[-1] < 2:
        return np.pad(x, ((0, 0), (before, after)), mode="edge")
    head = x[:, :1] + (x[:, 1:2] - x[:, :1]) * np.arange(-before, 0)
    tail = x[:, -1:] + (x[:, -1:] - x[:, -2:-1]) * np.arange(1, after + 1)
    return np.concatenate([head, x, tail], axis=1)


#: Rows (time samples) of one block of :func:`_convolve_band`: the block's interpolated kernel
#: columns take rows x lags x 8 bytes (2048 x 464 lags: 7.6 MB).
_BLOCK_ROWS = 2048


def _convolve_band(band: CrossImpulseResponse, forces: np.ndarray, xi: np.ndarray, n_out: int) -> np.ndarray:
    """Shares [n_wheels, n_out] of one kernel band (no sign flip), inputs on the band's step.

    ``forces`` and ``xi`` (receiver minus wheel position) are [n_wheels, n_out] on the band's time
    grid; beyond them the forces hold their end values and the wheels keep their end speeds.

    For output t and lag c the wheel's force at tau = t - lag_c meets the kernel column at its
    distance xi(tau)::

        share(t) = sum_c sum_k a_k(tau) h[r_k(tau), c],   a_k = w_k(xi(tau)) F(tau) dt

    (r_k, w_k the interpolation stencil). Reordered by tau: every input sample tau spreads the
    interpolated kernel column G[tau, :] = sum_k a_k(tau) h[r_k(tau), :] over the outputs
    tau + lag_c, so share(t) is the sum of G along an anti-diagonal. Per wheel only the samples
    where it is within the kernel's length count (elsewhere every weight is 0: a wheel is there for
    about 1.4 s of an 8 s passage); they are taken in blocks of :data:`_BLOCK_ROWS`, G is one
    sparse (4 entries a row) times dense product, and the anti-diagonal sums one ``bincount``. The same sum as a loop over lags over every sample, in another order.
    """
    dt = band.time_step
    j0 = int(round(band.start_time / dt))             # first lag (<= 0)
    n_lag = band.values.shape[1]
    j1 = j0 + n_lag - 1                               # last lag
    before, after = max(j1, 0), max(-j0, 0)
    f = np.pad(forces, ((0, 0), (before, after)), mode="edge")
    x = _extend_linearly(xi, before, after)
    table = np.ascontiguousarray(band.values)         # [n_dist, n_lag]
    n_dist = table.shape[0]
    diagonal = None                                   # i = r + c of every G[r, c] of a block
    out = np.zeros((forces.shape[0], n_out))
    reach = float(np.max(np.abs(band.distances)))
    for w in range(forces.shape[0]):
        # only where the wheel is within the table's length do the weights differ from 0 (beyond
        # it every weight is 0): the stencil of those samples alone, with a sample to spare each side
        near = np.flatnonzero(np.abs(x[w]) <= reach)
        if near.size == 0:
            continue
        s0, s1 = max(int(near[0]) - 1, 0), min(int(near[-1]) + 2, x.shape[1])
        rows, weights = interpolation_stencil(band.distances, x[w, s0:s1], band.interpolation)   # [s1-s0, m]
        amplitudes = weights * (f[w, s0:s1] * dt)[:, None]
        active = np.flatnonzero(np.any(amplitudes != 0.0, axis=1)) + s0
        if active.size == 0:
            continue
        # padded sample P reaches the outputs t = P - before + j0 + c, c = 0 .. n_lag-1
        lo = max(int(active[0]), before - j0 - (n_lag - 1))
        hi = min(int(active[-1]) + 1, n_out - 1 + before - j0 + 1)
        for start in range(lo, hi, _BLOCK_ROWS):
            stop = min(start + _BLOCK_ROWS, hi)
            m = stop - start
            size = rows.shape[1]
            stencil = csr_matrix((amplitudes[start - s0:stop - s0].ravel(), rows[start - s0:stop - s0].ravel(),
                                  np.arange(0, m * size + 1, size)), shape=(m, n_dist))
            columns = stencil @ table                                # G [m, n_lag]
            if diagonal is None or diagonal.size != columns.size:
                diagonal = (np.arange(m)[:, None] + np.arange(n_lag)[None, :]).ravel()
            y = np.bincount(diagonal, weights=columns.ravel(), minlength=m + n_lag - 1)   # sum_c G[i - c, c]
            first = start - before + j0               # output of y[0]
            a, b = max(first, 0), min(first + y.size, n_out)
            if a < b:
                out[w, a:b] += y[a - first:b - first]
    return out


def _hilbert_share(part: HystereticLine, forces: np.ndarray, xi: np.ndarray) -> np.ndarray:
    """Shares [n_wheels, n] of the kernel's hysteretic jump: d/dt H[B(xi_w) F_w] (no sign flip).

    ``forces`` and ``xi`` are [n_wheels, n] on ``part.time_step``. The record is extended (end
    speeds and forces held) until every moving wheel is beyond the table's length, so that the
    derivative g' of g = B(xi) F vanishes outside; H[g'] is then taken by FFT with zero padding
    (no wrap-around within the record). g' is a central difference, whose transfer function
    i sin(omega dt)/dt is divided out exactly: the result is |omega| S(f) weight(f) G(omega) with
    S = 1 (textbook) or tanh(|f|/f_t).
    """
    step = part.time_step
    n = forces.shape[1]
    length = float(part.distances[-1])
    speeds = np.abs(np.concatenate([xi[:, 1:2] - xi[:, :1], xi[:, -1:] - xi[:, -2:-1]], axis=1)) / step \
        if n > 1 else np.zeros((forces.shape[0], 2))
    reach = length + np.abs(np.concatenate([xi[:, :1], xi[:, -1:]], axis=1))
    with np.errstate(divide="ignore"):
        needed = np.where(speeds > 0.0, reach / np.where(speeds > 0.0, speeds, 1.0) / step, 0.0)
    extension = int(min(np.ceil(needed.max()) + 2, _MAX_HILBERT_EXTENSION))
    f = np.pad(forces, ((0, 0), (extension, extension)), mode="edge")
    x = _extend_linearly(xi, extension, extension)
    rows, weights = interpolation_stencil(part.distances, x, part.interpolation)
    g = np.sum(weights * part.values[rows], axis=-1) * f
    g_dot = np.zeros_like(g)
    g_dot[:, 1:-1] = (g[:, 2:] - g[:, :-2]) / (2.0 * step)
    m = 1 << int(np.ceil(np.log2(2 * g.shape[1])))
    frequency = np.fft.rfftfreq(m, step)
    phase = 2.0 * np.pi * frequency * step
    sine = np.sin(phase)
    exact = np.where(sine > 1e-6, phase / np.where(sine > 1e-6, sine, 1.0), 0.0)  # omega dt / sin(omega dt)
    transfer = -1j * part.loss_shape(frequency) * part.weight(frequency) * exact
    out = np.fft.irfft(np.fft.rfft(g_dot, n=m, axis=-1) * transfer, n=m, axis=-1)
    return out[:, extension:extension + n]


def receiver_velocity(time: np.ndarray, forces: np.ndarray, positions: np.ndarray, receiver_position: float,
                      kernel: CrossImpulseResponse, output_step: float) -> ReceiverVelocity:
    """Vertical velocity of the rail at a fixed receiver as the wheels pass.

    Parameters
    ----------
    time : ndarray
        [n_time] uniform sample times, s.
    forces : ndarray
        [n_wheels, n_time] (or [n_time] for one wheel): total compressive contact force of each
        wheel (static + dynamic), N, acting downward on the rail.
    positions : ndarray
        [n_wheels, n_time] (or [n_time]): each wheel's position along the rail, m.
    receiver_position : float
        Receiver position x0 along the rail, m.
    kernel : CrossImpulseResponse
        Cross impulse response of the track (:func:`railexu.track.kernel.cross_impulse_response`).
    output_step : float
        Output time step, s; ``kernel.time_step / output_step`` must be a fraction p/q of small
        integers (e.g. 5e-5 s, 20 kHz, for the default 5 kHz kernel); the content stays limited to
        the kernel's maximum frequency.

    Returns
    -------
    ReceiverVelocity
        Total upward velocity (m/s) and each wheel's share at the output times.
    """
    time = np.asarray(time, dtype=float)
    forces = np.atleast_2d(np.asarray(forces, dtype=float))
    positions = np.atleast_2d(np.asarray(positions, dtype=float))
    if time.ndim != 1 or time.size < 2:
        raise ValueError("time must be a 1-D array of at least 2 uniform samples")
    if forces.shape != positions.shape or forces.shape[1] != time.size:
        raise ValueError(f"forces {forces.shape} and positions {positions.shape} must both be "
                         f"[n_wheels, {time.size}]")
    step_in = (time[-1] - time[0]) / (time.size - 1)
    if not np.allclose(np.diff(time), step_in, rtol=1e-6, atol=0.0):
        raise ValueError("time must be uniformly sampled")
    duration = time[-1] - time[0]
    dt = kernel.time_step

    def sampled(step: float, source: np.ndarray, source_step: float):
        """On the grid of ``step`` (s) over the record: its number of samples, the forces ``source``
        (sampled at ``source_step``) resampled to it, and each wheel's distance to the receiver (m)."""
        n = int(np.floor(duration / step + 1e-9)) + 1
        t = time[0] + step * np.arange(n)
        return n, resample(source, source_step, step, n), receiver_position - np.stack([np.interp(t, time, p)
                                                                                         for p in positions])

    n_fine, f_fine, xi_fine = sampled(dt, forces, step_in)

    shares = _convolve_band(kernel, f_fine, xi_fine, n_fine)
    info: dict[str, Any] = {"input_step_s": step_in, "kernel_step_s": dt, "output_step_s": output_step}
    low = kernel.low_band
    if low is not None:
        n_low, f_low, xi_low = sampled(low.time_step, f_fine, dt)
        shares += resample(_convolve_band(low, f_low, xi_low, n_low), low.time_step, dt, n_fine)
        info["low_band_step_s"] = low.time_step
    part = kernel.hysteretic
    if part is not None:
        _, f_h, xi_h = sampled(part.time_step, f_fine, dt)
        shares += resample(_hilbert_share(part, f_h, xi_h), part.time_step, dt, n_fine)
        info["hysteretic_step_s"] = part.time_step
    n_out = int(np.floor(duration / output_step + 1e-9)) + 1
    shares = -resample(shares, dt, output_step, n_out)        # upward velocity: the force pushes down
    return ReceiverVelocity(time=time[0] + output_step * np.arange(n_out), velocity=shares.sum(axis=0),
                            shares=shares, receiver_position=float(receiver_position), info=info)
