"""A floating slab track in Exudyn: the discrete rail on pads on a slab beam on a resilient bearing.

What is built
-------------
* **Rail**: the beam elements of the discrete track (:mod:`railexu.model.discrete_rail`: Euler or
  Timoshenko, ``elements_per_span`` per pad spacing), in ``NodeGenericODE2`` blocks of one span
  each, the receiver's beam node a block of its own.
* **Slab**: Euler-Bernoulli beam elements (Hermite cubic, ``slab.elements_per_span`` per pad
  spacing, pads on slab nodes), one mesh per slab segment (``slab.slab_length``; segments free at
  their ends), in blocks of one span each, the slab node under the receiver a block of its own.
* **Bearing**: the consistent Winkler matrix ``k_b int N^T N dx`` (and ``c_b int N^T N dx``) of
  every slab element against fixed ground, i.e. a bearing distributed along the slab, not springs
  at nodes.
* **Pads**: rail node to slab node springs and dampers (per seat, at the pad positions).
* All of it is linear, so it is **one** ``ObjectGenericODE2`` with sparse mass, stiffness and damping
  matrices (rail, slab, pads, bearing, slab loss) and the weights as its constant force vector.
* **Moving contacts**: the discrete track's :class:`~railexu.model.discrete_contact.ContactHub` on
  the rail blocks, unchanged.

Why beam elements for the slab, not slab modes
----------------------------------------------
The issue asks for a *modal* slab. The slab's modes (free-free segments on a uniform bearing) are
cheap in themselves, but the pads couple every slab mode to the rail at every pad: a dense block of
(modes x pads) in an otherwise banded matrix, and a continuous slab over a 70 m model needs some
hundred modes to 300 Hz. Hermite elements of d/4 (four per pad spacing: 0.15 m against a slab
bending wavelength of 1.6 m at 1 kHz for a 0.35 m concrete slab) keep the whole track banded and
sparse (the same EigenSparse solve as the ballasted track), put the pads and the receiver on nodes
(plain node sensors for the transmitted force), and give segment joints for free (separate meshes).
They cost 2 DOFs per 0.15 m: two thirds of an Euler rail's DOFs at 6 elements per span (the tests:
rail and slab within 0.01 dB of the periodic solution to 3 kHz). The bearing matrix is
exact for a uniform bearing (``M_slab * k_b / m_slab``): a free segment's rigid bounce on it is at
exactly ``sqrt(k_b/m_s)/(2 pi)``.

Receiver outputs
----------------
Sensors of the rail at the receiver (displacement, velocity, acceleration) and of the slab under it
(displacement, velocity); :func:`ground_force_per_length` turns the slab's into the force per metre
the bearing puts into the ground there, ``k_b w_s + c_b v_s`` (N/m, downward positive on the
ground). Its one-third-octave spectrum is :func:`railexu.post.spectra.third_octave_spectrum` of that
history; the insertion loss against the ballasted track is in :mod:`railexu.track.slab`.

Damping and statics as the ballasted discrete track (:mod:`railexu.model.discrete_track`): loss
factors are viscous dampers at ``loss_reference_frequency``; the builder starts every node at the
static solution under the weights and the wheels' static forces.
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from types import SimpleNamespace
from typing import Any

import exudyn as exu
import numpy as np
import scipy.sparse as sp
from exudyn.itemInterface import ObjectGenericODE2

from railexu.model.discrete_contact import DiscreteContactPoint
from railexu.model.discrete_parts import (add_blocks, add_contact_points, add_node_sensor, checked_travel,
                                          linearised_system, matrix_container, rail_dof, unit_force_response)
from railexu.model.discrete_rail import RailMesh, rail_matrices, rail_mesh, solve_static
from railexu.model.rail_elements import element_matrices
from railexu.track.discrete import DiscreteTrack
from railexu.track.slab import FloatingSlab

_OUT = exu.OutputVariableType


@dataclass(frozen=True)
class SlabMesh:
    """The slab's elements: segments of their own, node positions and the slab node under each pad.

    Attributes
    ----------
    element_length : float
        m.
    node_positions : ndarray
        x of every slab node, m (a segment joint appears twice, once per segment).
    segment_first : ndarray
        First slab node of each segment.
    pad_nodes : ndarray
        Slab node under each pad (the track's sleepers).
    """

    element_length: float
    node_positions: np.ndarray
    segment_first: np.ndarray
    pad_nodes: np.ndarray

    @property
    def nodes(self) -> int:
        return len(self.node_positions)

    def node_at(self, x: float) -> int:
        """The slab node nearest to x (m); at a joint, the one of the segment ending there."""
        return int(np.argmin(np.abs(self.node_positions - x)))


def slab_mesh(track: DiscreteTrack, slab: FloatingSlab) -> SlabMesh:
    """The slab mesh of ``track`` (its length and pads) and ``slab`` (segment length, elements)."""
    ne = int(slab.elements_per_span)
    if ne < 2 or ne % 2:
        raise ValueError(f"slab elements_per_span must be an even integer >= 2, not {slab.elements_per_span!r}")
    d, length = track.sleeper_spacing, track.length
    spans = track.sleepers if slab.slab_length is None else slab.slab_length / d
    if abs(spans - round(spans)) > 1e-9 or round(spans) < 1 or track.sleepers % round(spans):
        raise ValueError(f"slab_length = {slab.slab_length} m must be a whole number of sleeper spacings "
                         f"({d} m) that divides the track ({track.sleepers} spacings)")
    spans = int(round(spans))
    h = d / ne
    per_segment = spans * ne + 1
    segments = track.sleepers // spans
    positions = np.concatenate([s * spans * d + h * np.arange(per_segment) for s in range(segments)])
    first = per_segment * np.arange(segments)
    pad = np.arange(track.sleepers)
    pad_nodes = first[pad // spans] + (pad % spans) * ne + ne // 2
    assert np.allclose(positions[pad_nodes], track.sleeper_positions()) and positions[-1] <= length + 1e-9
    return SlabMesh(element_length=h, node_positions=positions, segment_first=first, pad_nodes=pad_nodes)


def slab_matrices(track: DiscreteTrack, slab: FloatingSlab, mesh: SlabMesh):
    """Slab beam plus bearing: sparse M, K, D on the slab DOFs (w, theta per slab node) and the weight per g."""
    beam = SimpleNamespace(beam="euler", rail_bending_stiffness=slab.slab_bending_stiffness,
                           rail_mass_per_length=slab.slab_mass_per_length)
    h = mesh.element_length
    ke, me = element_matrices(beam, h)
    winkler = me / slab.slab_mass_per_length                      # int N^T N dx
    starts = np.setdiff1d(np.arange(mesh.nodes - 1), np.append(mesh.segment_first[1:], mesh.nodes) - 1)
    dofs = 2 * starts[:, None] + np.arange(4)[None, :]
    rows = np.repeat(dofs, 4, axis=1).ravel()
    cols = np.tile(dofs, (1, 4)).ravel()
    n, count = 2 * mesh.nodes, len(starts)

    def assemble(element):
        return sp.csr_matrix((np.tile(element.ravel(), count), (rows, cols)), shape=(n, n))

    bending, mass, bed = assemble(ke), assemble(me), assemble(winkler)
    stiffness = bending + slab.bearing_stiffness * bed
    damping = slab.slab_stiffness_damping(track) * bending + slab.bearing_viscous_damping(track) * bed
    weight = np.zeros(n)
    m = slab.slab_mass_per_length
    np.add.at(weight, dofs.ravel(), np.tile(-m * np.array([h / 2, h * h / 12, h / 2, -h * h / 12]), count))
    return mass, stiffness, damping, weight


def floating_slab_matrices(track: DiscreteTrack, slab: FloatingSlab, mesh: RailMesh | None = None,
                           slabs: SlabMesh | None = None):
    """The whole floating slab track on the DOFs [rail (2 per beam node), slab (2 per slab node)].

    Returns
    -------
    M, K, D : scipy.sparse.csr_matrix
        Rail, pads, slab and bearing (to fixed ground).
    weight : ndarray
        Nodal weight per unit g (rail and slab, consistent), downward negative.
    """
    mesh = mesh or rail_mesh(track)
    slabs = slabs or slab_mesh(track, slab)
    mr, kr, dr, wr = rail_matrices(track, mesh)
    ms, ks, ds, ws = slab_matrices(track, slab, slabs)
    nr = kr.shape[0]
    rail = 2 * mesh.sleeper_nodes
    under = nr + 2 * slabs.pad_nodes
    n = nr + ks.shape[0]

    def pads(value):
        count = len(rail)
        return sp.csr_matrix((np.concatenate([np.full(count, value), np.full(count, value),
                                              np.full(count, -value), np.full(count, -value)]),
                              (np.concatenate([rail, under, rail, under]), np.concatenate([rail, under, under, rail]))),
                             shape=(n, n))

    mass = sp.block_diag([mr, ms], format="csr")
    stiffness = sp.block_diag([kr, ks], format="csr") + pads(track.pad_stiffness)
    damping = sp.block_diag([dr, ds], format="csr") + pads(track.pad_viscous_damping)
    return mass, stiffness, damping, np.concatenate([wr, ws])


def floating_slab_static_solution(track: DiscreteTrack, slab: FloatingSlab, wheels: Sequence[Any], gravity: float,
                                  mesh: RailMesh | None = None, slabs: SlabMesh | None = None) -> np.ndarray:
    """Static coordinates [rail, slab] (m, rad) under the weights (g in m/s^2) and the wheels' static forces."""
    mesh = mesh or rail_mesh(track)
    slabs = slabs or slab_mesh(track, slab)
    _, k, _, weight = floating_slab_matrices(track, slab, mesh, slabs)
    return solve_static(track, mesh, k, weight, wheels, gravity)


@dataclass(kw_only=True)
class FloatingSlabItems:
    """What :func:`add_floating_slab_track` added.

    Attributes
    ----------
    mesh, slab_mesh : RailMesh, SlabMesh
        The rail's and the slab's elements.
    track_object : int
        The ``ObjectGenericODE2`` of rail, pads, slab and bearing.
    rail_blocks, slab_blocks : list of int
        Their ``NodeGenericODE2`` blocks.
    contact_points : list of DiscreteContactPoint
        One per wheel.
    receiver_position : float
        Rail beam node of the receiver, m (the slab node under it is at the same x).
    slab_receiver_node : int
        The slab node under the receiver.
    sensors : dict of str to int
        ``receiver_displacement``, ``receiver_velocity``, ``receiver_acceleration`` (rail; columns
        time, w, theta; upward), ``slab_displacement``, ``slab_velocity`` (slab under the receiver).
    static_coordinates : ndarray
        [rail DOFs, slab DOFs] at the start.
    """

    mesh: RailMesh
    slab_mesh: SlabMesh
    track_object: int
    rail_blocks: list[int]
    slab_blocks: list[int]
    contact_points: list[DiscreteContactPoint]
    receiver_position: float
    sensors: dict[str, int]
    slab_receiver_node: int
    static_coordinates: np.ndarray
    layout: Any = field(repr=False)
    slab_layout: Any = field(repr=False)

    def rail_coordinate(self, beam_node: int) -> tuple[int, int]:
        """(node number, coordinate index of w) of a rail beam node."""
        return self.layout.locate(beam_node)

    def slab_coordinate(self, slab_node: int) -> tuple[int, int]:
        """(node number, coordinate index of w) of a slab node."""
        return self.slab_layout.locate(slab_node)


def add_floating_slab_track(mbs, track: DiscreteTrack, slab: FloatingSlab, *, gravity: float,
                            wheels: Sequence[Any] = (), speed: float = 0.0, receiver_position: float | None = None,
                            travel: float | None = None, end_clearance: float = 3.0,
                            contact_coupling: str = "implicit") -> FloatingSlabItems:
    """Add the floating slab track (rail, pads, slab, bearing), one contact point per wheel and the receiver sensors.

    Parameters as :func:`railexu.model.discrete_track.add_discrete_track` (``wheels`` with
    ``position``, m, and ``static_force``, N; ``speed`` m/s; ``receiver_position`` m, rounded to a
    rail node; ``travel`` m; ``end_clearance`` m), plus ``slab``. The bearing acts against fixed
    ground (it is part of the track's stiffness matrix): no ground marker is needed.
    ``contact_coupling``: ``"implicit"`` or ``"predicted"``, as there.

    Returns
    -------
    FloatingSlabItems
    """
    mesh = rail_mesh(track)
    slabs = slab_mesh(track, slab)
    length, h = track.length, mesh.element_length
    if receiver_position is None:
        receiver_position = 0.5 * length
    travel = checked_travel(length, wheels, speed, receiver_position, travel, end_clearance)
    receiver_node = int(round(receiver_position / h))
    slab_receiver = slabs.node_at(receiver_node * h)
    static = floating_slab_static_solution(track, slab, wheels, gravity, mesh, slabs)
    nr = 2 * mesh.nodes

    ne = int(track.elements_per_span)
    starts = set(range(0, mesh.nodes, ne)) | {receiver_node, receiver_node + 1}
    layout = add_blocks(mbs, static[:nr], starts, mesh.nodes)
    ns = int(slab.elements_per_span)
    slab_starts = set(range(0, slabs.nodes, ns)) | set(int(s) for s in slabs.segment_first) \
        | {slab_receiver, slab_receiver + 1}
    slab_layout = add_blocks(mbs, static[nr:], slab_starts, slabs.nodes)
    mass, stiffness, damping, weight = floating_slab_matrices(track, slab, mesh, slabs)
    track_object = mbs.AddObject(ObjectGenericODE2(nodeNumbers=layout.blocks + slab_layout.blocks,
                                                   massMatrix=matrix_container(mass), stiffnessMatrix=matrix_container(stiffness),
                                                   dampingMatrix=matrix_container(damping),
                                                   forceVector=list(gravity * weight)))
    contact_points = add_contact_points(mesh, layout, wheels, static, speed=speed, travel=travel,
                                        contact_coupling=contact_coupling)
    rail_block = layout.blocks[int(layout.block_of_node[receiver_node])]
    slab_block = slab_layout.blocks[int(slab_layout.block_of_node[slab_receiver])]
    sensors = {
        "receiver_displacement": add_node_sensor(mbs, rail_block, _OUT.Coordinates),
        "receiver_velocity": add_node_sensor(mbs, rail_block, _OUT.Coordinates_t),
        "receiver_acceleration": add_node_sensor(mbs, rail_block, _OUT.Coordinates_tt),
        "slab_displacement": add_node_sensor(mbs, slab_block, _OUT.Coordinates),
        "slab_velocity": add_node_sensor(mbs, slab_block, _OUT.Coordinates_t),
    }
    return FloatingSlabItems(mesh=mesh, slab_mesh=slabs, track_object=track_object, rail_blocks=layout.blocks,
                             slab_blocks=slab_layout.blocks, contact_points=contact_points,
                             receiver_position=receiver_node * h, sensors=sensors, slab_receiver_node=slab_receiver,
                             static_coordinates=static,
                             layout=layout, slab_layout=slab_layout)


def ground_force_per_length(track: DiscreteTrack, slab: FloatingSlab, slab_displacement, slab_velocity,
                            static_displacement: float = 0.0) -> np.ndarray:
    """Force per metre the bearing puts into the ground, N/m (downward on the ground positive).

    ``-(k_b (w_s - w_static) + c_b v_s)`` from the slab's upward displacement (m) and velocity (m/s)
    at the receiver (the ``slab_displacement``/``slab_velocity`` sensors' w column); with
    ``static_displacement`` 0 the static part (the weights) is included.
    """
    w = np.asarray(slab_displacement, dtype=float) - static_displacement
    return -(slab.bearing_stiffness * w + slab.bearing_viscous_damping(track) * np.asarray(slab_velocity, dtype=float))


def model_slab_response(mbs, items: FloatingSlabItems, frequency, force_position: float,
                        response_positions) -> tuple[np.ndarray, np.ndarray]:
    """Rail and slab receptance (m/N) of the built, assembled model from its linearised system.

    A unit downward force on the rail node at ``force_position`` (m); the rail and slab
    displacements in the force's direction at ``response_positions`` (m, rail nodes; the slab node
    at the same x). Returns two arrays of shape ``(len(frequency), len(response_positions))``.
    """
    m, k, d = linearised_system(mbs)
    h = items.mesh.element_length
    positions = np.atleast_1d(response_positions)
    rail = [rail_dof(mbs, items, x) for x in positions]
    under = []
    for x in positions:
        block, c = items.slab_coordinate(items.slab_mesh.node_at(round(x / h) * h))
        under.append(mbs.GetNodeODE2Index(block) + c)
    x = unit_force_response(m, k, d, frequency, rail_dof(mbs, items, force_position), rail + under)
    return x[:, :len(rail)], x[:, len(rail):]
