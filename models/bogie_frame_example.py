"""Extending railexu from Python: a vehicle builder of your own, a wheel with a frame mass above it.

railexu's builders meet only through :mod:`railexu.model.joints`: a vehicle builder adds its bodies
and hands out one ``WheelAttachment`` per wheel; the track and the contact attach to that. So a
vehicle of your own is one function with the signature of ``railexu.model.vehicle.VehicleBuilder``.
Here: the paper's wheel, but with a quarter bogie frame (kg) on the primary suspension and a soft
secondary suspension holding the frame under the fixed car body, built from Exudyn's own items
(``Node1D`` + ``Mass1D``, ``CoordinateSpringDamper``, ``LoadCoordinate``). It starts in the static
equilibrium the track hands it (``wheel_static_displacements``), so without an irregularity nothing
moves; the rest of the run (track, Hertz contact, solver, results) is railexu's, unchanged.

Run: ``python models/bogie_frame_example.py [SCENARIO.toml]`` (a paper's-case scenario with
``[vehicle]``; default: the built-in single-wheel scenario).
"""
from __future__ import annotations

import sys

import exudyn as exu
from exudyn.itemInterface import CoordinateSpringDamper, LoadCoordinate, Mass1D, MarkerNodeCoordinate, Node1D

import railexu
from railexu.defaults import harmonic_scenario_path
from railexu.model.joints import WheelAttachment
from railexu.model.train import add_train_on_two_dof_tracks
from railexu.model.vehicle import BodyItems, VehicleItems, static_displacements
from railexu.post.run_analysis import analyse_run, force_metrics
from railexu.scenario import train_of
from railexu.simulation import resolve_track, solve, wheel_profiles
from railexu.vehicle import first_axle_positions

FRAME_MASS = 2615.0 / 4  # kg, a quarter of the Manchester benchmark bogie frame
SECONDARY_STIFFNESS = 0.4e6  # N/m per wheel
SECONDARY_DAMPING = 5e3  # N s/m per wheel


def add_wheel_with_frame(mbs, vehicle, *, ground_marker: int, gravity: float, first_axle_position: float,
                         vehicle_index: int = 0, wheel_static_displacements=None) -> VehicleItems:
    """A vehicle builder (``railexu.model.vehicle.VehicleBuilder``): wheel, primary suspension,
    frame, secondary suspension to the fixed car body; the static load W acts on the frame, less
    the frame's own weight, so the primary suspension still carries W.

    ``vehicle`` is the paper's wheel (:class:`railexu.vehicle.FixedSprungMassWheel`).
    """
    items = VehicleItems(vehicle=vehicle, index=vehicle_index)
    force = vehicle.static_load + vehicle.unsprung_mass * gravity  # N, what the wheel carries
    (y_w,) = static_displacements(wheel_static_displacements, [force], [first_axle_position])

    def mass(name: str, value: float, y: float) -> tuple[int, int]:
        node = mbs.AddNode(Node1D(referenceCoordinates=[0.0], initialCoordinates=[y], initialVelocities=[0.0]))
        body = mbs.AddObject(Mass1D(nodeNumber=node, mass=value))
        items.bodies[name] = BodyItems(node=node, object=body, vertical_coordinate=0,
                                       position=first_axle_position, mass=value, static_displacement=y)
        return node, mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=node, coordinate=0))

    wheel_node, wheel_marker = mass("wheel 1", vehicle.unsprung_mass, y_w)
    frame_node, frame_marker = mass("frame", FRAME_MASS, y_w)  # the primary spring at its preload
    # force on the wheel (first marker) is +k*(y_f - y_w - offset): -W at equilibrium (y_f = y_w)
    items.suspensions["primary 1"] = mbs.AddObject(CoordinateSpringDamper(
        markerNumbers=[wheel_marker, frame_marker], stiffness=vehicle.primary_stiffness,
        damping=vehicle.primary_damping, offset=vehicle.static_load / vehicle.primary_stiffness))
    items.suspensions["secondary 1"] = mbs.AddObject(CoordinateSpringDamper(
        markerNumbers=[ground_marker, frame_marker], stiffness=SECONDARY_STIFFNESS, damping=SECONDARY_DAMPING,
        offset=y_w))
    items.loads += [mbs.AddLoad(LoadCoordinate(markerNumber=frame_marker, load=-vehicle.static_load)),
                    mbs.AddLoad(LoadCoordinate(markerNumber=wheel_marker, load=-vehicle.unsprung_mass * gravity))]
    items.wheels.append(WheelAttachment(label=f"vehicle {vehicle_index + 1} axle 1", vehicle=vehicle_index,
                                        axle=0, node=wheel_node, coordinate=0, marker=wheel_marker,
                                        position=first_axle_position, static_force=force,
                                        static_displacement=y_w, unsprung_mass=vehicle.unsprung_mass))
    return items


def build_with_frames(mbs, scenario, contact_model: str = "nonlinear"):
    """The scenario's train with :func:`add_wheel_with_frame` for every wheel, into ``mbs``."""
    track = resolve_track(scenario)
    train = train_of(scenario)
    return add_train_on_two_dof_tracks(
        mbs, vehicles=train.vehicles, first_axle_positions=first_axle_positions(train), track=track,
        profiles=wheel_profiles(scenario, track), contact_model=contact_model,
        hertz_constant=scenario.contact.hertz_constant, speed=scenario.speed, gravity=scenario.solver.gravity,
        support=scenario.support, slab=scenario.slab, builders=[add_wheel_with_frame] * len(train.vehicles))


def main(path: str | None = None):
    scenario = railexu.load_scenario(path or harmonic_scenario_path())
    mbs = exu.SystemContainer().AddSystem()
    items = build_with_frames(mbs, scenario)
    mbs.Assemble()
    result = solve(mbs, scenario, items)
    # the numbers over the settled run, as railexu run gives them (the start-up transient excluded;
    # the settling rule takes the paper's wheel: give [analysis] settling_time_s for the frame's modes)
    analysis = analyse_run(scenario, result)
    m = force_metrics(result, analysis)
    window = m["metrics_window"]
    print(f"with a {FRAME_MASS:.0f} kg bogie frame: max contact force {m['max_contact_force_N'] / 1e3:.2f} kN, "
          f"min {m['min_contact_force_N'] / 1e3:.2f} kN over {window['start_s']:.4g} .. {window['end_s']:.4g} s "
          f"({analysis.settling.reason})")
    return result


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else None)
