"""The discretely supported rail shared by every wheel (railexu.model.discrete_track), against an
independent periodic-support solution (railexu.track.discrete), the continuous track
(railexu.track.receptance), Frýba's moving-load line and Exudyn's own static solver."""
import math

import exudyn as exu
import numpy as np
import pytest
from exudyn.itemInterface import MarkerNodeCoordinate, NodePointGround

from railexu.model.discrete_rail import rail_displacement
from railexu.model.discrete_track import (
    StaticWheel,
    add_discrete_track,
    model_receptance,
    static_solution,
)
from railexu.scenario import ContinuousTrack
from railexu.track.discrete import (
    periodic_receptance,
    pinned_pinned_frequency,
    static_deflection,
)
from railexu.track.receptance import receptance as continuous_receptance
from tests.discrete_support import HERTZ, Run, ballasted, hertz_law

esym = exu.symbolic


def db(a, b):
    return 20.0 * np.log10(np.abs(a) / np.abs(b))


def built_track(track, **kwargs):
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    ground = mbs.AddNode(NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
    marker = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=ground, coordinate=0))
    items = add_discrete_track(mbs, track, ground_marker=marker, gravity=0.0, **kwargs)
    mbs.Assemble()
    return sc, mbs, items


def peak(frequency, magnitude):
    """Peak frequency by a parabola through the largest sample and its neighbours (log magnitude)."""
    i = int(np.argmax(magnitude))
    y0, y1, y2 = np.log(magnitude[i - 1:i + 2])
    shift = 0.5 * (y0 - y2) / (y0 - 2.0 * y1 + y2)
    return frequency[i] + shift * (frequency[1] - frequency[0])


# ---------------------------------------------------------------------------------------------
# (a) receptance of the built Exudyn model against the periodic-structure solution

def test_built_model_receptance_matches_the_periodic_solution_over_a_sleeper_and_at_midspan():
    track = ballasted(sleepers=120)
    _sc, mbs, items = built_track(track)
    frequency = np.geomspace(20.0, 3000.0, 60)
    mid = items.receiver_position                   # a midspan node (sleepers at (n+1/2) d)
    sleeper = mid + 0.5 * track.sleeper_spacing
    model = np.concatenate([model_receptance(mbs, items, frequency, sleeper, [sleeper]),
                            model_receptance(mbs, items, frequency, mid, [mid])], axis=1)
    periodic = np.stack([periodic_receptance(track, frequency, 0.0),
                         periodic_receptance(track, frequency, 0.5 * track.sleeper_spacing)], axis=1)
    # the same track and damping model on both sides; what differs is the beam discretisation (6 Hermite
    # elements per span), the finite length (free ends 36 m away) and the periodic solution's truncation:
    # each far below the 0.5 dB the issue allows
    assert np.max(np.abs(db(model, periodic))) < 0.5
    assert np.max(np.abs(db(model, periodic))) < 0.05   # what it is in fact (0.003 dB measured)


def test_pinned_pinned_peak_of_the_built_model_is_where_the_periodic_solution_has_it():
    track = ballasted(sleepers=120)
    _sc, mbs, items = built_track(track)
    frequency = np.arange(1300.0, 1700.0, 4.0)
    mid = items.receiver_position
    model = np.abs(model_receptance(mbs, items, frequency, mid, [mid])[:, 0])
    periodic = np.abs(periodic_receptance(track, frequency, 0.5 * track.sleeper_spacing))
    f_model, f_periodic = peak(frequency, model), peak(frequency, periodic)
    assert abs(f_model / f_periodic - 1.0) < 0.01
    # and both near the free rail's wave of length 2d (the pads shift the peak a few per cent up)
    assert abs(f_periodic / pinned_pinned_frequency(track) - 1.0) < 0.1


def test_periodic_solution_is_converged_in_the_number_of_supports():
    track = ballasted()
    frequency = np.array([30.0, 300.0, 1000.0, 1450.0, 3000.0])
    a = periodic_receptance(track, frequency, 0.3, supports=400)
    b = periodic_receptance(track, frequency, 0.3, supports=800)
    assert np.max(np.abs(db(a, b))) < 1e-3


# ---------------------------------------------------------------------------------------------
# (b) dense sleepers converge to the continuous support

def test_dense_sleepers_converge_to_the_continuous_track():
    d = 0.1
    scale = d / 0.6          # support per length constant
    common = dict(rail_bending_stiffness=6.42e6, rail_mass_per_length=60.0, rail_loss_factor=0.0,
                  pad_stiffness=3.5e8 * scale, pad_damping=3.5e8 * scale * 0.25 / (2 * math.pi * 500),
                  sleeper_mass=162.0 * scale, sleeper_spacing=d, ballast_stiffness=5e7 * scale,
                  ballast_damping=5e7 * scale * 1.0 / (2 * math.pi * 500))
    discrete = ballasted(**common, sleepers=500, elements_per_span=2)
    continuous = ContinuousTrack(**common)
    frequency = np.geomspace(20.0, 1000.0, 40)
    reference = continuous_receptance(continuous, frequency, 0.0)
    _sc, mbs, items = built_track(discrete)
    x = items.receiver_position + 0.5 * d
    model = model_receptance(mbs, items, frequency, x, [x])[:, 0]
    assert np.max(np.abs(db(model, reference))) < 0.5
    # the periodic solution agrees too, over a sleeper and at midspan
    for position in (0.0, 0.5 * d):
        assert np.max(np.abs(db(periodic_receptance(discrete, frequency, position), reference))) < 0.5


# ---------------------------------------------------------------------------------------------
# statics (g) and the independent static line

def test_static_line_of_the_model_is_the_independent_free_beam_on_springs_solution():
    track = ballasted(sleepers=60)
    loads = [StaticWheel(15.1, 80e3), StaticWheel(17.6, 80e3)]
    q = static_solution(track, loads, gravity=0.0)
    x = np.linspace(10.0, 25.0, 61)
    own = -rail_displacement(track, q, x)
    independent = static_deflection(track, [w.position for w in loads], [w.static_force for w in loads], x)
    # Hermite beam elements are exact for the statics of an Euler beam under point loads
    assert np.max(np.abs(own - independent)) < 1e-9 * np.max(np.abs(independent))


def test_static_start_is_exudyns_static_solution_and_stays_at_rest():
    run = Run(ballasted(sleepers=50), [12.0, 14.5], speed=0.0, duration=0.01)
    mbs = run.mbs
    start = np.array(mbs.systemData.GetODE2Coordinates())
    settings = exu.SimulationSettings()
    settings.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    settings.staticSolver.verboseMode = 0
    settings.solution.file.write = False
    mbs.SolveStatic(settings)
    static = np.array(mbs.systemData.GetODE2Coordinates())
    assert np.max(np.abs(static - start)) < 1e-9 * np.max(np.abs(start))
    mbs.systemData.SetODE2Coordinates(start, configuration=exu.ConfigurationType.Initial)
    run.solve(1e-4)
    for wheel in range(2):
        force = run.sensor("contact_force", wheel)[:, 1]
        assert np.max(np.abs(force - run.wheels[wheel].static_force)) < 1e-9 * run.wheels[wheel].static_force


# ---------------------------------------------------------------------------------------------
# (c) + (f) a constant load moving over the track

def moving_load(sleepers, speed=27.8, load=80e3, step=1e-4):
    track = ballasted(sleepers=sleepers)
    receiver = 0.5 * track.length                        # midspan between two sleepers
    start = receiver - 6.0
    duration = 12.0 / speed
    constant = lambda u, t: esym.Real(load)
    run = Run(track, [start], speed, duration, laws=[constant], static_force=load, gravity=0.0,
              static_deflection=0.0, receiver_position=receiver)
    run.solve(step)
    velocity = run.sensor("receiver_velocity")
    return run, track, receiver, start, velocity[:, 0], velocity[:, 1]


def fryba_velocity(track, load, speed, s):
    """Upward rail velocity at a fixed point, s = x_receiver - x_load (Frýba, quasi-static line)."""
    k = track.static_seat_stiffness / track.sleeper_spacing
    lam = (k / (4.0 * track.rail_bending_stiffness)) ** 0.25
    # w(s) = P lam/(2k) exp(-lam|s|)(cos lam s + sin lam|s|), downward; v_up = -dw/dt = -V dw/ds
    dw = -load * lam**2 / k * np.exp(-lam * np.abs(s)) * np.sin(lam * s)
    return speed * dw


@pytest.fixture(scope="module")
def moving_60():
    return moving_load(60)


def sleeper_average(t, v, period):
    """Moving average over one sleeper-passing period: removes the line V/d and its harmonics."""
    n = int(round(period / (t[1] - t[0])))
    return np.convolve(v, np.ones(n) / n, mode="same"), n


def test_moving_constant_load_gives_frybas_receiver_velocity_within_3_percent(moving_60):
    run, track, receiver, start, t, v = moving_60
    s = receiver - (start + 27.8 * t)
    reference = fryba_velocity(track, 80e3, 27.8, s)
    # the discrete track adds the sleeper-passing ripple (next test); averaged over one sleeper period
    # (the reference too, for the same smoothing), the rest is the continuous track's quasi-static line
    # (V = 28 m/s is 3 % of the critical speed: dynamic amplification ~0.1 %). Measured: 2.9 % of the
    # peak, of which 0.5 % is the discrete support's quasi-static line against the Winkler one and the
    # rest the dynamics of the time-domain model (viscous pad and ballast dampers, masses; not separated)
    smooth, n = sleeper_average(t, v, track.sleeper_spacing / 27.8)
    smooth_reference, _ = sleeper_average(t, reference, track.sleeper_spacing / 27.8)
    inner = slice(n, len(t) - n)
    assert np.max(np.abs(smooth[inner] - smooth_reference[inner])) < 0.03 * np.max(np.abs(reference))


def test_moving_constant_load_shows_the_sleeper_passing_ripple(moving_60):
    run, track, receiver, start, t, v = moving_60
    smooth, n = sleeper_average(t, v, track.sleeper_spacing / 27.8)
    ripple = (v - smooth)[n:-n]
    spectrum = np.abs(np.fft.rfft(ripple * np.hanning(len(ripple))))
    freq = np.fft.rfftfreq(len(ripple), t[1] - t[0])
    line = 27.8 / track.sleeper_spacing
    at_line = spectrum[np.abs(freq - line) < 3.0].max()
    assert np.max(np.abs(ripple)) > 0.01 * np.max(np.abs(v))          # a visible ripple ...
    assert at_line > 10.0 * np.median(spectrum[(freq > 10.0) & (freq < 200.0)])   # ... at V/d


@pytest.mark.slow
def test_doubling_the_track_length_changes_the_receiver_velocity_by_less_than_1_percent(moving_60):
    *_, t, v = moving_60
    *_, t2, v2 = moving_load(120)
    assert np.max(np.abs(v2 - v)) < 0.01 * np.max(np.abs(v))


# ---------------------------------------------------------------------------------------------
# (d) two wheels on one rail: the cross receptance in the contact forces

@pytest.mark.parametrize("coupling", ["implicit", "predicted"])
def test_two_stationary_wheels_couple_through_the_rail_as_the_frequency_domain_solution_says(coupling):
    track = ballasted(sleepers=60)
    # 800 Hz: above the pad resonance the rail carries waves between the wheels (|alpha12/alpha11| = 0.37;
    # at 300 Hz, in the stop band, it is 0.003)
    f0, amplitude, frequency = 80e3 + 907 * 9.81, 1e-6, 800.0       # N, m, Hz
    delta0 = (f0 / HERTZ) ** (2.0 / 3.0)
    k_h = 1.5 * HERTZ * math.sqrt(delta0)                            # linearised Hertz stiffness
    omega = 2 * math.pi * frequency
    linear = lambda u, t: esym.Real(f0) + esym.Real(k_h) * (u - esym.Real(delta0))
    excited = lambda u, t: (esym.Real(f0) + esym.Real(k_h) * (u - esym.Real(delta0)
                            - esym.Real(amplitude) * esym.sin(esym.Real(omega) * t)))
    positions = [0.5 * track.length - 0.3 - 1.25, 0.5 * track.length - 0.3 + 1.25]   # 2.5 m apart
    c1 = 2.0 * math.sqrt(1.2e6 * 907.0)                                # critically damped wheel bounce
    run = Run(track, positions, speed=0.0, duration=0.12, laws=[excited, linear], static_deflection=delta0,
              primary_damping=c1, contact_coupling=coupling)
    run.solve(2e-5)
    t = run.sensor("contact_force", 0)[:, 0]
    window = t > 0.12 - 40 / frequency
    basis = np.stack([np.ones(window.sum()), t[window], np.sin(omega * t[window]), np.cos(omega * t[window])], 1)

    def phasor(wheel):
        coef = np.linalg.lstsq(basis, run.sensor("contact_force", wheel)[window, 1], rcond=None)[0]
        return coef[2] + 1j * coef[3]          # a sin + b cos = Im((a + i b) exp(i omega t))

    measured = np.array([phasor(0), phasor(1)])
    # independent: rail receptance matrix (infinite periodic track) + wheel receptance + contact spring,
    # F_i = k_H (u_i - eps_i), u_i = y_rail,i - y_wheel,i, y_rail = -alpha F, y_wheel = alpha_w F:
    # (alpha + (alpha_w + 1/k_H) I) F = -eps, eps the phasor of the irregularity under wheel 0
    d = track.sleeper_spacing
    x = [positions[0] - (math.floor(positions[0] / d - 0.5) + 0.5) * d]   # from a sleeper, at (n + 1/2) d
    x.append(x[0] + 2.5)
    alpha = np.array([[periodic_receptance(track, [frequency], x[i], [x[j]])[0, 0] for j in range(2)]
                      for i in range(2)])
    alpha_w = 1.0 / (1.2e6 + 1j * omega * c1 - 907.0 * omega**2)
    eps = np.array([amplitude, 0.0])
    expected = np.linalg.solve(alpha + (alpha_w + 1.0 / k_h) * np.eye(2), -eps)
    assert abs(measured[1]) > 0.05 * abs(measured[0])               # the coupling is there and visible
    assert np.max(np.abs(measured - expected)) < 0.01 * np.abs(expected).max()
    assert abs(measured[1] - expected[1]) < 0.01 * abs(expected[1])


# ---------------------------------------------------------------------------------------------
# (e) sleeper-passing excitation of a perfect wheel on a perfect rail

def test_a_perfect_wheel_rolling_feels_the_sleeper_passing_frequency_and_its_harmonics():
    track = ballasted(sleepers=60)
    speed = 27.8
    run = Run(track, [8.0], speed, duration=0.4)
    run.solve(1e-4)           # 100 steps per sleeper period: the lines up to 3 V/d are well resolved
    t, force = run.sensor("contact_force", 0).T
    keep = t > 0.1                                           # after the start-up
    f = force[keep] - force[keep].mean()
    spectrum = np.abs(np.fft.rfft(f * np.hanning(len(f))))
    freq = np.fft.rfftfreq(len(f), t[1] - t[0])
    line = speed / track.sleeper_spacing
    background = np.median(spectrum[(freq > 5.0) & (freq < 400.0)])
    for harmonic in (1, 2, 3):
        near = np.abs(freq - harmonic * line) < 4.0        # the bins are 3.3 Hz wide
        assert spectrum[near].max() > 10.0 * background, harmonic


# ---------------------------------------------------------------------------------------------
# the predicted contacts (loads set once per step) against the implicit ones

@pytest.mark.parametrize("beam, amplitude", [("euler", 100e-6), ("timoshenko", 200e-6)])
def test_predicted_contacts_give_the_implicit_contact_forces_at_1e_5_s_through_loss_of_contact(beam, amplitude):
    # the Timoshenko rail (UIC60-like kappa G A and rho I, 12 elements a span: Phi = 124) also checks
    # that the predicted loads use the element's own deflection shapes, as the implicit hub does
    # (it is softer under the wheel: twice the wave for the wheels to leave it)
    track = ballasted(sleepers=50) if beam == "euler" else ballasted(
        sleepers=50, beam="timoshenko", rail_shear_stiffness=2.49e8, rail_rotary_inertia=0.24, elements_per_span=12)
    # a 0.1 m wave on the rail at 27.8 m/s (278 Hz, above the P2 resonance): the wheels leave the
    # rail every period; 15 ms at 1e-5 s
    wavelength, speed = 0.1, 27.8

    def wavy(u, t):
        eps = esym.Real(amplitude) * esym.sin(esym.Real(2 * math.pi * speed / wavelength) * t)
        return esym.Real(HERTZ) * esym.max(u - eps, esym.Real(0.0)) ** 1.5

    forces = {}
    for coupling in ("implicit", "predicted"):
        run = Run(track, [12.0, 14.5], speed, duration=0.015, laws=[wavy, hertz_law], contact_coupling=coupling)
        run.solve(1e-5)
        forces[coupling] = np.array([run.sensor("contact_force", w)[:, 1] for w in range(2)])
    implicit, predicted = forces["implicit"], forces["predicted"]
    assert implicit[0].min() == 0.0                     # the loss of contact is there
    # the predictor's error is O(dt^3) in the approach; measured 5e-5 of the peak (0.1 % allowed)
    assert np.max(np.abs(predicted - implicit)) < 1e-3 * implicit.max()
