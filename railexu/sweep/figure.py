"""metrics.png of a sweep: each metric against the first parameter."""
from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

from railexu import interrupts
from railexu.study import Study
from railexu.sweep.results import temporary_name


#: Readable names of the run metrics (summary.json keys without their unit suffix).
METRIC_NAMES = {
    "max_contact_force": "peak contact force", "min_contact_force": "minimum contact force",
    "time_out_of_contact": "time out of contact", "time_in_tension": "time in tension",
    "rms_dynamic_force": "RMS dynamic contact force", "static_contact_force": "static contact force",
    "static_deflection": "static contact deflection", "hertz_constant": "Hertz constant",
    "linear_contact_stiffness": "linearised contact stiffness", "wall_time": "wall time",
    "slab_energy": "energy into the ground", "slab_mean_power": "mean power into the ground",
    "rms_receiver_velocity": "RMS rail velocity at the receiver",
    "max_abs_receiver_velocity": "peak rail velocity at the receiver",
    "receiver_velocity_level": "rail velocity level at the receiver", "receiver_position": "receiver position",
}

#: Unit suffixes of metric keys: (suffix, unit shown, scale applied to the values).
_METRIC_UNITS = (("_N_m1_5", "N/m^1.5", 1.0), ("_N_m", "N/m", 1.0), ("_m_s", "mm/s", 1e3), ("_dB", "", 1.0),
                 ("_N", "kN", 1e-3), ("_J", "J", 1.0), ("_W", "W", 1.0), ("_m", "m", 1.0), ("_s", "s", 1.0))

#: Units of scenario keys a study varies, by the key's last name (SI, as in the scenario files).
_PARAMETER_UNITS = {"speed_kmh": "km/h", "speed": "m/s", "duration": "s", "step": "s", "gravity": "m/s^2",
                    "coach_mass": "kg", "static_load": "N", "level_dB": "dB re 1 um", "phase": "rad",
                    "young_modulus": "Pa", "hertz_constant": "N/m^1.5", "settling_time_s": "s"}
_PARAMETER_ENDINGS = (("_stiffness", "N/m"), ("_damping", "N s/m"), ("_mass", "kg"), ("_radius", "m"),
                      ("_m", "m"), ("length", "m"), ("depth", "m"), ("amplitude", "m"), ("wavelength", "m"),
                      ("position", "m"), ("start", "m"), ("wheelbase", "m"), ("spacing", "m"))

_MODEL_NAMES = {"nonlinear": "nonlinear Hertz", "linear": "linearised Hertz", "winkler": "Winkler bed"}


def metric_label(metric: str) -> tuple[str, float]:
    """Axis label and scale of a metric: ``"nonlinear.max_contact_force_N"`` ->
    ``("peak contact force (kN), nonlinear Hertz", 1e-3)``; an unknown dotted path keeps its
    name, its unit taken from its suffix."""
    model, _, name = metric.partition(".") if metric.split(".")[0] in _MODEL_NAMES else ("", "", metric)
    unit, scale = "", 1.0
    for suffix, shown, factor in _METRIC_UNITS:
        if name.endswith(suffix):
            name, unit, scale = name[: -len(suffix)], shown, factor
            break
    if name in ("time_out_of_contact", "time_in_tension"):
        unit, scale = "ms", 1e3
    if name == "receiver_velocity_level":
        unit = "dB re 1e-9 m/s"
    text = METRIC_NAMES.get(name, name.replace("_", " ").replace(".", ", "))
    label = f"{text} ({unit})" if unit else text
    return (f"{label}, {_MODEL_NAMES[model]}" if model else label), scale


def parameter_label(path: str) -> str:
    """Axis label of a varied scenario key: ``"vehicle.speed_kmh"`` -> ``"vehicle speed (km/h)"``,
    ``"profile.length"`` -> ``"profile length (m)"``."""
    parts = [p for p in path.split(".") if not p.isdigit() and p != "component"]
    key = parts[-1]
    unit = _PARAMETER_UNITS.get(key) or next((u for end, u in _PARAMETER_ENDINGS if key.endswith(end)), "")
    name = key
    for suffix in ("_kmh", "_s", "_m", "_dB"):
        if name.endswith(suffix):
            name = name[: -len(suffix)]
    text = " ".join([*parts[:-1], name.replace("_", " ")])
    return f"{text} ({unit})" if unit else text


def metrics_figure(study: Study, records: dict[int, dict[str, Any]], path: Path) -> Path | None:
    """Each metric against the first parameter, one line per value of the second (per combination
    of the further ones; a zipped study: one line). Failed and pending cases are gaps.

    Returns the figure's path, or None (and no file) when no case succeeded.
    """
    if not any(r["status"] == "ok" for r in records.values()):
        path.unlink(missing_ok=True)
        return None
    from railexu.export import figures  # noqa: F401  (sets the Agg backend)
    import matplotlib.pyplot as plt

    first, others = study.parameters[0], study.parameters[1:]
    numeric = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in first.values)
    position = {v: i for i, v in enumerate(dict.fromkeys(first.values))}
    groups: dict[tuple, list[int]] = {}
    for index, values in enumerate(study.cases):
        key = () if study.combine == "zip" else tuple(values[p.path] for p in others)
        groups.setdefault(key, []).append(index)

    n = len(study.metrics)
    ncols = min(n, 2)
    nrows = math.ceil(n / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(5.6 * ncols, 3.5 * nrows), squeeze=False)
    for ax, metric in zip(axes.flat, study.metrics):
        label_y, scale = metric_label(metric)
        for key, cases in groups.items():
            xs = [study.cases[i][first.path] if numeric else position[study.cases[i][first.path]]
                  for i in cases]
            ys = [records.get(i, {}).get("metrics", {}).get(metric, math.nan) * scale for i in cases]
            label = ", ".join(f"{parameter_label(p.path)} = {v:g}" if isinstance(v, float)
                              else f"{parameter_label(p.path)} = {v}" for p, v in zip(others, key))
            ax.plot(xs, ys, marker="o", ms=3, lw=1.0, label=label or None)
        ax.set_ylabel(label_y, fontsize=9)
        ax.set_xlabel(parameter_label(first.path))
        if not numeric:
            ax.set_xticks(range(len(position)), [str(v) for v in position])
        ax.grid(alpha=0.3)
        if len(groups) > 1 and len(groups) <= 12:
            ax.legend(fontsize=7)
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    fig.tight_layout()
    temporary = temporary_name(path).with_suffix(".tmp" + path.suffix)
    with interrupts.deferred():
        try:
            fig.savefig(temporary, dpi=130)
            os.replace(temporary, path)
        except BaseException:
            temporary.unlink(missing_ok=True)
            raise
        finally:
            plt.close(fig)
    return path
