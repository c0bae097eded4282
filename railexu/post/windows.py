"""Analysis windows: the settling time excluded from every metric, and a train's passage window.

Settling rule
-------------
A run starts from the static equilibrium, so the first instants carry the free (start-up)
response of every mode; a metric must not include it. A mode of natural frequency ``f_n`` (Hz)
and damping ratio ``zeta`` decays as ``exp(-zeta*omega_n*t)``, ``omega_n = 2*pi*f_n``; its
amplitude falls to ``tolerance`` of the initial one after::

    t_decay = ln(1/tolerance) / (zeta * omega_n)

The default settling time is the decay time of the *slowest-decaying oscillatory* mode given
(largest ``1/(zeta*omega_n)`` among the modes with ``zeta < 1``; for a track that is usually the
lowest one), and at least
``defaults["analysis.settling_periods"]`` periods of the excitation (the wheel-passing period:
``wavelength/speed`` of a harmonic profile, the wheel's revolution ``2*pi*R/speed`` for a wheel
profile, the sleeper-passing period ``spacing/speed`` of a periodic support), so that a metric
never starts inside the first cycle of the excitation. The default tolerance 0.01 (-40 dB) leaves
a transient 1 % of its initial amplitude. Overdamped modes (``zeta >= 1``, real eigenvalues) are
left out: they creep rather than ring, and an excitation well above their corner frequency
``|s|/(2*pi)`` barely moves them (on the slab, the sleeper mass on its damper alone creeps with a
0.3 Hz corner: counting it would discard 2.3 s of a 0.3 s run). The rule never returns zero: an
undamped mode or a missing input is an error that asks for an explicit settling time.

Passage window
--------------
A train runs in +x at constant speed ``v``; its axles are at ``x_i`` at t = 0. The passage
window at a receiver ``x_r`` runs from the time the leading axle is ``distance`` before the
receiver to the time the last axle is ``distance`` past it::

    t_start = (x_r - d_before - max(x_i)) / v,     t_end = (x_r + d_after - min(x_i)) / v

(``[analysis] passage_distance_before_m`` and ``passage_distance_after_m``). Default distance 10 m (``defaults["analysis.passage_distance"]``): the quasi-static deflection
under a load decays as ``exp(-beta*x)`` with ``beta = (k/(4EI))**0.25`` ~ 1 1/m on ballasted
track (< 1e-4 of its peak at 10 m), and the propagating waves lose at least 10 dB over 10 m for
track decay rates above 1 dB/m, i.e. the window edges lie ~10 dB or more below the peak, the
criterion ISO 3095 sets for the ends of a pass-by measurement (recalled, not read). It is also half
the track kernel's tabulated length (``defaults["post.kernel_length"]`` = 20 m), so the response at
the window edges is still modelled.
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from railexu.defaults import defaults
from railexu.errors import ScenarioError


def mode_decay(mass_kg: np.ndarray, damping_N_s_m: np.ndarray,
               stiffness_N_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Natural frequencies and damping ratios of a linear system ``M q'' + C q' + K q = f``.

    From the eigenvalues ``s = -zeta*omega_n +- i*omega_n*sqrt(1-zeta**2)`` of the first-order
    form: ``omega_n = |s|``, ``zeta = -Re(s)/|s|``. One entry per complex pair (upper half plane)
    and per real eigenvalue (an overdamped mode: zeta >= 1); rigid-body modes (s = 0) are left out.

    Parameters
    ----------
    mass_kg, damping_N_s_m, stiffness_N_m : ndarray
        Square matrices M (kg), C (N s/m), K (N/m) (or scalars of a single degree of freedom).

    Returns
    -------
    natural_frequency_Hz : ndarray
        ``omega_n/(2*pi)``, ascending.
    damping_ratio : ndarray
        zeta (1) of each.
    """
    m = np.atleast_2d(np.asarray(mass_kg, dtype=float))
    c = np.atleast_2d(np.asarray(damping_N_s_m, dtype=float))
    k = np.atleast_2d(np.asarray(stiffness_N_m, dtype=float))
    n = m.shape[0]
    m_inv = np.linalg.inv(m)
    state = np.block([[np.zeros((n, n)), np.eye(n)], [-m_inv @ k, -m_inv @ c]])
    s = np.linalg.eigvals(state)
    magnitude = np.abs(s)
    keep = (s.imag >= 0.0) & (magnitude > 1e-9 * max(magnitude.max(), 1.0))
    s, magnitude = s[keep], magnitude[keep]
    order = np.argsort(magnitude)
    return magnitude[order] / (2.0 * math.pi), -s.real[order] / magnitude[order]


def settling_time(natural_frequency_Hz: float | np.ndarray, damping_ratio: float | np.ndarray,
                  excitation_period_s: float | None = None,
                  tolerance: float = defaults["analysis.settling_tolerance"],
                  periods: float = defaults["analysis.settling_periods"]) -> float:
    """Default settling time, s: the slowest mode's decay to ``tolerance``, at least ``periods``
    excitation periods (see the module docstring for the rule).

    Parameters
    ----------
    natural_frequency_Hz, damping_ratio : float or ndarray
        Modes of the track and vehicle (e.g. from :func:`mode_decay`): f_n > 0 (Hz), zeta (1).
    excitation_period_s : float, optional
        Wheel-passing period of the excitation, s (None: no lower bound from it).
    tolerance : float
        Amplitude fraction, 0 < tolerance < 1, the free response must decay to.
    periods : float
        Minimum number of excitation periods.

    Returns
    -------
    float
        ``max(ln(1/tolerance)/min(zeta*omega_n), periods*excitation_period_s)`` > 0, the minimum
        over the oscillatory modes (``zeta < 1``).

    Raises
    ------
    ScenarioError
        A mode without damping (it never settles) or no input giving a time: the message asks for
        ``[analysis] settling_time_s`` to be set.
    """
    key = "[analysis] settling_time_s"
    if not 0.0 < tolerance < 1.0:
        raise ValueError(f"settling tolerance must lie in (0, 1), got {tolerance!r}")
    f = np.atleast_1d(np.asarray(natural_frequency_Hz, dtype=float))
    zeta = np.broadcast_to(np.asarray(damping_ratio, dtype=float), f.shape)
    if f.size and (np.any(zeta <= 0.0) or np.any(f <= 0.0)):
        raise ScenarioError(key, None, "a time >= 0 (s): the default rule needs every mode damped "
                            f"(damping ratios {zeta.tolist()}, frequencies {f.tolist()} Hz)")
    ringing = zeta < 1.0
    decay = (math.log(1.0 / tolerance) / float(np.min(zeta[ringing] * 2.0 * math.pi * f[ringing]))
             if np.any(ringing) else 0.0)
    cycles = periods * excitation_period_s if excitation_period_s else 0.0
    time = max(decay, cycles)
    if not time > 0.0:
        raise ScenarioError(key, None, "a time >= 0 (s): no mode and no excitation period to derive "
                            "the default from")
    return time


@dataclass(frozen=True)
class AnalysisWindow:
    """A time interval a metric covers.

    Attributes
    ----------
    start_s, end_s : float
        Interval, s (``start_s < end_s``).
    name : str
        What it is: ``"settled"`` (settling time to end of run), ``"passage"``, ...
    """

    start_s: float
    end_s: float
    name: str

    @property
    def duration_s(self) -> float:
        """Length of the window, s."""
        return self.end_s - self.start_s

    def to_dict(self) -> dict[str, float | str]:
        """``{"name", "start_s", "end_s", "duration_s"}`` for summary.json."""
        return {"name": self.name, "start_s": self.start_s, "end_s": self.end_s,
                "duration_s": self.duration_s}


@dataclass(frozen=True)
class PassageWindow(AnalysisWindow):
    """The passage window of a train at a receiver (see the module docstring).

    Attributes
    ----------
    receiver_position_m : float
        Receiver position along the rail, m.
    distance_m : float
        How far before the receiver the leading axle, and past it the last axle, are at the
        window's start and end, m.
    axle_pass_by_time_s : float
        Time between the leading and the last axle passing the receiver, s (0 for one axle);
        the T_p of ISO 3095's transit exposure level, taken between axles.
    distance_after_m : float
        How far past the receiver the last axle is at the window's end, m (``distance_m`` is then
        the distance before it only).
    axle_pass_times_s : tuple of float
        Time each axle passes the receiver, s, in the order of the positions given.
    """

    receiver_position_m: float = 0.0
    distance_m: float = 0.0
    axle_pass_by_time_s: float = 0.0
    distance_after_m: float = 0.0
    axle_pass_times_s: tuple[float, ...] = ()

    def to_dict(self) -> dict[str, float | str]:
        """The window and how it was defined, for summary.json."""
        return {**super().to_dict(), "receiver_position_m": self.receiver_position_m,
                "distance_before_m": self.distance_m, "distance_after_m": self.distance_after_m,
                "axle_pass_by_time_s": self.axle_pass_by_time_s}


def passage_window(axle_positions_m: np.ndarray, speed_m_s: float, receiver_position_m: float,
                   distance_m: float = defaults["analysis.passage_distance"],
                   distance_after_m: float | None = None) -> PassageWindow:
    """Passage window of a train running in +x at constant speed past a receiver.

    Parameters
    ----------
    axle_positions_m : ndarray
        Axle (wheel) positions along the rail at t = 0, m; the leading axle is the largest.
    speed_m_s : float
        Train speed, m/s (> 0).
    receiver_position_m : float
        Receiver position, m.
    distance_m : float
        Distance of the leading axle before the receiver at the start, m (>= 0); also the last
        axle's past it at the end unless ``distance_after_m`` is given.
    distance_after_m : float, optional
        Distance of the last axle past the receiver at the end, m (>= 0).

    Returns
    -------
    PassageWindow
        Times may lie outside the run (negative start: the train is already near the receiver
        at t = 0); :func:`window_signal` reports whether a run covers them.
    """
    if not speed_m_s > 0.0:
        raise ScenarioError("[vehicle] speed", speed_m_s, "a speed > 0 (m/s) for a passage window")
    after = distance_m if distance_after_m is None else distance_after_m
    if not distance_m >= 0.0:
        raise ScenarioError("[analysis] passage_distance_before_m", distance_m, "a distance >= 0 (m)")
    if not after >= 0.0:
        raise ScenarioError("[analysis] passage_distance_after_m", after, "a distance >= 0 (m)")
    x = np.atleast_1d(np.asarray(axle_positions_m, dtype=float))
    lead, last = float(x.max()), float(x.min())
    return PassageWindow(start_s=(receiver_position_m - distance_m - lead) / speed_m_s,
                         end_s=(receiver_position_m + after - last) / speed_m_s,
                         name="passage", receiver_position_m=float(receiver_position_m),
                         distance_m=float(distance_m), axle_pass_by_time_s=(lead - last) / speed_m_s,
                         distance_after_m=float(after),
                         axle_pass_times_s=tuple(float(t) for t in (receiver_position_m - x) / speed_m_s))


@dataclass
class WindowedSignal:
    """The part of a signal a metric uses, and the window it covers.

    Attributes
    ----------
    time_s : ndarray
        Sample times inside the window, s.
    values : ndarray
        The samples there (last axis is time; any unit).
    window : AnalysisWindow
        The interval actually covered: the requested window clipped to the settled run
        (``start_s``/``end_s`` are the first and last sample times used).
    requested : AnalysisWindow
        The window asked for.
    complete : bool
        True when the settled run covers the requested window (to within half a sample).
    warning : str or None
        One line saying what is missing when ``complete`` is False.
    """

    time_s: np.ndarray
    values: np.ndarray
    window: AnalysisWindow
    requested: AnalysisWindow
    complete: bool
    warning: str | None

    def to_dict(self) -> dict[str, object]:
        """The covered window, the requested one and the coverage flag, for summary.json."""
        return {**self.window.to_dict(), "requested_start_s": self.requested.start_s,
                "requested_end_s": self.requested.end_s, "covers_requested": self.complete}


def window_signal(time_s: np.ndarray, values: np.ndarray, settling_time_s: float,
                  window: AnalysisWindow | None = None, warn: bool = False) -> WindowedSignal:
    """Cut a signal to ``window`` after excluding the settling time from the run's start.

    Parameters
    ----------
    time_s : ndarray
        Uniform sample times, s, ascending.
    values : ndarray
        Samples, time along the last axis (several channels allowed).
    settling_time_s : float
        Time excluded from the start of the run (``time_s[0]``), s (>= 0).
    window : AnalysisWindow, optional
        Interval wanted (e.g. a :class:`PassageWindow`); None: the whole settled run.
    warn : bool
        Also issue the coverage warning through :func:`warnings.warn` (``RuntimeWarning``).

    Returns
    -------
    WindowedSignal
        The samples with ``max(start, t0 + settling) <= t <= min(end, t_last)``.

    Raises
    ------
    ScenarioError
        When the settled run and the window do not overlap (no sample left to measure).
    """
    t = np.asarray(time_s, dtype=float)
    v = np.asarray(values)
    if settling_time_s < 0.0:
        raise ScenarioError("[analysis] settling_time_s", settling_time_s, "a time >= 0 (s)")
    half_step = 0.5 * (t[1] - t[0]) if t.size > 1 else 0.0
    settled_start = t[0] + settling_time_s
    requested = window if window is not None else AnalysisWindow(settled_start, float(t[-1]), "settled")
    start = max(requested.start_s, settled_start)
    end = min(requested.end_s, float(t[-1]))
    inside = (t >= start - half_step) & (t <= end + half_step)
    if np.count_nonzero(inside) < 2:
        raise ScenarioError("[analysis] settling_time_s", settling_time_s,
                            f"a time leaving samples in the {requested.name} window "
                            f"{requested.start_s:.4g} .. {requested.end_s:.4g} s of a run "
                            f"{t[0]:.4g} .. {t[-1]:.4g} s (lengthen the run or shorten the settling)")
    covered_t = t[inside]
    missing = []
    if requested.start_s < settled_start - half_step:
        missing.append(f"starts at {requested.start_s:.4g} s, before the settled run "
                       f"({settled_start:.4g} s)")
    if requested.end_s > t[-1] + half_step:
        missing.append(f"ends at {requested.end_s:.4g} s, after the run ({t[-1]:.4g} s)")
    message = (f"the {requested.name} window {'; '.join(missing)}: metrics cover "
               f"{covered_t[0]:.4g} .. {covered_t[-1]:.4g} s only") if missing else None
    if message and warn:
        warnings.warn(message, RuntimeWarning, stacklevel=2)
    return WindowedSignal(time_s=covered_t, values=v[..., inside],
                          window=AnalysisWindow(float(covered_t[0]), float(covered_t[-1]), requested.name),
                          requested=requested, complete=not missing, warning=message)
