"""The results folder of ``railexu run``: time histories, summary.json, figures, track fit, receiver."""
from __future__ import annotations

import os
from dataclasses import asdict
from pathlib import Path
from typing import Any

import exudyn as exu

import railexu
from railexu.export.figures import bodies_figure, contact_force_figure, wheel_forces_figure
from railexu.export.folder import atomic_folder
from railexu.export.receiver import (receiver_spectrum_figure, receiver_velocity_figure, write_ground_force_spectrum,
                                     write_insertion_loss, write_receiver_spectrum, write_receiver_velocity,
                                     write_track_receiver)
from railexu.export.tables import write_bodies, write_json, write_time_history


def versions() -> dict[str, str]:
    """railexu and exudyn versions, for every summary."""
    return {"railexu": railexu.__version__, "exudyn": exu.config.Version()}


def summary(outcome, model: str) -> dict[str, Any]:
    """summary.json content of one contact model: metrics, track, profile, scenario, versions."""
    result = outcome.results[model]
    return {
        "contact_model": model,
        **outcome.metrics(model),
        "contact_patch": contact_patch_summary(outcome.scenario, result.statics.contact_force),
        **track_summary(outcome.scenario, result),
        **({"track_fit": outcome.fit.to_dict()} if outcome.fit is not None else {}),
        **_slab_summary(outcome, model),
        "profile": ([p.info for p in result.profiles] if len(result.profiles) > 1
                    else result.profiles[0].info),
        "scenario": outcome.scenario.to_dict(),
        "versions": versions(),
    }


def _slab_summary(outcome, model: str) -> dict[str, Any]:
    """A floating slab track: the ground force's one-third-octave spectrum (dB re 1 N/m) and the
    insertion loss against the ballasted track."""
    out: dict[str, Any] = {}
    if model in outcome.ground_spectra:
        spectrum = outcome.ground_spectra[model]
        out["ground_force_spectrum"] = {"band_centre_Hz": spectrum.centre_Hz.tolist(),
                                        "level_dB_re_1_N_m": spectrum.level_dB.tolist(),
                                        "start_s": spectrum.start_s, "end_s": spectrum.end_s}
    if outcome.insertion_loss is not None:
        out["insertion_loss"] = {k: (v.tolist() if hasattr(v, "tolist") else v)
                                 for k, v in outcome.insertion_loss.items()}
    return out


def track_summary(scenario, result) -> dict[str, Any]:
    """The track the wheels ran on: ``track_two_dof`` (given or fitted), or ``track_discrete`` (the
    discrete track as placed and sized, its length, and its pinned-pinned frequency)."""
    if scenario.discrete_track is None:
        return {"track_two_dof": asdict(result.track)}
    from railexu.track.discrete import pinned_pinned_frequency

    track = scenario.discrete_track
    return {"track_discrete": {**asdict(track), "length_m": track.length,
                               "rail_end_m": track.rail_start + track.length,
                               "pinned_pinned_frequency_Hz": pinned_pinned_frequency(track),
                               "contact_coupling_used": track.coupling_for(scenario.solver.step,
                                                                           scenario.solver.scheme),
                               "sleeper_passing_frequency_Hz": scenario.speed / track.sleeper_spacing}}


def contact_patch_summary(scenario, static_force: float) -> dict[str, Any]:
    """The Hertz contact at the static load (of the leading wheel): K_H, the ellipse's semi-axes
    (a along the rolling direction, b across), the peak pressure and the approach, SI units in the
    names (:func:`railexu.wheel_rail.contact_patch`); with only K_H given, K_H and why the rest is
    not known."""
    from railexu.wheel_rail import contact_patch

    contact = scenario.contact
    radii = contact.hertz_radii(scenario.wheel_radius)
    if radii is None:
        return {"hertz_constant_N_m1_5": contact.hertz_constant, "static_contact_force_N": static_force,
                "note": "[contact] hertz_constant is given without the geometry: no ellipse"}
    patch = contact_patch(static_force, **radii, young_modulus=contact.young_modulus,
                          poisson_ratio=contact.poisson_ratio)
    return {"static_contact_force_N": static_force, "hertz_constant_N_m1_5": patch.hertz_constant,
            "rolling_semi_axis_m": patch.rolling_semi_axis_m, "transverse_semi_axis_m": patch.transverse_semi_axis_m,
            "area_m2": patch.area_m2, "peak_pressure_Pa": patch.peak_pressure_pa, "approach_m": patch.approach_m,
            **{f"{k}_m": v for k, v in radii.items()}}


def time_history_name(scenario, index: int, wheel) -> str:
    """The time-history file of wheel ``index``: ``time_history.csv``, ``time_history_wheel2.csv``,
    ... in the paper's case; ``time_history_vehicle1_axle2.csv`` (its label) for a ``[train]``."""
    if scenario.train is not None:
        return "time_history_" + wheel.label.replace("vehicle ", "vehicle").replace(" axle ", "_axle") + ".csv"
    return "time_history.csv" if index == 0 else f"time_history_wheel{index + 1}.csv"


def write_model_folder(outcome, model: str, folder: Path) -> list[Path]:
    """One contact model's files: time_history.csv (+ one per further wheel), summary.json,
    contact_force.png, and with a receiver receiver_velocity.csv and receiver_spectrum.csv/.png."""
    result = outcome.results[model]
    folder.mkdir(parents=True, exist_ok=True)
    paths = [write_time_history(folder / time_history_name(outcome.scenario, i, wheel), result.time, wheel)
             for i, wheel in enumerate(result.wheels)]
    if result.bodies:
        paths.append(write_bodies(folder / "bodies.csv", result))
        paths += bodies_figure(result, folder / "bodies.png")
    paths.append(write_json(folder / "summary.json", summary(outcome, model)))
    paths += contact_force_figure({model: result}, folder / "contact_force.png")
    if len(result.wheels) > 1:
        paths += wheel_forces_figure(result, folder / "contact_force_wheels.png")
    if model in outcome.receiver and outcome.scenario.discrete_track is not None:
        paths.append(write_track_receiver(outcome.receiver[model], folder / "receiver_velocity.csv"))
    elif model in outcome.receiver:
        paths.append(write_receiver_velocity(outcome.receiver[model], folder / "receiver_velocity.csv"))
    if model in outcome.ground_spectra:
        paths.append(write_ground_force_spectrum(outcome.ground_spectra[model], folder / "ground_force_spectrum.csv"))
    if outcome.insertion_loss is not None:
        paths.append(write_insertion_loss(outcome.insertion_loss, folder / "insertion_loss.csv"))
    if model in outcome.receiver:
        paths.append(write_receiver_spectrum(outcome.spectra[model], folder / "receiver_spectrum.csv"))
        paths += receiver_spectrum_figure({model: outcome.spectra[model]}, folder / "receiver_spectrum.png")
    return paths


def write_run(outcome, out_dir: str | Path, *, overwrite: bool = False) -> Path:
    """Write a :class:`railexu.runner.RunOutcome` atomically into ``out_dir``.

    ``out_dir`` must be new, or a railexu results folder replaced with ``overwrite`` (see
    :func:`railexu.export.folder.check_target`); the folder is marked as railexu's.

    One model: its files directly in ``out_dir``. Both: ``out_dir/nonlinear/`` and
    ``out_dir/linear/``, plus comparison figures (contact_force.png, receiver_velocity.png,
    receiver_spectrum.png) and ``out_dir/summary.json`` with both models' numbers. A continuous
    track adds receptance.csv, receptance.png and track_fit.json at the top.
    """
    with atomic_folder(out_dir, "run", overwrite=overwrite) as work:
        models = list(outcome.results)
        if len(models) == 1:
            write_model_folder(outcome, models[0], work)
            if outcome.receiver:
                receiver_velocity_figure(outcome.receiver, work / "receiver_velocity.png")
        else:
            for model in models:
                write_model_folder(outcome, model, work / model)
            contact_force_figure(outcome.results, work / "contact_force.png")
            if outcome.receiver:
                receiver_velocity_figure(outcome.receiver, work / "receiver_velocity.png")
                receiver_spectrum_figure(outcome.spectra, work / "receiver_spectrum.png")
            write_json(work / "summary.json", {"contact_models": models,
                                               **{m: outcome.metrics(m) for m in models},
                                               "versions": versions()})
        if outcome.fit is not None:
            from railexu.export.track import write_track_outputs

            write_track_outputs(outcome.fit, outcome.scenario.continuous_track, work, kernel=outcome.kernel)
    return Path(os.path.abspath(out_dir))
