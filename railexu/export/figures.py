"""Figures of run results (matplotlib, Agg backend: never a window)."""
from __future__ import annotations

import math
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

LABELS = {"nonlinear": "nonlinear Hertz", "linear": "linearised Hertz", "winkler": "Winkler bed"}


def save_figure(fig, path: Path | list[Path], dpi: int = 130) -> list[Path]:
    """Save ``fig`` to each path (the format follows the suffix: .png, .pdf vector, ...) and close it."""
    paths = path if isinstance(path, list) else [path]
    for p in paths:
        fig.savefig(p, dpi=dpi)
    plt.close(fig)
    return paths


def level_floor_dB(levels: list[np.ndarray], span_dB: float = 80.0) -> float:
    """The floor band levels are drawn from: 5 dB below the lowest finite level, rounded down to
    10 dB, and at most ``span_dB`` below the highest (a level is never a bar from 0 dB)."""
    finite = np.concatenate([np.asarray(x, dtype=float)[np.isfinite(x)] for x in levels] or [np.array([])])
    if finite.size == 0:
        return 0.0
    top = float(finite.max())
    return 10.0 * math.floor(max(float(finite.min()) - 5.0, top - span_dB) / 10.0)


def band_levels_plot(ax, centres_Hz: np.ndarray, levels_dB: np.ndarray, floor_dB: float, label: str | None = None,
                     **style) -> None:
    """One-third-octave band levels as a stepped line over each band (edges at the centre x 10^(+-1/20)),
    filled lightly down to ``floor_dB``; logarithmic frequency axis."""
    centres = np.asarray(centres_Hz, dtype=float)
    levels = np.asarray(levels_dB, dtype=float)
    if centres.size == 0:  # a record too short for any band
        ax.text(0.5, 0.5, "record too short for a one-third-octave band", transform=ax.transAxes,
                ha="center", fontsize=8)
        return
    edges = np.concatenate([centres * 10.0**-0.05, centres[-1:] * 10.0**0.05])
    values = np.concatenate([levels, levels[-1:]])
    (line,) = ax.step(edges, values, where="post", label=label, lw=1.1, **style)
    ax.fill_between(edges, floor_dB, np.where(np.isfinite(values), values, floor_dB), step="post",
                    color=line.get_color(), alpha=0.12, lw=0)
    ax.set_xscale("log")
    top = max(float(np.nanmax(levels)) if np.any(np.isfinite(levels)) else floor_dB, ax.get_ylim()[1] - 5.0)
    ax.set_ylim(floor_dB, max(top + 5.0, floor_dB + 10.0))
    ax.grid(alpha=0.3, which="both")


def shade_settling(ax, settling_s: float, start_s: float) -> None:
    """Grey the settling time (excluded from every metric) at the start of a time axis."""
    if settling_s > 0.0:
        ax.axvspan(start_s, start_s + settling_s, color="0.85", lw=0, zorder=0,
                   label=f"settling {settling_s * 1e3:.3g} ms (excluded)")


def contact_force_figure(results: dict, path: Path | list[Path], wheel: int = 0,
                         settling_s: float | None = None) -> list[Path]:
    """Contact force time history; several models are drawn one above the other (the paper's Fig. 1).

    Parameters
    ----------
    results : dict of str to Result
        Keyed by contact model, in drawing order.
    path : Path or list of Path
        Where to save (one file per path: PNG, PDF, ...).
    wheel : int
        Which wheel's force (0-based, axle order).
    settling_s : float, optional
        The settling time, shaded as excluded from the metrics.
    """
    fig, axes = plt.subplots(len(results), 1, figsize=(7.0, 2.6 * len(results)), sharex=True,
                             sharey=True, squeeze=False)
    for ax, (model, result) in zip(axes[:, 0], results.items()):
        if settling_s:
            shade_settling(ax, settling_s, float(result.time[0]))
        ax.plot(result.time, result.wheels[wheel].contact_force * 1e-3, lw=0.8)
        ax.axhline(result.statics.contact_force * 1e-3, color="0.6", lw=0.6, ls="--", label="static")
        ax.set_ylabel("contact force (kN)")
        name = result.wheels[wheel].label
        ax.set_title(LABELS.get(model, model) + (f", {name}" if name else ""), fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper right")
    axes[-1, 0].set_xlabel("time (s)")
    fig.tight_layout()
    return save_figure(fig, path)


def wheel_forces_figure(result, path: Path | list[Path]) -> list[Path]:
    """Every wheel's contact force, one panel per vehicle, each trace labelled by its wheel."""
    groups: dict[str, list] = {}
    for wheel in result.wheels:
        groups.setdefault(wheel.label.split(" axle ")[0], []).append(wheel)
    if len(groups) > 1 and all(len(wheels) == 1 for wheels in groups.values()):
        # the paper's row of wheels (each its own one-wheel vehicle): one panel, not one per wheel
        groups = {"every wheel": list(result.wheels)}
    fig, axes = plt.subplots(len(groups), 1, figsize=(7.0, 2.4 * len(groups) + 0.4), sharex=True,
                             squeeze=False)
    for ax, (vehicle, wheels) in zip(axes[:, 0], groups.items()):
        for wheel in wheels:
            ax.plot(result.time, wheel.contact_force * 1e-3, lw=0.7, label=wheel.label)
        ax.set_ylabel("contact force (kN)")
        ax.set_title(f"{vehicle}, {LABELS.get(result.contact_model, result.contact_model)}", fontsize=10)
        ax.legend(fontsize=7, loc="upper right")
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("time (s)")
    fig.tight_layout()
    return save_figure(fig, path)


def bodies_figure(result, path: Path | list[Path]) -> list[Path]:
    """Vehicle body motions from equilibrium: bounce (mm), pitch (mrad), vertical acceleration
    (m/s^2), one panel each, every body labelled."""
    panels = [("bounce", "bounce (mm)", 1e3), ("pitch", "pitch (mrad)", 1e3),
              ("acceleration", "vertical acceleration (m/s²)", 1.0)]
    fig, axes = plt.subplots(len(panels), 1, figsize=(7.0, 7.5), sharex=True, squeeze=False)
    for ax, (quantity, label, scale) in zip(axes[:, 0], panels):
        for name, history in result.bodies.items():
            if f" {quantity}" in name:
                ax.plot(result.time, history * scale, lw=0.7, label=name)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        if ax.lines:
            ax.legend(fontsize=6, loc="upper right")
    axes[-1, 0].set_xlabel("time (s)")
    fig.tight_layout()
    return save_figure(fig, path)
