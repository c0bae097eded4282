"""Levels and running RMS values of vibration signals (ISO 2631-1, ISO 8041, ISO 1683, ISO 3095).

Running RMS
-----------
Two time averages of the squared signal ``x(t)`` (ISO 2631-1:1997, 6.3.1, recalled, not read):

* linear, integration time ``tau`` (ISO 2631-1 recommends 1 s)::

      x_rms(t) = sqrt( 1/tau * integral_{t - tau}^{t} x(s)^2 ds )

  defined once a whole ``tau`` of signal precedes ``t`` (NaN before);
* exponential, time constant ``tau`` (the 'fast' time weighting, tau = 0.125 s, of IEC 61672-1
  and ISO 8041)::

      x_rms(t) = sqrt( 1/tau * integral_{-inf}^{t} x(s)^2 exp(-(t - s)/tau) ds )

  with the signal taken as zero before its first sample (a meter switched on at the first
  sample): a step of ``x^2`` from 0 to 1 gives ``1 - exp(-t/tau)``, from 1 to 0 ``exp(-t/tau)``.
  It is the exact discretisation of the first-order filter for a squared signal held over each
  sample, ``y[n] = a*y[n-1] + (1-a)*x[n]^2``, ``a = exp(-dt/tau)``.

The maximum transient vibration value (MTVV) is the largest running RMS value.

Levels (ISO 1683 references): ``L = 20*log10(x_rms/x_0)`` dB with ``x_0`` = 1e-9 m/s (velocity),
1e-6 m/s^2 (acceleration), 1e-12 m (displacement); force levels here are dB re 1 N (railway
practice; ISO 1683 lists 1e-6 N, 120 dB lower) -- see ``defaults["post.*_reference"]``.

The passage equivalent level is the equivalent (energy-mean) level over the passage window,
``L_eq,T = 10*log10( 1/T * integral_T x^2 dt / x_0^2 )``; ISO 3095's transit exposure level
normalises the same exposure by the train's pass-by time ``T_p`` instead of ``T``:
``TEL = L_eq,T + 10*log10(T/T_p)``, T_p the time between the front and the end of the train
passing the microphone (ISO 3095's definitions as given in its Russian GOST adoption, read;
here T_p is taken between the first and the last axle).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from railexu.defaults import defaults

#: ISO 1683 reference values and railexu's force reference, by quantity.
REFERENCES = {
    "displacement": (defaults["post.displacement_reference"], "m"),
    "velocity": (defaults["post.velocity_reference"], "m/s"),
    "acceleration": (defaults["post.acceleration_reference"], "m/s^2"),
    "force": (defaults["post.force_reference"], "N"),
}


def reference_value(quantity: str) -> float:
    """Reference value of ``quantity`` (``"displacement"``, ``"velocity"``, ``"acceleration"``,
    ``"force"``), in m, m/s, m/s^2, N: see :data:`REFERENCES`."""
    try:
        return REFERENCES[quantity][0]
    except KeyError:
        raise ValueError(f"quantity must be one of {sorted(REFERENCES)}, got {quantity!r}") from None


def level_dB(rms: float | np.ndarray, reference: float) -> float | np.ndarray:
    """``20*log10(rms/reference)`` dB; -inf for a zero RMS value.

    Parameters
    ----------
    rms : float or ndarray
        RMS value(s), in the unit of ``reference``.
    reference : float
        Reference RMS value (see :func:`reference_value`).
    """
    with np.errstate(divide="ignore"):
        out = 20.0 * np.log10(np.asarray(rms, dtype=float) / reference)
    return float(out) if np.ndim(out) == 0 else out


def rms(values: np.ndarray) -> float:
    """Root mean square of the samples (about zero, not about the mean), same unit."""
    v = np.asarray(values, dtype=float)
    return float(np.sqrt(np.mean(v * v)))


def equivalent_level_dB(values: np.ndarray, reference: float) -> float:
    """Equivalent level ``10*log10(mean(x^2)/x_0^2)`` dB of uniformly sampled ``values`` (the
    passage equivalent level when ``values`` covers the passage window).

    Parameters
    ----------
    values : ndarray
        Samples over the averaging window, unit of ``reference``.
    reference : float
        Reference value x_0.
    """
    return level_dB(rms(values), reference)


def transit_exposure_level_dB(equivalent_level: float, window_duration_s: float,
                              pass_by_time_s: float) -> float:
    """ISO 3095 transit exposure level ``L_eq,T + 10*log10(T/T_p)`` dB.

    Parameters
    ----------
    equivalent_level : float
        Equivalent level over the window, dB.
    window_duration_s : float
        Window length T, s.
    pass_by_time_s : float
        Pass-by time T_p of the train, s (> 0; between first and last axle here).
    """
    if not pass_by_time_s > 0.0:
        raise ValueError(f"the pass-by time must be > 0 s, got {pass_by_time_s!r} (one axle has none)")
    return equivalent_level + 10.0 * math.log10(window_duration_s / pass_by_time_s)


@dataclass
class RunningRMS:
    """A running RMS value and how it was formed.

    Attributes
    ----------
    time_s : ndarray
        Sample times, s (those of the input signal).
    rms : ndarray
        Running RMS value at each time, unit of the signal; NaN where the linear average has not
        yet seen a whole integration time.
    averaging : str
        ``"linear"`` or ``"exponential"``.
    time_constant_s : float
        Integration time (linear) or time constant (exponential) tau, s.
    """

    time_s: np.ndarray
    rms: np.ndarray
    averaging: str
    time_constant_s: float

    def maximum(self) -> float:
        """MTVV: the largest running RMS value (NaN when none is defined)."""
        if np.all(np.isnan(self.rms)):
            return float("nan")
        return float(np.nanmax(self.rms))

    def time_of_maximum_s(self) -> float:
        """Time at which the running RMS value is largest, s (NaN when none is defined)."""
        if np.all(np.isnan(self.rms)):
            return float("nan")
        return float(self.time_s[int(np.nanargmax(self.rms))])


def running_rms(time_s: np.ndarray, values: np.ndarray, time_constant_s: float,
                averaging: str = "linear") -> RunningRMS:
    """Running RMS value of a uniformly sampled signal (see the module docstring).

    Parameters
    ----------
    time_s : ndarray
        Uniform sample times, s.
    values : ndarray
        Samples (any unit).
    time_constant_s : float
        tau, s: ``defaults["analysis.running_rms_time"]`` (1 s, linear) or
        ``defaults["analysis.fast_time_constant"]`` (0.125 s, exponential 'fast').
    averaging : {"linear", "exponential"}
        Rectangular window over the last tau, or exponential forgetting with time constant tau.

    Returns
    -------
    RunningRMS
    """
    t = np.asarray(time_s, dtype=float)
    x2 = np.square(np.asarray(values, dtype=float))
    step = (t[-1] - t[0]) / (t.size - 1)
    if not time_constant_s > 0.0:
        raise ValueError(f"time constant must be > 0 s, got {time_constant_s!r}")
    if averaging == "linear":
        # mean of the n most recent squared samples: rectangle rule over tau = n*step
        n = max(1, round(time_constant_s / step))
        mean_square = np.full(t.size, np.nan)
        if n <= t.size:
            cumulative = np.concatenate(([0.0], np.cumsum(x2)))
            mean_square[n - 1:] = (cumulative[n:] - cumulative[:-n]) / n
        # cumulative sums lose a few ulps of the total; clip the rounding below zero
        value = np.sqrt(np.maximum(mean_square, 0.0, where=~np.isnan(mean_square), out=mean_square))
    elif averaging == "exponential":
        from scipy.signal import lfilter  # here, not at the top: scipy.signal takes 0.7 s to import

        a = math.exp(-step / time_constant_s)
        value = np.sqrt(np.maximum(lfilter([1.0 - a], [1.0, -a], x2), 0.0))
    else:
        raise ValueError(f"averaging must be 'linear' or 'exponential', got {averaging!r}")
    return RunningRMS(time_s=t, rms=value, averaging=averaging, time_constant_s=float(time_constant_s))
