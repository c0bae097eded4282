"""Vehicles and trains in the vertical plane, per rail: parameters, presets, axle positions and
static wheel loads (pure Python: the Exudyn builders are in :mod:`railexu.model.vehicle`).

See :mod:`railexu.vehicle.parameters` for the three kinds of vehicle and their conventions, and
:mod:`railexu.vehicle.train` for the definition of the coupler distance.
"""
from railexu.vehicle.articulated import ArticulatedVehicle, bogie_loads, carbody_end_forces
from railexu.vehicle.parameters import (
    BogieFrame,
    BogieVehicle,
    Carbody,
    FixedSprungMassWheel,
    FullVehicle,
    Suspension,
    Vehicle,
    Wheelset,
    vehicle_from_dict,
    vehicle_to_dict,
)
from railexu.vehicle.presets import load_preset, preset_names
from railexu.vehicle.statics import (
    primary_static_forces,
    secondary_static_forces,
    static_wheel_loads,
    unsprung_mass,
    vehicle_weight,
)
from railexu.vehicle.train import (
    Train,
    axle_offsets,
    axle_positions,
    first_axle_positions,
    train_from_dict,
    wheel_labels,
)

__all__ = ["ArticulatedVehicle", "BogieFrame", "BogieVehicle", "Carbody", "FixedSprungMassWheel", "FullVehicle", "Suspension",
           "Train", "Vehicle", "Wheelset", "axle_offsets", "axle_positions", "bogie_loads", "carbody_end_forces", "first_axle_positions",
           "load_preset", "preset_names", "primary_static_forces", "secondary_static_forces",
           "static_wheel_loads", "train_from_dict", "unsprung_mass", "vehicle_from_dict", "vehicle_to_dict",
           "vehicle_weight", "wheel_labels"]
