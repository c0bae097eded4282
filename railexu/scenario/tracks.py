"""The ``[track]`` dataclasses of a rail on pads, sleepers and ballast: the continuous and the
discretely supported track, sharing one base (:class:`SupportedRail`) that holds the rail, pad,
sleeper and ballast keys once.

``[track] model`` picks the class: ``"two_dof"`` (:class:`railexu.scenario.sections.TwoDofTrack`),
``"continuous"`` (:class:`ContinuousTrack`) or ``"discrete"`` (:class:`DiscreteTrack`). The
physics live elsewhere: :mod:`railexu.track.receptance` (continuous), :mod:`railexu.track.discrete`
(the periodic-support solution) and :mod:`railexu.model.discrete_track` (the Exudyn model).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from railexu.scenario.keys import from_defaults


@dataclass(kw_only=True)
class FloatingSlab:
    """A continuous concrete slab on a resilient bearing, per rail, SI units: ``[track.slab]`` of a
    discrete track with ``support = "slab"`` (the physics in :mod:`railexu.track.slab` and
    :mod:`railexu.model.floating_slab`).

    Attributes
    ----------
    slab_bending_stiffness : float
        E*I of the slab's share under one rail, N m^2.
    slab_mass_per_length : float
        Slab mass per metre under one rail, kg/m.
    bearing_stiffness : float
        Bearing stiffness per metre of slab under one rail, N/m^2 (N/m per m).
    bearing_loss_factor : float or None
        Bearing loss factor, 1 (or give ``bearing_damping``).
    bearing_damping : float or None
        Bearing viscous damping per metre, N s/m^2.
    slab_loss_factor : float
        Loss factor of the slab's bending stiffness, 1.
    slab_length : float or None
        Length of one slab segment, m, a whole number of sleeper spacings (segments free at their
        ends, joined only through the rail); None: one slab over the whole track.
    elements_per_span : int
        Slab beam elements per pad spacing in the Exudyn model (even, so that pads sit on nodes).
    loss_reference_frequency : float or None
        Frequency at which the bearing's and the slab's loss factors become viscous dampers, Hz;
        None: the mass-spring-mass resonance ``sqrt(k_bearing / m_slab) / (2 pi)``, where the
        bearing's damping matters most (the track's 500 Hz would leave the slab nearly undamped
        at 10-100 Hz: an equivalent loss factor of eta f / 500 Hz).
    """

    slab_bending_stiffness: float
    slab_mass_per_length: float
    bearing_stiffness: float
    bearing_loss_factor: float | None = None
    bearing_damping: float | None = None
    slab_loss_factor: float = 0.0
    slab_length: float | None = None
    elements_per_span: int = 4
    loss_reference_frequency: float | None = None

    @property
    def reference_frequency(self) -> float:
        """The frequency at which loss factors become viscous dampers, Hz."""
        if self.loss_reference_frequency is not None:
            return float(self.loss_reference_frequency)
        return math.sqrt(self.bearing_stiffness / self.slab_mass_per_length) / (2.0 * math.pi)

    def bearing_viscous_damping(self, track: object = None) -> float:
        """Bearing damper of the time-domain model, N s/m^2 (``track`` unused, kept for symmetry)."""
        if self.bearing_damping is not None:
            return float(self.bearing_damping)
        return (self.bearing_loss_factor or 0.0) * self.bearing_stiffness / (2.0 * math.pi * self.reference_frequency)

    def slab_stiffness_damping(self, track: object = None) -> float:
        """Stiffness-proportional slab damping beta of the time-domain model, s."""
        return self.slab_loss_factor / (2.0 * math.pi * self.reference_frequency)

    def bearing_dynamic_stiffness(self, track: object, omega, *, hysteretic: bool = False) -> np.ndarray:
        """Bearing dynamic stiffness per metre, N/m^2, ``exp(i omega t)``."""
        omega = np.asarray(omega, dtype=float)
        if hysteretic and self.bearing_damping is None:
            return self.bearing_stiffness * (1.0 + 1j * (self.bearing_loss_factor or 0.0) * np.sign(omega))
        return self.bearing_stiffness + 1j * omega * self.bearing_viscous_damping(track)



@dataclass(kw_only=True)
class SupportedRail:
    """A rail on two-layer supports (pad, sleeper mass, ballast), per rail: the keys every track
    model with a real rail shares (a scenario that switches ``model`` keeps them, ``beam`` included).

    Stiffnesses and dampers are per rail seat (one sleeper); a continuous support is that divided
    by ``sleeper_spacing``. Exactly one of ``*_loss_factor`` and ``*_damping`` is given per layer.

    Attributes
    ----------
    beam : str
        The rail's beam theory, the same key for every track model: ``"euler"`` (Euler-Bernoulli)
        or ``"timoshenko"`` (shear and rotary inertia: ``rail_shear_stiffness``,
        ``rail_rotary_inertia``).
    rail_bending_stiffness : float
        E*I of the rail, N m^2.
    rail_mass_per_length : float
        Rail mass per unit length, kg/m.
    rail_loss_factor : float
        Rail material loss factor, 1.
    rail_shear_stiffness : float or None
        kappa*G*A of the rail for the Timoshenko beam, N.
    rail_rotary_inertia : float or None
        rho*I, rotary inertia per unit length for the Timoshenko beam, kg m.
    pad_stiffness : float
        Pad stiffness per rail seat, N/m.
    pad_loss_factor : float or None
        Pad loss factor, 1 (or give ``pad_damping``).
    pad_damping : float or None
        Pad viscous damping per rail seat, N s/m.
    sleeper_mass : float
        Sleeper mass per rail (half a sleeper), kg.
    sleeper_spacing : float
        Sleeper spacing d, m.
    ballast_stiffness : float
        Ballast stiffness per rail seat, N/m.
    ballast_loss_factor : float or None
        Ballast loss factor, 1 (or give ``ballast_damping``).
    ballast_damping : float or None
        Ballast viscous damping per rail seat, N s/m.
    """

    beam: str = from_defaults("track.beam")
    rail_bending_stiffness: float
    rail_mass_per_length: float
    rail_loss_factor: float = 0.0
    rail_shear_stiffness: float | None = None
    rail_rotary_inertia: float | None = None
    pad_stiffness: float
    pad_loss_factor: float | None = None
    pad_damping: float | None = None
    sleeper_mass: float
    sleeper_spacing: float
    ballast_stiffness: float
    ballast_loss_factor: float | None = None
    ballast_damping: float | None = None

    def supported_rail_values(self) -> dict:
        """The shared keys' values (to make another track model of the same rail and supports)."""
        import dataclasses

        return {f.name: getattr(self, f.name) for f in dataclasses.fields(SupportedRail)}


@dataclass(kw_only=True)
class ContinuousTrack(SupportedRail):
    """An infinite rail on a continuous two-layer support (pad, sleeper mass, ballast), per rail.

    Stiffnesses are per rail seat; the support per unit length is that divided by ``sleeper_spacing``.
    Losses are hysteretic: a stiffness k becomes k*(1 + i*loss_factor). A given viscous damping c is
    turned into the equivalent loss factor c*omega/k at each frequency. The rail, pad, sleeper and
    ballast keys are those of :class:`SupportedRail`.

    Attributes
    ----------
    loss_transition_frequency : float
        f_t, Hz: every loss factor acts as eta*tanh(f/f_t), a real stiffness at 0 Hz; 0 gives the
        textbook eta*sign(f) (see :mod:`railexu.track.receptance`).
    """

    #: ``[track]`` keys that are not fields (see :class:`railexu.scenario.sections.TwoDofTrack`).
    ALTERNATIVE_KEYS: ClassVar[dict[str, str]] = {"model": "Scenario.continuous_track",
                                                  "support": "Scenario.support"}

    loss_transition_frequency: float = from_defaults("track.loss_transition_frequency")


def default_elements_per_span(beam: str) -> int:
    """Rail elements per sleeper span a discrete track of ``beam`` has unless given (the
    Timoshenko element converges more slowly: 12 per span for 0.2 dB to 3 kHz, where the Euler
    element needs 4 for 0.02 dB)."""
    from railexu.defaults import defaults

    key = "track.timoshenko_elements_per_span" if beam == "timoshenko" else "track.elements_per_span"
    return int(defaults[key])


@dataclass(kw_only=True)
class DiscreteTrack(SupportedRail):
    """A finite rail on discrete supports (pad, sleeper mass, ballast) every ``sleeper_spacing``,
    per rail, that every wheel of the train runs on (:mod:`railexu.model.discrete_track`).

    The rail, pad, sleeper and ballast keys are those of :class:`SupportedRail`. The rail runs
    from ``rail_start`` to ``rail_start + sleepers * sleeper_spacing`` in the scenario's coordinate
    (that of ``[bogie] start`` / ``[train] leading_axle_position``); in the rail's own coordinate
    x (0 at its start) the sleepers sit at x = (n + 1/2) d, n = 0 .. sleepers - 1, so both ends are
    free, d/2 beyond the first and last sleeper. Loss factors become viscous dampers at
    ``loss_reference_frequency`` (``c = eta k / (2 pi f_r)``; the rail's a stiffness-proportional
    damping ``beta = eta_rail / (2 pi f_r)``); given dampers are used as they are.

    Attributes
    ----------
    support : str
        What carries the rail's pads: ``"ballast"`` (sleepers, each a mass on a spring-damper to the
        fixed ground) or ``"slab"`` (a floating slab, :attr:`slab`, on a bearing to rigid ground;
        the sleeper and ballast keys then describe the ballasted track its insertion loss is
        measured against).
    slab : FloatingSlab or None
        The slab and its bearing (``[track.slab]``), with ``support = "slab"`` only.
    sleepers : int or None
        Number of sleepers (given as ``sleepers``, or ``length`` in m rounded up to whole spans;
        None before the scenario sizes it to the run, see :func:`railexu.scenario.parse_scenario`).
    rail_start : float or None
        Position of the rail's start in the scenario's coordinate, m (None: before the scenario
        places it, ``end_clearance`` behind the last wheel at t = 0).
    end_clearance : float
        Least distance of every wheel (over the whole run) and of the receiver from a rail end, m.
    elements_per_span : int or None
        Rail beam elements per sleeper span (even, so that the sleepers and the midspans sit on
        beam nodes); None: the default of the rail's beam theory, ``defaults["track.elements_per_span"]``
        (Euler, 4) or ``defaults["track.timoshenko_elements_per_span"]`` (Timoshenko, 12), set
        when the track is made.
    loss_reference_frequency : float
        f_r, Hz: where a loss factor equals the viscous damper that replaces it.
    contact_coupling : str
        How the wheels' contacts enter the solver: ``"implicit"`` (in the Newton iteration),
        ``"predicted"`` (loads set once per step from the predicted state, several times faster) or
        ``"auto"`` (predicted for steps up to ``defaults["track.predicted_max_step"]`` with the
        generalized-alpha scheme, else implicit); see :mod:`railexu.model.discrete_predicted`.
    """

    #: ``[track]`` keys that are not fields: ``model`` picks the class, ``length`` gives ``sleepers``.
    ALTERNATIVE_KEYS: ClassVar[dict[str, str]] = {"model": "Scenario.discrete_track", "length": "sleepers"}

    support: str = from_defaults("track.discrete_support")
    slab: FloatingSlab | None = None
    sleepers: int | None = None
    rail_start: float | None = None
    end_clearance: float = from_defaults("track.end_clearance")
    elements_per_span: int | None = None
    loss_reference_frequency: float = from_defaults("track.loss_reference_frequency")
    contact_coupling: str = from_defaults("track.contact_coupling")

    def __post_init__(self) -> None:
        if self.elements_per_span is None:
            self.elements_per_span = default_elements_per_span(self.beam)

    def coupling_for(self, step: float, scheme: str) -> str:
        """The contact coupling a run with time step ``step`` (s) and ``scheme`` uses."""
        from railexu.defaults import defaults

        if self.contact_coupling != "auto":
            return self.contact_coupling
        fine = step <= float(defaults["track.predicted_max_step"]) * (1.0 + 1e-9)
        return "predicted" if fine and scheme == "generalized_alpha" else "implicit"

    @property
    def length(self) -> float:
        """Rail length of the finite model, m."""
        return self.sleepers * self.sleeper_spacing

    def sleeper_positions(self):
        """Sleeper positions in the rail's coordinate (0 at its start), m (numpy array)."""
        import numpy as np

        return (np.arange(self.sleepers) + 0.5) * self.sleeper_spacing

    def _viscous(self, stiffness: float, loss: float | None, damping: float | None) -> float:
        if damping is not None:
            return float(damping)
        return (loss or 0.0) * stiffness / (2.0 * math.pi * self.loss_reference_frequency)

    @property
    def pad_viscous_damping(self) -> float:
        """Pad damper of the time-domain model, N s/m per seat."""
        return self._viscous(self.pad_stiffness, self.pad_loss_factor, self.pad_damping)

    @property
    def ballast_viscous_damping(self) -> float:
        """Ballast damper of the time-domain model, N s/m per seat."""
        return self._viscous(self.ballast_stiffness, self.ballast_loss_factor, self.ballast_damping)

    @property
    def rail_stiffness_damping(self) -> float:
        """Stiffness-proportional rail damping beta of the time-domain model, s."""
        return self.rail_loss_factor / (2.0 * math.pi * self.loss_reference_frequency)

    @property
    def static_seat_stiffness(self) -> float:
        """Pad and ballast in series, N/m per seat."""
        kp, kb = self.pad_stiffness, self.ballast_stiffness
        return kp * kb / (kp + kb)

    def to_rail(self, position: float) -> float:
        """The rail's own coordinate (0 at its start) of a scenario position, m."""
        return float(position) - (self.rail_start or 0.0)

    def continuous_equivalent(self, *, viscous: bool = False) -> ContinuousTrack:
        """The continuous track of the same rail and supports (the support smeared over d);
        ``viscous``: with the time-domain model's viscous pad and ballast dampers in place of the
        loss factors (the same damping model, so that only the discreteness of the support differs)."""
        continuous = ContinuousTrack(**self.supported_rail_values())
        if viscous:
            continuous.pad_loss_factor = continuous.ballast_loss_factor = None
            continuous.pad_damping, continuous.ballast_damping = self.pad_viscous_damping, self.ballast_viscous_damping
        return continuous
