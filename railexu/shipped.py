"""Where ``railexu figures`` and ``railexu validate`` find the paper's scenarios and the validation
cases: in the installed package, or in the source tree railexu runs from.

A wheel carries copies of ``models/paper_fig*.toml`` and ``validation/case_*.py`` in
``railexu/shipped/`` (setup.py copies them when it builds), read through :mod:`importlib.resources`;
a checkout (an editable install, the tests) has no such copy and reads its own ``models/`` and
``validation/``, so an edit there counts at once.
"""
from __future__ import annotations

from importlib import resources
from pathlib import Path


def shipped_folder(name: str) -> Path:
    """The folder ``name`` (``"models"`` or ``"validation"``): the installed package's copy when there
    is one, else the source tree's (the folder beside the ``railexu`` package, next to its
    pyproject.toml), else ``./name``."""
    packaged = resources.files("railexu") / "shipped" / name
    if packaged.is_dir():
        return Path(str(packaged))
    checkout = Path(__file__).resolve().parents[1]
    if (checkout / "pyproject.toml").is_file() and (checkout / name).is_dir():
        return checkout / name
    return Path.cwd() / name
