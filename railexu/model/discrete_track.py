"""One discretely supported rail in Exudyn, shared by every wheel of the train.

What is built
-------------
* **Rail**: Euler-Bernoulli (Hermite cubic) or Timoshenko (``track.beam``) beam elements (``elements_per_span`` per sleeper span,
  :mod:`railexu.model.discrete_rail`) in one ``ObjectGenericODE2`` holding the sparse mass,
  stiffness and (stiffness-proportional) damping matrices and the rail's weight as its constant
  force vector. Its coordinates (w, theta per beam node) live in ``NodeGenericODE2`` blocks of one
  sleeper span each; the beam node at the receiver is a block of its own, so that plain
  ``SensorNode`` items record the receiver's displacement, velocity and acceleration.
* **Sleepers**: a ``Node1D`` + ``Mass1D`` each, the pad a ``CoordinateSpringDamper`` from the sleeper
  to the rail node over it, the ballast a ``CoordinateSpringDamper`` to the ground marker, the
  sleeper's weight a ``LoadCoordinate``.
* **Moving contacts**: one ``ObjectGenericODE2`` without matrices for all wheels of the track, over
  the wheel nodes and the rail blocks the wheels roll over (``travel``), whose force function
  evaluates, per wheel, the Hermite shape functions ``N(x_i(t))`` of the element under the wheel at
  ``x_i(t) = x_i(0) + V t``: the approach ``u = N . q_rail - y_wheel``, the contact force
  ``F = law(u, t)`` (the symbolic law handed to ``add_connector``, evaluated through its own
  symbolic variables), ``+F`` on the wheel and ``-F N`` on the rail DOFs; its Jacobian user function
  returns the exact contact stiffness ``F'(u) g g^T`` as sparse triplets (``contact_coupling =
  "implicit"``, :class:`~railexu.model.discrete_contact.ContactHub`). With ``"predicted"``
  (:class:`~railexu.model.discrete_predicted.PredictedContactHub`) the same forces are
  ``LoadCoordinate`` items set once per step from the predicted state instead: several times
  faster on a long rail, for steps of about 1e-5 s. Contact force and approach of each wheel are
  sensor user functions (one state evaluation per step, cached for all wheels), or one sensor of
  every wheel's histories (``ContactHub.add_wheel_sensor``, what railexu runs use).

Why beam elements and not a modal rail
--------------------------------------
A modal rail (simply supported, sine modes) is smooth in x but couples every mode through every
pad: a dense matrix of (modes + sleepers)^2, about 360^2 for a 70 m track to 6 kHz, factorised and
multiplied at every step, and the contact needs all modes at every evaluation. The beam elements
give a banded sparse system (EigenSparse) with the receiver and the sleepers on nodes (plain node
sensors, no linear combination to record), and a contact touches 4 DOFs. The element-passing
frequency ``V/h = elements_per_span * V/d`` is a harmonic of the sleeper-passing frequency, so the
mesh adds no line of its own to the contact-force spectrum. A symbolic (C++) moving contact was
tried first and dropped: in Exudyn 1.13.6 a named ``exudyn.symbolic.Vector`` of more than about 6
entries (the coordinate vector) crashes the interpreter when indexed (``q[0]`` kept in a variable)
or multiplied with another vector, and ``Vector(list)`` keeps no reference to the list's entries.
So the moving contacts are a Python function, one call per residual evaluation for all wheels
(about 3 per step); ``validation/bench_discrete.py`` prints what that costs.

Ends
----
The rail is free at both ends, d/2 beyond the first and last sleeper. Keep the wheels and the
receiver several metres (``end_clearance``) from the ends; the tests show that doubling the length
changes the receiver result by < 1 %.

Damping
-------
Loss factors become viscous dampers at ``loss_reference_frequency`` (see
:mod:`railexu.track.discrete`); the independent periodic solution uses the same model.

Statics
-------
:func:`static_solution` solves ``K q = f`` (rail weight, sleeper weights, the wheels' static forces
at their positions at t = 0) with the track's own sparse matrices; the builder puts every node
there, so that a perfect wheel on a perfect rail at rest stays at rest (a test checks it against
``mbs.SolveStatic``).
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import exudyn as exu
import numpy as np
import scipy.sparse.linalg as spla
from exudyn.itemInterface import (
    CoordinateSpringDamper,
    LoadCoordinate,
    MarkerNodeCoordinate,
    Mass1D,
    Node1D,
    ObjectGenericODE2,
)

from railexu.model.discrete_contact import DiscreteContactPoint
from railexu.model.discrete_parts import (add_blocks, add_contact_points, add_node_sensor, checked_travel,
                                          linearised_system, matrix_container, rail_dof, unit_force_response)
from railexu.model.discrete_rail import RailMesh, rail_matrices, rail_mesh, solve_static, system_matrices
from railexu.scenario import DiscreteTrack

_OUT = exu.OutputVariableType
esym = exu.symbolic


@dataclass(frozen=True)
class StaticWheel:
    """A wheel's position at t = 0 (m) and the static force it carries (N, > 0)."""

    position: float
    static_force: float


def static_solution(track: DiscreteTrack, wheels: Sequence[Any], gravity: float,
                    mesh: RailMesh | None = None) -> np.ndarray:
    """Static coordinates [rail w/theta per node, sleepers] (m, rad) under weights and wheel loads.

    Parameters
    ----------
    track : DiscreteTrack
        The track.
    wheels : sequence
        Objects with ``position`` (m, at t = 0) and ``static_force`` (N) (a
        :class:`~railexu.model.joints.WheelAttachment` or :class:`StaticWheel`).
    gravity : float
        g, m/s^2 (0: no self weight).
    mesh : RailMesh, optional
        The rail's elements (default: :func:`railexu.model.discrete_rail.rail_mesh` of ``track``).
    """
    mesh = mesh or rail_mesh(track)
    _, k, _, weight = system_matrices(track, mesh)
    return solve_static(track, mesh, k, weight, wheels, gravity)


@dataclass(kw_only=True)
class DiscreteTrackItems:
    """What :func:`add_discrete_track` added.

    Attributes
    ----------
    mesh : RailMesh
        The rail's mesh.
    rail : int
        The rail's ``ObjectGenericODE2``.
    rail_blocks : list of int
        Its ``NodeGenericODE2`` blocks, in order along x.
    sleeper_nodes, sleeper_masses, pads, ballast, sleeper_loads : list of int
        Per sleeper: node, Mass1D, pad and ballast spring-dampers, weight load.
    contact_points : list of DiscreteContactPoint
        One per wheel, in the order given.
    receiver_position : float
        Where the receiver sensors are: the beam node nearest to the requested position, m.
    receiver_sleeper : int
        Index of the sleeper nearest to the receiver.
    sensors : dict of str to int
        ``receiver_displacement``, ``receiver_velocity``, ``receiver_acceleration`` (SensorNode of
        the receiver's block: columns time, w (m, m/s, m/s^2; upward), theta),
        ``sleeper_displacement``, ``sleeper_velocity`` (nearest sleeper: time, value).
    static_coordinates : ndarray
        The static solution the track starts from [rail DOFs, sleepers].
    """

    mesh: RailMesh
    rail: int
    rail_blocks: list[int]
    sleeper_nodes: list[int]
    sleeper_masses: list[int]
    pads: list[int]
    ballast: list[int]
    sleeper_loads: list[int]
    contact_points: list[DiscreteContactPoint]
    receiver_position: float
    receiver_sleeper: int
    sensors: dict[str, int]
    static_coordinates: np.ndarray
    layout: Any = field(repr=False)
    keep: list = field(default_factory=list, repr=False)

    def rail_coordinate(self, beam_node: int) -> tuple[int, int]:
        """(node number, coordinate index of w) of a beam node."""
        return self.layout.locate(beam_node)


def add_discrete_track(mbs, track: DiscreteTrack, *, ground_marker: int, gravity: float,
                       wheels: Sequence[Any] = (), speed: float = 0.0, receiver_position: float | None = None,
                       travel: float | None = None, end_clearance: float = 3.0,
                       contact_coupling: str = "implicit") -> DiscreteTrackItems:
    """Add the discretely supported rail, its sleepers, one contact point per wheel and the receiver sensors.

    Parameters
    ----------
    mbs : exudyn.MainSystem
        The system to add to (not assembled).
    track : DiscreteTrack
        The track.
    ground_marker : int
        A ``MarkerNodeCoordinate`` on a ground node (the ballast's lower end).
    gravity : float
        g, m/s^2 (0: no self weight).
    wheels : sequence
        One object per wheel with ``position`` (m, at t = 0) and ``static_force`` (N):
        :class:`~railexu.model.joints.WheelAttachment` or :class:`StaticWheel` (when the vehicle is
        built after the track, from each contact point's ``static_rail_displacement``).
    speed : float
        Train speed, m/s (towards +x): wheel i is at ``position_i + speed * t``.
    receiver_position : float, optional
        Receiver position, m (default: mid-track); rounded to the nearest beam node.
    travel : float, optional
        Distance each wheel rolls during the run, m (sets the rail blocks a contact spans; default:
        to ``end_clearance`` from the far end).
    end_clearance : float
        Least distance of a wheel or the receiver from a rail end, m.
    contact_coupling : str
        ``"implicit"``: the contacts are one ``ObjectGenericODE2`` in the Newton iteration
        (:class:`~railexu.model.discrete_contact.ContactHub`); ``"predicted"``: loads set once per
        step from the predicted state (:class:`~railexu.model.discrete_predicted.PredictedContactHub`,
        several times faster on long rails, for steps of about 1e-5 s).

    Returns
    -------
    DiscreteTrackItems
    """
    mesh = rail_mesh(track)
    length = track.length
    h = mesh.element_length
    if receiver_position is None:
        receiver_position = 0.5 * length
    receiver_node = int(round(receiver_position / h))
    travel = checked_travel(length, wheels, speed, receiver_position, travel, end_clearance)
    static = static_solution(track, wheels, gravity, mesh)
    nr = 2 * mesh.nodes
    # blocks: one sleeper span each, the receiver node alone
    ne = int(track.elements_per_span)
    layout = add_blocks(mbs, static, set(range(0, mesh.nodes, ne)) | {receiver_node, receiver_node + 1}, mesh.nodes)
    blocks = layout.blocks
    mass, stiffness, damping, weight = rail_matrices(track, mesh)
    rail = mbs.AddObject(ObjectGenericODE2(nodeNumbers=blocks, massMatrix=matrix_container(mass),
                                           stiffnessMatrix=matrix_container(stiffness),
                                           dampingMatrix=matrix_container(damping),
                                           forceVector=list(gravity * weight)))
    sleeper_nodes, sleeper_masses, pads, ballast, loads = [], [], [], [], []
    for n, beam_node in enumerate(mesh.sleeper_nodes):
        node = mbs.AddNode(Node1D(referenceCoordinates=[0.0], initialCoordinates=[static[nr + n]],
                                  initialVelocities=[0.0]))
        sleeper_masses.append(mbs.AddObject(Mass1D(nodeNumber=node, mass=track.sleeper_mass)))
        marker = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=0))
        block, c = layout.locate(int(beam_node))
        rail_marker = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=block, coordinate=c))
        pads.append(mbs.AddObject(CoordinateSpringDamper(markerNumbers=[marker, rail_marker],
                                                         stiffness=track.pad_stiffness,
                                                         damping=track.pad_viscous_damping)))
        ballast.append(mbs.AddObject(CoordinateSpringDamper(markerNumbers=[ground_marker, marker],
                                                            stiffness=track.ballast_stiffness,
                                                            damping=track.ballast_viscous_damping)))
        if gravity:
            loads.append(mbs.AddLoad(LoadCoordinate(markerNumber=marker, load=-track.sleeper_mass * gravity)))
        sleeper_nodes.append(node)
    contact_points = add_contact_points(mesh, layout, wheels, static, speed=speed, travel=travel,
                                        contact_coupling=contact_coupling)
    receiver_block = blocks[int(layout.block_of_node[receiver_node])]
    receiver_sleeper = int(np.argmin(np.abs(track.sleeper_positions() - receiver_node * h)))
    sensors = {
        "receiver_displacement": add_node_sensor(mbs, receiver_block, _OUT.Coordinates),
        "receiver_velocity": add_node_sensor(mbs, receiver_block, _OUT.Coordinates_t),
        "receiver_acceleration": add_node_sensor(mbs, receiver_block, _OUT.Coordinates_tt),
        "sleeper_displacement": add_node_sensor(mbs, sleeper_nodes[receiver_sleeper], _OUT.Coordinates),
        "sleeper_velocity": add_node_sensor(mbs, sleeper_nodes[receiver_sleeper], _OUT.Coordinates_t),
    }
    return DiscreteTrackItems(mesh=mesh, rail=rail, rail_blocks=blocks, sleeper_nodes=sleeper_nodes,
                              sleeper_masses=sleeper_masses, pads=pads, ballast=ballast, sleeper_loads=loads,
                              contact_points=contact_points, receiver_position=receiver_node * h,
                              receiver_sleeper=receiver_sleeper, sensors=sensors, static_coordinates=static,
                              layout=layout)


def model_receptance(mbs, items: DiscreteTrackItems, frequency, force_position: float,
                     response_positions) -> np.ndarray:
    """Receptance of the built, assembled Exudyn track from its linearised system, m/N.

    ``mbs.ComputeLinearizedSystem`` gives M, K, D of the assembled system (wheels and contacts,
    if any, included as linearised there); the response to a unit downward force at
    ``force_position`` (m, on a beam node) is solved per frequency (sparse LU).

    Returns
    -------
    ndarray
        Complex displacement per unit force in the direction of the force, shape
        ``(len(frequency), len(response_positions))``.
    """
    m, k, d = linearised_system(mbs)
    return unit_force_response(m, k, d, frequency, rail_dof(mbs, items, force_position),
                               [rail_dof(mbs, items, x) for x in np.atleast_1d(response_positions)])


@dataclass(kw_only=True)
class BuiltReceptance:
    """Point receptances of the built Exudyn track at mid-rail (see :func:`built_track_receptance`).

    Attributes
    ----------
    frequency : ndarray
        Hz.
    over_sleeper, midspan : ndarray
        Complex point receptance over a sleeper and at the midspan beside it, m/N (displacement in
        the direction of the force).
    over_sleeper_position, midspan_position : float
        Where, in the rail's coordinate (0 at its start), m.
    """

    frequency: np.ndarray
    over_sleeper: np.ndarray
    midspan: np.ndarray
    over_sleeper_position: float
    midspan_position: float


def built_track_receptance(track: DiscreteTrack, frequency) -> BuiltReceptance:
    """Build ``track`` alone in a fresh Exudyn system (no wheels, no gravity), assemble it and take
    its point receptances over the sleeper nearest mid-rail and at the midspan before it from the
    linearised system (:func:`model_receptance`).

    Parameters
    ----------
    track : DiscreteTrack
        The track (``sleepers`` set).
    frequency : array_like
        Hz.
    """
    from exudyn.itemInterface import NodePointGround

    d = track.sleeper_spacing
    midspan = (track.sleepers // 2) * d               # sleepers at (n + 1/2) d: midspans at n d
    over_sleeper = midspan + 0.5 * d
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    ground = mbs.AddNode(NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
    marker = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=ground, coordinate=0))
    items = add_discrete_track(mbs, track, ground_marker=marker, gravity=0.0, receiver_position=midspan,
                               end_clearance=0.0)
    mbs.Assemble()
    frequency = np.atleast_1d(np.asarray(frequency, dtype=float))
    point = point_receptances(mbs, items, frequency, [over_sleeper, midspan])
    return BuiltReceptance(frequency=frequency, over_sleeper=point[:, 0], midspan=point[:, 1],
                           over_sleeper_position=over_sleeper, midspan_position=midspan)


def point_receptances(mbs, items: DiscreteTrackItems, frequency, positions) -> np.ndarray:
    """Point receptances at several positions (m, on beam nodes) of the built, assembled track, one
    sparse LU factorisation per frequency for all of them (as :func:`model_receptance`), m/N.

    Parameters
    ----------
    mbs : exudyn.MainSystem
        The assembled system.
    items : DiscreteTrackItems
        What :func:`add_discrete_track` added.
    frequency : array_like
        Hz.
    positions : sequence of float
        Rail positions, m.

    Returns
    -------
    ndarray
        Complex, shape ``(len(frequency), len(positions))``.
    """
    m, k, d = linearised_system(mbs)
    dofs = [rail_dof(mbs, items, x) for x in positions]
    rhs = np.zeros((k.shape[0], len(dofs)), dtype=complex)
    rhs[dofs, np.arange(len(dofs))] = 1.0
    out = []
    for f in np.atleast_1d(frequency):
        omega = 2.0 * np.pi * f
        lu = spla.splu((k + 1j * omega * d - omega**2 * m).tocsc())
        out.append(lu.solve(rhs)[dofs, np.arange(len(dofs))])
    return np.array(out)
