"""The stored time histories of a run: decimated to the ``[output]`` sample rate, as CSV per wheel.

Metrics never come from here: they are computed from the full-rate :class:`railexu.simulation.Result`
before anything is written. What is stored (and drawn) is a *view* of the result at the output rate:
every history of every wheel and vehicle body filtered by the anti-alias FIR of
:mod:`railexu.post.decimate` and decimated by the integer q = solver rate / output rate
(:func:`stored_view`); at the full rate (q = 1) the view is the result itself.
"""
from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from railexu.export.tables import write_csv
from railexu.scenario.output import CHANNELS, Output, decimation_factor
from railexu.simulation import WheelHistory

#: The array fields of a wheel's history (every one is decimated in the view, None stays None).
WHEEL_ARRAYS = [f.name for f in dataclasses.fields(WheelHistory) if f.name not in ("label", "static_force")]


@dataclasses.dataclass(kw_only=True)
class StoredRate:
    """How the stored histories relate to the solver's samples.

    Attributes
    ----------
    rate_Hz : float
        Sample rate of the stored histories, Hz.
    solver_rate_Hz : float
        1 / solver step, Hz.
    factor : int
        q = solver_rate_Hz / rate_Hz (1: every solver sample, no filter).
    note : str
        How they were made (the filter), for summary.json and the HDF5 attributes.
    """

    rate_Hz: float
    solver_rate_Hz: float
    factor: int
    note: str


def stored_rate(result, output: Output) -> StoredRate:
    """The stored rate of ``result`` under ``output``: the asked one, or the full rate (q = 1) for a
    run too short for the anti-alias filter (its half-length in samples), said in the note."""
    step = result.step
    rate = output.rate_for(step)
    q = decimation_factor(step, rate)
    if q > 1:
        from railexu.post.decimate import anti_alias_filter

        taps = anti_alias_filter(q).size
        if result.time.size <= taps:
            return StoredRate(rate_Hz=1.0 / step, solver_rate_Hz=1.0 / step, factor=1,
                              note=f"every solver sample: {result.time.size} samples are too few for the "
                                   f"{taps}-tap anti-alias filter of {rate:g} Hz")
        return StoredRate(rate_Hz=1.0 / (step * q), solver_rate_Hz=1.0 / step, factor=q,
                          note=f"linear-phase Kaiser FIR ({taps} taps, zero phase; flat within 0.1 dB to "
                               f"0.4 x {1.0 / (step * q):g} Hz, at least 80 dB down from half of it), "
                               f"every {q}th sample kept")
    return StoredRate(rate_Hz=1.0 / step, solver_rate_Hz=1.0 / step, factor=1, note="every solver sample")


def _decimated(time: np.ndarray, arrays: list[np.ndarray], rate: StoredRate) -> tuple[np.ndarray, list]:
    from railexu.post.decimate import decimate

    if not arrays:
        return time[::rate.factor], []
    time_out, values = decimate(time, list(arrays), rate.rate_Hz)  # the rows as they are: no stacked copy
    return time_out, list(values)


#: Channels that are linear in time (the wheel's position at constant speed): the view keeps every
#: q-th sample as it is. The anti-alias filter (symmetric, unit gain at 0 Hz, the ends continued by
#: odd reflection) passes a straight line unchanged, so this is what it would give, to rounding.
LINEAR_CHANNELS = ("position",)


#: From this many samples to filter (a train's passage: some 270 million, 2.6 s) the view's wheels
#: and bodies are filtered in parallel processes (:func:`stored_view`).
PARALLEL_MIN_SAMPLES = 50_000_000


def stored_view(result, rate: StoredRate, channels: list[str] | None = None, jobs: int | None = None):
    """``result`` at the stored rate: a copy whose time, wheel histories and body histories are
    filtered and decimated (``result`` itself when q = 1). Its metrics are not to be used: they are
    the full-rate result's.

    ``channels``: the wheel histories to decimate (names of :data:`WHEEL_ARRAYS`), the others are
    None in the view (nothing stores or draws them); None: every one. The wheel's position is kept
    every q-th sample without a filter (:data:`LINEAR_CHANNELS`). With at least
    :data:`PARALLEL_MIN_SAMPLES` samples to filter the wheels and bodies are shared among ``jobs``
    processes (default ``RAILEXU_JOBS`` or the processors; :func:`railexu.processes.worker_count`),
    each history filtered as in one process, handed back through shared memory
    (:func:`railexu.processes.map_forked`)."""
    from railexu.processes import map_forked, worker_count

    if rate.factor == 1:
        return result
    wanted = WHEEL_ARRAYS if channels is None else [n for n in WHEEL_ARRAYS if n in channels]

    def wheel_view(wheel):
        names = [n for n in wanted if getattr(wheel, n) is not None and n not in LINEAR_CHANNELS]
        _, values = _decimated(result.time, [getattr(wheel, n) for n in names], rate)
        kept = {n: (getattr(wheel, n)[::rate.factor].copy() if n in wanted and getattr(wheel, n) is not None
                    else None) for n in WHEEL_ARRAYS if n not in names}
        return dataclasses.replace(wheel, **dict(zip(names, values)), **kept)

    def part(span):  # one wheel at a time: bounded memory for a long train
        rows, names = span
        bodies = _decimated(result.time, [result.bodies[n] for n in names], rate)[1]
        return [wheel_view(result.wheels[i]) for i in rows], dict(zip(names, bodies))

    samples = result.time.size * (len(result.wheels) * len(wanted) + len(result.bodies))
    jobs = worker_count(jobs, samples >= PARALLEL_MIN_SAMPLES, max(len(result.wheels), 1))
    spans = list(zip(np.array_split(np.arange(len(result.wheels)), jobs),
                     np.array_split(np.array(list(result.bodies), dtype=object), jobs)))
    parts = map_forked(part, [(rows, list(names)) for rows, names in spans], jobs, shared=True)
    return dataclasses.replace(result, time=result.time[::rate.factor], wheels=[w for p in parts for w in p[0]],
                               bodies={k: v for p in parts for k, v in p[1].items()})


def history_stem(scenario, index: int, wheel) -> str:
    """The name of wheel ``index``'s history: ``time_history``, ``time_history_wheel2``, ... in the
    paper's case; ``time_history_vehicle1_axle2`` (its label) for a ``[train]``."""
    if scenario.train is not None:
        return "time_history_" + wheel.label.replace("vehicle ", "vehicle").replace(" axle ", "_axle")
    return "time_history" if index == 0 else f"time_history_wheel{index + 1}"


def channel_columns(wheel, channels: list[str]) -> tuple[list[str], list[np.ndarray]]:
    """The CSV columns (time first, units in the names) and arrays of ``channels`` of one wheel
    (a channel the wheel has not, such as ``slab_power`` off the slab, is left out)."""
    names = [n for n in channels if getattr(wheel, n) is not None]
    return [CHANNELS[n][0] for n in names], [getattr(wheel, n) for n in names]


def history_tables(view, scenario, folder: Path) -> list[tuple[Path, list[str], list[np.ndarray]]]:
    """The ``time_history*.csv`` tables of ``view`` (path, columns, data), as
    :func:`write_csv_histories` writes them."""
    channels = scenario.output.channels_for(scenario.support)
    tables = []
    for i, wheel in enumerate(view.wheels):
        columns, arrays = channel_columns(wheel, channels)
        tables.append((folder / f"{history_stem(scenario, i, wheel)}.csv", ["time_s", *columns],
                       [view.time, *arrays]))
    return tables


def write_csv_histories(view, scenario, folder: Path) -> list[Path]:
    """One ``time_history*.csv`` per wheel of ``view`` (the stored view of a result): ``time_s`` and
    the ``[output] channels``, numbers as ``%.10g``."""
    return [write_csv(*table) for table in history_tables(view, scenario, folder)]
