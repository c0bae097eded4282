"""What the discrete-track benchmarks (``bench_discrete``, ``bench_floating_slab``) share.

The reference README's ballasted track on 104 sleepers (62.4 m), the Hertz contact of its example,
the speed and time step of the benchmarks, and the wheel they run: 907 kg unsprung on a 1.2 MN/m,
4 kN s/m primary spring to a fixed sprung mass, pressed down by its static contact force. Imported
as ``validation.discrete_bench_setup`` (run the benchmarks from the repository root with
``python -m``).
"""
from __future__ import annotations

import exudyn as exu
from exudyn.itemInterface import CoordinateSpringDamper, LoadCoordinate, MarkerNodeCoordinate, Mass1D, Node1D

from railexu.model.joints import WheelAttachment
from railexu.track.discrete import DiscreteTrack

esym = exu.symbolic
HERTZ = 9.41e10                 # N/m^1.5 (reference README example)
SPEED = 100.0 / 3.6             # m/s
STEP = 1e-5                     # s
UNSPRUNG_MASS = 907.0           # kg
TRACK = DiscreteTrack(rail_bending_stiffness=6.42e6, rail_mass_per_length=60.0, rail_loss_factor=0.02,
                      pad_stiffness=3.5e8, pad_loss_factor=0.25, sleeper_mass=162.0, sleeper_spacing=0.6,
                      ballast_stiffness=5.0e7, ballast_loss_factor=1.0, sleepers=104)


def hertz(u, t):
    """F = K_H max(u, 0)^1.5 (N, approach u in m; no irregularity)."""
    return esym.Real(HERTZ) * esym.max(u, esym.Real(0.0)) ** 1.5


def add_sprung_wheel(mbs, point, ground_marker: int, *, label: str, axle: int, position: float,
                     static_force: float):
    """Add the benchmarks' wheel on the contact point ``point`` and connect it (Hertz).

    The wheel starts at its static position, the rail's static deflection under it less the Hertz
    approach of ``static_force`` (N); its primary spring, to the fixed ``ground_marker``, is at its
    preload there. ``position``: the wheel's x at t = 0, m. Returns ``point.add_connector``'s
    (connector, what to keep alive).
    """
    y0 = point.static_rail_displacement - (static_force / HERTZ) ** (2.0 / 3.0)
    node = mbs.AddNode(Node1D(referenceCoordinates=[0.0], initialCoordinates=[y0], initialVelocities=[0.0]))
    mbs.AddObject(Mass1D(nodeNumber=node, mass=UNSPRUNG_MASS))
    marker = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=0))
    mbs.AddObject(CoordinateSpringDamper(markerNumbers=[ground_marker, marker], stiffness=1.2e6, damping=4e3,
                                         offset=y0))
    mbs.AddLoad(LoadCoordinate(markerNumber=marker, load=-static_force))
    wheel = WheelAttachment(label=label, vehicle=0, axle=axle, node=node, coordinate=0, marker=marker,
                            position=position, static_force=static_force, static_displacement=y0,
                            unsprung_mass=UNSPRUNG_MASS)
    return point.add_connector(mbs, wheel, hertz)


def solver_settings(duration: float, steps: int) -> exu.SimulationSettings:
    """The benchmarks' solver: generalized-alpha (spectral radius 0.9), modified Newton, sparse, no file."""
    s = exu.SimulationSettings()
    s.timeIntegration.endTime = duration
    s.timeIntegration.numberOfSteps = steps
    s.timeIntegration.verboseMode = 0
    s.timeIntegration.newton.useModifiedNewton = True
    s.timeIntegration.newton.relativeTolerance = 1e-5
    s.timeIntegration.newton.absoluteTolerance = 1e-6    # above the round-off floor of the residual (~1e-7 N)
    s.timeIntegration.generalizedAlpha.spectralRadius = 0.9
    s.timeIntegration.reuseConstantMassMatrix = True
    s.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    s.solution.file.write = False
    return s
