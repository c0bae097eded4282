"""A [train]'s vehicles solved condensed (Exudyn's own linear system of a vehicle and its tracks in
one ObjectGenericODE2, the contacts as connectors) and in parallel processes: the same results as
the item model and as a serial run."""
from __future__ import annotations

import copy
import os

import exudyn as exu
import numpy as np
import pytest

from railexu.errors import ScenarioError
from railexu.model.condensed import add_condensed_train
from railexu.model.train import add_train_on_two_dof_tracks
from railexu.scenario import parse_scenario, train_of
from railexu.simulation import resolve_track, simulate, solve, wheel_profiles
from railexu.vehicle import first_axle_positions
from railexu.processes import SHARED_PREFIX, shared_root
from railexu.vehicles_apart import JOBS_VARIABLE, PARALLEL_MIN_VEHICLE_STEPS, jobs_for, run_vehicles_apart

ROUGH = {"kind": "random", "spectrum": "cnossos_wheel_cast_iron", "seed": 1}
FLAT = {"kind": "flat", "shape": "rounded", "depth": 0.9e-3, "length": 0.08, "start": 0.2}


def train_scenario(default_data, *, vehicles=("manchester_coach",), duration=0.05, model="nonlinear",
                   rough=True):
    """Coaches at 100 km/h, cast-iron wheel roughness on every wheel (``rough``; else none) and a
    rounded flat on vehicle 1 axle 1 (struck within the first 10 ms), on the harmonic scenario's
    2-DOF track."""
    data = copy.deepcopy(default_data)
    del data["vehicle"]
    data["train"] = {"speed_kmh": 100.0, "vehicles": list(vehicles),
                     "wheel": [{"vehicle": 1, "axle": 1, "profile": FLAT}]}
    data["profile"] = dict(ROUGH) if rough else {"kind": "none"}
    data["solver"]["duration"] = duration
    data["contact"]["model"] = model
    return parse_scenario(data)


def solved(scenario, builder, model):
    """One vehicle (the first) built by ``builder`` and solved: (Result, the container kept alive)."""
    track = resolve_track(scenario)
    train = train_of(scenario)
    container = exu.SystemContainer()
    mbs = container.AddSystem()
    items = builder(mbs, vehicles=[train.vehicles[0]], first_axle_positions=[float(first_axle_positions(train)[0])],
                    track=track, profiles=wheel_profiles(scenario, track)[:4], contact_model=model,
                    hertz_constant=scenario.contact.hertz_constant, speed=scenario.speed,
                    gravity=scenario.solver.gravity, support=scenario.support, slab=scenario.slab,
                    wheel_radius=scenario.wheel_radius)
    mbs.Assemble()
    return solve(mbs, scenario, items), container


@pytest.mark.parametrize("model", ["nonlinear", "linear"])
def test_the_condensed_coach_gives_the_item_models_histories_within_1e_9(default_data, model):
    # the condensed system neglects only the change of the bodies' lever arms with their pitch
    # (relative size theta^2, 1e-10 here) and rounds differently: every history of every wheel
    # and body agrees within 1e-9 of its own peak (measured: 7e-13 for the contact forces)
    scenario = train_scenario(default_data, model=model)
    items, _ = solved(scenario, add_train_on_two_dof_tracks, model)
    condensed, _ = solved(scenario, add_condensed_train, model)
    assert items.metrics()["max_contact_force_N"] > 1.5 * items.wheels[0].static_force  # the flat struck
    np.testing.assert_array_equal(items.time, condensed.time)
    for a, b in zip(items.wheels, condensed.wheels, strict=True):
        assert a.label == b.label
        for name, history in vars(a).items():
            if isinstance(history, np.ndarray):
                scale = np.max(np.abs(history))
                assert np.max(np.abs(getattr(b, name) - history)) <= 1e-9 * scale, (a.label, name)
    assert items.bodies.keys() == condensed.bodies.keys() and items.body_units == condensed.body_units
    # a body at rest by symmetry (bogie 2's pitch, 1e-20 rad) is judged on its kind's scale: the
    # largest bounce, pitch or acceleration of the vehicle
    for name, history in items.bodies.items():
        unit = items.body_units[name]
        scale = max(np.max(np.abs(h)) for key, h in items.bodies.items() if items.body_units[key] == unit
                    and key.rsplit(" ", 1)[-1] == name.rsplit(" ", 1)[-1])
        assert np.max(np.abs(condensed.bodies[name] - history)) <= 1e-9 * scale, name


def test_a_condensed_coach_without_irregularity_stays_at_its_static_loads(default_data):
    # the generalised force is Exudyn's own at the static placement: equilibrium to rounding
    data = copy.deepcopy(default_data)
    del data["vehicle"]
    data["train"] = {"speed_kmh": 100.0, "vehicles": ["traxx_locomotive"]}
    data["profile"] = {"kind": "none"}
    data["solver"]["duration"] = 0.02
    data["contact"]["model"] = "nonlinear"
    scenario = parse_scenario(data)
    result, _ = solved(scenario, add_condensed_train, "nonlinear")
    for wheel in result.wheels:
        assert np.max(np.abs(wheel.contact_force / wheel.static_force - 1.0)) < 1e-9, wheel.label


def test_the_winkler_contact_keeps_its_connector_sensors_when_condensed(default_data):
    # the winkler law has no numpy form here: its force is the connector's own sensor
    scenario = train_scenario(default_data, duration=0.01, model="winkler", rough=False)
    items, _ = solved(scenario, add_train_on_two_dof_tracks, "winkler")
    condensed, _ = solved(scenario, add_condensed_train, "winkler")
    for a, b in zip(items.wheels, condensed.wheels):
        peak = np.max(np.abs(a.contact_force))
        assert np.max(np.abs(b.contact_force - a.contact_force)) <= 1e-9 * peak


def test_a_train_in_two_processes_equals_the_serial_run_bit_for_bit(default_data):
    # each vehicle's system is the same whichever process solves it
    scenario = train_scenario(default_data, vehicles=("manchester_coach", "traxx_locomotive"), duration=0.01,
                              rough=False)
    serial = simulate(scenario, jobs=1)
    parallel = simulate(scenario, jobs=2)
    assert [w.label for w in parallel.wheels] == [w.label for w in serial.wheels]
    assert len(serial.wheels) == 8
    np.testing.assert_array_equal(parallel.time, serial.time)
    for a, b in zip(serial.wheels, parallel.wheels, strict=True):
        for name, history in vars(a).items():
            if isinstance(history, np.ndarray):
                np.testing.assert_array_equal(getattr(b, name), history, err_msg=f"{a.label} {name}")
    assert serial.bodies.keys() == parallel.bodies.keys()
    for name, history in serial.bodies.items():
        np.testing.assert_array_equal(parallel.bodies[name], history, err_msg=name)


def _jobs_in_a_pool_worker(_):
    return jobs_for(8, 10**9, jobs=2)


def test_inside_a_pool_worker_a_train_is_solved_in_that_process():
    # a parallel sweep's case runs in a daemonic pool worker, which may not start processes of
    # its own: there the vehicles (and a run's tables) stay in the worker, whatever is asked
    import multiprocessing

    with multiprocessing.get_context("fork").Pool(1) as pool:
        assert pool.map(_jobs_in_a_pool_worker, [0]) == [1]
    assert jobs_for(8, 10**9, jobs=2) == 2  # outside a pool the same request gives 2


def shared_folders() -> set[str]:
    """The workers' shared result folders there are now."""
    return {name for name in os.listdir(shared_root()) if name.startswith(SHARED_PREFIX)}


def test_the_workers_hand_back_writable_arrays_and_leave_no_shared_file(default_data):
    # the results come back through files in shared memory, mapped copy-on-write: the arrays
    # must behave as the serial run's (writable, own memory as far as the caller can tell) and
    # the folder must be gone once the run is done
    scenario = train_scenario(default_data, vehicles=("manchester_coach", "manchester_coach"), duration=0.01,
                              rough=False)
    before = shared_folders()
    parallel = simulate(scenario, jobs=2)
    assert shared_folders() == before
    force = parallel.wheels[5].contact_force
    assert force.flags.writeable and force.flags.aligned
    original = force.copy()
    force += 1.0  # a write touches this copy only (copy-on-write pages)
    np.testing.assert_array_equal(force, original + 1.0)


def test_a_result_passes_through_a_shared_file_unchanged(tmp_path):
    # the hand-back of a worker's result (railexu.processes) on its own: arrays of any size and dtype,
    # nested in dataclasses and dicts, come back equal; the file is unlinked once mapped
    from railexu.processes import from_shared_file as _from_shared, to_shared_file as _to_shared

    value = {"a": np.arange(10.0), "b": [np.ones((3, 4), dtype=np.float32), np.array([], dtype=float)],
             "c": np.arange(7, dtype=np.int64)[::2], "label": "vehicle 1 axle 1"}
    back = _from_shared(*_to_shared(value, str(tmp_path / "part.bin")))
    assert list(tmp_path.iterdir()) == []
    np.testing.assert_array_equal(back["a"], value["a"])
    np.testing.assert_array_equal(back["b"][0], value["b"][0])
    assert back["b"][0].dtype == np.float32 and back["b"][1].size == 0
    np.testing.assert_array_equal(back["c"], value["c"])  # a strided view travels in the pickle
    assert back["label"] == value["label"]


def test_the_items_system_is_still_there_for_a_train(default_data):
    # RAILEXU_TRAIN_SYSTEM=items (or system="items") builds every item as before: same numbers
    scenario = train_scenario(default_data, duration=0.01)
    track = resolve_track(scenario)
    profiles = wheel_profiles(scenario, track)
    condensed = run_vehicles_apart(scenario, "nonlinear", track, profiles, jobs=1)
    items = run_vehicles_apart(scenario, "nonlinear", track, profiles, jobs=1, system="items")
    peak = condensed.metrics()["max_contact_force_N"]
    for a, b in zip(items.wheels, condensed.wheels):
        assert np.max(np.abs(a.contact_force - b.contact_force)) <= 1e-9 * peak


def test_the_number_of_processes_follows_the_environment_and_the_runs_size(monkeypatch):
    monkeypatch.delenv(JOBS_VARIABLE, raising=False)
    assert jobs_for(8, 10) == 1  # a short run: one process
    assert jobs_for(8, PARALLEL_MIN_VEHICLE_STEPS) >= 1
    assert jobs_for(3, 10, jobs=8) == 3  # never more than the vehicles
    monkeypatch.setenv(JOBS_VARIABLE, "2")
    assert jobs_for(8, 10) == 2
    assert jobs_for(1, 10**9) == 1


@pytest.mark.parametrize("text", ["two", "0", "-1", "1.5"])
def test_a_bad_number_of_processes_is_refused_naming_the_variable(monkeypatch, text):
    monkeypatch.setenv(JOBS_VARIABLE, text)
    with pytest.raises(ScenarioError, match=JOBS_VARIABLE):
        jobs_for(8, 10)
