"""The scenario's sections as plain dataclasses: numbers in SI units, no Exudyn, no numpy arrays
(the profile's are in :mod:`railexu.scenario.components`, the key helpers in
:mod:`railexu.scenario.keys`).

These classes are the one source of truth for what a scenario file may contain: the keys a section
accepts are its dataclass's fields (:func:`input_keys`), plus the few alternative input keys a class
declares in ``ALTERNATIVE_KEYS`` (``speed_kmh`` for ``speed``, ``coach_mass`` for ``static_load``, ...),
so no key can be accepted and then ignored. A field that is not written by the user (derived only)
says so with ``metadata={"input": False}``.

Defaults are read from :data:`railexu.defaults.defaults` when an object is made
(:func:`from_defaults`), not when this module is imported: changing ``defaults["vehicle.wheel_radius"]``
changes the wheel radius of every later scenario.

A bogie model reuses these classes directly: a :class:`PaperWheel` per wheel, one :class:`TwoDofTrack`.
"""
from __future__ import annotations

import dataclasses
import math
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar

from railexu.scenario.analysis import Analysis
from railexu.scenario.train import TrainSection

from railexu.scenario.components import (COMPONENTS, CorrugationComponent, FlatComponent,  # noqa: F401
                                         HarmonicComponent, MeasuredComponent, Profile, ProfileComponent,
                                         RandomComponent, SampledComponent)
from railexu.scenario.keys import default_of, from_defaults, input_keys  # noqa: F401
from railexu.scenario.tracks import ContinuousTrack, DiscreteTrack, FloatingSlab, SupportedRail  # noqa: F401
from railexu.scenario.output import Output


@dataclass(kw_only=True)
class PaperWheel:
    """``[vehicle]``, the paper's case: one wheel (unsprung mass, primary suspension, static load)
    under a sprung mass held fixed, with the running speed and wheel radius. Real vehicles are
    ``[train]`` (:class:`railexu.scenario.train.TrainSection`). Old name: ``Vehicle``.

    Attributes
    ----------
    speed : float
        Train speed, m/s.
    wheel_radius : float
        Wheel rolling radius, m.
    unsprung_mass : float
        Unsprung mass carried by this wheel (half a wheelset), kg.
    static_load : float
        Static load W on the wheel through the primary suspension, N (one eighth of the coach weight
        when given as ``coach_mass``).
    primary_stiffness : float
        Primary suspension stiffness of this wheel, N/m.
    primary_damping : float
        Primary suspension damping of this wheel, N s/m.
    """

    #: Input keys that are not fields, and the field each one gives instead.
    ALTERNATIVE_KEYS: ClassVar[dict[str, str]] = {"speed_kmh": "speed", "coach_mass": "static_load"}

    speed: float
    wheel_radius: float = from_defaults("vehicle.wheel_radius")
    unsprung_mass: float
    static_load: float
    primary_stiffness: float
    primary_damping: float

    @property
    def circumference(self) -> float:
        """Wheel circumference 2*pi*r, m: the period of every wheel irregularity."""
        return 2.0 * math.pi * self.wheel_radius


@dataclass(kw_only=True)
class TwoDofTrack:
    """The 2-DOF track: rail modal mass on a pad, on a sleeper mass, on ballast (or slab) to ground.

    Attributes
    ----------
    rail_mass : float
        Modal (effective) rail mass, kg.
    pad_stiffness, pad_damping : float
        Rail pad between rail and sleeper mass, N/m and N s/m.
    sleeper_mass : float
        Modal sleeper mass, kg.
    ballast_stiffness, ballast_damping : float
        Support of the sleeper mass to ground, N/m and N s/m.
    """

    #: ``[track]`` keys that are not fields: ``model`` picks the class, ``support`` is Scenario.support.
    ALTERNATIVE_KEYS: ClassVar[dict[str, str]] = {"model": "Scenario.track", "support": "Scenario.support"}

    rail_mass: float
    pad_stiffness: float
    pad_damping: float
    sleeper_mass: float
    ballast_stiffness: float
    ballast_damping: float


@dataclass(kw_only=True)
class Slab:
    """Slab support under the track's lower mass: a viscous damper to ground plus the static force.

    Attributes
    ----------
    damping : float
        Damper constant to ground, N s/m (given, or derived from the ground's properties).
    density, shear_wave_speed, poisson_ratio, footprint_radius : float or None
        Ground density (kg/m^3), shear-wave speed (m/s), Poisson ratio (1) and the radius of the
        loaded footprint (m) from which ``damping`` was derived, if it was.
    """

    damping: float
    density: float | None = None
    shear_wave_speed: float | None = None
    poisson_ratio: float | None = None
    footprint_radius: float | None = None


@dataclass(kw_only=True)
class Contact:
    """Wheel-rail contact.

    Attributes
    ----------
    model : str
        ``"nonlinear"`` (Hertz, with loss of contact), ``"linear"`` (linearised Hertz), ``"winkler"``
        (elastic bedding following the actual surface, :mod:`railexu.model.winkler_contact`),
        ``"both"`` (nonlinear and linear) or ``"all"`` (the three).
    hertz_constant : float
        K_H in F = K_H * delta^1.5, N/m^1.5 (given, or computed from the geometry below).
    rail_head_radius : float or None
        Transverse radius of the rail head, m.
    wheel_transverse_radius : float
        Transverse radius of the wheel tread, m (inf for a conical tread).
    young_modulus : float
        Young's modulus of wheel and rail, Pa.
    poisson_ratio : float
        Poisson ratio of wheel and rail, 1.
    wheel_profile, rail_profile : str or None
        Transverse profiles (instead of the radii): a standard name (``"S1002"``; ``"60E1"`` or
        ``"UIC60"``, ``"54E1"`` or ``"UIC54"``) or a CSV file (lateral, height; see
        :func:`railexu.wheel_rail.read_profile_csv`); K_H and the radii then come from the contact
        point of the centred wheelset (:mod:`railexu.wheel_rail`).
    lateral_shift : float
        Lateral displacement of the wheelset towards the field side, m (with profiles).
    rail_inclination : str
        ``"1:40"``, ``"1:20"`` or ``"none"`` (with profiles).
    contact_point : dict or None
        The resolved contact point of the profiles (lateral positions, contact angle, rolling radius,
        curvatures), as :meth:`railexu.wheel_rail.StaticContact.as_dict` gives its geometry.
    """

    model: str = from_defaults("contact.model")
    hertz_constant: float
    rail_head_radius: float | None = None
    wheel_transverse_radius: float = from_defaults("contact.wheel_transverse_radius")
    young_modulus: float = from_defaults("contact.young_modulus")
    poisson_ratio: float = from_defaults("contact.poisson_ratio")
    wheel_profile: str | None = None
    rail_profile: str | None = None
    lateral_shift: float = 0.0
    rail_inclination: str = "1:40"
    contact_point: dict | None = field(default=None, metadata={"input": False})

    @property
    def rail_inclination_slope(self) -> float:
        """The rail inclination as a slope, 1 (``"1:40"`` -> 0.025; ``"none"`` -> 0)."""
        return 0.0 if self.rail_inclination == "none" else 1.0 / float(self.rail_inclination.split(":")[1])

    def hertz_radii(self, wheel_radius: float) -> dict[str, float] | None:
        """The radii of the Hertz contact (rolling, rail head transverse, wheel transverse), m, for
        :func:`railexu.wheel_rail.contact_patch`; None when only K_H is given."""
        if self.contact_point is not None:
            return {k[len("hertz_"):]: v if v is not None else math.inf for k, v in self.contact_point.items()
                    if k.startswith("hertz_")}
        if self.rail_head_radius is None:
            return None
        return {"wheel_radius": wheel_radius, "rail_head_radius": self.rail_head_radius,
                "wheel_transverse_radius": self.wheel_transverse_radius}

    @property
    def models(self) -> list[str]:
        """The contact models to run: ``["nonlinear", "linear"]`` for ``"both"``, all three for ``"all"``."""
        return {"both": ["nonlinear", "linear"],
                "all": ["nonlinear", "linear", "winkler"]}.get(self.model, [self.model])


@dataclass(kw_only=True)
class Solver:
    """Time integration.

    Attributes
    ----------
    duration : float
        Simulated time, s.
    step : float
        Time step, s.
    gravity : float
        Gravitational acceleration, m/s^2 (0 switches gravity off).
    scheme : str
        ``"generalized_alpha"`` (implicit, default) or ``"runge_kutta"`` (explicit RK4).
    spectral_radius : float
        Generalized-alpha spectral radius rho_inf, 1 (1: no numerical damping).
    newton_tolerance : float
        Relative tolerance of the implicit scheme's Newton iteration (the residual reduction it
        asks within each step), 1. The default 1e-5 keeps the iteration's error on a train's
        contact forces at 4e-7 of the peak; 1e-4 makes the 8-coach passage's solver 24 % faster
        at 6e-5 of the peak, still 16 times below the error of the 1e-5 s step itself (9e-4 of
        the peak against a 5e-6 s step): see the README's solver settings.
    """

    duration: float
    step: float
    gravity: float = from_defaults("solver.gravity")
    scheme: str = from_defaults("solver.scheme")
    spectral_radius: float = from_defaults("solver.spectral_radius")
    newton_tolerance: float = from_defaults("solver.newton_relative_tolerance")

    @property
    def number_of_steps(self) -> int:
        """Number of time steps, duration/step rounded to the nearest integer."""
        return max(1, int(round(self.duration / self.step)))


@dataclass(kw_only=True)
class WheelRow:
    """``[bogie]``, the paper's case: a row of identical wheels (:class:`PaperWheel`), equally
    spaced, each on its own track. Old name: ``Bogie``.

    Attributes
    ----------
    wheelsets : int
        Number of wheels (one per wheelset, on the rail considered).
    wheelbase : float
        Distance between consecutive wheelsets, m.
    start : float
        Position of the first wheel along the rail at t = 0, m; the others trail it by wheelbase.
    profiles : list of Profile or None
        One profile per wheel; None: every wheel has the scenario's profile.
    """

    wheelsets: int = from_defaults("bogie.wheelsets")
    wheelbase: float = from_defaults("bogie.wheelbase")
    start: float = from_defaults("bogie.start")
    profiles: list[Profile] | None = None


@dataclass(kw_only=True)
class Receiver:
    """The fixed point on the rail whose vertical velocity is computed; position in m."""

    position: float


@dataclass(kw_only=True)
class Scenario:
    """A whole scenario: what a run needs, resolved and validated.

    ``track`` is the 2-DOF track the wheel runs on when the file gives one; when it describes a
    continuous track, ``continuous_track`` holds it, ``track`` is None and the run uses the 2-DOF
    fit (:func:`railexu.simulation.resolve_track`); a discretely supported track is
    ``discrete_track`` (``track`` None), the one rail every wheel of the train runs on.
    """

    vehicle: PaperWheel | None
    track: TwoDofTrack | None
    train: TrainSection | None = None
    continuous_track: ContinuousTrack | None = field(default=None, metadata={"section": "track"})
    discrete_track: DiscreteTrack | None = field(default=None, metadata={"section": "track"})
    support: str = from_defaults("track.support", section="track")
    slab: Slab | None = None
    contact: Contact
    profile: Profile = field(default_factory=Profile)
    solver: Solver
    bogie: WheelRow = field(default_factory=WheelRow)
    receiver: Receiver | None = None
    output: Output = field(default_factory=Output)
    analysis: Analysis = field(default_factory=Analysis)
    source: Path | None = field(default=None, metadata={"section": None})
    overrides: dict[str, Any] = field(default_factory=dict, metadata={"section": None})

    @property
    def speed(self) -> float:
        """Running speed of the train, m/s (``[train]``, or the paper's ``[vehicle]``)."""
        return self.train.speed if self.train is not None else self.vehicle.speed

    @property
    def wheel_radius(self) -> float:
        """Rolling radius of the wheels, m."""
        return self.train.wheel_radius if self.train is not None else self.vehicle.wheel_radius

    def to_dict(self) -> dict[str, Any]:
        """The resolved scenario as plain JSON-ready data (paths as strings, inf as "inf")."""
        return _plain(dataclasses.asdict(self))


def _plain(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, Path):
        return str(value)
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    return value


def section_classes() -> dict[str, tuple[type, ...]]:
    """Each scenario section (``[vehicle]``, ``[track]``, ...) and the dataclasses its keys come from,
    derived from the fields of :class:`Scenario` (a field's ``metadata["section"]``, else its name).
    ``[profile]`` holds a :class:`Profile` or, in its one-component form, any component's keys."""
    hints = typing.get_type_hints(Scenario)
    sections: dict[str, tuple[type, ...]] = {}
    for f in dataclasses.fields(Scenario):
        section = f.metadata.get("section", f.name)
        if section is None:
            continue
        classes = tuple(t for t in (typing.get_args(hints[f.name]) or (hints[f.name],))
                        if dataclasses.is_dataclass(t))
        if section == "profile":
            classes += tuple(COMPONENTS.values())
        sections[section] = sections.get(section, ()) + classes
    return sections


def sections_with_key(key: str) -> list[str]:
    """The sections that accept ``key`` (for the hint on a key given in the wrong section)."""
    return [s for s, classes in section_classes().items() if any(key in input_keys(c) for c in classes)]


#: Old names of :class:`PaperWheel` and :class:`WheelRow` (what ``[vehicle]`` and ``[bogie]`` hold).
Vehicle = PaperWheel
Bogie = WheelRow
