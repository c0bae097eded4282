"""The vehicle bodies figure (bodies.png) is readable for one vehicle and for a train: a row of
panels per quantity, a column per kind of body, each trace identified by a key of vehicles
(colours) and a key of bodies (line styles) outside the panels, every axis with its unit, every
trace drawn through its history's extremes.

The results are small stand-ins (time and bodies, named as a run names them: see the last test,
which draws a real two-coach run), so no test here needs a solve but that one."""
from __future__ import annotations

import re
from types import SimpleNamespace

import numpy as np
import pytest
from matplotlib.colors import to_rgba

from railexu.export import figures
from railexu.export.figures import bodies_figure, layout_clips

#: factor from a history's SI unit (m, rad, m/s^2) to the unit an axis label names (own table).
UNIT_FACTORS = {"mm": 1e3, "µm": 1e6, "mrad": 1e3, "µrad": 1e6, "m/s²": 1.0, "mm/s²": 1e3}
AXIS_LABEL = re.compile(r"^(bounce|pitch|vertical acceleration) \((mm|µm|mrad|µrad|m/s²|mm/s²)\)$")
QUANTITY_OF_LABEL = {"bounce": "bounce", "pitch": "pitch", "vertical acceleration": "acceleration"}


def full_vehicle_names(vehicle: int) -> list[tuple[str, str]]:
    """(name, unit) of a full vehicle's body histories, in a run's order (railexu.simulation)."""
    names = []
    for bogie in (1, 2):
        names += [(f"vehicle {vehicle} bogie {bogie} bounce", "m"), (f"vehicle {vehicle} bogie {bogie} pitch", "rad"),
                  (f"vehicle {vehicle} bogie {bogie} acceleration", "m/s^2")]
    names += [(f"vehicle {vehicle} carbody bounce", "m"), (f"vehicle {vehicle} carbody pitch", "rad"),
              (f"vehicle {vehicle} carbody acceleration over bogie 1", "m/s^2"),
              (f"vehicle {vehicle} carbody acceleration over bogie 2", "m/s^2")]
    return names


def articulated_names(vehicle: int, carbodies: int) -> list[tuple[str, str]]:
    """An articulated set's (carbodies on carbodies + 1 shared bogies)."""
    names = []
    for bogie in range(1, carbodies + 2):
        names += [(f"vehicle {vehicle} bogie {bogie} {q}", u) for q, u in
                  (("bounce", "m"), ("pitch", "rad"), ("acceleration", "m/s^2"))]
    for i in range(1, carbodies + 1):
        names += [(f"vehicle {vehicle} carbody {i} bounce", "m"), (f"vehicle {vehicle} carbody {i} pitch", "rad"),
                  (f"vehicle {vehicle} carbody {i} acceleration over bogie {i}", "m/s^2"),
                  (f"vehicle {vehicle} carbody {i} acceleration over bogie {i + 1}", "m/s^2")]
    return names


def stand_in(names: list[tuple[str, str]], scale: float = 1.0, duration_s: float = 1.0, rate_Hz: float = 5000.0):
    """A result with every named history a sine of its own amplitude and phase and one spike of
    its own at its own sample (its extremes known); ``scale`` times mm, mrad, m/s^2 sizes."""
    time = np.arange(int(duration_s * rate_Hz) + 1) / rate_Hz
    size = {"m": 1e-3, "rad": 1e-3, "m/s^2": 1.0}
    bodies = {}
    for k, (name, unit) in enumerate(names):
        amplitude = scale * size[unit] * (1.0 + 0.1 * k)
        history = amplitude * np.sin(2 * np.pi * (1.0 + 0.37 * k) * time + k)
        history[(97 * k + 13) % time.size] += 1.7 * amplitude * (-1) ** k
        bodies[name] = history
    return SimpleNamespace(time=time, bodies=bodies, body_units=dict(names))


def drawn(result, tmp_path):
    """``bodies_figure(result)`` saved, and the figure as saved (not closed)."""
    kept = []
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(figures.plt, "close", kept.append)
        bodies_figure(result, tmp_path / "bodies.png")
    assert (tmp_path / "bodies.png").stat().st_size > 0
    return kept[0]


@pytest.fixture(scope="module")
def train_of_8(tmp_path_factory):
    result = stand_in([n for v in range(1, 9) for n in full_vehicle_names(v)])
    fig = drawn(result, tmp_path_factory.mktemp("train"))
    yield result, fig
    figures.plt.close(fig)


def data_axes(fig):
    return [ax for ax in fig.axes if ax.lines]


def key_entries(legend) -> dict[str, object]:
    return {text.get_text(): handle for text, handle in zip(legend.get_texts(), legend.legend_handles)}


def test_every_vehicle_and_every_body_of_a_train_of_8_is_in_the_keys(train_of_8):
    _, fig = train_of_8
    texts = {text.get_text() for legend in fig.legends for text in legend.get_texts()}
    assert {f"vehicle {v}" for v in range(1, 9)} <= texts
    assert {"carbody", "carbody over bogie 1", "carbody over bogie 2", "bogie 1", "bogie 2"} <= texts
    assert len(fig.legends) == 3  # a key of vehicles, a key of bodies over each of the two columns
    assert not any(ax.get_legend() for ax in fig.axes)  # no legend inside a panel


def test_each_trace_of_a_train_is_told_by_its_colour_and_line_style(train_of_8):
    # decoding a trace: its colour in the key of vehicles names its vehicle, its line style in
    # the key above its column names its body (and no other entry has the same colour or style)
    result, fig = train_of_8
    vehicle_key = next(legend for legend in fig.legends if "vehicle 1" in key_entries(legend))
    column_keys = [legend for legend in fig.legends if legend is not vehicle_key]
    renderer = fig.canvas.get_renderer()
    decoded = set()
    for ax in data_axes(fig):
        centre = 0.5 * (ax.bbox.x0 + ax.bbox.x1)
        (column_key,) = [k for k in column_keys if k.get_window_extent(renderer).x0 < centre
                         < k.get_window_extent(renderer).x1]
        for line in ax.lines:
            vehicles = [t for t, h in key_entries(vehicle_key).items() if to_rgba(h.get_color()) == to_rgba(line.get_color())]
            styles = [t for t, h in key_entries(column_key).items() if h.get_linestyle() == line.get_linestyle()]
            assert len(vehicles) == 1 and len(styles) == 1, line.get_label()
            quantity = QUANTITY_OF_LABEL[AXIS_LABEL.match(ax.get_ylabel()).group(1)]
            body, point = styles[0].split(" over ") if " over " in styles[0] else (styles[0], None)
            name = f"{vehicles[0]} {body} {quantity}" + (f" over {point}" if point else "")
            assert name == line.get_label()
            decoded.add(name)
    assert decoded == set(result.bodies)  # every history drawn, once


@pytest.mark.parametrize("names", [
    pytest.param(full_vehicle_names(1), id="one coach"),
    pytest.param([n for v in range(1, 33) for n in full_vehicle_names(v)], id="32 coaches"),
    pytest.param(articulated_names(1, 3) + full_vehicle_names(2), id="articulated set and a coach"),
    pytest.param([n for v in (1, 2) for n in full_vehicle_names(v) if "carbody" not in n[0]], id="bogies only"),
])
def test_no_key_covers_a_panel_or_another_key_or_leaves_the_figure(names, tmp_path):
    fig = drawn(stand_in(names), tmp_path)
    renderer = fig.canvas.get_renderer()
    keys = [legend.get_window_extent(renderer) for legend in fig.legends]
    assert keys
    frame = fig.bbox
    for i, key in enumerate(keys):
        assert frame.x0 <= key.x0 and key.x1 <= frame.x1 and frame.y0 <= key.y0 and key.y1 <= frame.y1
        assert not any(key.overlaps(ax.bbox) for ax in fig.axes)
        assert not any(key.overlaps(other) for other in keys[i + 1:])
    assert not layout_clips(fig)  # laid out by the fixed margins, not by tight_layout (blind to keys)
    figures.plt.close(fig)


def test_a_single_vehicle_needs_no_key_of_vehicles_and_its_bodies_differ_in_colour(tmp_path):
    fig = drawn(stand_in(full_vehicle_names(1)), tmp_path)
    assert len(fig.legends) == 2
    assert {fig.legends[0].get_title().get_text(), fig.legends[1].get_title().get_text()} == {"car bodies", "bogies"}
    for ax in data_axes(fig):
        colours = [to_rgba(line.get_color()) for line in ax.lines]
        assert len(set(colours)) == len(colours), ax.get_ylabel()
    figures.plt.close(fig)


def test_every_panel_is_labelled_with_its_quantity_and_unit_and_holds_only_that_quantity(train_of_8):
    _, fig = train_of_8
    panels = data_axes(fig)
    assert len(panels) == 6  # bounce, pitch, acceleration x car bodies, bogies
    for ax in panels:
        match = AXIS_LABEL.match(ax.get_ylabel())
        assert match, ax.get_ylabel()
        quantity = QUANTITY_OF_LABEL[match.group(1)]
        assert all(f" {quantity}" in line.get_label() for line in ax.lines)
    bottom = min(ax.get_position().y0 for ax in panels)
    for ax in panels:
        assert ax.get_xlim() == panels[0].get_xlim()  # one time axis
        if ax.get_position().y0 == bottom:
            assert ax.get_xlabel() == "time (s)" and ax.xaxis.get_visible()


@pytest.mark.parametrize("scale, units", [(1.0, {"mm", "mrad", "m/s²"}), (1e-3, {"µm", "µrad", "mm/s²"})])
def test_each_trace_passes_through_its_historys_extremes_in_its_panels_unit(scale, units, tmp_path):
    # mm-sized motions are drawn in mm, mrad, m/s^2; a thousand times smaller ones (ticks would
    # need five decimals) in µm, µrad, mm/s^2: the label says which, the data follow it exactly
    # (up to the rounding of one multiplication by a power of ten: 1e-12 relative)
    result = stand_in(full_vehicle_names(1) + full_vehicle_names(2), scale=scale)
    fig = drawn(result, tmp_path)
    seen = set()
    for ax in data_axes(fig):
        unit = AXIS_LABEL.match(ax.get_ylabel()).group(2)
        seen.add(unit)
        for line in ax.lines:
            history = result.bodies[line.get_label()] * UNIT_FACTORS[unit]
            x, y = np.asarray(line.get_xdata()), np.asarray(line.get_ydata())
            for extreme in (np.argmax, np.argmin):
                assert y[extreme(y)] == pytest.approx(history[extreme(history)], rel=1e-12)
                assert x[extreme(y)] == result.time[extreme(history)]  # and at its time
            assert y.size < history.size  # drawn through its envelope, not every sample
    assert seen == units
    figures.plt.close(fig)


def test_a_run_of_two_coaches_draws_every_body_history_once(default_data, tmp_path):
    # the real names, from a short run (5 ms): every one drawn once, in a panel of its quantity
    import copy

    from railexu.runner import run_scenario
    from railexu.scenario import parse_scenario

    data = copy.deepcopy(default_data)
    del data["vehicle"]
    data["train"] = {"speed_kmh": 100.0, "vehicles": ["manchester_coach", "manchester_coach"]}
    data["profile"] = {"kind": "harmonic", "amplitude": 10e-6, "wavelength": 0.5}
    data["solver"]["duration"] = 0.005
    data["contact"]["model"] = "nonlinear"
    result = run_scenario(parse_scenario(data)).results["nonlinear"]
    assert len(result.bodies) == 20  # per coach: 2 bogies x 3, carbody bounce, pitch, 2 accelerations
    fig = drawn(result, tmp_path)
    labels = [line.get_label() for ax in data_axes(fig) for line in ax.lines]
    assert sorted(labels) == sorted(result.bodies)
    texts = {text.get_text() for legend in fig.legends for text in legend.get_texts()}
    assert {"vehicle 1", "vehicle 2", "carbody over bogie 2", "bogie 2"} <= texts
    figures.plt.close(fig)
