"""Static loads of a vehicle under gravity: the lever rule (every vehicle here is statically
determinate: a rigid body on two vertical supports).

Per rail, upward positive. For a full vehicle with carbody mass m_c (centre of mass e ahead of the
midpoint of the pivots, pivot spacing L), frame mass m_b, unsprung mass m_w per wheel:

- secondary suspension, front / rear bogie: S = m_c g (1/2 +- e/L);
- primary suspension, each axlebox of a bogie: P = (S + m_b g)/2 (the frame's centre of mass midway
  between its axles);
- wheel contact force: Q = P + m_w g.

A bogie vehicle has S = its sprung load; the fixed-sprung-mass wheel P = W; an articulated set
(Jacobs bogies) see :mod:`railexu.vehicle.articulated`.
"""
from __future__ import annotations

import numpy as np

from railexu.vehicle.articulated import (
    ArticulatedVehicle,
    articulated_primary_forces,
    articulated_weight,
    carbody_end_forces,
)
from railexu.vehicle.parameters import BogieVehicle, FixedSprungMassWheel, Vehicle


def secondary_static_forces(vehicle: Vehicle, gravity: float) -> np.ndarray:
    """Compressive static force in each secondary suspension, front first, N (empty for the
    fixed-sprung-mass wheel; for an articulated set each carbody's front and rear end in turn)."""
    if isinstance(vehicle, FixedSprungMassWheel):
        return np.zeros(0)
    if isinstance(vehicle, BogieVehicle):
        return np.array([vehicle.sprung_load])
    if isinstance(vehicle, ArticulatedVehicle):
        return carbody_end_forces(vehicle, gravity).ravel()
    weight = vehicle.carbody.mass * gravity
    share = vehicle.carbody.centre_of_mass_offset / vehicle.bogie_spacing
    return np.array([weight * (0.5 + share), weight * (0.5 - share)])


def primary_static_forces(vehicle: Vehicle, gravity: float) -> np.ndarray:
    """Compressive static force in each primary suspension, leading axle first, N."""
    if isinstance(vehicle, FixedSprungMassWheel):
        return np.array([vehicle.static_load])
    if isinstance(vehicle, ArticulatedVehicle):
        return articulated_primary_forces(vehicle, gravity)
    frame = (vehicle.frame if isinstance(vehicle, BogieVehicle) else vehicle.bogie).mass * gravity
    return np.repeat(0.5 * (secondary_static_forces(vehicle, gravity) + frame), 2)


def unsprung_mass(vehicle: Vehicle) -> float:
    """Unsprung mass of each wheel, kg."""
    if isinstance(vehicle, FixedSprungMassWheel):
        return vehicle.unsprung_mass
    return vehicle.wheelset.unsprung_mass


def static_wheel_loads(vehicle: Vehicle, gravity: float) -> np.ndarray:
    """Static contact force of each wheel, leading axle first, N (> 0 compressive).

    Raises ValueError when a wheel would carry no load (no gravity and no static load).
    """
    loads = primary_static_forces(vehicle, gravity) + unsprung_mass(vehicle) * gravity
    if np.any(loads <= 0.0):
        raise ValueError("every wheel needs a static contact force > 0: give gravity or a static load")
    return loads


def vehicle_weight(vehicle: Vehicle, gravity: float) -> float:
    """Weight of everything the vehicle's wheels carry, N (the sum of the static wheel loads)."""
    if isinstance(vehicle, FixedSprungMassWheel):
        return vehicle.static_load + vehicle.unsprung_mass * gravity
    if isinstance(vehicle, BogieVehicle):
        return vehicle.sprung_load + (vehicle.frame.mass + 2 * vehicle.wheelset.unsprung_mass) * gravity
    if isinstance(vehicle, ArticulatedVehicle):
        return articulated_weight(vehicle, gravity)
    return (vehicle.carbody.mass + 2 * vehicle.bogie.mass + 4 * vehicle.wheelset.unsprung_mass) * gravity

