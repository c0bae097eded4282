"""The ``[analysis]`` section: which part of a run every metric covers.

```toml
[analysis]
settling_time_s = "auto"            # or a time in s: excluded from the start of every metric
passage_distance_before_m = 10.0    # m, the passage window starts with the leading axle this far before the receiver
passage_distance_after_m = 10.0     # m, and ends with the last axle this far past it
```

``"auto"`` is the rule of :mod:`railexu.post.run_analysis` (the slowest linearised wheel-track
mode's decay, at least three wheel-passing periods; nothing when the run is at rest until the
irregularity reaches a wheel; at most 3/4 of the run, with a warning). The passage keys need a
``[receiver]`` (they would be ignored without one, so they are refused).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from railexu.errors import ScenarioError
from railexu.scenario.keys import default_of, from_defaults, input_keys
from railexu.scenario.reader import _Table

#: The value of ``settling_time_s`` that asks for the default rule.
AUTO = "auto"


@dataclass(kw_only=True)
class Analysis:
    """Analysis windows of a run.

    Attributes
    ----------
    settling_time_s : float or "auto"
        Time excluded from the start of the run by every metric, s (>= 0, shorter than the run), or
        ``"auto"`` for the documented rule (:func:`railexu.post.run_analysis.resolve_settling`).
    passage_distance_before_m : float
        The receiver's passage window starts when the leading axle is this far before the
        receiver, m (>= 0).
    passage_distance_after_m : float
        It ends when the last axle is this far past the receiver, m (>= 0).
    """

    settling_time_s: float | str = from_defaults("analysis.settling_time")
    passage_distance_before_m: float = from_defaults("analysis.passage_distance")
    passage_distance_after_m: float = from_defaults("analysis.passage_distance")

    @property
    def automatic_settling(self) -> bool:
        """True when the settling time comes from the default rule."""
        return self.settling_time_s == AUTO


def parse_analysis(table: Any, duration_s: float, has_receiver: bool) -> Analysis:
    """Validate the ``[analysis]`` table (``{}`` when the scenario has none).

    Parameters
    ----------
    table : dict
        The TOML table.
    duration_s : float
        ``[solver] duration``, s: a given settling time must leave part of the run.
    has_receiver : bool
        Whether the scenario has a ``[receiver]`` (the passage keys need one).

    Returns
    -------
    Analysis

    Raises
    ------
    ScenarioError
        Naming ``[analysis] key``, the value and what is allowed.
    """
    t = _Table(table, "analysis", input_keys(Analysis))
    allowed = f'"auto" or a time >= 0 and < [solver] duration ({duration_s:g} s)'
    settling: float | str = t.table.get("settling_time_s", default_of(Analysis, "settling_time_s"))
    if settling != AUTO:
        if isinstance(settling, bool) or not isinstance(settling, (int, float)) \
                or not 0.0 <= float(settling) < duration_s:
            raise ScenarioError(t.path("settling_time_s"), settling, allowed)
        settling = float(settling)
    distances = {}
    for key in ("passage_distance_before_m", "passage_distance_after_m"):
        if t.has(key) and not has_receiver:
            raise ScenarioError(t.path(key), t.table[key], "only with a [receiver] (the passage window is the "
                                                           "receiver's)")
        distances[key] = t.number(key, default_of(Analysis, key), low=0.0, low_open=False, unit="m")
    return Analysis(settling_time_s=settling, **distances)
