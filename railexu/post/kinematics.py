"""Displacement and acceleration of a sampled velocity (the receiver), and the other way round.

Differentiation
---------------
A linear-phase FIR differentiator (equiripple, :func:`scipy.signal.remez`, type
``"differentiator"``, :data:`DIFFERENTIATOR_TAPS` = 41 taps), centred on each sample, so it has no
delay: its gain is ``i*omega`` to within a relative error of 1.1e-6 from 0 to 0.4 of the sample
rate (measured with :func:`scipy.signal.freqz` on 800 frequencies; a second-order central
difference is 26 % low at 0.2 of the sample rate). Above 0.4 f_s the gain is unconstrained and
falls to zero at the Nyquist frequency, so a signal must be sampled at least 2.5 times its highest
frequency (the receiver's 20 kHz output holds the kernel's <= 5 kHz). The (41-1)/2 = 20 samples at
each end, which the filter cannot centre on, take second-order one-sided/central differences
(:func:`numpy.gradient`): exclude them with the settling time (20 samples at 20 kHz are 1 ms).

Integration
-----------
Cumulative Simpson rule (:func:`scipy.integrate.cumulative_simpson`) from a given initial
value: relative gain error about ``(omega*dt)**4/180``, below 1e-4 up to 0.05 of the sample rate
and 1.4 % at 0.25 of it (trapezoid rule: ``(omega*dt)**2/12``, 13 % there). Displacement is
dominated by the low frequencies, where both are exact to plotting accuracy. The receiver's
displacement at the first sample is not known from its velocity: it is taken as
``initial_value`` (default 0: displacement relative to the first sample).
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np
from scipy.integrate import cumulative_simpson

#: Length of the FIR differentiator (odd: antisymmetric type III, centred, no delay).
DIFFERENTIATOR_TAPS = 41

#: Upper edge of the differentiator's accurate band, fraction of the sample rate.
DIFFERENTIATOR_BAND = 0.4


@lru_cache(maxsize=4)
def _differentiator(taps: int) -> np.ndarray:
    """Coefficients of the derivative per sample (gain 2*pi*f/f_s) over [0, 0.4] f_s."""
    from scipy.signal import remez  # here, not at the top: scipy.signal takes 0.7 s to import

    return 2.0 * np.pi * remez(taps, [0.0, DIFFERENTIATOR_BAND], [1.0], type="differentiator", fs=1.0)


def _uniform_step(time_s: np.ndarray) -> float:
    t = np.asarray(time_s, dtype=float)
    if t.size < 3:
        raise ValueError("a signal to differentiate or integrate needs at least three samples")
    step = (t[-1] - t[0]) / (t.size - 1)
    if not np.allclose(np.diff(t), step, rtol=1e-6, atol=0.0):
        raise ValueError("samples must be uniformly spaced in time")
    return float(step)


def differentiate(time_s: np.ndarray, values: np.ndarray) -> np.ndarray:
    """Time derivative of a uniformly sampled signal (see the module docstring for accuracy).

    Parameters
    ----------
    time_s : ndarray
        Uniform sample times, s.
    values : ndarray
        Samples, time along the last axis (unit u).

    Returns
    -------
    ndarray
        du/dt in u/s, same shape as ``values``.
    """
    step = _uniform_step(time_s)
    x = np.asarray(values, dtype=float)
    derivative = np.gradient(x, step, axis=-1, edge_order=2)
    h = _differentiator(DIFFERENTIATOR_TAPS)
    half = (h.size - 1) // 2
    if x.shape[-1] > h.size:
        # y[n] = sum_k h[k] x[n + half - k]: np.convolve 'valid' centred on samples half .. n-1-half
        inner = np.apply_along_axis(lambda row: np.convolve(row, h, mode="valid"), -1, x)
        derivative[..., half:x.shape[-1] - half] = inner / step
    return derivative


def integrate(time_s: np.ndarray, values: np.ndarray, initial_value: float = 0.0) -> np.ndarray:
    """Running time integral of a uniformly sampled signal (cumulative Simpson rule).

    Parameters
    ----------
    time_s : ndarray
        Uniform sample times, s.
    values : ndarray
        Samples, time along the last axis (unit u).
    initial_value : float
        Integral at the first sample, u s.

    Returns
    -------
    ndarray
        integral of u dt in u s, same shape as ``values``.
    """
    step = _uniform_step(time_s)
    x = np.asarray(values, dtype=float)
    return cumulative_simpson(x, dx=step, axis=-1, initial=0.0) + initial_value


def receiver_kinematics(time_s: np.ndarray, velocity_m_s: np.ndarray,
                        initial_displacement_m: float = 0.0) -> dict[str, np.ndarray]:
    """Displacement, velocity and acceleration of a receiver from its velocity.

    Parameters
    ----------
    time_s : ndarray
        Uniform sample times, s.
    velocity_m_s : ndarray
        Velocity, m/s.
    initial_displacement_m : float
        Displacement at the first sample, m.

    Returns
    -------
    dict
        ``displacement_m`` (m), ``velocity_m_s`` (m/s, the input), ``acceleration_m_s2`` (m/s^2).
    """
    v = np.asarray(velocity_m_s, dtype=float)
    return {"displacement_m": integrate(time_s, v, initial_displacement_m),
            "velocity_m_s": v,
            "acceleration_m_s2": differentiate(time_s, v)}
