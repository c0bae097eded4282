"""One source of truth for scenario keys: every key a section accepts comes from its dataclass and
changes the parsed scenario; defaults are read when a scenario is made, not at import."""
from __future__ import annotations

import copy
import tomllib
from pathlib import Path

import pytest

import railexu.scenario as scenario_module
from railexu.defaults import defaults
from railexu.errors import ScenarioError
from railexu.scenario import (COMPONENTS, FloatingSlab, Solver, Vehicle, input_keys, parse_scenario,
                              section_classes)

MODELS = Path(__file__).resolve().parents[1] / "models"


def _continuous_track() -> dict:
    with open(MODELS / "track_continuous.toml", "rb") as f:
        return tomllib.load(f)["track"]


def _discrete_track() -> dict:
    with open(MODELS / "track_discrete.toml", "rb") as f:
        return tomllib.load(f)["track"]


def _two_dof(d):
    return d


def _discrete(d):
    d["track"] = _discrete_track()
    return d


def _continuous(d):
    d["track"] = _continuous_track()
    return d


def _timoshenko(d):
    d = _continuous(d)
    d["track"].update(beam="timoshenko", rail_shear_stiffness=2.49e8, rail_rotary_inertia=0.24)
    return d


def _discrete_timoshenko(d):
    d = _discrete(d)
    d["track"].update(beam="timoshenko", rail_shear_stiffness=2.49e8, rail_rotary_inertia=0.24)
    return d


def _discrete_slab(d):
    with open(MODELS / "track_floating_slab.toml", "rb") as f:
        d["track"] = tomllib.load(f)["track"]
    return d


def _floating(key, value, remove=()):
    """Case: the floating slab track with ``[track.slab] key = value``."""
    def modified(d):
        d = _discrete_slab(d)
        for k in remove:
            del d["track"]["slab"][k]
        d["track"]["slab"][key] = value
        return d
    return _discrete_slab, modified


def _slab(d):
    for key in ("ballast_stiffness", "ballast_damping"):
        del d["track"][key]
    d["track"]["support"] = "slab"
    d["slab"] = {"damping": 1e6}
    return d


def _ground(d):
    d = _slab(d)
    d["slab"] = {"density": 2000.0, "shear_wave_speed": 200.0, "poisson_ratio": 0.3, "footprint_radius": 0.5}
    return d


def _train(d):
    del d["vehicle"]
    d["train"] = {"speed_kmh": 100.0, "vehicles": ["manchester_coach"]}
    return d


def _two_coaches(d):
    d = _train(d)
    d["train"]["vehicles"] = ["manchester_coach", "manchester_coach"]
    return d


def _receiver(d):
    return {**_continuous(d), "receiver": {"position": 5.0}}


def _profile(**table):
    def build(d):
        d["profile"] = dict(table)
        return d
    return build


def _with(base, section: str, key: str, value, remove=()):
    """Case: ``base`` with ``[section] key = value`` (keys in ``remove`` deleted first)."""
    def modified(d):
        d = base(d)
        for k in remove:
            del d[section][k]
        d.setdefault(section, {})[key] = value
        return d
    return base, modified


def _files(tmp: Path) -> dict[str, str]:
    """Two sampled wheel tables (m) and two measured ones (mm positions), each over one
    circumference of the 0.46 m wheel, and a roughness spectrum table."""
    import math
    c = 2 * math.pi * 0.46
    paths = {}
    for name, amp in (("a", 1e-5), ("b", 2e-5)):
        rows = "\n".join(f"{c * i / 100:.9g},{amp * math.sin(2 * math.pi * i / 10):.9g}" for i in range(100))
        (tmp / f"sampled_{name}.csv").write_text("position_m,radius_reduction_m\n" + rows + "\n")
        rows = "\n".join(f"{c * i / 100:.9g},{amp * 1e3 * math.cos(2 * math.pi * i / 10):.9g}" for i in range(100))
        (tmp / f"measured_{name}.csv").write_text(rows + "\n")
        paths[f"sampled_{name}"] = str(tmp / f"sampled_{name}.csv")
        paths[f"measured_{name}"] = str(tmp / f"measured_{name}.csv")
    # a wheel tread of its own: S1002 between -30 and +40 mm, lowered by 0.1 mm towards the field side
    from railexu.wheel_rail import s1002
    wheel = s1002()
    rows = [(y, float(wheel.height_m(y)) - 0.1e-3 * max(y, 0.0) / 0.04) for y in [i * 1e-3 for i in range(-30, 41)]]
    (tmp / "wheel.csv").write_text("lateral_m,height_m\n" + "".join(f"{y:.6f},{z:.9f}\n" for y, z in rows))
    paths["wheel_csv"] = str(tmp / "wheel.csv")
    (tmp / "spectrum.csv").write_text("wavelength_m,level_dB\n0.1,5\n0.05,0\n0.01,-5\n")
    paths["spectrum"] = str(tmp / "spectrum.csv")
    return paths


def cases(f: dict[str, str]) -> dict[str, tuple]:
    """Per ``Class.key``: (build the base data, build the data with that key changed)."""
    harmonic = _profile(kind="harmonic", amplitude=1e-5, wavelength=0.05)
    sampled = _profile(kind="sampled", file=f["sampled_a"])
    flat = _profile(kind="flat", depth=1e-3, length=0.05)
    random = _profile(kind="random", spectrum="iso3095_limit", seed=1)
    corrugation = _profile(kind="corrugation", wavelength=0.05, amplitude=1e-5, phase=0.5)
    corrugation_random = _profile(kind="corrugation", wavelength=0.05, amplitude=1e-5, random_phase=True, seed=1)
    measured = _profile(kind="measured", file=f["measured_a"], position_unit="m", height_unit="mm")
    continuous = _continuous_track()
    return {
        "PaperWheel.speed": _with(_two_dof, "vehicle", "speed", 30.0, remove=["speed_kmh"]),
        "PaperWheel.speed_kmh": _with(_two_dof, "vehicle", "speed_kmh", 120.0),
        "PaperWheel.wheel_radius": _with(_two_dof, "vehicle", "wheel_radius", 0.5),
        "PaperWheel.unsprung_mass": _with(_two_dof, "vehicle", "unsprung_mass", 800.0),
        "PaperWheel.static_load": _with(_two_dof, "vehicle", "static_load", 4e4, remove=["coach_mass"]),
        "PaperWheel.coach_mass": _with(_two_dof, "vehicle", "coach_mass", 30000.0),
        "PaperWheel.primary_stiffness": _with(_two_dof, "vehicle", "primary_stiffness", 1e6),
        "PaperWheel.primary_damping": _with(_two_dof, "vehicle", "primary_damping", 3e3),
        "TwoDofTrack.model": (_two_dof, lambda d: {**d, "track": dict(continuous)}),
        "TwoDofTrack.support": (_two_dof, _slab),
        "TwoDofTrack.rail_mass": _with(_two_dof, "track", "rail_mass", 50.0),
        "TwoDofTrack.pad_stiffness": _with(_two_dof, "track", "pad_stiffness", 3e8),
        "TwoDofTrack.pad_damping": _with(_two_dof, "track", "pad_damping", 5e4),
        "TwoDofTrack.sleeper_mass": _with(_two_dof, "track", "sleeper_mass", 150.0),
        "TwoDofTrack.ballast_stiffness": _with(_two_dof, "track", "ballast_stiffness", 1e8),
        "TwoDofTrack.ballast_damping": _with(_two_dof, "track", "ballast_damping", 1e5),
        "ContinuousTrack.model": (_continuous, lambda d: {**d, "track": {**d["track"], "model": "two_dof"}}),
        "ContinuousTrack.support": (_continuous, lambda d: {**d, "track": {
            k: v for k, v in {**d["track"], "support": "slab"}.items() if not k.startswith("ballast")},
            "slab": {"damping": 1e6}}),
        "ContinuousTrack.beam": (_continuous, _timoshenko),
        "ContinuousTrack.rail_bending_stiffness": _with(_continuous, "track", "rail_bending_stiffness", 6e6),
        "ContinuousTrack.rail_mass_per_length": _with(_continuous, "track", "rail_mass_per_length", 55.0),
        "ContinuousTrack.rail_loss_factor": _with(_continuous, "track", "rail_loss_factor", 0.03),
        "ContinuousTrack.rail_shear_stiffness": _with(_timoshenko, "track", "rail_shear_stiffness", 2e8),
        "ContinuousTrack.rail_rotary_inertia": _with(_timoshenko, "track", "rail_rotary_inertia", 0.2),
        "ContinuousTrack.pad_stiffness": _with(_continuous, "track", "pad_stiffness", 3e8),
        "ContinuousTrack.pad_loss_factor": _with(_continuous, "track", "pad_loss_factor", 0.3),
        "ContinuousTrack.pad_damping": _with(_continuous, "track", "pad_damping", 5e4, remove=["pad_loss_factor"]),
        "ContinuousTrack.sleeper_mass": _with(_continuous, "track", "sleeper_mass", 150.0),
        "ContinuousTrack.sleeper_spacing": _with(_continuous, "track", "sleeper_spacing", 0.65),
        "ContinuousTrack.ballast_stiffness": _with(_continuous, "track", "ballast_stiffness", 6e7),
        "ContinuousTrack.ballast_loss_factor": _with(_continuous, "track", "ballast_loss_factor", 0.8),
        "ContinuousTrack.ballast_damping": _with(_continuous, "track", "ballast_damping", 1e5,
                                                 remove=["ballast_loss_factor"]),
        "ContinuousTrack.loss_transition_frequency": _with(_continuous, "track", "loss_transition_frequency", 0.0),
        "DiscreteTrack.model": (_discrete, lambda d: {**d, "track": dict(continuous)}),
        "DiscreteTrack.beam": (_discrete, _discrete_timoshenko),
        "DiscreteTrack.support": (_discrete, _discrete_slab),
        "DiscreteTrack.slab": _floating("bearing_stiffness", 8e6),
        "FloatingSlab.slab_bending_stiffness": _floating("slab_bending_stiffness", 2e8),
        "FloatingSlab.slab_mass_per_length": _floating("slab_mass_per_length", 1200.0),
        "FloatingSlab.bearing_stiffness": _floating("bearing_stiffness", 6e6),
        "FloatingSlab.bearing_loss_factor": _floating("bearing_loss_factor", 0.3),
        "FloatingSlab.bearing_damping": _floating("bearing_damping", 2e4, remove=["bearing_loss_factor"]),
        "FloatingSlab.slab_loss_factor": _floating("slab_loss_factor", 0.1),
        "FloatingSlab.slab_length": _floating("slab_length", 6.0),
        "FloatingSlab.elements_per_span": _floating("elements_per_span", 6),
        "FloatingSlab.loss_reference_frequency": _floating("loss_reference_frequency", 20.0),
        "DiscreteTrack.rail_shear_stiffness": _with(_discrete_timoshenko, "track", "rail_shear_stiffness", 2e8),
        "DiscreteTrack.rail_rotary_inertia": _with(_discrete_timoshenko, "track", "rail_rotary_inertia", 0.2),
        "DiscreteTrack.rail_bending_stiffness": _with(_discrete, "track", "rail_bending_stiffness", 6e6),
        "DiscreteTrack.rail_mass_per_length": _with(_discrete, "track", "rail_mass_per_length", 55.0),
        "DiscreteTrack.rail_loss_factor": _with(_discrete, "track", "rail_loss_factor", 0.03),
        "DiscreteTrack.pad_stiffness": _with(_discrete, "track", "pad_stiffness", 3e8),
        "DiscreteTrack.pad_loss_factor": _with(_discrete, "track", "pad_loss_factor", 0.3),
        "DiscreteTrack.pad_damping": _with(_discrete, "track", "pad_damping", 5e4, remove=["pad_loss_factor"]),
        "DiscreteTrack.sleeper_mass": _with(_discrete, "track", "sleeper_mass", 150.0),
        "DiscreteTrack.sleeper_spacing": _with(_discrete, "track", "sleeper_spacing", 0.65),
        "DiscreteTrack.ballast_stiffness": _with(_discrete, "track", "ballast_stiffness", 6e7),
        "DiscreteTrack.ballast_loss_factor": _with(_discrete, "track", "ballast_loss_factor", 0.8),
        "DiscreteTrack.ballast_damping": _with(_discrete, "track", "ballast_damping", 1e5,
                                               remove=["ballast_loss_factor"]),
        "DiscreteTrack.sleepers": _with(_discrete, "track", "sleepers", 120),
        "DiscreteTrack.length": _with(_discrete, "track", "length", 90.0),
        "DiscreteTrack.rail_start": _with(_discrete, "track", "rail_start", -25.0),
        "DiscreteTrack.end_clearance": _with(_discrete, "track", "end_clearance", 12.0),
        "DiscreteTrack.elements_per_span": _with(_discrete, "track", "elements_per_span", 6),
        "DiscreteTrack.loss_reference_frequency": _with(_discrete, "track", "loss_reference_frequency", 300.0),
        "DiscreteTrack.contact_coupling": _with(_discrete, "track", "contact_coupling", "implicit"),
        "Slab.damping": _with(_slab, "slab", "damping", 2e6),
        "Slab.density": _with(_ground, "slab", "density", 1800.0),
        "Slab.shear_wave_speed": _with(_ground, "slab", "shear_wave_speed", 250.0),
        "Slab.poisson_ratio": _with(_ground, "slab", "poisson_ratio", 0.25),
        "Slab.footprint_radius": _with(_ground, "slab", "footprint_radius", 0.6),
        "Contact.model": _with(_two_dof, "contact", "model", "linear"),
        "Contact.hertz_constant": (_two_dof, lambda d: {**d, "contact": {"hertz_constant": 9e10}}),
        "Contact.rail_head_radius": _with(_two_dof, "contact", "rail_head_radius", 0.4),
        "Contact.wheel_transverse_radius": _with(_two_dof, "contact", "wheel_transverse_radius", 0.5),
        "Contact.young_modulus": _with(_two_dof, "contact", "young_modulus", 200e9),
        "Contact.wheel_profile": (lambda d: {**d, "contact": {"wheel_profile": "S1002", "rail_profile": "60E1"}},
                                  lambda d: {**d, "contact": {"wheel_profile": f["wheel_csv"], "rail_profile": "60E1"}}),
        "Contact.rail_profile": (lambda d: {**d, "contact": {"wheel_profile": "S1002", "rail_profile": "60E1"}},
                                 lambda d: {**d, "contact": {"wheel_profile": "S1002", "rail_profile": "54E1"}}),
        "Contact.lateral_shift": (lambda d: {**d, "contact": {"wheel_profile": "S1002", "rail_profile": "60E1"}},
                                  lambda d: {**d, "contact": {"wheel_profile": "S1002", "rail_profile": "60E1",
                                                              "lateral_shift": 0.001}}),
        "Contact.rail_inclination": (lambda d: {**d, "contact": {"wheel_profile": "S1002", "rail_profile": "60E1"}},
                                     lambda d: {**d, "contact": {"wheel_profile": "S1002", "rail_profile": "60E1",
                                                                 "rail_inclination": "1:20"}}),
        "Contact.poisson_ratio": _with(_two_dof, "contact", "poisson_ratio", 0.28),
        "Profile.component": (harmonic, _profile(component=[{"kind": "harmonic", "amplitude": 1e-5,
                                                               "wavelength": 0.05}, {"kind": "flat", "depth": 1e-3,
                                                                                     "length": 0.05}])),
        "Profile.contact_filter": _with(harmonic, "profile", "contact_filter", "analytic"),
        "Profile.kind": (harmonic, flat),
        "HarmonicComponent.amplitude": _with(harmonic, "profile", "amplitude", 2e-5),
        "HarmonicComponent.wavelength": _with(harmonic, "profile", "wavelength", 0.04),
        "HarmonicComponent.phase": _with(harmonic, "profile", "phase", 1.0),
        "SampledComponent.file": _with(sampled, "profile", "file", f["sampled_b"]),
        "SampledComponent.follow": _with(sampled, "profile", "follow", "wheel_centre"),
        "FlatComponent.shape": _with(flat, "profile", "shape", "new", remove=["length"]),
        "FlatComponent.depth": _with(flat, "profile", "depth", 2e-3),
        "FlatComponent.length": _with(flat, "profile", "length", 0.06),
        "FlatComponent.start": _with(flat, "profile", "start", 0.3),
        "FlatComponent.follow": _with(flat, "profile", "follow", "surface"),
        "RandomComponent.spectrum": _with(random, "profile", "spectrum", "cnossos_class_m"),
        "RandomComponent.file": (random, _profile(kind="random", spectrum="file", file=f["spectrum"], seed=1)),
        "RandomComponent.seed": _with(random, "profile", "seed", 2),
        "RandomComponent.surface": _with(random, "profile", "surface", "rail"),
        "RandomComponent.min_wavelength": _with(random, "profile", "min_wavelength", 0.005),
        "RandomComponent.max_wavelength": _with(random, "profile", "max_wavelength", 0.4),
        "RandomComponent.lines_per_band": _with(random, "profile", "lines_per_band", 8),
        "RandomComponent.follow": _with(random, "profile", "follow", "wheel_centre"),
        "CorrugationComponent.wavelength": _with(corrugation, "profile", "wavelength", 0.06),
        "CorrugationComponent.amplitude": _with(corrugation, "profile", "amplitude", 2e-5),
        "CorrugationComponent.phase": _with(corrugation, "profile", "phase", 1.0),
        "CorrugationComponent.level_dB": _with(corrugation, "profile", "level_dB", 10.0, remove=["amplitude"]),
        "CorrugationComponent.random_phase": (corrugation, corrugation_random),
        "CorrugationComponent.seed": _with(corrugation_random, "profile", "seed", 2),
        "MeasuredComponent.file": _with(measured, "profile", "file", f["measured_b"]),
        "MeasuredComponent.position_unit": (
            measured, _profile(kind="measured", file=f["measured_a"], position_unit="mm", height_unit="mm")),
        "MeasuredComponent.height_unit": _with(measured, "profile", "height_unit", "um"),
        "MeasuredComponent.surface": _with(measured, "profile", "surface", "rail"),
        "MeasuredComponent.follow": _with(measured, "profile", "follow", "wheel_centre"),
        "Solver.duration": _with(_two_dof, "solver", "duration", 0.1),
        "Solver.step": _with(_two_dof, "solver", "step", 2e-5),
        "Solver.gravity": _with(_two_dof, "solver", "gravity", 9.8),
        "Solver.scheme": _with(_two_dof, "solver", "scheme", "runge_kutta"),
        "Solver.spectral_radius": _with(_two_dof, "solver", "spectral_radius", 0.9),
        "Solver.newton_tolerance": _with(_two_dof, "solver", "newton_tolerance", 1e-4),
        "WheelRow.wheelsets": _with(_two_dof, "bogie", "wheelsets", 2),
        "WheelRow.wheelbase": _with(_two_dof, "bogie", "wheelbase", 2.6),
        "WheelRow.start": _with(_two_dof, "bogie", "start", 1.0),
        "WheelRow.profiles": _with(_two_dof, "bogie", "profiles", [{"kind": "none"}]),
        "TrainSection.speed": _with(_train, "train", "speed", 30.0, remove=["speed_kmh"]),
        "TrainSection.speed_kmh": _with(_train, "train", "speed_kmh", 120.0),
        "TrainSection.wheel_radius": _with(_train, "train", "wheel_radius", 0.5),
        "TrainSection.leading_axle_position": _with(_train, "train", "leading_axle_position", 3.0),
        "TrainSection.vehicles": _with(_train, "train", "vehicles", ["traxx_locomotive"]),
        "TrainSection.coupler_distances": _with(_two_coaches, "train", "coupler_distances", 5.0),
        "TrainSection.coupling_gap": _with(_two_coaches, "train", "coupling_gap", 1.0),
        "TrainSection.wheel": _with(_train, "train", "wheel", [
            {"vehicle": 1, "axle": 2, "profile": {"kind": "flat", "depth": 1e-3, "length": 0.05}}]),
        "Receiver.position": (lambda d: {**_continuous(d), "receiver": {"position": 5.0}},
                              lambda d: {**_continuous(d), "receiver": {"position": 6.0}}),
        "Output.sample_rate": _with(_two_dof, "output", "sample_rate", 50000.0),
        "Output.channels": _with(_two_dof, "output", "channels", ["contact_force"]),
        "Output.format": _with(_two_dof, "output", "format", "hdf5"),
        "Output.figures": _with(_two_dof, "output", "figures", False),
        "Analysis.settling_time_s": _with(_two_dof, "analysis", "settling_time_s", 0.01),
        "Analysis.passage_distance_before_m": _with(_receiver, "analysis", "passage_distance_before_m", 5.0),
        "Analysis.passage_distance_after_m": _with(_receiver, "analysis", "passage_distance_after_m", 5.0),
    }


def every_key() -> list[str]:
    """``Class.key`` of every key every section accepts, as the dataclasses declare them."""
    names = []
    for classes in section_classes().values():
        for cls in classes:
            names += [f"{cls.__name__}.{key}" for key in input_keys(cls)
                      if not (cls in COMPONENTS.values() and key == "kind")]  # kind: Profile.kind
    # the floating slab's keys: the [track.slab] table of a discrete track (DiscreteTrack.slab)
    return names + [f"FloatingSlab.{key}" for key in input_keys(FloatingSlab)]


def test_every_accepted_key_has_a_case_and_no_case_is_stale(tmp_path):
    assert sorted(cases(_files(tmp_path))) == sorted(every_key())


@pytest.mark.parametrize("name", sorted(every_key()))
def test_every_accepted_key_changes_the_parsed_scenario(name, tmp_path, default_data):
    base, modified = cases(_files(tmp_path))[name]
    # the measured files are in mm only for the case that says so; the rest read positions in m
    before = parse_scenario(base(copy.deepcopy(default_data))).to_dict()
    after = parse_scenario(modified(copy.deepcopy(default_data))).to_dict()
    assert after != before


def test_scenario_sections_are_the_scenario_dataclass_fields():
    assert list(section_classes()) == ["vehicle", "track", "train", "slab", "contact", "profile", "solver",
                                       "bogie", "receiver", "output", "analysis"]


def test_wheel_radius_in_contact_is_refused_and_pointed_to_vehicle(default_data):
    default_data["contact"]["wheel_radius"] = 0.1
    with pytest.raises(ScenarioError) as exc:
        parse_scenario(default_data)
    assert str(exc.value) == ("[contact] wheel_radius = 0.1: unknown key; the wheel radius is "
                              "[vehicle] wheel_radius")


def test_a_typo_suggests_the_nearest_key(default_data):
    default_data["vehicle"]["unsprung_mas"] = 900.0
    with pytest.raises(ScenarioError, match=r"\[vehicle\] unsprung_mas = 900.0: unknown key; "
                                            r"did you mean 'unsprung_mass'\?"):
        parse_scenario(default_data)


def test_shear_stiffness_on_an_euler_rail_is_refused_not_ignored(default_data):
    default_data = _continuous(default_data)
    default_data["track"]["rail_shear_stiffness"] = 2.5e8
    with pytest.raises(ScenarioError, match=r'\[track\] rail_shear_stiffness = 250000000.0: only with beam = '
                                            r'"timoshenko"'):
        parse_scenario(default_data)


def test_changing_a_default_changes_a_scenario_parsed_afterwards(default_data, monkeypatch):
    del default_data["vehicle"]["wheel_radius"]
    assert parse_scenario(copy.deepcopy(default_data)).vehicle.wheel_radius == 0.46
    monkeypatch.setitem(defaults, "vehicle.wheel_radius", 0.5)
    assert parse_scenario(default_data).vehicle.wheel_radius == 0.5


def test_changing_a_default_changes_the_dataclass_default(monkeypatch):
    monkeypatch.setitem(defaults, "vehicle.wheel_radius", 0.42)
    monkeypatch.setitem(defaults, "solver.scheme", "runge_kutta")
    vehicle = Vehicle(speed=1.0, unsprung_mass=1.0, static_load=1.0, primary_stiffness=1.0, primary_damping=0.0)
    assert vehicle.wheel_radius == 0.42
    assert Solver(duration=1.0, step=0.1).scheme == "runge_kutta"


def test_the_package_keeps_the_old_module_names():
    for name in ("load_scenario", "parse_scenario", "read_toml", "Scenario", "Vehicle", "TwoDofTrack",
                 "ContinuousTrack", "Slab", "Contact", "Profile", "ProfileComponent", "Solver", "Bogie",
                 "Receiver", "BUILTIN_SPECTRA", "_Table"):
        assert hasattr(scenario_module, name), name
