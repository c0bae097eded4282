"""Figures of run results (matplotlib, Agg backend: never a window)."""
from __future__ import annotations

import math
from pathlib import Path

import matplotlib
import numpy as np

from railexu.bands import band_centre, nominal_centre

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

LABELS = {"nonlinear": "nonlinear Hertz", "linear": "linearised Hertz", "winkler": "Winkler bed"}

#: Resolution the figures are saved at, dots per inch.
DPI = 130

#: zlib level of the PNG files: 1 (fastest) writes a run figure in some 17 ms less than the default
#: 6, for files some 15 % larger (44 kB against 38 kB for the contact-force spectrum).
PNG_COMPRESS_LEVEL = 1


def save_figure(fig, path: Path | list[Path], dpi: int = DPI, *, check_layout: bool = False) -> list[Path]:
    """Save ``fig`` to each path (the format follows the suffix: .png, .pdf vector, ...) and close it.

    ``check_layout``: the figure was laid out with :func:`margins_layout`; after the first save,
    if any label or title lies outside the figure or over another panel (:func:`layout_clips`),
    it is laid out by ``tight_layout`` and saved again."""
    paths = path if isinstance(path, list) else [path]
    if check_layout:
        fig.set_dpi(dpi)  # drawn at the dpi it is saved at: the check reuses the draw's text layout
    for p in paths:
        _save(fig, p, dpi)
    if check_layout and layout_clips(fig):
        fig.tight_layout()
        for p in paths:
            _save(fig, p, dpi)
    plt.close(fig)
    return paths


def _save(fig, path: Path, dpi: int) -> None:
    """``fig.savefig``, a PNG at :data:`PNG_COMPRESS_LEVEL`."""
    png = Path(path).suffix.lower() == ".png"
    fig.savefig(path, dpi=dpi, **({"pil_kwargs": {"compress_level": PNG_COMPRESS_LEVEL}} if png else {}))


def margins_layout(fig, *, left_in: float = 0.8, right_in: float = 0.2, bottom_in: float = 0.5,
                   top_in: float = 0.3, gap_in: float = 0.4, column_gap_in: float | None = None) -> None:
    """Place a grid of panels by fixed margins, inches (sized for a tick label of some six
    characters and an axis label at the figures' fonts, a title above each panel): no layout
    computation; :func:`save_figure` with ``check_layout`` checks that nothing is clipped.

    Parameters
    ----------
    fig : Figure
        A figure whose axes were made by ``plt.subplots`` (a grid).
    left_in, right_in, bottom_in, top_in : float
        Margins of the grid, inches.
    gap_in : float
        Space between panels, inches (vertically, and horizontally unless ``column_gap_in``).
    column_gap_in : float, optional
        Space between columns of panels, inches (room for the right panels' tick labels and
        axis label); default ``gap_in``.
    """
    column_gap_in = gap_in if column_gap_in is None else column_gap_in
    width, height = fig.get_size_inches()
    rows, columns = fig.axes[0].get_subplotspec().get_gridspec().get_geometry()
    panel_height = (height - top_in - bottom_in - (rows - 1) * gap_in) / rows
    panel_width = (width - left_in - right_in - (columns - 1) * column_gap_in) / columns
    fig.subplots_adjust(left=left_in / width, right=1.0 - right_in / width, bottom=bottom_in / height,
                        top=1.0 - top_in / height, hspace=gap_in / panel_height, wspace=column_gap_in / panel_width)


def layout_clips(fig) -> bool:
    """Whether any axis label or title of ``fig`` (as last drawn) lies outside the figure, over
    another panel, or over another panel's labels.

    The tick labels need no check of their own: at drawing, each axis label is placed beyond its
    axis's tick labels, so a label inside the figure and clear of the other panels has its tick
    labels inside and clear too. Only the texts' extents from the last drawing are looked at (no
    ticks recomputed): a few milliseconds."""
    renderer = fig.canvas.get_renderer()
    frame = fig.bbox.padded(1.0)
    owned = []  # (panel index, box)
    texts = [(i, text) for i, ax in enumerate(fig.axes)
             for text in (ax.xaxis.label, ax.yaxis.label, ax.title, ax._left_title, ax._right_title)]
    texts.append((-1, getattr(fig, "_suptitle", None)))
    for i, text in texts:
        if text is not None and text.get_visible() and text.get_text():
            owned.append((i, text.get_window_extent(renderer)))
    for i, box in owned:
        if not (frame.x0 <= box.x0 and box.x1 <= frame.x1 and frame.y0 <= box.y0 and box.y1 <= frame.y1):
            return True
        if any(j != i and box.overlaps(ax.bbox) for j, ax in enumerate(fig.axes)):
            return True
        if any(j != i and box.overlaps(other) for j, other in owned):
            return True
    return False


def envelope_indices(x: np.ndarray, y: np.ndarray, columns: int) -> np.ndarray:
    """The samples that draw ``y(x)`` as it looks on ``columns`` pixel columns: in each of
    ``columns`` equal slices of ``x``'s range, the sample of the minimum and the one of the
    maximum (the first of equal ones), with the first and last samples, in time order.

    A line drawn through them covers, in every pixel column at least as wide as a slice, the same
    span as the line through every sample (min to max), and passes through every extreme exactly:
    the global maximum and minimum are among them. ``x`` must be increasing; where ``y`` is not
    finite (a gap in the line), the gap's first and last samples are kept.

    Parameters
    ----------
    x, y : ndarray
        Abscissae (increasing, e.g. time, s) and values.
    columns : int
        Number of slices (at least the pixel columns the axes spans).

    Returns
    -------
    ndarray
        Increasing indices into ``x`` and ``y``.
    """
    n = y.size
    if n <= 4 * columns or not x[-1] > x[0]:
        return np.arange(n)
    finite = np.isfinite(y)
    if not finite.all():  # the finite samples' envelope, and each gap's first and last sample
        inside = np.flatnonzero(finite)
        edges = np.flatnonzero(~finite & (np.r_[finite[1:], False] | np.r_[False, finite[:-1]]))
        kept = inside[envelope_indices(x[inside], y[inside], columns)] if inside.size > 1 else inside
        return np.unique(np.concatenate([[0, n - 1], kept, edges]))
    column = np.minimum(((x - x[0]) * (columns / (x[-1] - x[0]))).astype(np.intp), columns - 1)
    starts = np.flatnonzero(np.r_[True, column[1:] != column[:-1]])
    counts = np.diff(np.r_[starts, n])
    picked = [np.array([0, n - 1])]
    for reduce in (np.minimum, np.maximum):
        extreme = np.repeat(reduce.reduceat(y, starts), counts)
        hits = np.flatnonzero(y == extreme)
        picked.append(hits[np.searchsorted(hits, starts)])  # the first extreme in each slice
    return np.unique(np.concatenate(picked))


def plot_trace(ax, x: np.ndarray, y: np.ndarray, dpi: int = DPI, width_in: float | None = None, **style):
    """``ax.plot(x, y, **style)`` through :func:`envelope_indices` when the trace has many more
    samples than the axes have pixel columns (``width_in`` at ``dpi``; default the figure's width,
    at least the axes' width): the same picture, every extreme kept, drawn in a fraction of the
    time. ``width_in``: the axes' width as it will be saved, inches (at least). Returns the line."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    columns = int(math.ceil((ax.figure.get_figwidth() if width_in is None else width_in) * dpi))
    keep = envelope_indices(x, y, columns)
    (line,) = ax.plot(x[keep], y[keep], **style)
    return line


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
    octave_ticks(ax, float(edges[0]), float(edges[-1]))
    top = max(float(np.nanmax(levels)) if np.any(np.isfinite(levels)) else floor_dB, ax.get_ylim()[1] - 5.0)
    ax.set_ylim(floor_dB, max(top + 5.0, floor_dB + 10.0))
    ax.grid(alpha=0.3)


def octave_ticks(ax, low_Hz: float, high_Hz: float) -> None:
    """Label a logarithmic frequency axis spanning ``low_Hz`` .. ``high_Hz`` at the octave bands'
    nominal centres (IEC 61260-1: 1, 2, 4, 8, 16, 31.5, 63, 125, ... Hz; "1k" for 1000 Hz), no minor
    ticks: the labels a band spectrum is read by (also used for the receptances), and a tenth of
    the ticks matplotlib's log axis makes (most of a spectrum figure's drawing time)."""
    from matplotlib.ticker import FixedFormatter, FixedLocator, NullLocator

    low_n, high_n = (10.0 * math.log10(f / 1000.0) for f in (low_Hz, high_Hz))  # band numbers, 0 at 1 kHz
    numbers = np.arange(math.ceil(low_n / 3.0) * 3, math.floor(high_n / 3.0) * 3 + 1, 3)
    centres = [nominal_centre(float(band_centre(n))) for n in numbers]
    ax.xaxis.set_major_locator(FixedLocator(centres))
    ax.xaxis.set_major_formatter(FixedFormatter([f"{c / 1000:g}k" if c >= 1000 else f"{c:g}" for c in centres]))
    ax.xaxis.set_minor_locator(NullLocator())
    ax.set_xlim(low_Hz, high_Hz)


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
        plot_trace(ax, result.time, result.wheels[wheel].contact_force * 1e-3, lw=0.8)
        ax.axhline(result.statics.contact_force * 1e-3, color="0.6", lw=0.6, ls="--", label="static")
        ax.set_ylabel("contact force (kN)")
        name = result.wheels[wheel].label
        ax.set_title(LABELS.get(model, model) + (f", {name}" if name else ""), fontsize=10, y=1.0)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper right")
    axes[-1, 0].set_xlabel("time (s)")
    margins_layout(fig)
    return save_figure(fig, path, check_layout=True)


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
            plot_trace(ax, result.time, wheel.contact_force * 1e-3, lw=0.7, label=wheel.label)
        ax.set_ylabel("contact force (kN)")
        ax.set_title(f"{vehicle}, {LABELS.get(result.contact_model, result.contact_model)}", fontsize=10, y=1.0)
        ax.legend(fontsize=7, loc="upper right")
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("time (s)")
    margins_layout(fig)
    return save_figure(fig, path, check_layout=True)


def bodies_figure(result, path: Path | list[Path]) -> list[Path]:
    """The vehicle bodies' bounce, pitch and vertical acceleration: see
    :func:`railexu.export.vehicle_bodies.bodies_figure` (imported when first drawn)."""
    from railexu.export.vehicle_bodies import bodies_figure as draw

    return draw(result, path)
