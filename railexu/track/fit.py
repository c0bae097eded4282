"""The 2-DOF track fitted to the continuous track's point receptance.

The wheel runs on a two-degree-of-freedom track: a rail modal mass ``m_r`` on the pad
(``k_1``, ``c_1``) on a sleeper modal mass ``m_s`` on the ballast (``k_2``, ``c_2``) to ground. Its
point receptance -- rail displacement per unit contact force on the rail mass; the wheel, its
suspension and the Hertz spring are *not* part of it -- is::

    alpha_2(omega) = (K1 + K2 - m_s omega^2) / [(K1 - m_r omega^2)(K1 + K2 - m_s omega^2) - K1^2],
    K1 = k_1 + i omega c_1,  K2 = k_2 + i omega c_2.

Method (:func:`fit_two_dof`)
----------------------------
The continuous point receptance ``alpha_c(f)`` (:mod:`railexu.track.receptance`) of a ballasted
track has two resonances: the track mass bouncing on the ballast (``f_1``, ~50-150 Hz, heavily
damped) and the rail bouncing on the pads (``f_2``, ~300-800 Hz), with an anti-resonance ``f_a``
between them. The six parameters are chosen so that the 2-DOF

1. has **the same static receptance** (``1/k_1 + 1/k_2 = alpha_c(0)``, exact by construction: the
   unknowns are ``m_r, m_s, c_1, c_2`` and the ratio ``k_1/k_2``);
2. has **its receptance peaks at the two peak frequencies** ``f_1``, ``f_2`` of ``|alpha_c|``
   (``d|alpha_2|/df = 0`` there, equality constraints);
3. has **the peak height of the pad resonance**: ``|alpha_2(f_2)| = |alpha_c(f_2)|``
   (equality constraint; this fixes mainly ``c_1``);
4. and, with the two degrees of freedom left (mainly ``c_2`` and the mass split), comes closest to
   ``alpha_c`` over the fit band (default 20-2000 Hz, log-spaced): least squares on the complex
   logarithm ``ln(alpha_2/alpha_c)`` -- magnitude in nepers and phase in radians, equally weighted.

Damping is thus matched by peak height at the pad resonance; at the ballast resonance the height
cannot be matched together with the static receptance, because the continuous model's
hysteretic losses (constant loss factor above a few hertz) lower ``|alpha_c|`` at low frequency
below its elastic static value while a viscous 2-DOF cannot dip below it -- there ``c_2`` comes
from the band fit, and the peak-height error is reported. The start values are the undamped
2-DOF that has ``alpha_c(0)``, natural frequencies ``f_1``, ``f_2`` and anti-resonance ``f_a``
(closed form), with ``c_1 = eta_pad(f_2) k_1 / omega_2`` and ``c_2 = eta_ballast(f_1) k_2 / omega_1``.
The constrained problem is solved with SLSQP, each log-parameter bounded within a factor 1e3 of
its start (unbounded trial steps overflowed). Lightly damped layers (loss factors ~0.02) make the
objective creep down by less than SLSQP's ``ftol`` for hundreds of iterations with the constraints
already met: a fit that meets the constraints at the iteration limit is accepted (continuing it
changes nothing measurable). Where no feasible point is reached from the start,
the start with both dampings scaled by 1/3 and by 3 is tried; a track that none reaches is a
:class:`~railexu.errors.ScenarioError` naming its loss keys and what to change.

The report (:class:`TwoDofFit`) gives the fitted :class:`~railexu.scenario.TwoDofTrack`, its
undamped natural frequencies and modal masses (mode shapes normalised to 1 at the rail), the
continuous peaks and the 2-DOF's own peaks, and the fit error over the band: RMS and maximum
magnitude difference in dB and RMS phase difference in degrees. Above the pad resonance the
2-DOF falls off like ``f^-2`` while the infinite beam falls off like ``f^-1.5``; that slope
difference sets the maximum error, at the top of the band.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
from scipy.optimize import minimize, minimize_scalar

from railexu.defaults import defaults
from railexu.errors import ScenarioError
from railexu.scenario import ContinuousTrack, TwoDofTrack
from railexu.track.receptance import layer_stiffness, receptance, static_receptance, transition

# Relative tolerance on the equality constraints (peak positions, pad peak height) after SLSQP.
_CONSTRAINT_TOLERANCE = 1e-6
# Bounds of the log-parameters around their start values, ln(1e3).
_BOUND = float(np.log(1e3))


def _starts(q0: np.ndarray):
    """The closed-form start, then the same with both dampings scaled by 1/3 and by 3: a sharp
    (lightly damped) layer next to a heavily damped one can leave SLSQP without a feasible step
    from the first."""
    yield q0
    for factor in (1.0 / 3.0, 3.0):
        q = q0.copy()
        q[2:4] += np.log(factor)
        yield q


def two_dof_receptance(track: TwoDofTrack, frequency: np.ndarray | float) -> np.ndarray:
    """Point receptance of the 2-DOF track: rail displacement per unit contact force, m/N.

    The force acts on the rail mass; the wheel (unsprung mass, suspension, Hertz contact) is not
    included -- this is the track alone, as the wheel sees it through the contact.

    Parameters
    ----------
    track : TwoDofTrack
        Rail mass on pad on sleeper mass on ballast.
    frequency : array_like
        Frequency, Hz.

    Returns
    -------
    ndarray
        Complex receptance (``exp(i omega t)``, displacement in the force direction), m/N.
    """
    w = 2.0 * np.pi * np.asarray(frequency, dtype=float)
    k1 = track.pad_stiffness + 1j * w * track.pad_damping
    k2 = track.ballast_stiffness + 1j * w * track.ballast_damping
    lower = k1 + k2 - track.sleeper_mass * w**2
    return lower / ((k1 - track.rail_mass * w**2) * lower - k1**2)


def _log_slope(track: TwoDofTrack, frequency: float) -> float:
    """d ln|alpha_2| / d ln f at ``frequency`` (analytic): zero at a peak."""
    w = 2.0 * np.pi * frequency
    k1 = track.pad_stiffness + 1j * w * track.pad_damping
    k2 = track.ballast_stiffness + 1j * w * track.ballast_damping
    lower = k1 + k2 - track.sleeper_mass * w**2
    d_lower = 1j * (track.pad_damping + track.ballast_damping) - 2.0 * track.sleeper_mass * w
    upper = k1 - track.rail_mass * w**2
    d_upper = 1j * track.pad_damping - 2.0 * track.rail_mass * w
    det = upper * lower - k1**2
    d_det = d_upper * lower + upper * d_lower - 2.0 * k1 * 1j * track.pad_damping
    return float((d_lower / lower - d_det / det).real * w)


def two_dof_modes(track: TwoDofTrack) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Undamped modes of the 2-DOF track.

    Returns
    -------
    frequencies : ndarray
        Natural frequencies, Hz, ascending.
    modal_masses : ndarray
        phi^T M phi with the mode shape phi normalised to 1 at the rail, kg; the point receptance
        is sum_i 1 / (modal_mass_i (omega_i^2 - omega^2)) without damping.
    shapes : ndarray
        Sleeper amplitude per unit rail amplitude of each mode, 1.
    """
    k1, k2 = track.pad_stiffness, track.ballast_stiffness
    m_r, m_s = track.rail_mass, track.sleeper_mass
    stiffness = np.array([[k1, -k1], [-k1, k1 + k2]])
    mass = np.diag([m_r, m_s])
    lam, vec = np.linalg.eig(np.linalg.solve(mass, stiffness))
    order = np.argsort(lam.real)
    lam, vec = lam.real[order], vec.real[:, order]
    shapes = vec[1] / vec[0]
    modal_masses = m_r + m_s * shapes**2
    return np.sqrt(lam) / (2.0 * np.pi), modal_masses, shapes


def receptance_extrema(track: ContinuousTrack, band: tuple[float, float], *, points: int = 4000,
                       transition_frequency: float | None = None) -> tuple[np.ndarray, float | None]:
    """The resonance peaks of the continuous point receptance and the anti-resonance between them.

    Parameters
    ----------
    track : ContinuousTrack
        The continuous track.
    band : (float, float)
        Frequency band searched, Hz.
    points : int
        Log-spaced search points before refinement.
    transition_frequency : float or None
        Transition of the hysteretic losses, Hz; None: ``track.loss_transition_frequency``.

    Returns
    -------
    peaks : ndarray
        [f_1, f_2], Hz: the two most prominent local maxima of |alpha_c|, ascending; only one if
        the band holds one (an overdamped ballast resonance, or pads so soft that both merge).
    anti_resonance : float or None
        f_a, Hz: the minimum of |alpha_c| between two peaks (None with one peak).

    Raises
    ------
    ValueError
        If the band holds no peak.
    """
    from scipy.signal import find_peaks  # here, not at the top: scipy.signal takes 0.7 s to import

    f = np.geomspace(band[0], band[1], points)
    level = np.log(np.abs(receptance(track, f, transition_frequency=transition_frequency)))
    index, props = find_peaks(level, prominence=0.0)
    if index.size == 0:
        raise ValueError(f"the point receptance has no peak in {band[0]:g}-{band[1]:g} Hz; "
                         "a 2-DOF cannot be fitted to it")
    index = np.sort(index[np.argsort(props["prominences"])[-2:]])

    def refine(i: int, sign: float) -> float:
        lo, hi = np.log(f[max(i - 1, 0)]), np.log(f[min(i + 1, f.size - 1)])
        res = minimize_scalar(lambda lf: -sign * np.log(np.abs(receptance(
            track, np.exp(lf), transition_frequency=transition_frequency))),
            bounds=(lo, hi), method="bounded", options={"xatol": 1e-10})
        return float(np.exp(res.x))

    peaks = np.array([refine(i, 1.0) for i in index])
    if index.size == 1:
        return peaks, None
    trough = index[0] + int(np.argmin(level[index[0]:index[1] + 1]))
    return peaks, refine(trough, -1.0)


def _loss(stiffness: float, loss: float | None, damping: float | None, spacing: float, omega: float,
          transition_frequency: float) -> float:
    """Loss factor of a support layer at ``omega`` (from its loss factor or viscous damping)."""
    k = layer_stiffness(stiffness / spacing, omega, loss=loss,
                        damping=None if damping is None else damping / spacing,
                        transition_frequency=transition_frequency)
    return max(float(k.imag / k.real), 1e-3)


def _start(track: ContinuousTrack, peaks: np.ndarray, anti: float | None, static: float,
           transition_frequency: float) -> np.ndarray:
    """Start values ln(m_r, m_s, c_1, c_2, k_1/k_2) of the fit.

    Two peaks: the undamped 2-DOF with natural frequencies ``peaks``, anti-resonance ``anti`` and
    the static receptance (closed form of the 2x2 eigenproblem). One peak: the per-length support
    and masses times the length that gives the static receptance. Damping from the layers' loss
    factors at the resonances: c = eta k / omega.
    """
    d = track.sleeper_spacing
    if anti is not None:
        w1, w2 = 2.0 * np.pi * peaks
        wa = 2.0 * np.pi * anti
        m_r = wa**2 / (static * w1**2 * w2**2)
        k1 = m_r * (w1**2 + w2**2 - wa**2)
        m_s = k1 / (wa**2 - m_r * w1**2 * w2**2 / k1)
        k2 = m_s * wa**2 - k1
    else:
        length = d * (1.0 / track.pad_stiffness + 1.0 / track.ballast_stiffness) / static
        k1, k2 = track.pad_stiffness * length / d, track.ballast_stiffness * length / d
        m_r, m_s = track.rail_mass_per_length * length, track.sleeper_mass * length / d
        w1 = w2 = 2.0 * np.pi * peaks[0]
    c1 = _loss(track.pad_stiffness, track.pad_loss_factor, track.pad_damping, d, w2,
               transition_frequency) * k1 / w2
    c2 = _loss(track.ballast_stiffness, track.ballast_loss_factor, track.ballast_damping, d, w1,
               transition_frequency) * k2 / w1
    return np.log([m_r, m_s, c1, c2, k1 / k2])


@dataclass
class TwoDofFit:
    """The fitted 2-DOF track and how well it reproduces the continuous track.

    Attributes
    ----------
    track : TwoDofTrack
        The fitted 2-DOF track.
    natural_frequencies : tuple of float
        Undamped natural frequencies of the fitted 2-DOF, Hz.
    modal_masses : tuple of float
        Modal masses (mode shape 1 at the rail), kg.
    mode_shapes : tuple of float
        Sleeper amplitude per unit rail amplitude in each mode, 1.
    peak_frequencies : tuple of float
        Peak frequencies of the continuous point receptance (matched), Hz: two, or one if the
        band holds only one.
    two_dof_peak_frequencies : tuple of float
        Frequencies of the largest |alpha_2| within a factor 1.5 of each of them (computed
        independently), Hz.
    anti_resonance_frequency : float or None
        Anti-resonance of the continuous point receptance between two peaks, Hz.
    peak_receptance : tuple of float
        |alpha_c| at the peaks, m/N.
    two_dof_peak_receptance : tuple of float
        |alpha_2| at the same frequencies, m/N.
    static_receptance : float
        Static receptance of the continuous track = that of the 2-DOF, m/N.
    matched : list of str
        What is matched exactly, and how the rest is chosen.
    band : tuple of float
        Fit and error band, Hz.
    rms_db_error, max_db_error : float
        RMS and maximum |20 log10(|alpha_2|/|alpha_c|)| over the band, dB.
    max_error_frequency : float
        Where the maximum occurs, Hz.
    rms_phase_error_deg : float
        RMS phase difference over the band, degrees.
    method : str
        One line naming the method (the module docstring has the details).
    """

    track: TwoDofTrack
    natural_frequencies: tuple[float, ...]
    modal_masses: tuple[float, ...]
    mode_shapes: tuple[float, ...]
    peak_frequencies: tuple[float, ...]
    two_dof_peak_frequencies: tuple[float, ...]
    anti_resonance_frequency: float | None
    peak_receptance: tuple[float, ...]
    two_dof_peak_receptance: tuple[float, ...]
    static_receptance: float
    matched: list[str]
    band: tuple[float, float]
    rms_db_error: float
    max_db_error: float
    max_error_frequency: float
    rms_phase_error_deg: float
    method: str = ("static receptance, the peak frequencies and the pad-resonance peak height exact; "
                   "the rest by least squares on ln(alpha_2/alpha_c) over the band (SLSQP)")

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready content (the fitted track as a dict)."""
        return asdict(self)


def _fit_error(track: ContinuousTrack, what: str) -> ScenarioError:
    """The one-line user error of a 2-DOF fit that cannot be made: names the track's loss keys and
    what to change."""
    keys, values = [], []
    for layer in ("pad", "ballast"):
        loss, damping = getattr(track, f"{layer}_loss_factor"), getattr(track, f"{layer}_damping")
        keys.append(f"{layer}_loss_factor" if damping is None else f"{layer}_damping")
        values.append(loss if damping is None else damping)
    return ScenarioError(f"[track] {'/'.join(keys)}", values,
                         f"the 2-DOF fit of this continuous track {what}; give loss factors of the same "
                         f"order, e.g. both >= 0.1, or give the 2-DOF track itself: [track] model = \"two_dof\"")


def fit_errors(two_dof: TwoDofTrack, continuous: ContinuousTrack, frequency: np.ndarray, *,
               transition_frequency: float | None = None) -> dict[str, float]:
    """Error of the 2-DOF point receptance against the continuous one at ``frequency`` (Hz).

    Returns
    -------
    dict
        ``rms_db_error``, ``max_db_error`` (dB), ``max_error_frequency`` (Hz), ``rms_phase_error_deg``.
    """
    ratio = two_dof_receptance(two_dof, frequency) / receptance(continuous, frequency,
                                                                 transition_frequency=transition_frequency)
    db = 20.0 * np.log10(np.abs(ratio))
    phase = np.degrees(np.angle(ratio))
    i = int(np.argmax(np.abs(db)))
    return {"rms_db_error": float(np.sqrt(np.mean(db**2))), "max_db_error": float(np.abs(db[i])),
            "max_error_frequency": float(frequency[i]), "rms_phase_error_deg": float(np.sqrt(np.mean(phase**2)))}


def _two_dof_peak(track: TwoDofTrack, lo: float, hi: float) -> float:
    """Frequency of the largest |alpha_2| in [lo, hi], Hz."""
    res = minimize_scalar(lambda lf: -np.log(np.abs(two_dof_receptance(track, np.exp(lf)))),
                          bounds=(np.log(lo), np.log(hi)), method="bounded", options={"xatol": 1e-10})
    return float(np.exp(res.x))


def fit_two_dof(track: ContinuousTrack, *,
                band: tuple[float, float] = (defaults["track.fit_min_frequency"],
                                             defaults["track.fit_max_frequency"]),
                points: int = defaults["track.fit_points"],
                transition_frequency: float | None = None) -> TwoDofFit:
    """Fit the 2-DOF track to the point receptance of a continuous track (method: module docstring).

    Parameters
    ----------
    track : ContinuousTrack
        The continuous track (Euler or Timoshenko).
    band : (float, float)
        Frequency band of the least-squares part, of the peak search and of the error report, Hz.
    points : int
        Log-spaced frequencies in the band.
    transition_frequency : float or None
        Transition of the hysteretic losses, Hz; None: ``track.loss_transition_frequency``.

    Returns
    -------
    TwoDofFit
        The fitted track and the report.

    Raises
    ------
    ScenarioError
        On the track's loss keys, if the receptance has no peak in the band or the constrained fit
        finds no parameters meeting its constraints (from any of three starts).
    """
    transition_frequency = transition(track, transition_frequency)
    try:
        peaks, anti = receptance_extrema(track, band, transition_frequency=transition_frequency)
    except ValueError as exc:
        raise _fit_error(track, f"cannot be made: {exc}") from None
    static = float(static_receptance(track))
    f = np.geomspace(band[0], band[1], points)
    target = receptance(track, f, transition_frequency=transition_frequency)
    peak_values = np.abs(receptance(track, peaks, transition_frequency=transition_frequency))

    def two_dof(q: np.ndarray) -> TwoDofTrack:
        m_r, m_s, c1, c2, ratio = (float(v) for v in np.exp(q))
        k2 = (1.0 + 1.0 / ratio) / static          # 1/k1 + 1/k2 = static, k1 = ratio k2
        return TwoDofTrack(rail_mass=m_r, pad_stiffness=ratio * k2, pad_damping=c1, sleeper_mass=m_s,
                           ballast_stiffness=k2, ballast_damping=c2)

    def objective(q: np.ndarray) -> float:
        with np.errstate(all="ignore"):
            r = np.log(two_dof_receptance(two_dof(q), f) / target)
        value = float(np.mean(r.real**2 + r.imag**2))
        return value if np.isfinite(value) else 1e6  # a trial step far outside: steer back

    constraints = [{"type": "eq", "fun": lambda q, fp=fp: _log_slope(two_dof(q), fp)} for fp in peaks]
    constraints.append({"type": "eq", "fun": lambda q: np.log(
        np.abs(two_dof_receptance(two_dof(q), peaks[-1])) / peak_values[-1])})
    q0 = _start(track, peaks, anti, static, transition_frequency)
    # each parameter within a factor 1e3 of its closed-form start: keeps SLSQP's trial steps finite
    # (exp of an unbounded log-parameter overflows) without excluding any fit seen (the fitted
    # parameters of the reference tracks lie within a factor 10 of the start)
    bounds = [(v - _BOUND, v + _BOUND) for v in q0]
    result, residual = None, np.inf
    for start in _starts(q0):
        with np.errstate(all="ignore"):
            result = minimize(objective, start, method="SLSQP", constraints=constraints, bounds=bounds,
                              options={"ftol": 1e-14, "maxiter": 500})
            residual = max(abs(c["fun"](result.x)) for c in constraints)
        if residual <= _CONSTRAINT_TOLERANCE:
            break
    # a fit that meets the constraints but stops at SLSQP's iteration limit (the objective still
    # creeping down by less than ftol) is a valid fit: its error is reported with it. Measured on
    # the reference track with loss factors 0.02 and 0.01: continuing from there for 2 x 500 more
    # iterations changes the fitted parameters by < 1e-9 (relative) and the dB errors not at all
    converged = (result.success or result.status == 9) and residual <= _CONSTRAINT_TOLERANCE
    if not converged or not np.all(np.isfinite(result.x)):
        raise _fit_error(track, "did not converge (the receptance peaks are too sharp, or their damping "
                                "too unequal, for a viscous 2-DOF)")
    fitted = two_dof(result.x)
    freqs, masses, shapes = two_dof_modes(fitted)
    edges = np.concatenate([[band[0]], np.sqrt(peaks[1:] * peaks[:-1]), [band[1]]])
    own_peaks = tuple(_two_dof_peak(fitted, max(lo, fp / 1.5), min(hi, fp * 1.5))
                      for fp, lo, hi in zip(peaks, edges[:-1], edges[1:]))
    matched = ["static receptance (exact)",
               f"peak frequenc{'ies' if peaks.size == 2 else 'y'} of |alpha| (exact)",
               "peak height |alpha| at the highest peak (exact; the pad resonance)",
               "remaining parameters (mainly the ballast damping and the mass split): least squares on "
               "ln(alpha_2/alpha_c) over the band"]
    if peaks.size == 1:
        matched.append("only one peak in the band (overdamped ballast resonance or merged resonances)")
    return TwoDofFit(
        track=fitted,
        natural_frequencies=tuple(float(v) for v in freqs),
        modal_masses=tuple(float(v) for v in masses),
        mode_shapes=tuple(float(v) for v in shapes),
        peak_frequencies=tuple(float(v) for v in peaks),
        two_dof_peak_frequencies=own_peaks,
        anti_resonance_frequency=None if anti is None else float(anti),
        peak_receptance=tuple(float(v) for v in peak_values),
        two_dof_peak_receptance=tuple(float(v) for v in np.abs(two_dof_receptance(fitted, peaks))),
        static_receptance=static,
        matched=matched,
        band=(float(band[0]), float(band[1])),
        **fit_errors(fitted, track, f, transition_frequency=transition_frequency),
    )
