"""Benchmark: what a Timoshenko rail and a floating slab cost per time step, against the ballasted Euler track.

One wheel (907 kg unsprung on a 1.2 MN/m, 4 kN s/m primary spring to a fixed sprung mass, 80 kN
plus its weight, nonlinear Hertz contact, no irregularity) rolls at 100 km/h for ``--steps`` steps
of 1e-5 s over 104 sleepers (62.4 m) of

1. the ballasted track with an Euler rail (6 elements per span): the reference,
2. the same with a Timoshenko rail (12 elements per span, what 0.2 dB to 3 kHz needs),
3. the floating slab (Euler rail, slab of 4 elements per span on the bearing).

Printed: DOFs, wall time per step and the ratio to 1 (same run, same machine). Asserts nothing.

Run from the repository root: ``python -m validation.bench_floating_slab [--steps 2000]``.
"""
from __future__ import annotations

import argparse
import dataclasses
import time

import exudyn as exu
from exudyn.itemInterface import MarkerNodeCoordinate, NodePointGround

from railexu.model.discrete_track import StaticWheel, add_discrete_track
from railexu.model.floating_slab import add_floating_slab_track
from railexu.track.discrete import DiscreteTrack
from railexu.track.slab import FloatingSlab
from validation.discrete_bench_setup import SPEED, STEP, TRACK, add_sprung_wheel, solver_settings

FORCE = 80e3 + 907.0 * 9.81     # N
#: The reference: the benchmarks' track at 6 Euler elements a span (the default is now 4), as the
#: README's numbers (1355 DOFs) were measured.
EULER = dataclasses.replace(TRACK, elements_per_span=6)
TIMOSHENKO = dataclasses.replace(TRACK, beam="timoshenko", rail_shear_stiffness=0.4 * 81e9 * 76.7e-4,
                                 rail_rotary_inertia=7850.0 * 3.055e-5, elements_per_span=12)
SLAB = FloatingSlab(slab_bending_stiffness=36e9 * 1.5 * 0.35**3 / 12, slab_mass_per_length=2500 * 1.5 * 0.35,
                    bearing_stiffness=5e6, bearing_loss_factor=0.2, slab_loss_factor=0.02)


def run(track: DiscreteTrack, slab: FloatingSlab | None, steps: int) -> tuple[int, float]:
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    ground = mbs.AddNode(NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
    gm = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=ground, coordinate=0))
    wheels = [StaticWheel(10.0, FORCE)]
    travel = SPEED * steps * STEP + 0.05
    if slab is None:
        items = add_discrete_track(mbs, track, ground_marker=gm, gravity=9.81, wheels=wheels, speed=SPEED,
                                   travel=travel)
    else:
        items = add_floating_slab_track(mbs, track, slab, gravity=9.81, wheels=wheels, speed=SPEED, travel=travel)
    point = items.contact_points[0]
    connector, _keep = add_sprung_wheel(mbs, point, gm, label="wheel", axle=0, position=10.0, static_force=FORCE)
    point.add_sensors(mbs, connector)
    mbs.Assemble()
    start = time.perf_counter()
    mbs.SolveDynamic(solver_settings(steps * STEP, steps))
    return len(mbs.systemData.GetODE2Coordinates()), (time.perf_counter() - start) / steps


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=2000)
    steps = parser.parse_args().steps
    reference = None
    for label, track, slab in [("ballasted, Euler rail (6/span)", EULER, None),
                               ("ballasted, Timoshenko rail (12/span)", TIMOSHENKO, None),
                               ("floating slab, Euler rail (6/span)", EULER, SLAB)]:
        dofs, per_step = run(track, slab, steps)
        reference = reference or per_step
        print(f"{label:40s}: {dofs:5d} DOFs, {1e3 * per_step:.3f} ms a step, {per_step / reference:.2f} x the ballasted")


if __name__ == "__main__":
    main()
