"""Where the linearised Hertz contact stops being valid: the study, and the rule a run summary uses.

The linearised contact F = F0 + C_H (delta - delta0) is the tangent of F = K_H delta^1.5 at the
static deflection delta0. It is exact for vanishing irregularities and drifts away from the
nonlinear Hertz law as the dynamic deflection grows to a fraction of delta0. While the wheel stays
in contact the tangent lies below the convex Hertz curve and the linear model under-predicts the
peak force (by up to about 5 % in the study); once the roughness is large enough for the wheel to
lose contact, the linear contact pulls in tension instead, the nonlinear wheel lands on a soft
(small-delta) contact, and the linear model over-predicts the peak force, by more and more.

The study (:func:`run_study`, driven by ``validation/study_linear_validity.py``) runs the nonlinear
and the linear model side by side on random roughness scaled to a target RMS = ratio * delta0, over
a grid of ratios and speeds, a few seeds per point, and records per point:

- ``peak_force_ratio``: max F (nonlinear) / max F (linear), the total contact force;
- ``dynamic_peak_ratio``: the same for the peak dynamic force, max F - F0;
- ``rms_dynamic_force_ratio``: RMS(F - F0) nonlinear / linear;
- ``time_fraction_out_of_contact`` (nonlinear, F == 0) and ``time_fraction_in_tension`` (linear,
  F < 0);
- ``peak_force_error``: the mean over the seeds of |peak_force_ratio - 1| (the criterion);
- the linear run's own RMS dynamic force / F0.

The rule (:func:`linear_validity`) compares a run's roughness RMS / delta0 with
:data:`THRESHOLD_RMS_OVER_DELTA0`, the ratio at which the linear peak force is 10 % off at the
worst speed of the study; :func:`linear_run_warning` is what the run summary calls (it also warns
when the linear run itself went into tension, whatever the profile).

Only the study imports the simulation (and so Exudyn), inside :func:`run_point`: the rule itself
is plain Python and cheap to import.
"""
from __future__ import annotations

import copy
import math
import tomllib
from dataclasses import dataclass, field
from typing import Any, Callable, Iterable

import numpy as np

# --------------------------------------------------------------------------------------------------
# The rule. Every number below comes from ONE run of the study; re-run it and update them together
# (study.json lists them under "constants"):
#
#   PYTHONPATH=. python validation/study_linear_validity.py railexu-results/linear_validity
#
# Study of 2026-12-13, 2 workers, 150 s: built-in single-wheel scenario (907 kg wheel, W = 39.2 kN,
# F0 = 48.1 kN, delta0 = 63.95 um, C_H = 1.13e9 N/m, 2-DOF ballasted track) with wheel roughness from
# the CNOSSOS cast-iron tread-braked spectrum (3 mm to 0.5 m, 16 lines/band, analytic contact filter)
# scaled to RMS = ratio*delta0; 12 ratios 0.01..1 (log) x 50/100/150/200 km/h x 8 seeds (101..108);
# 0.55 s per run, the first 0.05 s (start-up transient) left out; step 2e-5 s (3 seeds at 150 and
# 200 km/h re-run at 1e-5 s: peak force ratios within 1.8e-3). Criterion: the mean over the seeds of
# |max F nonlinear / max F linear - 1| reaches PEAK_FORCE_TOLERANCE, interpolated linearly in
# log(ratio); the threshold is the smallest over the speeds (150 km/h). Resampling the seeds
# (bootstrap, 1000 draws) puts it between 0.31 and 0.50 (5 %-95 %). 50 km/h stays below 10 % up to
# RMS = delta0 (9.5 % there). Tension (linear) appears from 0.12 and loss of contact (nonlinear) from
# 0.19 at 100-200 km/h; single realisations are 10 % off from about 0.19.
# The threshold depends on the spectrum's shape: the same study on rail roughness at the ISO 3095
# limit (--spectrum iso3095_limit --surface rail), whose RMS sits at long wavelengths that the wheel
# follows, finds 0.80 (200 km/h; not reached by 1 at 50-150 km/h). The cast-iron value is kept as
# the (conservative) rule; tension in a linear run (captured by the run itself) flags the rest.
# --------------------------------------------------------------------------------------------------

#: Relative error of the linear model's peak contact force that marks the end of its validity.
PEAK_FORCE_TOLERANCE = 0.10

#: Roughness RMS / delta0 at which the linear model's peak force is PEAK_FORCE_TOLERANCE off
#: (worst speed of the study, 150 km/h). From the study of 2026-12-13; see the comment block above.
THRESHOLD_RMS_OVER_DELTA0 = 0.3796

#: The same crossing per speed (km/h -> RMS/delta0; nan: not reached up to RMS = delta0).
THRESHOLD_BY_SPEED: dict[float, float] = {50.0: float("nan"), 100.0: 0.6461, 150.0: 0.3796, 200.0: 0.6534}

#: Worst over the speeds of the mean |peak force ratio - 1| against RMS/delta0 (study of 2026-12-13),
#: (RMS/delta0, error) pairs, ascending, made non-decreasing (running maximum).
PEAK_ERROR_ENVELOPE: tuple[tuple[float, float], ...] = (
    (0.01, 0.00077), (0.0152, 0.00167), (0.0231, 0.00353), (0.03511, 0.0072), (0.05337, 0.01395),
    (0.08111, 0.02488), (0.12328, 0.03913), (0.18738, 0.04914), (0.2848, 0.05837), (0.43288, 0.11902),
    (0.65793, 0.17996), (1.0, 0.22101))

#: The study that set the numbers above (its parameters: railexu.linear_validity.StudySettings
#: with the grid of validation/study_linear_validity.py FULL).
STUDY: dict[str, Any] = {
    "date": "2026-12-13", "script": "validation/study_linear_validity.py",
    "scenario": "built-in single-wheel scenario (railexu/data/harmonic.toml)", "spectrum": "cnossos_wheel_cast_iron",
    "surface": "wheel", "contact_filter": "analytic", "wavelengths_m": (0.003, 0.5),
    "ratios": "12, log 0.01..1", "speeds_kmh": (50.0, 100.0, 150.0, 200.0), "seeds": tuple(range(101, 109)),
    "duration_s": 0.55, "settle_s": 0.05, "step_s": 2e-5, "threshold_bootstrap_q05_q95": (0.31, 0.50),
    "first_tension_rms_over_delta0": 0.12, "first_contact_loss_rms_over_delta0": 0.19,
}

#: Where the rule comes from, for the warning text.
REFERENCE = "railexu linear-validity study, validation/study_linear_validity.py"


def expected_peak_force_error(rms_over_delta0: float) -> float:
    """The study's worst-speed mean |peak force ratio - 1| at this RMS/delta0 (log-linear
    interpolation of :data:`PEAK_ERROR_ENVELOPE`, held at the end values outside the studied range;
    never decreases with the ratio)."""
    if not PEAK_ERROR_ENVELOPE:
        return float("nan")
    x = np.log([p[0] for p in PEAK_ERROR_ENVELOPE])
    y = np.array([p[1] for p in PEAK_ERROR_ENVELOPE])
    return float(np.interp(math.log(max(rms_over_delta0, 1e-300)), x, y))


def linear_validity(rms_over_delta0: float) -> dict[str, Any]:
    """Whether the linearised contact is valid for a roughness of this RMS / static deflection.

    Parameters
    ----------
    rms_over_delta0 : float
        RMS of the irregularity eps (as the run uses it, after any contact filter) over the static
        contact deflection delta0.

    Returns
    -------
    dict
        ``valid`` (bool: ratio <= threshold), ``rms_over_delta0``, ``threshold``
        (:data:`THRESHOLD_RMS_OVER_DELTA0`), ``tolerance`` (:data:`PEAK_FORCE_TOLERANCE`),
        ``expected_peak_force_error`` (worst speed of the study, interpolated) and ``margin``
        (threshold / ratio: > 1 inside the valid range).
    """
    x = float(rms_over_delta0)
    if not (x >= 0.0 and math.isfinite(x)):
        raise ValueError(f"rms_over_delta0 must be a finite number >= 0, got {rms_over_delta0!r}")
    return {
        "valid": bool(x <= THRESHOLD_RMS_OVER_DELTA0),
        "rms_over_delta0": x,
        "threshold": THRESHOLD_RMS_OVER_DELTA0,
        "tolerance": PEAK_FORCE_TOLERANCE,
        "expected_peak_force_error": expected_peak_force_error(x),
        "margin": THRESHOLD_RMS_OVER_DELTA0 / x if x > 0.0 else math.inf,
    }


def warning_text(rms_m: float, static_deflection_m: float, time_in_tension_s: float = 0.0) -> str | None:
    """The warning for a linear run, or None when it lies inside the valid range.

    Parameters
    ----------
    rms_m : float
        RMS of the irregularity the run used, m (the largest over the wheels).
    static_deflection_m : float
        Static contact deflection delta0, m.
    time_in_tension_s : float
        Time the linear contact force was negative, s (any tension means the real contact is lost).
    """
    v = linear_validity(rms_m / static_deflection_m)
    if v["valid"] and time_in_tension_s <= 0.0:
        return None
    parts = []
    if not v["valid"]:
        beyond = v["rms_over_delta0"] > PEAK_ERROR_ENVELOPE[-1][0] if PEAK_ERROR_ENVELOPE else False
        parts.append(f"roughness RMS {rms_m * 1e6:.3g} um is {v['rms_over_delta0']:.3g} x the static contact "
                     f"deflection ({static_deflection_m * 1e6:.3g} um), above the {v['threshold']:.2g} x at "
                     f"which the linearised Hertz contact gets the peak force {100 * v['tolerance']:.0f} % wrong "
                     f"({'more than' if beyond else 'about'} {100 * v['expected_peak_force_error']:.0f} % "
                     f"expected here)")
    if time_in_tension_s > 0.0:
        parts.append(f"the linear contact is in tension for {time_in_tension_s * 1e3:.3g} ms "
                     f"(the wheel would lose contact)")
    return ("warning: linear contact outside its valid range: " + "; ".join(parts)
            + f"; use the nonlinear model [{REFERENCE}]")


def linear_run_warning(result) -> str | None:
    """The run summary's warning for a linear run (None for a nonlinear run or a valid one).

    ``result`` is a :class:`railexu.simulation.Result`; uses its profiles' ``info["rms_m"]``, the
    static deflection and the time in tension of its metrics (over the settled run when a run's
    analysis has put it in ``result.extra``, else over the whole run).
    """
    if result.contact_model != "linear":
        return None
    rms = max(float(p.info.get("rms_m", 0.0)) for p in result.profiles)
    settled = getattr(result, "extra", {})
    tension = float(settled.get("time_in_tension_s", result.metrics().get("time_in_tension_s", 0.0)))
    return warning_text(rms, result.statics.deflection, tension)


# --------------------------------------------------------------------------------------------------
# The study
# --------------------------------------------------------------------------------------------------

#: Columns of the study's CSV (one row per speed and RMS/delta0, means over the seeds unless named).
COLUMNS = [
    "speed_kmh", "rms_over_delta0", "rms_m", "delta0_m", "static_force_N", "seeds",
    "peak_force_ratio", "peak_force_ratio_std", "peak_force_ratio_min", "peak_force_ratio_max",
    "peak_force_error", "dynamic_peak_ratio", "rms_dynamic_force_ratio",
    "time_fraction_out_of_contact", "time_fraction_in_tension",
    "nonlinear_max_force_N", "linear_max_force_N", "linear_min_force_N",
    "linear_rms_dynamic_force_over_F0",
]


@dataclass(kw_only=True)
class StudySettings:
    """What the study runs; the defaults are the ones behind :data:`THRESHOLD_RMS_OVER_DELTA0`.

    Attributes
    ----------
    ratios : list of float
        Roughness RMS / delta0 values.
    speeds_kmh : list of float
        Train speeds, km/h.
    seeds : list of int
        Random seeds of the roughness (each point is averaged over them).
    duration, settle, step : float
        Simulated time, start-up time left out of the metrics, time step; s.
    spectrum, surface : str
        The built-in roughness spectrum and the surface it is on (``"wheel"`` or ``"rail"``).
    min_wavelength, max_wavelength : float
        Wavelength range synthesised, m.
    contact_filter : str
        ``"none"``, ``"analytic"`` or ``"cnossos"`` (applied before scaling to the target RMS).
    base : dict or None
        Scenario data (as from TOML) whose vehicle, track and contact are used; None: the built-in
        single-wheel scenario (railexu/data/harmonic.toml).
    """

    ratios: list[float] = field(default_factory=lambda: list(np.logspace(-2.0, 0.0, 10)))
    speeds_kmh: list[float] = field(default_factory=lambda: [50.0, 100.0, 150.0, 200.0])
    seeds: list[int] = field(default_factory=lambda: [101, 102, 103, 104, 105, 106])
    duration: float = 0.55
    settle: float = 0.05
    step: float = 2e-5
    spectrum: str = "cnossos_wheel_cast_iron"
    surface: str = "wheel"
    min_wavelength: float = 0.003
    max_wavelength: float = 0.5
    contact_filter: str = "analytic"
    base: dict | None = None

    def to_dict(self) -> dict[str, Any]:
        return {"ratios": [float(r) for r in self.ratios], "speeds_kmh": [float(v) for v in self.speeds_kmh],
                "seeds": list(self.seeds), "duration_s": self.duration, "settle_s": self.settle,
                "step_s": self.step, "spectrum": self.spectrum, "surface": self.surface,
                "min_wavelength_m": self.min_wavelength, "max_wavelength_m": self.max_wavelength,
                "contact_filter": self.contact_filter,
                "base": "built-in single-wheel scenario" if self.base is None else "given"}


def _base_data(settings: StudySettings) -> dict:
    if settings.base is not None:
        return copy.deepcopy(settings.base)
    from railexu.defaults import harmonic_scenario_path

    with open(harmonic_scenario_path(), "rb") as f:
        return tomllib.load(f)


def point_scenario(settings: StudySettings, speed_kmh: float, seed: int):
    """The scenario of one run of the study: the base with the speed, solver and random profile."""
    from railexu.scenario import parse_scenario

    data = _base_data(settings)
    vehicle = data.setdefault("vehicle", {})
    vehicle.pop("speed", None)
    vehicle["speed_kmh"] = float(speed_kmh)
    data.setdefault("solver", {}).update(duration=settings.duration, step=settings.step)
    data["contact"]["model"] = "both"
    data.pop("bogie", None)
    data["profile"] = {"contact_filter": settings.contact_filter,
                       "component": [{"kind": "random", "spectrum": settings.spectrum,
                                      "surface": settings.surface, "seed": int(seed),
                                      "min_wavelength": settings.min_wavelength,
                                      "max_wavelength": settings.max_wavelength}]}
    return parse_scenario(data)


def scaled_profile(profile, target_rms: float):
    """A copy of a ProfileSignal scaled to the RMS ``target_rms`` (m); harmonics dropped."""
    from railexu.profiles.signal import ProfileSignal

    rms = float(np.sqrt(np.mean(profile.radius_reduction ** 2)))
    if rms <= 0.0:
        raise ValueError("cannot scale a zero profile to a target RMS")
    k = target_rms / rms
    info = copy.deepcopy(profile.info)
    info.update(rms_m=rms * k, scaled_by=k, unscaled_rms_m=rms)
    return ProfileSignal(position=profile.position.copy(), radius_reduction=profile.radius_reduction * k,
                         period=profile.period, harmonics=None, info=info)


def run_point(settings: StudySettings, speed_kmh: float, ratio: float, seed: int) -> dict[str, float]:
    """Run one (speed, RMS/delta0, seed): both contact models on the same scaled roughness.

    The roughness is built by :func:`railexu.profiles.build_profile` (spectrum, seed, contact filter),
    scaled to RMS = ratio*delta0, and both models are built with
    :func:`railexu.simulation.build` on it, assembled and solved. Metrics are taken over
    t >= settings.settle.
    """
    import exudyn as exu

    from railexu.profiles import build_profile
    from railexu.simulation import build, resolve_track, solve
    from railexu.statics import static_state

    scenario = point_scenario(settings, speed_kmh, seed)
    track = resolve_track(scenario)
    statics = static_state(scenario.vehicle, track, scenario.contact.hertz_constant,
                           scenario.solver.gravity, scenario.support)
    v = scenario.vehicle
    raw = build_profile(scenario.profile, wheel_radius=v.wheel_radius, length=v.speed * settings.duration,
                        step=v.speed * settings.step, static_force=statics.contact_force,
                        contact=scenario.contact)
    profile = scaled_profile(raw, ratio * statics.deflection)
    forces = {}
    for model in ("nonlinear", "linear"):
        system = exu.SystemContainer()
        mbs = system.AddSystem()
        items = build(mbs, scenario, model, track=track, profiles=[profile])
        mbs.Assemble()
        result = solve(mbs, scenario, items)
        keep = result.time >= settings.settle - 0.5 * settings.step
        forces[model] = result.contact_force[keep]
    f0 = statics.contact_force
    nl, li = forces["nonlinear"], forces["linear"]
    rms_nl = float(np.sqrt(np.mean((nl - f0) ** 2)))
    rms_li = float(np.sqrt(np.mean((li - f0) ** 2)))
    return {
        "speed_kmh": float(speed_kmh), "rms_over_delta0": float(ratio), "seed": int(seed),
        "rms_m": profile.info["rms_m"], "delta0_m": statics.deflection, "static_force_N": f0,
        "peak_force_ratio": float(nl.max() / li.max()),
        "dynamic_peak_ratio": float((nl.max() - f0) / (li.max() - f0)),
        "rms_dynamic_force_ratio": rms_nl / rms_li,
        "time_fraction_out_of_contact": float(np.mean(nl <= 0.0)),
        "time_fraction_in_tension": float(np.mean(li < 0.0)),
        "nonlinear_max_force_N": float(nl.max()), "linear_max_force_N": float(li.max()),
        "linear_min_force_N": float(li.min()),
        "linear_rms_dynamic_force_over_F0": rms_li / f0,
    }


def _run_args(args):
    return run_point(*args)


def run_study(settings: StudySettings | None = None, *, workers: int = 1,
              progress: Callable[[int, int], None] | None = None) -> tuple[list[dict], list[dict]]:
    """Run the whole grid; returns (rows per speed and ratio, averaged over seeds; rows per run).

    A plain loop over the grid (the sweep machinery of railexu/sweep.py was not there yet), run in
    ``workers`` processes (``concurrent.futures.ProcessPoolExecutor``) when ``workers > 1``.
    """
    settings = settings or StudySettings()
    jobs = [(settings, float(v), float(r), int(s))
            for v in settings.speeds_kmh for r in settings.ratios for s in settings.seeds]
    runs: list[dict] = []
    if workers > 1:
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(max_workers=workers) as pool:
            for i, row in enumerate(pool.map(_run_args, jobs, chunksize=max(1, len(jobs) // (8 * workers)))):
                runs.append(row)
                if progress:
                    progress(i + 1, len(jobs))
    else:
        for i, job in enumerate(jobs):
            runs.append(run_point(*job))
            if progress:
                progress(i + 1, len(jobs))
    return aggregate(runs), runs


def aggregate(runs: Iterable[dict]) -> list[dict]:
    """Average the per-run rows over the seeds: one row per (speed, RMS/delta0), :data:`COLUMNS`."""
    groups: dict[tuple[float, float], list[dict]] = {}
    for row in runs:
        groups.setdefault((row["speed_kmh"], row["rms_over_delta0"]), []).append(row)
    out = []
    for (speed, ratio), rows in sorted(groups.items()):
        peak = np.array([r["peak_force_ratio"] for r in rows])
        mean = {key: float(np.mean([r[key] for r in rows])) for key in COLUMNS
                if key not in ("speed_kmh", "rms_over_delta0", "seeds", "peak_force_error")
                and not key.startswith("peak_force_ratio")}
        out.append({"speed_kmh": speed, "rms_over_delta0": ratio, "seeds": len(rows), **mean,
                    "peak_force_ratio": float(peak.mean()),
                    "peak_force_error": float(np.mean(np.abs(peak - 1.0))),
                    "peak_force_ratio_std": float(peak.std(ddof=1)) if peak.size > 1 else 0.0,
                    "peak_force_ratio_min": float(peak.min()), "peak_force_ratio_max": float(peak.max())})
    return [{key: row[key] for key in COLUMNS} for row in out]


def crossing(x, y, level: float) -> float:
    """The first x where y reaches ``level``, interpolated linearly in log x between the grid
    points around it; x[0] if y is there already at x[0]; nan if it never gets there."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    above = np.flatnonzero(y >= level)
    if above.size == 0:
        return float("nan")
    i = int(above[0])
    if i == 0:
        return float(x[0])
    lx0, lx1 = math.log(x[i - 1]), math.log(x[i])
    t = (level - y[i - 1]) / (y[i] - y[i - 1])
    return float(math.exp(lx0 + t * (lx1 - lx0)))


def thresholds(rows: list[dict], tolerance: float = PEAK_FORCE_TOLERANCE,
               column: str = "peak_force_error") -> dict[str, Any]:
    """Where ``column`` (the mean over the seeds of |peak force ratio - 1|) first reaches
    ``tolerance``: per speed, and overall (the smallest over the speeds).

    Returns
    -------
    dict
        ``by_speed`` {km/h: RMS/delta0 (nan: never within the grid)}, ``threshold`` (the smallest),
        ``speed_kmh`` (the speed it belongs to), ``envelope``: [(RMS/delta0, worst ``column`` over
        the speeds, made non-decreasing by a running maximum)].
    """
    speeds = sorted({r["speed_kmh"] for r in rows})
    by_speed = {}
    for v in speeds:
        sel = sorted((r for r in rows if r["speed_kmh"] == v), key=lambda r: r["rms_over_delta0"])
        by_speed[v] = crossing([r["rms_over_delta0"] for r in sel], [r[column] for r in sel], tolerance)
    finite = {v: t for v, t in by_speed.items() if math.isfinite(t)}
    worst = min(finite, key=finite.get) if finite else None
    ratios = sorted({r["rms_over_delta0"] for r in rows})
    env = np.maximum.accumulate([max(r[column] for r in rows if r["rms_over_delta0"] == x) for x in ratios])
    return {"by_speed": by_speed, "threshold": finite[worst] if worst is not None else float("nan"),
            "speed_kmh": worst, "envelope": [(float(x), float(e)) for x, e in zip(ratios, env)]}
