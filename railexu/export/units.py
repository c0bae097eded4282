"""Units beside the numbers of summary.json whose keys do not carry them.

A key either ends with its unit (``max_contact_force_N``, ``rms_m``: the convention of the
metrics) or sits in a table that has a ``units`` entry naming it (``"units": {"rail_mass": "kg"}``):
the echoed scenario, the 2-DOF track and its fit, the profile. :data:`FIELD_UNITS` is the unit of
every such field name, SI as railexu computes with; ``"1"`` is dimensionless.
"""
from __future__ import annotations

from typing import Any

#: Unit of each field name that appears without one in a summary (scenario sections, vehicle
#: parameters, profile components, the 2-DOF track and its fit).
FIELD_UNITS: dict[str, str] = {
    # [vehicle], [train], vehicle tables
    "speed": "m/s", "wheel_radius": "m", "unsprung_mass": "kg", "static_load": "N",
    "primary_stiffness": "N/m", "primary_damping": "N s/m", "leading_axle_position": "m",
    "coupler_distances": "m", "coupling_gap": "m", "mass": "kg", "pitch_inertia": "kg m^2",
    "centre_of_mass_offset": "m", "stiffness": "N/m", "damping": "N s/m", "bogie_spacing": "m",
    "axle_spacing": "m", "overhang": "m", "sprung_load": "N", "vehicle": "1", "axle": "1",
    # [track] (2-DOF and continuous), [slab]
    "rail_mass": "kg", "pad_stiffness": "N/m", "pad_damping": "N s/m", "sleeper_mass": "kg",
    "ballast_stiffness": "N/m", "ballast_damping": "N s/m", "rail_bending_stiffness": "N m^2",
    "rail_mass_per_length": "kg/m", "rail_loss_factor": "1", "rail_shear_stiffness": "N",
    "rail_rotary_inertia": "kg m", "pad_loss_factor": "1", "sleeper_spacing": "m",
    "ballast_loss_factor": "1", "loss_transition_frequency": "Hz", "density": "kg/m^3",
    "shear_wave_speed": "m/s", "poisson_ratio": "1", "footprint_radius": "m",
    # [contact]
    "hertz_constant": "N/m^1.5", "rail_head_radius": "m", "wheel_transverse_radius": "m",
    "young_modulus": "Pa", "lateral_shift": "m",
    # [profile] components
    "amplitude": "m", "wavelength": "m", "phase": "rad", "depth": "m", "length": "m", "start": "m",
    "seed": "1", "min_wavelength": "m", "max_wavelength": "m", "lines_per_band": "1",
    "level_dB": "dB re 1 um",
    # [solver], [bogie], [receiver], [output]
    "duration": "s", "step": "s", "gravity": "m/s^2", "spectral_radius": "1", "newton_tolerance": "1", "wheelsets": "1",
    "wheelbase": "m", "position": "m", "sample_rate": "Hz",
    # the 2-DOF fit (railexu.track.fit.TwoDofFit.to_dict)
    "natural_frequencies": "Hz", "modal_masses": "kg", "mode_shapes": "1", "peak_frequencies": "Hz",
    "two_dof_peak_frequencies": "Hz", "anti_resonance_frequency": "Hz", "peak_receptance": "m/N",
    "two_dof_peak_receptance": "m/N", "static_receptance": "m/N", "band": "Hz", "rms_db_error": "dB",
    "max_db_error": "dB", "max_error_frequency": "Hz", "rms_phase_error_deg": "deg",
    # [output] and the stored histories
    "decimation_factor": "1",
    # the analysis (railexu.post.run_analysis): counts and ratios
    "samples": "1", "segments": "1", "wheels": "1", "damping_ratio": "1", "tolerance": "1",
    "transient_left_at_cap": "1",
}

#: Key endings that name a unit (the metrics' convention), longest first where one ends another.
UNIT_SUFFIXES = ("_N", "_m", "_s", "_Hz", "_kg", "_Pa", "_W", "_J", "_rad", "_deg", "_dB", "_m2", "_m_s",
                 "_m_s2", "_N_m", "_N_s_m", "_N_m1_5", "_kg_m2", "_percent", "_bytes")


def has_unit_suffix(key: str) -> bool:
    """Whether ``key`` ends with a unit (``max_contact_force_N``), or a level's reference
    (``level_dB_re_1e-9_m_s``)."""
    return key.endswith(UNIT_SUFFIXES) or "_dB" in key


def _numeric(value: Any) -> bool:
    if isinstance(value, bool):
        return False
    if isinstance(value, (int, float)):
        return True
    if isinstance(value, (list, tuple)) and value:
        return all(_numeric(v) or v is None for v in value)
    return False


def with_units(value: Any) -> Any:
    """``value`` (nested dicts and lists) with a ``units`` entry added to every table that has
    numbers under keys without a unit: the unit of each from :data:`FIELD_UNITS`, else the table's
    own ``unit`` string (a spectrum's ``psd`` beside ``"unit": "N^2/Hz"``)."""
    if isinstance(value, list):
        return [with_units(v) for v in value]
    if not isinstance(value, dict):
        return value
    out = {k: with_units(v) for k, v in value.items()}
    beside = value.get("unit") if isinstance(value.get("unit"), str) else None  # a table's one unit
    units = {k: FIELD_UNITS.get(k, beside) for k, v in value.items()
             if _numeric(v) and not has_unit_suffix(str(k)) and (k in FIELD_UNITS or beside is not None)}
    if units and "units" not in out:
        out["units"] = units
    return out
