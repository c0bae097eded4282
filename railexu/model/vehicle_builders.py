"""The vehicle builders of railexu's vehicle kinds: full vehicle, bogie, the paper's wheel.

Each is a :class:`railexu.model.vehicle_items.VehicleBuilder` (the protocol is in
:mod:`railexu.model.vehicle`).

Modelling (all per rail, y upward from the unloaded configuration, x along the rail, the train
running towards +x):

- carbody and bogie frames: ``NodeRigidBody2D`` + ``ObjectRigidBody2D`` (bounce y, pitch theta,
  positive nose up; a point at distance d ahead of the centre of mass rises by
  y + d sin(theta)); their x is held by a ``CoordinateConstraint`` (nothing acts along x);
- wheels: ``NodePoint2D`` + ``ObjectMassPoint2D`` (x held the same way), the vertical coordinate
  (index 1) is the one contacts attach to; the fixed-sprung-mass wheel is the paper's
  ``Node1D`` + ``Mass1D`` (``tests/test_paper_case_unchanged.py`` pins its results);
- suspensions: ``CartesianSpringDamper`` acting in y only (stiffness and damping ``[0, k, 0]``)
  between ``MarkerBodyPosition`` points (the axlebox above each wheel, the bogie centre under each
  pivot): exactly linear in the vertical displacements, whatever the length, with the offset that
  makes it carry its static force at the static placement;
- weights: ``LoadCoordinate`` of -m g on each body's vertical coordinate.
"""
from __future__ import annotations

import math
from collections.abc import Sequence

import exudyn as exu
from exudyn.itemInterface import (
    CartesianSpringDamper,
    CoordinateConstraint,
    CoordinateSpringDamper,
    LoadCoordinate,
    MarkerBodyPosition,
    MarkerNodeCoordinate,
    MarkerNodePosition,
    Mass1D,
    MassPoint2D,
    Node1D,
    NodePoint2D,
    NodeRigidBody2D,
    RigidBody2D,
    SensorBody,
    SensorNode,
)

from railexu.model.joints import WheelAttachment
from railexu.model.vehicle_items import (
    BodyItems,
    BodySensor,
    VehicleItems,
    WheelStaticDisplacements,
    static_displacements,
    wheel_label,
)
from railexu.vehicle import (
    BogieVehicle,
    FullVehicle,
    axle_offsets,
    primary_static_forces,
    secondary_static_forces,
    static_wheel_loads,
)

_OUT = exu.OutputVariableType


class _Parts:
    """Small helpers adding items to one mbs."""

    def __init__(self, mbs, ground_marker: int, gravity: float, items: VehicleItems):
        self.mbs, self.ground_marker, self.gravity, self.items = mbs, ground_marker, gravity, items
        ground_node = mbs.GetMarker(ground_marker)["nodeNumber"]
        self.ground_position = mbs.AddMarker(MarkerNodePosition(nodeNumber=ground_node))

    def hold_x(self, node: int) -> None:
        marker = self.mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=0))
        self.items.constraints.append(self.mbs.AddObject(CoordinateConstraint(
            markerNumbers=[self.ground_marker, marker])))

    def weight(self, node: int, coordinate: int, mass: float) -> None:
        if self.gravity:
            marker = self.mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=coordinate))
            self.items.loads.append(self.mbs.AddLoad(LoadCoordinate(markerNumber=marker, load=-mass * self.gravity)))

    def rigid_body(self, name: str, mass: float, inertia: float, x: float, y: float, pitch: float) -> BodyItems:
        node = self.mbs.AddNode(NodeRigidBody2D(referenceCoordinates=[x, 0.0, 0.0],
                                                initialCoordinates=[0.0, y, pitch], initialVelocities=[0.0] * 3))
        body = self.mbs.AddObject(RigidBody2D(nodeNumber=node, mass=mass, inertia=inertia))
        self.hold_x(node)
        self.weight(node, 1, mass)
        items = BodyItems(node=node, object=body, vertical_coordinate=1, position=x, mass=mass,
                          static_displacement=y, static_pitch=pitch)
        self.items.bodies[name] = items
        return items

    def wheel(self, name: str, mass: float, x: float, y: float) -> tuple[BodyItems, int, int]:
        """(body, position marker, vertical coordinate marker)."""
        node = self.mbs.AddNode(NodePoint2D(referenceCoordinates=[x, 0.0], initialCoordinates=[0.0, y],
                                            initialVelocities=[0.0, 0.0]))
        body = self.mbs.AddObject(MassPoint2D(nodeNumber=node, mass=mass))
        self.hold_x(node)
        self.weight(node, 1, mass)
        items = BodyItems(node=node, object=body, vertical_coordinate=1, position=x, mass=mass, static_displacement=y)
        self.items.bodies[name] = items
        position = self.mbs.AddMarker(MarkerNodePosition(nodeNumber=node))
        coordinate = self.mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=1))
        return items, position, coordinate

    def point(self, body: BodyItems, distance: float) -> tuple[int, float]:
        """A position marker ``distance`` (m) ahead of the body's centre, and its static y (m)."""
        marker = self.mbs.AddMarker(MarkerBodyPosition(bodyNumber=body.object, localPosition=[distance, 0.0, 0.0]))
        return marker, body.static_displacement + distance * math.sin(body.static_pitch)

    def spring(self, name: str, lower: tuple[int, float], upper: tuple[int, float], stiffness: float,
               damping: float, static_force: float) -> None:
        """A vertical spring-damper carrying the compressive ``static_force`` (N) at the static
        positions of its markers ``(marker, y)``."""
        (m0, y0), (m1, y1) = lower, upper
        # Exudyn: the force k (p1 - p0 - offset) acts on marker 0 (+) and marker 1 (-): a
        # compression Q pushes the lower one down, so k (y1 - y0 - offset) = -Q
        offset = y1 - y0 + static_force / stiffness
        self.items.suspensions[name] = self.mbs.AddObject(CartesianSpringDamper(
            markerNumbers=[m0, m1], stiffness=[0.0, stiffness, 0.0], damping=[0.0, damping, 0.0],
            offset=[0.0, offset, 0.0]))

    def body_sensors(self, name: str, body: BodyItems, points: dict[str, float]) -> None:
        node = self.mbs.AddSensor(SensorNode(nodeNumber=body.node, storeInternal=True,
                                             outputVariableType=_OUT.Coordinates))
        self.items.sensors[f"{name} bounce"] = BodySensor(sensor=node, column=2, unit="m")
        self.items.sensors[f"{name} pitch"] = BodySensor(sensor=node, column=3, unit="rad")
        for label, distance in points.items():
            sensor = self.mbs.AddSensor(SensorBody(bodyNumber=body.object, localPosition=[distance, 0.0, 0.0],
                                                   storeInternal=True, outputVariableType=_OUT.Acceleration))
            self.items.sensors[f"{name} acceleration{label}"] = BodySensor(sensor=sensor, column=2, unit="m/s^2")


def _rigid_placement(y_front: float, y_rear: float, d_front: float, d_rear: float) -> tuple[float, float]:
    """(y, pitch) of a body whose points at d_front > d_rear (m from its centre) are at the given y."""
    s = (y_front - y_rear) / (d_front - d_rear)
    return y_front - d_front * s, math.asin(s)


def _wheel_statics(vehicle, gravity: float, first_axle_position: float,
                   wheel_static_displacements: WheelStaticDisplacements) -> tuple[list, list, list]:
    """Each wheel's position at t = 0 (m), static contact force (N, the lever rule) and static
    displacement (m), in axle order."""
    positions = list(first_axle_position + axle_offsets(vehicle))
    forces = list(static_wheel_loads(vehicle, gravity))
    return positions, forces, static_displacements(wheel_static_displacements, forces, positions)


def _add_bogies(parts: _Parts, vehicle, centres: list[float], y_wheels: list[float], positions: list[float],
                forces: list[float]) -> list[BodyItems]:
    """One ``vehicle.bogie`` frame with two wheels at each of ``centres`` (m), axles 2 j and 2 j + 1."""
    return [_add_bogie(parts, j + 1, vehicle, centres[j], y_wheels[2 * j:2 * j + 2], positions[2 * j:2 * j + 2],
                       forces[2 * j:2 * j + 2], (2 * j, 2 * j + 1), vehicle.bogie) for j in range(len(centres))]


def _add_bogie(parts: _Parts, index: int, vehicle, x_centre: float, y_wheels: list[float],
               positions: list[float], forces: list[float], axles: tuple[int, int], frame) -> BodyItems:
    a = vehicle.axle_spacing
    y, pitch = _rigid_placement(y_wheels[0], y_wheels[1], 0.5 * a, -0.5 * a)
    bogie = parts.rigid_body(f"bogie {index}", frame.mass, frame.pitch_inertia, x_centre, y, pitch)
    primaries = primary_static_forces(vehicle, parts.gravity)
    for local, axle, distance in ((0, axles[0], 0.5 * a), (1, axles[1], -0.5 * a)):
        wheel, position_marker, coordinate_marker = parts.wheel(
            f"wheel {axle + 1}", vehicle.wheelset.unsprung_mass, positions[local], y_wheels[local])
        parts.spring(f"primary {axle + 1}", (position_marker, y_wheels[local]), parts.point(bogie, distance),
                     vehicle.primary.stiffness, vehicle.primary.damping, primaries[axle])
        parts.items.wheels.append(WheelAttachment(
            label=wheel_label(parts.items.index, axle), vehicle=parts.items.index, axle=axle, node=wheel.node,
            coordinate=1, marker=coordinate_marker, position=positions[local], static_force=forces[local],
            static_displacement=y_wheels[local], unsprung_mass=vehicle.wheelset.unsprung_mass))
    parts.body_sensors(f"bogie {index}", bogie, {"": 0.0})
    return bogie


def add_full_vehicle(mbs, vehicle: FullVehicle, *, ground_marker: int, gravity: float, first_axle_position: float,
                     vehicle_index: int = 0, wheel_static_displacements: WheelStaticDisplacements = None,
                     acceleration_points: Sequence[float] = ()) -> VehicleItems:
    """Add a full vehicle (carbody, two bogies, four wheels) in static equilibrium.

    Parameters
    ----------
    mbs : exudyn.MainSystem
        Not assembled.
    vehicle : FullVehicle
    ground_marker : int
        A ``MarkerNodeCoordinate`` on a ground node (its node also gets a position marker).
    gravity : float
        m/s^2 (the static loads follow from it).
    first_axle_position : float
        Position of the leading axle at t = 0, m.
    vehicle_index : int
        0-based index in the train (labels, ``WheelAttachment.vehicle``).
    wheel_static_displacements : see :data:`WheelStaticDisplacements`
    acceleration_points : sequence of float
        Extra points on the carbody for vertical acceleration sensors, m ahead of the midpoint
        between the pivots (the points over both pivots are always recorded).
    """
    items = VehicleItems(vehicle=vehicle, index=vehicle_index)
    parts = _Parts(mbs, ground_marker, gravity, items)
    positions, forces, y_wheels = _wheel_statics(vehicle, gravity, first_axle_position, wheel_static_displacements)
    a, spacing = vehicle.axle_spacing, vehicle.bogie_spacing
    centres = [first_axle_position - 0.5 * a, first_axle_position - 0.5 * a - spacing]
    bogies = _add_bogies(parts, vehicle, centres, y_wheels, positions, forces)
    offset = vehicle.carbody.centre_of_mass_offset
    midpoint = first_axle_position - 0.5 * a - 0.5 * spacing
    pivots = [0.5 * spacing - offset, -0.5 * spacing - offset]  # m from the carbody's centre of mass
    y, pitch = _rigid_placement(bogies[0].static_displacement, bogies[1].static_displacement, *pivots)
    carbody = parts.rigid_body("carbody", vehicle.carbody.mass, vehicle.carbody.pitch_inertia, midpoint + offset,
                               y, pitch)
    secondaries = secondary_static_forces(vehicle, gravity)
    for j, (bogie, pivot) in enumerate(zip(bogies, pivots)):
        parts.spring(f"secondary {j + 1}", parts.point(bogie, 0.0), parts.point(carbody, pivot),
                     vehicle.secondary.stiffness, vehicle.secondary.damping, secondaries[j])
    points = {" over bogie 1": pivots[0], " over bogie 2": pivots[1]}
    points.update({f" at x={p:g}": p - offset for p in acceleration_points})
    parts.body_sensors("carbody", carbody, points)
    items.wheels.sort(key=lambda w: w.axle)
    return items


def add_bogie_vehicle(mbs, vehicle: BogieVehicle, *, ground_marker: int, gravity: float,
                      first_axle_position: float, vehicle_index: int = 0,
                      wheel_static_displacements: WheelStaticDisplacements = None) -> VehicleItems:
    """Add a bogie (frame, two wheels) under a fixed carbody, in static equilibrium; the secondary
    suspension joins the frame's centre to the ground node and carries the sprung load.
    Parameters as :func:`add_full_vehicle`."""
    items = VehicleItems(vehicle=vehicle, index=vehicle_index)
    parts = _Parts(mbs, ground_marker, gravity, items)
    positions, forces, y_wheels = _wheel_statics(vehicle, gravity, first_axle_position, wheel_static_displacements)
    bogie = _add_bogie(parts, 1, vehicle, first_axle_position - 0.5 * vehicle.axle_spacing, y_wheels, positions,
                       forces, (0, 1), vehicle.frame)
    # the fixed carbody: the ground node, at the height that leaves the secondary its static force
    parts.spring("secondary 1", parts.point(bogie, 0.0), (parts.ground_position, 0.0), vehicle.secondary.stiffness,
                 vehicle.secondary.damping, vehicle.sprung_load)
    return items


def add_fixed_sprung_mass_wheel(mbs, vehicle, *, ground_marker: int, gravity: float, first_axle_position: float,
                                vehicle_index: int = 0,
                                wheel_static_displacements: WheelStaticDisplacements = None) -> VehicleItems:
    """The paper's wheel: a ``Node1D`` +
    ``Mass1D`` at its static displacement, the primary ``CoordinateSpringDamper`` to
    ``ground_marker`` (the fixed sprung mass) with zero force there, the static load W and the
    wheel's weight as ``LoadCoordinate``.

    ``vehicle`` is a :class:`railexu.vehicle.FixedSprungMassWheel` or anything with its attributes
    ``unsprung_mass``, ``static_load``, ``primary_stiffness``, ``primary_damping`` (such as
    :class:`railexu.scenario.PaperWheel`).
    """
    items = VehicleItems(vehicle=vehicle, index=vehicle_index)
    force = vehicle.static_load + vehicle.unsprung_mass * gravity
    if force <= 0.0:
        raise ValueError("the static contact force must be > 0: give a static load or gravity")
    (y_wheel,) = static_displacements(wheel_static_displacements, [force], [first_axle_position])
    node = mbs.AddNode(Node1D(referenceCoordinates=[0.0], initialCoordinates=[y_wheel], initialVelocities=[0.0]))
    body = mbs.AddObject(Mass1D(nodeNumber=node, mass=vehicle.unsprung_mass))
    marker = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=0))
    items.suspensions["primary 1"] = mbs.AddObject(CoordinateSpringDamper(
        markerNumbers=[ground_marker, marker], stiffness=vehicle.primary_stiffness, damping=vehicle.primary_damping,
        offset=y_wheel))
    items.loads.append(mbs.AddLoad(LoadCoordinate(markerNumber=marker, load=-vehicle.static_load)))
    if gravity:
        items.loads.append(mbs.AddLoad(LoadCoordinate(markerNumber=marker, load=-vehicle.unsprung_mass * gravity)))
    items.bodies["wheel 1"] = BodyItems(node=node, object=body, vertical_coordinate=0, position=first_axle_position,
                                        mass=vehicle.unsprung_mass, static_displacement=y_wheel)
    items.wheels.append(WheelAttachment(label=wheel_label(vehicle_index, 0), vehicle=vehicle_index, axle=0, node=node,
                                        coordinate=0, marker=marker, position=first_axle_position,
                                        static_force=force, static_displacement=y_wheel,
                                        unsprung_mass=vehicle.unsprung_mass))
    return items


__all__ = ["add_bogie_vehicle", "add_fixed_sprung_mass_wheel", "add_full_vehicle"]
