"""Two-node beam elements of the rail: Euler-Bernoulli and Timoshenko (numpy, no Exudyn).

Both elements have the nodal DOFs (w, theta) at each end (w the deflection, m, upward; theta the
rotation of the cross-section, rad; for the Euler beam theta = dw/dx) and the same DOF order
``(w0, theta0, w1, theta1)``, so that :mod:`railexu.model.discrete_rail` assembles either.

Timoshenko element (shear deformation and rotary inertia)
--------------------------------------------------------
The element with *interdependent interpolation* (Friedman & Kosmatka, Computers & Structures 47
(1993) 473; recalled, the formulas below are re-derived and tested): deflection cubic, rotation
quadratic, shear strain ``gamma = w' - theta`` constant, and the shape functions are the exact
homogeneous static solution of ``EI theta'' + kappa G A gamma = 0``, ``(kappa G A gamma)' = 0``.
With ``Phi = 12 EI / (kappa G A h^2)`` and ``xi = x/h``::

    N_w     = [2 xi^3 - 3 xi^2 - Phi xi + 1 + Phi,  h (xi^3 - (2 + Phi/2) xi^2 + (1 + Phi/2) xi),
               -(2 xi^3 - 3 xi^2 - Phi xi),          h (xi^3 - (1 - Phi/2) xi^2 - (Phi/2) xi)] / (1 + Phi)
    N_theta = [6 (xi^2 - xi) / h,  3 xi^2 - (4 + Phi) xi + 1 + Phi,
               -6 (xi^2 - xi) / h, 3 xi^2 - (2 - Phi) xi] / (1 + Phi)

Stiffness ``K = int EI N_theta'^T N_theta' + kappa G A (N_w' - N_theta)^T (N_w' - N_theta) dx`` (the
textbook closed form ``EI/((1 + Phi) h^3) [[12, 6h, -12, 6h], [6h, (4 + Phi) h^2, -6h, (2 - Phi) h^2],
...]``, exact statics: no shear locking however short the element), consistent mass
``M = int m N_w^T N_w + rho I N_theta^T N_theta dx``, both by 4-point Gauss quadrature (exact: the
integrands are polynomials of degree <= 6). ``Phi = 0`` and ``rho I = 0`` give the Hermite Euler
element exactly.
"""
from __future__ import annotations

import numpy as np

# 4-point Gauss-Legendre on [0, 1]: exact for polynomials up to degree 7
_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(4)
_GAUSS_X = 0.5 * (_GAUSS_X + 1.0)
_GAUSS_W = 0.5 * _GAUSS_W


def is_timoshenko(track) -> bool:
    """True when the rail is a Timoshenko beam (``track.beam`` is ``"timoshenko"``); checks the name."""
    beam = getattr(track, "beam", "euler")
    if beam not in ("euler", "timoshenko"):
        raise ValueError(f"beam must be 'euler' or 'timoshenko', not {beam!r}")
    if beam == "timoshenko" and (track.rail_shear_stiffness is None or track.rail_rotary_inertia is None):
        raise ValueError("a Timoshenko rail needs rail_shear_stiffness (kappa G A, N) and "
                         "rail_rotary_inertia (rho I, kg m)")
    return beam == "timoshenko"


def shear_parameter(track, element_length: float) -> float:
    """``Phi = 12 EI / (kappa G A h^2)`` of the rail's elements (0 for an Euler rail), 1."""
    if not is_timoshenko(track):
        return 0.0
    return 12.0 * track.rail_bending_stiffness / (track.rail_shear_stiffness * element_length**2)


def deflection_shapes(xi, element_length: float, phi: float = 0.0) -> np.ndarray:
    """Deflection shape functions N_w of (w0, theta0, w1, theta1) at xi in [0, 1] (Hermite at Phi = 0).

    Returns shape ``(4,) + shape(xi)``.
    """
    xi = np.asarray(xi, dtype=float)
    h, x2 = element_length, xi * xi
    x3 = x2 * xi
    return np.array([2.0 * x3 - 3.0 * x2 - phi * xi + 1.0 + phi,
                     h * (x3 - (2.0 + 0.5 * phi) * x2 + (1.0 + 0.5 * phi) * xi),
                     -(2.0 * x3 - 3.0 * x2 - phi * xi),
                     h * (x3 - (1.0 - 0.5 * phi) * x2 - 0.5 * phi * xi)]) / (1.0 + phi)


def rotation_shapes(xi, element_length: float, phi: float = 0.0) -> np.ndarray:
    """Cross-section rotation shape functions N_theta at xi in [0, 1], shape ``(4,) + shape(xi)``."""
    xi = np.asarray(xi, dtype=float)
    h, x2 = element_length, xi * xi
    return np.array([6.0 * (x2 - xi) / h, 3.0 * x2 - (4.0 + phi) * xi + 1.0 + phi,
                     -6.0 * (x2 - xi) / h, 3.0 * x2 - (2.0 - phi) * xi]) / (1.0 + phi)


def _derivatives(xi, h: float, phi: float) -> tuple[np.ndarray, np.ndarray]:
    """dN_w/dx and dN_theta/dx at xi (per m)."""
    xi = np.asarray(xi, dtype=float)
    x2 = xi * xi
    dw = np.array([6.0 * x2 - 6.0 * xi - phi, h * (3.0 * x2 - (4.0 + phi) * xi + 1.0 + 0.5 * phi),
                   -(6.0 * x2 - 6.0 * xi - phi), h * (3.0 * x2 - (2.0 - phi) * xi - 0.5 * phi)]) / ((1.0 + phi) * h)
    dt = np.array([6.0 * (2.0 * xi - 1.0) / h, 6.0 * xi - 4.0 - phi, -6.0 * (2.0 * xi - 1.0) / h,
                   6.0 * xi - 2.0 + phi]) / ((1.0 + phi) * h)
    return dw, dt


def element_matrices(track, element_length: float) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness (N/m ...) and consistent mass (kg ...) matrices, 4 x 4, of one rail element.

    Parameters
    ----------
    track
        Has ``beam``, ``rail_bending_stiffness`` (EI, N m^2), ``rail_mass_per_length`` (kg/m) and,
        for a Timoshenko rail, ``rail_shear_stiffness`` (kappa G A, N) and ``rail_rotary_inertia``
        (rho I, kg m).
    element_length : float
        h, m.
    """
    h = float(element_length)
    ei, m = track.rail_bending_stiffness, track.rail_mass_per_length
    timoshenko = is_timoshenko(track)
    phi = shear_parameter(track, h)
    shear = track.rail_shear_stiffness if timoshenko else 0.0
    rotary = track.rail_rotary_inertia if timoshenko else 0.0
    nw = deflection_shapes(_GAUSS_X, h, phi)
    nt = rotation_shapes(_GAUSS_X, h, phi)
    dw, dt = _derivatives(_GAUSS_X, h, phi)
    weights = _GAUSS_W * h
    if timoshenko:
        gamma = dw - nt
        stiffness = ei * (dt * weights) @ dt.T + shear * (gamma * weights) @ gamma.T
    else:
        # Euler: the curvature is w'' (theta = w'); equal to the above with Phi = 0 and no shear term
        d2 = np.array([12.0 * _GAUSS_X - 6.0, h * (6.0 * _GAUSS_X - 4.0), 6.0 - 12.0 * _GAUSS_X,
                       h * (6.0 * _GAUSS_X - 2.0)]) / h**2
        stiffness = ei * (d2 * weights) @ d2.T
    mass = m * (nw * weights) @ nw.T + rotary * (nt * weights) @ nt.T
    return stiffness, mass
