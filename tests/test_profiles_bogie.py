"""The wheels of a bogie: each its own wheel part, all on the same rail."""
import numpy as np
import pytest

from railexu.simulation import resolve_track, wheel_profiles
from tests.conftest import scenario_from

RAIL = {"kind": "random", "spectrum": "iso3095_limit", "surface": "rail", "seed": 3,
        "min_wavelength": 0.01, "max_wavelength": 0.5}
FLAT = {"kind": "flat", "depth": 0.5e-3, "length": 0.06, "start": 0.3}


def bogie_profiles(data, components):
    scenario = scenario_from(data, profile={"component": components},
                             bogie={"wheelsets": 2, "wheelbase": 2.5, "start": 0.0},
                             solver={"duration": 0.15})
    return wheel_profiles(scenario, resolve_track(scenario))


def test_trailing_wheel_meets_the_rail_roughness_the_leading_wheel_met_a_wheelbase_earlier(short_data):
    lead, trail = bogie_profiles(short_data, [RAIL])
    shift = int(round(2.5 / lead.step))
    # the same samples of one rail realisation: equal to rounding
    np.testing.assert_allclose(trail.radius_reduction[shift:], lead.radius_reduction[:-shift], atol=1e-18)


def test_every_wheel_carries_its_own_flat_at_the_same_rolled_distance(short_data):
    lead, trail = bogie_profiles(short_data, [RAIL, FLAT])
    rail_lead, rail_trail = bogie_profiles(short_data, [RAIL])
    flat_lead = lead.radius_reduction - rail_lead.radius_reduction
    flat_trail = trail.radius_reduction - rail_trail.radius_reduction
    np.testing.assert_allclose(flat_lead, flat_trail, atol=1e-15)
    assert flat_lead.max() == pytest.approx(0.5e-3, rel=0.05)  # wheel-centre path: slightly shallower


def test_wheel_only_profiles_are_shared_by_all_wheels(short_data):
    lead, trail = bogie_profiles(short_data, [FLAT])
    assert lead is trail


def test_a_train_whose_last_axle_start_rounds_up_gets_a_full_rail_under_every_wheel(short_data):
    # A coach and a locomotive: axle starts that are no whole number of grid steps apart, so the
    # last wheel's shift rounds up, one sample past a rail built to the bare span (this raised a
    # numpy broadcast error when a [[train.wheel]] flat was added to that wheel's signal).
    del short_data["vehicle"]
    short_data["train"] = {"speed_kmh": 100.0, "vehicles": ["manchester_coach", "traxx_locomotive"],
                           "leading_axle_position": 0.0,
                           "wheel": [{"vehicle": 2, "axle": 4, "profile": FLAT}]}
    scenario = scenario_from(short_data, profile={"kind": "harmonic", "amplitude": 20e-6, "wavelength": 0.05},
                             solver={"duration": 0.01})
    signals = wheel_profiles(scenario, resolve_track(scenario))
    assert len(signals) == 8
    for signal in signals:
        assert len(signal.radius_reduction) == len(signal.position) == len(signals[0].position)
