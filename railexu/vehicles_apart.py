"""Vehicles that do not interact, each solved in an Exudyn system of its own, in parallel processes.

On per-wheel tracks the vehicles of a train share nothing, so one system of the whole train
(:func:`railexu.simulation.build`) and one system per vehicle are the same model; but each Newton
step may refactorise the system's dense Jacobian, at a cost growing with the cube of its size
(eight 18-DOF coaches are far cheaper than one 144-DOF train), and separate systems can be solved
at the same time. :func:`run_vehicles_apart` does both:

- a ``[train]``'s vehicles are built condensed (:mod:`railexu.model.condensed`: Exudyn's own
  linear system of the vehicle and its tracks in one ``ObjectGenericODE2``, the contacts as
  usual; the same results within 1e-9 of the peak force, about three times faster); the paper's
  row of wheels (no ``[train]``) is built item by item, unchanged;
- with ``jobs > 1`` the vehicles are shared among that many forked worker processes that inherit
  the scenario and profiles (:func:`railexu.processes.map_forked`), and the results merged in
  train order: the same numbers as a serial run, bit for bit (each vehicle's system is the same,
  only the process differs).

``jobs`` defaults to the environment variable ``RAILEXU_JOBS`` (a whole number >= 1), else to the
processors this process may use when the run is long enough to be worth a process (at least
:data:`PARALLEL_MIN_VEHICLE_STEPS` vehicle-steps), else 1; it never exceeds the vehicles.

A worker hands its vehicle's Result back through a file in shared memory (``/dev/shm`` where
there is one), not through the pool's pipe (:func:`railexu.processes.to_shared_file`): the
master maps the file copy-on-write, so that its arrays are the file's pages, never copied (a
coach's passage is 340 MB of histories: through the pipe that was a pickle, a pipe transfer and
an unpickle, on the cores the other workers were solving on). The file is unlinked as soon as it
is mapped; the folder, railexu's own, is removed when the pool is done, also on an interrupt.

Interrupts (:mod:`railexu.interrupts`): the master installs railexu's handlers before it forks,
so the workers inherit them. Ctrl-C reaches the whole process group: the workers ignore it and
the master, waiting for them, raises :class:`~railexu.interrupts.Interrupted` at once; SIGTERM
reaches the master alone, which does the same. Leaving, the master terminates the pool (SIGTERM to
each worker: a worker in its solver stops after its step and leaves quietly, an idle one leaves at
once) and the command line prints its one line, exit status 130 or 143. Nothing is written here.
"""
from __future__ import annotations

import os
from typing import Any

import exudyn as exu

from railexu.errors import ScenarioError
from railexu.processes import JOBS_VARIABLE, map_forked, worker_count
from railexu.profiles.signal import ProfileSignal
from railexu.scenario import Scenario, TwoDofTrack, train_of
from railexu.vehicle import axle_offsets, first_axle_positions

#: Below this many vehicle-steps (vehicles x time steps, about a second of solver time) the
#: default is one process: forking and sending the results back would cost more than it saves.
PARALLEL_MIN_VEHICLE_STEPS = 200_000
#: ``"condensed"`` or ``"items"``: how a ``[train]``'s vehicles are built (see the module docstring).
SYSTEM_VARIABLE = "RAILEXU_TRAIN_SYSTEM"

_task: dict[str, Any] = {}  # what the forked workers inherit: the run's scenario, track, profiles


def jobs_for(vehicles: int, steps: int, jobs: int | None = None) -> int:
    """The number of worker processes for ``vehicles`` vehicles of ``steps`` time steps each.

    Parameters
    ----------
    vehicles, steps : int
        The run's size.
    jobs : int, optional
        Asked for; default: ``RAILEXU_JOBS``, else the processors this process may use when
        ``vehicles * steps >= PARALLEL_MIN_VEHICLE_STEPS``, else 1.

    Raises
    ------
    ScenarioError
        ``RAILEXU_JOBS`` (or ``jobs``) is not a whole number >= 1.
    """
    return worker_count(jobs, vehicles * steps >= PARALLEL_MIN_VEHICLE_STEPS, vehicles)


def train_system(scenario: Scenario) -> str:
    """``"condensed"`` for a ``[train]`` (unless ``RAILEXU_TRAIN_SYSTEM=items``), ``"items"`` for
    the paper's row of wheels."""
    if scenario.train is None:
        return "items"
    value = os.environ.get(SYSTEM_VARIABLE, "").strip() or "condensed"
    if value not in ("condensed", "items"):
        raise ScenarioError(f"environment variable {SYSTEM_VARIABLE}", value, '"condensed" or "items"')
    return value


def run_vehicles_apart(scenario: Scenario, contact_model: str, track: TwoDofTrack, profiles: list[ProfileSignal],
                       *, jobs: int | None = None, system: str | None = None):
    """One contact model, each vehicle of the train in an Exudyn system of its own, merged into one
    :class:`railexu.simulation.Result` (wheels in axle order, bodies of every vehicle, the solver's
    wall times added).

    Parameters
    ----------
    scenario, contact_model, track, profiles
        As :func:`railexu.simulation.simulate` resolves them (one profile per wheel, axle order).
    jobs : int, optional
        Worker processes (see :func:`jobs_for`); 1 solves in this process.
    system : str, optional
        ``"condensed"`` or ``"items"`` (default :func:`train_system`).
    """
    from railexu.simulation import Result

    train = train_of(scenario)
    count = len(train.vehicles)
    system = system or train_system(scenario)
    jobs = jobs_for(count, scenario.solver.number_of_steps, jobs)
    _task.update(scenario=scenario, contact_model=contact_model, track=track, profiles=profiles, system=system)
    try:
        # one vehicle per task, handed out in order as processes free up (vehicles differ in size)
        parts = map_forked(_solve_vehicle, range(count), jobs, shared=True)
    finally:
        _task.clear()
    if len(parts) == 1:
        return parts[0]
    first = parts[0]
    return Result(scenario=scenario, contact_model=contact_model, time=first.time,
                  wheels=[w for part in parts for w in part.wheels], statics=first.statics, track=track,
                  profiles=[p for part in parts for p in part.profiles],
                  wall_time=sum(part.wall_time for part in parts),
                  bodies={k: v for part in parts for k, v in part.bodies.items()},
                  body_units={k: v for part in parts for k, v in part.body_units.items()})


def _solve_vehicle(index: int):
    """Build and solve vehicle ``index`` of the task's train in a system of its own."""
    from railexu.model.condensed import add_condensed_train
    from railexu.model.train import add_train_on_two_dof_tracks
    from railexu.simulation import solve

    scenario: Scenario = _task["scenario"]
    train = train_of(scenario)
    counts = [len(axle_offsets(v)) for v in train.vehicles]
    offset = sum(counts[:index])
    builder = add_condensed_train if _task["system"] == "condensed" else add_train_on_two_dof_tracks
    container = exu.SystemContainer()
    mbs = container.AddSystem()
    items = builder(
        mbs, vehicles=[train.vehicles[index]], first_axle_positions=[float(first_axle_positions(train)[index])],
        track=_task["track"], profiles=_task["profiles"][offset:offset + counts[index]],
        contact_model=_task["contact_model"], hertz_constant=scenario.contact.hertz_constant, speed=scenario.speed,
        gravity=scenario.solver.gravity, support=scenario.support, slab=scenario.slab, first_vehicle_index=index,
        wheel_radius=scenario.wheel_radius)
    mbs.Assemble()
    return solve(mbs, scenario, items)


__all__ = ["JOBS_VARIABLE", "PARALLEL_MIN_VEHICLE_STEPS", "SYSTEM_VARIABLE", "jobs_for", "run_vehicles_apart",
           "train_system"]
