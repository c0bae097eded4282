"""``[output] format = "hdf5"``: one ``histories.h5`` per run, every contact model, wheel and channel.

Layout (HDF5 through h5py; every dataset a 1-D float64 array, its unit in the attribute ``units``
and what it is in ``long_name``, as the CF conventions name them)::

    histories.h5                       attrs: railexu_version, created_utc, sample_rate_Hz,
                                              solver_rate_Hz, decimation_factor, decimation,
                                              command, scenario_sha256, scenario (resolved, JSON)
      /<contact model>/                attrs: contact_model
        time                           s, a dimension scale every channel of the model is attached to
        /<wheel>/                      wheel1, wheel2, ... (the paper's case) or vehicle1_axle1, ...;
                                       attrs: label, wheel_index (1-based), static_contact_force_N;
          time                         a hard link to the model's time (the same dataset)
          contact_force, ...           the [output] channels (N, m, m/s, W)
        /bodies/                       with a [train]: every body history (m, rad, m/s^2)
        /receiver/                     with a [receiver]: time (s), rail_velocity (m/s) and each
                                       wheel's share wheel1, ... (continuous track), or the track's
                                       sensors rail_displacement, rail_acceleration,
                                       sleeper_velocity, sleeper_displacement (discrete track;
                                       slab_velocity, slab_displacement, ground_force_per_length
                                       on a floating slab);
                                       attrs: position_m

MATLAB reads it with ``h5read(file, "/nonlinear/wheel1/contact_force")`` and ``h5readatt``;
Python with h5py, pandas via ``pd.DataFrame({k: g[k][:] for k in g})``, xarray through h5netcdf
(``xr.open_dataset(file, group="nonlinear/wheel1", engine="h5netcdf")``: the time is a netCDF-style
dimension scale, so it is the coordinate). Not compressed: the histories are noise-like doubles,
which shuffle + deflate (level 1) shrank by only a fifth (a train's 440 MB to 353 MB) at 9 s of
writing, half the cost of the train's solver per core; ``h5repack -f GZIP=1`` compresses a file
afterwards for whoever wants it.
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from railexu.scenario.output import CHANNELS

def wheel_group(scenario, index: int, wheel) -> str:
    """The group of wheel ``index``: ``wheel1``, ``wheel2``, ... in the paper's case,
    ``vehicle1_axle2`` (its label) for a ``[train]``."""
    if scenario.train is not None:
        return wheel.label.replace("vehicle ", "vehicle").replace(" axle ", "_axle")
    return f"wheel{index + 1}"


def _dataset(group, name: str, data: np.ndarray, units: str, long_name: str, scale=None):
    data = np.asarray(data, dtype=float)
    ds = group.create_dataset(name, data=data)
    ds.attrs["units"] = units
    ds.attrs["long_name"] = long_name
    if scale is not None:
        ds.dims[0].attach_scale(scale)
    return ds


def _time(group, name: str, time: np.ndarray, long_name: str):
    ds = _dataset(group, name, time, "s", long_name)
    ds.make_scale(name)
    return ds


#: A discrete track's receiver channels beside the velocity: attribute, unit, what it is.
TRACK_RECEIVER_CHANNELS = (
    ("displacement", "m", "vertical rail displacement at the receiver, upward, from the track at rest"),
    ("acceleration", "m/s^2", "vertical rail acceleration at the receiver, upward"),
    ("sleeper_velocity", "m/s", "vertical velocity of the sleeper nearest the receiver, upward"),
    ("sleeper_displacement", "m", "vertical displacement of the sleeper nearest the receiver, upward"),
    ("slab_velocity", "m/s", "vertical velocity of the floating slab under the receiver, upward"),
    ("slab_displacement", "m", "vertical displacement of the floating slab under the receiver, upward"),
    ("ground_force_per_length", "N/m", "force per metre into the ground under the receiver, from the track at rest"),
)


def write_histories_hdf5(path: Path, scenario, views: dict[str, Any], receivers: dict[str, Any],
                         attributes: dict[str, Any]) -> Path:
    """Write ``histories.h5``.

    Parameters
    ----------
    path : Path
        The file to write.
    scenario : Scenario
        The run's scenario (wheel names, ``[output] channels``).
    views : dict of str to Result
        Per contact model, the result at the stored rate (:func:`railexu.export.histories.stored_view`).
    receivers : dict of str to ReceiverVelocity
        Per contact model, the receiver velocity (empty without a receiver).
    attributes : dict
        File attributes (numbers and strings; anything else is stored as JSON text).
    """
    import h5py

    channels = scenario.output.channels_for(scenario.support)
    with h5py.File(path, "w", track_order=True) as f:
        for key, value in attributes.items():
            f.attrs[key] = value if isinstance(value, (str, int, float)) else json.dumps(value)
        for model, view in views.items():
            g = f.create_group(model, track_order=True)
            g.attrs["contact_model"] = model
            time = _time(g, "time", view.time, "time from the start of the run")
            for i, wheel in enumerate(view.wheels):
                w = g.create_group(wheel_group(scenario, i, wheel), track_order=True)
                w.attrs["label"] = wheel.label or f"wheel {i + 1}"
                w.attrs["wheel_index"] = i + 1
                w.attrs["static_contact_force_N"] = float(wheel.static_force)
                w["time"] = time  # a hard link to the model's time (no copy): each wheel group reads alone
                for name in channels:
                    if getattr(wheel, name) is not None:
                        _, unit, what = CHANNELS[name]
                        _dataset(w, name, getattr(wheel, name), unit, what, time)
            if view.bodies:
                b = g.create_group("bodies", track_order=True)
                b["time"] = time
                for name, history in view.bodies.items():
                    _dataset(b, name.replace(" ", "_"), history, view.body_units[name], name, time)
            if model in receivers:
                v = receivers[model]
                r = g.create_group("receiver", track_order=True)
                r.attrs["position_m"] = float(v.receiver_position)
                rt = _time(r, "time", v.time, "time of the receiver velocity")
                _dataset(r, "rail_velocity", v.velocity, "m/s", "vertical rail velocity at the receiver, upward", rt)
                for name, unit, what in TRACK_RECEIVER_CHANNELS:
                    if getattr(v, name, None) is not None:  # a discrete track's own sensors
                        _dataset(r, f"rail_{name}" if name in ("displacement", "acceleration") else name,
                                 getattr(v, name), unit, what, rt)
                for i, share in enumerate(getattr(v, "shares", ())):  # the convolution's per-wheel parts
                    _dataset(r, f"wheel{i + 1}", share, "m/s", f"wheel {i + 1}'s share of the rail velocity", rt)
    return path
