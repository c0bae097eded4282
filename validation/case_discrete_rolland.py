"""Validation case: the periodic-support receptance against Rolland's discretely supported track.

Peer data: ``../shared/peer-data/contact_rolland/rolland_data_analytical_methods.csv``, column
``TSDiscr2LSupp``: |point mobility| (m/(N s)) over a sleeper of a Timoshenko UIC60 rail on 241
discrete two-layer supports at 0.6 m, 20-3000 Hz (Rolland's own test set-up, its test file
``tests/test_analytical_methods.py`` at the commit in ``rolland_commit.txt``): pad 300 MN/m with
loss factor 0.25, sleeper 162 kg, ballast 50 MN/m with loss factor 1.0, all hysteretic; rail from
Rolland's database: E = 210 GPa, G = 80.769 GPa, I = 3.037e-5 m^4, A = 76.70 cm^2, shear
coefficient 0.393 (vertical), 60.2 kg/m, rho = 7860 kg/m^3, loss factor 0.02.

Railexu's side: :func:`railexu.track.discrete.periodic_receptance` with ``rail_beam = "timoshenko"``
and ``hysteretic=True`` (Rolland's damping model), infinite track (Rolland's 241 supports are
72 m each side: the ends do not matter with these losses). The Exudyn model itself has an Euler
rail, so this case checks the independent reference the Exudyn model is tested against, and the
Timoshenko path of it. ``run`` returns the checks for ``railexu validate``; ``main`` prints the comparison.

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


def rolland_track(beam: str = "timoshenko") -> DiscreteTrack:
    e, g, inertia, area, kappa, rho = 210e9, 80.769e9, 3.037e-5, 76.70e-4, 0.393, 7860.0
    return DiscreteTrack(rail_beam=beam, rail_bending_stiffness=e * inertia, rail_mass_per_length=60.2,
                         rail_loss_factor=0.02, rail_shear_stiffness=kappa * g * area,
                         rail_rotary_inertia=rho * inertia, pad_stiffness=300e6, pad_loss_factor=0.25,
                         sleeper_mass=162.0, sleeper_spacing=0.6, ballast_stiffness=50e6,
                         ballast_loss_factor=1.0, sleepers=241)


FAST = False      # 1500 frequencies, a Toeplitz solve each: ~10 s
SOURCE = "Rolland TSDiscr2LSupp (peer data, contact_rolland/rolland_data_analytical_methods.csv)"


def comparison(beam: str):
    data = np.genfromtxt(PEER, delimiter=",", names=True)
    frequency = data["Frequency"]
    track = rolland_track(beam)
    alpha = periodic_receptance(track, frequency, 0.0, hysteretic=True)
    diff = 20 * np.log10(np.abs(2 * math.pi * frequency * alpha) / data["TSDiscr2LSupp"])
    return frequency, diff, track


def run(out_dir: Path) -> list[Check]:
    if not PEER.exists():
        print(f"case_discrete_rolland: peer data not found ({PEER}): no checks")
        return []
    frequency, diff, _ = comparison("timoshenko")
    below = frequency <= 900.0
    return [
        Check(case="discrete Timoshenko track, |point mobility| over a sleeper, 20-900 Hz",
              reference=SOURCE, expected=0.0, computed=float(np.abs(diff[below]).max()), tolerance=0.5,
              unit="dB", relative=False,
              note="same track and hysteretic damping; below the pinned-pinned region"),
        Check(case="same, share of 20-3000 Hz within 0.5 dB",
              reference=SOURCE, expected=1.0, computed=float(np.mean(np.abs(diff) <= 0.5)), tolerance=0.2,
              unit="1", relative=False,
              note="off only in narrow bands at the first and second pinned-pinned resonances (1.0-1.1 kHz, "
                   "2.8-2.9 kHz), where the peer's finite 241-support track and damping details matter"),
    ]


def main() -> None:
    if not PEER.exists():
        print(f"peer data not found ({PEER}): nothing to compare")
        return
    data = np.genfromtxt(PEER, delimiter=",", names=True)
    frequency = data["Frequency"]
    peer = data["TSDiscr2LSupp"]
    for beam in ("timoshenko", "euler"):
        track = rolland_track(beam)
        alpha = periodic_receptance(track, frequency, 0.0, hysteretic=True)
        ours = np.abs(2 * math.pi * frequency * alpha)
        diff = 20 * np.log10(ours / peer)
        worst = int(np.argmax(np.abs(diff)))
        below = frequency <= 500
        off = frequency[np.abs(diff) > 0.5]
        print(f"{beam:10s}: max |difference| {np.abs(diff).max():.2f} dB at {frequency[worst]:.0f} Hz; "
              f"below 500 Hz {np.abs(diff[below]).max():.2f} dB; {100 * len(off) / len(frequency):.1f} % of the "
              f"frequencies off by > 0.5 dB ({', '.join(f'{f:.0f}' for f in off[:12])}{' ...' if len(off) > 12 else ''} Hz); "
              f"pinned-pinned {pinned_pinned_frequency(track):.0f} Hz")
    print("Rolland's Timoshenko track over a sleeper against railexu's periodic solution: a fraction of a dB "
          "except in narrow bands at the first and second pinned-pinned resonances, where the response is a "
          "sharp peak/dip set by the rail damping alone and the peer's finite track (241 supports) and damping "
          "details (loss on E and G here) matter; the Euler rail misses the pinned-pinned region.")


if __name__ == "__main__":
    main()
