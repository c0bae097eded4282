"""The section parsers: a scenario as TOML parses it, validated into the dataclasses of
:mod:`railexu.scenario.sections`.

Every check on the user's input happens here (and, for the content of the files a component names,
in :mod:`railexu.profiles`); a bad value raises :class:`railexu.errors.ScenarioError` naming
``[section] key``, the value and what is allowed. The keys each section accepts come from its
dataclass (:func:`~railexu.scenario.sections.input_keys`), never from a list of its own.
"""
from __future__ import annotations

import math
import secrets
from pathlib import Path
from typing import Any

import numpy as np

from railexu.defaults import defaults
from railexu.errors import ScenarioError
from railexu.scenario.analysis import parse_analysis
from railexu.scenario.output import parse_output
from railexu.scenario.train import parse_train, train_of
from railexu.scenario.reader import _Table, read_toml
from railexu.scenario.tracks import default_elements_per_span
from railexu.scenario.sections import (COMPONENTS, WheelRow, Contact, ContinuousTrack, CorrugationComponent,
                                       FlatComponent, HarmonicComponent, MeasuredComponent, Profile,
                                       ProfileComponent, RandomComponent, Receiver, SampledComponent,
                                       Scenario, Slab, Solver, TwoDofTrack, PaperWheel, default_of,
                                       DiscreteTrack, FloatingSlab, SupportedRail,
                                       input_keys, section_classes)


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario file.

    Parameters
    ----------
    path : str or Path
        TOML scenario file; relative file names inside it are relative to its folder.

    Returns
    -------
    Scenario
        The validated, resolved scenario.

    Raises
    ------
    ScenarioError
        For a missing or unreadable file and every bad value.
    """
    path = Path(path)
    scenario = parse_scenario(read_toml(path, "scenario"), base=path.parent)
    scenario.source = path.resolve()
    return scenario


def parse_scenario(data: dict[str, Any], base: Path | str = ".") -> Scenario:
    """Validate a scenario given as a dict (as TOML parses it) into a :class:`Scenario`."""
    base = Path(base)
    top = _Table(data, "scenario", list(section_classes()))
    if top.has("train"):  # real vehicles; [vehicle] and [bogie] are the paper's case instead
        for other in ("vehicle", "bogie"):
            if top.has(other):
                raise ScenarioError(f"[{other}]", "...", "not with [train]: [vehicle] and [bogie] describe the "
                                                        "paper's row of wheels, [train] the vehicles")
    elif not top.has("vehicle"):
        raise ScenarioError("[vehicle]", None, "required section (or [train])")
    for required in ("track", "contact", "solver"):
        if not top.has(required):
            raise ScenarioError(f"[{required}]", None, "required section")
    solver = _solver(data["solver"])
    train = vehicle = None
    if top.has("train"):
        train = parse_train(data["train"], parse_profile=lambda table, section, radius: _profile(
            table, base, section, radius))
        wheel_radius = train.wheel_radius
    else:
        vehicle = _vehicle(data["vehicle"], solver.gravity)
        wheel_radius = vehicle.wheel_radius
    track, supported, support = _track(data["track"])
    continuous = supported if isinstance(supported, ContinuousTrack) else None
    discrete = supported if isinstance(supported, DiscreteTrack) else None
    if discrete is not None and top.has("slab"):
        raise ScenarioError("[slab]", data["slab"], 'not with [track] model = "discrete": its floating slab is '
                                                    '[track.slab] (support = "slab"), on rigid ground')
    slab = _slab(data.get("slab"), support)
    contact = _contact(data["contact"], wheel_radius, base)
    profile = _profile(data.get("profile", {}), base, "profile", wheel_radius)
    bogie = _bogie(data.get("bogie", {}), base, wheel_radius)
    receiver = _receiver(data.get("receiver"), supported)
    analysis = parse_analysis(data.get("analysis", {}), solver.duration, receiver is not None)
    scenario = Scenario(vehicle=vehicle, train=train, track=track, continuous_track=continuous,
                        discrete_track=discrete, support=support, slab=slab, contact=contact, profile=profile,
                        solver=solver, bogie=bogie, receiver=receiver,
                        output=parse_output(data.get("output"), solver.step, support), analysis=analysis)
    if discrete is not None:
        from railexu.vehicle import axle_positions

        starts = [float(x) for positions in axle_positions(train_of(scenario)) for x in positions]
        _size_discrete(discrete, starts, scenario.speed * solver.duration,
                       receiver.position if receiver is not None else None, data["track"])
    return scenario


def _solver(table: Any) -> Solver:
    t = _Table(table, "solver", input_keys(Solver))
    solver = Solver(
        duration=t.number("duration", low=0.0, unit="s"),
        step=t.number("step", low=0.0, unit="s"),
        gravity=t.number("gravity", default_of(Solver, "gravity"), low=0.0, low_open=False, unit="m/s^2"),
        scheme=t.choice("scheme", ["generalized_alpha", "runge_kutta"], default_of(Solver, "scheme")),
        spectral_radius=t.number("spectral_radius", default_of(Solver, "spectral_radius"), low=0.0,
                                 low_open=False, high=1.0),
        newton_tolerance=t.number("newton_tolerance", default_of(Solver, "newton_tolerance"), low=0.0,
                                  high=1e-2),
    )
    if solver.step > solver.duration:
        raise ScenarioError(t.path("step"), solver.step, f"a number <= duration ({solver.duration:g} s)")
    return solver


def _vehicle(table: Any, gravity: float) -> PaperWheel:
    t = _Table(table, "vehicle", input_keys(PaperWheel))
    if t.one_of("speed", "speed_kmh") == "speed":
        speed = t.number("speed", low=0.0, unit="m/s")
    else:
        speed = t.number("speed_kmh", low=0.0, unit="km/h") / 3.6
    if t.one_of("static_load", "coach_mass") == "static_load":
        static_load = t.number("static_load", low=0.0, unit="N")
    else:
        coach_mass = t.number("coach_mass", low=0.0, unit="kg")
        if gravity <= 0.0:
            raise ScenarioError(t.path("coach_mass"), coach_mass,
                                "needs [solver] gravity > 0 to give a weight; or give static_load (N)")
        static_load = coach_mass * gravity / 8.0
    return PaperWheel(
        speed=speed,
        wheel_radius=t.number("wheel_radius", default_of(PaperWheel, "wheel_radius"), low=0.0, unit="m"),
        unsprung_mass=t.number("unsprung_mass", low=0.0, unit="kg"),
        static_load=static_load,
        primary_stiffness=t.number("primary_stiffness", low=0.0, unit="N/m"),
        primary_damping=t.number("primary_damping", low=0.0, low_open=False, unit="N s/m"),
    )


def _track(table: Any) -> tuple[TwoDofTrack | None, ContinuousTrack | DiscreteTrack | None, str]:
    """``[track]``: the 2-DOF track, or the continuous or discrete track (second value), and the support."""
    if not isinstance(table, dict):
        raise ScenarioError("[track]", table, "a table of keys")
    model = _Table({k: v for k, v in table.items() if k == "model"}, "track", ["model"]).choice(
        "model", ["two_dof", "continuous", "discrete"], defaults["track.model"])
    cls = {"two_dof": TwoDofTrack, "continuous": ContinuousTrack, "discrete": DiscreteTrack}[model]
    t = _Table(table, "track", input_keys(cls))
    if model == "discrete":
        return None, _discrete_track(t, table), "ballast"
    support = t.choice("support", ["ballast", "slab"], default_of(Scenario, "support"))
    if model == "two_dof":
        if support == "slab":  # the slab damper and its constant force replace the ballast layer
            for key in ("ballast_stiffness", "ballast_damping"):
                if t.has(key):
                    raise ScenarioError(t.path(key), table[key],
                                        'not with support = "slab" (the [slab] damper replaces the ballast)')
        track = TwoDofTrack(
            rail_mass=t.number("rail_mass", low=0.0, unit="kg"),
            pad_stiffness=t.number("pad_stiffness", low=0.0, unit="N/m"),
            pad_damping=t.number("pad_damping", low=0.0, low_open=False, unit="N s/m"),
            sleeper_mass=t.number("sleeper_mass", low=0.0, unit="kg"),
            ballast_stiffness=t.number("ballast_stiffness", low=0.0, unit="N/m") if support == "ballast" else 0.0,
            ballast_damping=(t.number("ballast_damping", low=0.0, low_open=False, unit="N s/m")
                             if support == "ballast" else 0.0),
        )
        return track, None, support
    continuous = ContinuousTrack(
        **_supported_rail(t, ["euler", "timoshenko"]),
        loss_transition_frequency=t.number("loss_transition_frequency",
                                           default_of(ContinuousTrack, "loss_transition_frequency"),
                                           low=0.0, low_open=False, unit="Hz"),
    )
    return None, continuous, support


def _supported_rail(t: _Table, beams: list[str]) -> dict[str, Any]:
    """The keys of :class:`~railexu.scenario.tracks.SupportedRail` (``beam`` among ``beams``, rail,
    pad, sleeper, ballast), checked."""
    beam = t.choice("beam", beams, default_of(SupportedRail, "beam"))
    if beam == "euler":
        for key in ("rail_shear_stiffness", "rail_rotary_inertia"):
            if t.has(key):
                raise ScenarioError(t.path(key), t.table[key],
                                    'only with beam = "timoshenko" (an Euler-Bernoulli rail has no shear '
                                    'or rotary inertia)')
    values = dict(
        beam=beam,
        rail_bending_stiffness=t.number("rail_bending_stiffness", low=0.0, unit="N m^2"),
        rail_mass_per_length=t.number("rail_mass_per_length", low=0.0, unit="kg/m"),
        rail_loss_factor=t.number("rail_loss_factor", default_of(SupportedRail, "rail_loss_factor"),
                                  low=0.0, low_open=False),
        rail_shear_stiffness=t.number("rail_shear_stiffness", low=0.0, unit="N") if beam == "timoshenko" else None,
        rail_rotary_inertia=t.number("rail_rotary_inertia", low=0.0, unit="kg m") if beam == "timoshenko" else None,
        pad_stiffness=t.number("pad_stiffness", low=0.0, unit="N/m"),
        sleeper_mass=t.number("sleeper_mass", low=0.0, unit="kg"),
        sleeper_spacing=t.number("sleeper_spacing", low=0.0, unit="m"),
        ballast_stiffness=t.number("ballast_stiffness", low=0.0, unit="N/m"),
    )
    for layer in ("pad", "ballast"):
        if t.one_of(f"{layer}_loss_factor", f"{layer}_damping").endswith("loss_factor"):
            values[f"{layer}_loss_factor"] = t.number(f"{layer}_loss_factor", low=0.0, low_open=False)
        else:
            values[f"{layer}_damping"] = t.number(f"{layer}_damping", low=0.0, low_open=False, unit="N s/m")
    return values


#: The values the discrete track's ``beam`` and ``support`` accept (extended as models land).
DISCRETE_RAIL_BEAMS = ["euler", "timoshenko"]
DISCRETE_SUPPORTS = ["ballast", "slab"]


def _discrete_track(t: _Table, table: dict) -> DiscreteTrack:
    """``[track] model = "discrete"``; the length and the rail's place are settled by :func:`_size_discrete`."""
    support = t.choice("support", DISCRETE_SUPPORTS, default_of(DiscreteTrack, "support"))
    values = _supported_rail(t, DISCRETE_RAIL_BEAMS)
    slab = None
    if support == "slab":
        if not t.has("slab"):
            raise ScenarioError("[track.slab]", None, 'required with [track] model = "discrete", support = "slab" '
                                                      "(the slab and its bearing)")
        slab = _floating_slab(table["slab"], values["sleeper_spacing"])
    elif t.has("slab"):
        raise ScenarioError("[track.slab]", table["slab"], 'only with [track] support = "slab"')
    sleepers = None
    if t.has("sleepers") and t.has("length"):
        raise ScenarioError(t.path("sleepers/length"), [table["sleepers"], table["length"]],
                            "give either sleepers or length, not both (or neither: sized to the run)")
    if t.has("sleepers"):
        sleepers = t.integer("sleepers", low=2)
    elif t.has("length"):
        length = t.number("length", low=0.0, unit="m")
        sleepers = max(2, math.ceil(length / values["sleeper_spacing"] - 1e-9))
    elements = t.integer("elements_per_span", default_elements_per_span(values["beam"]), low=2)
    if elements % 2:
        raise ScenarioError(t.path("elements_per_span"), elements,
                            "an even integer >= 2 (the sleepers and the midspans sit on beam nodes)")
    return DiscreteTrack(
        support=support, slab=slab, **values, sleepers=sleepers,
        rail_start=t.number("rail_start", None, unit="m"),
        end_clearance=t.number("end_clearance", default_of(DiscreteTrack, "end_clearance"), low=0.0,
                               low_open=False, unit="m"),
        elements_per_span=elements,
        loss_reference_frequency=t.number("loss_reference_frequency",
                                          default_of(DiscreteTrack, "loss_reference_frequency"), low=0.0, unit="Hz"),
        contact_coupling=t.choice("contact_coupling", ["auto", "implicit", "predicted"],
                                  default_of(DiscreteTrack, "contact_coupling")),
    )


def _floating_slab(table: Any, sleeper_spacing: float) -> FloatingSlab:
    """``[track.slab]``: the floating slab and its bearing, per rail (keys of
    :class:`~railexu.scenario.tracks.FloatingSlab`)."""
    t = _Table(table, "track.slab", input_keys(FloatingSlab))
    values: dict[str, Any] = dict(
        slab_bending_stiffness=t.number("slab_bending_stiffness", low=0.0, unit="N m^2"),
        slab_mass_per_length=t.number("slab_mass_per_length", low=0.0, unit="kg/m"),
        bearing_stiffness=t.number("bearing_stiffness", low=0.0, unit="N/m^2"),
        slab_loss_factor=t.number("slab_loss_factor", default_of(FloatingSlab, "slab_loss_factor"),
                                  low=0.0, low_open=False),
        slab_length=t.number("slab_length", None, low=0.0, unit="m"),
        elements_per_span=t.integer("elements_per_span", default_of(FloatingSlab, "elements_per_span"), low=2),
        loss_reference_frequency=t.number("loss_reference_frequency", None, low=0.0, unit="Hz"),
    )
    if t.one_of("bearing_loss_factor", "bearing_damping") == "bearing_loss_factor":
        values["bearing_loss_factor"] = t.number("bearing_loss_factor", low=0.0, low_open=False)
    else:
        values["bearing_damping"] = t.number("bearing_damping", low=0.0, low_open=False, unit="N s/m^2")
    if values["elements_per_span"] % 2:
        raise ScenarioError(t.path("elements_per_span"), values["elements_per_span"],
                            "an even integer >= 2 (the pads sit on slab nodes)")
    length = values["slab_length"]
    if length is not None and abs(length / sleeper_spacing - round(length / sleeper_spacing)) > 1e-9:
        raise ScenarioError(t.path("slab_length"), length,
                            f"a whole number of sleeper spacings ({sleeper_spacing:g} m), or leave it out "
                            "for one slab over the whole track")
    return FloatingSlab(**values)


def _size_discrete(track: DiscreteTrack, wheel_starts: list[float], travel: float,
                   receiver: float | None, given: dict) -> None:
    """Place and size the discrete rail so that every wheel over the whole run (starting at
    ``wheel_starts``, m, rolling ``travel``, m) and the receiver stay ``end_clearance`` from its
    ends; a given ``sleepers``/``length``/``rail_start`` that cannot is refused."""
    clearance, d = track.end_clearance, track.sleeper_spacing
    wheels = list(wheel_starts) + [x + travel for x in wheel_starts]
    points = wheels + ([receiver] if receiver is not None else [])
    low, high = min(points) - clearance, max(points) + clearance
    key = "length" if "length" in given else "sleepers"
    if track.rail_start is None:
        track.rail_start = low
    if track.rail_start > low + 1e-9:
        raise ScenarioError("[track] rail_start", track.rail_start,
                            f"a number <= {low:g} m: the last wheel (or the receiver) must stay end_clearance = "
                            f"{clearance:g} m from the rail's start")
    needed = max(2, math.ceil((high - track.rail_start) / d - 1e-9))
    segment = None if track.slab is None or track.slab.slab_length is None else round(track.slab.slab_length / d)
    if segment is not None:  # whole slab segments
        needed = math.ceil(needed / segment) * segment
    if track.sleepers is None:
        track.sleepers = needed
    elif segment is not None and track.sleepers % segment:
        raise ScenarioError(f"[track] {key}", given[key],
                            f"a whole number of slab segments ([track.slab] slab_length = {track.slab.slab_length:g} m"
                            f" = {segment} sleeper spacings)")
    elif track.sleepers < needed:
        value = given[key]
        raise ScenarioError(f"[track] {key}", value,
                            f"at least {needed} sleepers ({needed * d:g} m): the wheels run from {min(wheels):g} "
                            f"to {max(wheels):g} m"
                            + (f", the receiver is at {receiver:g} m" if receiver is not None else "")
                            + f", each end_clearance = {clearance:g} m from a rail end (rail from rail_start = "
                            f"{track.rail_start:g} m); or leave sleepers and length out to size it to the run")


def _slab(table: Any, support: str) -> Slab | None:
    if support != "slab":
        if table is not None:
            raise ScenarioError("[slab]", table, 'only with [track] support = "slab"')
        return None
    if table is None:
        raise ScenarioError("[slab]", None, 'required with [track] support = "slab"')
    t = _Table(table, "slab", input_keys(Slab))
    ground = [k for k in input_keys(Slab) if k != "damping"]
    if t.has("damping"):
        if any(t.has(k) for k in ground):
            raise ScenarioError(t.path("damping"), table["damping"],
                                "give either damping or the ground properties, not both")
        return Slab(damping=t.number("damping", low=0.0, unit="N s/m"))
    density = t.number("density", low=0.0, unit="kg/m^3")
    cs = t.number("shear_wave_speed", low=0.0, unit="m/s")
    nu = t.number("poisson_ratio", low=0.0, low_open=False, high=0.49)
    a = t.number("footprint_radius", low=0.0, unit="m")
    # Lysmer's analog (Lysmer & Richart 1966): vertical dashpot of a rigid circular footing on an
    # elastic half-space, c = 3.4 a^2 sqrt(G rho) / (1 - nu), with G = rho cs^2.
    damping = 3.4 * a**2 * math.sqrt(density * cs**2 * density) / (1.0 - nu)
    return Slab(damping=damping, density=density, shear_wave_speed=cs, poisson_ratio=nu,
                footprint_radius=a)


def _contact(table: Any, wheel_radius: float, base: Path = Path(".")) -> Contact:
    from railexu.hertz import hertz_constant  # geometry -> K_H; pure math, no Exudyn

    t = _Table(table, "contact", input_keys(Contact))
    model = t.choice("model", ["nonlinear", "linear", "winkler", "both", "all"], default_of(Contact, "model"))
    profiles = [k for k in ("wheel_profile", "rail_profile") if t.has(k)]
    if profiles:
        return _profiled_contact(t, model, wheel_radius, base)
    for key in ("lateral_shift", "rail_inclination"):
        if t.has(key):
            raise ScenarioError(t.path(key), table[key], "only with wheel_profile and rail_profile")
    if t.one_of("hertz_constant", "rail_head_radius") == "hertz_constant":
        for k in ("wheel_transverse_radius", "young_modulus", "poisson_ratio"):
            if t.has(k):
                raise ScenarioError(t.path(k), table[k], "only with rail_head_radius (K_H is given)")
        return Contact(model=model, hertz_constant=t.number("hertz_constant", low=0.0, unit="N/m^1.5"))
    transverse = (math.inf if table.get("wheel_transverse_radius") == "inf" else
                  t.number("wheel_transverse_radius", default_of(Contact, "wheel_transverse_radius"),
                           low=0.0, unit='m (or "inf")'))
    rail_head_radius = t.number("rail_head_radius", low=0.0, unit="m")
    young_modulus = t.number("young_modulus", default_of(Contact, "young_modulus"), low=0.0, unit="Pa")
    poisson_ratio = t.number("poisson_ratio", default_of(Contact, "poisson_ratio"), low=0.0,
                             low_open=False, high=0.5)
    k_h = hertz_constant(wheel_radius=wheel_radius, wheel_transverse_radius=transverse,
                         rail_head_radius=rail_head_radius, young_modulus=young_modulus,
                         poisson_ratio=poisson_ratio)
    return Contact(model=model, hertz_constant=k_h, rail_head_radius=rail_head_radius,
                   wheel_transverse_radius=transverse, young_modulus=young_modulus,
                   poisson_ratio=poisson_ratio)


def _profiled_contact(t: _Table, model: str, wheel_radius: float, base: Path) -> Contact:
    """``[contact]`` with wheel_profile and rail_profile: K_H from the contact point of the centred
    wheelset (:func:`railexu.wheel_rail.contact_geometry`)."""
    from railexu.hertz import hertz_constant
    from railexu.wheel_rail import contact_geometry, rail_profile, wheel_profile

    for key in ("hertz_constant", "rail_head_radius", "wheel_transverse_radius"):
        if t.has(key):
            raise ScenarioError(t.path(key), t.table[key],
                                "not with wheel_profile and rail_profile (the profiles give the radii)")
    for key in ("wheel_profile", "rail_profile"):
        if not t.has(key):
            raise ScenarioError(t.path(key), None, "required with the other profile: a standard name or a CSV file")
        if not isinstance(t.table[key], str) or not t.table[key]:
            raise ScenarioError(t.path(key), t.table[key], "a standard profile name or a CSV file path (string)")
    wheel = wheel_profile(t.table["wheel_profile"], key=t.path("wheel_profile"), folder=base)
    rail = rail_profile(t.table["rail_profile"], key=t.path("rail_profile"), folder=base)
    inclination = t.choice("rail_inclination", ["1:40", "1:20", "none"], default_of(Contact, "rail_inclination"))
    shift = t.number("lateral_shift", 0.0, low=-0.02, low_open=False, high=0.02, unit="m")
    young_modulus = t.number("young_modulus", default_of(Contact, "young_modulus"), low=0.0, unit="Pa")
    poisson_ratio = t.number("poisson_ratio", default_of(Contact, "poisson_ratio"), low=0.0,
                             low_open=False, high=0.5)
    slope = 0.0 if inclination == "none" else 1.0 / float(inclination.split(":")[1])
    try:
        geometry = contact_geometry(wheel, rail, nominal_wheel_radius_m=wheel_radius, lateral_shift_m=shift,
                                    rail_inclination=slope)
    except ValueError as exc:
        raise ScenarioError(t.path("lateral_shift"), shift, f"a shift at which the profiles touch ({exc})") from None
    point = {f"hertz_{k}": (None if math.isinf(v) else v) for k, v in geometry.hertz_inputs().items()}
    point.update({k: v for k, v in vars(geometry).items() if isinstance(v, (int, float)) and math.isfinite(v)})
    k_h = hertz_constant(**geometry.hertz_inputs(), young_modulus=young_modulus, poisson_ratio=poisson_ratio)
    return Contact(model=model, hertz_constant=k_h, wheel_profile=t.table["wheel_profile"],
                   rail_profile=t.table["rail_profile"], lateral_shift=shift, rail_inclination=inclination,
                   young_modulus=young_modulus, poisson_ratio=poisson_ratio, contact_point=point)


#: The keys of each component kind, from its dataclass (``"none"``: a perfect wheel and rail).
_COMPONENT_KEYS = {"none": [], **{kind: [k for k in input_keys(cls) if k != "kind"]
                                  for kind, cls in COMPONENTS.items()}}

BUILTIN_SPECTRA = ["iso3095_limit", "cnossos_class_m", "cnossos_wheel_cast_iron",
                   "cnossos_wheel_composite", "cnossos_wheel_disc"]


def _profile(table: Any, base: Path, section: str, wheel_radius: float) -> Profile:
    if not isinstance(table, dict):
        raise ScenarioError(f"[{section}]", table, "a table of keys")
    own = [k for k in input_keys(Profile) if k != "kind"]  # component, contact_filter
    if "component" in table:
        items = table["component"]
        if not isinstance(items, list) or not items or not all(isinstance(c, dict) for c in items):
            allowed = f"a non-empty list of component tables [[{section}.component]], each with its kind"
            kind = table.get("kind")
            if isinstance(kind, str) and kind in _COMPONENT_KEYS:  # a study set a key of a list the base lacks
                keys = ", ".join(_COMPONENT_KEYS[kind]) or "none"
                allowed += (f'; this [{section}] has no component list: it is one component, kind = "{kind}", '
                            f"with keys {keys}")
            raise ScenarioError(f"[{section}] component", items, allowed)
        t = _Table(table, section, own)  # a kind and its keys belong in each [[component]]
        components = [_component(c, base, f"{section}.component.{i}", wheel_radius) for i, c in enumerate(items)]
    else:
        # the kind first: an unknown kind is the culprit, not the keys it would have had
        kind = _kind(table, section, "none")
        t = _Table(table, section, own + ["kind"] + _COMPONENT_KEYS[kind])
        components = [] if kind == "none" else [_component(
            {k: v for k, v in table.items() if k != "contact_filter"}, base, section, wheel_radius)]
    return Profile(components=[c for c in components if c is not None],
                   contact_filter=t.choice("contact_filter", ["none", "analytic", "cnossos"],
                                           defaults["profile.contact_filter"]))


def _kind(table: dict, section: str, default: Any = None) -> str:
    """The component kind of ``table``; an unknown one is the error (not the keys it would have had)."""
    kinds = ", ".join(f'"{k}"' for k in _COMPONENT_KEYS)
    if "kind" not in table:
        if default is None:
            raise ScenarioError(f"[{section}] kind", None, f"required: one of {kinds}")
        return default
    kind = table["kind"]
    if not isinstance(kind, str) or kind not in _COMPONENT_KEYS:
        raise ScenarioError(f"[{section}] kind", kind, f"unknown kind; the kinds are {kinds}")
    return kind


def _component(table: Any, base: Path, section: str, wheel_radius: float) -> ProfileComponent | None:
    if not isinstance(table, dict):
        raise ScenarioError(f"[{section}]", table, "a table of keys")
    kind = _kind(table, section)
    t = _Table(table, section, ["kind"] + _COMPONENT_KEYS[kind])
    if kind == "none":
        return None
    if kind == "harmonic":
        return HarmonicComponent(amplitude=_amplitude(t, "amplitude", t.number("amplitude", low=0.0,
                                                                                low_open=False, unit="m")),
                                 wavelength=t.number("wavelength", low=0.0, unit="m"),
                                 phase=t.number("phase", defaults["profile.harmonic.phase"], unit="rad"))
    if kind == "sampled":
        return SampledComponent(file=t.file("file", base), follow=_follow(t, "wheel"))
    if kind == "flat":
        shape = t.choice("shape", ["rounded", "new"], defaults["profile.flat.shape"])
        depth = t.number("depth", low=0.0, unit="m")
        if shape == "new":
            if t.has("length"):
                raise ScenarioError(t.path("length"), table["length"],
                                    'not with shape = "new": the chord length follows from depth and radius')
        _flat_depth(t, depth, wheel_radius)
        if shape == "new":
            length = 2.0 * math.sqrt(2.0 * wheel_radius * depth - depth**2)  # chord of the circle
        else:
            length = t.number("length", low=0.0, unit="m")
            circumference = 2.0 * math.pi * wheel_radius
            if length > circumference:
                raise ScenarioError(t.path("length"), length,
                                    f"a flat no longer than the wheel circumference 2*pi*r = "
                                    f"{circumference:.4g} m ([vehicle] wheel_radius = {wheel_radius:g} m)")
        return FlatComponent(shape=shape, depth=depth, length=length,
                             start=t.number("start", defaults["profile.flat.start"], low=0.0,
                                            low_open=False, unit="m"),
                             follow=t.choice("follow", ["wheel_centre", "surface"],
                                             defaults["profile.flat.follow"]))
    if kind == "random":
        spectrum = t.choice("spectrum", BUILTIN_SPECTRA + ["file"])
        file = t.file("file", base) if spectrum == "file" else None
        if spectrum != "file" and t.has("file"):
            raise ScenarioError(t.path("file"), table["file"], 'only with spectrum = "file"')
        seed = _seed(t)
        low = t.number("min_wavelength", defaults["profile.random.min_wavelength"], low=0.0, unit="m")
        high = t.number("max_wavelength", defaults["profile.random.max_wavelength"], low=0.0, unit="m")
        if high <= low:
            raise ScenarioError(t.path("max_wavelength"), high, f"a number > min_wavelength ({low:g} m)")
        surface = t.choice("surface", ["wheel", "rail"], defaults["profile.random.surface"])
        return RandomComponent(spectrum=spectrum, file=file, seed=seed, surface=surface,
                               follow=_follow(t, surface),
                               min_wavelength=low, max_wavelength=high,
                               lines_per_band=t.integer("lines_per_band",
                                                        defaults["profile.random.lines_per_band"], low=1))
    if kind == "corrugation":
        level = None
        if t.one_of("amplitude", "level_dB") == "amplitude":
            amplitude = _amplitude(t, "amplitude", t.number("amplitude", low=0.0, low_open=False, unit="m"))
        else:
            level = t.number("level_dB", unit="dB re 1 um")
            amplitude = math.sqrt(2.0) * 1e-6 * 10.0 ** (level / 20.0)  # a sine's peak from its band RMS
            _amplitude(t, "level_dB", amplitude, level)
        random_phase = t.boolean("random_phase", False)
        seed = None
        if random_phase:
            if t.has("phase"):
                raise ScenarioError(t.path("phase"), table["phase"], "not with random_phase = true")
            seed = _seed(t)
            phase = float(np.random.default_rng(seed).uniform(0.0, 2.0 * math.pi))
        else:
            if t.has("seed"):
                raise ScenarioError(t.path("seed"), table["seed"], "only with random_phase = true")
            phase = t.number("phase", 0.0, unit="rad")
        return CorrugationComponent(wavelength=t.number("wavelength", low=0.0, unit="m"), amplitude=amplitude,
                                    phase=phase, level_dB=level, random_phase=random_phase, seed=seed)
    surface = t.choice("surface", ["wheel", "rail"], "wheel")
    return MeasuredComponent(file=t.file("file", base),
                             position_unit=t.choice("position_unit", ["m", "mm"],
                                                    defaults["profile.measured.position_unit"]),
                             height_unit=t.choice("height_unit", ["m", "mm", "um"],
                                                  defaults["profile.measured.height_unit"]),
                             surface=surface, follow=_follow(t, surface))


def _follow(t: _Table, surface: str) -> str:
    """``follow`` of a sampled, measured or random component: the rolling-circle envelope is a wheel's."""
    follow = t.choice("follow", ["surface", "wheel_centre"], "surface")
    if follow == "wheel_centre" and surface != "wheel":
        raise ScenarioError(t.path("follow"), follow, 'only with surface = "wheel" (the envelope of the '
                                                      'wheel rolling on its own tread); "surface" for a rail')
    return follow


def _flat_depth(t: _Table, depth: float, wheel_radius: float) -> None:
    """Refuse a flat deeper than ``profile.max_flat_depth_ratio`` of the wheel radius.

    Real wheel flats are at most a few millimetres deep (a 100 mm long new flat on a 0.46 m wheel is
    2.7 mm deep, 0.6 % of r; maintenance limits sit near 50-60 mm of length, ~1 mm of depth). The
    default 2 % of r (9.2 mm on 0.46 m) is over three times the deepest of them: a deeper flat is a
    unit error (mm written as m) or not a flat at all.
    """
    ratio = float(defaults["profile.max_flat_depth_ratio"])
    if depth > ratio * wheel_radius:
        raise ScenarioError(t.path("depth"), depth,
                            f"a flat depth <= {ratio:.0%} of the wheel radius ({ratio * wheel_radius * 1e3:.3g} mm "
                            f"for r = {wheel_radius:g} m): real flats are a few mm deep; is this mm "
                            f"written as m?")


def _amplitude(t: _Table, key: str, amplitude: float, written: float | None = None) -> float:
    """Refuse a harmonic or corrugation amplitude over ``profile.max_height`` (a unit error)."""
    limit = float(defaults["profile.max_height"])
    if amplitude > limit:
        got = f" (amplitude {amplitude * 1e3:.3g} mm)" if written is not None else ""
        raise ScenarioError(t.path(key), amplitude if written is None else written,
                            f"an irregularity amplitude <= {limit * 1e3:g} mm{got}: a larger one is not "
                            f"an irregularity (um or mm written as m?)")
    return amplitude


def _seed(t: _Table) -> int:
    """The component's ``seed``, or a fresh one (recorded in the resolved scenario) when none is given."""
    seed = t.integer("seed", None, low=0)
    return secrets.randbelow(2**32) if seed is None else seed


def _bogie(table: Any, base: Path, wheel_radius: float) -> WheelRow:
    t = _Table(table, "bogie", input_keys(WheelRow))
    bogie = WheelRow(wheelsets=t.integer("wheelsets", defaults["bogie.wheelsets"], low=1),
                  wheelbase=t.number("wheelbase", defaults["bogie.wheelbase"], low=0.0, unit="m"),
                  start=t.number("start", defaults["bogie.start"], unit="m"))
    if t.has("profiles"):
        items = table["profiles"]
        if not isinstance(items, list) or len(items) != bogie.wheelsets:
            raise ScenarioError(t.path("profiles"), items,
                                f"a list of {bogie.wheelsets} profile table{'s' if bogie.wheelsets != 1 else ''}, "
                                f"one per wheel "
                                f"([bogie] wheelsets = {bogie.wheelsets})")
        bogie.profiles = [_profile(p, base, f"bogie.profiles.{i}", wheel_radius) for i, p in enumerate(items)]
    return bogie


def _receiver(table: Any, track: ContinuousTrack | DiscreteTrack | None) -> Receiver | None:
    if table is None:
        return None
    t = _Table(table, "receiver", input_keys(Receiver))
    if track is None:
        raise ScenarioError("[receiver]", table, 'needs [track] model = "continuous" (the kernel comes from it) '
                                                 'or "discrete" (sensors on the rail)')
    return Receiver(position=t.number("position", unit="m"))
