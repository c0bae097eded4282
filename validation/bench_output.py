"""Benchmark: what writing a run's results costs against solving it.

Two cases of the built-in single-wheel scenario (railexu/data/harmonic.toml, nonlinear Hertz, step
1e-5 s): 1 s of one wheel, and 16 wheels (a row of 16 wheelsets) for 0.5 s. For each, in this
process: the Exudyn solve (the solver's own wall time); write_run in one process (RAILEXU_JOBS=1),
split into the stored histories (decimation + CSV or HDF5, summary.json: everything write_run does
but the figures) and the figures; write_run's wall time as ``railexu run`` writes (figures and
tables shared among the processors); and, in a fresh process, ``railexu run`` end to end (imports
included). Ratios are against the solve of the same run, so a shared machine's load cancels out as
far as it can. Also printed: matplotlib's floor, an empty axes of the contact-force figure's size
saved as PNG, against the one-wheel solve.

    python -m validation.bench_output                       # this checkout
    PYTHONPATH=/path/to/other/checkout python validation/bench_output.py   # another version

It only uses what every version has (parse_scenario, run_scenario, write_run and the figure
functions write_run calls by name), so the same script times the code before and after a change.
"""
from __future__ import annotations

import argparse
import copy
import os
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

#: The figure functions write_run calls, by their names in railexu.export.run (a version without one
#: skips it): their time is the "figures" column, the rest of write_run the "histories" column.
FIGURES = ("contact_force_figure", "wheel_forces_figure", "bodies_figure", "receiver_velocity_figure",
           "receiver_spectrum_figure", "force_spectrum_figure", "receiver_motion_figure")


def case_data(wheels: int, duration: float, fmt: str | None, figures: bool = True) -> dict:
    from railexu.defaults import harmonic_scenario_path

    with open(harmonic_scenario_path(), "rb") as f:
        data = copy.deepcopy(tomllib.load(f))
    data["solver"]["duration"] = duration
    data["contact"]["model"] = "nonlinear"
    if wheels > 1:
        data["bogie"] = {"wheelsets": wheels}
    if fmt is not None:
        data["output"] = {"format": fmt}
    if not figures:
        data.setdefault("output", {})["figures"] = False
    return data


def toml_text(data: dict) -> str:
    import json

    lines = []
    for section, table in data.items():
        lines.append(f"[{section}]")
        lines += [f"{key} = {json.dumps(value)}" for key, value in table.items()]
    return "\n".join(lines) + "\n"


def time_in_process(data: dict) -> dict[str, float]:
    """solver, stored histories (write_run less figures), figures, s, with ``RAILEXU_JOBS=1`` (one
    process: the split); and ``written``: write_run's wall time as ``railexu run`` writes (its
    figures and tables shared among the processors where it shares them); best of two runs each."""
    import railexu.export.run as run_module
    from railexu.export.run import write_run
    from railexu.runner import run_scenario
    from railexu.scenario import parse_scenario

    spent = {"figures": 0.0}

    def timed(function):
        def wrapper(*args, **kwargs):
            start = time.perf_counter()
            try:
                return function(*args, **kwargs)
            finally:
                spent["figures"] += time.perf_counter() - start
        return wrapper

    def write(outcome, jobs: str | None) -> tuple[float, int]:
        before = os.environ.get("RAILEXU_JOBS")
        if jobs is not None:
            os.environ["RAILEXU_JOBS"] = jobs
        try:
            with tempfile.TemporaryDirectory() as tmp:
                start = time.perf_counter()
                write_run(outcome, Path(tmp) / "out")
                elapsed = time.perf_counter() - start
                size = sum(p.stat().st_size for p in (Path(tmp) / "out").rglob("*") if p.is_file())
        finally:
            if before is None:
                os.environ.pop("RAILEXU_JOBS", None)
            else:
                os.environ["RAILEXU_JOBS"] = before
        return elapsed, size

    originals = {name: getattr(run_module, name) for name in FIGURES if hasattr(run_module, name)}
    best: dict[str, float] = {}
    for attempt in range(2):  # the first also pays the one-time imports and filter design
        outcome = run_scenario(parse_scenario(data))
        solver = sum(r.wall_time for r in outcome.results.values())
        spent["figures"] = 0.0
        for name, function in originals.items():
            setattr(run_module, name, timed(function))
        try:
            serial, size = write(outcome, "1")
        finally:
            for name, function in originals.items():
                setattr(run_module, name, function)
        written, _ = write(outcome, None)
        row = {"solver": solver, "histories": serial - spent["figures"], "figures": spent["figures"],
               "written": written, "bytes": size}
        best = row if attempt == 0 else {k: min(best[k], row[k]) for k in row}
    return best


def time_end_to_end(data: dict) -> float:
    """``railexu run`` of the case in a fresh process, wall time, s (imports included)."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "case.toml"
        path.write_text(toml_text(data))
        start = time.perf_counter()
        done = subprocess.run([sys.executable, "-m", "railexu", "run", str(path), "--out", str(Path(tmp) / "out")],
                              capture_output=True, text=True, env={**os.environ, "MPLBACKEND": "Agg"})
        elapsed = time.perf_counter() - start
        if done.returncode != 0:
            raise RuntimeError(done.stderr)
    return elapsed


def time_help() -> float:
    """``railexu --help`` in a fresh process, best of three, s."""
    best = float("inf")
    for _ in range(3):
        start = time.perf_counter()
        subprocess.run([sys.executable, "-m", "railexu", "--help"], capture_output=True, check=True)
        best = min(best, time.perf_counter() - start)
    return best


def time_empty_figure() -> float:
    """An empty 7 x 2.6 in axes (the contact-force figure's size) saved as PNG at the figures' dpi,
    best of five, s: what any matplotlib figure costs at least."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from railexu.export import figures

    best = float("inf")
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(5):
            start = time.perf_counter()
            fig, _ax = plt.subplots(figsize=(7.0, 2.6))
            fig.savefig(Path(tmp) / "empty.png", dpi=getattr(figures, "DPI", 130))
            plt.close(fig)
            best = min(best, time.perf_counter() - start)
    return best


def main(argv: list[str] | None = None) -> None:
    """Print the table of both cases (and the HDF5 format where this version has it)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--hdf5", action="store_true", help="also time [output] format = \"hdf5\"")
    parser.add_argument("--without-figures", action="store_true", help="also time [output] figures = false")
    args = parser.parse_args(argv)
    import railexu

    print(f"railexu {railexu.__version__} from {Path(railexu.__file__).parent}")
    print(f"railexu --help: {time_help():.3f} s")
    formats = [(None, True)] + ([("hdf5", True)] if args.hdf5 else []) + \
        ([("csv", False)] if args.without_figures else [])
    print("histories, figures: write_run in one process (RAILEXU_JOBS=1); written: write_run as railexu run "
          "writes (figures and tables shared among the processors)")
    print(f"{'case':26s} {'format':17s} {'solver s':>9s} {'histories s':>12s} {'figures s':>10s} "
          f"{'one process':>12s} {'written s':>10s} {'written/solver':>15s} {'MB':>7s} {'railexu run s':>14s}")
    for wheels, duration in ((1, 1.0), (16, 0.5)):
        for fmt, figures in formats:
            data = case_data(wheels, duration, fmt, figures)
            row = time_in_process(data)
            total = time_end_to_end(data)
            exports = row["histories"] + row["figures"]
            label = (fmt or "csv") + ("" if figures else ", no figures")
            if wheels == 1 and figures and fmt is None:
                floor = time_empty_figure()
                print(f"(an empty axes saved as PNG: {floor:.3f} s, {floor / row['solver']:.0%} of this solve)")
            print(f"{f'{wheels} wheel(s) x {duration:g} s':26s} {label:17s} {row['solver']:9.3f} "
                  f"{row['histories']:12.3f} {row['figures']:10.3f} {exports / row['solver']:11.0%} "
                  f"{row['written']:10.3f} {row['written'] / row['solver']:14.0%} "
                  f"{row['bytes'] / 1e6:7.1f} {total:14.2f}")


if __name__ == "__main__":
    main()
