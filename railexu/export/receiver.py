"""Receiver outputs: the rail velocity time history, its one-third-octave spectrum, figures."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from railexu.bands import nominal_centre
from railexu.export.figures import LABELS, plt, save_figure
from railexu.export.tables import write_csv


def write_receiver_velocity(velocity, path: Path) -> Path:
    """receiver_velocity.csv: time_s, rail_velocity_m_s (upward), wheel1_m_s, wheel2_m_s, ..."""
    shares = [f"wheel{i + 1}_m_s" for i in range(len(velocity.shares))]
    return write_csv(path, ["time_s", "rail_velocity_m_s", *shares],
                     [velocity.time, velocity.velocity, *velocity.shares])


#: Columns of receiver_velocity.csv on a discrete track (the track's own sensors).
TRACK_RECEIVER_COLUMNS = ["time_s", "rail_velocity_m_s", "rail_displacement_m", "rail_acceleration_m_s2",
                          "sleeper_velocity_m_s", "sleeper_displacement_m"]


#: Columns of receiver_velocity.csv on a floating slab track: the slab under the receiver instead of
#: a sleeper, and the force per metre the bearing puts into the ground there (downward positive).
SLAB_RECEIVER_COLUMNS = ["time_s", "rail_velocity_m_s", "rail_displacement_m", "rail_acceleration_m_s2",
                         "slab_velocity_m_s", "slab_displacement_m", "ground_force_per_length_N_m"]


def write_track_receiver(receiver, path: Path) -> Path:
    """receiver_velocity.csv of a discrete track: the rail's velocity, displacement and acceleration at
    the receiver and the nearest sleeper's velocity and displacement (upward; displacements from
    the track at rest under its own weight), every time step, as its sensors recorded them. On a
    floating slab (:data:`SLAB_RECEIVER_COLUMNS`): the slab under the receiver and the ground force per metre."""
    if receiver.ground_force_per_length is not None:
        return write_csv(path, SLAB_RECEIVER_COLUMNS,
                         [receiver.time, receiver.velocity, receiver.displacement, receiver.acceleration,
                          receiver.slab_velocity, receiver.slab_displacement, receiver.ground_force_per_length])
    return write_csv(path, TRACK_RECEIVER_COLUMNS,
                     [receiver.time, receiver.velocity, receiver.displacement, receiver.acceleration,
                      receiver.sleeper_velocity, receiver.sleeper_displacement])


def write_receiver_spectrum(spectrum: tuple[np.ndarray, np.ndarray], path: Path) -> Path:
    """receiver_spectrum.csv: band_centre_Hz (exact), nominal_centre_Hz, level_dB_re_1e-9_m_s."""
    centres, levels = spectrum
    return write_csv(path, ["band_centre_Hz", "nominal_centre_Hz", "level_dB_re_1e-9_m_s"],
                     [centres, [nominal_centre(c) for c in centres], levels])


def receiver_velocity_figure(velocities: dict, path: Path | list[Path]) -> list[Path]:
    """Rail velocity at the receiver, one panel per contact model side by side (the paper's Fig. 2)."""
    fig, axes = plt.subplots(1, len(velocities), figsize=(5.0 * len(velocities), 3.4), sharey=True,
                             squeeze=False)
    for ax, (model, v) in zip(axes[0], velocities.items()):
        ax.plot(v.time, v.velocity * 1e3, lw=0.6)
        ax.set_title(f"{LABELS.get(model, model)}, receiver at {v.receiver_position:g} m", fontsize=10)
        ax.set_xlabel("time (s)")
        ax.grid(alpha=0.3)
    axes[0, 0].set_ylabel("rail velocity (mm/s)")
    fig.tight_layout()
    return save_figure(fig, path)


def receiver_spectrum_figure(spectra: dict, path: Path | list[Path]) -> list[Path]:
    """One-third-octave band velocity levels as bars, the contact models side by side."""
    fig, ax = plt.subplots(figsize=(8.0, 3.6))
    width = 0.8 / len(spectra)
    for i, (model, (centres, levels)) in enumerate(spectra.items()):
        index = np.arange(len(centres))
        ax.bar(index + (i - (len(spectra) - 1) / 2) * width, np.nan_to_num(levels, neginf=0.0), width,
               label=LABELS.get(model, model))
    labels = [f"{nominal_centre(c):g}" for c in centres]
    ax.set_xticks(np.arange(len(centres))[::2], labels[::2], rotation=90, fontsize=7)
    ax.set_xlabel("one-third-octave band centre (Hz)")
    ax.set_ylabel("velocity level (dB re 1e-9 m/s)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, axis="y")
    fig.tight_layout()
    return save_figure(fig, path)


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
