"""The Exudyn pieces a discretely supported rail is built from, shared by the ballasted track
(:mod:`railexu.model.discrete_track`) and the floating slab track (:mod:`railexu.model.floating_slab`).

* :func:`checked_travel`: the wheels' and the receiver's clearance from the rail ends, and how far the wheels roll.
* :func:`add_blocks`: the ``NodeGenericODE2`` blocks that hold a beam's coordinates (the tracks make
  them one span each, the receiver's node a block of its own), and where each node's DOFs live in them.
* :func:`add_contact_points`: one moving contact per wheel, all on one hub (implicit or predicted).
* :func:`add_node_sensor`, :func:`matrix_container`: a stored ``SensorNode``; a sparse matrix for Exudyn.
* :func:`linearised_system`, :func:`rail_dof`, :func:`unit_force_response`: the frequency response
  of the built, assembled track from Exudyn's linearised system.
"""
from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import exudyn as exu
import numpy as np
import scipy.sparse.linalg as spla
from exudyn.itemInterface import NodeGenericODE2, SensorNode

from railexu.model.discrete_contact import ContactHub, DiscreteContactPoint
from railexu.model.discrete_rail import RailLayout, RailMesh, hermite


def _sparse_settings() -> exu.SimulationSettings:
    """Settings with the sparse linear solver (for ComputeLinearizedSystem of a rail of 1e3 DOF)."""
    settings = exu.SimulationSettings()
    settings.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    return settings


def matrix_container(a) -> exu.MatrixContainer:
    """An Exudyn ``MatrixContainer`` holding the sparse matrix ``a``."""
    container = exu.MatrixContainer()
    container.SetWithSparseMatrix(a.tocsr())
    return container


def add_node_sensor(mbs, node: int, variable) -> int:
    """Add a ``SensorNode`` of ``variable`` (an ``exu.OutputVariableType``) of ``node``, stored internally."""
    return mbs.AddSensor(SensorNode(nodeNumber=node, storeInternal=True, writeToFile=False,
                                    outputVariableType=variable))


def checked_travel(length: float, wheels: Sequence[Any], speed: float, receiver_position: float,
                   travel: float | None, end_clearance: float) -> float:
    """The distance each wheel rolls (m, negative for ``speed < 0``), after checking that the receiver
    and every wheel, at the start and at the end of the run, keep ``end_clearance`` (m) from the
    ends of a rail of ``length`` (m).

    ``travel`` None: to ``end_clearance`` from the far end. Raises ValueError naming the wheel or the
    receiver that comes too near an end.
    """
    for label, x in [("receiver", receiver_position)] + [(f"wheel {i}", w.position) for i, w in enumerate(wheels)]:
        if not end_clearance <= x <= length - end_clearance:
            raise ValueError(f"{label} at x = {x} m is within {end_clearance} m of a rail end "
                             f"(rail from 0 to {length} m: add sleepers)")
    if travel is None:
        travel = max(length - end_clearance - w.position for w in wheels) if wheels else 0.0
    travel = float(travel) if speed >= 0 else -abs(float(travel))
    for i, w in enumerate(wheels):
        if w.position + travel > length - end_clearance:
            raise ValueError(f"wheel {i} would roll to x = {w.position + travel} m, within "
                             f"{end_clearance} m of the rail end at {length} m: add sleepers or shorten the run")
    return travel


def add_blocks(mbs, initial: np.ndarray, starts, nodes: int) -> RailLayout:
    """Add the ``NodeGenericODE2`` blocks of a beam of ``nodes`` nodes (2 DOFs each) starting at ``initial``.

    Parameters
    ----------
    mbs : exudyn.MainSystem
        The system to add to.
    initial : ndarray
        Initial coordinates (w, theta per node; m, rad).
    starts : iterable of int
        First node of each block (those outside ``0 .. nodes - 1`` are dropped, the rest sorted).
    nodes : int
        Number of beam nodes.

    Returns
    -------
    RailLayout
        The blocks added and where each node's DOFs live in them.
    """
    starts = sorted(s for s in starts if 0 <= s < nodes)
    blocks, block_of_node = [], np.zeros(nodes, dtype=np.int64)
    for b, first in enumerate(starts):
        last = starts[b + 1] if b + 1 < len(starts) else nodes
        init = list(initial[2 * first:2 * last])
        blocks.append(mbs.AddNode(NodeGenericODE2(referenceCoordinates=[0.0] * len(init), initialCoordinates=init,
                                                  initialCoordinates_t=[0.0] * len(init),
                                                  numberOfODE2Coordinates=len(init))))
        block_of_node[first:last] = b
    return RailLayout(blocks=blocks, block_first=starts, block_of_node=block_of_node)


def add_contact_points(mesh: RailMesh, layout: RailLayout, wheels: Sequence[Any], static: np.ndarray, *,
                       speed: float, travel: float, contact_coupling: str) -> list[DiscreteContactPoint]:
    """One contact point per wheel on the rail of ``mesh`` in the blocks of ``layout``, all on one hub.

    ``static``: the track's static coordinates (rail DOFs first), m and rad; each point keeps the
    rail's static deflection under its wheel. ``speed`` m/s, ``travel`` m and ``contact_coupling``
    (``"implicit"`` or ``"predicted"``) as in :func:`railexu.model.discrete_track.add_discrete_track`.
    """
    if contact_coupling == "implicit":
        hub = ContactHub(mesh, layout)
    elif contact_coupling == "predicted":
        from railexu.model.discrete_predicted import PredictedContactHub

        hub = PredictedContactHub(mesh, layout)
    else:
        raise ValueError(f"contact_coupling must be 'implicit' or 'predicted', not {contact_coupling!r}")
    contact_points = []
    for w in wheels:
        e, xi = mesh.element_at(w.position)
        static_w = float(hermite(xi, mesh.element_length, mesh.shear_parameter) @ static[2 * e:2 * e + 4])
        contact_points.append(DiscreteContactPoint(hub=hub, position=w.position, speed=speed, travel=travel,
                                                   static_rail_displacement=static_w))
    return contact_points


def linearised_system(mbs) -> tuple:
    """M, K, D (``scipy.sparse.csc_matrix``) of the assembled system, linearised by Exudyn with the sparse solver."""
    import scipy.sparse as sp

    m, k, d = mbs.ComputeLinearizedSystem(_sparse_settings())
    return sp.csc_matrix(m), sp.csc_matrix(k), sp.csc_matrix(d)


def rail_dof(mbs, items, x: float) -> int:
    """Index of w of the rail beam node nearest to x (m) in the assembled system's ODE2 coordinates.

    ``items``: what :func:`~railexu.model.discrete_track.add_discrete_track` or
    :func:`~railexu.model.floating_slab.add_floating_slab_track` added (``mesh`` and ``rail_coordinate``).
    """
    block, c = items.rail_coordinate(int(round(x / items.mesh.element_length)))
    return mbs.GetNodeODE2Index(block) + c


def unit_force_response(m, k, d, frequency, force_dof: int, response_dofs) -> np.ndarray:
    """Complex response (m/N) at ``response_dofs`` to a unit force at ``force_dof``, one sparse solve of
    ``(K + i omega D - omega^2 M) x = e`` per frequency (Hz); shape ``(len(frequency), len(response_dofs))``."""
    out = []
    for f in np.atleast_1d(frequency):
        omega = 2.0 * np.pi * f
        rhs = np.zeros(k.shape[0], dtype=complex)
        rhs[force_dof] = 1.0
        x = spla.spsolve((k + 1j * omega * d - omega**2 * m).tocsc(), rhs)
        out.append(x[response_dofs])
    return np.array(out)
