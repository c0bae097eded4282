"""The commands of the ``railexu`` command line, one function each (``cmd_NAME(args) -> status``)."""
from __future__ import annotations

import argparse
import math
from pathlib import Path

from railexu.defaults import default_scenario_path
from railexu.errors import ScenarioError
from railexu.export.folder import check_target


def _scenario(path: str | None, settings: list[str] | None = None):
    """The scenario file (the built-in default without one), with the ``--set`` values applied."""
    from railexu.scenario.overrides import load_scenario_with

    return load_scenario_with(path or default_scenario_path(), settings)


def default_out(path: str | None, command: str) -> Path:
    """``railexu-results/<scenario or study stem>-<command>``: the default output folder."""
    stem = Path(path).stem if path else "default"
    return Path("railexu-results") / f"{stem}-{command}"


def _out(args: argparse.Namespace, kind: str, default: str | Path) -> Path:
    """The output folder of a command, checked before anything is computed (``--out ""`` is an
    error, not the default)."""
    given = args.out if args.out is not None else default
    return check_target(given, kind, overwrite=getattr(args, "overwrite", False))


def cmd_run(args: argparse.Namespace) -> int:
    """Run a scenario (the built-in default when none is given) and write its results folder."""
    from railexu.export.run import write_run
    from railexu.runner import run_scenario

    scenario = _scenario(args.scenario, args.settings)
    out = _out(args, "run", default_out(args.scenario, "run"))
    outcome = run_scenario(scenario)
    out = write_run(outcome, out, overwrite=args.overwrite)
    print(f"results written to {out}")
    from railexu.post.run_analysis import window_lines

    for line in window_lines(next(iter(outcome.analysis.values()))):
        print(f"  {line}")
    for model in outcome.results:
        m = outcome.metrics(model)
        lost = m.get("time_out_of_contact_s", m.get("time_in_tension_s"))
        label = "in tension" if model == "linear" else "out of contact"
        line = (f"  {model:9s}: peak force {m['max_contact_force_N'] / 1e3:.2f} kN, "
                f"{label} {lost * 1e3:.2f} ms")
        if "rms_receiver_velocity_m_s" in m:
            level = m["receiver_velocity_level_dB"]
            level = (f"{level:.1f} dB re 1e-9 m/s" if math.isfinite(level)
                     else "no level (the receiver sees no signal)")
            fast = m["analysis"]["receiver"].get("mtvv_velocity_125ms_fast_m_s")
            line += (f", RMS rail velocity at {m['receiver_position_m']:g} m "
                     f"{m['rms_receiver_velocity_m_s'] * 1e3:.3f} mm/s ({level})")
            if isinstance(fast, float) and math.isfinite(fast):
                line += f", max 0.125 s fast RMS {fast * 1e3:.3f} mm/s"
        print(line)
        for warning in ("linear_validity_warning", "force_warning", "receiver_warning", "settling_warning",
                        "window_warning"):
            if m.get(warning):
                print(f"  {m[warning]}")
    return 0


def cmd_track(args: argparse.Namespace) -> int:
    """Fit the 2-DOF track to the scenario's continuous track and write the fit and receptances."""
    from railexu.export.folder import atomic_folder
    from railexu.export.track import write_track_outputs
    from railexu.post.receiver import track_kernel
    from railexu.track import fit_two_dof

    scenario = _scenario(args.scenario, args.settings)
    if scenario.discrete_track is not None:
        return _discrete_track_command(args, scenario)
    if scenario.continuous_track is None:
        raise ScenarioError("[track] model", "two_dof", '"continuous" or "discrete" for railexu track '
                                                        '(a 2-DOF track has no fit)')
    out = _out(args, "track", default_out(args.scenario, "track"))
    fit = fit_two_dof(scenario.continuous_track)
    kernel = track_kernel(scenario.continuous_track) if scenario.receiver is not None else None
    with atomic_folder(out, "track", overwrite=args.overwrite) as work:
        write_track_outputs(fit, scenario.continuous_track, work, kernel=kernel)
    t = fit.track
    print(f"track fit written to {out}")
    print(f"  2-DOF: rail {t.rail_mass:.1f} kg, pad {t.pad_stiffness / 1e6:.1f} MN/m {t.pad_damping / 1e3:.1f} kN s/m, "
          f"sleeper {t.sleeper_mass:.1f} kg, ballast {t.ballast_stiffness / 1e6:.1f} MN/m {t.ballast_damping / 1e3:.1f} kN s/m")
    print(f"  natural frequencies {fit.natural_frequencies[0]:.1f} and {fit.natural_frequencies[1]:.1f} Hz; "
          f"point receptance within {fit.rms_db_error:.2f} dB RMS ({fit.max_db_error:.2f} dB max) of the continuous one")
    return 0


def _discrete_track_command(args: argparse.Namespace, scenario) -> int:
    """``railexu track`` of a discrete track: the receptances of the built Exudyn model, of the
    periodic solution and of the continuous support (receptance.csv/.png, track_discrete.json)."""
    from railexu.export.discrete_track import write_discrete_track_outputs
    from railexu.export.folder import atomic_folder

    out = _out(args, "track", default_out(args.scenario, "track"))
    track = scenario.discrete_track
    if track.support == "slab":
        return _slab_track_command(args, track, out)
    with atomic_folder(out, "track", overwrite=args.overwrite) as work:
        report = write_discrete_track_outputs(track, work)
    print(f"track receptances written to {out}")
    print(f"  discrete track: {track.sleepers} sleepers at {track.sleeper_spacing:g} m, rail from "
          f"{track.rail_start:g} to {track.rail_start + track.length:g} m; pinned-pinned frequency "
          f"{report['pinned_pinned_frequency_Hz']:.0f} Hz")
    print(f"  built Exudyn model against the periodic solution ({report['frequency_range_Hz'][0]:g}-"
          f"{report['frequency_range_Hz'][1]:g} Hz): within {report['max_difference_over_sleeper_dB']:.3f} dB "
          f"over a sleeper, {report['max_difference_midspan_dB']:.3f} dB at midspan")
    return 0


def _slab_track_command(args: argparse.Namespace, track, out) -> int:
    """``railexu track`` of a floating slab track: receptances, ground force and insertion loss
    (receptance.csv/.png, insertion_loss.csv, track_slab.json)."""
    from railexu.export.floating_slab_track import write_slab_track_outputs
    from railexu.export.folder import atomic_folder

    with atomic_folder(out, "track", overwrite=args.overwrite) as work:
        report = write_slab_track_outputs(track, work)
    print(f"floating slab track receptances and insertion loss written to {out}")
    print(f"  {track.sleepers} pads at {track.sleeper_spacing:g} m; slab resonance "
          f"{report['slab_resonance_frequency_Hz']:.1f} Hz ({report['slab_and_rail_resonance_frequency_Hz']:.1f} Hz "
          f"with the rail)")
    print(f"  built Exudyn model against the periodic solution ({report['frequency_range_Hz'][0]:g}-"
          f"{report['frequency_range_Hz'][1]:g} Hz): within {report['max_difference_over_sleeper_dB']:.3f} dB "
          f"over a pad, {report['max_difference_midspan_dB']:.3f} dB at midspan, "
          f"{report['max_difference_ground_force_dB']:.3f} dB in the ground force")
    return 0


def cmd_contact(args: argparse.Namespace) -> int:
    """Write contact.json (and with [contact] profiles contact.png) of the scenario's static contact."""
    from railexu.export.contact import write_contact

    scenario = _scenario(args.scenario)
    out = _out(args, "contact", default_out(args.scenario, "contact"))
    data = write_contact(scenario, out, overwrite=args.overwrite)
    patch = data["contact_patch"]
    print(f"contact written to {out}")
    line = f"  K_H {patch['hertz_constant_N_m1_5']:.4g} N/m^1.5 at {patch['static_contact_force_N'] / 1e3:.2f} kN"
    if "rolling_semi_axis_m" in patch:
        line += (f": ellipse a = {patch['rolling_semi_axis_m'] * 1e3:.2f} mm (rolling) x b = "
                 f"{patch['transverse_semi_axis_m'] * 1e3:.2f} mm, peak pressure "
                 f"{patch['peak_pressure_Pa'] / 1e6:.0f} MPa, approach {patch['approach_m'] * 1e6:.1f} um")
    print(line)
    point = data.get("contact_point")
    if point:
        print(f"  contact point {point['contact_lateral_m'] * 1e3:+.2f} mm on the rail, "
              f"{point['contact_wheel_lateral_m'] * 1e3:+.2f} mm on the wheel, contact angle "
              f"{point['contact_angle_rad'] * 1e3:.1f} mrad, rolling radius {point['rolling_radius_m'] * 1e3:.2f} mm")
        if not data["single_point"]:
            print("  warning: the gap has a second minimum within the Hertz approach: a second contact "
                  "region forms at this load, and Hertz's single ellipse is only an approximation")
    return 0


def cmd_profile(args: argparse.Namespace) -> int:
    """Write the irregularity a run of the scenario would use (of each distinct wheel profile)."""
    from railexu.export.profile import write_scenario_profiles

    scenario = _scenario(args.scenario, args.settings)
    out = _out(args, "profile", default_out(args.scenario, "profile"))
    signals = write_scenario_profiles(scenario, out, overwrite=args.overwrite)
    print(f"profile written to {out}")
    for i, signal in enumerate(signals):
        kind = signal.info.get("kind")
        kind = " + ".join(kind) if isinstance(kind, list) else kind  # a component list: "random + flat"
        print(f"  wheel {i + 1}: {kind}, RMS {signal.info.get('rms_m', 0.0) * 1e6:.2f} um, "
              f"{len(signal.position)} samples at {signal.step * 1e3:.4f} mm")
    return 0


def cmd_figures(args: argparse.Namespace) -> int:
    """Regenerate the paper's Figures 1-3 and report.md from the scenario files in models/."""
    from railexu.export.folder import atomic_folder
    from railexu.export.paper import PANELS, default_models_folder, paper_figures, write_report
    from railexu.runner import run_scenario
    from railexu.scenario import load_scenario

    folder = Path(args.models) if args.models else default_models_folder()
    scenarios = {panel: load_scenario(folder / name) for panel, name in PANELS.items()}
    out = _out(args, "figures", "railexu-results/figures")
    with atomic_folder(out, "figures", overwrite=args.overwrite) as work:
        outcomes = {}
        for panel, scenario in scenarios.items():
            print(f"  running {PANELS[panel]} ...", flush=True)
            outcomes[panel] = run_scenario(scenario)
        write_report(outcomes, paper_figures(outcomes, work), work)
    print(f"figures and report.md written to {out}")
    return 0


def cmd_bench(args: argparse.Namespace) -> int:
    """Time railexu against the SciPy reference in the same process."""
    from railexu.bench import run_bench

    run_bench(duration=args.duration, step=args.step)
    return 0


def cmd_validate(args: argparse.Namespace) -> int:
    """Run the validation suite; exit status 1 if any check fails."""
    from railexu.export.folder import atomic_folder
    from railexu.validation import format_table, run_cases, write_table

    out = _out(args, "validation", "railexu-results/validation")
    with atomic_folder(out, "validation", overwrite=args.overwrite) as work:
        checks = run_cases(work, Path(args.cases) if args.cases else None, fast_only=args.fast)
        write_table(checks, work)
    print(format_table(checks))
    failed = [c for c in checks if not c.passed]
    print(f"{len(checks) - len(failed)} passed, {len(failed)} failed; table and figures in {out}")
    return 1 if failed else 0


def cmd_sweep(args: argparse.Namespace) -> int:
    """``railexu sweep``: run a study, write results.csv and the figure, print where."""
    from railexu.study import load_study
    from railexu.sweep import run_study

    if args.mpi and args.workers is not None:
        raise ScenarioError("--workers", args.workers, "not with --mpi (the MPI ranks are the workers)")
    study = load_study(args.study)
    given = args.out if args.out is not None else default_out(args.study, "sweep")
    check_target(given, "sweep")  # before any case runs (run_study opens it)
    outcome = run_study(study, given, workers=1 if args.workers is None else args.workers, mpi=args.mpi,
                        keep_cases=args.keep_cases, fresh=args.fresh)
    print(f"results written to {outcome.results_csv}: {outcome.cases} cases, "
          f"{outcome.cases - outcome.failed} ok, {outcome.failed} failed "
          f"({outcome.reused} done already, {outcome.ran} run now)")
    if outcome.figure:
        print(f"figure: {outcome.figure}")
    return 0
