"""The floating slab track (railexu.model.floating_slab) against the independent periodic solution
(railexu.track.slab), closed-form beam and mass-spring-mass frequencies, and a time-domain run."""
import dataclasses
import math

import exudyn as exu
import numpy as np
import pytest
import scipy.linalg as sla

from railexu.model.discrete_track import StaticWheel, model_receptance
from railexu.model.floating_slab import (
    add_floating_slab_track,
    floating_slab_matrices,
    floating_slab_static_solution,
    ground_force_per_length,
    model_slab_response,
    slab_matrices,
    slab_mesh,
)
from railexu.post.spectra import third_octave_spectrum
from railexu.track.discrete import periodic_receptance
from railexu.track.slab import (
    FloatingSlab,
    band_insertion_loss,
    contact_force_per_roughness,
    insertion_loss,
    slab_beam_waves,
    slab_periodic_response,
    slab_resonance_frequency,
)
from tests.discrete_support import HERTZ, Run, ballasted

esym = exu.symbolic


def db(a, b):
    return 20.0 * np.log10(np.abs(a) / np.abs(b))


def concrete_slab(**changes):
    """Per rail: half of a 3 m x 0.35 m slab, E = 36 GPa (a slab track's concrete, as read in Table 1 of
    jeas.springeropen.com 10.1186/s44147-023-00277-7), 2500 kg/m^3 (recalled); a bearing for f0 ~ 10 Hz."""
    values = dict(slab_bending_stiffness=36e9 * 1.5 * 0.35**3 / 12, slab_mass_per_length=2500 * 1.5 * 0.35,
                  bearing_stiffness=5e6, bearing_loss_factor=0.5, slab_loss_factor=0.3)
    values.update(changes)
    return FloatingSlab(**values)


def built(track, slab, **kwargs):
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    items = add_floating_slab_track(mbs, track, slab, gravity=0.0, **kwargs)
    mbs.Assemble()
    return sc, mbs, items


def test_slab_greens_function_is_the_inverse_fourier_integral():
    track, slab = ballasted(), concrete_slab()
    kk = np.linspace(-150.0, 150.0, 1_500_001)
    for f in (5.0, 50.0, 300.0):
        omega = 2 * math.pi * f
        k, a = slab_beam_waves(track, slab, np.array([omega]))
        s = slab.bearing_dynamic_stiffness(track, omega) - slab.slab_mass_per_length * omega**2
        eib = slab.slab_bending_stiffness * (1 + 1j * omega * slab.slab_stiffness_damping())
        for x in (0.0, 0.6, 3.0):
            numeric = np.trapezoid(np.exp(1j * kk * x) / (eib * kk**4 + s), kk) / (2 * math.pi)
            closed = np.sum(a[0] * np.exp(1j * k[0] * abs(x)))
            # the integrand decays like k^-4: truncation at 150 rad/m and the 2e-4 rad/m step, < 1e-6
            assert abs(closed - numeric) < 1e-6 * abs(closed), (f, x)


def test_rigid_bearing_turns_the_slab_solution_into_the_rail_on_pads():
    track = ballasted()
    rigid = concrete_slab(bearing_stiffness=1e18, slab_mass_per_length=1e-6, slab_bending_stiffness=1.0,
                          bearing_loss_factor=0.0, slab_loss_factor=0.0, loss_reference_frequency=500.0)
    pads_only = dataclasses.replace(track, sleeper_mass=0.0, ballast_stiffness=1e15, ballast_loss_factor=0.0)
    frequency = np.geomspace(20.0, 3000.0, 20)
    for x in (0.0, 0.3):
        slab = slab_periodic_response(track, rigid, frequency, x).rail_receptance[:, 0]
        assert np.max(np.abs(db(slab, periodic_receptance(pads_only, frequency, x)))) < 1e-3


@pytest.fixture(scope="module")
def slab_model():
    track, slab = ballasted(sleepers=120), concrete_slab()
    return track, slab, built(track, slab)


def test_floating_slab_model_matches_the_periodic_solution_on_rail_and_slab(slab_model):
    track, slab, (_sc, mbs, items) = slab_model
    frequency = np.geomspace(2.0, 3000.0, 30)
    mid = items.receiver_position
    for x, offset in ((mid + 0.5 * track.sleeper_spacing, 0.0), (mid, 0.5 * track.sleeper_spacing)):
        rail, under = model_slab_response(mbs, items, frequency, x, [x])
        periodic = slab_periodic_response(track, slab, frequency, offset)
        # same track and damping model; the slab's loss (0.3) makes its bending waves decay before the
        # ends 36 m away (measured 0.01 dB; with a loss of 0.02 the finite slab's end reflections are
        # several dB at 20-300 Hz: a continuous slab needs that decay, or segments)
        assert np.max(np.abs(db(rail[:, 0], periodic.rail_receptance[:, 0]))) < 0.5
        assert np.max(np.abs(db(under[:, 0], periodic.slab_receptance[:, 0]))) < 0.5
        assert np.max(np.abs(db(rail[:, 0], periodic.rail_receptance[:, 0]))) < 0.05
    # model_receptance of the ballasted track works on these items too
    same = model_receptance(mbs, items, frequency[:3], mid, [mid])[:, 0]
    assert np.allclose(same, model_slab_response(mbs, items, frequency[:3], mid, [mid])[0][:, 0])


def test_a_timoshenko_rail_on_the_slab_matches_the_periodic_solution():
    from tests.test_timoshenko_rail import timoshenko

    track, slab = timoshenko(sleepers=60, elements_per_span=12), concrete_slab()
    _sc, mbs, items = built(track, slab)
    frequency = np.geomspace(5.0, 3000.0, 8)
    x = items.receiver_position + 0.5 * track.sleeper_spacing
    rail, _ = model_slab_response(mbs, items, frequency, x, [x])
    periodic = slab_periodic_response(track, slab, frequency, 0.0).rail_receptance[:, 0]
    # as the Timoshenko rail on ballast (12 elements per span: 0.2 dB at 3 kHz), on a 36 m model
    assert np.max(np.abs(db(rail[:, 0], periodic))) < 0.5


def test_a_free_slab_segment_bounces_at_the_mass_spring_resonance_and_bends_as_the_closed_form_says():
    track, slab = ballasted(sleepers=20), concrete_slab(slab_length=6.0)
    mass, stiffness, _, _ = slab_matrices(track, slab, slab_mesh(track, slab))
    f = np.sqrt(np.abs(sla.eigh(stiffness.toarray(), mass.toarray(), eigvals_only=True))) / (2 * math.pi)
    f = np.sort(f)
    f0 = math.sqrt(slab.bearing_stiffness / slab.slab_mass_per_length) / (2 * math.pi)
    assert slab_resonance_frequency(slab) == pytest.approx(f0, rel=1e-15)
    # 20 spans of 0.6 m: 2 segments x (bounce, rocking), all at f0 (a consistent Winkler bed is exact)
    assert np.allclose(f[:4], f0, rtol=1e-7)
    # first free-free bending mode on the bed: omega^2 = (EI (4.730041/L)^4 + k_b)/m (beta L of a free-free
    # beam, the root of cos x cosh x = 1; Hermite elements of 0.15 m: 1e-6 relative measured)
    beta = 4.730040745 / 6.0
    bending = math.sqrt((slab.slab_bending_stiffness * beta**4 + slab.bearing_stiffness)
                        / slab.slab_mass_per_length) / (2 * math.pi)
    assert f[4] == pytest.approx(bending, rel=1e-4)


def test_the_track_on_the_slab_bounces_as_rail_and_slab_on_the_bearing():
    track, slab = ballasted(sleepers=20), concrete_slab(slab_length=6.0)
    mass, stiffness, _, _ = floating_slab_matrices(track, slab)
    lowest = np.sort(np.sqrt(np.abs(sla.eigh(stiffness.toarray(), mass.toarray(), eigvals_only=True))))[0]
    # the two-mass closed form (rail on the pads smeared per metre, on the slab on the bearing): the
    # discrete pads bend the rail a little between seats (measured 2e-7 relative)
    kp, mr, ms, kb = track.pad_stiffness / track.sleeper_spacing, track.rail_mass_per_length, \
        slab.slab_mass_per_length, slab.bearing_stiffness
    two_mass = np.sqrt(sla.eigh(np.array([[kp, -kp], [-kp, kp + kb]]), np.diag([mr, ms]), eigvals_only=True))
    assert lowest / (2 * math.pi) == pytest.approx(two_mass[0] / (2 * math.pi), rel=1e-5)
    # ... which is the mass-spring-mass f0 with the rail's mass added (stiff pads: 1e-4 relative), 2.2 %
    # below the textbook sqrt(k_b/m_slab)/(2 pi)
    with_rail = slab_resonance_frequency(slab, mr)
    assert lowest / (2 * math.pi) == pytest.approx(with_rail, rel=2e-4)
    assert 0.97 < with_rail / slab_resonance_frequency(slab) < 0.99


def test_static_load_goes_to_the_ground_whole():
    # the bearing's forces add up to the wheel loads and the weights (equilibrium of the free track)
    track, slab = ballasted(sleepers=60), concrete_slab()
    q = floating_slab_static_solution(track, slab, [StaticWheel(17.9, 80e3)], gravity=9.81)
    mesh = slab_mesh(track, slab)
    _, _, _, weight = slab_matrices(track, slab, mesh)
    # integral of k_b w over the slab: the consistent weight per g is -m int N dx, so int w dx = int N dx . q
    integral_of_n = -weight / slab.slab_mass_per_length
    total = -slab.bearing_stiffness * integral_of_n @ q[-2 * mesh.nodes:]
    expected = 80e3 + 9.81 * (track.rail_mass_per_length + slab.slab_mass_per_length) * track.length
    assert total == pytest.approx(expected, rel=1e-9)


def test_whole_force_into_the_ground_is_the_mass_spring_mass_transmissibility():
    track, slab = ballasted(), concrete_slab(bearing_loss_factor=0.2, slab_loss_factor=0.02)
    frequency = np.geomspace(2.0, 200.0, 40)
    total = slab_periodic_response(track, slab, frequency, 0.0, hysteretic=True).total_ground_force
    omega = 2 * math.pi * frequency
    kf = slab.bearing_dynamic_stiffness(track, omega, hysteretic=True)
    kp = track.pad_stiffness * (1 + 0.25j) / track.sleeper_spacing
    mr, ms = track.rail_mass_per_length, slab.slab_mass_per_length
    # rail on the pads smeared per metre, on the slab on the bearing: the k = 0 wave of the track; the
    # discrete pads bend the rail between seats (measured 6e-4 relative to 200 Hz)
    two_mass = kf * kp / ((kp - mr * omega**2) * (kp + kf - ms * omega**2) - kp**2)
    assert np.max(np.abs(total / two_mass - 1.0)) < 2e-3
    # its peak: at f0 (rail included) and sqrt(1 + eta^2)/eta high (hysteretic bearing, stiff pads)
    f0 = slab_resonance_frequency(slab, mr)
    at_f0 = slab_periodic_response(track, slab, [f0], 0.0, hysteretic=True).total_ground_force[0]
    assert abs(at_f0) == pytest.approx(math.sqrt(1 + 0.2**2) / 0.2, rel=0.01)
    # the classical insertion loss (whole forces): 0 dB at 0.5 Hz, -14 dB at f0
    loss = insertion_loss(track, slab, [0.5, f0], hysteretic=True, total=True)
    assert abs(loss[0]) < 0.05
    assert loss[1] == pytest.approx(-20 * np.log10(math.sqrt(1 + 0.2**2) / 0.2), abs=0.2)


def test_insertion_loss_is_negative_at_the_slab_resonance_and_large_above():
    track, slab = ballasted(), concrete_slab(bearing_loss_factor=0.2, slab_loss_factor=0.02)
    frequency = np.geomspace(4.0, 250.0, 120)
    f0 = slab_resonance_frequency(slab, track.rail_mass_per_length)
    loss = insertion_loss(track, slab, frequency, hysteretic=True, unsprung_mass=907.0, contact_stiffness=1.4e9)
    near = np.abs(frequency / f0 - 1.0) < 0.05
    # the quasi-static spreading of the stiff slab lowers the force per metre under the load (+13 dB at
    # 4 Hz), the resonance amplifies it (the minimum is at f0 within the 5 % sampled), and above f0 the
    # isolation grows with frequency: at least 20 dB by 3 f0
    assert frequency[np.argmin(loss)] == pytest.approx(f0, rel=0.05)
    assert loss[near].min() < loss[frequency < 0.5 * f0].min() - 5.0
    assert loss[frequency > 3 * f0].min() > 20.0
    centres, bands = band_insertion_loss(frequency, loss, 5.0, 200.0)
    assert centres[0] == pytest.approx(5.012, rel=1e-3) and np.all(np.isfinite(bands))
    # a band's value lies between the band's narrow-band extremes
    inside = (frequency >= centres[10] / 10**0.05) & (frequency < centres[10] * 10**0.05)
    assert loss[inside].min() - 1e-9 <= bands[10] <= loss[inside].max() + 1e-9


def test_ground_force_of_a_harmonically_excited_wheel_equals_the_frequency_domain_solution():
    # a stationary wheel on a linear Hertz spring driven by a 40 Hz irregularity; steady state
    track, slab = ballasted(sleepers=60), concrete_slab()
    f0, amplitude, frequency = 80e3 + 907 * 9.81, 20e-6, 40.0
    delta0 = (f0 / HERTZ) ** (2.0 / 3.0)
    k_h = 1.5 * HERTZ * math.sqrt(delta0)
    omega = 2 * math.pi * frequency
    excited = lambda u, t: (esym.Real(f0) + esym.Real(k_h) * (u - esym.Real(delta0)
                            - esym.Real(amplitude) * esym.sin(esym.Real(omega) * t)))
    position = 0.5 * track.length + 0.3                 # over a pad; the receiver there too
    run = SlabRun(track, slab, [position], duration=0.5, laws=[excited], static_deflection=delta0,
                  receiver_position=position)
    run.solve(2e-4)
    t = run.sensor("slab_displacement")[:, 0]
    q = ground_force_per_length(track, slab, run.sensor("slab_displacement")[:, 1],
                                run.sensor("slab_velocity")[:, 1], run.items.static_coordinates[
                                    2 * run.items.mesh.nodes + 2 * run.items.slab_mesh.node_at(position)])
    window = t > 0.5 - 8 / frequency
    basis = np.stack([np.ones(window.sum()), np.sin(omega * t[window]), np.cos(omega * t[window])], 1)
    coef = np.linalg.lstsq(basis, q[window], rcond=None)[0]
    measured = coef[1] + 1j * coef[2]
    # independent: contact force per roughness (wheel on the primary spring to fixed ground) times the
    # periodic solution's ground force per unit rail force
    response = slab_periodic_response(track, slab, [frequency], 0.0)
    alpha_w = 1.0 / (1.2e6 + 1j * omega * 4e3 - 907.0 * omega**2)
    contact = 1.0 / (response.rail_receptance[0, 0] + alpha_w + 1.0 / k_h)
    expected = contact * amplitude * response.ground_force_per_length[0, 0]
    # the finite 36 m model against the infinite track, the 2e-4 s step (125 per period, alpha 0.9:
    # ~0.1 % amplitude) and the 8-period fit: 2 % of the amplitude
    assert abs(abs(measured) / abs(expected) - 1.0) < 0.02
    # the one-third-octave spectrum of the steady part holds the line in its 40 Hz band
    spectrum = third_octave_spectrum(t[window], q[window], 1.0, "N/m", 25.0, 63.0)
    band = int(np.argmin(np.abs(spectrum.centre_Hz - 40.0)))
    assert spectrum.level_dB[band] == pytest.approx(20 * np.log10(abs(expected) / math.sqrt(2)), abs=0.5)


def test_a_load_rolling_over_the_slab_sends_the_quasi_static_ground_force_line():
    track, slab = ballasted(sleepers=60), concrete_slab()
    load, speed = 80e3, 27.8
    receiver = 0.5 * track.length + 0.3                 # over a pad
    start = receiver - 6.0
    constant = lambda u, t: esym.Real(load)
    run = SlabRun(track, slab, [start], duration=12.0 / speed, laws=[constant], static_deflection=0.0,
                  receiver_position=receiver, static_force=load, speed=speed, gravity=0.0)
    run.solve(2e-4)
    t = run.sensor("slab_displacement")[:, 0]
    q = ground_force_per_length(track, slab, run.sensor("slab_displacement")[:, 1], run.sensor("slab_velocity")[:, 1])
    # independent: the infinite periodic track's static line (0.01 Hz) of the force per metre under a pad
    # for a load at distance s; V = 28 m/s is 13 % of the slab's critical speed (4 k_b EI/m^2)^(1/4) =
    # 217 m/s: dynamic amplification ~2 %, plus the bearing's damper (c v) and the start from rest
    offsets = np.linspace(-6.0, 6.0, 49)
    line = np.array([slab_periodic_response(track, slab, [0.01], s, [0.0]).ground_force_per_length[0, 0].real
                     for s in offsets]) * load
    expected = np.interp(start + speed * t - receiver, offsets, line)
    settled = t > 0.05
    # measured: 2.1 % of the peak over the passage, the peak 0.9 % above the static line's
    assert np.max(np.abs(q[settled] - expected[settled])) < 0.04 * line.max()
    assert q.max() == pytest.approx(line.max(), rel=0.03)


def test_contact_force_per_roughness_is_the_series_of_rail_wheel_and_hertz_spring():
    # a rigid rail and no wheel inertia effect at high mass: F = k_H
    assert abs(contact_force_per_roughness(0.0, 100.0, 1e30, 1e9)) == pytest.approx(1e9, rel=1e-12)


def test_slab_length_must_be_whole_spacings_dividing_the_track():
    with pytest.raises(ValueError, match="whole number of sleeper spacings"):
        slab_mesh(ballasted(sleepers=20), concrete_slab(slab_length=1.0))
    with pytest.raises(ValueError, match="whole number of sleeper spacings"):
        slab_mesh(ballasted(sleepers=20), concrete_slab(slab_length=1.8))


class SlabRun(Run):
    """The discrete-support Run on a floating slab track (same wheels and solver settings)."""

    def __init__(self, track, slab, positions, duration, *, laws, static_deflection, receiver_position,
                 static_force=80e3 + 907.0 * 9.81, speed=0.0, gravity=9.81):
        self.slab = slab
        super().__init__(track, positions, speed, duration, laws=laws, static_force=static_force, gravity=gravity,
                         static_deflection=static_deflection, receiver_position=receiver_position)

    def add_track(self, mbs, track, **options):
        return add_floating_slab_track(mbs, track, self.slab, **options)
