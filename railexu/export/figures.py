"""Figures of run results (matplotlib, Agg backend: never a window)."""
from __future__ import annotations

from pathlib import Path

import matplotlib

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


def contact_force_figure(results: dict, path: Path | list[Path], wheel: int = 0) -> list[Path]:
    """Contact force time history; several models are drawn one above the other (the paper's Fig. 1).

    Parameters
    ----------
    results : dict of str to Result
        Keyed by contact model, in drawing order.
    path : Path or list of Path
        Where to save (one file per path: PNG, PDF, ...).
    wheel : int
        Which wheel's force (0-based, axle order).
    """
    fig, axes = plt.subplots(len(results), 1, figsize=(7.0, 2.6 * len(results)), sharex=True,
                             sharey=True, squeeze=False)
    for ax, (model, result) in zip(axes[:, 0], results.items()):
        ax.plot(result.time, result.wheels[wheel].contact_force * 1e-3, lw=0.8)
        ax.axhline(result.statics.contact_force * 1e-3, color="0.6", lw=0.6, ls="--")
        ax.set_ylabel("contact force (kN)")
        ax.set_title(LABELS.get(model, model), fontsize=10)
        ax.grid(alpha=0.3)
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
