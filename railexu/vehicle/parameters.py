"""Vehicle parameters in the vertical plane, per rail (half the vehicle), SI units.

Every number is *per rail*, as the paper's static load W = coach weight / 8 is per wheel: half the
carbody, half of each bogie frame, one wheel (half a wheelset), one primary suspension per
axlebox, one secondary suspension per bogie side.

Three kinds of vehicle, all with the same interface (:attr:`kind`, :func:`axle_offsets` in
:mod:`railexu.vehicle.train`, :func:`railexu.vehicle.statics.static_wheel_loads`):

- :class:`FixedSprungMassWheel` (``kind = "fixed_sprung_mass"``): the paper's wheel, an unsprung
  mass on the primary suspension to a sprung mass held fixed, the static load W applied to it;
- :class:`BogieVehicle` (``kind = "bogie"``): a bogie frame (bounce, pitch) on two wheels through
  the primary suspensions, the sprung load fixed above the secondary suspension;
- :class:`FullVehicle` (``kind = "full"``): a carbody (bounce, pitch) on two bogies through the
  secondary suspensions, each bogie on two wheels through the primary suspensions.

Positions along the vehicle are measured towards its front (+x, the direction of travel).
Numbering: bogie 1 and axle 1 lead.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields, is_dataclass
from typing import Any, ClassVar

from railexu.errors import ScenarioError


def _check(key: str, value: Any, *, minimum: float = 0.0, strict: bool = True, unit: str = "") -> float:
    """``value`` as a finite float >= (or >) ``minimum``, else a ScenarioError naming ``key``."""
    allowed = f"a number {'>' if strict else '>='} {minimum:g}" + (f" ({unit})" if unit else "")
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ScenarioError(key, value, allowed)
    number = float(value)
    if not math.isfinite(number) or number < minimum or (strict and number == minimum):
        raise ScenarioError(key, value, allowed)
    return number


@dataclass(frozen=True, kw_only=True)
class Suspension:
    """A suspension spring-damper, acting vertically.

    Attributes
    ----------
    stiffness : float
        N/m, > 0.
    damping : float
        Viscous damping, N s/m, >= 0.
    """

    stiffness: float
    damping: float

    def check(self, key: str) -> None:
        """Raise a ScenarioError (key ``{key}.stiffness`` ...) for a bad value."""
        _check(f"{key}.stiffness", self.stiffness, unit="N/m")
        _check(f"{key}.damping", self.damping, strict=False, unit="N s/m")


@dataclass(frozen=True, kw_only=True)
class BogieFrame:
    """Half a bogie frame (per rail), a rigid body with bounce and pitch.

    Attributes
    ----------
    mass : float
        kg, > 0.
    pitch_inertia : float
        Moment of inertia about the transverse axis through its centre of mass, kg m^2, > 0.
        The centre of mass is midway between the bogie's two axles.
    """

    mass: float
    pitch_inertia: float

    def check(self, key: str) -> None:
        """Raise a ScenarioError for a bad value."""
        _check(f"{key}.mass", self.mass, unit="kg")
        _check(f"{key}.pitch_inertia", self.pitch_inertia, unit="kg m^2")


@dataclass(frozen=True, kw_only=True)
class Carbody:
    """Half a carbody (per rail), a rigid body with bounce and pitch.

    Attributes
    ----------
    mass : float
        kg, > 0.
    pitch_inertia : float
        About the transverse axis through the centre of mass, kg m^2, > 0.
    centre_of_mass_offset : float
        Position of the centre of mass ahead of the midpoint between the bogie pivots, m
        (default 0; positive towards the front). The front bogie then carries more of the
        carbody's weight (lever rule); |offset| must be < half the bogie pivot spacing.
    """

    mass: float
    pitch_inertia: float
    centre_of_mass_offset: float = 0.0

    def check(self, key: str) -> None:
        """Raise a ScenarioError for a bad value."""
        _check(f"{key}.mass", self.mass, unit="kg")
        _check(f"{key}.pitch_inertia", self.pitch_inertia, unit="kg m^2")
        if isinstance(self.centre_of_mass_offset, bool) or not isinstance(self.centre_of_mass_offset,
                                                                            (int, float)) \
                or not math.isfinite(self.centre_of_mass_offset):
            raise ScenarioError(f"{key}.centre_of_mass_offset", self.centre_of_mass_offset, "a number (m)")


@dataclass(frozen=True, kw_only=True)
class Wheelset:
    """One wheel of a wheelset (per rail).

    Attributes
    ----------
    unsprung_mass : float
        Mass moving with the wheel below the primary suspension, kg, > 0 (half the wheelset).
    """

    unsprung_mass: float

    def check(self, key: str) -> None:
        """Raise a ScenarioError for a bad value."""
        _check(f"{key}.unsprung_mass", self.unsprung_mass, unit="kg")


@dataclass(frozen=True, kw_only=True)
class FixedSprungMassWheel:
    """The paper's wheel: unsprung mass on the primary suspension to a fixed sprung mass.

    Valid above about 10 Hz, where the sprung mass hardly moves. Same attributes as
    :class:`railexu.scenario.Vehicle` except the speed and the radius.

    Attributes
    ----------
    unsprung_mass : float
        kg (half a wheelset).
    static_load : float
        Static load W through the primary suspension, N (the coach weight / 8), >= 0.
    primary : Suspension
        The primary suspension of this wheel.
    name : str
        Names the vehicle in outputs.
    """

    kind: ClassVar[str] = "fixed_sprung_mass"
    unsprung_mass: float
    static_load: float
    primary: Suspension
    name: str = "fixed_sprung_mass"

    def check(self, key: str = "[vehicle]") -> None:
        """Raise a ScenarioError for a bad value."""
        _check(f"{key} unsprung_mass", self.unsprung_mass, unit="kg")
        _check(f"{key} static_load", self.static_load, strict=False, unit="N")
        self.primary.check(f"{key} primary")

    @property
    def primary_stiffness(self) -> float:
        """N/m (the name of :class:`railexu.scenario.Vehicle`)."""
        return self.primary.stiffness

    @property
    def primary_damping(self) -> float:
        """N s/m (the name of :class:`railexu.scenario.Vehicle`)."""
        return self.primary.damping


@dataclass(frozen=True, kw_only=True)
class BogieVehicle:
    """A bogie frame on two wheels, the sprung load held fixed above the secondary suspension.

    Attributes
    ----------
    frame : BogieFrame
        Half the bogie frame.
    wheelset : Wheelset
        Each of the two wheels.
    primary : Suspension
        Each of the two primary suspensions (one per axlebox).
    secondary : Suspension
        The secondary suspension of this bogie side, between the frame's centre and the fixed
        carbody.
    axle_spacing : float
        Distance between the two axles, m, > 0.
    sprung_load : float
        Static load of the carbody on this bogie side through the secondary suspension, N, >= 0
        (e.g. the carbody weight / 4).
    name : str
        Names the vehicle in outputs.
    """

    kind: ClassVar[str] = "bogie"
    frame: BogieFrame
    wheelset: Wheelset
    primary: Suspension
    secondary: Suspension
    axle_spacing: float
    sprung_load: float
    name: str = "bogie"

    def check(self, key: str = "[vehicle]") -> None:
        """Raise a ScenarioError for a bad value."""
        self.frame.check(f"{key} bogie")
        self.wheelset.check(f"{key} wheelset")
        self.primary.check(f"{key} primary")
        self.secondary.check(f"{key} secondary")
        _check(f"{key} axle_spacing", self.axle_spacing, unit="m")
        _check(f"{key} sprung_load", self.sprung_load, strict=False, unit="N")


@dataclass(frozen=True, kw_only=True)
class FullVehicle:
    """A carbody on two bogies, each on two wheels (per rail).

    Attributes
    ----------
    carbody : Carbody
        Half the carbody.
    bogie : BogieFrame
        Half of each of the two bogie frames (both alike).
    wheelset : Wheelset
        Each of the four wheels.
    primary : Suspension
        Each of the four primary suspensions (one per axlebox).
    secondary : Suspension
        Each of the two secondary suspensions (one per bogie side), at the bogie centre.
    bogie_spacing : float
        Bogie pivot spacing, the distance between the two bogie centres, m, > axle_spacing.
    axle_spacing : float
        Distance between the two axles of each bogie, m, > 0.
    overhang : float
        Distance from an outer axle to the coupling plane at that end of the vehicle, m, >= 0
        (only used by :meth:`railexu.vehicle.train.Train.coupled` to space vehicles).
    name : str
        Names the vehicle in outputs.
    """

    kind: ClassVar[str] = "full"
    carbody: Carbody
    bogie: BogieFrame
    wheelset: Wheelset
    primary: Suspension
    secondary: Suspension
    bogie_spacing: float
    axle_spacing: float
    overhang: float = 0.0
    name: str = "vehicle"

    def check(self, key: str = "[vehicle]") -> None:
        """Raise a ScenarioError for a bad value."""
        check_carbody_on_bogies(self, key)


#: Any vehicle of :mod:`railexu.vehicle`.
Vehicle = FixedSprungMassWheel | BogieVehicle | FullVehicle

_KINDS = {cls.kind: cls for cls in (FixedSprungMassWheel, BogieVehicle, FullVehicle)}
_PARTS = {"primary": Suspension, "secondary": Suspension, "frame": BogieFrame, "bogie": BogieFrame,
          "carbody": Carbody, "wheelset": Wheelset}


def check_carbody_on_bogies(vehicle, key: str) -> None:
    """Raise a ScenarioError for a bad part or distance of a vehicle whose carbody rests on two
    bogies (:class:`FullVehicle`, and each carbody of an articulated set): the carbody, bogie frame,
    wheelset and suspensions, the axle and bogie spacings, the overhang, the centre of mass."""
    vehicle.carbody.check(f"{key} carbody")
    vehicle.bogie.check(f"{key} bogie")
    vehicle.wheelset.check(f"{key} wheelset")
    vehicle.primary.check(f"{key} primary")
    vehicle.secondary.check(f"{key} secondary")
    _check(f"{key} axle_spacing", vehicle.axle_spacing, unit="m")
    _check(f"{key} bogie_spacing", vehicle.bogie_spacing, minimum=vehicle.axle_spacing,
           unit="m, more than the axle spacing")
    _check(f"{key} overhang", vehicle.overhang, strict=False, unit="m")
    offset = vehicle.carbody.centre_of_mass_offset
    if abs(offset) >= 0.5 * vehicle.bogie_spacing:
        raise ScenarioError(f"{key} carbody.centre_of_mass_offset", offset,
                            f"a number of magnitude < half the bogie spacing, {0.5 * vehicle.bogie_spacing:g} (m)")


def _all_kinds() -> dict[str, type]:
    """Every vehicle class by kind, the articulated set (:mod:`railexu.vehicle.articulated`) included."""
    from railexu.vehicle.articulated import ArticulatedVehicle

    return {**_KINDS, ArticulatedVehicle.kind: ArticulatedVehicle}


def vehicle_from_dict(data: dict[str, Any], key: str = "[vehicle]") -> Vehicle:
    """A vehicle from a table (a preset file or a scenario table), checked.

    ``kind`` picks the class (``"fixed_sprung_mass"``, ``"bogie"``, ``"full"``, ``"articulated"``); sub-tables
    ``carbody``, ``bogie`` (or ``frame`` for a bogie vehicle), ``wheelset``, ``primary``,
    ``secondary`` hold the parts; other keys are the class's own (``bogie_spacing``, ...).
    A bad or missing value raises a :class:`ScenarioError` naming ``key`` and the entry.
    """
    if not isinstance(data, dict):
        raise ScenarioError(key, data, "a table")
    data = dict(data)
    kind = data.pop("kind", "full")
    data.pop("description", None)
    kinds = _all_kinds()
    cls = kinds.get(kind)
    if cls is None:
        raise ScenarioError(f"{key} kind", kind, "one of " + ", ".join(repr(k) for k in kinds))
    allowed = {f.name for f in fields(cls)}
    arguments: dict[str, Any] = {}
    for name, value in data.items():
        if name not in allowed:
            raise ScenarioError(f"{key} {name}", value, "not a key of a " + repr(kind) + " vehicle: "
                                + ", ".join(sorted(allowed)))
        part = _PARTS.get(name)
        if part is not None:
            if not isinstance(value, dict):
                raise ScenarioError(f"{key} {name}", value, "a table")
            names = {f.name for f in fields(part)}
            unknown = set(value) - names
            if unknown:
                bad = min(unknown)
                raise ScenarioError(f"{key} {name}.{bad}", value[bad], "one of " + ", ".join(sorted(names)))
            try:
                value = part(**value)
            except TypeError:
                missing = sorted(n for n in names if n not in value and n != "centre_of_mass_offset")
                raise ScenarioError(f"{key} {name}.{missing[0] if missing else '?'}", None,
                                    "a number") from None
        arguments[name] = value
    try:
        vehicle = cls(**arguments)
    except TypeError:
        missing = sorted(f.name for f in fields(cls) if f.name not in arguments)
        raise ScenarioError(f"{key} {missing[0] if missing else '?'}", None, "a value") from None
    vehicle.check(key)
    return vehicle


def vehicle_to_dict(vehicle: Vehicle) -> dict[str, Any]:
    """The table :func:`vehicle_from_dict` reads back (for summary.json and studies)."""
    out: dict[str, Any] = {"kind": vehicle.kind}
    for f in fields(vehicle):
        value = getattr(vehicle, f.name)
        out[f.name] = ({g.name: getattr(value, g.name) for g in fields(value)} if is_dataclass(value)
                       else value)
    return out
