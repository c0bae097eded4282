"""Exudyn builders: vehicles, tracks and contacts, joined through :mod:`railexu.model.joints`.

- :mod:`railexu.model.vehicle`: vehicle builders (the paper's wheel under a fixed sprung mass, a
  bogie, a full vehicle) that hand out one :class:`~railexu.model.joints.WheelAttachment` per wheel;
- :mod:`railexu.model.track`: the 2-DOF track (rail and sleeper masses, pad, ballast or slab) and
  its :class:`~railexu.model.track.MarkerContactPoint`;
- :mod:`railexu.model.contact`: the Hertz contact law (nonlinear, linearised) as a symbolic
  expression;
- :mod:`railexu.model.train`: a train on per-wheel 2-DOF tracks, wheel by wheel;
- :mod:`railexu.model.discrete_train`: the whole train on one discretely supported rail
  (:mod:`railexu.model.discrete_track`), every wheel's contact moving along it.

:func:`build_model` adds the scenario's train (its ``[train]``, or the paper's row of wheels),
every wheel on its own 2-DOF track with its Hertz contact, all starting at the static equilibrium,
and the sensors that record every result quantity. It returns the item numbers, so that a caller
can add items of its own before it assembles and solves.
"""
from __future__ import annotations

from railexu.model.train import ModelItems, WheelModel, add_train_on_two_dof_tracks
from railexu.profiles.signal import ProfileSignal
from railexu.scenario import Scenario, TwoDofTrack, train_of
from railexu.vehicle import first_axle_positions

__all__ = ["ModelItems", "WheelModel", "build_model"]


def build_model(mbs, scenario: Scenario, profiles: list[ProfileSignal], *, contact_model: str,
                track: TwoDofTrack | None = None) -> ModelItems:
    """Add the scenario's train, each wheel on its own 2-DOF track with its contact (not assembled).

    Parameters
    ----------
    mbs : exudyn.MainSystem
        The system to add to; the caller owns it (and calls ``mbs.Assemble()``).
    scenario : Scenario
        The validated scenario.
    profiles : list of ProfileSignal
        One irregularity per wheel of the train, axle order
        (:func:`railexu.simulation.wheel_profiles`).
    contact_model : str
        ``"nonlinear"``, ``"linear"`` or ``"winkler"``.
    track : TwoDofTrack, optional
        The 2-DOF track (default ``scenario.track``; pass the fitted one for a continuous track).
    """
    track = track or scenario.track
    if track is None:
        raise ValueError("build_model needs a 2-DOF track: fit the continuous track first")
    train = train_of(scenario)
    return add_train_on_two_dof_tracks(
        mbs, vehicles=train.vehicles, first_axle_positions=first_axle_positions(train), track=track,
        profiles=profiles, contact_model=contact_model, hertz_constant=scenario.contact.hertz_constant,
        speed=scenario.speed, gravity=scenario.solver.gravity, support=scenario.support, slab=scenario.slab,
        wheel_radius=scenario.wheel_radius)
