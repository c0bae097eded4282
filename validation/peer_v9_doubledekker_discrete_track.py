"""Peer case v9 (ROSE): a DOUBLEDEKKER coach at 140 km/h on a discretely supported track, Hertz contact.

Peer data: ``../shared/peer-data/vehicle_cases/v9_rose_doubledekker_discrete_track/generated/``
(``vehicle_1coach.csv``): ROSE (b92ff30) run at its own test's set-up
(``tests/test_benchmark_multi_elements.py``) with 1 rail element per sleeper and no irregularity,
*generated* by whoever assembled the peer data (no ROSE test asserts it, and the peer gives no
tolerance). The excitation is the sleeper passing (64.8 Hz) and, beyond x = 89.4 m, a 10x ballast
stiffness step.

The peer's modelling choices reproduced here (case.md):

- rail Euler-Bernoulli, E I = 210e9 x 2.24e-5 N m^2, 54.7 kg/m, free ends; two beam elements per
  sleeper span (railexu's least, ``elements_per_span = 2``; ROSE's run has one, and its own test
  finds 1, 2, 4 and 8 within 1 % of each other); pads 750 MN/m and 750 kN s/m; sleepers 140 kg every 0.6 m;
  ballast 79.2 MN/m and 18 kN s/m (the soft segment);
- ROSE's Rayleigh damping of the whole coupled system, a0 M + a1 K (zeta = 0.02 at 1 and 20 Hz:
  a1 = 3.0316e-4 s, a0 = 0.23935 1/s): a1 k added to every spring's damper (suspensions, pads,
  ballast) and the rail's stiffness-proportional damping a1 K (``rail_loss_factor = a1 omega_ref``),
  a0 m as a damper to ground on every vehicle coordinate (its bounce, pitch with a0 J, wheels);
- Hertz F = (delta/G)^1.5, G = 9.1e-7 m/N^(2/3), i.e. K_H = G^-1.5 (ROSE's soft constant);
- Newmark's average acceleration (generalized-alpha with rho_inf = 1) at ROSE's step 2.5e-4 s;
- the start: ROSE's track is in its static equilibrium under the wheels, but its vehicle state at
  t = 0 is not the vehicle's equilibrium (the bogies 1.2 mm and the carbody 1.1 mm above it: the
  primaries carry 70.5 kN instead of 76.0 kN), so the run starts with a carbody bounce at 1.8 Hz and
  bogie bounce at 30 Hz, lightly damped, that dominate its dynamic force; railexu is run twice,
  from ROSE's start (each body displaced from railexu's equilibrium as ROSE's is from its own) and
  from its own static equilibrium.

Not reproduced: the 10x ballast step (railexu's discrete track has one ballast stiffness), so the
rail here ends at 90 m, where ROSE's stiff segment begins, and the comparison stops while the leading
wheel is 12 m before it (t <= 1.2 s); the pads' 5 kg rod mass and a0 M on the rail and sleepers
(33 N s/m a sleeper against the ballast's 42 kN s/m). The 2-coach file is not compared.

Printed per wheel: mean contact force, RMS and peak-to-peak of its dynamic part over 0.1-1.2 s,
railexu against ROSE, and the carbody and bogie bounce changes. Run from the repository root:
``python -m validation.peer_v9_doubledekker_discrete_track``; says plainly when the peer data is missing.
"""
from __future__ import annotations

import dataclasses
import sys
import time
from pathlib import Path

import numpy as np

ROOTS = [Path(__file__).resolve().parents[2] / "shared" / "peer-data", Path("/work/shared/peer-data")]
CASE = Path("vehicle_cases") / "v9_rose_doubledekker_discrete_track" / "generated" / "vehicle_1coach.csv"
G_HERTZ = 9.1e-7                     # m/N^(2/3), ROSE's
SPEED = 140.0 / 3.6                  # m/s
STEP = 2.50021e-4                    # s, ROSE's
A1, A0 = 3.0316e-4, 0.23935          # s, 1/s: ROSE's Rayleigh constants
GRAVITY = 9.81
LEADING_AXLE = 31.2                  # m at t = 0 (ROSE: coach centre at 20 m)
WINDOW = (0.1, 1.2)                  # s compared
DURATION = 1.25                      # s simulated


def peer_file() -> Path | None:
    for root in ROOTS:
        if (root / CASE).exists():
            return root / CASE
    return None


def track():
    from railexu.track.discrete import DiscreteTrack

    reference = 500.0  # Hz: DiscreteTrack's loss_reference_frequency
    return DiscreteTrack(beam="euler", rail_bending_stiffness=210e9 * 2.24e-5, rail_mass_per_length=7860 * 69.6e-4,
                         rail_loss_factor=A1 * 2 * np.pi * reference, pad_stiffness=750e6,
                         pad_damping=750e3 + A1 * 750e6, sleeper_mass=140.0, sleeper_spacing=0.6,
                         ballast_stiffness=79.2e6, ballast_damping=18e3 + A1 * 79.2e6, sleepers=150,
                         elements_per_span=2, loss_reference_frequency=reference)


def rose_start(path: Path, vehicle) -> dict[str, tuple[float, float]]:
    """How far ROSE's vehicle starts from its own equilibrium, (bounce m, pitch rad) per body in
    railexu's names and signs: ROSE's equilibrium heights are its wheels' less the suspensions'
    static deflections (bogie P/k1, carbody P/k1 + S/k2), its pitch 0; theta_ROSE = -theta (v7);
    ROSE's bogie 2 leads."""
    from railexu.vehicle import primary_static_forces, secondary_static_forces

    rose = np.genfromtxt(path, delimiter=",", names=True, max_rows=1)
    primary = primary_static_forces(vehicle, GRAVITY)[0] / vehicle.primary.stiffness
    secondary = secondary_static_forces(vehicle, GRAVITY)[0] / vehicle.secondary.stiffness
    wheels = {"bogie1": ("c1_wheel1_u", "c1_wheel2_u"), "bogie2": ("c1_wheel3_u", "c1_wheel4_u")}
    out = {}
    for name, peer in (("bogie 1", "bogie2"), ("bogie 2", "bogie1")):
        equilibrium = np.mean([float(rose[w]) for w in wheels[peer]]) - primary
        out[name] = (float(rose[f"c1_{peer}_u"]) - equilibrium, -float(rose[f"c1_{peer}_theta"]))
    all_wheels = np.mean([float(rose[f"c1_wheel{i}_u"]) for i in range(1, 5)])
    out["carbody"] = (float(rose["c1_carbody_u"]) - (all_wheels - primary - secondary), -float(rose["c1_carbody_theta"]))
    return out


def simulate(start_offsets: dict[str, tuple[float, float]] | None = None) -> dict[str, np.ndarray]:
    """railexu's run: time, contact force per wheel (leading first), carbody and bogie bounce.
    ``start_offsets``: each body's bounce (m) and pitch (rad) at t = 0 away from railexu's static
    placement (default: none, the run starts in equilibrium)."""
    import exudyn as exu
    from exudyn.itemInterface import CoordinateSpringDamper, MarkerNodeCoordinate, NodePointGround

    from railexu.model.discrete_track import StaticWheel, add_discrete_track
    from railexu.model.vehicle import add_vehicle
    from railexu.vehicle import Suspension, axle_offsets, load_preset, static_wheel_loads

    esym = exu.symbolic
    preset = load_preset("doubledekker_coach")
    vehicle = dataclasses.replace(
        preset, primary=Suspension(stiffness=preset.primary.stiffness,
                                   damping=preset.primary.damping + A1 * preset.primary.stiffness),
        secondary=Suspension(stiffness=preset.secondary.stiffness,
                             damping=preset.secondary.damping + A1 * preset.secondary.stiffness))
    hertz = G_HERTZ ** -1.5
    container = exu.SystemContainer()
    mbs = container.AddSystem()
    ground = mbs.AddNode(NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
    ground_marker = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=ground, coordinate=0))
    positions = LEADING_AXLE + axle_offsets(vehicle)
    loads = static_wheel_loads(vehicle, GRAVITY)
    items = add_discrete_track(mbs, track(), ground_marker=ground_marker, gravity=GRAVITY,
                               wheels=[StaticWheel(float(p), float(q)) for p, q in zip(positions, loads)],
                               speed=SPEED, travel=SPEED * DURATION + 0.05, receiver_position=60.0)
    deflections = (loads / hertz) ** (2 / 3)
    built = add_vehicle(mbs, vehicle, ground_marker=ground_marker, gravity=GRAVITY,
                        first_axle_position=LEADING_AXLE,
                        wheel_static_displacements=[p.static_rail_displacement - d
                                                    for p, d in zip(items.contact_points, deflections)])
    keep, sensors = [], []
    for wheel, point in zip(built.wheels, items.contact_points):
        connector, kept = point.add_connector(
            mbs, wheel, lambda u, t: esym.Real(hertz) * esym.max(u, esym.Real(0.0)) ** 1.5)
        keep.append(kept)
        sensors.append(point.add_sensors(mbs, connector))
    for name, (bounce, pitch) in (start_offsets or {}).items():
        body = built.bodies[name]  # railexu places it at its unloaded height, the springs preloaded
        mbs.SetNodeParameter(body.node, "initialCoordinates",
                             [0.0, body.static_displacement + bounce, body.static_pitch + pitch])
    for name, body in built.bodies.items():  # ROSE's a0 M: a damper to ground on every coordinate
        coordinates = [(body.vertical_coordinate, body.mass)]
        if not name.startswith("wheel"):
            coordinates.append((2, vehicle.carbody.pitch_inertia if name == "carbody" else vehicle.bogie.pitch_inertia))
        for coordinate, inertia in coordinates:
            marker = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=body.node, coordinate=coordinate))
            mbs.AddObject(CoordinateSpringDamper(markerNumbers=[ground_marker, marker], stiffness=0.0,
                                                 damping=A0 * inertia))
    mbs.Assemble()
    settings = exu.SimulationSettings()
    settings.timeIntegration.numberOfSteps = int(round(DURATION / STEP))
    settings.timeIntegration.endTime = settings.timeIntegration.numberOfSteps * STEP
    settings.timeIntegration.verboseMode = 0
    settings.timeIntegration.newton.useModifiedNewton = True
    settings.timeIntegration.newton.relativeTolerance = 1e-8
    settings.timeIntegration.newton.absoluteTolerance = 1e-6
    settings.timeIntegration.generalizedAlpha.spectralRadius = 1.0
    settings.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    settings.solution.file.write = False
    settings.solution.sensors.writePeriod = STEP
    mbs.SolveDynamic(settings)
    data = {"time": mbs.GetSensorStoredData(sensors[0]["contact_force"])[:, 0]}
    data["force"] = np.array([mbs.GetSensorStoredData(s["contact_force"])[:, 1] for s in sensors])
    for name in ("carbody", "bogie 1", "bogie 2"):
        sensor = built.sensors[f"{name} bounce"]
        data[name] = sensor.values(mbs.GetSensorStoredData(sensor.sensor))
    return data


def compare(ours: dict[str, np.ndarray], path: Path) -> list[tuple[str, float, float]]:
    """(quantity, railexu, ROSE) rows over the window."""
    rose = np.genfromtxt(path, delimiter=",", names=True)
    rows = []
    inside = (ours["time"] >= WINDOW[0]) & (ours["time"] <= WINDOW[1])
    peer_inside = (rose["time_s"] >= WINDOW[0]) & (rose["time_s"] <= WINDOW[1])
    # ROSE's wheel 1 is the rearmost (its x grows to the front): ours leading first is its 4, 3, 2, 1
    for ours_index, peer_index in enumerate((4, 3, 2, 1)):
        force = ours["force"][ours_index][inside]
        peer = rose[f"F_contact_wheel{peer_index}_N"][peer_inside]
        label = f"axle {ours_index + 1}"
        rows.append((f"{label} mean contact force (kN)", force.mean() / 1e3, peer.mean() / 1e3))
        rows.append((f"{label} RMS dynamic force (kN)", np.std(force) / 1e3, np.std(peer) / 1e3))
        rows.append((f"{label} peak-to-peak force (kN)", np.ptp(force) / 1e3, np.ptp(peer) / 1e3))
    # bounce changes from t = 0 (ROSE counts from unloaded springs with the Hertz compression as an
    # offset, railexu from the unloaded configuration: only the changes compare); ROSE's bogie 2 leads
    for name, column in (("carbody", "c1_carbody_u"), ("bogie 1", "c1_bogie2_u"), ("bogie 2", "c1_bogie1_u")):
        history = ours[name] - ours[name][0]
        peer = rose[column] - rose[column][0]
        rows.append((f"{name} bounce range (mm)", np.ptp(history[inside]) * 1e3, np.ptp(peer[peer_inside]) * 1e3))
    return rows


def main() -> int:
    path = peer_file()
    if path is None:
        print(f"peer data missing: {CASE} was not found under {', '.join(str(r) for r in ROOTS)}; "
              "nothing compared")
        return 0
    print(f"v9, one DOUBLEDEKKER coach, {SPEED * 3.6:.0f} km/h, steps of {STEP:g} s; peer: {path} "
          f"(a generated ROSE run, no peer tolerance)")
    print(f"  over {WINDOW[0]}-{WINDOW[1]} s (the leading wheel 12 m or more before ROSE's ballast step)")
    from railexu.vehicle import load_preset

    offsets = rose_start(path, load_preset("doubledekker_coach"))
    print("  ROSE's vehicle at t = 0 away from its equilibrium: " + ", ".join(
        f"{name} {1e3 * bounce:+.3f} mm" for name, (bounce, _) in offsets.items()))
    for label, start in (("from ROSE's start (its bodies off their equilibrium as above)", offsets),
                         ("from railexu's static equilibrium (only the sleeper passing excites)", None)):
        clock = time.perf_counter()
        ours = simulate(start)
        print(f"  railexu {label}, {len(ours['time']) - 1} steps ({time.perf_counter() - clock:.1f} s):")
        print(f"    {'quantity':36s} {'railexu':>10s} {'ROSE':>10s} {'difference':>11s}")
        for name, value, peer in compare(ours, path):
            print(f"    {name:36s} {value:10.4f} {peer:10.4f} {100 * (value / peer - 1):+10.2f} %")
    rose = np.genfromtxt(path, delimiter=",", names=True)
    early = rose["time_s"] <= 0.3
    print(f"  ROSE's own start: carbody bounce {1e3 * rose['c1_carbody_u'][0]:.2f} mm at t = 0, "
          f"{1e3 * rose['c1_carbody_u'][early].min():.2f} mm by 0.3 s; rear bogie {1e3 * rose['c1_bogie1_u'][0]:.2f} "
          f"-> {1e3 * np.median(rose['c1_bogie1_u']):.2f} mm (median); contact force "
          f"{rose['F_contact_wheel1_N'][early].min() / 1e3:.1f}-{rose['F_contact_wheel1_N'][early].max() / 1e3:.1f} kN "
          f"in the first 0.3 s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
