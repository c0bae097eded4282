"""Validation case: the floating slab track against closed forms, and what it does to the ground force.

Checks (``run``):

* the mass-spring-mass resonance of the built track's matrices (rail on pads on a 6 m slab segment
  on the bearing, :func:`railexu.model.floating_slab.floating_slab_matrices`, lowest eigenvalue)
  against the closed form ``sqrt(k_b / (m_slab + m_rail)) / (2 pi)``, and that the textbook
  ``sqrt(k_b / m_slab) / (2 pi)`` is within 3 % of it (the model against the periodic solution
  is ``tests/test_floating_slab.py``).

``main`` prints, in one-third-octave bands from 4 to 250 Hz, the force per metre that reaches the
ground under the load per unit roughness (a 907 kg unsprung mass on a 1.4 GN/m Hertz spring, the
reference README's Manchester wheel), for three supports of the same rail and pads:

1. the ballasted track (the reference README's Thompson-style set: 162 kg half sleeper, ballast
   50 MN/m, loss 1.0, per 0.6 m);
2. **the paper's slab** (section 4: the sleeper mass on a viscous damper to ground; the damper of
   ``models/paper_fig3a_random_slab.toml``, Lysmer's analog 6.1e5 N s/m per sleeper), here under
   every sleeper of the discrete track;
3. a floating slab (half of a 3 m x 0.35 m concrete slab, E = 36 GPa: 1.93e8 N m^2 and 1312 kg/m
   per rail, on a bearing of 5 MN/m^2 with loss 0.2: f0 = 9.8 Hz),

and the insertion losses of 2 and 3 against 1 (and of 3 for the whole force into the ground, the
classical definition). All hysteretic losses (``k (1 + i eta)``), infinite
periodic tracks (:mod:`railexu.track.slab`).

Run from the repository root: ``python -m validation.case_floating_slab``.
"""
from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import scipy.linalg as sla

from railexu.track.discrete import DiscreteTrack
from railexu.track.slab import (
    FloatingSlab,
    ballasted_ground_force,
    band_insertion_loss,
    contact_force_per_roughness,
    insertion_loss,
    slab_periodic_response,
    slab_resonance_frequency,
)
from railexu.validation import Check

FAST = True
UNSPRUNG_MASS = 907.0            # kg
CONTACT_STIFFNESS = 1.4e9        # N/m, linearised Hertz at about 89 kN
PAPER_DAMPER = 6.1e5             # N s/m per sleeper (models/paper_fig3a_random_slab.toml)


def ballasted() -> DiscreteTrack:
    return DiscreteTrack(rail_bending_stiffness=6.42e6, rail_mass_per_length=60.0, rail_loss_factor=0.02,
                         pad_stiffness=3.5e8, pad_loss_factor=0.25, sleeper_mass=162.0, sleeper_spacing=0.6,
                         ballast_stiffness=5.0e7, ballast_loss_factor=1.0, sleepers=100)


def paper_slab() -> DiscreteTrack:
    return dataclasses.replace(ballasted(), ballast_stiffness=0.0, ballast_loss_factor=None,
                               ballast_damping=PAPER_DAMPER)


def floating() -> FloatingSlab:
    return FloatingSlab(slab_bending_stiffness=36e9 * 1.5 * 0.35**3 / 12, slab_mass_per_length=2500 * 1.5 * 0.35,
                        bearing_stiffness=5e6, bearing_loss_factor=0.2, slab_loss_factor=0.02)


def ground_force_per_roughness(frequency: np.ndarray) -> dict[str, np.ndarray]:
    """|force per metre into the ground under the load| per unit roughness, N/m per m, for the three supports."""
    from railexu.track.discrete import periodic_receptance

    out = {}
    for label, track in (("ballasted", ballasted()), ("paper slab damper", paper_slab())):
        rail = periodic_receptance(track, frequency, 0.0, hysteretic=True)
        contact = contact_force_per_roughness(rail, frequency, UNSPRUNG_MASS, CONTACT_STIFFNESS)
        out[label] = np.abs(contact * ballasted_ground_force(track, frequency, 0.0, 0.0, hysteretic=True))
    response = slab_periodic_response(ballasted(), floating(), frequency, 0.0, hysteretic=True)
    contact = contact_force_per_roughness(response.rail_receptance[:, 0], frequency, UNSPRUNG_MASS,
                                          CONTACT_STIFFNESS)
    out["floating slab"] = np.abs(contact * response.ground_force_per_length[:, 0])
    return out


def run(out_dir: Path) -> list[Check]:
    from railexu.model.floating_slab import floating_slab_matrices

    track = dataclasses.replace(ballasted(), sleepers=20)
    slab = dataclasses.replace(floating(), slab_length=6.0)
    mass, stiffness, _, _ = floating_slab_matrices(track, slab)
    lowest = np.sqrt(np.abs(sla.eigh(stiffness.toarray(), mass.toarray(), eigvals_only=True)[0])) / (2 * math.pi)
    with_rail = slab_resonance_frequency(slab, track.rail_mass_per_length)
    checks = [
        Check(case="floating slab: lowest eigenfrequency of the built track matrices (6 m segments)",
              reference="closed form sqrt(k_b/(m_slab + m_rail))/(2 pi)", expected=with_rail, computed=float(lowest),
              tolerance=1e-3, unit="Hz",
              note="rail and slab bounce together on the bearing; the pads are 50 times stiffer"),
        Check(case="floating slab: textbook f0 = sqrt(k_b/m_slab)/(2 pi) against the one with the rail",
              reference="closed form", expected=with_rail, computed=slab_resonance_frequency(slab),
              tolerance=0.03, unit="Hz", note="the rail adds 60 kg/m to 1312 kg/m: 2.2 % lower"),
    ]
    return checks


def main() -> None:
    frequency = np.geomspace(3.0, 300.0, 1200)
    forces = ground_force_per_roughness(frequency)
    f0 = slab_resonance_frequency(floating(), 60.0)
    print(f"floating slab: f0 = {slab_resonance_frequency(floating()):.2f} Hz (slab alone), "
          f"{f0:.2f} Hz with the rail")
    ballast = forces["ballasted"]
    bands = {}
    for label in ("paper slab damper", "floating slab"):
        centres, bands[label] = band_insertion_loss(frequency, 20 * np.log10(ballast / forces[label]), 4.0, 250.0)
    whole = insertion_loss(ballasted(), floating(), frequency, hysteretic=True, total=True,
                           unsprung_mass=UNSPRUNG_MASS, contact_stiffness=CONTACT_STIFFNESS)
    _, bands["whole"] = band_insertion_loss(frequency, whole, 4.0, 250.0)
    print("band Hz | ground force per metre per roughness, dB re 1 N/m per m: ballasted, paper damper, "
          "floating | insertion loss dB: paper damper, floating, floating (whole force)")
    for i, c in enumerate(centres):
        lo, hi = c / 10**0.05, c * 10**0.05
        inside = (frequency >= lo) & (frequency < hi)
        levels = [10 * np.log10(np.mean(forces[k][inside] ** 2)) for k in ("ballasted", "paper slab damper",
                                                                           "floating slab")]
        print(f"{c:7.1f} | {levels[0]:7.1f} {levels[1]:7.1f} {levels[2]:7.1f} | "
              f"{bands['paper slab damper'][i]:6.1f} {bands['floating slab'][i]:6.1f} {bands['whole'][i]:6.1f}")


if __name__ == "__main__":
    main()
