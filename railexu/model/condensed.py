"""A train on per-wheel 2-DOF tracks condensed to one Exudyn object: Exudyn's own linear system of
the vehicles and tracks in an ``ObjectGenericODE2``, the contacts as before.

Why: a vehicle of rigid bodies, constraints and spring-dampers (:mod:`railexu.model.vehicle_builders`)
on four 2-DOF tracks is some 60 Exudyn items, and the solver visits each of them in every Newton
iteration; for a coach that is most of its ~45 us a step (profiled: ODE2 right-hand side 60 %,
the constraints holding x 19 %, sensors 17 %). Everything but the contacts is linear in the
vertical plane (the suspensions act vertically between body points, the bodies pitch by
micro-radians), so :func:`add_condensed_train` builds the item model exactly as
:func:`railexu.model.train.add_train_on_two_dof_tracks` does, in a scratch system with the contact
connectors switched off, and takes from Exudyn

- the mass, stiffness and damping matrices at the static placement
  (``mbs.ComputeLinearizedSystem``: Exudyn's own Jacobians of the items, nothing hand-coded),
- the generalised force at the static placement (the ODE2 right-hand side: weights, preloads),

drops the coordinates the ``CoordinateConstraint`` s hold (the x of each body: nothing acts
along them, their rows and columns are zero and are checked to be), and adds to the caller's
system one ``NodeGenericODE2`` with one ``ObjectGenericODE2``::

    M q'' + D q' + K q = f0 + K q0 + f_contact(q, t)

(q0 the static placement, f0 the items' force there), and the very same contact connectors
(:func:`railexu.model.contact.contact_force_law` through a
:class:`~railexu.model.track.MarkerContactPoint`) between markers on the wheel's and the rail's
coordinates. Sensors: the contact force and approach of each connector, and the coordinates,
velocities and accelerations of the one node (every wheel, rail, sleeper and body quantity is a
column of those; a point's vertical acceleration is ``a_y + d cos(theta0) theta''``).

What it neglects: the change of a body's lever arms with its pitch (a point at d rises by
d sin(theta), here by d theta0 + d cos(theta0) (theta - theta0)): relative errors of the order
of theta^2, 1e-10 for the micro-radians of a passage. Tested against the item model
(``tests/test_train_condensed.py``): contact forces within 1e-9 of their peak.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Any, Sequence

import exudyn as exu
import numpy as np
from exudyn.itemInterface import (
    MarkerNodeCoordinate,
    NodeGenericODE2,
    NodePointGround,
    ObjectGenericODE2,
    SensorNode,
)

from railexu.model.contact import contact_force_law
from railexu.model.track import MarkerContactPoint, TrackItems
from railexu.model.train import ModelItems, WheelModel, add_train_on_two_dof_tracks
from railexu.model.vehicle_items import BodyItems, BodySensor, VehicleItems
from railexu.profiles.signal import ProfileSignal
from railexu.scenario import Slab, TwoDofTrack
from railexu.statics import StaticState

_OUT = exu.OutputVariableType


class NotCondensable(ValueError):
    """The item model has something :func:`add_condensed_train` cannot take over (a constraint
    that is not a held coordinate, a sensor of another kind); build it item by item instead."""


@dataclasses.dataclass(kw_only=True)
class CondensedSystem:
    """The linear part of the item model, as :func:`linear_system` takes it from Exudyn.

    Attributes
    ----------
    mass, stiffness, damping : ndarray
        [n, n] over the kept coordinates: kg (kg m^2), N/m (N m/rad), N s/m.
    force : ndarray
        [n] generalised force of the items at the static placement ``static`` (N), contacts off.
    static : ndarray
        [n] the static placement (m, rad), from the unloaded configuration.
    index : dict of int to int
        Exudyn ODE2 index in the item model -> index in the kept coordinates.
    """

    mass: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    force: np.ndarray
    static: np.ndarray
    index: dict[int, int]


def linear_system(mbs, items: ModelItems) -> CondensedSystem:
    """Exudyn's linear system of the assembled item model ``mbs`` with its contacts switched off,
    without the coordinates its constraints hold.

    Raises
    ------
    NotCondensable
        A constraint is not a ``CoordinateConstraint`` to ground, or a held coordinate is coupled.
    """
    held = []
    for vehicle in items.vehicles:
        for constraint in vehicle.constraints:
            obj = mbs.GetObject(constraint)
            if obj["objectType"] != "ConnectorCoordinate":
                raise NotCondensable(f"constraint {constraint} is a {obj['objectType']}")
            marker = mbs.GetMarker(obj["markerNumbers"][1])
            held.append(mbs.GetNodeODE2Index(marker["nodeNumber"]) + marker["coordinate"])
    settings = exu.SimulationSettings()
    settings.staticSolver.verboseMode = 0
    settings.solution.file.write = False  # no solution/ folder from the static solver
    settings.timeIntegration.verboseMode = 0
    mass, stiffness, damping = mbs.ComputeLinearizedSystem(settings)
    static = np.array(mbs.systemData.GetODE2Coordinates())
    n_ode2 = len(static)
    solver = exu.MainSolverStatic()
    solver.InitializeSolver(mbs, settings)
    solver.ComputeODE2RHS(mbs)
    force = np.array(solver.GetSystemResidual())[:n_ode2]
    n_ae = len(np.array(solver.GetSystemResidual())) - n_ode2
    solver.FinalizeSolver(mbs, settings)
    if n_ae != len(held):
        raise NotCondensable(f"{n_ae} algebraic equations, {len(held)} of them held coordinates")
    for i in held:
        coupled = (np.abs(stiffness[i]).max(), np.abs(stiffness[:, i]).max(), np.abs(damping[i]).max(),
                   np.abs(damping[:, i]).max(), abs(force[i]), abs(static[i]))
        off_diagonal = np.abs(np.delete(mass[i], i)).max() if n_ode2 > 1 else 0.0
        if max(coupled) > 0.0 or off_diagonal > 0.0:
            raise NotCondensable(f"the held coordinate {i} is coupled to others")
    keep = [i for i in range(n_ode2) if i not in set(held)]
    grid = np.ix_(keep, keep)
    return CondensedSystem(mass=mass[grid], stiffness=stiffness[grid], damping=damping[grid], force=force[keep],
                           static=static[keep], index={g: k for k, g in enumerate(keep)})


def add_condensed_train(mbs, *, vehicles: Sequence[Any], first_axle_positions: Sequence[float],
                        track: TwoDofTrack, profiles: Sequence[ProfileSignal], contact_model: str,
                        hertz_constant: float, speed: float, gravity: float, support: str = "ballast",
                        slab: Slab | None = None, first_vehicle_index: int = 0,
                        wheel_radius: float | None = None) -> ModelItems:
    """The train of :func:`railexu.model.train.add_train_on_two_dof_tracks` (same parameters),
    condensed to one ``ObjectGenericODE2`` plus the contact connectors (see the module docstring).

    The returned :class:`~railexu.model.train.ModelItems` has the usual sensors and columns for
    every wheel and body quantity, read by :func:`railexu.simulation.solve` as for the item model;
    the item numbers of bodies and tracks (``BodyItems.node``, ``TrackItems.rail_node``, ...) are
    the one node and object, with ``vertical_coordinate`` the body's coordinate in that node.

    Raises
    ------
    NotCondensable
        See :func:`linear_system`.
    """
    scratch_container = exu.SystemContainer()
    scratch = scratch_container.AddSystem()
    # the scratch system's contacts are switched off before anything is computed from it: each gets
    # a smooth placeholder profile instead of its own (whose symbolic tree takes 0.2 s to build for a
    # passage's 10,000 samples); the caller's system gets the real ones below
    smooth = ProfileSignal(position=np.array([0.0, 1.0]), radius_reduction=np.zeros(2), period=None)
    built = add_train_on_two_dof_tracks(
        scratch, vehicles=vehicles, first_axle_positions=first_axle_positions, track=track,
        profiles=[smooth] * len(profiles),
        contact_model=contact_model, hertz_constant=hertz_constant, speed=speed, gravity=gravity, support=support,
        slab=slab, first_vehicle_index=first_vehicle_index, wheel_radius=wheel_radius)
    for wheel in built.wheels:
        scratch.SetObjectParameter(wheel.contact, "activeConnector", False)
    scratch.Assemble()
    system = linear_system(scratch, built)
    n = len(system.static)

    ground_node = mbs.AddNode(NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
    ground_marker = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=ground_node, coordinate=0))
    node = mbs.AddNode(NodeGenericODE2(referenceCoordinates=[0.0] * n, initialCoordinates=system.static.tolist(),
                                       initialCoordinates_t=[0.0] * n, numberOfODE2Coordinates=n))
    obj = mbs.AddObject(ObjectGenericODE2(
        nodeNumbers=[node], massMatrix=_sparse(system.mass), stiffnessMatrix=_sparse(system.stiffness),
        dampingMatrix=_sparse(system.damping), forceVector=(system.force + system.stiffness @ system.static).tolist()))

    def node_sensor(variable) -> int:
        return mbs.AddSensor(SensorNode(nodeNumber=node, storeInternal=True, outputVariableType=variable))

    coordinates, velocities = node_sensor(_OUT.Coordinates), node_sensor(_OUT.Coordinates_t)
    accelerations = None

    def local(item_node: int, coordinate: int) -> int:
        return system.index[scratch.GetNodeODE2Index(item_node) + coordinate]

    items = ModelItems(ground_node=ground_node, ground_marker=ground_marker, vehicles=[], wheels=[],
                       contact_model=contact_model, track=track)
    for old, profile in zip(built.wheels, profiles, strict=True):
        wheel_index = local(old.wheel.node, old.wheel.coordinate)
        rail_index, sleeper_index = local(old.track.rail_node, 0), local(old.track.sleeper_node, 0)
        wheel_marker = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=wheel_index))
        rail_marker = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=rail_index))
        sleeper_marker = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=sleeper_index))
        wheel = dataclasses.replace(old.wheel, node=node, coordinate=wheel_index, marker=wheel_marker)
        statics = old.statics
        law = contact_force_law(contact_model, hertz_constant=hertz_constant, static_force=statics.contact_force,
                                static_deflection=statics.deflection, linear_stiffness=statics.linear_stiffness,
                                profile=profile, speed=speed, wheel_radius=wheel_radius,
                                rolled_start=old.rolled_start)
        point = MarkerContactPoint(rail_marker=rail_marker, static_rail_displacement=statics.rail)
        contact, user_function = point.add_connector(mbs, wheel, law)
        items.user_functions.append(user_function)
        force_from_deflection = numpy_force_law(contact_model, hertz_constant=hertz_constant, statics=statics)
        # a connector's sensors evaluate its force law once more every step: only where the law
        # has no numpy form (winkler) are they added
        sensors = {**(point.add_sensors(mbs, contact) if force_from_deflection is None else {}),
                   "wheel_displacement": coordinates, "wheel_velocity": velocities,
                   "rail_displacement": coordinates, "rail_velocity": velocities,
                   "sleeper_displacement": coordinates, "sleeper_velocity": velocities}
        columns = {"contact_force": 1, "approach": 1,
                   "wheel_displacement": 1 + wheel_index, "wheel_velocity": 1 + wheel_index,
                   "rail_displacement": 1 + rail_index, "rail_velocity": 1 + rail_index,
                   "sleeper_displacement": 1 + sleeper_index, "sleeper_velocity": 1 + sleeper_index}
        track_items = TrackItems(rail_node=node, rail_marker=rail_marker, rail_mass=obj, sleeper_node=node,
                                 sleeper_marker=sleeper_marker, sleeper_mass=obj, pad=obj, support=obj, loads=[],
                                 static_rail_displacement=statics.rail)
        items.wheels.append(WheelModel(wheel=wheel, track=track_items, contact=contact, sensors=sensors,
                                       columns=columns, statics=statics, profile=profile,
                                       rolled_start=old.rolled_start, position_start=old.position_start,
                                       force_from_deflection=force_from_deflection))
    for old in built.vehicles:
        vehicle = VehicleItems(vehicle=old.vehicle, index=old.index, suspensions={k: obj for k in old.suspensions},
                               wheels=[w.wheel for w in items.wheels if w.wheel.vehicle == old.index])
        for name, body in old.bodies.items():
            vehicle.bodies[name] = dataclasses.replace(
                body, node=node, object=obj, vertical_coordinate=local(body.node, body.vertical_coordinate))
        for name, sensor in old.sensors.items():
            if accelerations is None:
                accelerations = node_sensor(_OUT.Coordinates_tt)
            vehicle.sensors[name] = _condensed_sensor(scratch, old.bodies, sensor, local, coordinates, accelerations)
        items.vehicles.append(vehicle)
    return items


def numpy_force_law(contact_model: str, *, hertz_constant: float, statics: StaticState):
    """The contact law of :func:`railexu.model.contact.hertz_force_law` in numpy, force (N) from
    the contact deflection delta (m), or None for a law without one (winkler)."""
    if contact_model == "nonlinear":
        return lambda delta: hertz_constant * np.maximum(delta, 0.0) ** 1.5
    if contact_model == "linear":
        force, stiffness, deflection = statics.contact_force, statics.linear_stiffness, statics.deflection
        return lambda delta: force + stiffness * (delta - deflection)
    return None


def _sparse(matrix: np.ndarray) -> "exu.MatrixContainer":
    """``matrix`` as Exudyn sparse triplets of its nonzero entries (a coach's matrices are mostly
    zero: each 2-DOF track couples only its own rail and sleeper)."""
    rows, cols = np.nonzero(matrix)
    container = exu.MatrixContainer()
    container.SetWithSparseMatrix(np.column_stack([rows, cols, matrix[rows, cols]]), numberOfRows=matrix.shape[0],
                                  numberOfColumns=matrix.shape[1], useDenseMatrix=False)
    return container


def _condensed_sensor(scratch, bodies: dict[str, BodyItems], sensor: BodySensor, local, coordinates: int,
                      accelerations: int) -> BodySensor:
    """The item model's body sensor as columns of the condensed node's sensors."""
    spec = scratch.GetSensor(sensor.sensor)
    kind, variable = spec["sensorType"], str(spec["outputVariableType"])
    if kind == "Node" and variable.endswith("Coordinates") and not variable.endswith("_t"):
        return BodySensor(sensor=coordinates, column=1 + local(spec["nodeNumber"], sensor.column - 1),
                          unit=sensor.unit)
    if kind == "Body" and variable.endswith("Acceleration") and sensor.column == 2:
        body = next(b for b in bodies.values() if int(b.object) == int(spec["bodyNumber"]))
        distance = float(spec["localPosition"][0])
        bounce = 1 + local(body.node, body.vertical_coordinate)
        terms = ((bounce, 1.0),)
        if distance != 0.0:
            terms += ((1 + local(body.node, 2), distance * math.cos(body.static_pitch)),)
        return BodySensor(sensor=accelerations, column=bounce, unit=sensor.unit, terms=terms)
    raise NotCondensable(f"body sensor {sensor.sensor} ({kind}, {variable}, column {sensor.column})")


__all__ = ["CondensedSystem", "NotCondensable", "add_condensed_train", "linear_system", "numpy_force_law"]
