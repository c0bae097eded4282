"""The vehicle builder of an articulated trainset on Jacobs bogies
(:class:`railexu.vehicle.ArticulatedVehicle`): N carbodies, N + 1 bogies, 2 N + 2 wheels.

The same Exudyn items as the full vehicle (:mod:`railexu.model.vehicle_builders`): carbodies and
bogie frames ``NodeRigidBody2D`` + ``ObjectRigidBody2D`` (x held), wheels ``NodePoint2D`` +
``MassPoint2D``, suspensions vertical ``CartesianSpringDamper`` s between body points, weights as
``LoadCoordinate`` s. Carbody i rests on bogie i (front) and i + 1 (rear) through one secondary
spring-damper at each end, at the bogie centre; on a shared bogie each of the two carbody ends has
half the bogie's secondary stiffness and damping (see :mod:`railexu.vehicle.articulated`). Every
spring is preloaded with the lever-rule force it carries at the static placement.
"""
from __future__ import annotations

from railexu.model.vehicle_builders import _add_bogies, _Parts, _rigid_placement, _wheel_statics
from railexu.model.vehicle_items import VehicleItems, WheelStaticDisplacements
from railexu.vehicle import ArticulatedVehicle, carbody_end_forces


def add_articulated_vehicle(mbs, vehicle: ArticulatedVehicle, *, ground_marker: int, gravity: float,
                            first_axle_position: float, vehicle_index: int = 0,
                            wheel_static_displacements: WheelStaticDisplacements = None) -> VehicleItems:
    """Add an articulated set (carbodies on shared bogies, see the module docstring) in static
    equilibrium. Parameters as :func:`railexu.model.vehicle_builders.add_full_vehicle`.

    Bodies ``"carbody 1"`` ... ``"carbody N"``, ``"bogie 1"`` ... ``"bogie N+1"``, ``"wheel 1"`` ...;
    suspensions ``"primary k"`` (axle k), ``"secondary i front"`` / ``"secondary i rear"`` (carbody
    i's ends); sensors ``"carbody i bounce"``, ``"carbody i pitch"``, ``"carbody i acceleration over
    bogie j"`` and the bogies' (as the full vehicle's).
    """
    items = VehicleItems(vehicle=vehicle, index=vehicle_index)
    parts = _Parts(mbs, ground_marker, gravity, items)
    positions, forces, y_wheels = _wheel_statics(vehicle, gravity, first_axle_position, wheel_static_displacements)
    a, spacing = vehicle.axle_spacing, vehicle.bogie_spacing
    centres = [first_axle_position - 0.5 * a - j * spacing for j in range(vehicle.bogies)]
    bogies = _add_bogies(parts, vehicle, centres, y_wheels, positions, forces)
    offset = vehicle.carbody.centre_of_mass_offset
    pivots = [0.5 * spacing - offset, -0.5 * spacing - offset]  # m from a carbody's centre of mass
    ends = carbody_end_forces(vehicle, gravity)
    for i in range(vehicle.carbodies):
        front, rear = bogies[i], bogies[i + 1]
        y, pitch = _rigid_placement(front.static_displacement, rear.static_displacement, *pivots)
        name = f"carbody {i + 1}"
        carbody = parts.rigid_body(name, vehicle.carbody.mass, vehicle.carbody.pitch_inertia,
                                   centres[i] - 0.5 * spacing + offset, y, pitch)
        for end, (bogie, pivot, label) in enumerate(((front, pivots[0], "front"), (rear, pivots[1], "rear"))):
            share = vehicle.secondary_share(i, end)
            parts.spring(f"secondary {i + 1} {label}", parts.point(bogie, 0.0), parts.point(carbody, pivot),
                         share * vehicle.secondary.stiffness, share * vehicle.secondary.damping, ends[i, end])
        parts.body_sensors(name, carbody, {f" over bogie {i + 1}": pivots[0], f" over bogie {i + 2}": pivots[1]})
    items.wheels.sort(key=lambda w: w.axle)
    return items


__all__ = ["add_articulated_vehicle"]
