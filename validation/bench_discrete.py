"""Benchmark: one coach (4 axles) passing a receiver on the discrete track at 100 km/h, step 1e-5 s.

The coach, per rail: axles at 0, -2.5, -17.5 and -20 m from the leading one (2.5 m axle spacing,
17.5 m bogie spacing), each wheel 907 kg unsprung on a 1.2 MN/m, 4 kN s/m primary spring to a fixed
sprung mass, static contact force 80 kN + the wheel's weight, nonlinear Hertz contact, no
irregularity (the sleeper passing is the excitation). Track: the reference README's ballasted
track on 104 sleepers (62.4 m, 4 beam elements per span, the default). The passage: from the leading wheel 5 m
before the receiver to the last wheel 5 m past it (30 m, 1.08 s, 108,000 steps).

Printed, for the implicit and the predicted contacts (``--coupling``): wall and CPU time of the
build, the solve and the export (every wheel's histories and the receiver to CSV in a temporary
folder, as railexu writes them), the CPU time spent in the Python contact functions (forces,
Jacobian or pre-step, the wheel sensor), and, as a reference in the same run, the time per step of
the same track without wheels; with both, how far the predicted histories are from the implicit
ones. The CPU time is what the run costs without the other jobs of a shared machine (there the wall
time can be several times larger). Asserts nothing (a benchmark, not a test).

Run from the repository root: ``python -m validation.bench_discrete [--fraction 0.1]`` (a fraction
of the passage, for a quick look, on the whole passage's contact path; the times are then also
scaled to the whole passage).
"""
from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import exudyn as exu
import numpy as np
from exudyn.itemInterface import MarkerNodeCoordinate, NodePointGround

from railexu.model.discrete_track import StaticWheel, add_discrete_track
from validation.discrete_bench_setup import SPEED, STEP, TRACK, add_sprung_wheel, solver_settings

AXLES = [0.0, -2.5, -17.5, -20.0]


def settings(duration: float) -> exu.SimulationSettings:
    s = solver_settings(duration, int(round(duration / STEP)))
    s.solution.sensors.writePeriod = STEP
    s.show.computationTime = True
    return s


def build(with_wheels: bool, travel: float, coupling: str = "implicit"):
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    ground = mbs.AddNode(NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
    gm = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=ground, coordinate=0))
    receiver = 0.5 * TRACK.length
    lead = receiver - 5.0
    static_force = 80e3 + 907.0 * 9.81
    positions = [lead + a for a in AXLES] if with_wheels else []
    items = add_discrete_track(mbs, TRACK, ground_marker=gm, gravity=9.81,
                               wheels=[StaticWheel(p, static_force) for p in positions], speed=SPEED,
                               travel=travel + 0.05, receiver_position=receiver, contact_coupling=coupling)
    keep, sensors = [], []
    for i, point in enumerate(items.contact_points):
        _connector, k = add_sprung_wheel(mbs, point, gm, label=f"axle {i + 1}", axle=i, position=positions[i],
                                         static_force=static_force)
        keep.append(k)
    if positions:   # one sensor of every wheel's force, approach, rail and sleeper motion (as railexu runs)
        sensors.append(items.contact_points[0].hub.add_wheel_sensor(mbs, items.sleeper_nodes, TRACK.sleeper_spacing))
    mbs.Assemble()
    return sc, mbs, items, sensors, keep


def timed(mbs, hub, sensor):
    """Re-point the hub's Python functions (forces, Jacobian, pre-step, sensor) to wrappers that
    accumulate their wall time, s."""
    spent = {"contact": 0.0, "jacobian": 0.0, "sensors": 0.0, "calls": 0}

    def wrap(function, key):
        def wrapper(*args):
            start = time.process_time()     # CPU time: the other jobs on a shared machine do not count
            try:
                return function(*args)
            finally:
                spent[key] += time.process_time() - start
                spent["calls"] += key == "contact"
        return wrapper

    if hasattr(hub, "pre_step"):
        hub.wrapped = wrap(hub.pre_step, "contact")
        mbs.SetPreStepUserFunction(hub.wrapped)
    else:
        hub.wrapped = (wrap(hub.force, "contact"), wrap(hub.jacobian, "jacobian"))
        mbs.SetObjectParameter(hub.item, "forceUserFunction", hub.wrapped[0])
        mbs.SetObjectParameter(hub.item, "jacobianUserFunction", hub.wrapped[1])
    hub.wrapped_sensor = wrap(hub._wheel_sensor_function, "sensors")
    mbs.SetSensorParameter(sensor, "sensorUserFunction", hub.wrapped_sensor)
    return spent


def passage(coupling: str, duration: float, scale: float) -> dict:
    """Build, solve and export one passage (or a fraction of it); the times and the histories."""
    from railexu.export.tables import write_csv

    start = time.perf_counter()
    sc, mbs, items, sensors, keep = build(True, 30.0, coupling)     # the whole passage's contact path, always
    hub = items.contact_points[0].hub
    spent = timed(mbs, hub, sensors[0])
    mbs.Assemble()
    build_time = time.perf_counter() - start
    steps = int(round(duration / STEP))
    print(f"{coupling} contacts: coach, 4 axles, {SPEED * 3.6:.0f} km/h, {TRACK.sleepers} sleepers, "
          f"{mbs.systemData.ODE2Size()} ODE2 coordinates, {steps} steps of {STEP:g} s")
    start, cpu = time.perf_counter(), time.process_time()
    mbs.SolveDynamic(settings(duration))
    solve_time, solve_cpu = time.perf_counter() - start, time.process_time() - cpu
    start, cpu = time.perf_counter(), time.process_time()
    wheels = mbs.GetSensorStoredData(sensors[0])
    with tempfile.TemporaryDirectory() as folder:
        for i in range(len(AXLES)):   # the per-wheel time histories railexu writes
            write_csv(Path(folder) / f"wheel_{i}.csv", ["time_s", "force", "approach", "w", "v", "ws", "vs"],
                      [wheels[:, 0]] + [wheels[:, 1 + 6 * i + c] for c in range(6)])
        receiver = [mbs.GetSensorStoredData(number) for number in items.sensors.values()]
        write_csv(Path(folder) / "receiver.csv", ["time_s"] + list(items.sensors),
                  [receiver[0][:, 0]] + [r[:, 1] for r in receiver])
    export_time, export_cpu = time.perf_counter() - start, time.process_time() - cpu
    python = spent["contact"] + spent["jacobian"] + spent["sensors"]
    print(f"  build {build_time:.2f} s, solve {solve_time:.1f} s, export {export_time:.2f} s; whole passage: "
          f"solve {solve_time * scale:.0f} s, total {build_time + (solve_time + export_time) * scale:.0f} s "
          f"(target 60 s)")
    print(f"  CPU time of this process (what the run costs without the other jobs on the machine): solve "
          f"{solve_cpu:.1f} s ({solve_cpu / solve_time:.0%} of the wall time), export {export_cpu:.2f} s; whole "
          f"passage {build_time + (solve_cpu + export_cpu) * scale:.0f} s")
    print(f"  per step (CPU) {1e3 * solve_cpu / steps:.3f} ms: Python contact functions {1e3 * spent['contact'] / steps:.3f} ms "
          f"({spent['calls'] / steps:.1f} calls a step), Jacobian {1e3 * spent['jacobian'] / steps:.3f} ms, "
          f"wheel sensor {1e3 * spent['sensors'] / steps:.3f} ms; the rest, {1e3 * (solve_cpu - python) / steps:.3f} ms, "
          f"is Exudyn (solver and its calls into Python)")
    forces = np.array([wheels[:, 1 + 6 * i] for i in range(len(AXLES))])
    velocity = mbs.GetSensorStoredData(items.sensors["receiver_velocity"])[:, 1]
    print(f"  contact force per wheel: min {forces.min() / 1e3:.2f} kN, max {forces.max() / 1e3:.2f} kN; "
          f"receiver velocity peak {np.abs(velocity).max() * 1e3:.3f} mm/s")
    return dict(solve=solve_time, cpu=solve_cpu, steps=steps, forces=forces, velocity=velocity, time=wheels[:, 0])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fraction", type=float, default=1.0, help="fraction of the passage to run")
    parser.add_argument("--coupling", choices=["implicit", "predicted", "both"], default="both")
    args = parser.parse_args()
    duration = 30.0 / SPEED * args.fraction
    scale = 1.0 / args.fraction
    runs = {c: passage(c, duration, scale) for c in (["implicit", "predicted"] if args.coupling == "both"
                                                     else [args.coupling])}
    # reference in the same run: the track alone, 2 % of the passage
    ref_duration = 0.02 * 30.0 / SPEED
    _sc0, mbs0, *_ = build(False, 0.0)
    start, cpu = time.perf_counter(), time.process_time()
    mbs0.SolveDynamic(settings(ref_duration))
    per_step_ref = (time.perf_counter() - start) / round(ref_duration / STEP)
    cpu_ref = (time.process_time() - cpu) / round(ref_duration / STEP)
    for coupling, run in runs.items():
        print(f"{coupling}: {1e3 * run['solve'] / run['steps']:.3f} ms a step (CPU {1e3 * run['cpu'] / run['steps']:.3f} ms), "
              f"{run['cpu'] / run['steps'] / cpu_ref:.2f} times the track alone in CPU time "
              f"({1e3 * cpu_ref:.3f} ms a step; wall {1e3 * per_step_ref:.3f} ms)")
    if len(runs) == 2:
        a, b = runs["implicit"], runs["predicted"]
        dynamic = np.abs(a["forces"] - a["forces"][:, :1]).max()
        print(f"predicted against implicit: contact force within {np.abs(a['forces'] - b['forces']).max():.1f} N "
              f"({100 * np.abs(a['forces'] - b['forces']).max() / dynamic:.2f} % of the largest dynamic force, "
              f"{dynamic / 1e3:.2f} kN), receiver velocity within "
              f"{100 * np.abs(a['velocity'] - b['velocity']).max() / np.abs(a['velocity']).max():.2f} % of its peak; "
              f"speed-up {a['solve'] / b['solve']:.2f}x")


if __name__ == "__main__":
    main()
