"""The analysis of a run: the settling time every metric excludes, the receiver's passage window,
and the measures over them (:mod:`railexu.post.measures`), wired into a run's results.

Settling time (``[analysis] settling_time_s``)
---------------------------------------------
A run starts from the static equilibrium. Given in seconds, the settling time is used as given
(0 included: it is then stated, not silent). ``"auto"`` (the default) is, in this order:

1. **At rest until the irregularity arrives: 0 s.** When every irregularity of every wheel is a
   discrete event (wheel flats; no harmonic, random, corrugation, sampled or measured component)
   and it is still below the settling tolerance (1 %) of its peak at the first sample, the wheel
   has rolled on a smooth surface before: the state at rest *is* the steady state, the run has no
   start-up transient, and the first impact belongs to the result (``flat_speed_base.toml``'s
   flat comes 1.8 ms after the start).
2. **The modal rule** (:func:`railexu.post.settling.default_settling_time`): a stationary
   irregularity switched on at t = 0 starts every mode ringing; the free response of the
   slowest-decaying oscillatory mode of the wheel linearised on its 2-DOF track must fall to
   ``defaults["analysis.settling_tolerance"]`` (1 %) of its initial amplitude, and at least
   ``defaults["analysis.settling_periods"]`` (3) passing periods of a harmonic profile must go by.
   On ``harmonic.toml``: the 46.8 Hz mode at 10.9 % damping, 144 ms. A ``[train]``'s wheels are
   taken one by one as the paper's wheel (its vehicle's unsprung mass and primary suspension to a
   fixed sprung mass, its own static load); the car body and bogie modes (1-12 Hz) are not counted:
   the contact force feels them through the soft primary suspension only. Give ``settling_time_s``
   for metrics of the body motions.
3. **At most ``defaults["analysis.max_settling_fraction"]`` (3/4) of the run.** A rule longer than
   that (``harmonic.toml`` run for 50 ms, say) is cut there, so a quarter of the run is still
   analysed, and the run warns (terminal and ``settling_warning`` in summary.json) with the part
   of the transient left at the cut, ``exp(-zeta*omega_n*t)`` of the slowest mode, and the duration
   that would give the full rule.

The receiver's passage window (:func:`railexu.post.windows.passage_window`, distances from
``[analysis]``) is clipped to the settled run; a run that does not cover it warns.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from types import SimpleNamespace
from typing import Any

import numpy as np

from railexu.defaults import defaults
from railexu.post.measures import ForceMeasures, ReceiverMeasures, force_measures, receiver_measures
from railexu.post.rounding import json_ready
from railexu.post.settling import default_settling_time, wheel_track_matrices
from railexu.post.windows import PassageWindow, mode_decay, passage_window, settling_time

#: Profile component kinds that are discrete events (a run may start at rest ahead of them).
EVENT_KINDS = frozenset({"flat"})


@dataclass
class Settling:
    """The settling time of a run and how it was found.

    Attributes
    ----------
    time_s : float
        Time excluded from the start of every metric, s.
    how : str
        ``"given"`` (``[analysis] settling_time_s``), ``"at rest"`` (rule 1), ``"modal rule"``
        (rule 2) or ``"modal rule, capped"`` (rule 3).
    reason : str
        One line saying why, for the terminal.
    rule : dict
        The modes and numbers behind it (``natural_frequency_Hz``, ``damping_ratio``, ...).
    warning : str or None
        Set when the rule was capped.
    """

    time_s: float
    how: str
    reason: str
    rule: dict[str, Any] = field(default_factory=dict)
    warning: str | None = None

    def to_dict(self) -> dict[str, Any]:
        """For summary.json."""
        rule = {k: v for k, v in self.rule.items() if k != "settling_time_s"}  # the rule's: rule_settling_time_s
        return {"settling_time_s": self.time_s, "how": self.how, "reason": self.reason, **rule,
                **({"warning": self.warning} if self.warning else {})}


def _profiles(scenario) -> list:
    """Every :class:`railexu.scenario.Profile` the scenario's wheels run on."""
    profiles = [scenario.profile]
    if scenario.bogie.profiles:
        profiles += list(scenario.bogie.profiles)
    if scenario.train is not None:
        profiles += [w.profile for w in scenario.train.wheel]
    return profiles


def irregularity_kinds(scenario) -> set[str]:
    """The ``kind`` of every profile component of the scenario (``set()``: perfectly smooth)."""
    return {c.kind for p in _profiles(scenario) for c in p.components}


def at_rest_until_irregularity(scenario, result) -> bool:
    """Rule 1: only discrete events (flats) and none of them under a wheel at the first sample
    (above ``defaults["analysis.settling_tolerance"]`` of the largest irregularity)."""
    if not irregularity_kinds(scenario) <= EVENT_KINDS:
        return False
    eps = np.array([w.irregularity for w in result.wheels])
    peak = float(np.max(np.abs(eps))) if eps.size else 0.0
    return peak == 0.0 or float(np.max(np.abs(eps[:, 0]))) <= defaults["analysis.settling_tolerance"] * peak


def _train_modes(scenario, result, track) -> tuple[np.ndarray, np.ndarray]:
    """Modes of each wheel of a ``[train]`` as the paper's wheel on its 2-DOF track (rule 2)."""
    from railexu.hertz import linear_stiffness, static_deflection
    from railexu.scenario import train_of

    vehicles = train_of(scenario).vehicles
    frequencies, ratios = [], []
    for wheel in result.wheels:
        index = int(wheel.label.split()[1]) - 1 if wheel.label.startswith("vehicle ") else 0
        vehicle = vehicles[index]
        wheelset = getattr(vehicle, "wheelset", vehicle)
        stand_in = SimpleNamespace(unsprung_mass=wheelset.unsprung_mass, primary_stiffness=vehicle.primary.stiffness,
                                   primary_damping=vehicle.primary.damping)
        k_h = linear_stiffness(scenario.contact.hertz_constant,
                               static_deflection(wheel.static_force, scenario.contact.hertz_constant))
        slab = getattr(scenario, "slab", None)
        f, z = mode_decay(*wheel_track_matrices(stand_in, track, k_h, scenario.support,
                                                slab.damping if slab is not None and scenario.support == "slab"
                                                else None))
        frequencies.append(f)
        ratios.append(z)
    return np.concatenate(frequencies), np.concatenate(ratios)


def _rule_track(scenario, result):
    """The 2-DOF track of the settling rule: the run's own, or on a discrete track the 2-DOF fit of
    its continuous equivalent with the same viscous dampers (the wheel-track modes of the smeared
    support: the discrete track's lowest modes are those of its support, not of its sleeper spacing)."""
    if scenario.discrete_track is None:
        return result.track
    from railexu.track import fit_two_dof

    return fit_two_dof(scenario.discrete_track.continuous_equivalent(viscous=True)).track


def _passing_period_s(scenario) -> float | None:
    """Longest ``wavelength/speed`` of the harmonic components, s (None: none)."""
    wavelengths = [c.wavelength for p in _profiles(scenario) for c in p.components if c.kind == "harmonic"]
    return max(wavelengths) / scenario.speed if wavelengths and scenario.speed > 0.0 else None


def _slowest_decay_rate(frequency_Hz: np.ndarray, damping_ratio: np.ndarray) -> float:
    """``min(zeta*omega_n)`` over the oscillatory modes, 1/s (inf when there is none)."""
    ringing = np.asarray(damping_ratio) < 1.0
    if not np.any(ringing):
        return math.inf
    return float(np.min(np.asarray(damping_ratio)[ringing] * 2.0 * math.pi * np.asarray(frequency_Hz)[ringing]))


def resolve_settling(scenario, result) -> Settling:
    """The settling time of ``result`` (a :class:`railexu.simulation.Result` of ``scenario``); see
    the module docstring for the rule."""
    analysis = scenario.analysis
    duration = float(result.time[-1] - result.time[0])
    if not analysis.automatic_settling:
        return Settling(float(analysis.settling_time_s), "given",
                        f"[analysis] settling_time_s = {analysis.settling_time_s:g} s")
    if at_rest_until_irregularity(scenario, result):
        return Settling(0.0, "at rest", "the run is at rest until a flat reaches a wheel: no start-up transient",
                        {"irregularity_kinds": sorted(irregularity_kinds(scenario))})
    if scenario.train is None:
        time, rule = default_settling_time(scenario, _rule_track(scenario, result))
        frequency, zeta = rule["natural_frequency_Hz"], rule["damping_ratio"]
    else:
        frequency, zeta = _train_modes(scenario, result, _rule_track(scenario, result))
        period = _passing_period_s(scenario)
        time = settling_time(frequency, zeta, excitation_period_s=period)
        rule = {"rule": "slowest linearised wheel-track mode of any wheel (the paper's wheel with its "
                        "vehicle's unsprung mass and primary suspension) decays to the tolerance, at least "
                        f"{defaults['analysis.settling_periods']} profile passing periods",
                "natural_frequency_Hz": frequency, "damping_ratio": zeta, "excitation_period_s": period,
                "tolerance": defaults["analysis.settling_tolerance"], "settling_time_s": time}
    rate = _slowest_decay_rate(frequency, zeta)
    ringing = np.asarray(zeta) < 1.0
    slowest = int(np.argmin(np.where(ringing, np.asarray(zeta) * np.asarray(frequency), np.inf))) \
        if np.any(ringing) else None
    mode = (f"the {frequency[slowest]:.1f} Hz mode at {100 * zeta[slowest]:.1f} % damping"
            if slowest is not None else "no oscillatory mode")
    rule = {**rule, "rule_settling_time_s": time}
    cap = defaults["analysis.max_settling_fraction"] * duration
    tolerance = 100 * defaults["analysis.settling_tolerance"]
    if time <= cap:
        return Settling(time, "modal rule", f"{mode} decays to {tolerance:g} % in {time * 1e3:.4g} ms", rule)
    left = math.exp(-rate * cap) if math.isfinite(rate) else 0.0
    warning = (f"warning: the settling rule asks for {time * 1e3:.4g} ms ({mode} decays to {tolerance:g} %), "
               f"more than {defaults['analysis.max_settling_fraction']:g} of the {duration * 1e3:.4g} ms run: "
               f"metrics start at {cap * 1e3:.4g} ms, where {100 * left:.2g} % of the start-up transient is "
               f"left; run [solver] duration >= {time / defaults['analysis.max_settling_fraction']:.4g} s for "
               "the full rule, or give [analysis] settling_time_s")
    return Settling(cap, "modal rule, capped", f"{mode}; capped at "
                    f"{defaults['analysis.max_settling_fraction']:g} of the run",
                    {**rule, "transient_left_at_cap": left}, warning)


@dataclass
class RunAnalysis:
    """The analysis of one contact model's run.

    Attributes
    ----------
    settling : Settling
    forces : ForceMeasures
        Per wheel over the settled run.
    receiver : ReceiverMeasures or None
        Over the passage window clipped to the settled run (with a ``[receiver]``).
    passage : PassageWindow or None
        The passage window asked for.
    warnings : list of str
        Settling cap and window coverage (printed and in summary.json).
    notes : list of str
        What a measure could not give (a run shorter than the 1 s running RMS), in summary.json.
    """

    settling: Settling
    forces: ForceMeasures
    receiver: ReceiverMeasures | None = None
    passage: PassageWindow | None = None
    warnings: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)


def analyse_run(scenario, result, receiver_velocity=None, kernel=None) -> RunAnalysis:
    """Settling, force measures and (with ``receiver_velocity``) receiver measures of one run.

    Parameters
    ----------
    scenario : railexu.scenario.Scenario
    result : railexu.simulation.Result
    receiver_velocity : railexu.post.convolution.ReceiverVelocity, optional
    kernel : railexu.track.kernel.CrossImpulseResponse, optional
        The track's kernel: the receiver bands stop at 0.8 of its maximum frequency.
    """
    settling = resolve_settling(scenario, result)
    labels = [w.label or f"wheel {i + 1}" for i, w in enumerate(result.wheels)]
    forces = np.array([w.contact_force for w in result.wheels])
    top = defaults["analysis.spectrum_max_frequency"]
    measures = force_measures(result.time, forces, settling.time_s, labels=labels, max_frequency_Hz=top)
    analysis = RunAnalysis(settling=settling, forces=measures)
    if settling.warning:
        analysis.warnings.append(settling.warning)
    if receiver_velocity is None:
        return analysis
    high = 0.8 * kernel.info["max_frequency_Hz"] if kernel is not None else top
    axles = np.array([w.position[0] for w in result.wheels])
    passage = passage_window(axles, scenario.speed, receiver_velocity.receiver_position,
                             scenario.analysis.passage_distance_before_m,
                             scenario.analysis.passage_distance_after_m)
    t = receiver_velocity.time
    settled_start = t[0] + settling.time_s
    window = passage
    if passage.end_s <= settled_start or passage.start_s >= t[-1]:
        analysis.warnings.append(
            f"warning: the passage window {passage.start_s:.4g} .. {passage.end_s:.4g} s lies outside the settled "
            f"run {settled_start:.4g} .. {t[-1]:.4g} s: receiver metrics cover the settled run instead; "
            "lengthen [solver] duration or move [receiver] position")
        window = None
    analysis.passage = passage
    analysis.receiver = receiver_measures(t, receiver_velocity.velocity, settling.time_s, window,
                                          max_frequency_Hz=high)
    if analysis.receiver.analysed.warning:
        analysis.warnings.append("warning: " + analysis.receiver.analysed.warning)
    analysis.notes += [w for w in analysis.receiver.warnings if w != analysis.receiver.analysed.warning]
    return analysis


def force_metrics(result, analysis: RunAnalysis) -> dict[str, Any]:
    """The run's force numbers (and on the slab the energy sent to the ground) over the settled
    run, under the keys of :meth:`railexu.simulation.Result.metrics` (which cover the whole run),
    and their window."""
    window = analysis.forces.analysed
    inside = (result.time >= window.window.start_s) & (result.time <= window.window.end_s)
    forces = window.values
    f0 = result.statics.contact_force
    lost = forces < 0.0 if result.contact_model == "linear" else forces <= 0.0
    lost_key = "time_in_tension_s" if result.contact_model == "linear" else "time_out_of_contact_s"
    numbers: dict[str, Any] = {
        "max_contact_force_N": float(forces.max()),
        "min_contact_force_N": float(forces.min()),
        lost_key: float(lost.sum(axis=1).max() * result.step),
        "rms_dynamic_force_N": float(np.sqrt(np.mean((forces[0] - f0) ** 2))),
        "metrics_window": {"start_s": window.window.start_s, "end_s": window.window.end_s,
                           "settling_time_s": analysis.settling.time_s, "samples": int(inside.sum())},
    }
    power = result.wheels[0].slab_power
    if power is not None:  # the energy the slab damper sends to the ground, trapezoidal rule
        t, p = result.time[inside], power[inside]
        energy = float(np.sum(0.5 * (p[1:] + p[:-1]) * np.diff(t)))
        numbers["slab_energy_J"] = energy
        numbers["slab_mean_power_W"] = energy / float(t[-1] - t[0])
    if len(result.wheels) > 1:
        worst = int(np.argmax(forces.max(axis=1)))
        numbers["max_contact_force_wheel"] = result.wheels[worst].label
        numbers["wheels"] = [{"wheel": w.label, "position_at_start_m": float(w.position[0]),
                              "static_contact_force_N": w.static_force,
                              "max_contact_force_N": float(f.max()), "min_contact_force_N": float(f.min()),
                              lost_key: float(off.sum() * result.step),
                              "rms_dynamic_force_N": float(np.sqrt(np.mean((f - w.static_force) ** 2)))}
                             for w, f, off in zip(result.wheels, forces, lost)]
    return numbers


def receiver_metrics(analysis: RunAnalysis, receiver_position_m: float) -> dict[str, Any]:
    """The receiver's headline numbers over its window (keys as before: RMS, peak, level) and the window."""
    r = analysis.receiver
    rms = r.numbers["rms_velocity"].value
    return {"receiver_position_m": receiver_position_m,
            "rms_receiver_velocity_m_s": rms,
            "max_abs_receiver_velocity_m_s": r.numbers["max_abs_velocity"].value,
            "receiver_velocity_level_dB": r.numbers["velocity_equivalent_level"].value,
            "receiver_window": r.analysed.to_dict()}


def analysis_summary(analysis: RunAnalysis) -> dict[str, Any]:
    """summary.json's ``analysis``: settling, windows, every measure (units in keys), warnings;
    the spectra are in :func:`spectra_summary`."""
    out: dict[str, Any] = {"settling": json_ready(analysis.settling.to_dict()),
                           "contact_force": analysis.forces.summary()}
    if analysis.receiver is not None:
        out["receiver"] = {**analysis.receiver.summary(),
                           "passage_window": json_ready(analysis.passage.to_dict())}
    if analysis.warnings:
        out["warnings"] = list(analysis.warnings)
    if analysis.notes:
        out["notes"] = list(analysis.notes)
    return out


def _psd_lines(psd, top_Hz: float) -> tuple[np.ndarray, np.ndarray]:
    keep = psd.frequency_Hz <= top_Hz
    return psd.frequency_Hz[keep], psd.psd[..., keep]


def spectra_summary(analysis: RunAnalysis) -> dict[str, Any]:
    """summary.json's ``spectra``: one-third-octave levels and Welch PSDs (lines up to
    ``defaults["analysis.spectrum_max_frequency"]``) of the contact force per wheel and of the
    receiver velocity and acceleration, each with its window, reference and unit."""
    top = defaults["analysis.spectrum_max_frequency"]
    f = analysis.forces
    frequency, psd = _psd_lines(f.psd, top)
    out: dict[str, Any] = {"contact_force": {
        "third_octave": [{"wheel": label, **s.to_dict()} for label, s in zip(f.labels, f.spectra)],
        "psd": {"frequency_Hz": frequency, "unit": "N^2/Hz", "segment_duration_s": f.psd.segment_duration_s,
                "segments": f.psd.segments,
                "wheels": [{"wheel": label, "psd_N2_Hz": row} for label, row in zip(f.labels, psd)]}}}
    if analysis.receiver is not None:
        r = analysis.receiver
        receiver: dict[str, Any] = {"third_octave": {k: s.to_dict() for k, s in r.spectra.items()}, "psd": {}}
        for name, p in r.psd.items():
            frequency, psd = _psd_lines(p, top)
            receiver["psd"][name] = {"frequency_Hz": frequency, "psd": psd, "unit": f"({p.unit})^2/Hz",
                                     "segment_duration_s": p.segment_duration_s, "segments": p.segments,
                                     "start_s": r.analysed.window.start_s, "end_s": r.analysed.window.end_s}
        out["receiver"] = receiver
    return json_ready(out)



def window_lines(analysis: RunAnalysis) -> list[str]:
    """What the terminal says about the windows: the settling time and why, the force metrics'
    window, the receiver's passage window and the part of it covered."""
    s, f = analysis.settling, analysis.forces.analysed.window
    lines = [f"settling {s.time_s * 1e3:.4g} ms excluded ({s.reason}); contact force metrics cover "
             f"{f.start_s:.4g} .. {f.end_s:.4g} s"]
    if analysis.receiver is not None:
        p, r = analysis.passage, analysis.receiver.analysed.window
        lines.append(f"receiver at {p.receiver_position_m:g} m: passage window {p.start_s:.4g} .. {p.end_s:.4g} s "
                     f"(leading axle {p.distance_m:g} m before, last axle {p.distance_after_m:g} m past); "
                     f"receiver metrics cover {r.start_s:.4g} .. {r.end_s:.4g} s")
    return lines
