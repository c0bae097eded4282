"""A rail on discrete supports: parameters and an independent frequency-domain (periodic) solution.

Pure numpy (no Exudyn). The track's parameters are the scenario dataclass
:class:`railexu.scenario.DiscreteTrack` (re-exported here). The Exudyn model is
:mod:`railexu.model.discrete_track`; this module is what it is checked against, by a different method:

* **Receptance of the infinite periodic track** (:func:`periodic_receptance`): the free infinite
  beam's Green's function ``G(x)`` (Euler-Bernoulli or Timoshenko, two outgoing waves, in closed
  form) plus the reactions ``R_n = -k_s w_n`` of the supports at the sleepers ``x_n = n d`` (``k_s``
  the dynamic stiffness of pad, sleeper mass and ballast in series), for several hundred sleepers
  each side of the force: a Toeplitz solve per frequency. No beam discretisation, no modes, no
  finite-length ends (the free rail beyond the last support radiates).
* **Pinned-pinned frequency** (:func:`pinned_pinned_frequency`): the bending wave of wavelength
  ``2 d`` (nodes at the sleepers) of the free rail, Euler or Timoshenko.
* **Static deflection line** (:func:`static_deflection`) of the *finite* track (``sleepers``
  supports, free ends) under point loads: the free beam's static flexibility ``|x|^3/(12 EI) -
  |x|/(2 kappa G A)``, rigid-body motion and the support springs, one dense solve.

Sign and time conventions as :mod:`railexu.track.receptance`: ``exp(i omega t)``, the receptance is
the displacement in the direction of the force, m/N.

Damping (time-domain model)
---------------------------
A hysteretic loss factor has no exact time-domain form. The time-domain model (and therefore the
comparison) turns every loss factor into a viscous damper equal to it at
``loss_reference_frequency`` f_r (a ``[track]`` key, default 500 Hz): ``c = eta k / (2 pi f_r)``
for pad and ballast (per seat), and a stiffness-proportional rail damping ``beta = eta_rail / (2 pi f_r)`` (the bending stiffness
becomes ``EI (1 + i omega beta)``, the shear stiffness ``kappa G A (1 + i omega beta)``). Given
``pad_damping``/``ballast_damping`` are used as they are. :func:`periodic_receptance` uses this
model by default; ``hysteretic=True`` gives the textbook ``k (1 + i eta)`` instead.
"""
from __future__ import annotations

import math

import numpy as np

from railexu.scenario import DiscreteTrack

__all__ = ["DiscreteTrack", "free_beam_waves", "periodic_receptance", "pinned_pinned_frequency", "seat_stiffness",
           "static_deflection"]

# Tiny dissipation given to an undamped free beam so that its propagating wave has Im k > 0
# (limiting absorption); it changes no value that matters.
_LIMITING_ABSORPTION = 1e-9


def seat_stiffness(track: DiscreteTrack, omega: np.ndarray, *, hysteretic: bool = False) -> np.ndarray:
    """Dynamic stiffness of one support seen by the rail: pad in series with sleeper on ballast, N/m.

    Parameters
    ----------
    track : DiscreteTrack
        The track.
    omega : ndarray
        Circular frequency, rad/s.
    hysteretic : bool
        True: k (1 + i eta) for layers given by a loss factor; False: the time-domain model.
    """
    omega = np.asarray(omega, dtype=float)

    def layer(k, loss, damping):
        if hysteretic and damping is None:
            return k * (1.0 + 1j * (loss or 0.0) * np.sign(omega))
        return k + 1j * omega * track._viscous(k, loss, damping)

    kp = layer(track.pad_stiffness, track.pad_loss_factor, track.pad_damping)
    lower = layer(track.ballast_stiffness, track.ballast_loss_factor, track.ballast_damping) \
        - track.sleeper_mass * omega**2
    return kp * lower / (kp + lower)


def free_beam_waves(track: DiscreteTrack, omega: np.ndarray, *,
                    hysteretic: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """The free infinite rail's Green's function as two outgoing waves.

    ``G(x) = sum_j a_j exp(i k_j |x|)``, the displacement per unit harmonic force at distance x.

    Parameters
    ----------
    track : DiscreteTrack
        The rail (support keys unused).
    omega : ndarray
        Circular frequency > 0, rad/s.
    hysteretic : bool
        Rail loss as EI (1 + i eta) instead of the stiffness-proportional damper.

    Returns
    -------
    k, a : ndarray
        Wavenumbers (rad/m, Im > 0) and amplitudes (m/N), shape ``shape(omega) + (2,)``.
    """
    omega = np.asarray(omega, dtype=float)
    factor = (1.0 + 1j * track.rail_loss_factor) if hysteretic \
        else (1.0 + 1j * omega * track.rail_stiffness_damping)
    factor = factor + 1j * _LIMITING_ABSORPTION
    bending = track.rail_bending_stiffness * factor * np.ones_like(omega)
    w2 = omega**2
    dyn = -track.rail_mass_per_length * w2
    if track.beam == "timoshenko":
        if track.rail_shear_stiffness is None or track.rail_rotary_inertia is None:
            raise ValueError("a Timoshenko rail needs rail_shear_stiffness and rail_rotary_inertia")
        flex = 1.0 / (track.rail_shear_stiffness * factor)
        rot = track.rail_rotary_inertia * w2
    elif track.beam == "euler":
        flex = np.zeros_like(bending)
        rot = np.zeros_like(w2)
    else:
        raise ValueError(f"beam must be 'euler' or 'timoshenko', not {track.beam!r}")
    # D z^2 + b z + c = 0 in z = k^2 (the dispersion relation of w ~ exp(i k x)), N(z) = n1 z + n0
    a2 = bending
    b = dyn * bending * flex - rot
    c = dyn * (1.0 - rot * flex)
    n1, n0 = bending * flex, 1.0 - rot * flex
    disc = np.sqrt(b * b - 4.0 * a2 * c)
    z = np.stack([(-b + disc) / (2.0 * a2), (-b - disc) / (2.0 * a2)], axis=-1)
    k = np.sqrt(z)
    k = np.where(k.imag >= 0.0, k, -k)
    # residue of exp(i kappa x) N / P over the upper half plane: i N(z) / (2 k (2 D z + b))
    amp = 1j * (n1[..., None] * z + n0[..., None]) / (2.0 * k * (2.0 * a2[..., None] * z + b[..., None]))
    return k, amp


def periodic_receptance(track: DiscreteTrack, frequency: np.ndarray, force_position: float = 0.0,
                        response_position: float | np.ndarray | None = None, *, hysteretic: bool = False,
                        supports: int = 400) -> np.ndarray:
    """Receptance of the infinite periodically supported rail (supports at x = n d).

    The free infinite rail carries ``2 supports + 1`` supports at ``x_n = n d``, ``|n| <= supports``;
    their reactions ``R_n = -k_s w_n`` solve the symmetric Toeplitz system
    ``w_n + k_s sum_m G((n - m) d) w_m = G(x_n - x_F)`` (Levinson), and
    ``alpha(x) = G(x - x_F) - k_s sum_n G(x - x_n) w_n``. Beyond the last support the free rail
    radiates: the truncation does not reflect, and it converges as fast as the waves decay along
    the supported rail (check by doubling ``supports``).

    Parameters
    ----------
    track : DiscreteTrack
        The track (``sleepers`` unused).
    frequency : array_like
        Frequency > 0, Hz.
    force_position : float
        Force position, m (0: over a sleeper, d/2: midspan).
    response_position : float or array_like, optional
        Response positions, m (default: the force position, i.e. the point receptance).
    hysteretic : bool
        Textbook hysteretic losses instead of the time-domain viscous model.
    supports : int
        Supports on each side of x = 0.

    Returns
    -------
    ndarray
        Complex receptance, m/N, in the direction of the force, shape
        ``shape(frequency) + shape(response_position)``.
    """
    from scipy.linalg import solve_toeplitz

    frequency = np.atleast_1d(np.asarray(frequency, dtype=float))
    x_f = float(force_position)
    resp = np.asarray(x_f if response_position is None else response_position, dtype=float)
    omega = 2.0 * math.pi * frequency
    k, a = free_beam_waves(track, omega, hysteretic=hysteretic)
    ks = seat_stiffness(track, omega, hysteretic=hysteretic)
    xn = track.sleeper_spacing * np.arange(-supports, supports + 1)
    lag = track.sleeper_spacing * np.arange(2 * supports + 1)

    def green(j, x):
        return np.sum(a[j] * np.exp(1j * k[j] * np.abs(x)[..., None]), axis=-1)

    out = np.empty(frequency.shape + resp.shape, dtype=complex)
    for j in range(len(frequency)):
        column = ks[j] * green(j, lag)
        column[0] += 1.0
        w = solve_toeplitz((column, column), green(j, xn - x_f))
        out[j] = green(j, resp - x_f) - ks[j] * (green(j, resp[..., None] - xn) @ w)
    return out


def pinned_pinned_frequency(track: DiscreteTrack) -> float:
    """Frequency of the free rail's bending wave with wavelength 2d (nodes at the sleepers), Hz.

    Euler: ``(pi/d)^2 sqrt(EI/m) / (2 pi)``. Timoshenko: the lower root of
    ``(m R / S) w^4 - (m + k^2 (R + m EI / S)) w^2 + EI k^4 = 0`` at ``k = pi/d``.
    """
    k = math.pi / track.sleeper_spacing
    ei, m = track.rail_bending_stiffness, track.rail_mass_per_length
    if track.beam == "euler":
        return k * k * math.sqrt(ei / m) / (2.0 * math.pi)
    s, r = track.rail_shear_stiffness, track.rail_rotary_inertia
    a = m * r / s
    b = m + k * k * (r + m * ei / s)
    c = ei * k**4
    w2 = (b - math.sqrt(b * b - 4.0 * a * c)) / (2.0 * a)
    return math.sqrt(w2) / (2.0 * math.pi)


def static_deflection(track: DiscreteTrack, load_positions, loads, positions) -> np.ndarray:
    """Static rail deflection of the finite track (free ends) under point loads, m (downward positive).

    Parameters
    ----------
    track : DiscreteTrack
        The track; its ``sleepers`` supports sit at ``track.sleeper_positions()``, each the static
        spring pad + ballast in series.
    load_positions : array_like
        Load positions, m.
    loads : array_like
        Loads, N, downward positive.
    positions : array_like
        Where the deflection is wanted, m.

    Returns
    -------
    ndarray
        Downward deflection at ``positions``, m.
    """
    xs = track.sleeper_positions()
    xp = np.atleast_1d(np.asarray(load_positions, dtype=float))
    p = np.atleast_1d(np.asarray(loads, dtype=float))
    x = np.asarray(positions, dtype=float)
    ei = track.rail_bending_stiffness
    shear = 0.0 if track.beam == "euler" else 1.0 / track.rail_shear_stiffness

    def flex(u):
        u = np.abs(u)
        return u**3 / (12.0 * ei) - 0.5 * shear * u

    n = len(xs)
    k = track.static_seat_stiffness
    # unknowns: support forces R_n (on the rail, in the load direction), rigid a, b
    a_mat = np.zeros((n + 2, n + 2))
    rhs = np.zeros(n + 2)
    a_mat[:n, :n] = flex(xs[:, None] - xs[None, :]) + np.eye(n) / k
    a_mat[:n, n] = 1.0
    a_mat[:n, n + 1] = xs
    rhs[:n] = -flex(xs[:, None] - xp[None, :]) @ p
    a_mat[n, :n] = 1.0
    rhs[n] = -p.sum()
    a_mat[n + 1, :n] = xs
    rhs[n + 1] = -(p * xp).sum()
    sol = np.linalg.solve(a_mat, rhs)
    reactions, rigid_a, rigid_b = sol[:n], sol[n], sol[n + 1]
    return (rigid_a + rigid_b * x + flex(x[..., None] - xs) @ reactions + flex(x[..., None] - xp) @ p)
