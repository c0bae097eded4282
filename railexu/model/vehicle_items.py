"""What a vehicle builder hands back: its bodies, suspensions, sensors and wheel attachments.

The data classes every vehicle builder (:mod:`railexu.model.vehicle_builders`, or a user's own,
see :class:`VehicleBuilder`) returns, and :func:`static_displacements`, which says where the wheels
sit at equilibrium.
"""
from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from railexu.model.joints import WheelAttachment

#: Where the wheels are at equilibrium: None (all at 0), one displacement per wheel (m, axle
#: order), or ``f(static_force_N, position_m) -> displacement_m``.
WheelStaticDisplacements = Sequence[float] | Callable[[float, float], float] | None


@dataclass(kw_only=True)
class BodyItems:
    """One body of a vehicle.

    Attributes
    ----------
    node, object : int
        Exudyn node and object numbers.
    vertical_coordinate : int
        Index of the vertical coordinate in the node (1 for the 2-D nodes, 0 for ``Node1D``).
    position : float
        Position of the body's centre of mass along the rail at t = 0, m.
    mass : float
        kg.
    static_displacement : float
        Static vertical displacement of the centre of mass, m.
    static_pitch : float
        Static pitch angle, rad (0 for bodies without pitch).
    """

    node: int
    object: int
    vertical_coordinate: int
    position: float
    mass: float
    static_displacement: float
    static_pitch: float = 0.0


@dataclass(kw_only=True)
class BodySensor:
    """A sensor of a body quantity: ``mbs.GetSensorStoredData(sensor)[:, column]`` (column 0 is the
    time) holds it, in ``unit``; with ``terms``, the quantity is the weighted sum of columns
    ``sum(weight * data[:, column] for column, weight in terms)`` (a point's acceleration from a
    body's bounce and pitch accelerations, :mod:`railexu.model.condensed`)."""

    sensor: int
    column: int
    unit: str
    terms: tuple[tuple[int, float], ...] = ()

    def values(self, data: np.ndarray) -> np.ndarray:
        """The quantity from the sensor's stored ``data`` (rows: samples, column 0 the time)."""
        if not self.terms:
            return data[:, self.column]
        return sum(weight * data[:, column] for column, weight in self.terms)

@dataclass(kw_only=True)
class VehicleItems:
    """What a vehicle builder added.

    Attributes
    ----------
    vehicle : Any
        The vehicle parameters it was built from.
    index : int
        0-based index of the vehicle in the train.
    bodies : dict of str to BodyItems
        ``"carbody"``, ``"bogie 1"``, ``"bogie 2"`` (bogie 1 leads), ``"wheel 1"`` ... (axle order).
    suspensions : dict of str to int
        Object numbers: ``"primary 1"`` ... (axle order), ``"secondary 1"``, ``"secondary 2"``.
    wheels : list of WheelAttachment
        One per axle, leading axle first.
    sensors : dict of str to BodySensor
        ``"carbody bounce"`` (m), ``"carbody pitch"`` (rad, nose up), ``"carbody acceleration over
        bogie 1"`` (m/s^2, vertical, at the pivot), ..., ``"carbody acceleration at x=..."`` for
        extra points, ``"bogie j bounce"``, ``"bogie j pitch"``, ``"bogie j acceleration"`` (at
        its centre); none for the fixed-sprung-mass wheel.
    loads, constraints : list of int
        The weight loads (and the fixed-sprung-mass wheel's static load) and the constraints
        holding x.
    """

    vehicle: Any
    index: int
    bodies: dict[str, BodyItems] = field(default_factory=dict)
    suspensions: dict[str, int] = field(default_factory=dict)
    wheels: list[WheelAttachment] = field(default_factory=list)
    sensors: dict[str, BodySensor] = field(default_factory=dict)
    loads: list[int] = field(default_factory=list)
    constraints: list[int] = field(default_factory=list)


class VehicleBuilder(Protocol):
    """The signature every vehicle builder has (see the module docstring for the protocol)."""

    def __call__(self, mbs, vehicle, *, ground_marker: int, gravity: float, first_axle_position: float,
                 vehicle_index: int = 0,
                 wheel_static_displacements: WheelStaticDisplacements = None) -> VehicleItems:
        ...


def static_displacements(spec: WheelStaticDisplacements, forces: Sequence[float],
                         positions: Sequence[float]) -> list[float]:
    """The wheels' static displacements (m) from ``spec`` (see :data:`WheelStaticDisplacements`)."""
    if spec is None:
        return [0.0] * len(forces)
    if callable(spec):
        return [float(spec(float(f), float(x))) for f, x in zip(forces, positions)]
    values = [float(v) for v in spec]
    if len(values) != len(forces):
        raise ValueError(f"need {len(forces)} wheel static displacements, got {len(values)}")
    return values


def wheel_label(vehicle_index: int, axle: int) -> str:
    """``"vehicle i axle j"`` (1-based) for 0-based indices."""
    return f"vehicle {vehicle_index + 1} axle {axle + 1}"


__all__ = ["BodyItems", "BodySensor", "VehicleBuilder", "VehicleItems", "WheelStaticDisplacements",
           "static_displacements", "wheel_label"]
