"""Track outputs: the continuous and the fitted 2-DOF point receptance (CSV, PNG) and the fit report (JSON)."""
from __future__ import annotations

from dataclasses import asdict
from pathlib import Path

import numpy as np

from railexu.export.tables import write_csv, write_json
from railexu.scenario import ContinuousTrack
from railexu.track.fit import TwoDofFit, two_dof_receptance
from railexu.track.kernel import CrossImpulseResponse
from railexu.track.receptance import receptance

RECEPTANCE_COLUMNS = ["frequency_Hz", "continuous_magnitude_m_per_N", "continuous_phase_deg",
                      "two_dof_magnitude_m_per_N", "two_dof_phase_deg"]


def _receptance_figure(path: Path, frequency: np.ndarray, continuous: np.ndarray, two_dof: np.ndarray,
                       fit: TwoDofFit, track: ContinuousTrack) -> Path:
    from railexu.export.figures import margins_layout, octave_ticks, plt, save_figure

    fig, (ax_mag, ax_ph) = plt.subplots(1, 2, figsize=(10.0, 3.8))
    label_c = f"continuous ({track.beam})"
    ax_mag.loglog(frequency, np.abs(continuous), label=label_c)
    ax_mag.loglog(frequency, np.abs(two_dof), "--", label="fitted 2-DOF")
    for f in fit.peak_frequencies:
        ax_mag.axvline(f, color="0.7", lw=0.6)
    ax_mag.axvspan(*fit.band, color="0.95", zorder=0)
    ax_mag.set_xlabel("frequency (Hz)")
    ax_mag.set_ylabel("|point receptance| (m/N)")
    ax_mag.legend(fontsize=8)
    ax_mag.grid(alpha=0.3, which="both")
    ax_ph.semilogx(frequency, np.degrees(np.angle(continuous)), label=label_c)
    ax_ph.semilogx(frequency, np.degrees(np.angle(two_dof)), "--", label="fitted 2-DOF")
    ax_ph.axvspan(*fit.band, color="0.95", zorder=0)
    ax_ph.set_xlabel("frequency (Hz)")
    ax_ph.set_ylabel("phase (deg)")
    ax_ph.set_ylim(-185.0, 5.0)
    ax_ph.grid(alpha=0.3, which="both")
    for ax in (ax_mag, ax_ph):  # octave labels, no minor frequency ticks: 0.72 -> 0.32 s a figure
        octave_ticks(ax, float(frequency[0]), float(frequency[-1]))
    fig.suptitle(f"rail point receptance; 2-DOF fit error {fit.rms_db_error:.2f} dB RMS, "
                 f"{fit.max_db_error:.2f} dB max ({fit.band[0]:g}-{fit.band[1]:g} Hz)", fontsize=10)
    margins_layout(fig, top_in=0.45, gap_in=0.9)
    save_figure(fig, path, check_layout=True)
    return path


def write_track_outputs(fit: TwoDofFit, track: ContinuousTrack, out_dir: str | Path, *,
                        kernel: CrossImpulseResponse | None = None,
                        frequency: np.ndarray | None = None) -> list[Path]:
    """Write ``receptance.csv``, ``receptance.png`` and ``track_fit.json`` into ``out_dir``.

    Parameters
    ----------
    fit : TwoDofFit
        The 2-DOF fit of ``track`` (:func:`railexu.track.fit.fit_two_dof`).
    track : ContinuousTrack
        The continuous track.
    out_dir : str or Path
        Folder (created if missing).
    kernel : CrossImpulseResponse or None
        If given, its ``info`` goes into ``track_fit.json`` as ``kernel``.
    frequency : ndarray or None
        Frequencies of the table and figure, Hz; default 500 log-spaced from a quarter of the fit
        band's lower edge to 2.5 times its upper edge.

    Returns
    -------
    list of Path
        The files written.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    if frequency is None:
        frequency = np.geomspace(fit.band[0] / 4.0, fit.band[1] * 2.5, 500)
    continuous = receptance(track, frequency)
    two_dof = two_dof_receptance(fit.track, frequency)
    paths = [write_csv(out / "receptance.csv", RECEPTANCE_COLUMNS, [
        frequency, np.abs(continuous), np.degrees(np.angle(continuous)),
        np.abs(two_dof), np.degrees(np.angle(two_dof))])]
    paths.append(_receptance_figure(out / "receptance.png", frequency, continuous, two_dof, fit, track))
    report = {"two_dof_fit": fit.to_dict(), "continuous_track": asdict(track)}
    if kernel is not None:
        report["kernel"] = kernel.info
    paths.append(write_json(out / "track_fit.json", report))
    return paths
