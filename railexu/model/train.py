"""A train on per-wheel 2-DOF tracks: the vehicle, track and contact builders joined wheel by wheel.

For every vehicle of the train, in order, :func:`add_train_on_two_dof_tracks` adds

1. the vehicle (:func:`railexu.model.vehicle.add_vehicle`, or a user's builder), its wheels placed
   where the track and the Hertz contact put them at equilibrium;
2. for each of its wheels, leading axle first: a private 2-DOF track
   (:func:`railexu.model.track.add_two_dof_track`), the contact law
   (:func:`railexu.model.contact.hertz_force_law`) joined through the track's
   :class:`~railexu.model.track.MarkerContactPoint`, and the sensors of every result quantity.

The static state follows from the vehicle's static wheel loads Q_i
(:func:`railexu.vehicle.static_wheel_loads`, the lever rule): each wheel's track deflects under its
own Q_i (:func:`railexu.statics.static_state`), and the wheel sits on the rail less the static Hertz
deflection, so a run without irregularity stays at rest. The paper's case (a row of wheels under a
fixed sprung mass) is the train whose vehicles are :class:`railexu.vehicle.FixedSprungMassWheel`;
it is built item for item as before.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from types import SimpleNamespace
from typing import Any, Callable, Sequence

import exudyn as exu
import numpy as np
from exudyn.itemInterface import MarkerNodeCoordinate, NodePointGround, SensorNode

from railexu.model.contact import contact_force_law
from railexu.model.joints import WheelAttachment
from railexu.model.track import TrackItems, add_two_dof_track
from railexu.model.vehicle import VehicleBuilder, VehicleItems, add_vehicle
from railexu.profiles.signal import ProfileSignal
from railexu.scenario import Slab, TwoDofTrack
from railexu.statics import StaticState, static_state
from railexu.vehicle import static_wheel_loads

_OUT = exu.OutputVariableType


@dataclass(kw_only=True)
class WheelModel:
    """The Exudyn items of one wheel's system.

    ``sensors`` maps a result quantity to its sensor number: contact_force (N), approach
    (y_rail - y_wheel, m), wheel_displacement, wheel_velocity, rail_displacement, rail_velocity,
    sleeper_displacement, sleeper_velocity (m, m/s; absolute, from the unloaded configuration);
    ``columns`` the column of each in its stored data (0 is the time). Without an ``"approach"``
    sensor the approach is ``rail_displacement - wheel_displacement``; without a
    ``"contact_force"`` sensor the force is ``force_from_deflection(approach - eps)``, the contact
    law in numpy (N from m; :mod:`railexu.model.condensed`).
    """

    wheel: WheelAttachment
    track: TrackItems
    contact: int
    sensors: dict[str, int]
    columns: dict[str, int]
    statics: StaticState
    profile: ProfileSignal
    rolled_start: float
    position_start: float
    force_from_deflection: Callable[[np.ndarray], np.ndarray] | None = field(default=None, repr=False)

    @property
    def label(self) -> str:
        """``"vehicle i axle j"``: which wheel this is."""
        return self.wheel.label


@dataclass(kw_only=True)
class ModelItems:
    """What :func:`add_train_on_two_dof_tracks` added: the ground, the vehicles, every wheel."""

    ground_node: int
    ground_marker: int
    vehicles: list[VehicleItems]
    wheels: list[WheelModel]
    contact_model: str
    track: TwoDofTrack
    user_functions: list = field(default_factory=list, repr=False)


def add_train_on_two_dof_tracks(mbs, *, vehicles: Sequence[Any], first_axle_positions: Sequence[float],
                                track: TwoDofTrack, profiles: Sequence[ProfileSignal], contact_model: str,
                                hertz_constant: float, speed: float, gravity: float,
                                support: str = "ballast", slab: Slab | None = None,
                                builders: Sequence[VehicleBuilder | None] | None = None,
                                rolled_starts: Sequence[float] | None = None,
                                first_vehicle_index: int = 0,
                                wheel_radius: float | None = None) -> ModelItems:
    """Add every vehicle, each wheel on its own 2-DOF track with its Hertz contact (not assembled).

    Parameters
    ----------
    mbs : exudyn.MainSystem
        The system to add to; the caller owns it (and calls ``mbs.Assemble()``).
    vehicles : sequence
        The vehicles (:data:`railexu.vehicle.Vehicle`), leading first.
    first_axle_positions : sequence of float
        Position of each vehicle's leading axle along the rail at t = 0, m.
    track : TwoDofTrack
        The 2-DOF track under every wheel.
    profiles : sequence of ProfileSignal
        One irregularity per wheel, in axle order through the train, each starting under its wheel.
    contact_model : str
        ``"nonlinear"``, ``"linear"`` or ``"winkler"``.
    hertz_constant : float
        K_H, N/m^1.5.
    speed : float
        m/s.
    gravity : float
        m/s^2.
    support : str
        ``"ballast"`` or ``"slab"``.
    slab : Slab, optional
        With ``support = "slab"``.
    builders : sequence, optional
        One vehicle builder per vehicle (None: by its kind; see
        :class:`railexu.model.vehicle.VehicleBuilder`).
    rolled_starts : sequence of float, optional
        Rolled distance of each wheel's profile at t = 0, m (default 0: each profile starts under
        its wheel; give the wheel positions for profiles laid out along the rail from its origin).
    first_vehicle_index : int
        0-based index in the train of the first vehicle given (labels ``"vehicle i axle j"``), for
        a train built in parts.
    wheel_radius : float, optional
        Wheel radius, m; needed by ``contact_model = "winkler"``
        (:func:`railexu.model.contact.contact_force_law`).
    """
    ground_node = mbs.AddNode(NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
    ground_marker = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=ground_node, coordinate=0))
    items = ModelItems(ground_node=ground_node, ground_marker=ground_marker, vehicles=[], wheels=[],
                       contact_model=contact_model, track=track)
    cache: dict[float, StaticState] = {}

    def state(force: float) -> StaticState:
        """The wheel's track and contact at equilibrium under its static force (N)."""
        if force not in cache:
            cache[force] = static_state(SimpleNamespace(static_load=force, unsprung_mass=0.0), track,
                                        hertz_constant, gravity, support)
        return cache[force]

    remaining = list(profiles)
    starts = list(rolled_starts) if rolled_starts is not None else [0.0] * len(remaining)
    for index, (vehicle, first) in enumerate(zip(vehicles, first_axle_positions, strict=True)):
        builder = builders[index] if builders is not None else None
        index += first_vehicle_index
        if builder is None and hasattr(vehicle, "kind"):  # the lever rule: every load before building
            displacements = [state(float(q)).wheel for q in static_wheel_loads(vehicle, gravity)]
        else:  # a user's builder (or vehicle) computes its loads and asks where each wheel sits
            displacements = lambda force, position: state(force).wheel  # noqa: E731
        added = add_vehicle(mbs, vehicle, ground_marker=ground_marker, gravity=gravity,
                            first_axle_position=float(first), vehicle_index=index,
                            wheel_static_displacements=displacements, builder=builder)
        items.vehicles.append(added)
        for wheel in added.wheels:
            if not remaining:
                raise ValueError(f"need one profile per wheel: {len(profiles)} for more wheels")
            items.wheels.append(_add_wheel_system(mbs, items, wheel, state(wheel.static_force),
                                                  remaining.pop(0), starts.pop(0), track=track, support=support,
                                                  slab=slab, hertz_constant=hertz_constant, speed=speed,
                                                  gravity=gravity, wheel_radius=wheel_radius))
    if remaining:
        raise ValueError(f"need one profile per wheel: {len(profiles)} for {len(items.wheels)} wheels")
    return items


def _add_wheel_system(mbs, items: ModelItems, wheel: WheelAttachment, statics: StaticState,
                      profile: ProfileSignal, rolled_start: float, *, track: TwoDofTrack, support: str,
                      slab: Slab | None, hertz_constant: float, speed: float, gravity: float,
                      wheel_radius: float | None = None) -> WheelModel:
    """One wheel's track, contact and sensors."""
    track_items = add_two_dof_track(mbs, track, statics, ground_marker=items.ground_marker,
                                    gravity=gravity, support=support, slab=slab)
    point = track_items.contact_point
    law = contact_force_law(items.contact_model, hertz_constant=hertz_constant,
                            static_force=statics.contact_force, static_deflection=statics.deflection,
                            linear_stiffness=statics.linear_stiffness, profile=profile, speed=speed,
                            wheel_radius=wheel_radius, rolled_start=rolled_start)
    contact, user_function = point.add_connector(mbs, wheel, law)
    items.user_functions.append(user_function)

    def node(number: int, variable) -> int:
        return mbs.AddSensor(SensorNode(nodeNumber=number, storeInternal=True, outputVariableType=variable))

    sensors = {**point.add_sensors(mbs, contact),
               "wheel_displacement": node(wheel.node, _OUT.Coordinates),
               "wheel_velocity": node(wheel.node, _OUT.Coordinates_t),
               "rail_displacement": node(track_items.rail_node, _OUT.Coordinates),
               "rail_velocity": node(track_items.rail_node, _OUT.Coordinates_t),
               "sleeper_displacement": node(track_items.sleeper_node, _OUT.Coordinates),
               "sleeper_velocity": node(track_items.sleeper_node, _OUT.Coordinates_t)}
    columns = {name: 1 for name in sensors}
    columns["wheel_displacement"] = columns["wheel_velocity"] = 1 + wheel.coordinate
    return WheelModel(wheel=wheel, track=track_items, contact=contact, sensors=sensors, columns=columns,
                      statics=statics, profile=profile, rolled_start=rolled_start, position_start=wheel.position)
