"""Scenario parameters as plain dataclasses, and the parser that validates a TOML scenario into them.

- :mod:`railexu.scenario.sections`: the dataclasses, one per section (the profile's in
  :mod:`railexu.scenario.components`); the keys each accepts are derived from its fields
  (:mod:`railexu.scenario.keys`): the one source of truth;
- :mod:`railexu.scenario.reader`: reading files (UTF-8, with or without a byte-order mark), TOML, and
  the typed table accessor;
- :mod:`railexu.scenario.parse`: the section parsers, :func:`load_scenario` and :func:`parse_scenario`.

A scenario file is parsed once by :func:`load_scenario` (or :func:`parse_scenario` for a dict); every
check on the user's input happens there, and a bad value raises :class:`railexu.errors.ScenarioError`
naming ``[section] key``, the value and what is allowed.
"""
from railexu.scenario.analysis import Analysis
from railexu.scenario.parse import BUILTIN_SPECTRA, load_scenario, parse_scenario
from railexu.scenario.reader import _Table, read_text, read_toml
from railexu.scenario.train import TrainSection, WheelIrregularity, train_of
from railexu.scenario.sections import (COMPONENTS, Bogie, Contact, ContinuousTrack, CorrugationComponent,
                                       DiscreteTrack, FloatingSlab, SupportedRail,
                                       FlatComponent, HarmonicComponent, MeasuredComponent, Profile,
                                       ProfileComponent, RandomComponent, Receiver, SampledComponent,
                                       Scenario, Slab, Solver, TwoDofTrack, Vehicle, PaperWheel, WheelRow, default_of,
                                       from_defaults, input_keys, section_classes, sections_with_key)

__all__ = [
    "Analysis", "BUILTIN_SPECTRA", "COMPONENTS", "Bogie", "Contact", "ContinuousTrack", "CorrugationComponent",
    "DiscreteTrack", "FloatingSlab", "SupportedRail",
    "FlatComponent", "HarmonicComponent", "MeasuredComponent", "Profile", "ProfileComponent",
    "RandomComponent", "Receiver", "SampledComponent", "Scenario", "Slab", "Solver", "TwoDofTrack",
    "Vehicle", "PaperWheel", "WheelRow", "_Table", "default_of", "from_defaults", "input_keys", "load_scenario", "parse_scenario",
    "read_text", "read_toml", "section_classes", "sections_with_key", "TrainSection", "WheelIrregularity",
    "train_of",
]
