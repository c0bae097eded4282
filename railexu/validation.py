"""The validation suite runner: every ``validation/case_*.py`` against its reference.

A case script defines

- ``FAST``: True when it runs in a few seconds (the tests run those);
- ``run(out_dir: Path) -> list[Check]``: computes its checks and may save a figure in ``out_dir``.

``railexu validate`` runs them all, prints the table (case, reference with citation, expected,
computed, tolerance, pass/fail), writes it as ``validation.csv`` and ``validation.md`` and exits
non-zero if any check fails.
"""
from __future__ import annotations

import csv
import importlib.util
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType

from railexu.errors import ScenarioError


@dataclass(kw_only=True)
class Check:
    """One validated number.

    Attributes
    ----------
    case : str
        What is checked (short).
    reference : str
        The closed form or publication, with citation.
    expected, computed : float
        The reference value and railexu's, in ``unit``.
    tolerance : float
        Allowed difference: relative (``relative=True``) or absolute in ``unit``.
    unit : str
        Unit of expected/computed.
    relative : bool
        Whether ``tolerance`` is relative.
    note : str
        Why the tolerance is what it is, or what differs.
    """

    case: str
    reference: str
    expected: float
    computed: float
    tolerance: float
    unit: str = ""
    relative: bool = True
    note: str = ""

    @property
    def error(self) -> float:
        """|computed - expected|, relative to |expected| when ``relative``."""
        diff = abs(self.computed - self.expected)
        return diff / abs(self.expected) if self.relative else diff

    @property
    def passed(self) -> bool:
        return self.error <= self.tolerance


def default_case_folder() -> Path:
    """The validation cases: the installed package's copy, else ``validation/`` of the source tree
    this railexu comes from, else of the working folder (:func:`railexu.shipped.shipped_folder`)."""
    from railexu.shipped import shipped_folder

    return shipped_folder("validation")


def case_modules(folder: Path | None = None, fast_only: bool = False) -> list[ModuleType]:
    """Import every ``case_*.py`` in ``folder`` (sorted by name)."""
    folder = Path(folder) if folder else default_case_folder()
    paths = sorted(folder.glob("case_*.py"))
    if not paths:
        raise ScenarioError("--cases", str(folder), "a folder with validation/case_*.py scripts")
    if str(folder) not in sys.path:  # cases may share helpers that live beside them
        sys.path.insert(0, str(folder))
    modules = []
    for path in paths:
        spec = importlib.util.spec_from_file_location(f"railexu_validation_{path.stem}", path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        if not fast_only or getattr(module, "FAST", False):
            modules.append(module)
    return modules


def run_cases(out_dir: Path, folder: Path | None = None, fast_only: bool = False,
              echo=print) -> list[Check]:
    """Run the cases, writing figures into ``out_dir``; returns every check."""
    checks: list[Check] = []
    for module in case_modules(folder, fast_only):
        start = time.perf_counter()
        name = module.__name__.removeprefix("railexu_validation_")
        try:
            found = module.run(out_dir)
        except Exception as exc:  # a case that crashes is a failed check, and the suite goes on
            found = [Check(case=f"{name} ran", reference="-", expected=0.0, computed=1.0, tolerance=0.0,
                           relative=False, note=f"{type(exc).__name__}: {exc}")]
        checks += found
        echo(f"  {name}: {sum(c.passed for c in found)}/{len(found)} passed "
             f"({time.perf_counter() - start:.1f} s)")
    return checks


COLUMNS = ["case", "reference", "expected", "computed", "unit", "tolerance", "error", "result"]


def _row(check: Check) -> list[str]:
    tol = f"{check.tolerance:.3g}" + (" rel" if check.relative else f" {check.unit}")
    err = f"{check.error:.3g}" + (" rel" if check.relative else f" {check.unit}")
    return [check.case, check.reference, f"{check.expected:.6g}", f"{check.computed:.6g}", check.unit,
            tol, err, "pass" if check.passed else "FAIL"]


def write_table(checks: list[Check], out_dir: Path) -> list[Path]:
    """validation.csv and validation.md of the checks."""
    csv_path, md_path = out_dir / "validation.csv", out_dir / "validation.md"
    with open(csv_path, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(COLUMNS + ["note"])
        for check in checks:
            writer.writerow(_row(check) + [check.note])
    lines = ["| " + " | ".join(COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    lines += ["| " + " | ".join(_row(c)) + " |" for c in checks]
    notes = [f"- **{c.case}**: {c.note}" for c in checks if c.note]
    md_path.write_text("# railexu validation\n\n" + "\n".join(lines) + "\n\n" + "\n".join(notes) + "\n")
    return [csv_path, md_path]


def format_table(checks: list[Check]) -> str:
    """The checks as a plain-text table for the terminal."""
    rows = [COLUMNS] + [_row(c) for c in checks]
    rows = [[r[0][:38], r[1][:44]] + r[2:] for r in rows]
    widths = [max(len(r[i]) for r in rows) for i in range(len(COLUMNS))]
    return "\n".join("  ".join(cell.ljust(w) for cell, w in zip(r, widths)) for r in rows)
