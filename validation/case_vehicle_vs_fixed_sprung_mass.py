"""The paper's assumption: the sprung mass held fixed gives the contact force of the whole vehicle
above about 10 Hz (issue 10, proof 3).

The Manchester benchmark coach (railexu/vehicle/presets/manchester_coach.toml: carbody, two bogies,
four wheels, per rail), each wheel on its own 2-DOF ballasted track (the project's default: rail
60 kg, pad 350 MN/m, sleeper 162 kg, ballast 130 MN/m) with a nonlinear Hertz contact
(9.41e10 N/m^1.5), a rounded wheel flat on the leading wheel (0.1 mm deep, 100 mm long, following
the wheel centre's path), at 100 km/h and at 40 km/h, 2 s at 2e-5 s each. Against it: the paper's fixed-sprung-mass wheel
with the same unsprung mass, primary suspension and static contact force (W = the coach's primary
static force on that wheel), on the same track with the same flat. Compared: one-third-octave band
levels of the leading wheel's contact force (dB re 1 N, periodogram of the whole run).

Expected: within 1 dB in every band from 20 Hz up to 2 kHz (the 2-DOF track's fitted range), and
different (the body modes: carbody 1.1-1.3 Hz, bogies 7.4 and 11.6 Hz) in the bands up to 10 Hz.
The flat's force is periodic, with lines at multiples of V / (2 pi R): 9.6 Hz at 100 km/h, so that
at that speed only the 10 Hz band holds a line below 20 Hz (the lower bands hold only the
periodogram's leakage and agree); at 40 km/h the lines at 3.8, 7.7 and 11.5 Hz fall in the 4, 8 and
12.5 Hz bands.
"""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import exudyn as exu
import matplotlib.pyplot as plt
import numpy as np
from exudyn.itemInterface import MarkerNodeCoordinate, NodePointGround

from railexu.bands import band_levels
from railexu.model.train import add_train_on_two_dof_tracks
from railexu.profiles.flats import flat_profile
from railexu.profiles.grid import Grid
from railexu.profiles.signal import ProfileSignal
from railexu.scenario import FlatComponent, TwoDofTrack
from railexu.validation import Check
from railexu.vehicle import FixedSprungMassWheel, load_preset, primary_static_forces

FAST = False
G = 9.81
K_H = 9.41e10  # N/m^1.5, R = 0.46 m on a 0.30 m rail head
RADIUS = 0.46  # m
SPEEDS_KMH = (100.0, 40.0)
DURATION, STEP = 2.0, 2e-5  # s
TRACK = TwoDofTrack(rail_mass=60.0, pad_stiffness=3.5e8, pad_damping=6.0e4, sleeper_mass=162.0,
                    ballast_stiffness=1.3e8, ballast_damping=1.2e5)
REF = "the full vehicle (railexu.model.vehicle) on the same tracks and flat"


def flat_signal() -> ProfileSignal:
    circumference = 2 * np.pi * RADIUS
    size = round(circumference / 1e-3)
    grid = Grid(step=circumference / size, size=size, period=circumference)
    flat = FlatComponent(shape="rounded", depth=0.1e-3, length=0.1, start=0.5, follow="wheel_centre")
    eps = flat_profile(flat, grid, RADIUS, "profile")
    return ProfileSignal(position=np.arange(size) * grid.step, radius_reduction=eps, period=circumference)


def leading_contact_force(vehicle, profiles, speed: float) -> np.ndarray:
    mbs = exu.SystemContainer().AddSystem()
    ground = mbs.AddNode(NodePointGround(referenceCoordinates=[0.0, 0.0, 0.0]))
    mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=ground, coordinate=0))
    items = add_train_on_two_dof_tracks(mbs, vehicles=[vehicle], first_axle_positions=[0.0], track=TRACK,
                                        profiles=profiles, contact_model="nonlinear", hertz_constant=K_H,
                                        speed=speed, gravity=G)
    mbs.Assemble()
    ss = exu.SimulationSettings()
    ss.timeIntegration.numberOfSteps = round(DURATION / STEP)
    ss.timeIntegration.endTime = DURATION
    ss.timeIntegration.verboseMode = 0
    ss.timeIntegration.newton.useModifiedNewton = True
    ss.timeIntegration.newton.relativeTolerance = 1e-8
    ss.timeIntegration.generalizedAlpha.spectralRadius = 1.0
    ss.linearSolver.solverType = exu.LinearSolverType.EigenDense
    ss.solution.file.write = False
    ss.solution.sensors.writePeriod = STEP
    mbs.SolveDynamic(ss)
    return mbs.GetSensorStoredData(items.wheels[0].sensors["contact_force"])[:, 1]


def compare(speed_kmh: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(time, full-vehicle force, fixed-sprung-mass force, band centres, level difference dB)."""
    speed = speed_kmh / 3.6
    coach = load_preset("manchester_coach")
    flat = flat_signal()
    none = ProfileSignal(position=np.array([0.0, 1.0]), radius_reduction=np.zeros(2), period=None, harmonics=[])
    full = leading_contact_force(coach, [flat, none, none, none], speed)
    wheel = FixedSprungMassWheel(unsprung_mass=coach.wheelset.unsprung_mass,
                                 static_load=float(primary_static_forces(coach, G)[0]), primary=coach.primary)
    fixed = leading_contact_force(wheel, [flat], speed)
    centres, level_full = band_levels(full, STEP, 2.0, 2000.0, 1.0)
    _, level_fixed = band_levels(fixed, STEP, 2.0, 2000.0, 1.0)
    return np.arange(full.size) * STEP, full, fixed, centres, np.column_stack([level_full, level_fixed])


def run(out_dir: Path) -> list[Check]:
    checks = []
    lines = ["speed_kmh,band_Hz,full_dB,fixed_sprung_mass_dB,difference_dB"]
    fig, axes = plt.subplots(2, 2, figsize=(10, 6))
    for column, speed_kmh in enumerate(SPEEDS_KMH):
        time, full, fixed, centres, levels = compare(speed_kmh)
        difference = levels[:, 0] - levels[:, 1]
        high = centres > 20.0 * 2 ** (-1 / 6)  # the 20 Hz band and up
        low = centres < 10.0 * 2 ** (1 / 6)  # the bands up to 10 Hz
        largest_low = float(np.nanmax(np.abs(difference[low])))
        checks.append(Check(
            case=f"{speed_kmh:.0f} km/h, flat: contact force bands 20 Hz - 2 kHz, largest |full - fixed sprung mass|",
            reference=REF, expected=0.0, computed=float(np.nanmax(np.abs(difference[high]))), tolerance=1.0,
            unit="dB", relative=False, note="the paper's assumption: the sprung mass does not move above ~10 Hz"))
        checks.append(Check(
            case=f"{speed_kmh:.0f} km/h, flat: the bands up to 10 Hz differ by 1 dB or more (min(largest |diff|, 1))",
            reference=REF, expected=1.0, computed=min(largest_low, 1.0), tolerance=0.0, unit="dB", relative=False,
            note=f"largest difference up to 10 Hz: {largest_low:.2f} dB (the carbody and bogie modes, 1-12 Hz,"
                 " are missing from the fixed sprung mass)"))
        lines += [f"{speed_kmh:g},{c:.4g},{a:.3f},{b:.3f},{d:.3f}"
                  for c, (a, b), d in zip(centres, levels, difference)]
        ax1, ax2 = axes[0, column], axes[1, column]
        ax1.plot(time, full / 1e3, lw=0.6, label="full vehicle")
        ax1.plot(time, fixed / 1e3, lw=0.6, ls="--", label="fixed sprung mass")
        ax1.set_title(f"{speed_kmh:.0f} km/h, leading wheel with a 0.1 mm rounded flat", fontsize=9)
        ax1.set_xlabel("time (s)")
        ax1.set_ylabel("contact force (kN)")
        ax1.legend(fontsize=8)
        ax2.semilogx(centres, levels[:, 0], "o-", ms=3, label="full vehicle")
        ax2.semilogx(centres, levels[:, 1], "s--", ms=3, label="fixed sprung mass")
        ax2.set_xlabel("one-third-octave band (Hz)")
        ax2.set_ylabel("force level (dB re 1 N)")
        ax2.legend(fontsize=8)
    (out_dir / "vehicle_vs_fixed_sprung_mass.csv").write_text("\n".join(lines) + "\n")
    fig.tight_layout()
    fig.savefig(out_dir / "vehicle_vs_fixed_sprung_mass.png", dpi=110)
    plt.close(fig)
    return checks


if __name__ == "__main__":
    import sys

    folder = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
    folder.mkdir(parents=True, exist_ok=True)
    for check in run(folder):
        print(f"{check.case}: {check.computed:.3f} {check.unit} (tolerance {check.tolerance}) "
              f"{'pass' if check.passed else 'FAIL'}")
    print((folder / "vehicle_vs_fixed_sprung_mass.csv").read_text())
