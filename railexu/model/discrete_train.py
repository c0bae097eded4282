"""The whole train in one Exudyn system on one discretely supported rail.

:func:`add_train_on_discrete_track` adds the rail (:func:`railexu.model.discrete_track.add_discrete_track`),
every vehicle (:func:`railexu.model.vehicle.add_vehicle`) and every wheel's Hertz contact at its
moving position x_i(t) = x_i(0) + V t (:class:`railexu.model.discrete_contact.DiscreteContactPoint`),
so the wheels interact through the rail.

Statics: the static wheel loads Q_i follow from each vehicle (the lever rule,
:func:`railexu.vehicle.static_wheel_loads`); the rail's static line under all of them together and
the track's own weight is :func:`railexu.model.discrete_track.static_solution`, and each wheel
starts at the rail's static displacement under it less its static Hertz deflection
``delta0 = (Q_i / K_H)^(2/3)``: a perfect wheel on a perfect rail starts at rest (it then feels
only the sleeper passing).

Positions: the scenario's x (that of ``[bogie] start`` / ``[train] leading_axle_position``) is the
rail's own coordinate plus ``track.rail_start``; the vehicles and the results use the scenario's.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Sequence

import exudyn as exu
from exudyn.itemInterface import MarkerNodeCoordinate, NodePointGround, SensorNode

from railexu.hertz import linear_stiffness, static_deflection
from railexu.model.contact import contact_force_law
from railexu.model.discrete_track import DiscreteTrackItems, StaticWheel, add_discrete_track
from railexu.model.discrete_rail import hermite
from railexu.model.train import ModelItems, WheelModel
from railexu.model.vehicle import add_vehicle
from railexu.profiles.signal import ProfileSignal
from railexu.scenario import DiscreteTrack
from railexu.statics import StaticState
from railexu.vehicle import axle_offsets, static_wheel_loads

_OUT = exu.OutputVariableType

#: Column of each wheel quantity in the hub's wheel sensor (after the time, 6 per wheel).
WHEEL_COLUMNS = ("contact_force", "approach", "rail_displacement", "rail_velocity", "sleeper_displacement",
                 "sleeper_velocity")


@dataclass(kw_only=True)
class DiscreteModelItems(ModelItems):
    """What :func:`add_train_on_discrete_track` added: :class:`~railexu.model.train.ModelItems`
    (``track`` is the :class:`~railexu.scenario.DiscreteTrack`) plus the rail's items.

    Attributes
    ----------
    rail : DiscreteTrackItems or FloatingSlabItems
        The rail, sleepers (or slab), contact hub and the receiver sensors (``rail.sensors``).
    wheel_sensor : int
        The one sensor of every wheel's contact force, approach, rail and sleeper motion under it
        (columns :data:`WHEEL_COLUMNS` per wheel).
    receiver_rest : dict of str to float
        Rail and sleeper (floating slab: the slab under the rail) displacement at the receiver at rest under the track's own weight only
        (no train), m: the receiver displacements are reported from there.
    """

    rail: Any = None  # DiscreteTrackItems, or FloatingSlabItems with support = "slab"
    wheel_sensor: int = -1
    receiver_rest: dict[str, float] | None = None


def add_train_on_discrete_track(mbs, *, vehicles: Sequence[Any], first_axle_positions: Sequence[float],
                                track: DiscreteTrack, profiles: Sequence[ProfileSignal], contact_model: str,
                                hertz_constant: float, speed: float, gravity: float, duration: float,
                                receiver_position: float | None = None,
                                rolled_starts: Sequence[float] | None = None,
                                wheel_radius: float | None = None,
                                contact_coupling: str = "implicit") -> DiscreteModelItems:
    """Add the rail, every vehicle and every wheel's contact on the rail (not assembled).

    Parameters
    ----------
    mbs : exudyn.MainSystem
        The system to add to; the caller owns it (and calls ``mbs.Assemble()``).
    vehicles : sequence
        The vehicles (:data:`railexu.vehicle.Vehicle`), leading first.
    first_axle_positions : sequence of float
        Each vehicle's leading axle at t = 0, m (scenario coordinate).
    track : DiscreteTrack
        The track, placed and sized (``rail_start`` and ``sleepers`` set).
    profiles : sequence of ProfileSignal
        One irregularity per wheel, axle order through the train.
    contact_model : str
        ``"nonlinear"`` or ``"linear"`` (``"winkler"`` works too: its law is symbolic as well).
    hertz_constant : float
        K_H, N/m^1.5.
    speed : float
        m/s.
    gravity : float
        m/s^2.
    duration : float
        Simulated time, s (sets how far the contacts roll).
    receiver_position : float, optional
        Receiver position (scenario coordinate), m; default mid-rail.
    rolled_starts : sequence of float, optional
        Rolled distance of each wheel's profile at t = 0, m (default 0).
    wheel_radius : float, optional
        Wheel radius, m (the winkler contact needs it).
    contact_coupling : str
        ``"implicit"`` or ``"predicted"`` (see :func:`railexu.model.discrete_track.add_discrete_track`).
    """
    if track.sleepers is None or track.rail_start is None:
        raise ValueError("the discrete track must be placed and sized first (rail_start, sleepers): "
                         "parse it from a scenario, or set both")
    ground_node = mbs.AddNode(NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
    ground_marker = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=ground_node, coordinate=0))
    loads = [[float(q) for q in static_wheel_loads(v, gravity)] for v in vehicles]
    positions = [[float(first) + float(a) for a in axle_offsets(v)] for v, first in zip(vehicles, first_axle_positions)]
    flat_loads = [q for group in loads for q in group]
    flat_positions = [x for group in positions for x in group]
    if len(profiles) != len(flat_loads):
        raise ValueError(f"need one profile per wheel: {len(profiles)} for {len(flat_loads)} wheels")
    receiver = None if receiver_position is None else track.to_rail(receiver_position)
    common = dict(gravity=gravity,
                  wheels=[StaticWheel(track.to_rail(x), q) for x, q in zip(flat_positions, flat_loads)],
                  speed=speed, receiver_position=receiver, travel=speed * duration + 1e-6,
                  end_clearance=max(track.end_clearance - 1e-6, 0.0),  # checked by the parser
                  contact_coupling=contact_coupling)
    if track.support == "slab":  # the rail on pads on the floating slab (its bearing to rigid ground)
        from railexu.model.floating_slab import add_floating_slab_track

        rail = add_floating_slab_track(mbs, track, track.slab, **common)
    else:
        rail = add_discrete_track(mbs, track, ground_marker=ground_marker, **common)
    deflections = [static_deflection(q, hertz_constant) for q in flat_loads]
    wheel_displacements = [p.static_rail_displacement - d for p, d in zip(rail.contact_points, deflections)]
    items = DiscreteModelItems(ground_node=ground_node, ground_marker=ground_marker, vehicles=[], wheels=[],
                               contact_model=contact_model, track=track, rail=rail)
    starts = list(rolled_starts) if rolled_starts is not None else [0.0] * len(flat_loads)
    index = 0
    for v, (vehicle, first) in enumerate(zip(vehicles, first_axle_positions, strict=True)):
        count = len(loads[v])
        added = add_vehicle(mbs, vehicle, ground_marker=ground_marker, gravity=gravity,
                            first_axle_position=float(first), vehicle_index=v,
                            wheel_static_displacements=wheel_displacements[index:index + count])
        items.vehicles.append(added)
        for wheel in added.wheels:
            point = rail.contact_points[index]
            force, delta0 = flat_loads[index], deflections[index]
            statics = StaticState(contact_force=force, deflection=delta0,
                                  linear_stiffness=linear_stiffness(hertz_constant, delta0),
                                  wheel=wheel_displacements[index], rail=point.static_rail_displacement,
                                  sleeper=_static_sleeper(rail, track, point.position), support_force=force)
            law = contact_force_law(contact_model, hertz_constant=hertz_constant, static_force=force,
                                    static_deflection=delta0, linear_stiffness=statics.linear_stiffness,
                                    profile=profiles[index], speed=speed, wheel_radius=wheel_radius,
                                    rolled_start=starts[index])
            connector, keep = point.add_connector(mbs, wheel, law)
            items.user_functions.append(keep)
            items.wheels.append(WheelModel(wheel=wheel, track=rail, contact=connector, sensors={}, columns={},
                                           statics=statics, profile=profiles[index], rolled_start=starts[index],
                                           position_start=wheel.position))
            index += 1
    hub = rail.contact_points[0].hub
    items.wheel_sensor = hub.add_wheel_sensor(mbs, _pad_supports(rail), track.sleeper_spacing)
    for i, (model, wheel) in enumerate(zip(items.wheels, [w.wheel for w in items.wheels])):
        model.sensors = {name: items.wheel_sensor for name in WHEEL_COLUMNS}
        model.columns = {name: 1 + 6 * i + c for c, name in enumerate(WHEEL_COLUMNS)}
        model.sensors["wheel_displacement"] = mbs.AddSensor(SensorNode(nodeNumber=wheel.node, storeInternal=True,
                                                                       outputVariableType=_OUT.Coordinates))
        model.sensors["wheel_velocity"] = mbs.AddSensor(SensorNode(nodeNumber=wheel.node, storeInternal=True,
                                                                   outputVariableType=_OUT.Coordinates_t))
        model.columns["wheel_displacement"] = model.columns["wheel_velocity"] = 1 + wheel.coordinate
    items.receiver_rest = _receiver_rest(rail, track, gravity)
    return items


def _is_slab(rail) -> bool:
    return hasattr(rail, "slab_mesh")


def _pad_supports(rail) -> list:
    """What carries each pad: the sleepers' nodes, or (block, coordinate) of the slab's w under each pad."""
    if _is_slab(rail):
        return [rail.slab_coordinate(int(n)) for n in rail.slab_mesh.pad_nodes]
    return rail.sleeper_nodes


def _pad_support_static(rail, static):
    """Static displacement of what carries each pad (sleeper, or the slab under the pad), m."""
    lower = static[2 * rail.mesh.nodes:]
    return lower[2 * rail.slab_mesh.pad_nodes] if _is_slab(rail) else lower


def _static_sleeper(rail, track: DiscreteTrack, x: float) -> float:
    """Static sleeper (or slab under the pads) displacement at rail position x (linear between the
    pads either side), m."""
    import numpy as np

    return float(np.interp(x, track.sleeper_positions(), _pad_support_static(rail, rail.static_coordinates)))


def _receiver_rest(rail: DiscreteTrackItems, track: DiscreteTrack, gravity: float) -> dict[str, float]:
    """Rail and nearest-sleeper displacement at the receiver under the track's own weight alone, m."""
    from railexu.model.discrete_track import static_solution

    h = rail.mesh.element_length
    node = int(round(rail.receiver_position / h))
    e = min(node, rail.mesh.elements - 1)
    xi = node - e
    if _is_slab(rail):  # the rail and the slab under the receiver
        from railexu.model.floating_slab import floating_slab_static_solution

        rest = floating_slab_static_solution(track, track.slab, [], gravity, rail.mesh, rail.slab_mesh)
        lower = float(rest[2 * rail.mesh.nodes + 2 * rail.slab_receiver_node])
    else:
        rest = static_solution(track, [], gravity, rail.mesh)
        lower = float(rest[2 * rail.mesh.nodes + rail.receiver_sleeper])
    return {"rail": float(hermite(float(xi), h) @ rest[2 * e:2 * e + 4]), "sleeper": lower}
