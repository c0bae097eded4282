"""Floating slab track: parameters and an independent frequency-domain (periodic) solution.

The rail (of a :class:`~railexu.track.discrete.DiscreteTrack`: Euler or Timoshenko, its pads every
``sleeper_spacing``) sits on a continuous concrete slab beam (Euler-Bernoulli, bending stiffness
and mass per length) that rests on a resilient bearing (stiffness and loss per metre of slab) on
rigid ground: a floating slab track. The sleeper mass and ballast keys of the track are not used.
Everything is **per rail** (half the slab: half its bending stiffness, mass and bearing).

Pure numpy (no Exudyn). The Exudyn model is :mod:`railexu.model.floating_slab`; this module is
what it is checked against, by a different method:

* **Periodic solution** (:func:`slab_periodic_response`): the free infinite rail's Green's function
  ``G_r`` (:func:`railexu.track.discrete.free_beam_waves`) and the infinite slab-on-bearing beam's
  ``G_s(x) = sum_j i exp(i k_j |x|) / (4 EI_s k_j^3)`` over the two roots of
  ``EI_s k^4 + k_f - m_s omega^2 = 0`` with Im k > 0 (``k_f`` the bearing's dynamic stiffness per
  length), coupled by the pad forces ``P_n = k_p (w_r(x_n) - w_s(x_n))`` at the pads ``x_n = n d``:
  ``(I / k_p + A_r + A_s) P = G_r(x_n - x_F)`` (symmetric Toeplitz, Levinson), several hundred pads
  each side. No beam discretisation, no modes, no finite ends.
* **Force transmitted to the ground** per metre at x: ``q(x) = k_f w_s(x)``, N/m per N at the rail.
* **Ballasted reference** (:func:`ballasted_ground_force`): the ballast force under the sleeper at
  x, divided by the sleeper spacing (N/m per N), from the periodic ballasted track.
* **Insertion loss** (:func:`insertion_loss`): ``20 log10 |q_ballasted / q_slab|`` for the same
  excitation, a unit force at the rail or (with a wheel) a unit roughness under a free unsprung
  mass on a linear Hertz spring; :func:`band_insertion_loss` averages it in one-third-octave bands.
* **Mass-spring-mass resonance**: :func:`slab_resonance_frequency`,
  ``f0 = sqrt(k_bearing / m) / (2 pi)`` per metre, with the rail's mass included or not.

Damping as in :mod:`railexu.track.discrete`: a loss factor becomes a viscous damper equal to it at
a reference frequency (the time-domain model): the track's ``loss_reference_frequency`` for rail
and pads, the slab's (default: its resonance f0) for bearing and slab; or ``k (1 + i eta)`` with
``hysteretic=True``. The slab's own loss is stiffness-proportional damping.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from railexu.bands import band_centres, band_edges
from railexu.scenario.tracks import FloatingSlab  # noqa: F401 (the [track.slab] dataclass, kept importable here)
from railexu.track.discrete import DiscreteTrack, free_beam_waves, periodic_receptance

# as railexu.track.discrete: a tiny loss so that an undamped propagating wave decays (Im k > 0)
_LIMITING_ABSORPTION = 1e-9


def slab_resonance_frequency(slab: FloatingSlab, rail_mass_per_length: float = 0.0) -> float:
    """Mass-spring-mass resonance ``sqrt(k_bearing / (m_slab + m_rail)) / (2 pi)``, Hz.

    ``rail_mass_per_length = 0`` gives the textbook ``f0 = sqrt(k_bearing / m_slab) / (2 pi)``;
    with the rail's mass (kg/m) it is the bounce of rail and slab together on the bearing (stiff pads).
    """
    return math.sqrt(slab.bearing_stiffness / (slab.slab_mass_per_length + rail_mass_per_length)) / (2.0 * math.pi)


def _pad_stiffness(track: DiscreteTrack, omega, hysteretic: bool) -> np.ndarray:
    if hysteretic and track.pad_damping is None:
        return track.pad_stiffness * (1.0 + 1j * (track.pad_loss_factor or 0.0) * np.sign(omega))
    return track.pad_stiffness + 1j * omega * track.pad_viscous_damping


def slab_beam_waves(track: DiscreteTrack, slab: FloatingSlab, omega, *,
                    hysteretic: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """The infinite slab-on-bearing beam's Green's function as two outgoing waves.

    ``G_s(x) = sum_j a_j exp(i k_j |x|)``, displacement per unit force, m/N; ``k_j`` the roots of
    ``EI_s k^4 + k_f - m_s omega^2 = 0`` in the upper half plane, ``a_j = i / (4 EI_s k_j^3)``.

    Returns
    -------
    k, a : ndarray
        Shape ``shape(omega) + (2,)``.
    """
    omega = np.asarray(omega, dtype=float)
    loss = (1j * slab.slab_loss_factor) if hysteretic else (1j * omega * slab.slab_stiffness_damping(track))
    bending = slab.slab_bending_stiffness * (1.0 + loss + 1j * _LIMITING_ABSORPTION) * np.ones_like(omega)
    s = slab.bearing_dynamic_stiffness(track, omega, hysteretic=hysteretic) - slab.slab_mass_per_length * omega**2
    root = (-s / bending + 0j) ** 0.25
    candidates = root[..., None] * np.array([1.0, 1j, -1.0, -1j])
    # the two roots in the upper half plane (the four are +-k1, +-k2, 90 degrees apart)
    order = np.argsort(-candidates.imag, axis=-1)[..., :2]
    k = np.take_along_axis(candidates, order, axis=-1)
    a = 1j / (4.0 * bending[..., None] * k**3)
    return k, a


@dataclass(frozen=True)
class SlabResponse:
    """Response of the infinite floating slab track to a unit harmonic force on the rail.

    Attributes
    ----------
    frequency : ndarray
        Hz.
    rail_receptance : ndarray
        Rail displacement per unit force, m/N, in the force's direction, shape (frequency, positions).
    slab_receptance : ndarray
        Slab displacement at the same positions per unit force, m/N.
    ground_force_per_length : ndarray
        Force per metre the bearing puts into the ground at those positions, per unit force, 1/m.
    total_ground_force : ndarray
        The whole force into the ground (integral of the above over x), per unit force, 1, shape
        (frequency,): ``k_f sum_n P_n / (k_f - m_s omega^2)``, the slab Green's function integrating
        to ``1 / (k_f - m_s omega^2)``.
    """

    frequency: np.ndarray
    rail_receptance: np.ndarray
    slab_receptance: np.ndarray
    ground_force_per_length: np.ndarray
    total_ground_force: np.ndarray


def slab_periodic_response(track: DiscreteTrack, slab: FloatingSlab, frequency, force_position: float = 0.0,
                           response_position=None, *, hysteretic: bool = False,
                           supports: int = 400) -> SlabResponse:
    """Rail, slab and ground response of the infinite floating slab track (pads at x = n d).

    Parameters
    ----------
    track : DiscreteTrack
        The rail and its pads (``pad_*``, ``sleeper_spacing``; sleeper and ballast keys unused).
    slab : FloatingSlab
        The slab and bearing (``slab_length`` unused: the slab is continuous).
    frequency : array_like
        Hz, > 0.
    force_position : float
        m (0: over a pad, d/2: midspan).
    response_position : float or array_like, optional
        m (default: the force position).
    hysteretic : bool
        Textbook ``k (1 + i eta)`` losses instead of the time-domain viscous model.
    supports : int
        Pads on each side of x = 0.
    """
    from scipy.linalg import solve_toeplitz

    frequency = np.atleast_1d(np.asarray(frequency, dtype=float))
    x_f = float(force_position)
    resp = np.atleast_1d(np.asarray(x_f if response_position is None else response_position, dtype=float))
    omega = 2.0 * math.pi * frequency
    kr, ar = free_beam_waves(track, omega, hysteretic=hysteretic)
    ks, as_ = slab_beam_waves(track, slab, omega, hysteretic=hysteretic)
    kp = _pad_stiffness(track, omega, hysteretic)
    kf = slab.bearing_dynamic_stiffness(track, omega, hysteretic=hysteretic)
    d = track.sleeper_spacing
    xn = d * np.arange(-supports, supports + 1)
    lag = d * np.arange(2 * supports + 1)

    def wave(k, a, j, x):
        return np.sum(a[j] * np.exp(1j * k[j] * np.abs(x)[..., None]), axis=-1)

    rail = np.empty(frequency.shape + resp.shape, dtype=complex)
    slab_w = np.empty_like(rail)
    pad_total = np.empty(frequency.shape, dtype=complex)
    for j in range(len(frequency)):
        column = wave(kr, ar, j, lag) + wave(ks, as_, j, lag)
        column[0] += 1.0 / kp[j]
        pad_force = solve_toeplitz((column, column), wave(kr, ar, j, xn - x_f))
        rail[j] = wave(kr, ar, j, resp - x_f) - wave(kr, ar, j, resp[:, None] - xn) @ pad_force
        slab_w[j] = wave(ks, as_, j, resp[:, None] - xn) @ pad_force
        pad_total[j] = pad_force.sum()
    total = kf * pad_total / (kf - slab.slab_mass_per_length * omega**2)
    return SlabResponse(frequency=frequency, rail_receptance=rail, slab_receptance=slab_w,
                        ground_force_per_length=kf[:, None] * slab_w, total_ground_force=total)


def ballasted_ground_force(track: DiscreteTrack, frequency, force_position: float = 0.0,
                           sleeper_position: float = 0.0, *, hysteretic: bool = False) -> np.ndarray:
    """Ballast force under the sleeper at ``sleeper_position`` per unit rail force, per metre (1/m).

    The periodic ballasted track (:func:`railexu.track.discrete.periodic_receptance`): the rail
    displacement over the sleeper, the sleeper's displacement ``k_p w / (k_p + k_b - m_s omega^2)``,
    the ballast force ``k_b w_s``, divided by the sleeper spacing (smeared over its span).
    """
    frequency = np.atleast_1d(np.asarray(frequency, dtype=float))
    omega = 2.0 * math.pi * frequency
    w = periodic_receptance(track, frequency, force_position, [sleeper_position], hysteretic=hysteretic)[:, 0]

    def layer(k, loss, damping):
        if hysteretic and damping is None:
            return k * (1.0 + 1j * (loss or 0.0))
        return k + 1j * omega * track._viscous(k, loss, damping)

    kp = layer(track.pad_stiffness, track.pad_loss_factor, track.pad_damping)
    kb = layer(track.ballast_stiffness, track.ballast_loss_factor, track.ballast_damping)
    sleeper = kp * w / (kp + kb - track.sleeper_mass * omega**2)
    return kb * sleeper / track.sleeper_spacing


def contact_force_per_roughness(rail_receptance, frequency, unsprung_mass: float,
                                contact_stiffness: float) -> np.ndarray:
    """Contact force per unit roughness, N/m, of a free unsprung mass on a linear Hertz spring.

    ``F = 1 / (alpha_rail + alpha_wheel + 1/k_H)`` with ``alpha_wheel = -1/(M omega^2)``
    (displacement per force in the force's direction for rail and wheel alike).
    """
    omega = 2.0 * math.pi * np.asarray(frequency, dtype=float)
    return 1.0 / (np.asarray(rail_receptance) - 1.0 / (unsprung_mass * omega**2) + 1.0 / contact_stiffness)


def ballasted_total_ground_force(track: DiscreteTrack, frequency, *, hysteretic: bool = False,
                                 supports: int = 400) -> np.ndarray:
    """The whole force into the ground of the periodic ballasted track per unit rail force over a sleeper, 1.

    The sum of the ballast forces ``k_b / (k_b - m_s omega^2) R_n`` over the sleepers, R_n the
    pad force of sleeper n (``k_seat w_n``).
    """
    from railexu.track.discrete import seat_stiffness

    frequency = np.atleast_1d(np.asarray(frequency, dtype=float))
    omega = 2.0 * math.pi * frequency
    xn = track.sleeper_spacing * np.arange(-supports, supports + 1)
    w = periodic_receptance(track, frequency, 0.0, xn, hysteretic=hysteretic, supports=supports)
    reactions = seat_stiffness(track, omega, hysteretic=hysteretic) * w.sum(axis=1)
    if hysteretic and track.ballast_damping is None:
        kb = track.ballast_stiffness * (1.0 + 1j * (track.ballast_loss_factor or 0.0))
    else:
        kb = track.ballast_stiffness + 1j * omega * track.ballast_viscous_damping
    return kb / (kb - track.sleeper_mass * omega**2) * reactions


def insertion_loss(track: DiscreteTrack, slab: FloatingSlab, frequency, *, receiver_offset: float = 0.0,
                   unsprung_mass: float | None = None, contact_stiffness: float | None = None,
                   hysteretic: bool = False, total: bool = False) -> np.ndarray:
    """Insertion loss of the floating slab against the ballasted track, dB, per frequency.

    ``20 log10 |q_ballasted / q_slab|``, q the force per metre into the ground at ``receiver_offset``
    (m) from the excitation over a pad/sleeper (a whole number of spacings: under a sleeper), or with
    ``total`` the whole force into the ground (the classical definition: 0 dB at 0 Hz). The
    excitation is a unit force at the rail or, with ``unsprung_mass`` (kg) and
    ``contact_stiffness`` (N/m), a unit roughness under the wheel (each track its own contact force).
    """
    frequency = np.atleast_1d(np.asarray(frequency, dtype=float))
    response = slab_periodic_response(track, slab, frequency, 0.0, [0.0, receiver_offset], hysteretic=hysteretic)
    if total:
        q_slab = response.total_ground_force
        q_ballast = ballasted_total_ground_force(track, frequency, hysteretic=hysteretic)
    else:
        q_slab = response.ground_force_per_length[:, 1]
        q_ballast = ballasted_ground_force(track, frequency, 0.0, receiver_offset, hysteretic=hysteretic)
    if unsprung_mass is not None:
        q_slab = q_slab * contact_force_per_roughness(response.rail_receptance[:, 0], frequency,
                                                      unsprung_mass, contact_stiffness)
        ballasted = periodic_receptance(track, frequency, 0.0, hysteretic=hysteretic)
        q_ballast = q_ballast * contact_force_per_roughness(ballasted, frequency, unsprung_mass, contact_stiffness)
    return 20.0 * np.log10(np.abs(q_ballast) / np.abs(q_slab))


def band_insertion_loss(frequency, insertion_loss_dB, low_Hz: float, high_Hz: float,
                        ) -> tuple[np.ndarray, np.ndarray]:
    """One-third-octave insertion loss from a narrow-band one, dB (energy average in each band).

    Parameters
    ----------
    frequency : ndarray
        Frequencies, Hz, uniformly spaced on a log scale (e.g. ``numpy.geomspace``) so that every
        band holds samples.
    insertion_loss_dB : ndarray
        Narrow-band insertion loss at ``frequency``.
    low_Hz, high_Hz : float
        Range of band centres.

    Returns
    -------
    centres, loss : ndarray
        Exact band centres, Hz, and ``-10 log10(mean(10^(-IL/10)))`` over the samples in each band
        (the transmitted power ratio averaged, as a flat spectrum would be); NaN for an empty band.
    """
    frequency = np.asarray(frequency, dtype=float)
    ratio = 10.0 ** (-np.asarray(insertion_loss_dB, dtype=float) / 10.0)
    centres = band_centres(low_Hz, high_Hz)
    lower, upper = band_edges(centres)
    loss = np.full(centres.shape, np.nan)
    for i, (lo, hi) in enumerate(zip(lower, upper)):
        inside = (frequency >= lo) & (frequency < hi)
        if inside.any():
            loss[i] = -10.0 * np.log10(ratio[inside].mean())
    return centres, loss
