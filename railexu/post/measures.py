"""The measures a report quotes, for the receiver and for the contact forces, over stated windows.

This module only assembles :mod:`railexu.post.windows` (settling time, passage window),
:mod:`railexu.post.kinematics` (displacement, acceleration), :mod:`railexu.post.levels`
(running RMS, MTVV, equivalent levels), :mod:`railexu.post.spectra` (one-third-octave bands,
Welch PSD) and :mod:`railexu.post.rounding` (summary.json) into two calls a run makes after its
solve, on the full-rate signals:

* :func:`receiver_measures` -- displacement, velocity and acceleration at the receiver; over the
  passage window (or the settled run): RMS, peak, equivalent levels, running RMS (1 s linear,
  0.125 s exponential 'fast') and their maxima (MTVV), one-third-octave spectra and PSDs;
* :func:`force_measures` -- per wheel over the settled run: peak, minimum, mean and dynamic RMS of
  the contact force, its one-third-octave spectrum (dB re 1 N) and PSD.

Every number's window is in its summary (``window``: start, end, duration, whether the run
covers the window asked for), and the warnings say what a run misses.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field

import numpy as np

from railexu.defaults import defaults
from railexu.post.kinematics import receiver_kinematics
from railexu.post.levels import (RunningRMS, equivalent_level_dB, level_dB, reference_value, rms,
                                 running_rms, transit_exposure_level_dB)
from railexu.post.rounding import Measured, json_ready
from railexu.post.spectra import (PowerSpectralDensity, ThirdOctaveSpectrum, power_spectral_density,
                                  third_octave_spectrum)
from railexu.post.windows import AnalysisWindow, PassageWindow, WindowedSignal, window_signal

#: Receiver channels: name, unit, quantity of its ISO 1683 reference.
RECEIVER_CHANNELS = (("displacement", "m", "displacement"), ("velocity", "m/s", "velocity"),
                     ("acceleration", "m/s^2", "acceleration"))


def _reference_text(quantity: str, unit: str) -> str:
    """``"dB re 1e-9 m/s"``: the level unit of ``quantity`` (exponent without padding zeros)."""
    text = re.sub(r"e([+-])0*(\d)", lambda m: "e" + m.group(1).replace("+", "") + m.group(2),
                  f"{reference_value(quantity):g}")
    return f"dB re {text} {unit}"


def _duration_tag(duration_s: float) -> str:
    """``"1s"``, ``"125ms"``: a duration for a summary key, without dots (dots separate key paths)."""
    text = f"{duration_s:g}s" if duration_s >= 1.0 else f"{duration_s * 1e3:g}ms"
    return text.replace(".", "p")


def _window_maximum(running: RunningRMS, window: AnalysisWindow) -> tuple[float, float]:
    """Largest running RMS value at the times inside ``window`` and its time (NaN, NaN if none)."""
    inside = (running.time_s >= window.start_s) & (running.time_s <= window.end_s)
    values = np.where(inside, running.rms, np.nan)
    if np.all(np.isnan(values)):
        return float("nan"), float("nan")
    i = int(np.nanargmax(values))
    return float(values[i]), float(running.time_s[i])


@dataclass
class ReceiverMeasures:
    """Receiver measures over the passage window (or the settled run when there is none).

    Attributes
    ----------
    time_s : ndarray
        Full-rate sample times of the run, s.
    signals : dict
        Full-rate ``displacement_m``, ``velocity_m_s``, ``acceleration_m_s2``.
    settled : WindowedSignal
        The settled run ([3, n]: displacement, velocity, acceleration).
    analysed : WindowedSignal
        The window every number below covers (the passage window clipped to the settled run).
    running : dict
        ``RunningRMS`` per ``"<channel>_<linear|fast>"`` (velocity, acceleration) over the settled run.
    spectra : dict
        ``ThirdOctaveSpectrum`` of velocity and acceleration over ``analysed``.
    psd : dict
        ``PowerSpectralDensity`` of velocity and acceleration over ``analysed``.
    numbers : dict
        Scalar measures as :class:`railexu.post.rounding.Measured` (value, unit).
    warnings : list of str
        What the run does not cover.
    """

    time_s: np.ndarray
    signals: dict[str, np.ndarray]
    settled: WindowedSignal
    analysed: WindowedSignal
    running: dict[str, RunningRMS]
    spectra: dict[str, ThirdOctaveSpectrum]
    psd: dict[str, PowerSpectralDensity]
    numbers: dict[str, Measured]
    warnings: list[str] = field(default_factory=list)

    def summary(self, digits: int | None = defaults["output.significant_digits"]) -> dict:
        """summary.json content: the window, the settling time, the numbers with units in keys."""
        return json_ready({"window": self.analysed.to_dict(), "settled_from_s": self.settled.window.start_s,
                           **self.numbers}, digits)


def receiver_measures(time_s: np.ndarray, velocity_m_s: np.ndarray, settling_time_s: float,
                      passage: PassageWindow | None = None, max_frequency_Hz: float | None = None,
                      initial_displacement_m: float = 0.0,
                      running_time_s: float = defaults["analysis.running_rms_time"],
                      fast_time_constant_s: float = defaults["analysis.fast_time_constant"],
                      displacement_m: np.ndarray | None = None, acceleration_m_s2: np.ndarray | None = None,
                      warn: bool = False) -> ReceiverMeasures:
    """Every receiver measure of a run from its full-rate receiver velocity.

    Parameters
    ----------
    time_s : ndarray
        Uniform sample times, s.
    velocity_m_s : ndarray
        Upward rail velocity at the receiver, m/s.
    settling_time_s : float
        Excluded from the start of the run, s (:func:`railexu.post.windows.settling_time`); at
        least 20 samples, the ends the differentiator cannot centre on.
    passage : PassageWindow, optional
        Passage window (:func:`railexu.post.windows.passage_window`); None: the settled run.
    max_frequency_Hz : float, optional
        Highest band centre of the one-third-octave spectra (e.g. 0.8 of the kernel's maximum).
    initial_displacement_m : float
        Receiver displacement at the first sample, m (0: relative to it).
    running_time_s, fast_time_constant_s : float
        Linear integration time and 'fast' exponential time constant of the running RMS, s.
    displacement_m, acceleration_m_s2 : ndarray, optional
        The receiver's displacement (m) and acceleration (m/s^2) at the same times, when the
        caller has them (e.g. from their own kernels); by default they are derived from the
        velocity (:func:`railexu.post.kinematics.receiver_kinematics`).
    warn : bool
        Issue the coverage warning also through :func:`warnings.warn`.

    Returns
    -------
    ReceiverMeasures
        Number keys: ``rms_<channel>``, ``max_abs_<channel>``, ``<channel>_equivalent_level``
        (channel displacement, velocity, acceleration), ``<channel>_transit_exposure_level``
        (several axles), ``mtvv_<channel>_1s_linear``, ``mtvv_<channel>_125ms_fast`` with
        ``_level`` and ``_time`` (velocity, acceleration).

    Notes
    -----
    A derived acceleration's last 20 samples (1 ms at 20 kHz) come from second-order differences
    (see :mod:`railexu.post.kinematics`): a run that ends inside the passage window (flagged) has
    its last millisecond of acceleration less accurate above ~1 kHz.
    """
    t = np.asarray(time_s, dtype=float)
    signals = receiver_kinematics(t, velocity_m_s, initial_displacement_m)
    if displacement_m is not None:
        signals["displacement_m"] = np.asarray(displacement_m, dtype=float)
    if acceleration_m_s2 is not None:
        signals["acceleration_m_s2"] = np.asarray(acceleration_m_s2, dtype=float)
    stacked = np.vstack([signals["displacement_m"], signals["velocity_m_s"], signals["acceleration_m_s2"]])
    settled = window_signal(t, stacked, settling_time_s)
    analysed = window_signal(t, stacked, settling_time_s, passage, warn=warn)
    numbers: dict[str, Measured] = {}
    running: dict[str, RunningRMS] = {}
    spectra: dict[str, ThirdOctaveSpectrum] = {}
    psd: dict[str, PowerSpectralDensity] = {}
    for row, (name, unit, quantity) in enumerate(RECEIVER_CHANNELS):
        values = analysed.values[row]
        reference = reference_value(quantity)
        value_rms = rms(values)
        numbers[f"rms_{name}"] = Measured(value_rms, unit)
        numbers[f"max_abs_{name}"] = Measured(float(np.max(np.abs(values))), unit)
        numbers[f"{name}_equivalent_level"] = Measured(equivalent_level_dB(values, reference),
                                                       _reference_text(quantity, unit))
        if name == "displacement":
            continue
        if isinstance(passage, PassageWindow) and passage.axle_pass_by_time_s > 0.0:
            numbers[f"{name}_transit_exposure_level"] = Measured(
                transit_exposure_level_dB(numbers[f"{name}_equivalent_level"].value,
                                          analysed.window.duration_s, passage.axle_pass_by_time_s),
                _reference_text(quantity, unit))
        for label, tau, averaging in (("linear", running_time_s, "linear"),
                                      ("fast", fast_time_constant_s, "exponential")):
            series = running_rms(settled.time_s, settled.values[row], tau, averaging)
            running[f"{name}_{label}"] = series
            peak, at = _window_maximum(series, analysed.window)
            tag = f"{_duration_tag(tau)}_{label}"
            numbers[f"mtvv_{name}_{tag}"] = Measured(peak, unit)
            numbers[f"mtvv_{name}_{tag}_level"] = Measured(level_dB(peak, reference),
                                                           _reference_text(quantity, unit))
            numbers[f"mtvv_{name}_{tag}_time"] = Measured(at, "s")
        spectra[name] = third_octave_spectrum(analysed.time_s, values, reference, unit,
                                              high_Hz=max_frequency_Hz)
        psd[name] = power_spectral_density(analysed.time_s, values, unit)
    warnings = [analysed.warning] if analysed.warning else []
    if np.isnan(numbers[f"mtvv_velocity_{_duration_tag(running_time_s)}_linear"].value):
        warnings.append(f"the settled run is shorter than the {running_time_s:g} s running RMS "
                        "integration time: no linear running RMS value")
    return ReceiverMeasures(time_s=t, signals=signals, settled=settled, analysed=analysed,
                            running=running, spectra=spectra, psd=psd, numbers=numbers,
                            warnings=warnings)


@dataclass
class ForceMeasures:
    """Contact force measures per wheel over the settled run.

    Attributes
    ----------
    analysed : WindowedSignal
        The settled run ([wheels, n] contact forces, N).
    per_wheel : list of dict
        Per wheel: ``max_contact_force``, ``min_contact_force``, ``mean_contact_force``,
        ``dynamic_rms_contact_force`` (about the mean) as ``Measured`` in N, and the time of the
        maximum in s.
    spectra : list of ThirdOctaveSpectrum
        Per wheel, dB re 1 N (``defaults["post.force_reference"]``).
    psd : PowerSpectralDensity
        All wheels ([wheels, lines], N^2/Hz).
    labels : list of str
        Wheel names (e.g. ``"vehicle 1 axle 2"``).
    """

    analysed: WindowedSignal
    per_wheel: list[dict[str, Measured]]
    spectra: list[ThirdOctaveSpectrum]
    psd: PowerSpectralDensity
    labels: list[str]

    def summary(self, digits: int | None = defaults["output.significant_digits"]) -> dict:
        """summary.json content: the window and each wheel's numbers, units in keys."""
        return json_ready({"window": self.analysed.to_dict(),
                           "wheels": [{"wheel": label, **numbers}
                                      for label, numbers in zip(self.labels, self.per_wheel)]}, digits)


def force_measures(time_s: np.ndarray, contact_force_N: np.ndarray, settling_time_s: float,
                   labels: list[str] | None = None,
                   max_frequency_Hz: float | None = None) -> ForceMeasures:
    """Contact force measures of every wheel after the settling time.

    Parameters
    ----------
    time_s : ndarray
        Uniform sample times, s.
    contact_force_N : ndarray
        [wheels, n] (or [n]) compressive contact forces, N.
    settling_time_s : float
        Excluded from the start of the run, s.
    labels : list of str, optional
        Wheel names; default ``"wheel 1"``, ...
    max_frequency_Hz : float, optional
        Highest band centre of the one-third-octave spectra.

    Returns
    -------
    ForceMeasures
    """
    from railexu.processes import PARALLEL_MIN_WHEEL_SAMPLES, map_forked, worker_count

    force = np.atleast_2d(np.asarray(contact_force_N, dtype=float))
    labels = labels or [f"wheel {i + 1}" for i in range(force.shape[0])]
    analysed = window_signal(time_s, force, settling_time_s)
    reference = reference_value("force")

    def wheels(rows: np.ndarray) -> tuple[list, list, PowerSpectralDensity]:
        per_wheel, spectra = [], []
        for row in analysed.values[rows]:
            i_max = int(np.argmax(row))
            per_wheel.append({"max_contact_force": Measured(float(row[i_max]), "N"),
                              "time_of_max_contact_force": Measured(float(analysed.time_s[i_max]), "s"),
                              "min_contact_force": Measured(float(np.min(row)), "N"),
                              "mean_contact_force": Measured(float(np.mean(row)), "N"),
                              "dynamic_rms_contact_force": Measured(float(np.std(row)), "N")})
            spectra.append(third_octave_spectrum(analysed.time_s, row, reference, "N", high_Hz=max_frequency_Hz))
        return per_wheel, spectra, power_spectral_density(analysed.time_s, analysed.values[rows], "N")

    # each wheel's measures are its own: a train's wheels in consecutive groups in parallel processes
    jobs = worker_count(None, analysed.values.size >= PARALLEL_MIN_WHEEL_SAMPLES, analysed.values.shape[0])
    parts = map_forked(wheels, np.array_split(np.arange(analysed.values.shape[0]), jobs), jobs)
    psd = parts[0][2]
    psd = PowerSpectralDensity(frequency_Hz=psd.frequency_Hz, psd=np.concatenate([p[2].psd for p in parts]),
                               unit=psd.unit, segment_duration_s=psd.segment_duration_s, segments=psd.segments)
    return ForceMeasures(analysed=analysed, per_wheel=[w for p in parts for w in p[0]],
                         spectra=[x for p in parts for x in p[1]], psd=psd, labels=labels)
