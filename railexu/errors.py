"""The one exception type for user errors: bad scenario values, missing files, bad studies.

The command line turns a :class:`ScenarioError` into one line on stderr and exit status 2.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any


class ScenarioError(ValueError):
    """A user error in a scenario (or study) file.

    Parameters
    ----------
    key : str
        Where the bad value sits, as ``[section] key`` (e.g. ``[vehicle] unsprung_mass``).
    value : Any
        The value found (``None`` for a missing key).
    allowed : str
        What is allowed there, in words (e.g. ``"a number > 0 (kg)"``).
    """

    def __init__(self, key: str, value: Any, allowed: str):
        self.key = key
        self.value = value
        self.allowed = allowed
        super().__init__(f"{key} = {shown_value(value)}: {allowed}")

    def __reduce__(self):
        # rebuilt from what it was made of: one raised in a worker process reaches the master whole
        return type(self), (self.key, self.value, self.allowed)


class SimulationError(RuntimeError):
    """The solver failed (divergence, NaN, Newton failure); the message names step and likely cause."""


def shown_value(value: Any) -> str:
    """A value as a user wrote it in TOML, short: ``"wavy"``, ``6e-05``, ``true``, ``[1, 2]``,
    ``a list of 2 tables``, ``a table``; ``missing`` for None. Never a Python repr."""
    if value is None:
        return "missing"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        if isinstance(value, float) and not math.isfinite(value):
            return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf")
        return repr(value)
    if isinstance(value, (str, Path)):
        text = str(value)
        return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, (list, tuple)):
        if any(isinstance(v, (dict, list, tuple)) for v in value):
            tables = all(isinstance(v, dict) for v in value)
            return f"a list of {len(value)} {'table' if tables else 'value'}{'s' if len(value) != 1 else ''}"
        if len(value) > 6:
            return f"a list of {len(value)} values"
        return "[" + ", ".join(shown_value(v) for v in value) + "]"
    return str(value)
