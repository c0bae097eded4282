"""An articulated trainset on Jacobs bogies (neighbouring carbodies share a bogie): its natural
frequencies against an independent M/K assembly (scipy eigh), its static loads against the lever
rule and an independent linear solve, ROSE's shared-bogie matrices (peer case v7 B), a scenario,
and a run that stays at rest."""
from __future__ import annotations

import copy
from pathlib import Path

import exudyn as exu
import numpy as np
import pytest
import scipy.linalg
from exudyn.itemInterface import MarkerNodeCoordinate, NodePointGround

from railexu.errors import ScenarioError
from railexu.model.vehicle import add_vehicle
from railexu.runner import run_scenario
from railexu.scenario import parse_scenario
from railexu.vehicle import (
    ArticulatedVehicle,
    BogieFrame,
    Carbody,
    Suspension,
    Wheelset,
    axle_offsets,
    static_wheel_loads,
    vehicle_from_dict,
    vehicle_weight,
)

G = 9.81
_CASE = Path("vehicle_cases") / "v7_rose_vehicle_matrices" / "transcribed"
_PEER_DATA = [Path(__file__).resolve().parents[1].parent / "shared" / "peer-data", Path("/work/shared/peer-data")]

#: A trailer set in the spirit of a TGV's (per rail; plausible round numbers, not a published set):
#: three carbodies of 2 x 14 t on four bogies of 2 x 1.5 t, pivots 18.7 m apart, axles 3 m.
TRAILERS = ArticulatedVehicle(
    carbody=Carbody(mass=14000.0, pitch_inertia=4.5e5, centre_of_mass_offset=0.4), carbodies=3,
    bogie=BogieFrame(mass=1500.0, pitch_inertia=1100.0), wheelset=Wheelset(unsprung_mass=1000.0),
    primary=Suspension(stiffness=1.3e6, damping=1.5e4), secondary=Suspension(stiffness=4.0e5, damping=2.0e4),
    bogie_spacing=18.7, axle_spacing=3.0, overhang=2.0)


def reference_matrices(v: ArticulatedVehicle) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Own assembly of M, K, C per rail. DOFs: carbody i (y, pitch) for i = 0..N-1, then bogie j
    (y, pitch) for j = 0..N, then the 2N+2 wheels, leading first. Pitch nose up: a point d ahead of
    a body's centre rises by y + d pitch. Carbody i's front pivot is on bogie i's centre, its rear
    on bogie i+1's, each with the whole secondary on an end bogie and half of it on a shared one."""
    n = v.carbodies
    size = 2 * n + 2 * (n + 1) + 2 * (n + 1)
    carbody, bogie, wheel = (lambda i: 2 * i), (lambda j: 2 * n + 2 * j), (lambda k: 4 * n + 2 + k)
    springs = []
    e, half, a = v.carbody.centre_of_mass_offset, 0.5 * v.bogie_spacing, 0.5 * v.axle_spacing
    for i in range(n):
        for j, d in ((i, half - e), (i + 1, -half - e)):
            share = 1.0 if j in (0, n) else 0.5
            b = np.zeros(size)
            b[carbody(i)], b[carbody(i) + 1], b[bogie(j)] = 1.0, d, -1.0
            springs.append((b, share * v.secondary.stiffness, share * v.secondary.damping))
    for j in range(n + 1):
        for k, d in ((2 * j, a), (2 * j + 1, -a)):
            b = np.zeros(size)
            b[bogie(j)], b[bogie(j) + 1], b[wheel(k)] = 1.0, d, -1.0
            springs.append((b, v.primary.stiffness, v.primary.damping))
    masses = ([v.carbody.mass, v.carbody.pitch_inertia] * n + [v.bogie.mass, v.bogie.pitch_inertia] * (n + 1)
              + [v.wheelset.unsprung_mass] * (2 * n + 2))
    k = sum(kk * np.outer(b, b) for b, kk, _ in springs)
    c = sum(cc * np.outer(b, b) for b, _, cc in springs)
    return np.diag(masses), k, c


def built(vehicle):
    container = exu.SystemContainer()
    mbs = container.AddSystem()
    ground = mbs.AddNode(NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
    marker = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=ground, coordinate=0))
    items = add_vehicle(mbs, vehicle, ground_marker=marker, gravity=G, first_axle_position=0.0)
    mbs.Assemble()
    return container, mbs, items


def our_order(mbs, items, vehicle) -> tuple[list[int], list[int]]:
    """ODE2 indices in the reference's DOF order, and those of every x."""
    def index(body, coordinate):
        return mbs.GetNodeODE2Index(items.bodies[body].node) + coordinate

    order = [index(f"carbody {i + 1}", c) for i in range(vehicle.carbodies) for c in (1, 2)]
    order += [index(f"bogie {j + 1}", c) for j in range(vehicle.bogies) for c in (1, 2)]
    order += [index(f"wheel {k + 1}", 1) for k in range(2 * vehicle.bogies)]
    return order, [mbs.GetNodeODE2Index(b.node) for b in items.bodies.values()]


def test_the_sets_natural_frequencies_on_a_rigid_track_match_an_independent_assembly():
    _, mbs, items = built(TRAILERS)
    order, horizontal = our_order(mbs, items, TRAILERS)
    bodies = 2 * TRAILERS.carbodies + 2 * TRAILERS.bogies
    frequencies, _ = mbs.ComputeODE2Eigenvalues(constrainedCoordinates=horizontal + order[bodies:],
                                                ignoreAlgebraicEquations=True, convert2Frequencies=True,
                                                useAbsoluteValues=True)
    m, k, _ = reference_matrices(TRAILERS)
    expected = np.sqrt(scipy.linalg.eigh(k[:bodies, :bodies], m[:bodies, :bodies], eigvals_only=True)) / (2 * np.pi)
    print("Hz:", np.round(expected, 3))
    assert len(frequencies) == bodies == 14  # 3 carbodies and 4 bogies, bounce and pitch each
    assert np.sort(frequencies) == pytest.approx(expected, rel=1e-3)  # the 0.1 %
    assert np.sort(frequencies) == pytest.approx(expected, rel=1e-9)  # in fact to rounding


def test_the_built_sets_stiffness_and_damping_equal_the_independent_assembly():
    _, mbs, items = built(TRAILERS)
    order, _ = our_order(mbs, items, TRAILERS)
    m, k, c = mbs.ComputeLinearizedSystem()
    expected = reference_matrices(TRAILERS)
    for name, ours, theirs in zip("MKC", (m, k, c), expected):
        ours = np.asarray(ours)[np.ix_(order, order)]
        # the pitched static placement (micro-radians) adds lever-arm terms of relative size 1e-10
        assert np.max(np.abs(ours - theirs)) <= 1e-8 * np.max(np.abs(theirs)), name


def test_static_wheel_loads_follow_the_lever_rule_and_an_independent_linear_solve():
    loads = static_wheel_loads(TRAILERS, G)
    # the lever rule written out: carbody ends m_c g (1/2 +- e/L); a shared bogie carries two
    v = TRAILERS
    front = v.carbody.mass * G * (0.5 + v.carbody.centre_of_mass_offset / v.bogie_spacing)
    rear = v.carbody.mass * G * (0.5 - v.carbody.centre_of_mass_offset / v.bogie_spacing)
    on_bogie = [front, rear + front, rear + front, rear]
    by_hand = np.repeat([(b + v.bogie.mass * G) / 2 + v.wheelset.unsprung_mass * G for b in on_bogie], 2)
    np.testing.assert_allclose(loads, by_hand, rtol=1e-14)
    # the independent route: wheels held, the bodies' equilibrium K q = f solved, each wheel's
    # load the compression of its primary spring plus its own weight
    m, k, _ = reference_matrices(v)
    bodies = 2 * v.carbodies + 2 * v.bogies
    weights = -G * np.diag(m)
    weights[1:bodies:2] = 0.0  # no weight on the pitch coordinates
    q = np.linalg.solve(k[:bodies, :bodies], weights[:bodies])
    wheel_forces = k[bodies:, :bodies] @ q - weights[bodies:]  # the wheel pushed up by Q balances both
    np.testing.assert_allclose(loads, wheel_forces, rtol=1e-9)
    assert loads.sum() == pytest.approx(vehicle_weight(v, G), rel=1e-14)


def test_axles_stand_two_per_bogie_a_bogie_spacing_apart():
    np.testing.assert_allclose(axle_offsets(TRAILERS), [0.0, -3.0, -18.7, -21.7, -37.4, -40.4, -56.1, -59.1])


def _peer(name: str):
    for root in _PEER_DATA:
        path = root / _CASE / name
        if path.exists():
            return np.loadtxt(path, delimiter=",", skiprows=1 if name.endswith("loads.csv") else 0)
    return None


def test_two_coaches_sharing_a_bogie_match_roses_matrices_and_static_loads():
    expected = {n: _peer(f"shared_{n}.csv") for n in "MKC"}
    loads = _peer("shared_wheel_static_loads.csv")
    if any(v is None for v in expected.values()) or loads is None:
        pytest.skip("peer data v7_rose_vehicle_matrices not found under ../shared/peer-data or /work/shared")
    # ROSE's case B as given (tests/test_train_model.py::set_up_shared_bogie_train): coaches 10 m,
    # bogies 3 m, the shared bogie's secondary counted half in each coach (as railexu does)
    v = ArticulatedVehicle(carbody=Carbody(mass=2000.0, pitch_inertia=800.0), carbodies=2,
                           bogie=BogieFrame(mass=3000.0, pitch_inertia=700.0), wheelset=Wheelset(unsprung_mass=5750.0),
                           primary=Suspension(stiffness=6000.0, damping=4000.0),
                           secondary=Suspension(stiffness=5000.0, damping=3000.0), bogie_spacing=10.0,
                           axle_spacing=3.0)
    _, mbs, items = built(v)

    def index(body, coordinate):
        return mbs.GetNodeODE2Index(items.bodies[body].node) + coordinate

    # ROSE's x runs from our rear to our front: its coach 1 (x = 0) is our carbody 2, its bogie 1
    # (x = -5) our bogie 3 with its wheels at -6.5 (our 6) and -3.5 (our 5), ...; its theta lowers
    # the +x end: theta_ROSE = -theta_ours
    rose = [index("carbody 2", 1), index("carbody 2", 2), index("bogie 3", 1), index("bogie 3", 2),
            index("wheel 6", 1), index("wheel 5", 1), index("bogie 2", 1), index("bogie 2", 2),
            index("wheel 4", 1), index("wheel 3", 1), index("carbody 1", 1), index("carbody 1", 2),
            index("bogie 1", 1), index("bogie 1", 2), index("wheel 2", 1), index("wheel 1", 1)]
    sign = np.array([1, -1, 1, -1, 1, 1, 1, -1, 1, 1, 1, -1, 1, -1, 1, 1], dtype=float)
    m, k, c = mbs.ComputeLinearizedSystem()
    # ROSE omits each carbody's bounce-pitch coupling -sum f k2 d (case.md: +-2.5 k2 here, 0 in its
    # fixture): those entries are compared with the correct value, the others with ROSE's
    coupling = [(0, 1), (1, 0), (10, 11), (11, 10)]
    for name, ours in (("M", m), ("K", k), ("C", c)):
        ours = np.asarray(ours)[np.ix_(rose, rose)] * np.outer(sign, sign)
        theirs = expected[name].copy()
        if name != "M":
            constant = 5000.0 if name == "K" else 3000.0
            for (r, s_), value in zip(coupling, (2.5, 2.5, -2.5, -2.5)):
                assert theirs[r, s_] == 0.0
                theirs[r, s_] = value * constant
        # ROSE's tolerance: relative 1e-6 entry by entry; here 1e-9 of the largest entry
        assert np.max(np.abs(ours - theirs)) < 1e-9 * np.max(np.abs(theirs)), name
    # ROSE's loads are downward (negative), its wheels ordered by x: ours reversed
    np.testing.assert_allclose(static_wheel_loads(v, G)[::-1], -loads[:, 2], rtol=1e-12)


def _scenario_data(default_data, duration, profile=None):
    data = copy.deepcopy(default_data)
    del data["vehicle"]
    table = {"kind": "articulated", "carbodies": 3, "bogie_spacing": 18.7, "axle_spacing": 3.0, "overhang": 2.0,
             "carbody": {"mass": 14000.0, "pitch_inertia": 4.5e5, "centre_of_mass_offset": 0.4},
             "bogie": {"mass": 1500.0, "pitch_inertia": 1100.0}, "wheelset": {"unsprung_mass": 1000.0},
             "primary": {"stiffness": 1.3e6, "damping": 1.5e4},
             "secondary": {"stiffness": 4.0e5, "damping": 2.0e4}}
    data["train"] = {"speed_kmh": 100.0, "vehicles": ["manchester_coach", table]}
    data["profile"] = profile or {"kind": "none"}
    data["solver"]["duration"] = duration
    data["contact"]["model"] = "nonlinear"
    return data


def test_a_scenario_table_gives_the_set_and_a_run_without_irregularity_stays_at_its_static_loads(default_data):
    scenario = parse_scenario(_scenario_data(default_data, 0.02))
    assert scenario.train.train.vehicles[1] == TRAILERS.__class__(**{**TRAILERS.__dict__, "name": "articulated"})
    result = run_scenario(scenario).results["nonlinear"]
    assert len(result.wheels) == 4 + 8
    assert [w.label for w in result.wheels][4:6] == ["vehicle 2 axle 1", "vehicle 2 axle 2"]
    expected = np.concatenate([static_wheel_loads(scenario.train.train.vehicles[0], G), static_wheel_loads(TRAILERS, G)])
    forces = np.array([w.contact_force for w in result.wheels])
    assert np.max(np.abs(forces / expected[:, None] - 1.0)) < 1e-9  # the 1e-9 of the static load
    assert "vehicle 2 carbody 3 pitch" in result.bodies and "vehicle 2 bogie 4 bounce" in result.bodies


def test_a_set_of_one_carbody_is_refused_naming_the_key():
    table = {"kind": "articulated", "carbodies": 1, "bogie_spacing": 18.7, "axle_spacing": 3.0,
             "carbody": {"mass": 1.0, "pitch_inertia": 1.0}, "bogie": {"mass": 1.0, "pitch_inertia": 1.0},
             "wheelset": {"unsprung_mass": 1.0}, "primary": {"stiffness": 1.0, "damping": 0.0},
             "secondary": {"stiffness": 1.0, "damping": 0.0}}
    with pytest.raises(ScenarioError, match=r"\[set\] carbodies = 1: a whole number >= 2"):
        vehicle_from_dict(table, key="[set]")
