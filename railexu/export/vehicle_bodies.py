"""The vehicle bodies figure (bodies.png of a run with vehicle bodies): bounce, pitch and vertical
acceleration of every car body and bogie from static equilibrium, readable for one vehicle and for
a whole train (a colour per vehicle, a line style per body, the keys outside the panels)."""
from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

import matplotlib
import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.font_manager import FontProperties
from matplotlib.ticker import MaxNLocator

from railexu.export.figures import DPI, margins_layout, plot_trace, plt, save_figure

#: The rows of :func:`bodies_figure`: (quantity in a body history's name, axis label, units as
#: (name, factor from the history's SI unit, m, rad or m/s^2)): the first unit, or the second where
#: the panel's largest magnitude in the first is below :data:`FINER_UNIT_BELOW`.
BODY_QUANTITIES = (("bounce", "bounce", (("mm", 1e3), ("µm", 1e6))),
                   ("pitch", "pitch", (("mrad", 1e3), ("µrad", 1e6))),
                   ("acceleration", "vertical acceleration", (("m/s²", 1.0), ("mm/s²", 1e3))))
#: A panel whose values all lie within +-0.1 of its unit is drawn in the next finer one (1000 times
#: smaller): its tick labels need no more than two decimals.
FINER_UNIT_BELOW = 0.1
#: The columns of :func:`bodies_figure`, by the first word of a body's name (others: "other bodies").
BODY_KINDS = {"carbody": "car bodies", "bogie": "bogies"}
#: Line styles telling a vehicle's bodies (or points) of one column apart, in their key's order: a
#: full vehicle's column needs three (car body; over bogie 1, 2), an articulated set of N car bodies
#: 3 N, beyond eight they repeat.
BODY_LINESTYLES = ("-", "--", ":", "-.", (0, (7, 2, 1, 2, 1, 2)), (0, (1, 3)), (0, (9, 3)), (0, (3, 1, 1, 1)))
#: "vehicle 3 carbody acceleration over bogie 1": vehicle, body, quantity, point on the body.
_BODY_NAME = re.compile(r"^(?:(vehicle \d+) )?(.+?) (bounce|pitch|acceleration)(.*)$")


@dataclass(frozen=True)
class BodyTrace:
    """One body history of a result as :func:`bodies_figure` draws it.

    Attributes
    ----------
    name : str
        Its key in ``result.bodies``, e.g. ``"vehicle 3 carbody acceleration over bogie 1"``.
    vehicle : str
        ``"vehicle 3"`` (its colour; ``""`` when the name gives none).
    body : str
        The body, or the point on it, within its vehicle: ``"carbody over bogie 1"`` (its line style).
    kind : str
        Its column: ``"car bodies"``, ``"bogies"`` or ``"other bodies"``.
    quantity : str
        Its row: ``"bounce"``, ``"pitch"`` or ``"acceleration"``.
    """

    name: str
    vehicle: str
    body: str
    kind: str
    quantity: str


def body_traces(names) -> list[BodyTrace]:
    """The bounce, pitch and acceleration histories among ``names`` (keys of ``result.bodies``,
    named as :func:`railexu.simulation._bodies` names them), in their order; other names are left out."""
    traces = []
    for name in names:
        match = _BODY_NAME.match(name)
        if match is not None:
            vehicle, body, quantity, point = match.groups()
            kind = BODY_KINDS.get(body.split()[0], "other bodies")
            traces.append(BodyTrace(name=name, vehicle=vehicle or "", body=body + point, kind=kind, quantity=quantity))
    return traces


def vehicle_colours(count: int) -> list:
    """One colour per vehicle: the ten categorical ``tab10`` colours, or for a longer train the
    ``viridis`` map from the leading vehicle (dark) to the last (light)."""
    if count <= 10:
        return list(matplotlib.colormaps["tab10"].colors[:count])
    return [matplotlib.colormaps["viridis"](0.9 * i / (count - 1)) for i in range(count)]


def _fitted_key(fig, renderer, handles, labels, width_px: float, **options):
    """A figure legend of ``handles`` in as many columns as fit in ``width_px``, its rows as full
    as they can be, measured on ``renderer``: (legend, its height, px). The columns are first
    chosen from the labels' widths (a legend's own packing: column after column, each a handle,
    a pad and its widest label, spaces between), so that one legend is mostly the only one made."""
    fontsize, handle, pad, spacing, border = 7.0, 2.6, 0.8, 1.2, 0.4  # pt; the rest in font sizes
    em = fontsize / 72.0 * fig.dpi
    font = FontProperties(size=fontsize)
    text_px = [renderer.get_text_width_height_descent(label, font, ismath=False)[0] for label in labels]

    def packed_px(columns: int) -> float:
        rows = math.ceil(len(labels) / columns)
        widest = [max(text_px[c * rows:(c + 1) * rows], default=0.0) for c in range(columns)]
        return sum(widest) + columns * (handle + pad) * em + (columns - 1) * spacing * em + 2 * border * em

    columns = len(labels)
    while columns > 1 and packed_px(columns) > width_px:
        columns -= 1
    while True:
        columns = math.ceil(len(labels) / math.ceil(len(labels) / columns))  # rows as full as they can be
        key = fig.legend(handles, labels, ncols=columns, fontsize=fontsize, title_fontsize=8, handlelength=handle,
                         handletextpad=pad, columnspacing=spacing, borderpad=border, borderaxespad=0.0, **options)
        box = key.get_window_extent(renderer)
        if box.width <= width_px or columns == 1:
            return key, box.height
        key.remove()
        columns -= 1


def _in_finer_unit_if_small(ax, units) -> str:
    """The unit ``ax``'s lines are drawn in (they were drawn in the first of ``units``): the
    second, the lines rescaled, when every value is within :data:`FINER_UNIT_BELOW` of zero.
    The lines' samples include every extreme (:func:`plot_trace`), so their peak is the trace's."""
    peak = max((float(np.nanmax(np.abs(line.get_ydata()), initial=0.0)) for line in ax.lines), default=0.0)
    if not 0.0 < peak < FINER_UNIT_BELOW:
        return units[0][0]
    ratio = units[1][1] / units[0][1]
    for line in ax.lines:
        line.set_ydata(np.asarray(line.get_ydata()) * ratio)
    ax.relim()
    ax.autoscale_view()
    return units[1][0]


def bodies_figure(result, path: Path | list[Path]) -> list[Path]:
    """Vehicle body motions from static equilibrium: a row of panels per quantity, bounce (mm or
    µm), pitch (mrad or µrad), vertical acceleration (m/s² or mm/s²), a column per kind of body,
    car bodies and bogies (each on its own scale: a bogie moves and accelerates far more than the
    car body on it); the panels share the time axis.

    For a train every vehicle has its colour and every body (or point on it) of a column its line
    style (car body solid, over bogie 1 dashed, ...): a key of vehicles across the top and a key
    of bodies above each column, both outside the panels. A single vehicle's bodies are told
    apart by colour.

    Parameters
    ----------
    result : Result
        With ``time`` (s) and ``bodies`` (histories in m, rad, m/s^2, named ``"vehicle i carbody
        bounce"``, ``"vehicle i bogie j acceleration"``, ..., see :func:`body_traces`).
    path : Path or list of Path
        Where to save (one file per path: PNG, PDF, ...).
    """
    traces = body_traces(result.bodies)
    if not traces:
        raise ValueError("bodies_figure: the result has no vehicle body bounce, pitch or acceleration")
    vehicles = {v: i for i, v in enumerate(dict.fromkeys(t.vehicle for t in traces))}
    kinds = [k for k in BODY_KINDS.values() if any(t.kind == k for t in traces)]
    kinds += [k for k in dict.fromkeys(t.kind for t in traces) if k not in kinds]
    bodies = {kind: {b: j for j, b in enumerate(dict.fromkeys(t.body for t in traces if t.kind == kind))}
              for kind in kinds}
    quantities = [q for q in BODY_QUANTITIES if any(t.quantity == q[0] for t in traces)]
    train = len(vehicles) > 1
    colours = vehicle_colours(len(vehicles))

    def style(j: int, vehicle: int | None = None) -> dict:
        """Of the j-th body of a column: a train's in its vehicle's colour (None: the key's grey)."""
        if train:
            return {"color": "0.25" if vehicle is None else colours[vehicle],
                    "ls": BODY_LINESTYLES[j % len(BODY_LINESTYLES)]}
        return {"color": f"C{j % 10}", "ls": "-"}

    # inches: a panel (2.1) is taller than its longest label, "vertical acceleration (mm/s²)"; the
    # column gap holds the right panels' tick labels (at most six characters) and axis label
    width_in, panel_in, gap_in, column_gap_in, left_in, right_in, bottom_in = 7.0, 2.1, 0.3, 0.9, 0.8, 0.15, 0.5
    panel_width_in = (width_in - left_in - right_in - (len(kinds) - 1) * column_gap_in) / len(kinds)
    fig, axes = plt.subplots(len(quantities), len(kinds), figsize=(width_in, 8.0), sharex=True, squeeze=False)
    fig.set_dpi(DPI)  # the keys are measured at the dpi the figure is saved at
    for row, (quantity, label, units) in enumerate(quantities):
        for column, kind in enumerate(kinds):
            ax = axes[row, column]
            for t in traces:
                if t.quantity == quantity and t.kind == kind:
                    plot_trace(ax, result.time, result.bodies[t.name] * units[0][1], width_in=panel_width_in,
                               lw=0.7, label=t.name, **style(bodies[kind][t.body], vehicles[t.vehicle]))
            if not ax.lines:
                ax.text(0.5, 0.5, f"no {quantity} of {kind}", transform=ax.transAxes, ha="center", fontsize=8)
            ax.set_ylabel(f"{label} ({_in_finer_unit_if_small(ax, units)})")
            ax.yaxis.set_major_locator(MaxNLocator(4))  # at most five ticks: each costs a millisecond
            ax.grid(alpha=0.3)
    axes[0, 0].xaxis.set_major_locator(MaxNLocator(5))  # shared by every panel
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    # the panels above share the bottom row's time axis: theirs is not drawn (its ticks would cost
    # a millisecond each), their time grid is drawn at the bottom row's ticks
    low, high = axes[-1, 0].get_xlim()
    times = [x for x in axes[-1, 0].get_xticks() if low <= x <= high]
    grid = {"colors": matplotlib.rcParams["grid.color"], "linewidths": matplotlib.rcParams["grid.linewidth"],
            "alpha": 0.3, "zorder": 0.5}
    for ax in axes[:-1].flat:
        ax.xaxis.set_visible(False)
        ax.add_collection(LineCollection([[(x, 0.0), (x, 1.0)] for x in times], transform=ax.get_xaxis_transform(),
                                         **grid), autolim=False)

    # the keys, measured; then the room above the panels made for them
    renderer = fig.canvas.get_renderer()
    column_keys = []
    for kind in kinds:
        handles = [plt.Line2D([], [], lw=1.1, **style(j)) for j in bodies[kind].values()]
        column_keys.append(_fitted_key(fig, renderer, handles, list(bodies[kind]),
                                       (panel_width_in + 0.5 * column_gap_in) * DPI, title=kind, loc="upper center",
                                       frameon=False))
    vehicle_key = None
    if train:
        handles = [plt.Line2D([], [], lw=2.0, color=colours[i]) for i in vehicles.values()]
        vehicle_key = _fitted_key(fig, renderer, handles, list(vehicles), (width_in - 0.2) * DPI, loc="upper center")
    pad_in = 0.06
    vehicle_key_in = vehicle_key[1] / DPI + pad_in if vehicle_key else 0.0
    top_in = pad_in + vehicle_key_in + max(height for _, height in column_keys) / DPI + 0.08
    height_in = top_in + len(quantities) * panel_in + (len(quantities) - 1) * gap_in + bottom_in
    fig.set_size_inches(width_in, height_in)
    margins_layout(fig, left_in=left_in, right_in=right_in, bottom_in=bottom_in, top_in=top_in, gap_in=gap_in,
                   column_gap_in=column_gap_in)
    keys_top = 1.0 - (pad_in + vehicle_key_in) / height_in
    for ax, (key, _) in zip(axes[0], column_keys):
        box = ax.get_position()
        key.set_bbox_to_anchor((0.5 * (box.x0 + box.x1), keys_top), transform=fig.transFigure)
    if vehicle_key:
        vehicle_key[0].set_bbox_to_anchor((0.5, 1.0 - pad_in / height_in), transform=fig.transFigure)
    return save_figure(fig, path, check_layout=True)
