"""Trains: vehicles in order, their axle positions, and the static load on every wheel.

Positions are along the rail, m, the train running towards +x. Within a vehicle they are
measured from its leading axle (0 there, negative behind it); in a train from the rail's origin.

**Coupler distance** (:attr:`Train.coupler_distances`): the distance from the *last axle* of one
vehicle to the *first axle* of the vehicle behind it, m. It is the one length that places the
wheels, whatever the vehicles' overhangs and buffers; :meth:`Train.coupled` computes it from
the vehicles' overhangs (outer axle to coupling plane) and a gap between coupling planes.
"""
from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from railexu.errors import ScenarioError
from railexu.vehicle.articulated import ArticulatedVehicle, articulated_axle_offsets
from railexu.vehicle.parameters import (
    FixedSprungMassWheel,
    FullVehicle,
    Vehicle,
    _check,
)


def axle_offsets(vehicle: Vehicle) -> np.ndarray:
    """Axle positions relative to the vehicle's leading axle, m: ``[0, -a, -L, -L - a]`` for a full
    vehicle (a the axle spacing, L the bogie pivot spacing), ``[0, -a]`` for a bogie, ``[0]`` for
    the fixed-sprung-mass wheel; ``-j L``, ``-j L - a`` for bogie j of an articulated set."""
    if isinstance(vehicle, FixedSprungMassWheel):
        return np.array([0.0])
    if isinstance(vehicle, ArticulatedVehicle):
        return articulated_axle_offsets(vehicle)
    a = vehicle.axle_spacing
    if isinstance(vehicle, FullVehicle):
        spacing = vehicle.bogie_spacing
        return np.array([0.0, -a, -spacing, -spacing - a])
    return np.array([0.0, -a])


def overhang(vehicle: Vehicle) -> float:
    """Outer axle to coupling plane, m (0 for vehicles without one)."""
    return float(getattr(vehicle, "overhang", 0.0))


@dataclass(frozen=True, kw_only=True)
class Train:
    """Vehicles in order, front first.

    Attributes
    ----------
    vehicles : tuple of Vehicle
        The vehicles, the leading one first. Strings given here are preset names
        (:func:`railexu.vehicle.presets.load_preset`), resolved on construction.
    coupler_distances : tuple of float
        For each pair of neighbours, the distance from the last axle of the front vehicle to the
        first axle of the one behind it, m, >= 0 (one fewer than the vehicles; 0 puts two axles at
        one place, as the paper's case allows for superposition checks).
    leading_axle_position : float
        Position of the train's first axle at t = 0, m.
    """

    vehicles: tuple = field()
    coupler_distances: tuple[float, ...] = ()
    leading_axle_position: float = 0.0

    def __post_init__(self):
        from railexu.vehicle.presets import load_preset

        if isinstance(self.vehicles, (str, bytes)) or not isinstance(self.vehicles, Sequence) \
                or len(self.vehicles) == 0:
            raise ScenarioError("[train] vehicles", self.vehicles, "a list of one or more vehicles or presets")
        vehicles = tuple(load_preset(v) if isinstance(v, str) else v for v in self.vehicles)
        object.__setattr__(self, "vehicles", vehicles)
        gaps = self.coupler_distances
        if isinstance(gaps, (int, float)) and not isinstance(gaps, bool):
            gaps = (gaps,) * (len(vehicles) - 1)
        gaps = tuple(gaps)
        if len(gaps) != len(vehicles) - 1:
            raise ScenarioError("[train] coupler_distances", list(gaps),
                                f"{len(vehicles) - 1} distances (m), one between each two vehicles")
        object.__setattr__(self, "coupler_distances",
                           tuple(_check(f"[train] coupler_distances.{i}", g, strict=False, unit="m")
                                 for i, g in enumerate(gaps)))
        _check("[train] leading_axle_position", self.leading_axle_position, minimum=-np.inf, unit="m")

    @classmethod
    def coupled(cls, vehicles: Sequence, *, coupling_gap: float = 0.0,
                leading_axle_position: float = 0.0) -> Train:
        """A train whose coupler distances follow from the vehicles' overhangs.

        Parameters
        ----------
        vehicles : sequence of Vehicle or str
            Front first (presets by name).
        coupling_gap : float
            Gap between the coupling planes of neighbours, m (0: buffers touching).
        leading_axle_position : float
            m.
        """
        from railexu.vehicle.presets import load_preset

        resolved = [load_preset(v) if isinstance(v, str) else v for v in vehicles]
        gaps = tuple(overhang(front) + coupling_gap + overhang(rear) for front, rear in itertools.pairwise(resolved))
        return cls(vehicles=tuple(resolved), coupler_distances=gaps, leading_axle_position=leading_axle_position)


def first_axle_positions(train: Train) -> np.ndarray:
    """Position of each vehicle's leading axle at t = 0, m."""
    positions = [train.leading_axle_position]
    for vehicle, gap in zip(train.vehicles, train.coupler_distances):
        positions.append(positions[-1] + axle_offsets(vehicle)[-1] - gap)
    return np.array(positions)


def axle_positions(train: Train) -> list[np.ndarray]:
    """Every axle's position at t = 0, m: one array per vehicle, leading axle first."""
    return [first + axle_offsets(v) for first, v in zip(first_axle_positions(train), train.vehicles)]


def wheel_labels(train: Train) -> list[str]:
    """``"vehicle i axle j"`` (1-based) for every wheel, in the order of :func:`axle_positions`."""
    return [f"vehicle {i + 1} axle {j + 1}" for i, v in enumerate(train.vehicles)
            for j in range(len(axle_offsets(v)))]


def train_from_dict(data: dict, key: str = "[train]") -> Train:
    """A train from a scenario table.

    Keys: ``vehicles`` (a list; each a preset name or a vehicle table as read by
    :func:`railexu.vehicle.parameters.vehicle_from_dict`), ``leading_axle_position`` (m, default
    0), and either ``coupler_distances`` (m, last axle to first axle, one number for all or one
    per pair) or ``coupling_gap`` (m between coupling planes, the overhangs added; default 0).
    """
    from railexu.vehicle.parameters import vehicle_from_dict
    from railexu.vehicle.presets import load_preset

    if not isinstance(data, dict):
        raise ScenarioError(key, data, "a table")
    allowed = {"vehicles", "coupler_distances", "coupling_gap", "leading_axle_position"}
    for name, value in data.items():
        if name not in allowed:
            raise ScenarioError(f"{key} {name}", value, "not a key of the train: " + ", ".join(sorted(allowed)))
    entries = data.get("vehicles")
    if not isinstance(entries, list) or not entries:
        raise ScenarioError(f"{key} vehicles", entries, "a list of preset names or vehicle tables")
    section = key.strip("[]")
    vehicles = [load_preset(v, key=f"{key} vehicles.{i}") if isinstance(v, str)
                else vehicle_from_dict(v, key=f"[{section}.vehicles.{i}]") for i, v in enumerate(entries)]
    start = data.get("leading_axle_position", 0.0)
    if "coupler_distances" in data and "coupling_gap" in data:
        raise ScenarioError(f"{key} coupling_gap", data["coupling_gap"], "not together with coupler_distances")
    if "coupler_distances" in data:
        return Train(vehicles=tuple(vehicles), coupler_distances=data["coupler_distances"],
                     leading_axle_position=start)
    gap = _check(f"{key} coupling_gap", data.get("coupling_gap", 0.0), strict=False, unit="m")
    return Train.coupled(vehicles, coupling_gap=gap, leading_axle_position=start)
