"""Vehicles in Exudyn: carbody, bogie frames and wheels as bodies, suspensions as spring-dampers.

Every vehicle kind of :mod:`railexu.vehicle` goes through one interface, a *vehicle builder*::

    builder(mbs, vehicle, *, ground_marker, gravity, first_axle_position, vehicle_index=0,
            wheel_static_displacements=None) -> VehicleItems

(:class:`VehicleBuilder`; :func:`add_vehicle` picks the builder by ``vehicle.kind``). A user's own
builder (a flexible carbody, say) has this signature and returns a :class:`VehicleItems` whose
``wheels`` are :class:`railexu.model.joints.WheelAttachment`; track and contact builders only
see those. The protocol, for an own builder:

1. compute each wheel's static contact force Q_i (N) and position x_i (m) at t = 0;
2. ask ``wheel_static_displacements`` where each wheel centre is at equilibrium (see
   :func:`static_displacements`: ``None`` puts every wheel at 0, a sequence gives them in axle
   order, a callable ``f(static_force_N, position_m) -> displacement_m`` computes them: the
   assembly passes the track's static rail displacement under Q minus the static Hertz
   deflection);
3. add the bodies there and the suspensions with the preload they carry there, and each body's
   weight (``gravity``) as loads, so that the vehicle is in equilibrium when every wheel receives
   Q_i from its contact; add nothing between wheel and rail (the contact builder does);
4. return one ``WheelAttachment`` per wheel (label ``"vehicle i axle j"``, 1-based, leading axle
   first), with ``static_force = Q_i`` and ``static_displacement`` as placed.

The data classes are in :mod:`railexu.model.vehicle_items`, the builders of railexu's kinds in
:mod:`railexu.model.vehicle_builders` (both re-exported here).
"""
from __future__ import annotations

from collections.abc import Sequence

from railexu.model.articulated import add_articulated_vehicle
from railexu.model.vehicle_builders import add_bogie_vehicle, add_fixed_sprung_mass_wheel, add_full_vehicle
from railexu.model.vehicle_items import (
    BodyItems,
    BodySensor,
    VehicleBuilder,
    VehicleItems,
    WheelStaticDisplacements,
    static_displacements,
)
from railexu.vehicle import (
    ArticulatedVehicle,
    BogieVehicle,
    FixedSprungMassWheel,
    FullVehicle,
    Train,
    first_axle_positions,
)


#: The builder of each vehicle kind.
BUILDERS: dict[str, VehicleBuilder] = {
    FixedSprungMassWheel.kind: add_fixed_sprung_mass_wheel,
    BogieVehicle.kind: add_bogie_vehicle,
    FullVehicle.kind: add_full_vehicle,
    ArticulatedVehicle.kind: add_articulated_vehicle,
}


def add_vehicle(mbs, vehicle, *, ground_marker: int, gravity: float, first_axle_position: float,
                vehicle_index: int = 0, wheel_static_displacements: WheelStaticDisplacements = None,
                builder: VehicleBuilder | None = None, **options) -> VehicleItems:
    """Add any vehicle: ``builder`` if given (a user's own, see :class:`VehicleBuilder`), else the
    builder of ``vehicle.kind`` (an object without ``kind`` is taken as the paper's wheel).
    ``options`` go to the builder (e.g. ``acceleration_points`` of :func:`add_full_vehicle`)."""
    if builder is None:
        builder = BUILDERS[getattr(vehicle, "kind", FixedSprungMassWheel.kind)]
    return builder(mbs, vehicle, ground_marker=ground_marker, gravity=gravity,
                   first_axle_position=first_axle_position, vehicle_index=vehicle_index,
                   wheel_static_displacements=wheel_static_displacements, **options)


def add_train(mbs, train: Train, *, ground_marker: int, gravity: float,
              wheel_static_displacements: WheelStaticDisplacements = None,
              builders: Sequence[VehicleBuilder | None] | None = None) -> list[VehicleItems]:
    """Add every vehicle of ``train`` at its axle positions (:func:`railexu.vehicle.axle_positions`);
    ``wheel_static_displacements``: None, a callable (see :data:`WheelStaticDisplacements`) or one
    sequence per vehicle. ``builders``: one per vehicle (None: by kind)."""
    out = []
    for index, (vehicle, first) in enumerate(zip(train.vehicles, first_axle_positions(train))):
        spec = wheel_static_displacements
        if spec is not None and not callable(spec):
            spec = spec[index]
        builder = builders[index] if builders is not None else None
        out.append(add_vehicle(mbs, vehicle, ground_marker=ground_marker, gravity=gravity,
                               first_axle_position=float(first), vehicle_index=index,
                               wheel_static_displacements=spec, builder=builder))
    return out


__all__ = ["BUILDERS", "BodyItems", "BodySensor", "VehicleBuilder", "VehicleItems", "WheelStaticDisplacements",
           "add_articulated_vehicle", "add_bogie_vehicle", "add_fixed_sprung_mass_wheel", "add_full_vehicle", "add_train", "add_vehicle",
           "static_displacements"]
