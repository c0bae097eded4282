"""Long traces are drawn through their per-pixel-column envelope; panels are placed by fixed
margins, and a figure whose labels would be clipped is laid out again."""
from __future__ import annotations

import numpy as np
import pytest

from railexu.export.figures import envelope_indices, layout_clips, margins_layout, plt, save_figure


def brute_force_column_extremes(x, y, columns):
    """Per column of x's range (own loop, one sample at a time): the min and the max."""
    lo, hi = {}, {}
    width = (x[-1] - x[0]) / columns
    for xi, yi in zip(x, y):
        c = min(int((xi - x[0]) / width), columns - 1)
        lo[c] = min(lo.get(c, np.inf), yi)
        hi[c] = max(hi.get(c, -np.inf), yi)
    return lo, hi


@pytest.mark.parametrize("seed", [0, 1])
def test_the_envelope_keeps_every_columns_min_and_max_and_the_global_extremes(seed):
    rng = np.random.default_rng(seed)
    x = np.arange(20001) * 5e-5
    y = 6e4 + 5e3 * np.sin(2 * np.pi * 555 * x) + 1e3 * rng.normal(size=x.size)
    y[rng.integers(x.size)] = 9e4  # a single-sample spike must survive
    columns = 910
    keep = envelope_indices(x, y, columns)
    assert np.all(np.diff(keep) > 0)  # samples of the trace, in time order
    assert keep[0] == 0 and keep[-1] == x.size - 1
    assert keep.size <= 2 * columns + 2 < x.size / 10
    lo, hi = brute_force_column_extremes(x, y, columns)
    column = np.minimum(((x[keep] - x[0]) / ((x[-1] - x[0]) / columns)).astype(int), columns - 1)
    for c in lo:  # the kept samples of each column span exactly its min .. max
        inside = y[keep][column == c]
        assert inside.min() == lo[c] and inside.max() == hi[c]
    assert y[keep].max() == y.max() == 9e4 and y[keep].min() == y.min()


def test_a_short_trace_is_drawn_through_every_sample():
    x = np.linspace(0.0, 1.0, 500)
    np.testing.assert_array_equal(envelope_indices(x, np.sin(x), 910), np.arange(500))


def test_gaps_in_a_trace_stay_gaps():
    # a running RMS is nan before its first whole second: the gap's edges are kept, no line across it
    x = np.arange(50000) * 1e-4
    y = np.sin(40 * x)
    y[:10000] = np.nan
    keep = envelope_indices(x, y, 500)
    assert np.isnan(y[keep][0]) and np.isnan(y[9999]) and 9999 in keep and 10000 in keep
    assert np.nanmax(y[keep]) == y[10000:].max()


def test_fixed_margins_fit_the_run_figures_labels(tmp_path):
    fig, axes = plt.subplots(3, 1, figsize=(7.0, 7.5), sharex=True)
    for ax, label in zip(axes, ("bounce (mm)", "pitch (mrad)", "vertical acceleration (m/s²)")):
        ax.plot([0.0, 8.2], [-1234.5, 1234.5])
        ax.set_ylabel(label)
        ax.set_title("vehicle 1, nonlinear Hertz", fontsize=10)
    axes[-1].set_xlabel("time (s)")
    margins_layout(fig)
    fig.savefig(tmp_path / "a.png")
    assert not layout_clips(fig)
    plt.close(fig)


def test_a_figure_whose_labels_would_be_clipped_is_laid_out_again(tmp_path, monkeypatch):
    from railexu.export import figures

    close = figures.plt.close
    monkeypatch.setattr(figures.plt, "close", lambda fig: None)  # look at it after saving
    fig, ax = plt.subplots(figsize=(4.0, 2.6))
    ax.plot([0.0, 1.0], [-123456789.0, 123456789.0])  # tick labels far wider than the fixed margin
    ax.set_ylabel("a very long quantity name (unit)")
    margins_layout(fig, left_in=0.1)
    fig.savefig(tmp_path / "clipped.png")
    assert layout_clips(fig)
    save_figure(fig, tmp_path / "b.png", check_layout=True)
    assert not layout_clips(fig)  # laid out by tight_layout, saved again
    close(fig)


def test_a_band_spectrum_is_labelled_at_the_octave_nominal_centres_without_minor_ticks(tmp_path):
    from railexu.export.figures import band_levels_plot

    # one-third-octave bands 12.5 Hz .. 5 kHz (exact centres 10^(n/10) kHz, n = -19 .. 7)
    centres = 1000.0 * 10.0 ** (np.arange(-19, 8) / 10.0)
    fig, ax = plt.subplots()
    band_levels_plot(ax, centres, np.full(centres.size, 60.0), 40.0)
    fig.canvas.draw()
    # IEC 61260-1 nominal octave centres inside the drawn span 11.2 .. 5.6 kHz (band edges), read
    # from its table, not computed
    expected = [16, 31.5, 63, 125, 250, 500, 1000, 2000, 4000]
    np.testing.assert_allclose(ax.get_xticks(), expected)
    assert [t.get_text() for t in ax.get_xticklabels()] == ["16", "31.5", "63", "125", "250", "500", "1k",
                                                            "2k", "4k"]
    assert len(ax.get_xticks(minor=True)) == 0
    lo, hi = ax.get_xlim()  # the axis spans exactly the bands drawn
    assert lo == pytest.approx(centres[0] * 10 ** -0.05) and hi == pytest.approx(centres[-1] * 10 ** 0.05)
    plt.close(fig)


def test_a_saved_png_is_the_same_picture_at_any_compression(tmp_path, monkeypatch):
    from matplotlib.image import imread

    from railexu.export import figures

    pictures = []
    for level in (1, 9):
        monkeypatch.setattr(figures, "PNG_COMPRESS_LEVEL", level)
        fig, ax = plt.subplots(figsize=(3.0, 2.0))
        ax.plot([0.0, 1.0], [0.0, 1.0])
        pictures.append(imread(save_figure(fig, tmp_path / f"level{level}.png")[0]))
    np.testing.assert_array_equal(pictures[0], pictures[1])  # zlib is lossless: only the size differs
    assert (tmp_path / "level1.png").stat().st_size > (tmp_path / "level9.png").stat().st_size
