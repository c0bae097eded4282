"""Validation case: the periodic-support receptance against Rolland's discretely supported track.

Peer data: ``../shared/peer-data/contact_rolland/rolland_data_analytical_methods.csv``, column
``TSDiscr2LSupp``: |point mobility| (m/(N s)) over a sleeper of a Timoshenko UIC60 rail on 241
discrete two-layer supports at 0.6 m, 20-3000 Hz (Rolland's own test set-up, its test file
``tests/test_analytical_methods.py`` at the commit in ``rolland_commit.txt``, read): force on the
middle support (x = 72 m of 0..144 m), pad 300 MN/m with loss factor 0.25, sleeper 162 kg, ballast
50 MN/m with loss factor 1.0, all hysteretic.

The rail. The curve is reproduced to 5e-6 dB over the whole band by E = 210 GPa, G = 81 GPa,
kappa = 0.4, I = 3038.3 cm^4, A = 76.70 cm^2, rho = 7850 kg/m^3, 60.2 kg/m and **no rail loss**.
G, I, A, rho and the mass are those of the Rolland rail database file read
(alex-nehls/rolland ``rolland/database/rail/db_rail.py``, another commit than the data's); that
file has ``etar = 0.01`` and ``kap = 0.0``, so the loss factor and kappa are what the curve
itself says, not read. Earlier versions of this case used kappa = 0.393, G = 80.769 GPa,
I = 3.037e-5 m^4, rho = 7860 kg/m^3 and a rail loss of 0.02 (recalled): 0.11 dB below 900 Hz but
up to 23.6 dB off in narrow bands at the over-sleeper antiresonances of the first and second
pinned-pinned resonances (1.10 and 2.87 kHz). Those dips of a lossless rail are deep and sharp,
and a rail loss factor of 0.02 fills them (6.6e-7 against 2.9e-7 m/(N s) at 1.1 kHz); kappa 0.393
against 0.4 shifts the second one by 20 Hz. The 241 supports matter too: with a lossless rail the
waves of the pass bands reach the ends of the supported stretch, and the infinitely periodic track
(800 supports) is up to 3.1 dB off the 241-support one at 2.86 kHz (0.47 dB below 2.7 kHz).

Railexu's side: :func:`railexu.track.discrete.periodic_receptance` with ``beam = "timoshenko"``,
``hysteretic=True`` (Rolland's damping model) and 120 supports each side of the force (the peer's
241). It is the independent reference the Exudyn model is tested against
(``tests/test_timoshenko_rail.py``: the Exudyn Timoshenko model within 0.2 dB of it to 3 kHz), so
this case validates that reference. ``run`` returns the checks for ``railexu validate``; ``main``
prints the comparison, and what the earlier parameters gave.

Run from the repository root: ``python -m validation.case_discrete_rolland``.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from railexu.track.discrete import DiscreteTrack, periodic_receptance, pinned_pinned_frequency
from railexu.validation import Check

PEER = Path(__file__).resolve().parents[2] / "shared" / "peer-data" / "contact_rolland" / \
    "rolland_data_analytical_methods.csv"
if not PEER.exists():
    PEER = Path("/work/shared/peer-data/contact_rolland/rolland_data_analytical_methods.csv")


def rolland_track(beam: str = "timoshenko", *, earlier: bool = False) -> DiscreteTrack:
    """Rolland's track; ``earlier``: the rail parameters this case used before (see the docstring)."""
    if earlier:
        e, g, inertia, area, kappa, rho, loss = 210e9, 80.769e9, 3.037e-5, 76.70e-4, 0.393, 7860.0, 0.02
    else:
        e, g, inertia, area, kappa, rho, loss = 210e9, 81e9, 3038.3e-8, 76.70e-4, 0.4, 7850.0, 0.0
    return DiscreteTrack(beam=beam, rail_bending_stiffness=e * inertia, rail_mass_per_length=60.2,
                         rail_loss_factor=loss, rail_shear_stiffness=kappa * g * area,
                         rail_rotary_inertia=rho * inertia, pad_stiffness=300e6, pad_loss_factor=0.25,
                         sleeper_mass=162.0, sleeper_spacing=0.6, ballast_stiffness=50e6,
                         ballast_loss_factor=1.0, sleepers=241)


#: supports each side of the force: the peer's 241
SUPPORTS = 120

FAST = False      # 1500 frequencies, a Toeplitz solve each: ~5 s
SOURCE = "Rolland TSDiscr2LSupp (peer data, contact_rolland/rolland_data_analytical_methods.csv)"


def comparison(beam: str, earlier: bool = False, supports: int = SUPPORTS):
    data = np.genfromtxt(PEER, delimiter=",", names=True)
    frequency = data["Frequency"]
    track = rolland_track(beam, earlier=earlier)
    alpha = periodic_receptance(track, frequency, 0.0, hysteretic=True, supports=supports)
    diff = 20 * np.log10(np.abs(2 * math.pi * frequency * alpha) / data["TSDiscr2LSupp"])
    return frequency, diff, track


def run(out_dir: Path) -> list[Check]:
    if not PEER.exists():
        print(f"case_discrete_rolland: peer data not found ({PEER}): no checks")
        return []
    frequency, diff, _ = comparison("timoshenko")
    below = frequency <= 900.0
    return [
        Check(case="discrete Timoshenko track, |point mobility| over a sleeper, 20-3000 Hz",
              reference=SOURCE, expected=0.0, computed=float(np.abs(diff).max()), tolerance=0.01,
              unit="dB", relative=False,
              note="same method (free-rail Green's function and support reactions), track and hysteretic "
                   "damping; the rail as the curve says (no rail loss, kappa 0.4): 5e-6 dB measured"),
        Check(case="same, 20-900 Hz", reference=SOURCE, expected=0.0,
              computed=float(np.abs(diff[below]).max()), tolerance=0.01, unit="dB", relative=False,
              note="below the pinned-pinned region"),
    ]


def main() -> None:
    if not PEER.exists():
        print(f"peer data not found ({PEER}): nothing to compare")
        return
    for label, beam, earlier, supports in [("Timoshenko, 241 supports", "timoshenko", False, SUPPORTS),
                                           ("Timoshenko, infinite track", "timoshenko", False, 400),
                                           ("earlier rail (loss 0.02, kappa 0.393)", "timoshenko", True, SUPPORTS),
                                           ("Euler rail", "euler", False, SUPPORTS)]:
        frequency, diff, track = comparison(beam, earlier, supports)
        worst = int(np.argmax(np.abs(diff)))
        off = np.mean(np.abs(diff) > 0.5)
        print(f"{label:40s}: max |difference| {np.abs(diff).max():.2g} dB at {frequency[worst]:.0f} Hz; "
              f"below 900 Hz {np.abs(diff[frequency <= 900]).max():.2g} dB; {100 * off:.1f} % of the "
              f"frequencies off by > 0.5 dB; free-rail pinned-pinned {pinned_pinned_frequency(track):.0f} Hz")


if __name__ == "__main__":
    main()
