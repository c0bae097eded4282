"""Outputs of ``railexu track`` for a discrete track: the receptances of the built Exudyn model, of
the independent periodic-support solution and of the continuous track of the same rail and supports
(CSV, PNG with the pinned-pinned frequency marked, JSON)."""
from __future__ import annotations

from dataclasses import asdict
from pathlib import Path

import numpy as np

from railexu.export.tables import write_csv, write_json
from railexu.scenario import DiscreteTrack

#: Columns of receptance.csv of a discrete track: the built Exudyn model's point receptances over a
#: sleeper and at midspan first, then the periodic solution's, then the continuous track's.
DISCRETE_RECEPTANCE_COLUMNS = [
    "frequency_Hz", "over_sleeper_magnitude_m_per_N", "over_sleeper_phase_deg",
    "midspan_magnitude_m_per_N", "midspan_phase_deg",
    "periodic_over_sleeper_magnitude_m_per_N", "periodic_over_sleeper_phase_deg",
    "periodic_midspan_magnitude_m_per_N", "periodic_midspan_phase_deg",
    "continuous_magnitude_m_per_N", "continuous_phase_deg",
]


def discrete_receptances(track: DiscreteTrack, frequency: np.ndarray) -> dict[str, np.ndarray]:
    """The five receptances (complex, m/N) at ``frequency`` (Hz): ``over_sleeper`` and ``midspan``
    of the built model, ``periodic_over_sleeper`` and ``periodic_midspan``, ``continuous``; and the
    positions used (rail coordinate, m)."""
    from railexu.model.discrete_track import built_track_receptance
    from railexu.track.discrete import periodic_receptance
    from railexu.track.receptance import receptance

    built = built_track_receptance(track, frequency)
    # the continuous track of the same rail and supports with the same damping model (the viscous
    # pad and ballast dampers of the time-domain model): only the discreteness of the support differs
    continuous = track.continuous_equivalent(viscous=True)
    return {
        "over_sleeper": built.over_sleeper,
        "midspan": built.midspan,
        # the infinite periodic track has its sleepers at n d: over one at 0, midspan at d/2
        "periodic_over_sleeper": periodic_receptance(track, frequency, 0.0),
        "periodic_midspan": periodic_receptance(track, frequency, 0.5 * track.sleeper_spacing),
        "continuous": receptance(continuous, frequency),
        "over_sleeper_position_m": built.over_sleeper_position,
        "midspan_position_m": built.midspan_position,
    }


def _db(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(20.0 * np.log10(np.abs(a) / np.abs(b)))))


def _figure(path: Path, frequency: np.ndarray, r: dict, pinned_pinned: float) -> list[Path]:
    from railexu.export.figures import plt, save_figure

    fig, (ax_mag, ax_ph) = plt.subplots(1, 2, figsize=(10.5, 4.0))
    curves = [("over_sleeper", "Exudyn model, over a sleeper", "C0", "-"),
              ("midspan", "Exudyn model, midspan", "C1", "-"),
              ("periodic_over_sleeper", "periodic solution, over a sleeper", "k", ":"),
              ("periodic_midspan", "periodic solution, midspan", "0.4", ":"),
              ("continuous", "continuous support", "C2", "--")]
    for key, label, colour, style in curves:
        ax_mag.loglog(frequency, np.abs(r[key]), style, color=colour, lw=1.0, label=label)
        ax_ph.semilogx(frequency, np.degrees(np.angle(r[key])), style, color=colour, lw=1.0)
    for ax in (ax_mag, ax_ph):
        ax.axvline(pinned_pinned, color="C3", lw=0.8, ls="-.")
        ax.grid(alpha=0.3, which="both")
        ax.set_xlabel("frequency (Hz)")
    ax_mag.text(pinned_pinned, ax_mag.get_ylim()[0], f" pinned-pinned\n {pinned_pinned:.0f} Hz", color="C3",
                fontsize=8, va="bottom")
    ax_mag.set_ylabel("|point receptance| (m/N)")
    ax_ph.set_ylabel("phase (deg)")
    ax_ph.set_ylim(-185.0, 5.0)
    ax_mag.legend(fontsize=7, loc="lower left")
    fig.suptitle("discretely supported rail: point receptance", fontsize=10)
    fig.tight_layout()
    return save_figure(fig, path)


def write_discrete_track_outputs(track: DiscreteTrack, out_dir: str | Path, *,
                                 frequency: np.ndarray | None = None) -> dict:
    """Write ``receptance.csv`` (:data:`DISCRETE_RECEPTANCE_COLUMNS`), ``receptance.png`` and
    ``track_discrete.json`` into ``out_dir``.

    Parameters
    ----------
    track : DiscreteTrack
        The track (placed and sized, as a parsed scenario has it).
    out_dir : str or Path
        Folder (created if missing).
    frequency : ndarray or None
        Hz; default 300 log-spaced from 20 to 3000 Hz.

    Returns
    -------
    dict
        The content of ``track_discrete.json``: the track, the pinned-pinned frequency (Hz), where
        the receptances were taken, and the largest differences (dB) of the model from the
        periodic solution.
    """
    from railexu.track.discrete import pinned_pinned_frequency

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    if frequency is None:
        frequency = np.geomspace(20.0, 3000.0, 300)
    r = discrete_receptances(track, frequency)
    columns = [frequency]
    for key in ("over_sleeper", "midspan", "periodic_over_sleeper", "periodic_midspan", "continuous"):
        columns += [np.abs(r[key]), np.degrees(np.angle(r[key]))]
    write_csv(out / "receptance.csv", DISCRETE_RECEPTANCE_COLUMNS, columns)
    pinned_pinned = pinned_pinned_frequency(track)
    _figure(out / "receptance.png", frequency, r, pinned_pinned)
    report = {
        "discrete_track": {**asdict(track), "length_m": track.length},
        "pinned_pinned_frequency_Hz": pinned_pinned,
        "over_sleeper_position_m": round(r["over_sleeper_position_m"] + (track.rail_start or 0.0), 9),
        "midspan_position_m": round(r["midspan_position_m"] + (track.rail_start or 0.0), 9),
        "frequency_range_Hz": [float(frequency[0]), float(frequency[-1])],
        "max_difference_over_sleeper_dB": _db(r["over_sleeper"], r["periodic_over_sleeper"]),
        "max_difference_midspan_dB": _db(r["midspan"], r["periodic_midspan"]),
    }
    write_json(out / "track_discrete.json", report)
    return report
