"""The results folder of ``railexu run``: time histories, summary.json, figures, track fit, receiver."""
from __future__ import annotations

import os
from functools import partial
from dataclasses import asdict
from pathlib import Path
from typing import Any

from railexu.export.figures import bodies_figure, contact_force_figure, wheel_forces_figure
from railexu.export.folder import atomic_folder
from railexu.export.force_spectra import force_spectrum_figure, write_force_psd, write_force_spectrum
from railexu.export.histories import StoredRate, history_stem, history_tables, stored_rate, stored_view
from railexu.export.metadata import run_metadata, versions
from railexu.export.parallel_tables import FIGURE_WEIGHT, table_numbers, write_tables
from railexu.export.receiver import (receiver_motion_figure, receiver_motion_table, receiver_spectrum_figure,
                                     receiver_velocity_figure, receiver_velocity_table, track_receiver_table,
                                     write_ground_force_spectrum, write_insertion_loss, write_receiver_psd,
                                     write_receiver_spectrum)
from railexu.export.tables import bodies_table, write_csv, write_summary_json
from railexu.export.units import with_units
from railexu.post.run_analysis import spectra_summary

#: The HDF5 file of a run with ``[output] format = "hdf5"`` (at the top of its folder).
HDF5_NAME = "histories.h5"


class FileTasks:
    """Where a run's figures (and other files given to it) are written: at once (``queue`` None,
    the default everywhere but :func:`write_run`) or queued as tasks that :func:`write_run` shares
    among its processes with the large tables (:func:`railexu.export.parallel_tables.write_tables`)."""

    def __init__(self, queue: list | None = None):
        self.queue = queue

    def draw(self, function, *args, **kwargs) -> list[Path]:
        """``function(*args, **kwargs)`` (a figure function whose ``path`` is its last positional
        argument or the ``path`` keyword) now, or queued; the paths it writes."""
        if self.queue is None:
            return function(*args, **kwargs)
        self.queue.append((FIGURE_WEIGHT, partial(function, *args, **kwargs)))
        path = kwargs.get("path", args[-1] if args else None)
        return list(path) if isinstance(path, list) else [path]

    def write(self, function, *args, weight: int = FIGURE_WEIGHT, **kwargs) -> None:
        """``function(*args, **kwargs)``, any other file writer, now or queued with ``weight``."""
        if self.queue is None:
            function(*args, **kwargs)
        else:
            self.queue.append((weight, partial(function, *args, **kwargs)))


_AT_ONCE = FileTasks()


def summary(outcome, model: str) -> dict[str, Any]:
    """summary.json content of one contact model: metrics, track, profile, scenario, versions."""
    result = outcome.results[model]
    return with_units({
        "contact_model": model,
        **outcome.metrics(model),
        "contact_patch": contact_patch_summary(outcome.scenario, result.statics.contact_force),
        **{k: with_units(v) for k, v in track_summary(outcome.scenario, result).items()},
        **({"track_fit": with_units(outcome.fit.to_dict())} if outcome.fit is not None else {}),
        **_slab_summary(outcome, model),
        "profile": with_units([p.info for p in result.profiles] if len(result.profiles) > 1
                              else result.profiles[0].info),
        "scenario": with_units(outcome.scenario.to_dict()),
        "stored_histories": stored_histories_summary(outcome, model),
        "versions": versions(),
        "metadata": run_metadata(outcome.scenario),
        **({"spectra": spectra_summary(outcome.analysis[model])} if model in outcome.analysis else {}),
    })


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


def stored_histories_summary(outcome, model: str, rate: StoredRate | None = None) -> dict[str, Any]:
    """What the run stored of its time histories (format, rate, channels, filter) and where."""
    scenario = outcome.scenario
    rate = rate or stored_rate(outcome.results[model], scenario.output)
    return with_units({"format": scenario.output.format, "sample_rate_Hz": rate.rate_Hz,
                       "solver_rate_Hz": rate.solver_rate_Hz, "decimation_factor": rate.factor,
                       "channels": scenario.output.channels_for(scenario.support), "decimation": rate.note,
                       "metrics": "computed from the full-rate signals of the solver, whatever is stored"})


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
    return history_stem(scenario, index, wheel) + ".csv"


def large_tables(outcome, model: str, folder: Path, view) -> list:
    """The large CSV tables of one contact model's folder (path, columns, data), with ``[output]
    format = "csv"``: time_history*.csv, bodies.csv (vehicle bodies) and receiver_velocity.csv (a
    receiver); none in HDF5 format."""
    scenario = outcome.scenario
    if scenario.output.format != "csv":
        return []
    tables = history_tables(view, scenario, folder)
    if outcome.results[model].bodies:
        tables.append(bodies_table(folder / "bodies.csv", view))
    if model in outcome.receiver:
        table = track_receiver_table if scenario.discrete_track is not None else receiver_velocity_table
        tables.append(table(outcome.receiver[model], folder / "receiver_velocity.csv"))
    return tables


def write_model_folder(outcome, model: str, folder: Path, view=None, *, tables_apart: bool = False,
                       tasks: FileTasks = _AT_ONCE) -> list[Path]:
    """One contact model's files: summary.json, contact_force.png, with ``[output] format = "csv"``
    time_history.csv (+ one per further wheel), and with a receiver receiver_spectrum.csv/.png
    (and receiver_velocity.csv in CSV format). ``view``: the result at the stored rate
    (:func:`railexu.export.histories.stored_view`; made here when not given): the stored histories
    and the figures come from it, summary.json from the full-rate result. ``tables_apart``: the
    :func:`large_tables` are written by the caller (their paths are still returned); ``tasks``:
    where the figures are drawn (:class:`FileTasks`; default at once)."""
    result = outcome.results[model]
    draw = outcome.scenario.output.figures
    rate = stored_rate(result, outcome.scenario.output)
    view = view if view is not None else stored_view(result, rate, drawn_or_stored(outcome.scenario))
    folder.mkdir(parents=True, exist_ok=True)
    tables = large_tables(outcome, model, folder, view)
    paths = [table[0] for table in tables]
    if not tables_apart:
        for table in tables:
            write_csv(*table)
    if result.bodies and draw:
        paths += tasks.draw(bodies_figure, view, folder / "bodies.png")
    paths.append(write_summary_json(folder / "summary.json", summary(outcome, model)))
    analysis = outcome.analysis.get(model)
    settling = analysis.settling.time_s if analysis is not None else None
    if draw:
        paths += tasks.draw(contact_force_figure, {model: view}, folder / "contact_force.png", settling_s=settling)
        if len(result.wheels) > 1:
            paths += tasks.draw(wheel_forces_figure, view, folder / "contact_force_wheels.png")
    if analysis is not None:
        paths += _analysis_files(analysis, model, folder, draw, tasks)
    if model in outcome.ground_spectra:
        paths.append(write_ground_force_spectrum(outcome.ground_spectra[model], folder / "ground_force_spectrum.csv"))
    if outcome.insertion_loss is not None:
        paths.append(write_insertion_loss(outcome.insertion_loss, folder / "insertion_loss.csv"))
    return paths


def stored_views(outcome) -> dict[str, Any]:
    """Per contact model, the result at the stored rate (:func:`railexu.export.histories.stored_view`):
    the stored ``[output] channels`` and the contact force (drawn), nothing else."""
    output, channels = outcome.scenario.output, drawn_or_stored(outcome.scenario)
    return {model: stored_view(result, stored_rate(result, output), channels)
            for model, result in outcome.results.items()}


def drawn_or_stored(scenario) -> list[str]:
    """The wheel channels a run's files need at the stored rate: the ``[output] channels`` and the
    contact force (its figures)."""
    return [*scenario.output.channels_for(scenario.support), "contact_force"]


def write_hdf5(outcome, views: dict[str, Any], path: Path) -> Path:
    """``histories.h5`` of the run (:mod:`railexu.export.hdf5`): every model, wheel and channel at
    the stored rate, the receiver velocities, and the run's metadata as file attributes."""
    from railexu.export.hdf5 import write_histories_hdf5
    from railexu.post.rounding import json_ready

    first = next(iter(outcome.results.values()))
    rate = stored_rate(first, outcome.scenario.output)
    meta = run_metadata(outcome.scenario)
    attributes = {"railexu_version": versions()["railexu"], "created_utc": meta["time_utc"],
                  "sample_rate_Hz": rate.rate_Hz, "solver_rate_Hz": rate.solver_rate_Hz,
                  "decimation_factor": rate.factor, "decimation": rate.note,
                  "command": meta["command_line"], "scenario_sha256": meta["scenario_sha256"] or "",
                  "versions": versions(), "scenario": json_ready(outcome.scenario.to_dict())}
    return write_histories_hdf5(path, outcome.scenario, views, outcome.receiver, attributes)


def _analysis_files(analysis, model: str, folder: Path, draw: bool = True,
                    tasks: FileTasks = _AT_ONCE) -> list[Path]:
    """The spectra (contact force per wheel; with a receiver, its velocity and acceleration) as
    CSV and (with ``draw``) figures, and the receiver's motion with its running RMS values."""
    from railexu.defaults import defaults

    top = defaults["analysis.spectrum_max_frequency"]
    paths = [write_force_spectrum(analysis.forces, folder / "contact_force_spectrum.csv"),
             write_force_psd(analysis.forces, folder / "contact_force_psd.csv", top)]
    if draw:
        paths += tasks.draw(force_spectrum_figure, analysis.forces, model, folder / "contact_force_spectrum.png")
    receiver = analysis.receiver
    if receiver is not None:
        velocity, acceleration = receiver.spectra["velocity"], receiver.spectra["acceleration"]
        paths.append(write_receiver_spectrum((velocity.centre_Hz, velocity.level_dB),
                                             folder / "receiver_spectrum.csv", acceleration.level_dB))
        paths.append(write_receiver_psd(receiver, folder / "receiver_psd.csv", top))
        motion = receiver_motion_table(receiver, folder / "receiver_motion.csv")  # full rate: a large table
        tasks.write(write_csv, *motion, weight=table_numbers(motion))
        paths.append(motion[0])
        if not draw:
            return paths
        paths += tasks.draw(receiver_spectrum_figure, {model: receiver.spectra}, folder / "receiver_spectrum.png")
        paths += tasks.draw(receiver_motion_figure, receiver, analysis.passage, analysis.settling.time_s, model,
                              folder / "receiver_motion.png")
    return paths


def _settling(outcome) -> float:
    """The settling time of the run, s (the same for every contact model)."""
    return next(iter(outcome.analysis.values())).settling.time_s if outcome.analysis else 0.0


def _passage(outcome):
    """The passage window of the run (the same for every contact model), or None."""
    return next((a.passage for a in outcome.analysis.values() if a.passage is not None), None)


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
        views = stored_views(outcome)
        models = list(outcome.results)
        folders = {m: work if len(models) == 1 else work / m for m in models}
        tables = []
        for model in models:
            folders[model].mkdir(parents=True, exist_ok=True)
            tables += large_tables(outcome, model, folders[model], views[model])
        tasks: list = []
        if outcome.scenario.output.format == "hdf5":  # one file: one task, weighed as a tenth of its numbers as text
            numbers = sum(v.time.size * (len(v.wheels) * 8 + len(v.bodies)) for v in views.values())
            tasks.append((numbers // 10, partial(write_hdf5, outcome, views, work / HDF5_NAME)))
        # the large tables, the HDF5 file and the figures shared by worker processes (a train's),
        # while this one first writes the small files
        _write_the_rest(outcome, work, views, folders, FileTasks(tasks))
        write_tables(tables, tasks=tasks)
    return Path(os.path.abspath(out_dir))


def _write_the_rest(outcome, work: Path, views: dict[str, Any], folders: dict[str, Path],
                    tasks: FileTasks = _AT_ONCE) -> None:
    """Everything of :func:`write_run` but the large tables and the HDF5 file: summaries, spectra,
    track fit, and the figures (drawn where ``tasks`` says)."""
    models = list(outcome.results)
    draw = outcome.scenario.output.figures
    for model in models:
        write_model_folder(outcome, model, folders[model], views[model], tables_apart=True, tasks=tasks)
    if len(models) == 1:
        if outcome.receiver and draw:
            tasks.draw(receiver_velocity_figure, outcome.receiver, work / "receiver_velocity.png",
                         passage=_passage(outcome), settling_s=_settling(outcome))
    else:
        if draw:
            tasks.draw(contact_force_figure, views, work / "contact_force.png", settling_s=_settling(outcome))
        if outcome.receiver and draw:
            tasks.draw(receiver_velocity_figure, outcome.receiver, work / "receiver_velocity.png",
                         passage=_passage(outcome), settling_s=_settling(outcome))
            tasks.draw(receiver_spectrum_figure, {m: a.receiver.spectra for m, a in outcome.analysis.items()},
                         work / "receiver_spectrum.png")
        write_summary_json(work / "summary.json", {"contact_models": models,
                                                   **{m: with_units(outcome.metrics(m)) for m in models},
                                                   "versions": versions(),
                                                   "metadata": run_metadata(outcome.scenario)})
    if outcome.fit is not None:
        from railexu.export.track import write_track_outputs

        # receptance.csv/.png and track_fit.json: its receptance sweep and figure are most of it
        tasks.write(write_track_outputs, outcome.fit, outcome.scenario.continuous_track, work, kernel=outcome.kernel,
                      weight=3 * FIGURE_WEIGHT)
