"""Contact-force spectra per wheel: one-third-octave levels and Welch PSD as CSV, and their figure."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from railexu.bands import nominal_centre
from railexu.export.figures import LABELS, band_levels_plot, level_floor_dB, margins_layout, plt, save_figure
from railexu.export.tables import write_csv


def wheel_tag(label: str) -> str:
    """A wheel label as a column name: ``"vehicle 1 axle 2"`` -> ``"vehicle1_axle2"``."""
    return label.replace("vehicle ", "vehicle").replace(" axle ", "_axle").replace("wheel ", "wheel").replace(" ", "_")


def write_force_spectrum(forces, path: Path) -> Path:
    """contact_force_spectrum.csv: band_centre_Hz, nominal_centre_Hz and per wheel
    ``<wheel>_level_dB_re_1_N`` (over the settled run; every wheel has the same bands)."""
    centres = forces.spectra[0].centre_Hz
    return write_csv(path, ["band_centre_Hz", "nominal_centre_Hz",
                            *(f"{wheel_tag(label)}_level_dB_re_1_N" for label in forces.labels)],
                     [centres, [nominal_centre(c) for c in centres], *(s.level_dB for s in forces.spectra)])


def write_force_psd(forces, path: Path, max_frequency_Hz: float) -> Path:
    """contact_force_psd.csv: frequency_Hz and per wheel ``<wheel>_psd_N2_Hz`` (Welch, over the
    settled run, lines up to ``max_frequency_Hz``)."""
    keep = forces.psd.frequency_Hz <= max_frequency_Hz
    psd = np.atleast_2d(forces.psd.psd)
    return write_csv(path, ["frequency_Hz", *(f"{wheel_tag(label)}_psd_N2_Hz" for label in forces.labels)],
                     [forces.psd.frequency_Hz[keep], *(row[keep] for row in psd)])


def force_spectrum_figure(forces, model: str, path: Path | list[Path]) -> list[Path]:
    """One-third-octave contact-force levels (dB re 1 N) of every wheel, drawn from a floor,
    each labelled (vehicle, axle), with the window analysed in the title."""
    fig, ax = plt.subplots(figsize=(8.0, 4.0))
    floor = level_floor_dB([s.level_dB for s in forces.spectra])
    for label, spectrum in zip(forces.labels, forces.spectra):
        band_levels_plot(ax, spectrum.centre_Hz, spectrum.level_dB, floor, label=label)
    window = forces.analysed.window
    ax.set_title(f"contact force, {LABELS.get(model, model)}, {window.start_s:.3g} .. {window.end_s:.3g} s",
                 fontsize=10, y=1.0)
    ax.set_xlabel("one-third-octave band centre frequency (Hz)")
    ax.set_ylabel("contact force level (dB re 1 N)")
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=6 if len(forces.labels) > 6 else 8, ncol=max(1, (len(forces.labels) + 7) // 8))
    margins_layout(fig, bottom_in=0.55)
    return save_figure(fig, path, check_layout=True)
