"""What every results file says about how it was made: versions, command line, time, scenario hash.

The versions are the installed distributions' (:mod:`importlib.metadata`): nothing is imported to
learn them, so asking costs no import of matplotlib or SciPy.
"""
from __future__ import annotations

import hashlib
import platform
import shlex
import sys
from datetime import datetime, timezone
from functools import lru_cache
from importlib import metadata
from pathlib import Path
from typing import Any

#: The command line being run, set by :func:`railexu.cli.main` (None: not run from the command line,
#: the Python process's own ``sys.argv`` is recorded).
command_line: list[str] | None = None

#: The distributions whose versions every summary records.
PACKAGES = ("railexu", "exudyn", "numpy", "scipy", "matplotlib", "h5py")


def versions() -> dict[str, str]:
    """Python's version and each of :data:`PACKAGES`' (``"not installed"`` when missing)."""
    return dict(_versions())


@lru_cache(maxsize=1)
def _versions() -> dict[str, str]:
    # read once a process (some 6 ms a distribution): the installed versions do not change under it
    out = {"python": platform.python_version()}
    for name in PACKAGES:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


def file_sha256(path: str | Path) -> str:
    """SHA-256 of a file's bytes, hex."""
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def utc_now() -> str:
    """The time now, UTC, ISO 8601 to the second (``2026-12-16T11:30:05Z``)."""
    return datetime.now(timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")


def run_metadata(scenario) -> dict[str, Any]:
    """``metadata`` of summary.json: the command line, the UTC time, the scenario file and its
    SHA-256 (None for a scenario made in Python), and the ``--set`` values applied to it (the
    versions are :func:`versions`, beside it)."""
    source = getattr(scenario, "source", None)
    return {
        "command_line": shlex.join(command_line if command_line is not None else sys.argv),
        "time_utc": utc_now(),
        "scenario_file": str(source) if source is not None else None,
        "scenario_sha256": file_sha256(source) if source is not None and Path(source).is_file() else None,
        "overrides": dict(getattr(scenario, "overrides", None) or {}),
    }

