"""Peer case v6 (UVEC, StemVibrations/vehicle_models ec0d8bb): two full coaches on a 250 m bridge beam.

Peer data: ``../shared/peer-data/vehicle_cases/v6_uvec_two_coaches_on_beam/generated/``. The peer's
own expected file (``expected_data_test_two_wagons.json``) is missing from the snapshot; what is
there was *generated* by re-running the peer test. What v6 checks (case.md): two independent full
coaches (carbody and bogie bounce and pitch, 8 wheels) on a simply supported 250 m Euler beam with
a very soft linear contact (k_c = 1.0989e4 N/m), staggered Newmark at dt = 0.01775 s, the coaches
starting on the undeformed beam.

What railexu can compare, and does here: the vehicle side. The peer's parameters (per rail, as the
test gives them): carbody 25,000 kg and 564,400 kg m^2, bogies at -+9.95 m with secondary
2.708e6 N/m and 6.4e4 N s/m, bogie 3000 kg and 155 kg m^2, wheels at -+1.25 m with primary 4.8e6 N/m
and 250 N s/m, wheelset 1500 kg, g = 9.81; the second coach's first axle 3.0 m behind the first
coach's last. Compared: every wheel's position at t = 0, the static wheel loads, and the static
state of a coach on rigid wheels (railexu's builder, checked by Exudyn's static solver with the wheels
held at 0) against the peer's state before its first step (carbody -61.12 mm, bogies -15.84 mm below
their unloaded heights: the suspensions' static deflections).

Not compared, said plainly: the beam and the coupled dynamics. railexu has no simply supported
bridge beam (its tracks are the per-wheel 2-DOF track and the discretely supported rail), and the
peer's soft contact, sudden start on the undeformed beam and coarse step make the dynamics a
regression of its own scheme, not a converged solution (case.md).

Run from the repository root: ``python -m validation.peer_v6_two_coaches_on_beam``.
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

ROOTS = [Path(__file__).resolve().parents[2] / "shared" / "peer-data", Path("/work/shared/peer-data")]
CASE = Path("vehicle_cases") / "v6_uvec_two_coaches_on_beam" / "generated"
GRAVITY = 9.81
PEER_POSITIONS = [0.0, 2.5, 19.9, 22.4, 25.4, 27.9, 47.8, 50.3]  # m, UVEC's loc_vehicle (its x grows rearward)


def coach():
    from railexu.vehicle import BogieFrame, Carbody, FullVehicle, Suspension, Wheelset

    return FullVehicle(carbody=Carbody(mass=25000.0, pitch_inertia=564400.0), bogie=BogieFrame(mass=3000.0,
                       pitch_inertia=155.0), wheelset=Wheelset(unsprung_mass=1500.0),
                       primary=Suspension(stiffness=4.8e6, damping=250.0),
                       secondary=Suspension(stiffness=2.708e6, damping=6.4e4), bogie_spacing=19.9, axle_spacing=2.5,
                       name="uvec_coach")


def static_state() -> dict[str, float]:
    """Coach 1 on rigid wheels at 0: how far Exudyn's static solver moves the builder's placement
    (m, every body), and the suspensions' static compressions (m): railexu places the bodies at
    their unloaded heights and preloads each spring through its offset (the compression it carries
    at equilibrium), so a body's height below its unloaded position is the sum of the compressions
    under it."""
    import exudyn as exu
    from exudyn.itemInterface import CoordinateConstraint, MarkerNodeCoordinate, NodePointGround

    from railexu.model.vehicle import add_vehicle

    container = exu.SystemContainer()
    mbs = container.AddSystem()
    ground = mbs.AddNode(NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
    marker = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=ground, coordinate=0))
    items = add_vehicle(mbs, coach(), ground_marker=marker, gravity=GRAVITY, first_axle_position=0.0)
    for wheel in items.wheels:
        mbs.AddObject(CoordinateConstraint(markerNumbers=[marker, wheel.marker]))
    mbs.Assemble()
    before = np.array(mbs.systemData.GetODE2Coordinates())
    settings = exu.SimulationSettings()
    settings.staticSolver.verboseMode = 0
    settings.solution.file.write = False
    mbs.SolveStatic(settings)
    moved = float(np.max(np.abs(np.array(mbs.systemData.GetODE2Coordinates()) - before)))
    compression = {name: float(mbs.GetObject(item)["offset"][1]) for name, item in items.suspensions.items()}
    return {"moved": moved, "primary": compression["primary 1"], "secondary": compression["secondary 1"],
            "all_primaries_equal": float(np.ptp([v for k, v in compression.items() if k.startswith("primary")])),
            "all_secondaries_equal": float(np.ptp([v for k, v in compression.items() if k.startswith("secondary")]))}


def main() -> int:
    from railexu.vehicle import Train, axle_positions, static_wheel_loads

    folder = next((root / CASE for root in ROOTS if (root / CASE / "vehicle_state_after_step.csv").exists()), None)
    if folder is None:
        print(f"peer data missing: {CASE} was not found under {', '.join(str(r) for r in ROOTS)}; nothing compared")
        return 0
    peer_state = np.genfromtxt(folder / "vehicle_state_after_step.csv", delimiter=",", names=True, max_rows=1)
    peer_forces = np.genfromtxt(folder / "contact_force.csv", delimiter=",", skip_header=1, max_rows=1)[1:]
    print(f"v6, two UVEC coaches; peer: {folder} (generated by re-running the peer test; its own file is "
          f"missing)")
    # UVEC's x grows towards our rear: its coach 1 (0 .. 22.4 m) is our second coach, 3.0 m behind
    train = Train(vehicles=(coach(), coach()), coupler_distances=(3.0,), leading_axle_position=47.8)
    ours = np.concatenate(axle_positions(train))[::-1]
    peer = np.array(PEER_POSITIONS)
    print(f"  wheel positions at t = 0 (m, rear first): railexu {np.round(ours, 6).tolist()}")
    print(f"                                           peer    {PEER_POSITIONS}")
    print(f"    coach at 0-22.4 m: max difference {np.max(np.abs(ours[:4] - peer[:4])):.1e} m; the other: "
          f"{np.round(peer[4:] - ours[4:], 6).tolist()} m: the peer's wheels at 47.8 and 50.3 m do not follow "
          f"from its own geometry (coach centre 36.6 m, bogies -+9.95 m, wheels -+1.25 m give 45.3 and 47.8 m)")
    loads = np.concatenate([static_wheel_loads(v, GRAVITY) for v in train.vehicles])
    print(f"  static wheel loads (N): railexu {loads.min():.4f}-{loads.max():.4f}, peer (contact force of step 0) "
          f"{peer_forces.min():.4f}-{peer_forces.max():.4f}; max difference {np.max(np.abs(loads - peer_forces)):.2e} N")
    state = static_state()
    bogie = -state["primary"]
    carbody = -(state["primary"] + state["secondary"])
    print(f"  static state on rigid wheels: Exudyn's static solver moves the builder's placement by {state['moved']:.1e} m;")
    for name, value, column in (("carbody", carbody, "c1_carbody_u"), ("bogie", bogie, "c1_bogie1_u")):
        reference = float(peer_state[column])
        print(f"    {name} static displacement from its unloaded height: railexu {1e3 * value:.6f} mm, peer {1e3 * reference:.6f} mm, "
              f"difference {abs(value - reference):.1e} m")
    print(f"    (all four primaries alike to {state['all_primaries_equal']:.1e} m, both secondaries to "
          f"{state['all_secondaries_equal']:.1e} m)")
    print("  not compared: the 250 m beam and the coupled dynamics (railexu has no simply supported bridge beam)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
