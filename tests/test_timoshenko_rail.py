"""The Timoshenko rail of the discrete Exudyn track (railexu.model.rail_elements), against closed-form
element matrices, the independent periodic-structure solution (railexu.track.discrete, wave based),
the free beam's static flexibility and the Euler rail it must become when shear is stiff."""
import dataclasses

import numpy as np
import pytest

from railexu.model.discrete_rail import rail_displacement
from railexu.model.discrete_track import StaticWheel, model_receptance, static_solution
from railexu.model.rail_elements import deflection_shapes, element_matrices, shear_parameter
from railexu.track.discrete import periodic_receptance, pinned_pinned_frequency, static_deflection
from tests.discrete_support import ballasted
from tests.test_discrete_track import built_track, db, peak

# a UIC60-like rail (recalled values): kappa = 0.393, G = 80.769 GPa, A = 76.70 cm^2, I = 3.037e-5 m^4,
# rho = 7860 kg/m^3
SHEAR = 0.393 * 80.769e9 * 76.70e-4          # kappa G A, N
ROTARY = 7860.0 * 3.037e-5                   # rho I, kg m


def timoshenko(**changes):
    values = dict(beam="timoshenko", rail_bending_stiffness=210e9 * 3.037e-5, rail_mass_per_length=60.2,
                  rail_shear_stiffness=SHEAR, rail_rotary_inertia=ROTARY)
    values.update(changes)
    return ballasted(**values)


def test_timoshenko_element_stiffness_is_the_textbook_closed_form():
    # Przemieniecki (1968) / Friedman & Kosmatka (1993): EI/((1+Phi) h^3) [[12, 6h, -12, 6h], ...]
    for h in (0.025, 0.1, 0.6):
        track = timoshenko()
        phi = 12.0 * track.rail_bending_stiffness / (SHEAR * h * h)
        k, _ = element_matrices(track, h)
        expected = track.rail_bending_stiffness / ((1 + phi) * h**3) * np.array(
            [[12, 6 * h, -12, 6 * h], [6 * h, (4 + phi) * h * h, -6 * h, (2 - phi) * h * h],
             [-12, -6 * h, 12, -6 * h], [6 * h, (2 - phi) * h * h, -6 * h, (4 + phi) * h * h]])
        assert np.max(np.abs(k - expected)) < 1e-10 * np.max(np.abs(expected)), h


def test_euler_element_matrices_are_the_hermite_consistent_matrices():
    track, h = ballasted(), 0.1
    ei, m = track.rail_bending_stiffness, track.rail_mass_per_length
    k, mass = element_matrices(track, h)
    k_ref = ei / h**3 * np.array([[12, 6 * h, -12, 6 * h], [6 * h, 4 * h * h, -6 * h, 2 * h * h],
                                  [-12, -6 * h, 12, -6 * h], [6 * h, 2 * h * h, -6 * h, 4 * h * h]])
    m_ref = m * h / 420.0 * np.array([[156, 22 * h, 54, -13 * h], [22 * h, 4 * h * h, 13 * h, -3 * h * h],
                                      [54, 13 * h, 156, -22 * h], [-13 * h, -3 * h * h, -22 * h, 4 * h * h]])
    assert np.max(np.abs(k - k_ref)) < 1e-10 * np.max(np.abs(k_ref))
    assert np.max(np.abs(mass - m_ref)) < 1e-12 * np.max(np.abs(m_ref))


def test_timoshenko_element_carries_the_rail_mass_and_the_rotary_inertia():
    track, h = timoshenko(), 0.1
    _, mass = element_matrices(track, h)
    translation = np.array([1.0, 0.0, 1.0, 0.0])
    assert translation @ mass @ translation == pytest.approx(60.2 * h, rel=1e-12)
    # a rigid rotation by 1 rad about the element centre: w = x - h/2, theta = 1 -> m h^3/12 + rho I h
    rotation = np.array([-h / 2, 1.0, h / 2, 1.0])
    assert rotation @ mass @ rotation == pytest.approx(60.2 * h**3 / 12 + ROTARY * h, rel=1e-12)


def test_deflection_shapes_reproduce_a_rigid_motion_and_the_nodal_values():
    h, phi = 0.1, 25.0
    xi = np.linspace(0.0, 1.0, 11)
    n = deflection_shapes(xi, h, phi)
    assert np.allclose(n[0] + n[2], 1.0, atol=1e-14)                    # translation
    assert np.allclose(-h / 2 * n[0] + n[1] + h / 2 * n[2] + n[3], h * xi - h / 2, atol=1e-14)   # rotation
    assert np.allclose(n[:, 0], [1, 0, 0, 0]) and np.allclose(n[:, -1], [0, 0, 1, 0])


@pytest.fixture(scope="module")
def built_timoshenko():
    # 12 elements per span: the Timoshenko element converges like h^2 in frequency (6 per span: 0.76 dB
    # off at 3 kHz, 0.2 dB to 2 kHz; 12: 0.2 dB at 3 kHz, measured), the Euler one much faster
    track = timoshenko(sleepers=120, elements_per_span=12)
    return track, built_track(track)


def test_timoshenko_model_receptance_matches_the_periodic_solution_over_a_sleeper_and_at_midspan(built_timoshenko):
    track, (_sc, mbs, items) = built_timoshenko
    frequency = np.geomspace(20.0, 3000.0, 60)
    mid = items.receiver_position
    sleeper = mid + 0.5 * track.sleeper_spacing
    model = np.concatenate([model_receptance(mbs, items, frequency, sleeper, [sleeper]),
                            model_receptance(mbs, items, frequency, mid, [mid])], axis=1)
    periodic = np.stack([periodic_receptance(track, frequency, 0.0),
                         periodic_receptance(track, frequency, 0.5 * track.sleeper_spacing)], axis=1)
    # same track and damping model; what differs is the discretisation (12 elements per span), the
    # finite length (free ends 36 m away) and the periodic solution's truncation
    assert np.max(np.abs(db(model, periodic))) < 0.5
    assert np.max(np.abs(db(model, periodic))) < 0.25     # what it is in fact (0.20 dB at 3 kHz measured)


def test_timoshenko_pinned_pinned_peak_is_where_the_periodic_solution_has_it(built_timoshenko):
    track, (_sc, mbs, items) = built_timoshenko
    frequency = np.arange(950.0, 1250.0, 3.0)
    mid = items.receiver_position
    model = np.abs(model_receptance(mbs, items, frequency, mid, [mid])[:, 0])
    periodic = np.abs(periodic_receptance(track, frequency, 0.5 * track.sleeper_spacing))
    f_model, f_periodic = peak(frequency, model), peak(frequency, periodic)
    assert abs(f_model / f_periodic - 1.0) < 0.01
    # shear and rotary inertia lower the pinned-pinned frequency by a quarter against the Euler rail,
    # and the peak sits near the free Timoshenko rail's 2d wave (the pads shift it a few per cent up)
    assert abs(f_periodic / pinned_pinned_frequency(track) - 1.0) < 0.1
    euler = dataclasses.replace(track, beam="euler")
    assert pinned_pinned_frequency(track) < 0.8 * pinned_pinned_frequency(euler)


def test_timoshenko_static_line_is_the_free_beam_flexibility_with_shear():
    # the interdependent element is exact in statics under nodal loads (no shear locking at Phi = 32)
    track = timoshenko(sleepers=60)
    assert shear_parameter(track, 0.1) > 30.0
    loads = [StaticWheel(15.1, 80e3), StaticWheel(17.6, 80e3)]
    q = static_solution(track, loads, gravity=0.0)
    x = np.linspace(10.0, 25.0, 61)
    own = -rail_displacement(track, q, x)
    independent = static_deflection(track, [w.position for w in loads], [w.static_force for w in loads], x)
    assert np.max(np.abs(own - independent)) < 1e-9 * np.max(np.abs(independent))
    euler = static_deflection(dataclasses.replace(track, beam="euler"), [15.1, 17.6], [80e3, 80e3], x)
    assert np.max(np.abs(independent - euler)) > 1e-3 * np.max(np.abs(euler))     # shear shows


def test_timoshenko_rail_becomes_the_euler_rail_as_shear_stiffness_grows():
    frequency = np.geomspace(20.0, 3000.0, 25)
    euler = ballasted(sleepers=60, rail_bending_stiffness=210e9 * 3.037e-5, rail_mass_per_length=60.2)
    _, mbs_e, items_e = built_track(euler)
    x = items_e.receiver_position
    reference = model_receptance(mbs_e, items_e, frequency, x, [x])[:, 0]
    errors = []
    for factor in (1.0, 1e2, 1e4):
        stiff = timoshenko(sleepers=60, rail_shear_stiffness=SHEAR * factor, rail_rotary_inertia=ROTARY / factor)
        _, mbs_t, items_t = built_track(stiff)
        errors.append(np.max(np.abs(db(model_receptance(mbs_t, items_t, frequency, x, [x])[:, 0], reference))))
    # the difference falls like 1/factor (Phi and rho I/m scale with it): measured 9.4 dB at the real
    # shear stiffness, 0.12 dB at 100 times it, 0.0012 dB at 1e4 times it
    assert errors[0] > 3.0
    assert errors[1] < 0.2 and errors[2] < 0.002
    assert errors[2] < 0.02 * errors[1]


def test_a_load_inside_a_timoshenko_element_gives_the_exact_nodal_deflections():
    # the element's deflection shapes are exact homogeneous solutions, so the work-equivalent load
    # vector of a force inside an element gives the exact nodal deflections (Tong 1969)
    track = timoshenko(sleepers=60)
    q = static_solution(track, [StaticWheel(15.137, 80e3)], gravity=0.0)
    nodes = np.arange(140, 165) * 0.1
    own = -rail_displacement(track, q, nodes)
    independent = static_deflection(track, [15.137], [80e3], nodes)
    assert np.max(np.abs(own - independent)) < 1e-9 * np.max(np.abs(independent))


def test_the_moving_contact_loads_a_timoshenko_rail_through_the_same_shape_functions():
    import exudyn as exu

    from tests.discrete_support import Run

    track = timoshenko(sleepers=40)
    run = Run(track, [12.037], speed=10.0, duration=1e-3, laws=[lambda u, t: exu.symbolic.Real(1.0)],
              static_force=1.0, gravity=0.0, static_deflection=0.0)
    hub = run.items.contact_points[0].hub
    q = np.zeros(hub.size)
    f = hub.force(run.mbs, 0.0, hub.item, q, q)
    mesh = run.items.mesh
    e = int(12.037 / mesh.element_length)
    rail_part = -np.array([f[hub.local[e]], f[hub.local[e] + 1], f[hub.local[e + 1]], f[hub.local[e + 1] + 1]])
    xi = 12.037 / mesh.element_length - e
    assert mesh.shear_parameter > 30.0
    assert np.allclose(rail_part, deflection_shapes(xi, mesh.element_length, mesh.shear_parameter), atol=1e-12)
    dofs, shape = hub._geometry(0.0)
    assert np.allclose(shape[0], rail_part, atol=1e-12)


def test_the_wheel_histories_record_the_force_a_timoshenko_rail_is_loaded_with():
    # what railexu runs store (ContactHub.add_wheel_sensor) must be the force applied to the rail and
    # the wheel: the approach through the Timoshenko element's own deflection shapes, not the Euler
    # rail's Hermite cubics (with Phi > 30 the two differ by some 1 % of the force inside an element)
    from tests.discrete_support import Run

    track = timoshenko(sleepers=40)
    run = Run(track, [12.037], speed=10.0, duration=2e-3)
    hub = run.items.contact_points[0].hub
    histories = hub.add_wheel_sensor(run.mbs, run.items.sleeper_nodes, track.sleeper_spacing)
    run.mbs.Assemble()
    run.solve(1e-4)
    recorded = run.mbs.GetSensorStoredData(histories)[:, 1]          # column 1: wheel 0's contact force, N
    per_point = run.sensor("contact_force", wheel=0)[:, 1]           # the contact point's own sensor
    assert run.items.mesh.shear_parameter > 30.0
    np.testing.assert_allclose(recorded, per_point, rtol=1e-12)
    # and the force the hub applies at the final state (its generalized force on the wheel's coordinate)
    ltg = hub.global_indices(run.mbs)
    q = run.mbs.systemData.GetODE2Coordinates()[ltg]
    applied = hub.force(run.mbs, run.duration, hub.item, q, np.zeros_like(q))[hub._fast[0][2]]
    assert recorded[-1] == pytest.approx(applied, rel=1e-12)
