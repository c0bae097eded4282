"""[output]: the stored histories' sample rate, channels and format; metrics from the full rate."""
from __future__ import annotations

import copy
import csv
import json

import numpy as np
import pytest

from railexu.errors import ScenarioError
from railexu.export.run import write_run
from railexu.runner import run_scenario
from railexu.scenario import parse_scenario
from railexu.scenario.output import CHANNELS, DEFAULT_CHANNELS


def scenario(data: dict, **output):
    data = copy.deepcopy(data)
    if output:
        data["output"] = output
    return parse_scenario(data)


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], np.array(rows[1:], dtype=float)


@pytest.fixture
def nonlinear_data(short_data):
    short_data["contact"]["model"] = "nonlinear"
    return short_data


# --- parsing -------------------------------------------------------------------------------------

@pytest.mark.parametrize("step,expected_Hz", [
    (1e-5, 20000.0),   # 100 kHz / 5
    (2e-5, 25000.0),   # 50 kHz / 2: never below 20 kHz
    (1e-4, 10000.0),   # the solver rate is already below 20 kHz: every sample
    (3e-6, 1 / 3e-6 / 16),
])
def test_the_default_rate_is_the_solver_rate_over_the_largest_integer_keeping_20_kHz(default_data, step,
                                                                                    expected_Hz):
    default_data["solver"]["step"] = step
    rate = scenario(default_data).output.sample_rate
    assert rate == pytest.approx(expected_Hz, rel=1e-12)
    assert rate >= min(20000.0, 1 / step) * (1 - 1e-12)


def test_solver_rate_is_every_solver_sample(default_data):
    assert scenario(default_data, sample_rate="solver").output.sample_rate == pytest.approx(1e5, rel=1e-12)


@pytest.mark.parametrize("value", [30000.0, 2e5, 0.0, -1.0, "fast", True])
def test_a_rate_that_does_not_divide_the_solver_rate_is_refused_naming_the_key(default_data, value):
    with pytest.raises(ScenarioError) as exc:
        scenario(default_data, sample_rate=value)
    assert str(exc.value).startswith("[output] sample_rate = ")
    assert "divides the solver rate 100000 Hz" in str(exc.value) and "\n" not in str(exc.value)


@pytest.mark.parametrize("channels,message", [
    (["contact_force", "speed"], 'unknown channel "speed"'),
    (["contact_force", "contact_force"], "a list of distinct channel names"),
    ([], "a list of distinct channel names"),
    ("everything", '"all" or a list'),
    (["slab_power"], '"slab_power" only with [track] support = "slab"'),
])
def test_bad_channels_are_refused_naming_the_key(default_data, channels, message):
    with pytest.raises(ScenarioError) as exc:
        scenario(default_data, channels=channels)
    assert str(exc.value).startswith("[output] channels = ") and message in str(exc.value)


def test_an_unknown_format_is_refused_with_the_formats(default_data):
    with pytest.raises(ScenarioError, match=r'\[output\] format = "parquet": one of "csv", "hdf5"'):
        scenario(default_data, format="parquet")


def test_all_channels_are_every_channel_of_the_track_the_slab_power_only_on_the_slab(default_data):
    assert "slab_power" not in scenario(default_data, channels="all").output.channels
    assert scenario(default_data).output.channels == [c for c in DEFAULT_CHANNELS if c != "slab_power"]


# --- stored histories ----------------------------------------------------------------------------

def test_csv_histories_are_stored_at_20_kHz_and_follow_the_full_rate_signal(nonlinear_data, tmp_path):
    s = scenario(nonlinear_data)
    outcome = run_scenario(s)
    write_run(outcome, tmp_path / "out")
    header, table = read_csv(tmp_path / "out" / "time_history.csv")
    full = outcome.results["nonlinear"]
    # 0.05 s at 1e-5 s: 5001 solver samples, every 5th kept (20 kHz)
    assert len(table) == 1001
    np.testing.assert_allclose(table[:, 0], full.time[::5], rtol=0, atol=1e-12)
    # the force's content (the 555 Hz harmonic and the track resonances, below 2 kHz) lies in the
    # pass band (to 8 kHz, flat within 0.001 dB): the stored samples are the solver's at those
    # times, to the filter ripple and what little lies above 8 kHz; 0.5 % of the dynamic range
    # allows that, where an unfiltered q = 5 subsample error or a shifted sample would be larger
    force = table[:, header.index("contact_force_N")]
    dynamic = np.ptp(full.contact_force)
    inner = slice(30, -30)  # away from the filter's padded ends (127 solver samples each)
    assert np.max(np.abs(force[inner] - full.contact_force[::5][inner])) < 5e-3 * dynamic


def test_the_view_decimates_only_the_asked_channels_and_subsamples_the_position_exactly(nonlinear_data):
    from railexu.export.histories import stored_rate, stored_view
    from railexu.post.decimate import decimate

    s = scenario(nonlinear_data)
    full = run_scenario(s).results["nonlinear"]
    rate = stored_rate(full, s.output)
    view = stored_view(full, rate, ["contact_force", "position"])
    wheel, source = view.wheels[0], full.wheels[0]
    # the position is linear in time: every 5th solver sample, bit for bit, no filter
    np.testing.assert_array_equal(wheel.position, source.position[::5])
    # the filter would give the same line, to rounding (1e-12 m on ~0.1 m: a shifted sample is 2.8e-4 m)
    np.testing.assert_allclose(decimate(full.time, source.position, rate.rate_Hz)[1], wheel.position,
                               rtol=0, atol=1e-12)
    np.testing.assert_array_equal(wheel.contact_force, decimate(full.time, source.contact_force, rate.rate_Hz)[1])
    assert wheel.rail_velocity is None and wheel.irregularity is None


def test_metrics_come_from_the_full_rate_whatever_the_stored_rate(nonlinear_data, tmp_path):
    summaries = {}
    for rate in ("solver", 2000.0):
        outcome = run_scenario(scenario(nonlinear_data, sample_rate=rate))
        write_run(outcome, tmp_path / str(rate))
        summaries[rate] = json.loads((tmp_path / str(rate) / "summary.json").read_text())
        _, table = read_csv(tmp_path / str(rate) / "time_history.csv")
        settled = table[:, 0] >= summaries[rate]["metrics_window"]["start_s"] - 1e-9  # what the metrics cover
        summaries[rate]["stored_max_N"] = table[settled, 1].max()
    for key in ("max_contact_force_N", "min_contact_force_N", "rms_dynamic_force_N"):
        assert summaries["solver"][key] == summaries[2000.0][key]
    # at 2 kHz the 555 Hz harmonic is kept but the peak's sharp start is filtered away: the stored
    # maximum is below the full-rate one, and the summary still gives the full-rate one
    assert summaries[2000.0]["stored_max_N"] < summaries["solver"]["max_contact_force_N"] - 1.0
    assert summaries["solver"]["stored_max_N"] == pytest.approx(summaries["solver"]["max_contact_force_N"],
                                                               rel=1e-6)
    assert summaries[2000.0]["stored_histories"]["decimation_factor"] == 50


def test_the_chosen_channels_are_the_csv_columns_in_their_order(nonlinear_data, tmp_path):
    outcome = run_scenario(scenario(nonlinear_data, channels=["rail_velocity", "contact_force", "irregularity"]))
    write_run(outcome, tmp_path / "out")
    header, _ = read_csv(tmp_path / "out" / "time_history.csv")
    assert header == ["time_s", "rail_velocity_m_s", "contact_force_N", "irregularity_m"]


def test_figures_are_drawn_from_the_stored_histories(nonlinear_data, tmp_path, monkeypatch):
    import railexu.export.run as run_module

    drawn = {}
    real = run_module.contact_force_figure

    def spy(results, path, *args, **kwargs):
        drawn[path.name] = {m: r.time.size for m, r in results.items()}
        return real(results, path, *args, **kwargs)

    monkeypatch.setattr(run_module, "contact_force_figure", spy)
    write_run(run_scenario(scenario(nonlinear_data)), tmp_path / "out")
    assert drawn == {"contact_force.png": {"nonlinear": 1001}}


# --- HDF5 ----------------------------------------------------------------------------------------

def test_hdf5_holds_every_model_wheel_and_channel_with_units_and_the_csv_values(short_data, tmp_path):
    h5py = pytest.importorskip("h5py")
    short_data["bogie"] = {"wheelsets": 2}
    csv_run = run_scenario(scenario(short_data))
    write_run(csv_run, tmp_path / "csv")
    write_run(run_scenario(scenario(short_data, format="hdf5")), tmp_path / "h5")
    assert not list((tmp_path / "h5").rglob("time_history*.csv"))
    with h5py.File(tmp_path / "h5" / "histories.h5", "r") as f:
        assert list(f) == ["nonlinear", "linear"]
        assert f.attrs["sample_rate_Hz"] == 20000.0 and f.attrs["decimation_factor"] == 5
        assert json.loads(f.attrs["scenario"])["solver"]["step"] == 1e-5
        for model in ("nonlinear", "linear"):
            g = f[model]
            assert g["time"].attrs["units"] == "s"
            assert list(g) == ["time", "wheel1", "wheel2"]
            for w, name in enumerate(["time_history", "time_history_wheel2"]):
                header, table = read_csv(tmp_path / "csv" / model / f"{name}.csv")
                wheel = g[f"wheel{w + 1}"]
                assert wheel.attrs["label"] and wheel.attrs["wheel_index"] == w + 1
                assert list(wheel) == ["time"] + [c for c in DEFAULT_CHANNELS if c != "slab_power"]
                assert wheel["time"] == g["time"]  # a hard link: the same dataset
                for channel in list(wheel)[1:]:
                    column, unit, _ = CHANNELS[channel]
                    assert wheel[channel].attrs["units"] == unit
                    # the CSV keeps 10 significant digits of the same numbers
                    np.testing.assert_allclose(wheel[channel][:], table[:, header.index(column)],
                                               rtol=1e-9, atol=1e-9 * np.abs(table[:, header.index(column)]).max())
                    assert wheel[channel].dims[0][0] == g["time"]  # the time is its dimension scale


def test_xarray_reads_a_wheel_group_with_its_time_as_coordinate(nonlinear_data, tmp_path):
    xr = pytest.importorskip("xarray")
    pytest.importorskip("h5netcdf")
    outcome = run_scenario(scenario(nonlinear_data, format="hdf5"))
    write_run(outcome, tmp_path / "out")
    with xr.open_dataset(tmp_path / "out" / "histories.h5", group="nonlinear/wheel1", engine="h5netcdf") as ds:
        np.testing.assert_allclose(ds["time"].values, outcome.results["nonlinear"].time[::5], rtol=0, atol=1e-12)
        assert ds["contact_force"].dims == ("time",) and ds["contact_force"].attrs["units"] == "N"
        assert float(ds["contact_force"].max()) == pytest.approx(outcome.results["nonlinear"].contact_force.max(),
                                                                 rel=1e-3)


def test_figures_false_writes_the_tables_and_no_figure(short_data, tmp_path):
    write_run(run_scenario(scenario(short_data, figures=False)), tmp_path / "out")
    written = sorted(p.relative_to(tmp_path / "out").as_posix() for p in (tmp_path / "out").rglob("*") if p.is_file())
    assert not [p for p in written if p.endswith(".png")]
    assert "nonlinear/summary.json" in written and "linear/time_history.csv" in written


def test_figures_must_be_true_or_false(default_data):
    with pytest.raises(ScenarioError, match=r"\[output\] figures = 1: true or false"):
        scenario(default_data, figures=1)


def test_a_trains_wheels_and_bodies_are_named_in_the_hdf5_file(default_data, tmp_path):
    h5py = pytest.importorskip("h5py")
    data = copy.deepcopy(default_data)
    del data["vehicle"]
    data["train"] = {"speed_kmh": 100.0, "vehicles": ["manchester_coach"]}
    data["solver"]["duration"] = 0.01
    data["contact"]["model"] = "nonlinear"
    outcome = run_scenario(scenario(data, format="hdf5"))
    write_run(outcome, tmp_path / "out")
    with h5py.File(tmp_path / "out" / "histories.h5", "r") as f:
        g = f["nonlinear"]
        assert list(g) == ["time", "vehicle1_axle1", "vehicle1_axle2", "vehicle1_axle3", "vehicle1_axle4", "bodies"]
        assert g["vehicle1_axle3"].attrs["label"] == "vehicle 1 axle 3"
        bodies = outcome.results["nonlinear"].body_units
        assert sorted(g["bodies"]) == sorted(["time", *(name.replace(" ", "_") for name in bodies)])
        for name, unit in bodies.items():
            assert g["bodies"][name.replace(" ", "_")].attrs["units"] == unit
            assert g["bodies"][name.replace(" ", "_")].shape == g["time"].shape == (201,)


def test_a_trains_view_filtered_in_two_processes_is_the_serial_view_bit_for_bit(default_data):
    # a train's wheels and bodies are filtered in groups in parallel processes (each history by
    # itself, handed back through shared memory): the same arrays as in one process
    from railexu.export.histories import stored_rate, stored_view
    from railexu.export.run import drawn_or_stored

    data = copy.deepcopy(default_data)
    del data["vehicle"]
    data["train"] = {"speed_kmh": 100.0, "vehicles": ["manchester_coach", "manchester_coach"]}
    data["solver"]["duration"] = 0.02
    data["contact"]["model"] = "nonlinear"
    s = scenario(data)
    full = run_scenario(s).results["nonlinear"]
    rate, channels = stored_rate(full, s.output), drawn_or_stored(s)
    serial, parallel = stored_view(full, rate, channels, jobs=1), stored_view(full, rate, channels, jobs=2)
    np.testing.assert_array_equal(parallel.time, serial.time)
    assert [w.label for w in parallel.wheels] == [w.label for w in serial.wheels] and len(serial.wheels) == 8
    for a, b in zip(serial.wheels, parallel.wheels, strict=True):
        for name, history in vars(a).items():
            if isinstance(history, np.ndarray):
                np.testing.assert_array_equal(getattr(b, name), history, err_msg=f"{a.label} {name}")
    assert list(parallel.bodies) == list(serial.bodies)
    for name, history in serial.bodies.items():
        np.testing.assert_array_equal(parallel.bodies[name], history, err_msg=name)
