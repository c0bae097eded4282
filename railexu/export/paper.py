"""The paper's Figures 1-3 and report.md, from the scenario files in ``models/``.

- Figure 1: contact force, nonlinear (top) above linear (bottom); a) random wheel profile,
  b) a wheel flat; ballasted track.
- Figure 2: rail velocity at a fixed point as a bogie passes (random profile); nonlinear left,
  linear right.
- Figure 3: as Figure 1 on the slab track.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from railexu.bands import nominal_centre
from railexu.export.figures import LABELS, plt, save_figure, shade_settling
from railexu.export.receiver import receiver_velocity_figure

#: Scenario files (in models/) of each figure panel.
PANELS = {
    "1a": "paper_fig1a_random.toml",
    "1b": "paper_fig1b_flat.toml",
    "2": "paper_fig2_bogie.toml",
    "3a": "paper_fig3a_random_slab.toml",
    "3b": "paper_fig3b_flat_slab.toml",
}
MODELS = ("nonlinear", "linear")


def default_models_folder() -> Path:
    """The paper's scenario files: the installed package's copy, else ``models/`` of the source tree
    this railexu comes from, else of the working folder (:func:`railexu.shipped.shipped_folder`)."""
    from railexu.shipped import shipped_folder

    return shipped_folder("models")


def _save(fig, out_dir: Path, stem: str) -> list[Path]:
    """PNG and vector PDF of the figure."""
    return save_figure(fig, [out_dir / f"{stem}.png", out_dir / f"{stem}.pdf"], dpi=140)


def force_figure(outcomes: dict[str, Any], panels: tuple[str, str], out_dir: Path, stem: str,
                 title: str) -> list[Path]:
    """Nonlinear above linear (rows), panels a) and b) side by side (columns)."""
    fig, axes = plt.subplots(2, 2, figsize=(10.0, 5.6), sharex="col", squeeze=False)
    for col, (panel, label) in enumerate(zip(panels, ("a) random wheel profile", "b) wheel flat"))):
        outcome = outcomes[panel]
        low = min(outcome.results[m].contact_force.min() for m in MODELS)
        high = max(outcome.results[m].contact_force.max() for m in MODELS)
        for row, model in enumerate(MODELS):
            result = outcome.results[model]
            ax = axes[row, col]
            if model in outcome.analysis:
                shade_settling(ax, outcome.analysis[model].settling.time_s, float(result.time[0]))
            ax.plot(result.time, result.contact_force / 1e3, lw=0.7)
            ax.axhline(result.statics.contact_force / 1e3, color="0.6", lw=0.6, ls="--")
            ax.axhline(0.0, color="0.3", lw=0.5)
            ax.set_ylim(1.05 * low / 1e3 - 5, 1.05 * high / 1e3)
            ax.set_title(f"{label} - {LABELS[model]}", fontsize=9)
            ax.grid(alpha=0.3)
            if col == 0:
                ax.set_ylabel("contact force (kN)")
            if row == 1:
                ax.set_xlabel("time (s)")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return _save(fig, out_dir, stem)


def paper_figures(outcomes: dict[str, Any], out_dir: Path) -> dict[str, list[Path]]:
    """Figures 1-3 as PNG and PDF in ``out_dir``."""
    bogie = outcomes["2"]
    passage = next((a.passage for a in bogie.analysis.values() if a.passage is not None), None)
    position = next(iter(bogie.receiver.values())).receiver_position
    figure2 = receiver_velocity_figure(bogie.receiver,
                                       [out_dir / "figure2_receiver_velocity.png",
                                        out_dir / "figure2_receiver_velocity.pdf"], passage=passage,
                                       settling_s=next(iter(bogie.analysis.values())).settling.time_s,
                                       title=f"Figure 2 - rail velocity {position:g} m down the track as a bogie "
                                             "passes, ballasted track: nonlinear (left) and linear (right) Hertz")
    return {
        "figure1": force_figure(outcomes, ("1a", "1b"), out_dir, "figure1_contact_force",
                                "Figure 1 - contact force, ballasted track: nonlinear (top) and linear (bottom) Hertz"),
        "figure2": figure2,
        "figure3": force_figure(outcomes, ("3a", "3b"), out_dir, "figure3_contact_force_slab",
                                "Figure 3 - contact force, slab track: nonlinear (top) and linear (bottom) Hertz"),
    }


def _fmt(value: float, digits: int = 4) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "-"
    return f"{value:.{digits}g}"


def _key_numbers(outcome, model: str) -> dict[str, float]:
    m = outcome.metrics(model)
    lost = m.get("time_out_of_contact_s", m.get("time_in_tension_s"))
    return {"peak force (kN)": m["max_contact_force_N"] / 1e3, "min force (kN)": m["min_contact_force_N"] / 1e3,
            "out of contact / in tension (ms)": lost * 1e3, "RMS dynamic force (kN)": m["rms_dynamic_force_N"] / 1e3,
            **({"RMS rail velocity (mm/s)": m["rms_receiver_velocity_m_s"] * 1e3,
                "velocity level (dB re 1e-9 m/s)": m["receiver_velocity_level_dB"]}
               if "rms_receiver_velocity_m_s" in m else {})}


def _parameter_table(outcome) -> list[str]:
    s = outcome.scenario
    v, c, t = s.vehicle, s.contact, outcome.results["nonlinear"].track
    rows = [
        ("speed", f"{v.speed * 3.6:.0f} km/h", ""),
        ("unsprung mass (per wheel)", f"{v.unsprung_mass:.0f} kg", "Manchester benchmark, Iwnicki (1998)"),
        ("static load W (coach mass / 8)", f"{v.static_load / 1e3:.2f} kN", "32 t coach, the paper's one eighth"),
        ("primary suspension", f"{v.primary_stiffness / 1e6:.2f} MN/m, {v.primary_damping / 1e3:.1f} kN s/m",
         "Manchester benchmark"),
        ("wheel radius", f"{v.wheel_radius:.2f} m", ""),
        ("Hertz constant K_H", f"{c.hertz_constant:.4g} N/m^1.5",
         "Johnson (1985) ch. 4, 0.30 m rail head (UIC60)"),
    ]
    ct = s.continuous_track
    if ct is not None:
        rows += [
            ("rail EI, mass", f"{ct.rail_bending_stiffness / 1e6:.2f} MN m^2, {ct.rail_mass_per_length:.0f} kg/m",
             "UIC60, Thompson (2009) style set"),
            ("pad", f"{ct.pad_stiffness / 1e6:.0f} MN/m, loss {ct.pad_loss_factor}", "Thompson (2009)"),
            ("half sleeper, spacing", f"{ct.sleeper_mass:.0f} kg, {ct.sleeper_spacing} m", "Thompson (2009)"),
            ("ballast", f"{ct.ballast_stiffness / 1e6:.0f} MN/m, loss {ct.ballast_loss_factor}", "Thompson (2009)"),
        ]
    rows += [("fitted 2-DOF: rail mass, pad", f"{t.rail_mass:.1f} kg, {t.pad_stiffness / 1e6:.1f} MN/m, "
              f"{t.pad_damping / 1e3:.1f} kN s/m", "railexu fit (static receptance, both peaks)"),
             ("fitted 2-DOF: sleeper mass, ballast", f"{t.sleeper_mass:.1f} kg, {t.ballast_stiffness / 1e6:.1f} MN/m, "
              f"{t.ballast_damping / 1e3:.1f} kN s/m", "railexu fit")]
    if s.slab is not None:
        rows.append(("slab damper", f"{s.slab.damping / 1e3:.0f} kN s/m",
                     "Lysmer & Richart (1966) analog" if s.slab.density else "given"))
    return ["| parameter | value | source |", "|---|---|---|"] + [f"| {a} | {b} | {c} |" for a, b, c in rows]


def write_report(outcomes: dict[str, Any], figures: dict[str, list[Path]], out_dir: Path) -> Path:
    """report.md: the figures, parameter tables with sources, key numbers and the comparisons."""
    lines = ["# railexu: the paper's Figures 1-3", "",
             "Regenerated by `railexu figures` from the scenario files in models/ "
             f"({', '.join(PANELS.values())}).", ""]
    captions = {"figure1": "Figure 1. Contact force, nonlinear (top) and linear (bottom) Hertz contact, "
                           "ballasted track: a) random wheel profile, b) a wheel flat.",
                "figure2": "Figure 2. Vertical rail velocity at a fixed point during the passage of a bogie, "
                           "random wheel profile: nonlinear (left) and linear (right) Hertz contact.",
                "figure3": "Figure 3. As Figure 1 on the slab track."}
    for key, paths in figures.items():
        lines += [f"![{captions[key]}]({paths[0].name})", "", f"*{captions[key]}* (vector: {paths[1].name})", ""]
    lines += ["## Key numbers", ""]
    names = {"1a": "1a random, ballast", "1b": "1b flat, ballast", "2": "2 bogie, random, ballast",
             "3a": "3a random, slab", "3b": "3b flat, slab"}
    columns = list(_key_numbers(outcomes["2"], "nonlinear"))
    lines += ["| panel | model | " + " | ".join(columns) + " |", "|---|---|" + "---|" * len(columns)]
    for panel, outcome in outcomes.items():
        for model in MODELS:
            numbers = _key_numbers(outcome, model)
            lines.append(f"| {names[panel]} | {model} | " + " | ".join(_fmt(numbers.get(c)) for c in columns) + " |")
    lines += ["", "The windows these numbers cover (the settling time excluded from every metric, see "
              "`[analysis]` in the README):", "",
              "| panel | settling (ms) | why | contact force metrics (s) | receiver metrics (s) |",
              "|---|---|---|---|---|"]
    for panel, outcome in outcomes.items():
        analysis = outcome.analysis["nonlinear"]
        force = analysis.forces.analysed.window
        receiver = (f"{analysis.receiver.analysed.window.start_s:.4g} .. {analysis.receiver.analysed.window.end_s:.4g}"
                    if analysis.receiver is not None else "-")
        lines.append(f"| {names[panel]} | {_fmt(analysis.settling.time_s * 1e3)} | {analysis.settling.reason} | "
                     f"{force.start_s:.4g} .. {force.end_s:.4g} | {receiver} |")
    lines += ["", "## Nonlinear against linear contact", "",
              "| panel | peak force nonlinear / linear | min force nonlinear (kN) | min force linear (kN) |",
              "|---|---|---|---|"]
    for panel, outcome in outcomes.items():
        a, b = (_key_numbers(outcome, m) for m in MODELS)
        lines.append(f"| {names[panel]} | {_fmt(a['peak force (kN)'] / b['peak force (kN)'], 3)} | "
                     f"{_fmt(a['min force (kN)'])} | {_fmt(b['min force (kN)'])} |")
    lines += ["", "## Ballasted against slab track", "",
              "| profile | model | peak force ballast (kN) | peak force slab (kN) | slab / ballast | "
              "slab energy (J) |", "|---|---|---|---|---|---|"]
    for profile, (ballast, slab) in {"random": ("1a", "3a"), "flat": ("1b", "3b")}.items():
        for model in MODELS:
            pb = outcomes[ballast].metrics(model)["max_contact_force_N"] / 1e3
            ps = outcomes[slab].metrics(model)
            lines.append(f"| {profile} | {model} | {_fmt(pb)} | {_fmt(ps['max_contact_force_N'] / 1e3)} | "
                         f"{_fmt(ps['max_contact_force_N'] / 1e3 / pb, 3)} | {_fmt(ps.get('slab_energy_J'))} |")
    spectra = outcomes["2"].spectra
    centres = spectra["nonlinear"][0]
    lines += ["", "## One-third-octave rail velocity levels at the receiver (Figure 2, over its passage window), "
                  "dB re 1e-9 m/s", "",
              "| band (Hz) | " + " | ".join(f"{nominal_centre(c):g}" for c in centres) + " |",
              "|---|" + "---|" * len(centres)]
    for model in MODELS:
        lines.append(f"| {model} | " + " | ".join(_fmt(x, 3) for x in spectra[model][1]) + " |")
    lines += ["", "## Parameters", "", "Ballasted track (Figures 1, 2):", ""] + _parameter_table(outcomes["1a"])
    lines += ["", "Slab track (Figure 3):", ""] + _parameter_table(outcomes["3a"])
    warnings = [f"- {names[p]}: {o.metrics('linear')['linear_validity_warning']}"
                for p, o in outcomes.items() if o.metrics("linear").get("linear_validity_warning")]
    if warnings:
        lines += ["", "## Validity of the linearised contact", ""] + warnings
    lines += ["", "Units SI unless stated; forces are the total contact force (static W + m_w g included)."]
    path = out_dir / "report.md"
    path.write_text("\n".join(lines) + "\n")
    return path
