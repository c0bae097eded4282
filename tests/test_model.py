"""The Exudyn wheel-track-Hertz model: equilibrium, loss of contact, linearisation, and an
independent SciPy integration of the same equations."""
import numpy as np
import pytest

from railexu.errors import SimulationError
from railexu.reference import ReferenceSystem, integrate
from railexu.simulation import simulate
from tests.conftest import scenario_from

NO_PROFILE = {"kind": "none"}


def harmonic(amplitude: float, wavelength: float = 0.05) -> dict:
    return {"kind": "harmonic", "amplitude": amplitude, "wavelength": wavelength}


@pytest.mark.parametrize("model", ["nonlinear", "linear"])
def test_without_irregularity_the_force_stays_at_the_static_load(short_data, model):
    # the run starts from the computed equilibrium, so nothing moves: the force stays at
    # W + m_w g to rounding (1e-6 is the requirement; the model holds ~1e-14)
    result = simulate(scenario_from(short_data, profile=NO_PROFILE), model)
    static = short_data["vehicle"]["coach_mass"] * 9.81 / 8 + short_data["vehicle"]["unsprung_mass"] * 9.81
    assert result.statics.contact_force == pytest.approx(static, rel=1e-12)
    assert np.max(np.abs(result.contact_force / static - 1.0)) < 1e-6


def test_without_irregularity_nothing_moves_from_equilibrium(short_data):
    wheel = simulate(scenario_from(short_data, profile=NO_PROFILE), "nonlinear").wheels[0]
    for name in ("wheel_displacement", "rail_displacement", "sleeper_displacement"):
        assert np.max(np.abs(getattr(wheel, name))) < 1e-12  # m; static values are ~1e-4 m


def test_large_harmonic_amplitude_loses_contact_with_exactly_zero_force(short_data):
    # 80 um against a static deflection of 64 um: the wheel lifts off in every period
    result = simulate(scenario_from(short_data, profile=harmonic(80e-6)), "nonlinear")
    off = result.contact_force == 0.0
    assert off.any()
    assert np.all(result.wheels[0].contact_deflection[off] <= 0.0)
    assert result.metrics()["time_out_of_contact_s"] == pytest.approx(off.sum() * result.step)


def test_linear_contact_goes_into_tension_where_the_nonlinear_one_lifts_off(short_data):
    result = simulate(scenario_from(short_data, profile=harmonic(80e-6)), "linear")
    assert result.contact_force.min() < 0.0
    assert result.metrics()["time_in_tension_s"] > 0.0


def test_small_amplitude_linear_and_nonlinear_agree_within_one_percent(short_data):
    # amplitude 1 % of delta0: the quadratic term of the Hertz law is (dd/d0)/4 ~ 0.25 % of the
    # dynamic force at the profile's own amplitude; 1 % leaves room for dynamic amplification
    delta0 = simulate(scenario_from(short_data, profile=NO_PROFILE), "linear").statics.deflection
    scenario = scenario_from(short_data, profile=harmonic(0.01 * delta0))
    nonlinear, linear = simulate(scenario, "nonlinear"), simulate(scenario, "linear")
    f0 = linear.statics.contact_force
    dynamic = np.max(np.abs(linear.contact_force - f0))
    assert dynamic > 0.005 * f0  # there is a dynamic force to compare
    assert np.max(np.abs(nonlinear.contact_force - linear.contact_force)) < 0.01 * dynamic


@pytest.mark.parametrize("model", ["nonlinear", "linear"])
def test_exudyn_model_matches_an_independent_scipy_integration(short_data, model):
    # DOP853 at rtol 1e-10 is the reference; the generalized-alpha (trapezoidal) step of 1e-5 s has
    # a phase error ~(w h)^2/12 per period; over 50 ms of impacts that stays below 0.5 % of the
    # peak force, the requirement (measured: ~0.1 %)
    scenario = scenario_from(short_data, profile=harmonic(80e-6))
    result = simulate(scenario, model)
    reference = integrate(ReferenceSystem.from_scenario(scenario, linear=model == "linear"),
                          result.profiles[0], result.time)["contact_force"]
    peak = reference.max()
    assert result.contact_force.max() == pytest.approx(peak, rel=1e-3)
    assert np.max(np.abs(result.contact_force - reference)) < 5e-3 * peak


def test_runge_kutta_scheme_agrees_with_generalized_alpha(short_data):
    # two second- and fourth-order schemes at the same step: within 0.5 % of the peak
    ga = simulate(scenario_from(short_data, profile=harmonic(80e-6)), "nonlinear")
    rk = simulate(scenario_from(short_data, profile=harmonic(80e-6),
                                solver={"scheme": "runge_kutta"}), "nonlinear")
    assert np.max(np.abs(ga.contact_force - rk.contact_force)) < 5e-3 * ga.contact_force.max()


def test_a_looser_newton_tolerance_changes_the_forces_by_less_than_the_time_step_does(short_data):
    # [solver] newton_tolerance reaches Exudyn's Newton iteration: a looser one changes the forces
    # (it is really used), by far less than halving the step does (the 1e-5 s step's own error);
    # the loosest allowed, 1e-2, still within 1 % of the peak of the default's (measured: 1.1e-5 of
    # the peak at 1e-4, 3.5e-4 at 1e-2, against 8.8e-4 between the 1e-5 s and 5e-6 s steps)
    profile = harmonic(80e-6)
    default = simulate(scenario_from(short_data, profile=profile), "nonlinear").contact_force
    peak = default.max()
    loose = simulate(scenario_from(short_data, profile=profile, solver={"newton_tolerance": 1e-4}),
                     "nonlinear").contact_force
    half = simulate(scenario_from(short_data, profile=profile, solver={"step": 5e-6, "newton_tolerance": 1e-8}),
                    "nonlinear").contact_force[::2]
    newton_error = np.max(np.abs(loose - default))
    step_error = np.max(np.abs(half[:default.size] - default))
    assert 0.0 < newton_error < 0.2 * step_error
    loosest = simulate(scenario_from(short_data, profile=profile, solver={"newton_tolerance": 1e-2}),
                       "nonlinear").contact_force
    assert np.max(np.abs(loosest - default)) < 1e-2 * peak


def test_a_diverging_run_names_the_step_and_the_likely_cause(short_data):
    scenario = scenario_from(short_data, profile=harmonic(80e-6),
                             solver={"scheme": "runge_kutta", "step": 2e-3, "duration": 0.1})
    with pytest.raises(SimulationError, match=r"time step 0\.002 s.*smaller \[solver\] step"):
        simulate(scenario, "nonlinear")
