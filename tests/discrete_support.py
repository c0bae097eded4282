"""Shared set-up for the discrete-track tests: the ballasted track, a simple wheel, a run."""
from __future__ import annotations

import exudyn as exu
import numpy as np
from exudyn.itemInterface import (
    CoordinateSpringDamper,
    LoadCoordinate,
    MarkerNodeCoordinate,
    Mass1D,
    Node1D,
    NodePointGround,
)

from railexu.model.discrete_track import StaticWheel, add_discrete_track
from railexu.model.joints import WheelAttachment
from railexu.track.discrete import DiscreteTrack

esym = exu.symbolic
VERBOSE = 0

#: Hertz constant of the reference README's example (R_wheel 0.46 m, rail head 0.30 m), N/m^1.5.
HERTZ = 9.41e10


def ballasted(**changes) -> DiscreteTrack:
    """The reference README's ballasted track (Thompson style), per rail, on discrete sleepers."""
    values = dict(rail_bending_stiffness=6.42e6, rail_mass_per_length=60.0, rail_loss_factor=0.02,
                  pad_stiffness=3.5e8, pad_loss_factor=0.25, sleeper_mass=162.0, sleeper_spacing=0.6,
                  ballast_stiffness=5.0e7, ballast_loss_factor=1.0, sleepers=100, elements_per_span=6)
    values.update(changes)
    return DiscreteTrack(**values)


def hertz_law(u, t):
    """F = K_H max(u, 0)^1.5 (no irregularity)."""
    return esym.Real(HERTZ) * esym.max(u, esym.Real(0.0)) ** 1.5


class Run:
    """A discrete track with wheels (mass on a primary spring to a fixed sprung mass), built and assembled.

    Parameters
    ----------
    track : DiscreteTrack
    positions : list of float
        Wheel positions at t = 0, m.
    speed : float
        m/s.
    laws : list of callables or None
        Force law per wheel (default Hertz).
    static_force : float
        Static contact force per wheel (load plus the wheel's weight), N.
    """

    def __init__(self, track, positions, speed, duration, *, laws=None, static_force=80e3 + 907.0 * 9.81,
                 gravity=9.81, unsprung_mass=907.0, primary_stiffness=1.2e6, primary_damping=4e3,
                 static_deflection=None, receiver_position=None, contact_coupling="implicit"):
        self.SC = exu.SystemContainer()
        mbs = self.mbs = self.SC.AddSystem()
        ground = mbs.AddNode(NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
        self.ground_marker = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=ground, coordinate=0))
        self.items = self.add_track(mbs, track, gravity=gravity,
                                    wheels=[StaticWheel(p, static_force) for p in positions], speed=speed,
                                    travel=speed * duration + 0.05, receiver_position=receiver_position,
                                    contact_coupling=contact_coupling)
        laws = laws or [hertz_law] * len(positions)
        delta0 = (static_force / HERTZ) ** (2.0 / 3.0) if static_deflection is None else static_deflection
        self.wheels, self.sensors, self.keep = [], [], []
        for i, (point, law) in enumerate(zip(self.items.contact_points, laws)):
            y0 = point.static_rail_displacement - delta0
            node = mbs.AddNode(Node1D(referenceCoordinates=[0.0], initialCoordinates=[y0], initialVelocities=[0.0]))
            mbs.AddObject(Mass1D(nodeNumber=node, mass=unsprung_mass))
            marker = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=0))
            mbs.AddObject(CoordinateSpringDamper(markerNumbers=[self.ground_marker, marker],
                                                 stiffness=primary_stiffness, damping=primary_damping, offset=y0))
            mbs.AddLoad(LoadCoordinate(markerNumber=marker, load=-static_force))
            wheel = WheelAttachment(label=f"wheel {i}", vehicle=0, axle=i, node=node, coordinate=0, marker=marker,
                                    position=positions[i], static_force=static_force, static_displacement=y0,
                                    unsprung_mass=unsprung_mass)
            connector, keep = point.add_connector(mbs, wheel, law)
            self.keep.append(keep)
            self.sensors.append(point.add_sensors(mbs, connector))
            self.wheels.append(wheel)
        mbs.Assemble()
        self.duration = duration

    def add_track(self, mbs, track, **options):
        """The track under the wheels: here :func:`add_discrete_track` on the ground marker."""
        return add_discrete_track(mbs, track, ground_marker=self.ground_marker, **options)

    def solve(self, step: float):
        settings = exu.SimulationSettings()
        settings.timeIntegration.endTime = self.duration
        settings.timeIntegration.numberOfSteps = int(round(self.duration / step))
        settings.linearSolver.solverType = exu.LinearSolverType.EigenSparse
        settings.timeIntegration.verboseMode = VERBOSE
        settings.solution.file.write = False
        settings.solution.sensors.writePeriod = step
        settings.timeIntegration.generalizedAlpha.spectralRadius = 0.9
        settings.timeIntegration.newton.relativeTolerance = 1e-5     # as railexu.simulation
        # the residual of a 1e3-DOF track with 1e10 N/m element stiffnesses has a round-off floor of
        # about 1e-7 N: an absolute tolerance below it never converges at rest
        settings.timeIntegration.newton.absoluteTolerance = 1e-6
        self.mbs.SolveDynamic(settings)
        return self

    def sensor(self, name: str, wheel: int | None = None) -> np.ndarray:
        number = self.items.sensors[name] if wheel is None else self.sensors[wheel][name]
        return self.mbs.GetSensorStoredData(number)
