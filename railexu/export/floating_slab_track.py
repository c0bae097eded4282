"""Outputs of ``railexu track`` for a floating slab track (``[track] model = "discrete"``,
``support = "slab"``): the rail receptances and the ground force per metre of the built Exudyn model
against the independent periodic solution (:mod:`railexu.track.slab`), and the insertion loss
against the ballasted track of the same rail (CSV, PNG, JSON)."""
from __future__ import annotations

import math
from dataclasses import asdict
from pathlib import Path

import numpy as np

from railexu.bands import nominal_centre
from railexu.export.tables import write_csv, write_json
from railexu.scenario import DiscreteTrack

#: Columns of receptance.csv of a floating slab track: the built model's rail point receptances over a
#: pad and at midspan, the periodic solution's, then the force per metre into the ground under the
#: pad per newton on the rail over it (model, periodic), then the narrow-band insertion loss.
SLAB_RECEPTANCE_COLUMNS = [
    "frequency_Hz", "over_sleeper_magnitude_m_per_N", "over_sleeper_phase_deg",
    "midspan_magnitude_m_per_N", "midspan_phase_deg",
    "periodic_over_sleeper_magnitude_m_per_N", "periodic_over_sleeper_phase_deg",
    "periodic_midspan_magnitude_m_per_N", "periodic_midspan_phase_deg",
    "ground_force_per_length_magnitude_1_per_m", "periodic_ground_force_per_length_magnitude_1_per_m",
    "insertion_loss_force_dB", "insertion_loss_total_force_dB",
]

#: Columns of insertion_loss.csv written by ``railexu track`` (bands, energy-averaged).
TRACK_INSERTION_LOSS_COLUMNS = ["band_centre_Hz", "nominal_centre_Hz", "insertion_loss_force_dB",
                                "insertion_loss_total_force_dB"]


def slab_track_responses(track: DiscreteTrack, frequency: np.ndarray) -> dict[str, np.ndarray]:
    """Model and periodic responses (complex) at ``frequency`` (Hz) and the narrow-band insertion
    losses (dB): the model built alone (no wheels, no gravity) with its receiver at the midspan
    nearest mid-rail; the force over the pad after it (``over_sleeper``) and at that midspan."""
    import exudyn as exu

    from railexu.model.floating_slab import add_floating_slab_track, model_slab_response
    from railexu.track.slab import ballasted_ground_force, ballasted_total_ground_force, slab_periodic_response

    slab, d = track.slab, track.sleeper_spacing
    midspan = (track.sleepers // 2) * d
    over = midspan + 0.5 * d
    mbs = exu.SystemContainer().AddSystem()
    items = add_floating_slab_track(mbs, track, slab, gravity=0.0, receiver_position=midspan, end_clearance=0.0)
    mbs.Assemble()
    omega = 2.0 * math.pi * frequency
    bearing = slab.bearing_stiffness + 1j * omega * slab.bearing_viscous_damping(track)
    rail_over, slab_over = model_slab_response(mbs, items, frequency, over, [over])
    rail_mid, _ = model_slab_response(mbs, items, frequency, midspan, [midspan])
    periodic_over = slab_periodic_response(track, slab, frequency, 0.0, [0.0])
    periodic_mid = slab_periodic_response(track, slab, frequency, 0.5 * d, [0.5 * d])
    ballast = ballasted_ground_force(track, frequency, 0.0, 0.0)
    total = ballasted_total_ground_force(track, frequency, supports=100)   # 9e-5 dB from 400
    return {
        "over_sleeper": rail_over[:, 0], "midspan": rail_mid[:, 0],
        "periodic_over_sleeper": periodic_over.rail_receptance[:, 0],
        "periodic_midspan": periodic_mid.rail_receptance[:, 0],
        "ground_force_per_length": bearing * slab_over[:, 0],
        "periodic_ground_force_per_length": periodic_over.ground_force_per_length[:, 0],
        "insertion_loss_force_dB": 20.0 * np.log10(np.abs(ballast) / np.abs(periodic_over.ground_force_per_length[:, 0])),
        "insertion_loss_total_force_dB": 20.0 * np.log10(np.abs(total) / np.abs(periodic_over.total_ground_force)),
        "over_sleeper_position_m": over, "midspan_position_m": midspan,
    }


def _db(a, b) -> float:
    return float(np.max(np.abs(20.0 * np.log10(np.abs(a) / np.abs(b)))))


def _figure(path: Path, frequency: np.ndarray, r: dict, centres, bands) -> list[Path]:
    from railexu.export.figures import plt, save_figure

    fig, (ax_r, ax_q, ax_il) = plt.subplots(1, 3, figsize=(13.0, 4.0))
    for key, label, style in [("over_sleeper", "model, over a pad", "C0-"), ("midspan", "model, midspan", "C1-"),
                              ("periodic_over_sleeper", "periodic, over a pad", "k:"),
                              ("periodic_midspan", "periodic, midspan", "C7:")]:
        ax_r.loglog(frequency, np.abs(r[key]), style, lw=1.0, label=label)
    ax_r.set_ylabel("|rail point receptance| (m/N)")
    ax_q.loglog(frequency, np.abs(r["ground_force_per_length"]), "C0-", lw=1.0, label="model")
    ax_q.loglog(frequency, np.abs(r["periodic_ground_force_per_length"]), "k:", lw=1.0, label="periodic")
    ax_q.set_ylabel("|ground force per metre under the pad| per N (1/m)")
    ax_il.semilogx(centres, bands[0], "o-", label="force per metre under the load")
    ax_il.semilogx(centres, bands[1], "s-", label="whole force into the ground")
    ax_il.axhline(0.0, color="0.5", lw=0.8)
    ax_il.set_ylabel("insertion loss against ballast (dB)")
    for ax in (ax_r, ax_q, ax_il):
        ax.grid(alpha=0.3, which="both")
        ax.set_xlabel("frequency (Hz)")
        ax.legend(fontsize=7)
    fig.suptitle("floating slab track", fontsize=10)
    fig.tight_layout()
    return save_figure(fig, path)


def write_slab_track_outputs(track: DiscreteTrack, out_dir: str | Path, *,
                             frequency: np.ndarray | None = None) -> dict:
    """Write ``receptance.csv`` (:data:`SLAB_RECEPTANCE_COLUMNS`), ``insertion_loss.csv``
    (:data:`TRACK_INSERTION_LOSS_COLUMNS`, one-third-octave bands 2-1000 Hz), ``receptance.png``
    and ``track_slab.json`` into ``out_dir``; ``frequency`` default 300 log-spaced from 2 to 3000 Hz.

    Returns
    -------
    dict
        The content of ``track_slab.json``: the track, the slab resonances (Hz), where the
        receptances were taken and the largest model-periodic differences (dB).
    """
    from railexu.track.slab import band_insertion_loss, slab_resonance_frequency

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    if frequency is None:
        frequency = np.geomspace(2.0, 3000.0, 300)
    frequency = np.asarray(frequency, dtype=float)
    r = slab_track_responses(track, frequency)
    columns = [frequency]
    for key in ("over_sleeper", "midspan", "periodic_over_sleeper", "periodic_midspan"):
        columns += [np.abs(r[key]), np.degrees(np.angle(r[key]))]
    columns += [np.abs(r["ground_force_per_length"]), np.abs(r["periodic_ground_force_per_length"]),
                r["insertion_loss_force_dB"], r["insertion_loss_total_force_dB"]]
    write_csv(out / "receptance.csv", SLAB_RECEPTANCE_COLUMNS, columns)
    centres, force = band_insertion_loss(frequency, r["insertion_loss_force_dB"], 2.0, 1000.0)
    _, total = band_insertion_loss(frequency, r["insertion_loss_total_force_dB"], 2.0, 1000.0)
    write_csv(out / "insertion_loss.csv", TRACK_INSERTION_LOSS_COLUMNS,
              [centres, [nominal_centre(c) for c in centres], force, total])
    _figure(out / "receptance.png", frequency, r, centres, (force, total))
    report = {
        "discrete_track": {**asdict(track), "length_m": track.length},
        "slab_resonance_frequency_Hz": slab_resonance_frequency(track.slab),
        "slab_and_rail_resonance_frequency_Hz": slab_resonance_frequency(track.slab, track.rail_mass_per_length),
        "over_sleeper_position_m": round(r["over_sleeper_position_m"] + (track.rail_start or 0.0), 9),
        "midspan_position_m": round(r["midspan_position_m"] + (track.rail_start or 0.0), 9),
        "frequency_range_Hz": [float(frequency[0]), float(frequency[-1])],
        "max_difference_over_sleeper_dB": _db(r["over_sleeper"], r["periodic_over_sleeper"]),
        "max_difference_midspan_dB": _db(r["midspan"], r["periodic_midspan"]),
        "max_difference_ground_force_dB": _db(r["ground_force_per_length"], r["periodic_ground_force_per_length"]),
        "insertion_loss_method": "periodic (infinite track) solutions of the floating slab and the ballasted track",
    }
    write_json(out / "track_slab.json", report)
    return report
