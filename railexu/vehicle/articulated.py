"""An articulated trainset on Jacobs bogies: neighbouring carbodies rest on one shared bogie.

Per rail, as every vehicle of :mod:`railexu.vehicle`. N carbodies (alike) on N + 1 bogies (alike):
carbody i (1-based, the leading one first) rests on bogie i at its front and bogie i + 1 at its
rear; the end bogies carry one carbody end, the N - 1 inner (Jacobs) bogies two, as in a TGV or
Eurostar trailer set. Geometry: the bogie centres ``bogie_spacing`` apart, the axles of a bogie
``axle_spacing`` apart, so the axles lie at ``-j L`` and ``-j L - a`` from the leading axle
(j = 0 .. N, L the bogie spacing, a the axle spacing).

Suspension of a shared bogie: its secondary suspension (``secondary``, per bogie side) is split
equally between the two carbody ends resting on it, each through a spring-damper of half its
stiffness and damping at the bogie centre; an end bogie gives its whole secondary to its one
carbody end. This is ROSE's model of two coaches sharing a bogie (``distribution_factor`` 0.5,
peer case v7 B); the carbody ends are not pinned together (no articulation joint): each carbody
is a rigid body on two supports, so the trainset stays statically determinate.

Statics (the lever rule, carbody by carbody): carbody i puts S_front = m_c g (1/2 + e/L) on bogie
i and S_rear = m_c g (1/2 - e/L) on bogie i + 1 (e its centre of mass ahead of its pivots'
midpoint); bogie j carries the sum of the carbody ends on it, B_j, and each of its axleboxes
P_j = (B_j + m_b g)/2; each wheel Q = P + m_w g.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from railexu.errors import ScenarioError
from railexu.vehicle.parameters import BogieFrame, Carbody, Suspension, Wheelset, check_carbody_on_bogies


@dataclass(frozen=True, kw_only=True)
class ArticulatedVehicle:
    """N carbodies on N + 1 bogies, neighbours sharing a Jacobs bogie (see the module docstring).

    Attributes
    ----------
    carbody : Carbody
        Half of each carbody (all alike); ``centre_of_mass_offset`` ahead of its pivots' midpoint.
    carbodies : int
        Number of carbodies N, >= 2.
    bogie : BogieFrame
        Half of each bogie frame (all alike).
    wheelset : Wheelset
        Each wheel.
    primary : Suspension
        Each primary suspension (one per axlebox).
    secondary : Suspension
        The secondary suspension of a bogie side (a shared bogie's split equally between its two
        carbody ends), at the bogie centre.
    bogie_spacing : float
        Distance between neighbouring bogie centres (a carbody's pivot spacing), m, > axle_spacing.
    axle_spacing : float
        Distance between the two axles of a bogie, m, > 0.
    overhang : float
        Outer axle to the coupling plane at either end of the set, m, >= 0.
    name : str
        Names the vehicle in outputs.
    """

    kind: ClassVar[str] = "articulated"
    carbody: Carbody
    carbodies: int
    bogie: BogieFrame
    wheelset: Wheelset
    primary: Suspension
    secondary: Suspension
    bogie_spacing: float
    axle_spacing: float
    overhang: float = 0.0
    name: str = "articulated"

    def check(self, key: str = "[vehicle]") -> None:
        """Raise a ScenarioError for a bad value."""
        if isinstance(self.carbodies, bool) or not isinstance(self.carbodies, int) or self.carbodies < 2:
            raise ScenarioError(f"{key} carbodies", self.carbodies, "a whole number >= 2 (carbodies of the set)")
        check_carbody_on_bogies(self, key)

    @property
    def bogies(self) -> int:
        """Number of bogies, N + 1."""
        return self.carbodies + 1

    def secondary_share(self, carbody: int, end: int) -> float:
        """The fraction of a bogie's secondary suspension carbody ``carbody`` (0-based) has at its
        ``end`` (0 front, 1 rear): 1 on an end bogie, 1/2 on a shared one."""
        bogie = carbody + end
        return 1.0 if bogie in (0, self.carbodies) else 0.5


def articulated_axle_offsets(vehicle: ArticulatedVehicle) -> np.ndarray:
    """Axle positions from the leading axle, m: ``-j L`` and ``-j L - a`` for bogie j = 0 .. N."""
    centres = -vehicle.bogie_spacing * np.arange(vehicle.bogies)
    return np.column_stack([centres, centres - vehicle.axle_spacing]).ravel()


def carbody_end_forces(vehicle: ArticulatedVehicle, gravity: float) -> np.ndarray:
    """[N, 2]: compressive static force at each carbody's front and rear pivot, N (lever rule)."""
    share = vehicle.carbody.centre_of_mass_offset / vehicle.bogie_spacing
    weight = vehicle.carbody.mass * gravity
    return np.tile([weight * (0.5 + share), weight * (0.5 - share)], (vehicle.carbodies, 1))


def bogie_loads(vehicle: ArticulatedVehicle, gravity: float) -> np.ndarray:
    """Static load of the carbody ends on each bogie, N, leading bogie first (N + 1 values)."""
    ends = carbody_end_forces(vehicle, gravity)
    loads = np.zeros(vehicle.bogies)
    loads[:-1] += ends[:, 0]
    loads[1:] += ends[:, 1]
    return loads


def articulated_primary_forces(vehicle: ArticulatedVehicle, gravity: float) -> np.ndarray:
    """Compressive static force in each primary suspension, leading axle first, N."""
    return np.repeat(0.5 * (bogie_loads(vehicle, gravity) + vehicle.bogie.mass * gravity), 2)


def articulated_weight(vehicle: ArticulatedVehicle, gravity: float) -> float:
    """Weight of the whole set (per rail), N."""
    return (vehicle.carbodies * vehicle.carbody.mass + vehicle.bogies * vehicle.bogie.mass
            + 2 * vehicle.bogies * vehicle.wheelset.unsprung_mass) * gravity


__all__ = ["ArticulatedVehicle", "articulated_axle_offsets", "articulated_primary_forces", "articulated_weight",
           "bogie_loads", "carbody_end_forces"]
