"""``--set section.key=value``: scenario values given on the command line, validated like the file.

Each setting is put into the scenario's TOML tables before they are validated, so a bad value gets
the same one-line error, naming ``[section] key``, as the same value written in the file. The value
is TOML (``1e-5``, ``"linear"``, ``true``, ``[1, 2]``, ``{ kind = "none" }``); a bare word that is
not TOML (``linear``) is taken as the string it spells. A number segment indexes a list of tables
(``profile.component.1.amplitude``), as in a study's key paths.
"""
from __future__ import annotations

import copy
import re
import tomllib
from pathlib import Path
from typing import Any

from railexu.errors import ScenarioError

_BARE_WORD = re.compile(r"^[A-Za-z_][A-Za-z0-9_:\-]*$")
_KEY_PATH = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*(\.([A-Za-z_][A-Za-z0-9_]*|[0-9]+))+$")


def parse_setting(text: str) -> tuple[str, Any]:
    """``"solver.duration=1.0"`` -> ``("solver.duration", 1.0)``; a ScenarioError on ``--set``
    naming the text when it is not ``section.key=VALUE`` with a TOML value."""
    path, sep, raw = text.partition("=")
    path, raw = path.strip(), raw.strip()
    if not sep or not _KEY_PATH.match(path):
        raise ScenarioError("--set", text, "section.key=VALUE, e.g. solver.duration=1.0 or contact.model=\"linear\"")
    try:
        value = tomllib.loads(f"value = {raw}")["value"]
    except tomllib.TOMLDecodeError:
        if not _BARE_WORD.match(raw):
            raise ScenarioError(f"--set {path}", raw, "a TOML value: a number, \"a string\", true or false, "
                                                     "[a, list] or { a = table }") from None
        value = raw  # a bare word: the string it spells
    return path, value


def apply_settings(data: dict[str, Any], settings: dict[str, Any]) -> dict[str, Any]:
    """A deep copy of the scenario tables ``data`` with each ``path: value`` of ``settings`` put in
    (missing tables on the way are created)."""
    data = copy.deepcopy(data)
    for path, value in settings.items():
        node: Any = data
        segments = path.split(".")
        for depth, segment in enumerate(segments):
            where = ".".join(segments[: depth + 1])
            if isinstance(node, list):
                if not segment.isdigit() or int(segment) >= len(node):
                    raise ScenarioError(f"--set {path}", value, f"a key path into the scenario ('{where}': "
                                                                f"no such list item, the list has {len(node)})")
                segment = int(segment)
            elif not isinstance(node, dict):
                raise ScenarioError(f"--set {path}", value, f"a key path into the scenario's tables "
                                                            f"('{'.'.join(segments[:depth])}' is a value)")
            if depth == len(segments) - 1:
                node[segment] = value
            else:
                if isinstance(node, dict) and segment not in node:
                    node[segment] = {}
                node = node[segment]
    return data


def load_scenario_with(path: str | Path, settings: list[str] | None = None):
    """:func:`railexu.scenario.load_scenario` of ``path`` with ``--set`` texts applied before it
    is validated; the scenario records them in ``overrides`` (path -> value)."""
    from railexu.scenario.parse import parse_scenario
    from railexu.scenario.reader import read_toml

    path = Path(path)
    parsed = dict(parse_setting(text) for text in settings or [])
    scenario = parse_scenario(apply_settings(read_toml(path, "scenario"), parsed), base=path.parent)
    scenario.source = path.resolve()
    scenario.overrides = parsed
    return scenario
