"""A train passing a receiver: 8 Manchester coaches (32 axles) at 100 km/h, the whole passage.

Run from the repository root: ``python -m validation.bench_train [--coaches N] [--duration S]
[--step S] [--out DIR] [--format hdf5|csv] [--newton-tolerance X]``. The scenario is built here (nothing to edit): the coaches coupled
buffer to buffer, the leading axle 15 m before the receiver at t = 0, every wheel with CNOSSOS
cast-iron roughness and a rounded flat (0.9 mm, 80 mm) on vehicle 1 axle 3, each wheel on its own
2-DOF track fitted to the continuous ballasted track (Thompson's set), nonlinear Hertz, the receiver
velocity by convolution. The default duration covers the passage: from the leading axle 15 m
before the receiver to the last axle 15 m past it.

Runs what ``railexu run`` runs (:func:`railexu.runner.run_scenario`, then
:func:`railexu.export.run.write_run`: histories at 20 kHz as HDF5, ``--format csv`` for the
default CSV files, every figure) and prints the wall time of each stage (2-DOF fit, solver,
receiver convolution, analysis, exports), the total, and the wheel-seconds simulated per second of
wall time (wheels x simulated time / wall time).
Issue 10's target: under 60 s for the whole passage on this 2-core machine, solver and exports
together. Not a test: a measurement (the machine is shared; run it when it is idle).

The coaches are solved condensed (:mod:`railexu.model.condensed`) in ``--jobs`` worker processes
(default: ``RAILEXU_JOBS`` or the processors). As references in the same run it also times, over
``--reference`` s of simulated time, the first coach built item by item against condensed (one
process, microseconds per step), and the receiver convolution against the direct sum over every
lag and sample that railexu used before (:func:`direct_band_sum`, two wheels over the same time),
and prints the ratios.
"""
from __future__ import annotations

import argparse
import copy
import os
import tempfile
import time
import tomllib
from pathlib import Path

import numpy as np

from railexu.defaults import default_scenario_path, defaults
from railexu.scenario import parse_scenario, train_of
from railexu.track.kernel import interpolation_stencil
from railexu.vehicle import axle_positions
from railexu.vehicles_apart import jobs_for

SPEED_KMH = 100.0
LEAD_IN = 15.0  # m before the receiver at t = 0, and past it at the end


def scenario(coaches: int, duration: float | None, step: float, output_format: str = "hdf5",
             newton_tolerance: float | None = None):
    """The benchmark scenario (see the module docstring); duration None: the whole passage."""
    with open(default_scenario_path(), "rb") as f:
        data = copy.deepcopy(tomllib.load(f))
    del data["vehicle"], data["bogie"]
    data["train"] = {"speed_kmh": SPEED_KMH, "vehicles": ["manchester_coach"] * coaches,
                     "leading_axle_position": -LEAD_IN,
                     "wheel": [{"vehicle": 1, "axle": 3, "profile": {
                         "kind": "flat", "shape": "rounded", "depth": 0.9e-3, "length": 0.08, "start": 0.5}}]}
    data["profile"] = {"kind": "random", "spectrum": "cnossos_wheel_cast_iron", "seed": 1}
    data["contact"]["model"] = "nonlinear"
    data["receiver"] = {"position": 0.0}
    data["solver"]["step"] = step
    data["solver"]["duration"] = 1.0
    if newton_tolerance is not None:
        data["solver"]["newton_tolerance"] = newton_tolerance
    data["output"] = {"format": output_format}
    probe = parse_scenario(data, base=default_scenario_path().parent)
    if duration is None:
        last = min(float(p.min()) for p in axle_positions(train_of(probe)))
        duration = (LEAD_IN - last) / (SPEED_KMH / 3.6)
    data["solver"]["duration"] = duration
    return parse_scenario(data, base=default_scenario_path().parent)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--coaches", type=int, default=8)
    parser.add_argument("--duration", type=float, default=None, help="s (default: the whole passage)")
    parser.add_argument("--step", type=float, default=1e-5, help="s")
    parser.add_argument("--out", help="results folder (default: a temporary one, removed)")
    parser.add_argument("--jobs", type=int, default=None, help="worker processes (default: RAILEXU_JOBS or the CPUs)")
    parser.add_argument("--format", choices=["csv", "hdf5"], default="hdf5",
                        help='[output] format (default "hdf5", the format for a train: as CSV its histories are '
                             '35 files of 831 MB)')
    parser.add_argument("--newton-tolerance", type=float, default=None,
                        help="[solver] newton_tolerance (default: railexu's, 1e-5)")
    parser.add_argument("--reference", type=float, default=0.2,
                        help="s of simulated time of the same-run references (0: none)")
    args = parser.parse_args(argv)

    from railexu.export.run import write_run
    from railexu.runner import run_scenario

    s = scenario(args.coaches, args.duration, args.step, args.format, args.newton_tolerance)
    if args.jobs is not None:
        os.environ["RAILEXU_JOBS"] = str(args.jobs)
    wheels = s.train.axles
    print(f"{args.coaches} coaches, {wheels} wheels, {s.solver.duration:.2f} s at {s.solver.step:g} s "
          f"({s.solver.number_of_steps:,} steps), newton_tolerance {s.solver.newton_tolerance:g}, "
          f"histories as {s.output.format}", flush=True)
    start = time.perf_counter()
    outcome = run_scenario(s)  # what `railexu run` does before it writes: fit, solve, receiver, analysis
    clock = dict(outcome.stage_seconds)
    clock["run_scenario, not in a stage"] = time.perf_counter() - start - sum(clock.values())
    solver = sum(r.wall_time for r in outcome.results.values())
    jobs = jobs_for(len(s.train.train.vehicles), s.solver.number_of_steps, args.jobs)

    start = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        write_run(outcome, Path(args.out) if args.out else Path(tmp) / "run")
    clock[f"exports (write_run: {s.output.format}, JSON, figures)"] = time.perf_counter() - start

    total = sum(clock.values())
    for name, seconds in clock.items():
        print(f"  {name:40s} {seconds:8.2f} s  ({seconds / total:5.1%})")
    steps = s.solver.number_of_steps
    print(f"    of which Exudyn's SolveDynamic {solver:8.2f} s summed over {jobs} process(es) "
          f"({solver / steps / args.coaches * 1e6:.1f} us a step a coach)")
    print(f"  total {total:.2f} s (target 60 s); {wheels * s.solver.duration / total:.2f} wheel-seconds "
          f"simulated per second of wall time")
    m = outcome.metrics("nonlinear")
    print(f"  peak force {m['max_contact_force_N'] / 1e3:.1f} kN on {m.get('max_contact_force_wheel')}, "
          f"RMS receiver velocity {m['rms_receiver_velocity_m_s'] * 1e3:.2f} mm/s")

    if args.reference > 0:
        references(s, outcome.fit.track, outcome.kernel, args.reference)


def direct_band_sum(band, forces, xi, n_out):
    """The receiver convolution of one kernel band as railexu computed it before: for every lag,
    one gather over every wheel and every sample (the reference of the timing ratio)."""
    dt = band.time_step
    j0 = int(round(band.start_time / dt))
    n_lag = band.values.shape[1]
    before, after = max(j0 + n_lag - 1, 0), max(-j0, 0)
    f = np.pad(forces, ((0, 0), (before, after)), mode="edge")
    head = xi[:, :1] + (xi[:, 1:2] - xi[:, :1]) * np.arange(-before, 0)
    tail = xi[:, -1:] + (xi[:, -1:] - xi[:, -2:-1]) * np.arange(1, after + 1)
    x = np.concatenate([head, xi, tail], axis=1)
    rows, weights = interpolation_stencil(band.distances, x, band.interpolation)
    amplitudes = weights * (f * dt)[..., None]
    out = np.zeros((forces.shape[0], n_out))
    for c in range(n_lag):
        start = before - (j0 + c)
        out += np.sum(amplitudes[:, start:start + n_out] * band.values[rows[:, start:start + n_out], c], axis=-1)
    return out


def references(s, track, kernel, seconds: float) -> None:
    """Same-run references over ``seconds`` of simulated time: the first coach built item by item
    and condensed, and the convolution of two wheels blocked and by the direct sum."""
    import dataclasses

    import exudyn as exu

    from railexu.model.condensed import add_condensed_train
    from railexu.model.train import add_train_on_two_dof_tracks
    from railexu.post import convolution
    from railexu.simulation import solve, wheel_profiles
    from railexu.vehicle import first_axle_positions

    short = dataclasses.replace(s, solver=dataclasses.replace(s.solver, duration=seconds))
    steps = short.solver.number_of_steps
    profiles = wheel_profiles(short, track)
    train = train_of(short)
    print(f"  references over {seconds:g} s ({steps:,} steps), vehicle 1, in this process:")
    timing = {}
    for name, builder in (("items", add_train_on_two_dof_tracks), ("condensed", add_condensed_train)):
        container = exu.SystemContainer()
        mbs = container.AddSystem()
        items = builder(mbs, vehicles=train.vehicles[:1], first_axle_positions=[float(first_axle_positions(train)[0])],
                        track=track, profiles=profiles[:4], contact_model="nonlinear",
                        hertz_constant=short.contact.hertz_constant, speed=short.speed,
                        gravity=short.solver.gravity, support=short.support, slab=short.slab,
                        wheel_radius=short.wheel_radius)
        mbs.Assemble()
        result = solve(mbs, short, items)
        timing[name] = result.wall_time / steps * 1e6
        print(f"    {name:9s} {timing[name]:6.1f} us a step")
    print(f"    condensed / items: {timing['condensed'] / timing['items']:.3f}")
    forces = np.array([w.contact_force for w in result.wheels[:2]])
    positions = np.array([w.position for w in result.wheels[:2]])
    clock = {}
    for name, band_sum in (("blocked", convolution._convolve_band), ("direct", direct_band_sum)):
        original = convolution._convolve_band
        convolution._convolve_band = band_sum
        try:
            start = time.perf_counter()
            convolution.receiver_velocity(result.time, forces, positions, s.receiver.position, kernel,
                                          defaults["post.receiver_output_step"])
            clock[name] = time.perf_counter() - start
        finally:
            convolution._convolve_band = original
        print(f"    convolution {name:8s} {clock[name]:7.3f} s (2 wheels)")
    print(f"    blocked / direct: {clock['blocked'] / clock['direct']:.3f}")


if __name__ == "__main__":
    main()
