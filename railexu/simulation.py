"""Solve the Exudyn model and collect its sensors into a :class:`Result` of numpy arrays.

Two ways in:

- :func:`simulate` (scenario -> Result), what ``railexu run`` uses;
- :func:`build` + ``mbs.Assemble()`` + :func:`solve`, for a caller who owns the ``mbs`` and adds
  items of its own between building and solving (see the README's Python API).
"""
from __future__ import annotations

import contextlib
import time as _time
from dataclasses import dataclass, field
from typing import Any

import exudyn as exu
import numpy as np

from railexu import interrupts
from railexu.limits import check_run_size
from railexu.model import ModelItems, build_model
from railexu.profiles import build_profile
from railexu.profiles.bogie import add_wheel_components, build_wheel_profiles
from railexu.profiles.signal import ProfileSignal
from railexu.scenario import DiscreteTrack, Scenario, TwoDofTrack, train_of
from railexu.vehicle import axle_offsets, axle_positions, first_axle_positions, static_wheel_loads
from railexu.statics import StaticState
from railexu.defaults import defaults
from railexu.errors import SimulationError


@dataclass(kw_only=True)
class WheelHistory:
    """Time histories of one wheel's system, SI; displacements from static equilibrium, upward positive.

    Attributes
    ----------
    contact_force : ndarray
        Total contact force, N (compressive positive; static value F0 = W + m_w g).
    contact_deflection : ndarray
        Contact deflection delta = y_rail - y_wheel - eps, m (total, not from equilibrium).
    wheel_displacement, wheel_velocity : ndarray
        m, m/s.
    rail_displacement, rail_velocity : ndarray
        m, m/s.
    sleeper_displacement, sleeper_velocity : ndarray
        m, m/s.
    position : ndarray
        Position of the wheel along the rail, m.
    irregularity : ndarray
        eps at the contact point, m.
    slab_power : ndarray or None
        Power the slab damper carries away to the ground, c_slab * v_sleeper^2, W (slab only).
    label : str
        Which wheel: ``"vehicle 1 axle 2"``.
    static_force : float
        The wheel's static contact force, N.
    """

    contact_force: np.ndarray
    contact_deflection: np.ndarray
    wheel_displacement: np.ndarray
    wheel_velocity: np.ndarray
    rail_displacement: np.ndarray
    rail_velocity: np.ndarray
    sleeper_displacement: np.ndarray
    sleeper_velocity: np.ndarray
    position: np.ndarray
    irregularity: np.ndarray
    slab_power: np.ndarray | None = None
    label: str = ""
    static_force: float = 0.0


@dataclass(kw_only=True)
class TrackReceiver:
    """The rail at the receiver as the discrete track's sensors recorded it during the run.

    Displacements are from the track at rest under its own weight alone (no train), upward positive.

    Attributes
    ----------
    time : ndarray
        s (every time step).
    velocity, displacement, acceleration : ndarray
        Rail velocity (m/s), displacement (m) and acceleration (m/s^2) at the receiver.
    sleeper_velocity, sleeper_displacement : ndarray or None
        Of the sleeper nearest the receiver, m/s and m (None on a floating slab).
    receiver_position : float
        Where the sensors are (the beam node nearest the requested position), m, scenario coordinate.
    sleeper_position : float or None
        Where that sleeper is, m, scenario coordinate (None on a floating slab).
    slab_velocity, slab_displacement : ndarray or None
        Floating slab (``support = "slab"``): the slab under the receiver, m/s and m.
    ground_force_per_length : ndarray or None
        Floating slab: the force per metre the bearing puts into the ground under the receiver,
        N/m, downward on the ground positive, from the track at rest under its own weight
        (:func:`railexu.model.floating_slab.ground_force_per_length`).
    """

    time: np.ndarray
    velocity: np.ndarray
    displacement: np.ndarray
    acceleration: np.ndarray
    sleeper_velocity: np.ndarray | None = None
    sleeper_displacement: np.ndarray | None = None
    receiver_position: float
    sleeper_position: float | None = None
    slab_velocity: np.ndarray | None = None
    slab_displacement: np.ndarray | None = None
    ground_force_per_length: np.ndarray | None = None
    info: dict[str, Any] = field(default_factory=dict)

    @property
    def shares(self) -> np.ndarray:
        """Per-wheel shares: none (the wheels act together on the one rail), shape (0, n)."""
        return np.zeros((0, len(self.time)))


@dataclass(kw_only=True)
class Result:
    """The outcome of one run (one contact model): arrays, the resolved inputs, and metrics.

    ``wheels[i]`` holds wheel i's histories (axle order through the train); the properties
    ``contact_force`` etc. are wheel 0's; ``bodies`` the vehicles' body histories (bounce m, pitch
    rad, acceleration m/s^2; units in ``body_units``), displacements from static equilibrium.
    """

    scenario: Scenario
    contact_model: str
    time: np.ndarray
    wheels: list[WheelHistory]
    statics: StaticState
    track: TwoDofTrack | DiscreteTrack
    profiles: list[ProfileSignal]
    wall_time: float
    extra: dict[str, Any] = field(default_factory=dict)
    track_receiver: TrackReceiver | None = None
    bodies: dict[str, np.ndarray] = field(default_factory=dict)
    body_units: dict[str, str] = field(default_factory=dict)

    @property
    def contact_force(self) -> np.ndarray:
        """Wheel 0's contact force, N."""
        return self.wheels[0].contact_force

    @property
    def step(self) -> float:
        """Time step, s."""
        return self.scenario.solver.step

    def metrics(self) -> dict[str, float]:
        """Key numbers of wheel 0 (and the worst over wheels for the extremes).

        ``time_out_of_contact_s`` counts the samples with F <= 0 (nonlinear, winkler) or F < 0
        (linear: time in tension), each worth one time step.
        """
        forces = np.array([w.contact_force for w in self.wheels])
        f0 = self.statics.contact_force
        if self.contact_model != "linear":
            lost = forces <= 0.0
        else:
            lost = forces < 0.0
        return {
            "static_contact_force_N": f0,
            "static_deflection_m": self.statics.deflection,
            "hertz_constant_N_m1_5": self.scenario.contact.hertz_constant,
            "linear_contact_stiffness_N_m": self.statics.linear_stiffness,
            "max_contact_force_N": float(forces.max()),
            "min_contact_force_N": float(forces.min()),
            "time_out_of_contact_s" if self.contact_model != "linear" else "time_in_tension_s":
                float(lost.sum(axis=1).max() * self.step),
            "rms_dynamic_force_N": float(np.sqrt(np.mean((forces[0] - f0) ** 2))),
            **self._slab_metrics(),
            "wall_time_s": self.wall_time,
            **self._wheel_metrics(forces, lost),
        }

    def _wheel_metrics(self, forces: np.ndarray, lost: np.ndarray) -> dict[str, Any]:
        """With more than one wheel: which wheel had the largest force, and each wheel's numbers."""
        if len(self.wheels) < 2:
            return {}
        lost_key = "time_in_tension_s" if self.contact_model == "linear" else "time_out_of_contact_s"
        worst = int(np.argmax(forces.max(axis=1)))
        return {
            "max_contact_force_wheel": self.wheels[worst].label,
            "wheels": [{"wheel": w.label, "position_at_start_m": float(w.position[0]),
                        "static_contact_force_N": w.static_force,
                        "max_contact_force_N": float(f.max()), "min_contact_force_N": float(f.min()),
                        lost_key: float(off.sum() * self.step),
                        "rms_dynamic_force_N": float(np.sqrt(np.mean((f - w.static_force) ** 2)))}
                       for w, f, off in zip(self.wheels, forces, lost)],
        }

    def _slab_metrics(self) -> dict[str, float]:
        """Energy (J, trapezoidal rule) and mean power (W) the slab damper sends to the ground."""
        power = self.wheels[0].slab_power
        if power is None:
            return {}
        energy = float(np.sum(0.5 * (power[1:] + power[:-1]) * np.diff(self.time)))
        return {"slab_energy_J": energy, "slab_mean_power_W": energy / (self.time[-1] - self.time[0])}


def resolve_track(scenario: Scenario) -> TwoDofTrack | DiscreteTrack:
    """The track the wheels run on: the scenario's 2-DOF track, the fit of its continuous track, or
    its discrete track (one rail for every wheel)."""
    if scenario.track is not None:
        return scenario.track
    if scenario.discrete_track is not None:
        return scenario.discrete_track
    from railexu.track import fit_two_dof

    return fit_two_dof(scenario.continuous_track).track


def wheel_profiles(scenario: Scenario, track: TwoDofTrack) -> list[ProfileSignal]:
    """One irregularity per wheel of the train, axle order, on the spatial step speed*time step
    over the rolled distance, each starting under its wheel.

    Every wheel has the scenario's ``[profile]`` (rail components seen by each wheel at its own
    place along the one rail, wheel components on every wheel), plus the wheel components of its
    ``[[train.wheel]]`` table; in the paper's case ``[bogie] profiles`` instead gives each wheel a
    profile of its own (rail part included).

    The run's size is checked first (:func:`railexu.limits.check_run_size`): this is where a run
    starts to allocate what grows with its length.
    """
    check_run_size(scenario)
    train = train_of(scenario)
    solver, speed = scenario.solver, scenario.speed
    starts = [float(x) for positions in axle_positions(train) for x in positions]
    loads = [float(q) for v in train.vehicles for q in static_wheel_loads(v, solver.gravity)]
    kwargs = dict(wheel_radius=scenario.wheel_radius, length=speed * solver.duration, step=speed * solver.step,
                  contact=scenario.contact)
    if scenario.train is None and scenario.bogie.profiles is not None:
        return [build_wheel_profiles(profile, starts=[start], section=f"bogie.profiles.{i}", static_force=load,
                                     **kwargs)[0]
                for i, (profile, start, load) in enumerate(zip(scenario.bogie.profiles, starts, loads))]
    signals: list[ProfileSignal | None] = [None] * len(starts)
    for load in dict.fromkeys(loads):  # wheels of one static force share a contact filter
        group = [i for i, q in enumerate(loads) if q == load]
        built = build_wheel_profiles(scenario.profile, starts=[starts[i] for i in group], static_force=load,
                                     rail_span=(min(starts), max(starts)), **kwargs)
        for i, signal in zip(group, built):
            signals[i] = signal
    if scenario.train is not None:
        first = np.cumsum([0] + [len(axle_offsets(v)) for v in train.vehicles])
        for n, extra in enumerate(scenario.train.wheel):
            i = int(first[extra.vehicle - 1]) + extra.axle - 1
            own = build_profile(extra.profile, static_force=loads[i], section=f"train.wheel.{n}.profile", **kwargs)
            signals[i] = add_wheel_components(signals[i], own)
    return signals


def build(mbs, scenario: Scenario, contact_model: str, *, track: TwoDofTrack | None = None,
          profiles: list[ProfileSignal] | None = None) -> ModelItems:
    """Build the model of ``scenario`` into the caller's ``mbs`` (not assembled); see
    :func:`railexu.model.build_model` for what it adds and returns, and, on a discrete track,
    :func:`railexu.model.discrete_train.add_train_on_discrete_track` (the whole train on the one rail)."""
    track = track or resolve_track(scenario)
    profiles = profiles or wheel_profiles(scenario, track)
    if isinstance(track, DiscreteTrack):
        return _build_on_discrete_track(mbs, scenario, contact_model, track, profiles)
    return build_model(mbs, scenario, profiles, contact_model=contact_model, track=track)


def _build_on_discrete_track(mbs, scenario: Scenario, contact_model: str, track: DiscreteTrack,
                             profiles: list[ProfileSignal]):
    """The whole train on the one discrete rail (:func:`railexu.model.discrete_train.add_train_on_discrete_track`)."""
    from railexu.model.discrete_train import add_train_on_discrete_track

    train = train_of(scenario)
    return add_train_on_discrete_track(
        mbs, vehicles=train.vehicles, first_axle_positions=[float(x) for x in first_axle_positions(train)],
        track=track, profiles=profiles, contact_model=contact_model, hertz_constant=scenario.contact.hertz_constant,
        speed=scenario.speed, gravity=scenario.solver.gravity, duration=scenario.solver.duration,
        receiver_position=scenario.receiver.position if scenario.receiver is not None else None,
        wheel_radius=scenario.wheel_radius,
        contact_coupling=track.coupling_for(scenario.solver.step, scenario.solver.scheme))


def solver_settings(scenario: Scenario) -> "exu.SimulationSettings":
    """Exudyn settings for the scenario's solver: fixed step, sensors every step, no files."""
    solver = scenario.solver
    ss = exu.SimulationSettings()
    ss.timeIntegration.numberOfSteps = solver.number_of_steps
    ss.timeIntegration.endTime = solver.number_of_steps * solver.step
    ss.timeIntegration.verboseMode = 0
    ss.timeIntegration.newton.useModifiedNewton = True
    ss.timeIntegration.newton.relativeTolerance = solver.newton_tolerance
    ss.timeIntegration.generalizedAlpha.spectralRadius = solver.spectral_radius
    ss.timeIntegration.reuseConstantMassMatrix = True
    ss.linearSolver.solverType = exu.LinearSolverType.EigenDense  # a handful of DOF: dense is fastest
    if scenario.discrete_track is not None:  # a rail of beam elements: 1e3-1e4 DOF, banded
        ss.linearSolver.solverType = exu.LinearSolverType.EigenSparse
        # the residual of a 1e3-DOF rail with 1e10 N/m element stiffnesses has a round-off floor of
        # about 1e-7 N: a smaller absolute tolerance never converges at rest
        ss.timeIntegration.newton.absoluteTolerance = max(ss.timeIntegration.newton.absoluteTolerance,
                                                          defaults["solver.discrete_absolute_tolerance"])
    ss.solution.file.write = False
    ss.solution.sensors.writePeriod = solver.step
    return ss


def solve(mbs, scenario: Scenario, items: ModelItems) -> Result:
    """Solve the assembled ``mbs`` and collect every wheel's sensors into a :class:`Result`.

    Raises
    ------
    SimulationError
        When the solver fails or the solution is not finite; the message names the time step.
    """
    solver = scenario.solver
    settings = solver_settings(scenario)
    kind = (exu.DynamicSolverType.GeneralizedAlpha if solver.scheme == "generalized_alpha"
            else exu.DynamicSolverType.RK44)
    start = _time.perf_counter()
    try:
        # a Ctrl-C or SIGTERM stops the solver after its step and raises Interrupted here, never a
        # solver failure (railexu.interrupts)
        with interrupts.solving(mbs), _quiet_allocation_check(getattr(items, "rail", None) is not None):
            ok = mbs.SolveDynamic(settings, solverType=kind)
    except Exception as exc:  # Exudyn raises on Newton failure / NaN
        interrupted = _interrupt_inside(exc)
        if interrupted is not None:  # a KeyboardInterrupt raised inside Exudyn (handlers not ours)
            raise interrupted from None
        ok, reason = False, str(exc).splitlines()[0] if str(exc) else type(exc).__name__
    else:
        reason = "the solver reported failure"
    wall = _time.perf_counter() - start
    if ok:
        stored = _StoredSensors(mbs, solver.step, items.wheels[0].sensors["wheel_displacement"])
        time = stored.time
        wheels = [_history(stored, w, scenario, time) for w in items.wheels]
        ok = all(np.all(np.isfinite(value)) for w in wheels for value in vars(w).values()
                 if isinstance(value, (np.ndarray, float)))
        reason = "the solution is not finite"
    if not ok:
        raise SimulationError(
            f"the {items.contact_model} run diverged at time step {solver.step:g} s ({reason}); "
            f"likely cause: a step too large for the contact stiffness (try a smaller [solver] step) "
            f"or an irregularity far deeper than the static deflection")
    bodies, units = _bodies(stored, items)
    return Result(scenario=scenario, contact_model=items.contact_model, time=time, wheels=wheels,
                  statics=items.wheels[0].statics, track=items.track,
                  profiles=[w.profile for w in items.wheels], wall_time=wall, bodies=bodies, body_units=units,
                  track_receiver=_track_receiver(stored, scenario, items, time))


class _StoredSensors:
    """The sensors' stored data, each read from Exudyn once (every ``GetSensorStoredData`` copies
    the whole record: a coach's node sensor is 815,617 x 20 numbers, read for each of its wheels and
    bodies it cost a second a coach), the rows of the run's samples only.

    A long run's accumulated time ends a hair before endTime, and Exudyn records the end once more
    (815,617 steps of 1e-5 s: a last sample 1.4e-10 s after the one before): that one is dropped.
    """

    def __init__(self, mbs, step: float, time_sensor: int):
        self._mbs = mbs
        self._data: dict[int, np.ndarray] = {}
        time = mbs.GetSensorStoredData(time_sensor)[:, 0]
        keep = np.concatenate([[True], np.diff(time) > 0.5 * step])
        # a slice where it can be one (the usual case: all rows, or all but the repeated last), so
        # that a column is a view, not a gathered copy
        if keep.all():
            self._rows = slice(None)
        elif keep[:-1].all():
            self._rows = slice(0, len(keep) - 1)
        else:
            self._rows = keep
        self.time = np.ascontiguousarray(time[self._rows])

    def data(self, sensor: int) -> np.ndarray:
        """The stored rows of ``sensor`` (column 0 the time)."""
        if sensor not in self._data:
            self._data[sensor] = self._mbs.GetSensorStoredData(sensor)[self._rows]
        return self._data[sensor]

    def column(self, sensor: int, column: int) -> np.ndarray:
        """One column of :meth:`data`, a contiguous copy."""
        return np.ascontiguousarray(self.data(sensor)[:, column])


def _track_receiver(stored: _StoredSensors, scenario: Scenario, items, time: np.ndarray) -> TrackReceiver | None:
    """The discrete track's receiver sensors (None on other tracks or without a [receiver])."""
    rail = getattr(items, "rail", None)
    if rail is None or scenario.receiver is None:
        return None

    def column(name: str) -> np.ndarray:
        return stored.column(rail.sensors[name], 1)

    track = items.track
    rest = items.receiver_rest
    if track.support == "slab":
        from railexu.model.floating_slab import ground_force_per_length

        slab_w, slab_v = column("slab_displacement"), column("slab_velocity")
        return TrackReceiver(time=time, velocity=column("receiver_velocity"),
                             displacement=column("receiver_displacement") - rest["rail"],
                             acceleration=column("receiver_acceleration"),
                             slab_velocity=slab_v, slab_displacement=slab_w - rest["sleeper"],
                             ground_force_per_length=ground_force_per_length(track, track.slab, slab_w, slab_v,
                                                                             rest["sleeper"]),
                             receiver_position=round(rail.receiver_position + track.rail_start, 9),
                             info={"source": "floating slab track sensors (no convolution)",
                                   "requested_position_m": scenario.receiver.position})
    return TrackReceiver(time=time, velocity=column("receiver_velocity"),
                         displacement=column("receiver_displacement") - rest["rail"],
                         acceleration=column("receiver_acceleration"),
                         sleeper_velocity=column("sleeper_velocity"),
                         sleeper_displacement=column("sleeper_displacement") - rest["sleeper"],
                         receiver_position=round(rail.receiver_position + track.rail_start, 9),
                         sleeper_position=round(float(track.sleeper_positions()[rail.receiver_sleeper]) + track.rail_start, 9),
                         info={"source": "discrete track sensors (no convolution)",
                               "requested_position_m": scenario.receiver.position})


@contextlib.contextmanager
def _quiet_allocation_check(quiet: bool):
    """On a discrete track, without Exudyn's warning of memory allocations in every step: its
    Python contact and sensor functions allocate their lists every step by design (the warning
    would print on every run). Restores Exudyn's threshold afterwards."""
    import exudyn.solver as exu_solver

    saved = exu_solver.solverCheckMemoryAllocationsThreshold
    if quiet:
        exu_solver.solverCheckMemoryAllocationsThreshold = float("inf")
    try:
        yield
    finally:
        exu_solver.solverCheckMemoryAllocationsThreshold = saved


def _interrupt_inside(exc: BaseException) -> KeyboardInterrupt | None:
    """The KeyboardInterrupt an Exudyn failure was caused by (its exception chain), or None."""
    seen = set()
    while exc is not None and id(exc) not in seen:
        if isinstance(exc, KeyboardInterrupt):
            return exc
        seen.add(id(exc))
        exc = exc.__cause__ or exc.__context__
    return None


def _history(stored: _StoredSensors, wheel, scenario: Scenario, time: np.ndarray) -> WheelHistory:
    def column(name: str) -> np.ndarray:
        return stored.column(wheel.sensors[name], wheel.columns[name])

    statics = wheel.statics
    rolled = wheel.rolled_start + scenario.speed * time
    eps = wheel.profile(rolled)
    approach = (column("approach") if "approach" in wheel.sensors
                else column("rail_displacement") - column("wheel_displacement"))
    force = (column("contact_force") if "contact_force" in wheel.sensors
             else wheel.force_from_deflection(approach - eps))
    return WheelHistory(
        contact_force=force,
        contact_deflection=approach - eps,
        wheel_displacement=column("wheel_displacement") - statics.wheel,
        wheel_velocity=column("wheel_velocity"),
        rail_displacement=column("rail_displacement") - statics.rail,
        rail_velocity=column("rail_velocity"),
        sleeper_displacement=column("sleeper_displacement") - statics.sleeper,
        sleeper_velocity=column("sleeper_velocity"),
        position=wheel.position_start + scenario.speed * time,
        irregularity=eps,
        slab_power=(scenario.slab.damping * column("sleeper_velocity") ** 2
                    if scenario.support == "slab" else None),
        label=wheel.label,
        static_force=statics.contact_force,
    )


def _bodies(stored: _StoredSensors, items: ModelItems) -> tuple[dict[str, np.ndarray], dict[str, str]]:
    """Every vehicle body sensor's history, keyed ``"vehicle i <quantity>"`` (e.g. ``"vehicle 1
    carbody bounce"``), and the unit of each; bounce and pitch from the static equilibrium (the
    run starts there: its first sample, t = 0, is the static value)."""
    histories, units = {}, {}
    for vehicle in items.vehicles:
        for name, sensor in vehicle.sensors.items():
            key = f"vehicle {vehicle.index + 1} {name}"
            history = np.ascontiguousarray(sensor.values(stored.data(sensor.sensor)))
            histories[key] = history - history[0] if sensor.unit in ("m", "rad") else history
            units[key] = sensor.unit
    return histories, units


def simulate(scenario: Scenario, contact_model: str | None = None, *, jobs: int | None = None) -> Result:
    """Run one contact model of ``scenario`` in a fresh Exudyn system.

    Parameters
    ----------
    scenario : Scenario
        The validated scenario.
    contact_model : str, optional
        ``"nonlinear"``, ``"linear"`` or ``"winkler"``; default: the scenario's (which must not be
        ``"both"`` or ``"all"``).
    jobs : int, optional
        Worker processes for the vehicles of a train (default: ``RAILEXU_JOBS`` or the
        processors, see :func:`railexu.vehicles_apart.jobs_for`).
    """
    contact_model = contact_model or scenario.contact.model
    if contact_model not in ("nonlinear", "linear", "winkler"):
        raise ValueError("simulate runs one contact model: 'nonlinear', 'linear' or 'winkler'")
    track = resolve_track(scenario)
    return _run_vehicles_apart(scenario, contact_model, track, wheel_profiles(scenario, track), jobs)


def simulate_all(scenario: Scenario, track: TwoDofTrack | None = None, *,
                 jobs: int | None = None) -> dict[str, Result]:
    """Every contact model the scenario asks for (both for ``"both"``), keyed by model name.

    ``track`` defaults to :func:`resolve_track` of the scenario; ``jobs`` as :func:`simulate`.
    """
    track = track or resolve_track(scenario)
    profiles = wheel_profiles(scenario, track)
    return {model: _run_vehicles_apart(scenario, model, track, profiles, jobs) for model in scenario.contact.models}


def _run_vehicles_apart(scenario: Scenario, contact_model: str, track: TwoDofTrack | DiscreteTrack,
                        profiles: list[ProfileSignal], jobs: int | None = None) -> Result:
    """One contact model: on a discrete track the whole train in one system (the wheels interact
    through the rail); on per-wheel tracks each vehicle in a system of its own, in parallel
    processes (:func:`railexu.vehicles_apart.run_vehicles_apart`)."""
    from railexu.vehicles_apart import run_vehicles_apart

    if isinstance(track, DiscreteTrack):  # one rail for the whole train: one system
        mbs = exu.SystemContainer().AddSystem()
        items = _build_on_discrete_track(mbs, scenario, contact_model, track, profiles)
        mbs.Assemble()
        return solve(mbs, scenario, items)
    return run_vehicles_apart(scenario, contact_model, track, profiles, jobs=jobs)
