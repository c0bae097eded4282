"""``[output]``: what a run stores of its time histories, at which sample rate, in which format.

Only what is *stored* is affected: every metric (summary.json, the terminal) is computed from the
full-rate signals of the solver, whatever is stored.

- ``sample_rate`` (Hz): stored histories are low-pass filtered (anti-alias FIR,
  :mod:`railexu.post.decimate`) and decimated from the solver rate 1/step by an integer q.
  Default: at least ``defaults["output.sample_rate"]`` = 20 kHz, the solver rate divided by the
  largest integer that keeps it there (exactly 20 kHz at the usual 1e-5 s step: pass band flat to
  8 kHz, above the 5 kHz the receiver kernel covers); ``"solver"``: the full solver rate (no filter);
  a number must divide the solver rate by an integer.
- ``channels``: the per-wheel quantities stored (:data:`CHANNELS`); default the columns of
  time_history.csv as they have always been, ``"all"`` adds the sleeper velocity, the wheel's
  position and the irregularity under it.
- ``format``: ``"csv"`` (default: one time_history*.csv per wheel, as before) or ``"hdf5"`` (one
  ``histories.h5`` per run: every contact model, wheel and channel, units as attributes).
- ``figures``: true (default) draws the run's PNG figures; false writes only tables and summary.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from railexu.defaults import defaults
from railexu.errors import ScenarioError
from railexu.scenario.keys import from_defaults, input_keys
from railexu.scenario.reader import _Table

#: Every per-wheel channel a run can store: the :class:`railexu.simulation.WheelHistory` field,
#: its CSV column (the unit in the name), its unit and what it is.
CHANNELS: dict[str, tuple[str, str, str]] = {
    "contact_force": ("contact_force_N", "N", "wheel-rail contact force, compression positive"),
    "contact_deflection": ("contact_deflection_m", "m", "total contact deflection (approach) delta"),
    "wheel_displacement": ("wheel_displacement_m", "m", "wheel displacement from static equilibrium, upward"),
    "wheel_velocity": ("wheel_velocity_m_s", "m/s", "wheel velocity, upward"),
    "rail_displacement": ("rail_displacement_m", "m", "rail displacement from static equilibrium, upward"),
    "rail_velocity": ("rail_velocity_m_s", "m/s", "rail velocity under the wheel, upward"),
    "sleeper_displacement": ("sleeper_displacement_m", "m", "sleeper displacement from static equilibrium, upward"),
    "slab_power": ("slab_power_W", "W", "power the slab damper sends to the ground, c*v^2"),
    "sleeper_velocity": ("sleeper_velocity_m_s", "m/s", "sleeper velocity, upward"),
    "position": ("position_m", "m", "the wheel's position along the track"),
    "irregularity": ("irregularity_m", "m", "radius reduction epsilon under the wheel"),
}

#: The channels of time_history.csv as it has always been (slab_power only on the slab).
DEFAULT_CHANNELS = ["contact_force", "contact_deflection", "wheel_displacement", "wheel_velocity",
                    "rail_displacement", "rail_velocity", "sleeper_displacement", "slab_power"]

FORMATS = ["csv", "hdf5"]


@dataclass(kw_only=True)
class Output:
    """``[output]``: the stored time histories (see the module docstring).

    Attributes
    ----------
    sample_rate : float or None
        Sample rate of the stored histories, Hz, resolved against the solver step when parsed
        (None: the default rule, resolved when the run is written).
    channels : list of str or None
        Names from :data:`CHANNELS`, in storing order (None: :data:`DEFAULT_CHANNELS`).
    format : str
        ``"csv"`` or ``"hdf5"``.
    figures : bool
        Whether the run draws its figures (PNG); false leaves only the tables, the histories and
        summary.json (the figures cost more than the tables: a parameter study or a long train).
    """

    sample_rate: float | None = None
    channels: list[str] | None = None
    format: str = from_defaults("output.format")
    figures: bool = True

    def channels_for(self, support: str) -> list[str]:
        """The stored channels on a track of ``support`` (``slab_power`` only on the slab)."""
        names = DEFAULT_CHANNELS if self.channels is None else self.channels
        return [n for n in names if n != "slab_power" or support == "slab"]

    def rate_for(self, step_s: float) -> float:
        """The stored sample rate, Hz, for a solver step ``step_s`` (the default rule when None)."""
        return default_sample_rate(step_s) if self.sample_rate is None else self.sample_rate


def decimation_factor(step_s: float, rate_Hz: float) -> int:
    """q = (1/step_s)/rate_Hz, an integer >= 1 (the rate is one :func:`parse_output` accepted)."""
    return max(1, round(1.0 / (step_s * rate_Hz)))


def default_sample_rate(step_s: float) -> float:
    """The default stored rate, Hz: the solver rate divided by the largest integer q that keeps it at
    or above ``defaults["output.sample_rate"]`` (the full rate when that is already below)."""
    solver_rate = 1.0 / step_s
    q = max(1, int(solver_rate / float(defaults["output.sample_rate"]) + 1e-9))
    return solver_rate / q


def parse_output(table: Any, step_s: float, support: str) -> Output:
    """Validate ``[output]`` (a missing section is the defaults) for a solver step ``step_s`` (s) and
    the track's ``support`` (``"ballast"`` or ``"slab"``)."""
    t = _Table({} if table is None else table, "output", input_keys(Output))
    return Output(sample_rate=_sample_rate(t, step_s), channels=_channels(t, support),
                  format=t.choice("format", FORMATS, defaults["output.format"]),
                  figures=t.boolean("figures", True))


def _sample_rate(t: _Table, step_s: float) -> float:
    solver_rate = 1.0 / step_s
    if not t.has("sample_rate"):
        return default_sample_rate(step_s)
    value = t.table["sample_rate"]
    if value == "solver":
        return solver_rate
    options = ", ".join(f"{solver_rate / d:g}" for d in (1, 2, 4, 5, 10, 20))
    allowed = (f'"solver" or a rate (Hz) that divides the solver rate {solver_rate:g} Hz ([solver] step = '
               f"{step_s:g} s) by an integer, e.g. {options}")
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0.0:
        raise ScenarioError(t.path("sample_rate"), value, allowed)
    ratio = solver_rate / float(value)
    q = round(ratio)
    if q < 1 or abs(ratio - q) > 1e-9 * ratio:
        raise ScenarioError(t.path("sample_rate"), value, allowed)
    return solver_rate / q


def _channels(t: _Table, support: str) -> list[str]:
    every = [n for n in CHANNELS if n != "slab_power" or support == "slab"]
    if not t.has("channels"):
        return [n for n in DEFAULT_CHANNELS if n in every]
    value = t.table["channels"]
    if value == "all":
        return every
    names = ", ".join(f'"{n}"' for n in every)
    allowed = f'"all" or a list of distinct channel names from {names}'
    if not isinstance(value, list) or not value or not all(isinstance(v, str) for v in value) \
            or len(set(value)) != len(value):
        raise ScenarioError(t.path("channels"), value, allowed)
    for name in value:
        if name == "slab_power" and support != "slab":
            raise ScenarioError(t.path("channels"), value, '"slab_power" only with [track] support = "slab"')
        if name not in CHANNELS:
            raise ScenarioError(t.path("channels"), value, f'unknown channel "{name}"; {allowed}')
    return list(value)
