"""A whole run of a scenario: the track fit, every contact model, the receiver velocity.

:func:`run_scenario` is what ``railexu run``, ``railexu figures`` and ``railexu sweep`` call; its
:class:`RunOutcome` is what the exporters read.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from railexu.scenario import Scenario, train_of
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
    ground_spectra : dict of str to railexu.post.spectra.ThirdOctaveSpectrum
        Floating slab track: per contact model, the one-third-octave levels of the force per metre
        into the ground under the receiver, dB re 1 N/m.
    insertion_loss : dict or None
        Floating slab track: its one-third-octave insertion loss against the ballasted track of the
        same rail (:func:`slab_insertion_loss`).
    stage_seconds : dict of str to float
        Wall time of each stage of :func:`run_scenario`, s: ``"track fit and kernel"``, ``"solver"`` (the
        profiles, the build and the solve of every model), ``"receiver convolution"``, ``"analysis"``.
    """

    scenario: Scenario
    results: dict[str, Result]
    fit: Any = None
    kernel: Any = None
    receiver: dict[str, Any] = field(default_factory=dict)
    spectra: dict[str, Any] = field(default_factory=dict)
    analysis: dict[str, Any] = field(default_factory=dict)
    ground_spectra: dict[str, Any] = field(default_factory=dict)
    insertion_loss: dict[str, Any] | None = None
    stage_seconds: dict[str, float] = field(default_factory=dict)

    def metrics(self, model: str) -> dict[str, Any]:
        """The key numbers of one contact model: the run's, the receiver's, the validity warning."""
        return {**self.results[model].metrics(), **self.results[model].extra}


def run_scenario(scenario: Scenario) -> RunOutcome:
    """Fit the track (if continuous), run every contact model, convolve for the receiver, analyse
    (the wall time of each stage in :attr:`RunOutcome.stage_seconds`)."""
    seconds: dict[str, float] = {}
    clock = time.perf_counter()

    def lap(stage: str) -> None:
        nonlocal clock
        now = time.perf_counter()
        seconds[stage] = now - clock
        clock = now

    fit, kernel = _fit_and_kernel(scenario)
    track = fit.track if fit is not None else resolve_track(scenario)
    lap("track fit and kernel")
    results = simulate_all(scenario, track=track)
    lap("solver")
    outcome = RunOutcome(scenario=scenario, results=results, fit=fit, stage_seconds=seconds)
    for model, result in results.items():
        result.extra.update(_force_warning(result))
    if "winkler" in results:
        from railexu.post.hertz_comparison import winkler_hertz_metrics

        results["winkler"].extra.update(winkler_hertz_metrics(results["winkler"], results.get("nonlinear")))
    if scenario.receiver is not None and scenario.discrete_track is not None:
        for model, result in results.items():  # the track's own sensors: no convolution
            outcome.receiver[model] = result.track_receiver
    elif scenario.receiver is not None:
        from railexu.post.receiver import receiver_response

        outcome.kernel = kernel
        for model, result in results.items():
            outcome.receiver[model] = receiver_response(result, scenario.receiver.position, outcome.kernel)
    lap("receiver convolution")
    _analyse(outcome)
    if scenario.receiver is not None and scenario.discrete_track is not None:
        _discrete_receiver_metrics(outcome)
    for result in results.values():  # after the analysis: the time in tension of the settled run
        result.extra.update(_validity(result))
    lap("analysis")
    return outcome


def _fit_and_kernel(scenario: Scenario) -> tuple[Any, Any]:
    """The 2-DOF fit of a continuous track, and its cross impulse response when a receiver needs
    it (else None each): the two are independent, about a second each, so with a receiver they
    are computed by two forked processes at once (:func:`railexu.processes.map_forked`; in this
    one where ``RAILEXU_JOBS=1`` or no process may start)."""
    if scenario.continuous_track is None:
        return None, None
    from railexu.processes import map_forked, worker_count

    parts = ["fit", "kernel"] if scenario.receiver is not None else ["fit"]
    fit, *kernel = map_forked(lambda part: _track_part(scenario, part), parts, worker_count(None, True, len(parts)))
    return fit, (kernel[0] if kernel else None)


def _track_part(scenario: Scenario, part: str):
    """``"fit"``: :func:`railexu.track.fit_two_dof`; ``"kernel"``: :func:`railexu.post.receiver.track_kernel`."""
    if part == "fit":
        from railexu.track import fit_two_dof

        return fit_two_dof(scenario.continuous_track)
    from railexu.post.receiver import track_kernel

    return track_kernel(scenario.continuous_track)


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
        channels = [("displacement", "m"), ("acceleration", "m_s2")]
        if receiver.sleeper_velocity is not None:  # a floating slab has no sleepers
            channels.append(("sleeper_velocity", "m_s"))
        for name, unit in channels:
            values = getattr(receiver, name)[inside]
            label = name if name.startswith("sleeper") else f"receiver_{name}"
            extra[f"rms_{label}_{unit}"] = float(np.sqrt(np.mean(values**2)))
            extra[f"max_abs_{label}_{unit}"] = float(np.max(np.abs(values)))
        result.extra.update(extra)
        if receiver.ground_force_per_length is not None:
            _slab_receiver(outcome, model, result, receiver, inside)
    if outcome.scenario.discrete_track.support == "slab":
        first = next(iter(outcome.results.values()))
        outcome.insertion_loss = slab_insertion_loss(outcome.scenario, first.statics.linear_stiffness)


#: Reference of the ground force per metre's levels, N/m.
GROUND_FORCE_REFERENCE = 1.0


def _slab_receiver(outcome: RunOutcome, model: str, result, receiver, inside: np.ndarray) -> None:
    """The floating slab under the receiver over the receiver's window (``inside``, a mask of the
    record): its velocity, the force per metre into the ground and that force's one-third-octave
    spectrum (dB re 1 N/m, the record from the track at rest)."""
    from railexu.post.spectra import third_octave_spectrum
    from railexu.track.slab import slab_resonance_frequency

    q, slab_velocity = receiver.ground_force_per_length[inside], receiver.slab_velocity[inside]
    slab = outcome.scenario.discrete_track.slab
    spectrum = third_octave_spectrum(receiver.time[inside], q, GROUND_FORCE_REFERENCE, "N/m")
    outcome.ground_spectra[model] = spectrum
    result.extra.update({
        "rms_slab_velocity_m_s": float(np.sqrt(np.mean(slab_velocity**2))),
        "max_abs_slab_velocity_m_s": float(np.max(np.abs(slab_velocity))),
        "max_ground_force_per_length_N_m": float(np.max(q)),
        "rms_dynamic_ground_force_per_length_N_m": float(np.std(q)),
        "slab_resonance_frequency_Hz": slab_resonance_frequency(slab),
        "slab_and_rail_resonance_frequency_Hz": slab_resonance_frequency(
            slab, outcome.scenario.discrete_track.rail_mass_per_length),
    })


def slab_insertion_loss(scenario: Scenario, contact_stiffness: float, low_Hz: float = 4.0,
                        high_Hz: float = 1000.0, per_band: int = 8) -> dict[str, Any]:
    """One-third-octave insertion loss of the scenario's floating slab against the ballasted track
    of the same rail, pads, sleepers and ballast (its ``sleeper_mass`` and ``ballast_*`` keys), dB.

    From the periodic (infinite track) solutions of :mod:`railexu.track.slab`, not from a second
    run: the force per metre into the ground under the excitation (a pad / sleeper), excited by a
    unit roughness under the leading wheel's unsprung mass on the linearised Hertz spring
    (``contact_stiffness``, N/m; each track its own contact force), and by a unit force on the rail;
    and the whole force into the ground (the classical definition). ``per_band`` log-spaced
    frequencies per band from ``low_Hz`` to ``high_Hz`` (band centres), energy-averaged.
    """
    from railexu.bands import band_centres, band_edges
    from railexu.track.slab import (band_insertion_loss, ballasted_total_ground_force, insertion_loss,
                                    slab_periodic_response)
    from railexu.vehicle import unsprung_mass

    track = scenario.discrete_track
    centres = band_centres(low_Hz, high_Hz)
    lower, upper = band_edges(centres)
    frequency = np.geomspace(lower[0], upper[-1], per_band * len(centres) + 1)
    mass = unsprung_mass(train_of(scenario).vehicles[0])
    narrow = {
        "roughness": insertion_loss(track, track.slab, frequency, unsprung_mass=mass,
                                    contact_stiffness=contact_stiffness),
        "force": insertion_loss(track, track.slab, frequency),
        # the whole force: as insertion_loss(..., total=True), with 100 sleepers each side for the
        # ballasted track's sum of forces (9e-5 dB from 400 over 3.5-1100 Hz, 16 times faster)
        "total_force": 20.0 * np.log10(
            np.abs(ballasted_total_ground_force(track, frequency, supports=100))
            / np.abs(slab_periodic_response(track, track.slab, frequency, 0.0, [0.0]).total_ground_force)),
    }
    bands = {key: band_insertion_loss(frequency, value, low_Hz, high_Hz)[1] for key, value in narrow.items()}
    return {"method": "periodic (infinite track) solutions of the floating slab and the ballasted track",
            "unsprung_mass_kg": mass, "contact_stiffness_N_m": contact_stiffness,
            "band_centre_Hz": centres, **{f"insertion_loss_{key}_dB": value for key, value in bands.items()}}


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
