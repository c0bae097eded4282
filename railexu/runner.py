"""A whole run of a scenario: the track fit, every contact model, the receiver velocity.

:func:`run_scenario` is what ``railexu run``, ``railexu figures`` and ``railexu sweep`` call; its
:class:`RunOutcome` is what the exporters read.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from railexu.scenario import Scenario
from railexu.simulation import Result, resolve_track, simulate_all


@dataclass(kw_only=True)
class RunOutcome:
    """Everything a run computed.

    Attributes
    ----------
    scenario : Scenario
    results : dict of str to Result
        One per contact model, in the order run.
    fit : railexu.track.TwoDofFit or None
        The 2-DOF fit of the continuous track (None for a given 2-DOF track).
    kernel : railexu.track.CrossImpulseResponse or None
        The track's cross impulse response (with a receiver).
    receiver : dict of str to railexu.post.convolution.ReceiverVelocity
        Per contact model, the rail velocity at the receiver (empty without a receiver).
    spectra : dict of str to (centres_Hz, level_dB)
        Per contact model, the one-third-octave receiver velocity levels over the receiver's
        window (the passage window clipped to the settled run), dB re 1e-9 m/s.
    analysis : dict of str to railexu.post.run_analysis.RunAnalysis
        Per contact model: the settling time, the windows and every measure over them.
    """

    scenario: Scenario
    results: dict[str, Result]
    fit: Any = None
    kernel: Any = None
    receiver: dict[str, Any] = field(default_factory=dict)
    spectra: dict[str, Any] = field(default_factory=dict)
    analysis: dict[str, Any] = field(default_factory=dict)

    def metrics(self, model: str) -> dict[str, Any]:
        """The key numbers of one contact model: the run's, the receiver's, the validity warning."""
        return {**self.results[model].metrics(), **self.results[model].extra}


def run_scenario(scenario: Scenario) -> RunOutcome:
    """Fit the track (if continuous), run every contact model, convolve for the receiver."""
    fit = None
    if scenario.continuous_track is not None:
        from railexu.track import fit_two_dof

        fit = fit_two_dof(scenario.continuous_track)
    track = fit.track if fit is not None else resolve_track(scenario)
    results = simulate_all(scenario, track=track)
    outcome = RunOutcome(scenario=scenario, results=results, fit=fit)
    for model, result in results.items():
        result.extra.update(_force_warning(result))
    if "winkler" in results:
        from railexu.post.hertz_comparison import winkler_hertz_metrics

        results["winkler"].extra.update(winkler_hertz_metrics(results["winkler"], results.get("nonlinear")))
    if scenario.receiver is not None and scenario.discrete_track is not None:
        for model, result in results.items():  # the track's own sensors: no convolution
            outcome.receiver[model] = result.track_receiver
    elif scenario.receiver is not None:
        from railexu.post.receiver import receiver_response, track_kernel

        outcome.kernel = track_kernel(scenario.continuous_track)
        for model, result in results.items():
            outcome.receiver[model] = receiver_response(result, scenario.receiver.position, outcome.kernel)
    _analyse(outcome)
    if scenario.receiver is not None and scenario.discrete_track is not None:
        _discrete_receiver_metrics(outcome)
    for result in results.values():  # after the analysis: the time in tension of the settled run
        result.extra.update(_validity(result))
    return outcome


def _analyse(outcome: RunOutcome) -> None:
    """Settling time, windows and measures of every model (:mod:`railexu.post.run_analysis`): the
    headline numbers of ``Result.extra`` then cover the settled run (forces) and the receiver's
    window, and say which."""
    from railexu.post.run_analysis import analyse_run, analysis_summary, force_metrics, receiver_metrics

    for model, result in outcome.results.items():
        velocity = outcome.receiver.get(model)
        analysis = analyse_run(outcome.scenario, result, velocity, outcome.kernel)
        outcome.analysis[model] = analysis
        result.extra.update(force_metrics(result, analysis))
        if velocity is not None:
            spectrum = analysis.receiver.spectra["velocity"]
            outcome.spectra[model] = (spectrum.centre_Hz, spectrum.level_dB)
            result.extra.update(receiver_metrics(analysis, velocity.receiver_position))
            result.extra.update(_receiver_warning(result, velocity.receiver_position))
        if analysis.settling.warning:
            result.extra["settling_warning"] = analysis.settling.warning
        coverage = [w for w in analysis.warnings if w != analysis.settling.warning]
        if coverage:
            result.extra["window_warning"] = "; ".join(coverage)
        result.extra["analysis"] = analysis_summary(analysis)


def _discrete_receiver_metrics(outcome: RunOutcome) -> None:
    """A discrete track's receiver numbers beyond the velocity's, over the same window as those
    (``receiver_window``): the rail's displacement and acceleration as its sensors recorded them,
    and the nearest sleeper's velocity."""
    for model, result in outcome.results.items():
        receiver, window = outcome.receiver[model], outcome.analysis[model].receiver.analysed.window
        inside = (receiver.time >= window.start_s - 1e-12) & (receiver.time <= window.end_s + 1e-12)
        extra = {"receiver_sleeper_position_m": receiver.sleeper_position,
                 "receiver_source": receiver.info["source"]}
        for name, unit in (("displacement", "m"), ("acceleration", "m_s2"), ("sleeper_velocity", "m_s")):
            values = getattr(receiver, name)[inside]
            label = name if name.startswith("sleeper") else f"receiver_{name}"
            extra[f"rms_{label}_{unit}"] = float(np.sqrt(np.mean(values**2)))
            extra[f"max_abs_{label}_{unit}"] = float(np.max(np.abs(values)))
        result.extra.update(extra)


#: A peak contact force over this multiple of the static contact force is far outside the physics
#: of irregularities on a running wheel (wheel flats at speed reach 3-5x, the worst impacts seen
#: about 10x): a unit error in the input is far more likely, and the run says so.
FORCE_WARNING_RATIO = 20.0


def _force_warning(result) -> dict[str, str]:
    """``force_warning`` when the peak contact force exceeds FORCE_WARNING_RATIO times the static one."""
    m = result.metrics()
    peak, static = m["max_contact_force_N"], m["static_contact_force_N"]
    if static > 0.0 and peak > FORCE_WARNING_RATIO * static:
        return {"force_warning": (f"warning: peak contact force {peak / 1e3:.4g} kN is {peak / static:.0f}x the "
                                  f"static contact force {static / 1e3:.4g} kN (over {FORCE_WARNING_RATIO:g}x): "
                                  f"check the units of the irregularity (mm or um written as m?)")}
    return {}


def _receiver_warning(result, receiver_position: float) -> dict[str, str]:
    """``receiver_warning`` when no wheel passes the receiver during the run (its velocity is then
    only the tail of the track's response, or nothing)."""
    positions = np.array([w.position for w in result.wheels])
    first, last = positions[:, 0], positions[:, -1]
    passes = (np.minimum(first, last) <= receiver_position) & (receiver_position <= np.maximum(first, last))
    if passes.any():
        return {}
    return {"receiver_warning": (f"warning: no wheel passes the receiver at {receiver_position:g} m during the "
                                 f"run (the wheels run from {first.min():.4g} to {last.max():.4g} m): move "
                                 f"[receiver] position, or lengthen [solver] duration")}


def _validity(result: Result) -> dict[str, Any]:
    """The linearised contact's validity warning for a linear run outside its valid range
    (:func:`railexu.linear_validity.linear_run_warning`); empty otherwise."""
    from railexu.linear_validity import linear_run_warning

    warning = linear_run_warning(result)
    return {"linear_validity_warning": warning} if warning else {}
