"""The finite-element matrices of the discretely supported rail and where its DOFs live (numpy/scipy, no Exudyn).

The rail (Euler-Bernoulli, or Timoshenko: ``track.beam``, elements in
:mod:`railexu.model.rail_elements`) is meshed with two-node beam elements of length
``h = d / elements_per_span`` from x = 0 to x = sleepers*d; node i at x = i h carries the
deflection w (m, upward) and the slope theta (rad), global DOFs ``2 i`` and ``2 i + 1``. The
sleepers sit on the nodes at x = (n + 1/2) d. The matrices are the textbook consistent element
matrices (e.g. Przemieniecki, *Theory of Matrix Structural Analysis*, 1968)::

    K_e = EI/h^3 [[12, 6h, -12, 6h], [6h, 4h^2, -6h, 2h^2], [-12, -6h, 12, -6h], [6h, 2h^2, -6h, 4h^2]]
    M_e = m h/420 [[156, 22h, 54, -13h], [22h, 4h^2, 13h, -3h^2], [54, 13h, 156, -22h], [-13h, -3h^2, -22h, 4h^2]]

and the rail damping is stiffness proportional, ``D = beta K`` (see :mod:`railexu.track.discrete`).
A Timoshenko rail uses the interdependent-interpolation element of
:mod:`railexu.model.rail_elements` (the same DOFs; theta is then the cross-section rotation) and its
deflection shape functions (:func:`hermite` with the mesh's ``shear_parameter``) for point loads,
the moving contacts and the deflection between nodes.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from railexu.model.rail_elements import deflection_shapes, element_matrices, shear_parameter
from railexu.scenario import DiscreteTrack


@dataclass(frozen=True)
class RailMesh:
    """The rail's mesh.

    Attributes
    ----------
    element_length : float
        h, m.
    nodes : int
        Number of beam nodes (elements + 1).
    sleeper_nodes : ndarray
        Beam node index under each sleeper.
    shear_parameter : float
        Phi = 12 EI / (kappa G A h^2) of the elements (0: Euler-Bernoulli), 1.
    """

    element_length: float
    nodes: int
    sleeper_nodes: np.ndarray
    shear_parameter: float = 0.0

    @property
    def elements(self) -> int:
        return self.nodes - 1

    def node_position(self, node) -> np.ndarray:
        """x of beam node(s), m."""
        return np.asarray(node) * self.element_length

    def element_at(self, x: float) -> tuple[int, float]:
        """(element index, local coordinate xi in [0, 1]) of position x (m)."""
        s = x / self.element_length
        e = min(max(int(np.floor(s)), 0), self.elements - 1)
        return e, s - e


def rail_mesh(track: DiscreteTrack) -> RailMesh:
    """The mesh of ``track``'s rail."""
    ne = int(track.elements_per_span)
    if ne < 2 or ne % 2:
        raise ValueError(f"elements_per_span must be an even integer >= 2, not {track.elements_per_span!r}")
    h = track.sleeper_spacing / ne
    return RailMesh(element_length=h, nodes=track.sleepers * ne + 1,
                    sleeper_nodes=np.arange(track.sleepers) * ne + ne // 2,
                    shear_parameter=shear_parameter(track, h))


def hermite(xi: float, h: float, phi: float = 0.0) -> np.ndarray:
    """Deflection shape functions of the element DOFs (w0, theta0, w1, theta1) at xi in [0, 1].

    Hermite cubics for ``phi = 0`` (Euler); the Timoshenko element's for its shear parameter
    ``phi`` (:func:`railexu.model.rail_elements.deflection_shapes`).
    """
    return deflection_shapes(xi, h, phi)


def rail_matrices(track: DiscreteTrack, mesh: RailMesh | None = None):
    """Sparse (CSR) mass, stiffness and damping matrices of the free rail and its weight per g.

    Returns
    -------
    M, K, D : scipy.sparse.csr_matrix
        kg (kg m, kg m^2), N/m (...), N s/m (...), on the 2 * nodes rail DOFs.
    weight : ndarray
        Consistent nodal load of the rail's own weight per unit g (N per m/s^2), downward negative.
    """
    mesh = mesh or rail_mesh(track)
    h, m = mesh.element_length, track.rail_mass_per_length
    ke, me = element_matrices(track, h)
    ne = mesh.elements
    dofs = 2 * np.arange(ne)[:, None] + np.arange(4)[None, :]
    rows = np.repeat(dofs, 4, axis=1).ravel()
    cols = np.tile(dofs, (1, 4)).ravel()
    n = 2 * mesh.nodes
    stiffness = sp.csr_matrix((np.tile(ke.ravel(), ne), (rows, cols)), shape=(n, n))
    mass = sp.csr_matrix((np.tile(me.ravel(), ne), (rows, cols)), shape=(n, n))
    weight = np.zeros(n)
    np.add.at(weight, dofs.ravel(), np.tile(-m * np.array([h / 2, h * h / 12, h / 2, -h * h / 12]), ne))
    return mass, stiffness, stiffness * track.rail_stiffness_damping, weight


def system_matrices(track: DiscreteTrack, mesh: RailMesh | None = None):
    """Rail plus sleepers (pad and ballast springs) on the DOFs [rail (2 per node), sleepers].

    Returns
    -------
    M, K, D : scipy.sparse.csr_matrix
        The track's linear matrices (ballast to the fixed ground).
    weight : ndarray
        Nodal weight per unit g (rail consistent, sleeper masses), downward negative.
    """
    mesh = mesh or rail_mesh(track)
    mr, kr, dr, wr = rail_matrices(track, mesh)
    nr, ns = kr.shape[0], track.sleepers
    rail = 2 * mesh.sleeper_nodes
    sl = nr + np.arange(ns)

    def springs(k_pad, k_ballast):
        rows = np.concatenate([rail, sl, rail, sl, sl])
        cols = np.concatenate([rail, sl, sl, rail, sl])
        vals = np.concatenate([np.full(ns, k_pad), np.full(ns, k_pad), np.full(ns, -k_pad),
                               np.full(ns, -k_pad), np.full(ns, k_ballast)])
        return sp.csr_matrix((vals, (rows, cols)), shape=(nr + ns, nr + ns))

    def grow(a):
        return sp.block_diag([a, sp.csr_matrix((ns, ns))], format="csr")

    mass = grow(mr) + sp.csr_matrix((np.full(ns, track.sleeper_mass), (sl, sl)), shape=(nr + ns, nr + ns))
    stiffness = grow(kr) + springs(track.pad_stiffness, track.ballast_stiffness)
    damping = grow(dr) + springs(track.pad_viscous_damping, track.ballast_viscous_damping)
    weight = np.concatenate([wr, np.full(ns, -track.sleeper_mass)])
    return mass, stiffness, damping, weight


def point_load_vector(track: DiscreteTrack, positions, forces, mesh: RailMesh | None = None) -> np.ndarray:
    """Consistent nodal vector (rail DOFs) of downward point forces ``forces`` (N) at ``positions`` (m)."""
    mesh = mesh or rail_mesh(track)
    f = np.zeros(2 * mesh.nodes)
    for x, force in zip(np.atleast_1d(positions), np.atleast_1d(forces)):
        e, xi = mesh.element_at(float(x))
        f[2 * e:2 * e + 4] -= force * hermite(xi, mesh.element_length, mesh.shear_parameter)
    return f


def solve_static(track: DiscreteTrack, mesh: RailMesh, stiffness, weight: np.ndarray, wheels,
                 gravity: float) -> np.ndarray:
    """Static coordinates q (m, rad) of ``stiffness q = gravity weight + wheel loads``.

    Parameters
    ----------
    track : DiscreteTrack
        The track.
    mesh : RailMesh
        The rail's elements: the rail DOFs are the first ``2 * mesh.nodes`` of q.
    stiffness : scipy.sparse matrix
        K of the whole track (rail first, then what carries it), N/m.
    weight : ndarray
        Nodal weight per unit g, downward negative (kg).
    wheels : sequence
        Objects with ``position`` (m) and ``static_force`` (N, downward on the rail).
    gravity : float
        g, m/s^2.
    """
    f = gravity * weight
    f[:2 * mesh.nodes] += point_load_vector(track, [w.position for w in wheels],
                                            [w.static_force for w in wheels], mesh)
    return spla.spsolve(stiffness.tocsc(), f)


def rail_displacement(track: DiscreteTrack, rail_dofs: np.ndarray, x, mesh: RailMesh | None = None) -> np.ndarray:
    """Rail deflection w (m, upward) at positions x (m) from the rail DOF vector."""
    mesh = mesh or rail_mesh(track)
    out = []
    for xx in np.atleast_1d(x):
        e, xi = mesh.element_at(float(xx))
        out.append(hermite(xi, mesh.element_length, mesh.shear_parameter) @ rail_dofs[2 * e:2 * e + 4])
    return np.array(out)


@dataclass(kw_only=True)
class RailLayout:
    """Where each rail DOF lives in Exudyn: block node and offset in it."""

    blocks: list[int]                 # NodeGenericODE2 numbers
    block_first: list[int]            # first beam node of each block
    block_of_node: np.ndarray         # block index of each beam node

    def block_size(self, b: int, nodes: int) -> int:
        """Number of beam nodes in block b."""
        return (self.block_first[b + 1] if b + 1 < len(self.block_first) else nodes) - self.block_first[b]

    def locate(self, beam_node: int) -> tuple[int, int]:
        """(node number, coordinate of w) of a beam node."""
        b = int(self.block_of_node[beam_node])
        return self.blocks[b], 2 * (beam_node - self.block_first[b])
