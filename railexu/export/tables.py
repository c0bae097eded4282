"""CSV and JSON writers for run results."""
from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any, Sequence

import numpy as np

TIME_HISTORY_COLUMNS = ["time_s", "contact_force_N", "contact_deflection_m", "wheel_displacement_m",
                        "wheel_velocity_m_s", "rail_displacement_m", "rail_velocity_m_s",
                        "sleeper_displacement_m"]


#: Rows formatted per string operation by :func:`write_csv` (bounds the memory of one chunk).
_CSV_CHUNK_ROWS = 20000


def write_csv(path: Path, columns: Sequence[str], data: Sequence[np.ndarray]) -> Path:
    """Write equal-length columns with a header row, each number as ``%.10g``.

    The text is what ``numpy.savetxt(..., fmt="%.10g", delimiter=",")`` writes, byte for byte, but
    formatted by array operations a chunk of rows at a time (:func:`railexu.export.csv_text.format_rows`).
    """
    from railexu.export.csv_text import format_rows

    table = np.column_stack([np.asarray(d, dtype=float) for d in data]) if len(data) else np.zeros((0, 0))
    with open(path, "wb") as f:
        f.write((",".join(columns) + "\n").encode("utf-8"))
        for start in range(0, len(table), _CSV_CHUNK_ROWS):
            f.write(format_rows(table[start:start + _CSV_CHUNK_ROWS]))
    return path


def write_time_history(path: Path, time: np.ndarray, wheel) -> Path:
    """time_history.csv of one wheel (see :data:`TIME_HISTORY_COLUMNS`; on the slab a last
    column ``slab_power_W``)."""
    columns = [time, wheel.contact_force, wheel.contact_deflection, wheel.wheel_displacement,
               wheel.wheel_velocity, wheel.rail_displacement, wheel.rail_velocity,
               wheel.sleeper_displacement]
    if wheel.slab_power is None:
        return write_csv(path, TIME_HISTORY_COLUMNS, columns)
    return write_csv(path, TIME_HISTORY_COLUMNS + ["slab_power_W"], columns + [wheel.slab_power])


def _json_ready(value: Any) -> Any:
    if isinstance(value, dict):
        return {str(k): _json_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_ready(v) for v in value]
    if isinstance(value, (np.floating, np.integer)):
        value = value.item()
    if isinstance(value, np.ndarray):
        return _json_ready(value.tolist())
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    if isinstance(value, Path):
        return str(value)
    return value


def write_json(path: Path, data: dict[str, Any]) -> Path:
    """Write ``data`` as indented JSON (numpy scalars and arrays, paths and inf made plain)."""
    path.write_text(json.dumps(_json_ready(data), indent=2) + "\n")
    return path


def write_summary_json(path: Path, data: dict[str, Any]) -> Path:
    """Write a summary as indented JSON, numbers rounded to what the model resolves
    (:func:`railexu.post.rounding.json_ready`: six significant digits, no 0.011250000000000001)."""
    from railexu.post.rounding import json_ready

    path.write_text(json.dumps(json_ready(data), indent=2) + "\n")
    return path


def bodies_table(path: Path, result) -> tuple[Path, list[str], list[np.ndarray]]:
    """The table of :func:`write_bodies` (path, columns, data)."""
    names = list(result.bodies)
    return (path, ["time_s", *(f"{n} ({result.body_units[n]})" for n in names)],
            [result.time, *(result.bodies[n] for n in names)])


def write_bodies(path: Path, result) -> Path:
    """bodies.csv: ``time_s`` and every vehicle body history of ``result.bodies``, each column named
    by its quantity and unit (``vehicle 1 carbody bounce (m)``)."""
    return write_csv(*bodies_table(path, result))
