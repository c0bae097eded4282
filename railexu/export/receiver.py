"""Receiver outputs: the rail velocity, displacement and acceleration, running RMS, spectra, figures."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from railexu.bands import nominal_centre
from railexu.export.figures import (LABELS, band_levels_plot, level_floor_dB, margins_layout, plot_trace, plt,
                                    save_figure, shade_settling)
from railexu.export.tables import write_csv


def receiver_velocity_table(velocity, path: Path) -> tuple[Path, list[str], list[np.ndarray]]:
    """The table of :func:`write_receiver_velocity` (path, columns, data)."""
    shares = [f"wheel{i + 1}_m_s" for i in range(len(velocity.shares))]
    return path, ["time_s", "rail_velocity_m_s", *shares], [velocity.time, velocity.velocity, *velocity.shares]


def write_receiver_velocity(velocity, path: Path) -> Path:
    """receiver_velocity.csv: time_s, rail_velocity_m_s (upward), wheel1_m_s, wheel2_m_s, ..."""
    return write_csv(*receiver_velocity_table(velocity, path))


#: Columns of receiver_velocity.csv on a discrete track (the track's own sensors).
TRACK_RECEIVER_COLUMNS = ["time_s", "rail_velocity_m_s", "rail_displacement_m", "rail_acceleration_m_s2",
                          "sleeper_velocity_m_s", "sleeper_displacement_m"]


#: Columns of receiver_velocity.csv on a floating slab track: the slab under the receiver instead of
#: a sleeper, and the force per metre the bearing puts into the ground there (downward positive).
SLAB_RECEIVER_COLUMNS = ["time_s", "rail_velocity_m_s", "rail_displacement_m", "rail_acceleration_m_s2",
                         "slab_velocity_m_s", "slab_displacement_m", "ground_force_per_length_N_m"]


def track_receiver_table(receiver, path: Path) -> tuple[Path, list[str], list[np.ndarray]]:
    """The table of :func:`write_track_receiver` (path, columns, data)."""
    if receiver.ground_force_per_length is not None:
        return (path, SLAB_RECEIVER_COLUMNS,
                [receiver.time, receiver.velocity, receiver.displacement, receiver.acceleration,
                 receiver.slab_velocity, receiver.slab_displacement, receiver.ground_force_per_length])
    return (path, TRACK_RECEIVER_COLUMNS,
            [receiver.time, receiver.velocity, receiver.displacement, receiver.acceleration,
             receiver.sleeper_velocity, receiver.sleeper_displacement])


def write_track_receiver(receiver, path: Path) -> Path:
    """receiver_velocity.csv of a discrete track: the rail's velocity, displacement and acceleration at
    the receiver and the nearest sleeper's velocity and displacement (upward; displacements from
    the track at rest under its own weight), every time step, as its sensors recorded them. On a
    floating slab (:data:`SLAB_RECEIVER_COLUMNS`): the slab under the receiver and the ground force per metre."""
    return write_csv(*track_receiver_table(receiver, path))


def write_receiver_spectrum(spectrum: tuple[np.ndarray, np.ndarray], path: Path,
                            acceleration_dB: np.ndarray | None = None) -> Path:
    """receiver_spectrum.csv: band_centre_Hz (exact), nominal_centre_Hz, level_dB_re_1e-9_m_s
    (velocity) and, when given, acceleration_level_dB_re_1e-6_m_s2 (same bands)."""
    centres, levels = spectrum
    columns = ["band_centre_Hz", "nominal_centre_Hz", "level_dB_re_1e-9_m_s"]
    data = [centres, [nominal_centre(c) for c in centres], levels]
    if acceleration_dB is not None:
        columns.append("acceleration_level_dB_re_1e-6_m_s2")
        data.append(acceleration_dB)
    return write_csv(path, columns, data)


def write_receiver_motion(measures, path: Path) -> Path:
    """receiver_motion.csv over the settled run: time_s, displacement_m (from the first sample),
    velocity_m_s, acceleration_m_s2 and the running RMS values (1 s linear, 0.125 s exponential
    'fast') of velocity and acceleration (``nan`` before a whole 1 s has passed)."""
    return write_csv(*receiver_motion_table(measures, path))


def receiver_motion_table(measures, path: Path) -> tuple[Path, list[str], list[np.ndarray]]:
    """(path, columns, data) of :func:`write_receiver_motion`, for a writer of many tables
    (:func:`railexu.export.parallel_tables.write_tables`)."""
    settled = measures.settled
    columns = ["time_s", "displacement_m", "velocity_m_s", "acceleration_m_s2"]
    data = [settled.time_s, *settled.values]
    for key, unit in (("velocity", "m_s"), ("acceleration", "m_s2")):
        for label in ("linear", "fast"):
            series = measures.running[f"{key}_{label}"]
            tag = f"{series.time_constant_s:g}s" if series.time_constant_s >= 1 else f"{series.time_constant_s * 1e3:g}ms"
            columns.append(f"running_rms_{key}_{tag}_{label}_{unit}")
            data.append(series.rms)
    return path, columns, data


def write_receiver_psd(measures, path: Path, max_frequency_Hz: float) -> Path:
    """receiver_psd.csv: frequency_Hz, velocity_psd_m2_s2_Hz, acceleration_psd_m2_s4_Hz (Welch,
    over the receiver's window, lines up to ``max_frequency_Hz``)."""
    velocity, acceleration = measures.psd["velocity"], measures.psd["acceleration"]
    keep = velocity.frequency_Hz <= max_frequency_Hz
    return write_csv(path, ["frequency_Hz", "velocity_psd_m2_s2_Hz", "acceleration_psd_m2_s4_Hz"],
                     [velocity.frequency_Hz[keep], velocity.psd[keep], acceleration.psd[keep]])


def _mark_passage(ax, passage, first: bool) -> None:
    """Shade the passage window and draw a line where each axle passes the receiver."""
    if passage is None:
        return
    ax.axvspan(passage.start_s, passage.end_s, color="tab:green", alpha=0.07, lw=0,
               label="passage window" if first else None)
    for i, t in enumerate(passage.axle_pass_times_s):
        ax.axvline(t, color="tab:red", lw=0.6, ls=":", label="axle passes" if first and i == 0 else None)


def receiver_velocity_figure(velocities: dict, path: Path | list[Path], passage=None,
                             title: str | None = None, settling_s: float = 0.0) -> list[Path]:
    """Rail velocity at the receiver, one panel per contact model side by side (the paper's Fig. 2),
    with the passage window shaded and each axle's passage marked when ``passage`` is given, and
    the settling time (excluded from the metrics) greyed."""
    fig, axes = plt.subplots(1, len(velocities), figsize=(5.0 * len(velocities), 3.6), sharey=True,
                             squeeze=False)
    for i, (ax, (model, v)) in enumerate(zip(axes[0], velocities.items())):
        shade_settling(ax, settling_s, float(v.time[0]))
        _mark_passage(ax, passage, i == 0)
        plot_trace(ax, v.time, v.velocity * 1e3, lw=0.6)
        ax.set_title(f"{LABELS.get(model, model)}, receiver at {v.receiver_position:g} m", fontsize=10, y=1.0)
        ax.set_xlabel("time (s)")
        ax.set_xlim(v.time[0], v.time[-1])
        ax.grid(alpha=0.3)
    axes[0, 0].set_ylabel("vertical rail velocity (mm/s)")
    if passage is not None or settling_s > 0.0:
        axes[0, 0].legend(fontsize=7, loc="lower left")
    if title:
        fig.suptitle(title, fontsize=10)
    margins_layout(fig, top_in=0.55 if title else 0.3)
    return save_figure(fig, path, check_layout=True)


def receiver_motion_figure(measures, passage, settling_s: float, model: str, path: Path | list[Path]) -> list[Path]:
    """Displacement, velocity and acceleration at the receiver with the running RMS values of
    velocity and acceleration, the settling time shaded, the passage and the axles marked."""
    t = measures.time_s
    panels = [("displacement_m", "displacement (µm)", 1e6, None),
              ("velocity_m_s", "velocity (mm/s)", 1e3, "velocity"),
              ("acceleration_m_s2", "acceleration (m/s²)", 1.0, "acceleration")]
    fig, axes = plt.subplots(3, 1, figsize=(7.5, 7.2), sharex=True)
    for i, (ax, (key, label, scale, running)) in enumerate(zip(axes, panels)):
        shade_settling(ax, settling_s, float(t[0]))
        _mark_passage(ax, passage, i == 0)
        plot_trace(ax, t, measures.signals[key] * scale, lw=0.5, color="0.35", label=label.split(" (")[0])
        if running:
            for suffix, style in (("fast", "-"), ("linear", "--")):
                series = measures.running[f"{running}_{suffix}"]
                name = ("running RMS 0.125 s fast" if suffix == "fast"
                        else f"running RMS {series.time_constant_s:g} s")
                plot_trace(ax, series.time_s, series.rms * scale, lw=1.1, ls=style, label=name)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6, loc="upper right", ncol=2)
    axes[0].set_title(f"receiver at {passage.receiver_position_m:g} m, {LABELS.get(model, model)}"
                      if passage is not None else LABELS.get(model, model), fontsize=10, y=1.0)
    axes[-1].set_xlabel("time (s)")
    margins_layout(fig)
    return save_figure(fig, path, check_layout=True)


def receiver_spectrum_figure(spectra: dict, path: Path | list[Path]) -> list[Path]:
    """One-third-octave band levels of the receiver velocity (dB re 1e-9 m/s) and acceleration
    (dB re 1e-6 m/s²), drawn from a floor, the contact models on one axis.

    Parameters
    ----------
    spectra : dict
        Per contact model, ``{"velocity": ThirdOctaveSpectrum, "acceleration": ThirdOctaveSpectrum}``
        (:attr:`railexu.post.measures.ReceiverMeasures.spectra`).
    path : Path or list of Path
        Where to save (PNG, PDF, ...).
    """
    fig, axes = plt.subplots(1, 2, figsize=(10.0, 3.8), squeeze=False)
    for ax, (name, unit) in zip(axes[0], (("velocity", "dB re 1e-9 m/s"), ("acceleration", "dB re 1e-6 m/s²"))):
        floor = level_floor_dB([s[name].level_dB for s in spectra.values()])
        for model, s in spectra.items():
            band_levels_plot(ax, s[name].centre_Hz, s[name].level_dB, floor, label=LABELS.get(model, model))
        first = next(iter(spectra.values()))[name]
        ax.set_title(f"{name} at the receiver, {first.start_s:.3g} .. {first.end_s:.3g} s", fontsize=10, y=1.0)
        ax.set_xlabel("one-third-octave band centre frequency (Hz)")
        ax.set_ylabel(f"{name} level ({unit})")
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8)
    margins_layout(fig, gap_in=0.9)
    return save_figure(fig, path, check_layout=True)


def write_ground_force_spectrum(spectrum, path: Path) -> Path:
    """ground_force_spectrum.csv: band_centre_Hz, nominal_centre_Hz, level_dB_re_1_N_m (the force per
    metre into the ground under the receiver, one-third-octave bands)."""
    return write_csv(path, ["band_centre_Hz", "nominal_centre_Hz", "level_dB_re_1_N_m"],
                     [spectrum.centre_Hz, spectrum.nominal_Hz, spectrum.level_dB])


#: Columns of insertion_loss.csv of a floating slab track (see :func:`railexu.runner.slab_insertion_loss`).
INSERTION_LOSS_COLUMNS = ["band_centre_Hz", "nominal_centre_Hz", "insertion_loss_roughness_dB",
                          "insertion_loss_force_dB", "insertion_loss_total_force_dB"]


def write_insertion_loss(loss: dict, path: Path) -> Path:
    """insertion_loss.csv: the floating slab's one-third-octave insertion loss against the ballasted
    track (:data:`INSERTION_LOSS_COLUMNS`)."""
    centres = loss["band_centre_Hz"]
    return write_csv(path, INSERTION_LOSS_COLUMNS,
                     [centres, [nominal_centre(c) for c in centres], loss["insertion_loss_roughness_dB"],
                      loss["insertion_loss_force_dB"], loss["insertion_loss_total_force_dB"]])
