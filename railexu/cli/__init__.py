"""The ``railexu`` command line: argparse front end over the library.

Exit status and what reaches the terminal:

- 0: done; 1: a run diverged (:class:`railexu.errors.SimulationError`) or a validation check failed;
- 2: a user error: bad input (:class:`railexu.errors.ScenarioError`), an output path railexu may not
  write, a file it cannot read or write (:class:`OSError`), a size over the limits; one line;
- 130 / 143: interrupted by Ctrl-C (SIGINT) / SIGTERM: one line ``railexu: interrupted``;
- 1 with ``railexu: internal error: ...``: a bug in railexu.

No traceback reaches the terminal unless the environment variable ``RAILEXU_DEBUG=1`` is set.
"""
from __future__ import annotations

import argparse
import os
import sys
import traceback

from railexu import interrupts
from railexu.cli import commands
from railexu.defaults import limits
from railexu.errors import ScenarioError, SimulationError

DEBUG_VARIABLE = "RAILEXU_DEBUG"


class _Parser(argparse.ArgumentParser):
    """argparse with its usage errors as one line (exit status 2)."""

    def error(self, message: str):
        self.exit(2, f"railexu: error: {message} (see {self.prog} --help)\n")


def _writing(parser: argparse.ArgumentParser, default: str, memory: bool = True) -> None:
    """--out and --overwrite (and --max-memory) of a command that writes a results folder."""
    parser.add_argument("--out", help=f"results folder, new or written by railexu (default: {default})")
    parser.add_argument("--overwrite", action="store_true",
                        help="replace the --out folder if railexu wrote it (never anything else)")
    if memory:
        _max_memory(parser)


def _max_memory(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--max-memory", metavar="SIZE",
                        help='memory a run may use, e.g. "8GiB" or bytes (default: half the machine\'s)')


def _settings(parser: argparse.ArgumentParser) -> None:
    """--set section.key=VALUE (repeatable) of a command that reads a scenario."""
    parser.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE", dest="settings",
                        help='a scenario value, TOML syntax, validated like the file and recorded in '
                             'summary.json (repeatable): --set solver.duration=1.0 --set contact.model=\"linear\"')


def version_text() -> str:
    """``railexu X (exudyn Y, Python Z)``, from the installed distributions (nothing imported)."""
    import platform
    from importlib import metadata

    def version(name: str) -> str:
        try:
            return metadata.version(name)
        except metadata.PackageNotFoundError:
            return "not installed"

    return f"railexu {version('railexu')} (exudyn {version('exudyn')}, Python {platform.python_version()})"


def build_parser() -> argparse.ArgumentParser:
    """The ``railexu`` argument parser: every command, its options and help."""
    parser = _Parser(prog="railexu", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=version_text())
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    run = sub.add_parser("run", help="run a scenario and write its results folder")
    run.add_argument("scenario", nargs="?", help="scenario TOML (default: the built-in global model)")
    _writing(run, "railexu-results/<scenario>-run")
    _settings(run)
    run.set_defaults(func=commands.cmd_run)

    track = sub.add_parser("track", help="receptances: a continuous track and its 2-DOF fit, or a discrete track "
                                         "(Exudyn model, periodic solution, continuous support)")
    track.add_argument("scenario", help="scenario TOML with [track] model = \"continuous\" or \"discrete\"")
    _writing(track, "railexu-results/<scenario>-track", memory=False)
    _settings(track)
    track.set_defaults(func=commands.cmd_track)

    contact = sub.add_parser("contact", help="the wheel-rail contact at the static load: K_H, ellipse, peak "
                                             "pressure; with profiles, the contact point and a figure")
    contact.add_argument("scenario", nargs="?", help="scenario TOML (default: the built-in global model)")
    _writing(contact, "railexu-results/<scenario>-contact", memory=False)
    contact.set_defaults(func=commands.cmd_contact)

    profile = sub.add_parser("profile", help="write the irregularity a run would use, and its spectrum")
    profile.add_argument("scenario", nargs="?", help="scenario TOML (default: the built-in global model)")
    _writing(profile, "railexu-results/<scenario>-profile")
    _settings(profile)
    profile.set_defaults(func=commands.cmd_profile)

    figures = sub.add_parser("figures", help="the paper's Figures 1-3 and report.md")
    _writing(figures, "railexu-results/figures")
    figures.add_argument("--models", help="folder of the paper_fig*.toml scenarios (default: models/)")
    figures.set_defaults(func=commands.cmd_figures)

    bench = sub.add_parser("bench", help="time railexu against the SciPy reference")
    bench.add_argument("--duration", type=float, default=1.0, help="simulated time, s")
    bench.add_argument("--step", type=float, default=1e-5, help="time step, s")
    bench.set_defaults(func=commands.cmd_bench)

    validate = sub.add_parser("validate", help="run the validation suite (validation/case_*.py)")
    _writing(validate, "railexu-results/validation")
    validate.add_argument("--cases", help="folder of case scripts (default: validation/)")
    validate.add_argument("--fast", action="store_true", help="only the fast cases")
    validate.set_defaults(func=commands.cmd_validate)

    sweep = sub.add_parser(
        "sweep", help="run a parameter study (Exudyn ParameterVariation; multiprocessing or MPI)",
        description="Run every case of a study file; write results.csv (one row per case), "
                    "metrics.png and, with --keep-cases, each case's folder. Cases already done in "
                    "--out are skipped (an interrupted sweep resumes). On a cluster: mpiexec -n N "
                    "python -m mpi4py.futures -m railexu sweep STUDY.toml --out DIR --mpi")
    sweep.add_argument("study", help="study TOML file")
    sweep.add_argument("--out", help="sweep folder, new or an earlier sweep's (resumed) "
                                     "(default: railexu-results/<study>-sweep)")
    sweep.add_argument("--workers", type=int, default=None,
                       help="worker processes (default 1: the cases run in this process)")
    sweep.add_argument("--mpi", action="store_true",
                       help="run the cases on the MPI ranks (launch with mpiexec ... python -m "
                            "mpi4py.futures -m railexu sweep ...)")
    sweep.add_argument("--keep-cases", action="store_true",
                       help="also write each case's results folder to OUT/cases/")
    sweep.add_argument("--fresh", action="store_true",
                       help="remove what railexu wrote in --out (records, cases, results) and run "
                            "every case again")
    _max_memory(sweep)
    sweep.add_argument("--max-cases", type=int, metavar="N",
                       help=f"cases a study may have (default: {limits['max_cases']:,})")
    sweep.set_defaults(func=commands.cmd_sweep)
    return parser


def _apply_limits(args: argparse.Namespace) -> None:
    from railexu.limits import parse_size

    if getattr(args, "max_memory", None) is not None:
        limits["max_memory_bytes"] = parse_size(args.max_memory)
    if getattr(args, "max_cases", None) is not None:
        if args.max_cases < 1:
            raise ScenarioError("--max-cases", args.max_cases, "an integer >= 1")
        limits["max_cases"] = args.max_cases


def _os_error(exc: OSError) -> str:
    where = exc.filename if exc.filename is not None else ""
    if getattr(exc, "filename2", None):
        where = f"{where} -> {exc.filename2}"
    return f"{where}: {exc.strerror or exc}" if where else str(exc.strerror or exc)


def main(argv: list[str] | None = None) -> int:
    """Run the command line; returns the exit status (see the module docstring)."""
    from railexu.export import metadata

    debug = os.environ.get(DEBUG_VARIABLE, "") not in ("", "0")
    saved = dict(limits)
    metadata.command_line = ["railexu", *(sys.argv[1:] if argv is None else argv)]
    try:
        with interrupts.handled():
            try:
                args = build_parser().parse_args(argv)
            except SystemExit as exc:  # --help, or a usage error (printed as one line)
                return exc.code if isinstance(exc.code, int) else 2
            _apply_limits(args)
            return args.func(args)
    except interrupts.Interrupted as exc:
        return _fail(debug, "railexu: interrupted", exc.exit_status)
    except KeyboardInterrupt:
        return _fail(debug, "railexu: interrupted", 130)
    except ScenarioError as exc:
        return _fail(debug, f"railexu: error: {exc}", 2)
    except SimulationError as exc:
        return _fail(debug, f"railexu: error: {exc}", 1)
    except OSError as exc:
        return _fail(debug, f"railexu: error: {_os_error(exc)}", 2)
    except MemoryError:
        return _fail(debug, "railexu: error: out of memory: shorten [solver] duration or enlarge "
                            "[solver] step (or lower --max-memory so that railexu refuses it first)", 2)
    except Exception as exc:  # a bug: one line, the traceback on request
        first = str(exc).strip().splitlines()
        return _fail(debug, f"railexu: internal error: {type(exc).__name__}: {first[0] if first else ''} "
                            f"(rerun with {DEBUG_VARIABLE}=1 for the traceback)", 1)
    finally:
        limits.clear()
        limits.update(saved)


def _fail(debug: bool, line: str, status: int) -> int:
    sys.stdout.flush()
    if debug:
        traceback.print_exc()
    print(line, file=sys.stderr, flush=True)
    return status


if __name__ == "__main__":
    sys.exit(main())
